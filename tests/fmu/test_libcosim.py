"""The FMI 2.0 Co-Simulation units under libcosim, the co-simulation engine of the Open
Simulation Platform, built on the FMI Library (FMIL) that OpenModelica, PyFMI and the
FMI Compliance Checker import FMUs with (PyPI's libcosimpy):
- the calculator steps its built-in spiral and agrees with `cablestab batch`;
- the calculator drives the plant (examples/cosim_closed_loop.py, run as a user runs
  it): the plant tracks the spiral within the figure docs/fmu.md states, and moves
  exactly as it does under fmpy fed the same lengths;
- FMIL's log holds no warning, and its only error is the one about the independent
  variable `time`, which FMI 2.0 section 2.2.7 forbids a start value (FMIL's own fault,
  docs/fmu.md).
Each run is a subprocess with a bound on its time: a hang fails the test."""

import re
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import FMU2, ROOT, cli_batch, spiral
from plant import LENGTHS, PLANT2, POSITION, spiral_feed_forward, start_values

EXAMPLE = ROOT / "examples/cosim_closed_loop.py"
TIMEOUT = 600
# docs/fmu.md: the plant fed the spiral's winch lengths stays within 2.5 cm of it.
TRACKING = 0.025
OUTPUTS = ["T1", "T2", "T3", "T4", "H1", "L1", "sag1", "omega_s", "f_v", "omega_d"]

CALCULATOR_RUN = """
import sys
from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

log_output_level(CosimLogLevel.INFO)
fmu, step, steps, *vrs = sys.argv[1:]
step, steps, vrs = float(step), int(steps), [int(v) for v in vrs]
execution = CosimExecution.from_step_size(int(round(step * 1e9)))
slave = execution.add_local_slave(CosimLocalSlave(fmu_path=fmu, instance_name="calculator"))
observer = CosimObserver.create_time_series()
execution.add_observer(observer)
for vr in vrs:
    observer.start_time_series(slave, vr, CosimVariableType.REAL)
assert execution.simulate_until(int(round(steps * step * 1e9)))
series = [observer.time_series_real_samples(slave, vr, from_step=0, sample_count=steps + 1) for vr in vrs]
print("ROWS")
for k, t in enumerate(series[0][0]):
    print(repr(t / 1e9), *[repr(s[2][k]) for s in series])
"""


def run(args):
    done = subprocess.run([sys.executable, *args], capture_output=True, text=True, timeout=TIMEOUT, cwd=ROOT)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    return done.stdout + done.stderr


def time_lines(fmu):
    """The lines of the `time` variable in the unit's modelDescription.xml."""
    with zipfile.ZipFile(fmu) as archive:
        xml = archive.read("modelDescription.xml").decode().splitlines()
    start = next(k for k, line in enumerate(xml, 1) if 'name="time"' in line)
    end = next(k for k in range(start, len(xml) + 1) if "</ScalarVariable>" in xml[k - 1])
    return range(start, end + 1)


def fmil_problems(log, fmus):
    """FMIL's warnings and errors in `log` (a run of the units `fmus`), less the
    start-value error on `time`: each such error follows a line "[Line:N] Detected
    during parsing" where line N of a unit's modelDescription.xml is inside `time`."""
    allowed = [time_lines(fmu) for fmu in fmus]
    problems, line = [], None
    for entry in log.splitlines():
        found = re.search(r"\[Line:(\d+)\] Detected during parsing", entry)
        if found:
            line = int(found[1])
        elif "Start attribute is required" in entry and any(line in lines for lines in allowed):
            line = None
        elif re.search(r"\[(warning|error|fatal)\]", entry):
            problems.append(entry)
    return problems


def test_calculator_steps_the_spiral_and_agrees_with_the_cli():
    from fmpy import read_model_description

    refs = {v.name: v.valueReference for v in read_model_description(str(FMU2)).modelVariables}
    step, steps = 0.01, 1000
    log = run(["-c", CALCULATOR_RUN, str(FMU2), str(step), str(steps), *[str(refs[n]) for n in OUTPUTS]])
    assert fmil_problems(log, [FMU2]) == []
    rows = np.array([[float(v) for v in line.split()] for line in log.split("ROWS\n", 1)[1].splitlines() if line[:1].isdigit()])
    # Samples at steps 0 (after initialisation) .. steps - 1: libcosimpy 0.0.6 counts
    # the sample of step 0 among the empty ones and leaves the last off.
    assert len(rows) == steps
    times = rows[:, 0]
    assert times == pytest.approx(step * np.arange(steps), abs=1e-12)
    pose = spiral(times)
    expected = cli_batch([{"t": t, **{k: pose[k][i] for k in pose}} for i, t in enumerate(times)])
    for j, name in enumerate(OUTPUTS):
        want = np.array([row[name] for row in expected])
        got = rows[:, j + 1]
        assert got == pytest.approx(want, rel=1e-9, abs=1e-12), name


@pytest.fixture(scope="module")
def closed_loop(tmp_path_factory):
    """examples/cosim_closed_loop.py at 1 ms over the default 10 s."""
    csv = tmp_path_factory.mktemp("cosim") / "loop.csv"
    log = run([str(EXAMPLE), str(FMU2), str(PLANT2), "--output", str(csv), "--log-level", "info"])
    return log, np.genfromtxt(csv, delimiter=",", names=True)


def test_closed_loop_tracks_the_spiral_within_the_documented_figure(closed_loop):
    log, table = closed_loop
    assert "calculator cable_stiffness: 0.0 -> 1000000.0 (the plant's)" in log
    assert len(table) == 10000
    gap = np.sqrt(sum((table[n] - table[n + "_ref"]) ** 2 for n in POSITION))
    assert gap.max() < TRACKING
    # The robot moves: a fifth of a turn of the spiral's 10 m radius at least.
    assert np.ptp(table["x"]) > 10.0
    assert fmil_problems(log, [FMU2, PLANT2]) == []


def test_closed_loop_moves_the_plant_as_fmpy_does_on_the_same_lengths(closed_loop):
    """fmpy feeds the plant the winch lengths the example's calculator computes (the
    spiral's, with the plant's EA) from the spiral_lengths table; both importers then
    hold each step's lengths over the step, so the plant's path is the same."""
    _, table = closed_loop
    inputs = spiral_feed_forward(1e-3)
    first = inputs[0]
    start = {"start_at_rest": False}
    start.update({f"{n}0": first[f"{n}_ref"] for n in POSITION + ["vx", "vy", "vz"]})
    result = simulate_fmu(
        str(PLANT2), fmi_type="CoSimulation", stop_time=10.0, output_interval=1e-3, input=inputs[["time"] + LENGTHS],
        start_values=start, output=POSITION,
    )
    [stiffness] = start_values(PLANT2, ["cable_stiffness"])
    assert stiffness == 1e6
    by_time = {round(t, 9): k for k, t in enumerate(result["time"])}
    matched = [(k, by_time[round(t, 9)]) for k, t in enumerate(table["time"]) if round(t, 9) in by_time]
    assert len(matched) >= 9999
    for name in POSITION:
        ours = np.array([table[name][a] for a, _ in matched])
        theirs = np.array([result[name][b] for _, b in matched])
        assert np.max(np.abs(ours - theirs)) < 1e-6, name
