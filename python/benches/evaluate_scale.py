"""Benchmark (run by hand, not by pytest): `cablestab.evaluate` at scale, one case per
run, so that `/usr/bin/time -v` gives each case's peak RSS.

    python python/benches/evaluate_scale.py prepare target/bench target/release/cablestab
    /usr/bin/time -v python python/benches/evaluate_scale.py all     target/bench
    /usr/bin/time -v python python/benches/evaluate_scale.py five    target/bench
    /usr/bin/time -v python python/benches/evaluate_scale.py random  target/bench
    /usr/bin/time -v python python/benches/evaluate_scale.py parquet target/bench [rows]
    /usr/bin/time -v python python/benches/evaluate_scale.py baseline target/bench

`prepare` writes the paper's spiral in 1 000 000 samples (`cablestab spiral`) as
`spiral.npy`, 1 000 000 random static and moving poses over the frame as `random.npy`,
and, for `parquet`, the spiral repeated to 20 000 000 rows (by default) as
`poses.parquet`, written batch by batch. Each case prints its wall time, CPU time,
the result's own size and the peak RSS the process reached (ru_maxrss); `baseline` is
the interpreter with numpy, pandas and cablestab imported and the poses loaded,
nothing evaluated.
"""

import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import cablestab

FIVE = ["feasible", "stable", "omega_d", "T1", "reason"]
ROWS = 1_000_000


def cpu_seconds():
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def peak_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def nbytes(result):
    """The result's own size: its arrays (a categorical's codes and texts)."""
    total = 0
    for value in result.values():
        if hasattr(value, "codes"):
            total += value.codes.nbytes + sum(len(t) + 49 for t in value.categories)
        else:
            total += value.nbytes
    return total


def prepare(directory, cli, parquet_rows):
    import pandas as pd
    import pyarrow as pa
    import pyarrow.parquet as pq

    directory.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        csv = Path(tmp) / "spiral.csv"
        subprocess.run([cli, "spiral", "--samples", str(ROWS), "--output", csv], check=True, stdout=subprocess.DEVNULL)
        spiral = pd.read_csv(csv)[cablestab.MOTION_COLUMNS].to_numpy()
    np.save(directory / "spiral.npy", np.ascontiguousarray(spiral))
    rng = np.random.default_rng(1)
    random = np.zeros((ROWS, 9))
    random[:, 0] = rng.uniform(1.0, 99.0, ROWS)
    random[:, 1] = rng.uniform(1.0, 89.0, ROWS)
    random[:, 2] = rng.uniform(2.0, 20.0, ROWS)
    random[:, 3:6] = rng.normal(0.0, 2.0, (ROWS, 3))
    random[:, 6:9] = rng.normal(0.0, 0.3, (ROWS, 3))
    np.save(directory / "random.npy", random)
    table = pa.table({name: spiral[:, k] for k, name in enumerate(cablestab.MOTION_COLUMNS)})
    with pq.ParquetWriter(directory / "poses.parquet", table.schema) as writer:
        for _ in range(parquet_rows // ROWS):
            writer.write_table(table, row_group_size=131072)
    print(f"wrote {directory}/spiral.npy, random.npy, poses.parquet ({parquet_rows} rows)")


def timed(call):
    wall, cpu = time.perf_counter(), cpu_seconds()
    result = call()
    return result, time.perf_counter() - wall, cpu_seconds() - cpu


def main():
    case, directory = sys.argv[1], Path(sys.argv[2])
    if case == "prepare":
        prepare(directory, sys.argv[3], int(sys.argv[4]) if len(sys.argv) > 4 else 20 * ROWS)
        return
    if case == "parquet":
        target = directory / "records.parquet"
        rows, wall, cpu = timed(lambda: cablestab.evaluate_parquet(None, directory / "poses.parquet", target,
                                                                   columns=FIVE, keep_input=False))
        print(f"parquet: {rows} spiral poses, columns {FIVE}: wall {wall:.1f} s, CPU {cpu:.1f} s, "
              f"peak RSS {peak_mb():.0f} MB, output {target.stat().st_size / 1e6:.0f} MB")
        return
    poses = np.load(directory / ("random.npy" if case == "random" else "spiral.npy"))
    if case == "baseline":
        import pandas  # noqa: F401  (imported by evaluate for the categorical)

        print(f"baseline: poses {poses.nbytes / 1e6:.0f} MB, peak RSS {peak_mb():.0f} MB")
        return
    columns = FIVE if case == "five" else None
    result, wall, cpu = timed(lambda: cablestab.evaluate(None, poses, columns=columns))
    print(f"{case}: {len(poses)} poses, {len(result)} columns: wall {wall:.2f} s, CPU {cpu:.2f} s, "
          f"result {nbytes(result) / 1e6:.0f} MB, poses {poses.nbytes / 1e6:.0f} MB, peak RSS {peak_mb():.0f} MB, "
          f"feasible {result['feasible'].mean():.3f}")


if __name__ == "__main__":
    main()
