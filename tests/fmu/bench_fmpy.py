"""Wall time of fmpy simulations with 10 000 communication steps (a benchmark, not a
test): `target/python-venv/bin/python tests/fmu/bench_fmpy.py` after `cargo xtask fmu`.

Co-Simulation over the paper's 10 s spiral with 1 ms steps (built-in spiral and
the spiral as input signals) and Model Exchange with 10 000 output points, catenary
cables, for both FMUs. Prints the median of 5 runs."""

import statistics
import time

from fmpy import simulate_fmu

from conftest import FMU2, FMU3, spiral_signals

RUNS = 5


def wall(**kwargs):
    times = []
    for _ in range(RUNS):
        start = time.perf_counter()
        result = simulate_fmu(stop_time=10.0, output_interval=1e-3, **kwargs)
        times.append(time.perf_counter() - start)
        assert len(result) == 10_001
    return statistics.median(times)


if __name__ == "__main__":
    signals = spiral_signals(step=1e-3)
    for fmu in (FMU2, FMU3):
        cases = [
            ("CoSimulation, built-in spiral", dict(fmi_type="CoSimulation")),
            (
                "CoSimulation, spiral as inputs",
                dict(fmi_type="CoSimulation", input=signals, start_values={"trajectory_source": 0}),
            ),
            ("ModelExchange, built-in spiral", dict(fmi_type="ModelExchange")),
        ]
        for label, kwargs in cases:
            seconds = wall(filename=str(fmu), **kwargs)
            print(f"{fmu.name:24} {label:32} 10000 steps: {seconds:.3f} s ({seconds / 1e4 * 1e6:.0f} us/step)")
