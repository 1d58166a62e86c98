"""Benchmark (run by hand, not by pytest): `cablestab.evaluate` on the paper's spiral
against `cablestab batch` on the same poses.

    python tests/python/bench_evaluate.py target/release/cablestab [samples]

Prints the median, min and max wall time of five `evaluate` calls (catenary cables,
stability included) and of three `cablestab batch` runs (which also parse and write CSV).
"""

import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

import cablestab


def cpu_seconds():
    """CPU time of this process and its finished children (user + system), s."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def timed(call, runs):
    """Wall times, and the CPU time per run: on a shared machine the CPU time is what
    the work costs, the wall time what the load left of it."""
    times = []
    cpu = cpu_seconds()
    for _ in range(runs):
        started = time.perf_counter()
        call()
        times.append(time.perf_counter() - started)
    cpu = (cpu_seconds() - cpu) / runs
    return (f"median {statistics.median(times):.3f} s (min {min(times):.3f}, max {max(times):.3f}, {runs} runs), "
            f"CPU {cpu:.2f} s per run")


def main():
    cli = sys.argv[1]
    samples = int(sys.argv[2]) if len(sys.argv) > 2 else 1_000_000
    with tempfile.TemporaryDirectory() as tmp:
        spiral, out = Path(tmp) / "spiral.csv", Path(tmp) / "out.csv"
        subprocess.run([cli, "spiral", "--samples", str(samples), "--output", spiral], check=True,
                       stdout=subprocess.DEVNULL)
        poses = np.ascontiguousarray(pd.read_csv(spiral)[cablestab.MOTION_COLUMNS].to_numpy())
        result = cablestab.evaluate(None, poses)
        assert result["stable"].all()
        print(f"evaluate, {samples} spiral poses, catenary: {timed(lambda: cablestab.evaluate(None, poses), 5)}")
        run = [cli, "batch", "--input", spiral, "--output", out]
        print(f"cablestab batch, same poses:             "
              f"{timed(lambda: subprocess.run(run, check=True, stdout=subprocess.DEVNULL), 3)}")


if __name__ == "__main__":
    main()
