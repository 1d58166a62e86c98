"""The winch lengths of a trajectory: the unstrained lengths L0_1..L0_4 the winches
pay out at every sample (docs/SPEC.md section 12.2, the record's ``L0_`` columns), their
rates, and the input table a plant FMU's importer reads (fmpy's CSV format)."""

from __future__ import annotations

import os
from typing import Any, Optional, Union

import numpy as np

from ._frames import RobotLike, input_error, is_frame, pose_array, records

LENGTHS = [f"L0_{i}" for i in range(1, 5)]
RATES = [f"dL0_{i}" for i in range(1, 5)]


def _times(poses: Any, times: Any, rows: int) -> np.ndarray:
    if times is None:
        if is_frame(poses) and ("t" in poses.columns or "time" in poses.columns):
            times = poses["time" if "time" in poses.columns else "t"]
        else:
            raise input_error("times", "give the sample times (or a DataFrame column t or time)")
    times = np.asarray(times)
    if times.dtype.kind not in "fiu" or times.ndim != 1 or len(times) != rows:
        raise input_error("times", f"expected {rows} real numbers, one per pose, got {times.dtype} of shape "
                                   f"{times.shape}")
    times = times.astype(np.float64)
    if not np.isfinite(times).all():
        raise input_error(f"times[{int(np.argmax(~np.isfinite(times)))}]", "must be a finite number")
    steps = np.diff(times)
    if (steps <= 0).any():
        raise input_error(f"times[{int(np.argmax(steps <= 0)) + 1}]", "the times must increase strictly")
    return times


def winch_lengths(robot: RobotLike, poses: Any, times: Any = None, model: str = "catenary", *,
                  threads: Optional[int] = None) -> Any:
    """The winch lengths of ``robot`` along the trajectory ``poses`` (as in
    ``evaluate``, at least 2 samples) at the sample ``times`` [s] (default: a
    DataFrame's ``t`` or ``time`` column), for cables of ``model``, on at most
    ``threads`` threads.

    Returns a DataFrame of ``time`` [s], ``L0_1``..``L0_4`` [m] (the record's
    unstrained lengths, the bits of ``evaluate``) and ``dL0_1``..``dL0_4`` [m/s], their
    rates by second-order finite differences over the samples (``numpy.gradient``).
    A pose without lengths (infeasible, or the winch lengths unsolved) raises
    ``InputError`` naming its row and reason: a winch cannot follow it.
    """
    import pandas as pd

    array = pose_array(poses)
    stamps = _times(poses, times, len(array))
    if len(array) < 2:
        raise input_error("poses", f"a trajectory needs at least 2 samples, got {len(array)}")
    result = records(robot, array, model, threads, ["feasible", "reason"] + LENGTHS)
    lengths = np.column_stack([result[name] for name in LENGTHS])
    missing = ~result["feasible"] | (lengths <= 0.0).any(axis=1)
    if missing.any():
        row = int(np.argmax(missing))
        raise input_error(f"poses[{row}]", f"no winch lengths: {result['reason'][row]}")
    table = pd.DataFrame({"time": stamps})
    order = 2 if len(array) > 2 else 1
    for name, rate, column in zip(LENGTHS, RATES, lengths.T):
        table[name] = column
        table[rate] = np.gradient(column, stamps, edge_order=order)
    return table[["time"] + LENGTHS + RATES]


def write_fmu_input(table: Any, path: Union[str, "os.PathLike[str]"]) -> None:
    """Writes ``time`` and ``L0_1``..``L0_4`` of ``table`` to ``path``, the CSV input file of a
    plant FMU (fmpy's format: a ``time`` column, then one column per input variable,
    every number in the shortest text that reads back exactly)."""
    missing = [c for c in ["time"] + LENGTHS if c not in table.columns]
    if missing:
        raise input_error("table", f"missing column(s) {', '.join(missing)}")
    table[["time"] + LENGTHS].to_csv(path, index=False)
