"""Pose tables larger than memory: the record batch by batch, Parquet in and out.

A table evaluated in batches gives the bits of the table evaluated at once: each batch
tells the core the number of its first row, so the warm-started chunks of ``CHUNK``
rows fall where they fall in the whole table (``cablestab batch`` included).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Iterable, Iterator, Optional, Sequence, Union

from . import _frames
from ._core import CHUNK
from ._frames import RobotLike, input_error

#: Rows per batch read from Parquet by default (64 chunks of ``CHUNK``).
BATCH_ROWS = 65536


def _as_table(batch: Any) -> Any:
    """A batch as something `evaluate` reads: pyarrow tables become DataFrames."""
    if hasattr(batch, "to_pandas") and not _frames.is_frame(batch):
        return batch.to_pandas()
    return batch


def _as_frame(batch: Any) -> Any:
    """A batch as a DataFrame: pyarrow tables converted, arrays checked and given the
    names of ``POSE_COLUMNS``."""
    table = _as_table(batch)
    if _frames.is_frame(table):
        return table
    return _frames.inputs_of(table, _frames.pose_array(table))


def _whole_chunks(batches: Iterable[Any]) -> Iterator[Any]:
    """The rows of `batches` again, re-cut so that every piece but the last ends on a
    multiple of ``CHUNK`` rows of the whole table: a warm-started chunk never spans
    two pieces. Empty batches are skipped."""
    import pandas as pd

    pending = None
    done = 0
    for batch in batches:
        frame = _as_frame(batch)
        if len(frame) == 0:
            continue
        rows = frame if pending is None else pd.concat([pending, frame])
        cut = (done + len(rows)) // CHUNK * CHUNK - done
        if cut > 0:
            yield rows.iloc[:cut]
            done += cut
        pending = rows.iloc[cut:] if cut < len(rows) else None
    if pending is not None:
        yield pending


def evaluate_batches(
    robot: RobotLike,
    batches: Iterable[Any],
    model: str = "catenary",
    *,
    columns: Optional[Sequence[str]] = None,
    keep_input: bool = True,
    threads: Optional[int] = None,
) -> Iterator[Any]:
    """The record of a table given in batches, as pandas DataFrames, lazily, for
    ``robot`` and ``model`` as in ``evaluate``.

    ``batches`` is any iterable of pose tables: DataFrames, pyarrow Tables or
    RecordBatches, (N, 9|12) arrays (``pyarrow.parquet.ParquetFile.iter_batches``,
    ``pandas.read_csv(..., chunksize=...)``). The rows come out in order, re-cut at
    multiples of ``CHUNK`` rows (fewer than ``CHUNK`` rows of a batch may come out
    with the next one), so that the values are those of the whole table evaluated at
    once, bit for bit; an error names the row of the whole table
    (``poses[1048577].vx``). Empty batches are skipped. ``columns``, ``keep_input``
    and ``threads`` are those of ``evaluate``.
    """
    names = _frames.column_names(columns)
    first_row = 0
    for table in _whole_chunks(batches):
        array = _frames.pose_array(table)
        result = _frames.records(robot, array, model, threads, names, first_row)
        yield _frames.with_inputs(result, table, table.index, keep_input)
        first_row += len(array)


def evaluate_parquet(
    robot: RobotLike,
    source: Union[str, "os.PathLike[str]"],
    target: Union[str, "os.PathLike[str]"],
    model: str = "catenary",
    *,
    columns: Optional[Sequence[str]] = None,
    keep_input: bool = True,
    batch_rows: int = BATCH_ROWS,
    threads: Optional[int] = None,
) -> int:
    """Evaluates the poses of the Parquet file ``source`` for ``robot`` and ``model``
    into the Parquet file ``target``, ``batch_rows`` rows at a time, in memory that does not grow with the
    file; returns the number of rows.

    ``target`` appears only when every row is done: the batches go to
    ``target + ".partial"``, renamed at the end and removed on any error, so a bad row
    leaves nothing half-written. The dtypes are those of ``evaluate(frame=True)``
    (``reason`` a dictionary-encoded column that pandas reads back as a categorical);
    ``columns``, ``keep_input`` and ``threads`` are those of ``evaluate``.
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    if isinstance(batch_rows, bool) or not isinstance(batch_rows, int) or batch_rows < 1:
        raise input_error("batch_rows", f"must be a whole number of at least 1, got {batch_rows!r}")
    target = Path(target)
    partial = target.with_name(target.name + ".partial")
    rows = 0
    writer = None
    try:
        # pyarrow's pre-buffering keeps every column chunk read so far: memory that
        # grows with the file (2 million rows held 190 MB). Without it, a batch at a time.
        source_file = pq.ParquetFile(source, pre_buffer=False)
        for frame in evaluate_batches(robot, source_file.iter_batches(batch_size=batch_rows), model,
                                      columns=columns, keep_input=keep_input, threads=threads):
            table = pa.Table.from_pandas(frame, preserve_index=False)
            if writer is None:
                writer = pq.ParquetWriter(partial, table.schema)
            writer.write_table(table)
            rows += len(frame)
        if writer is None:
            raise input_error("poses", f"{source} has no rows")
        writer.close()
        writer = None
        os.replace(partial, target)
    finally:
        if writer is not None:
            writer.close()
        if partial.exists():
            partial.unlink()
    return rows
