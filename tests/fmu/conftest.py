"""Shared helpers of the FMU tests (run by `cargo xtask test` in target/python-venv).

`cargo xtask test` builds target/fmu/*.fmu, the dev CLI and the C program before
running these tests and passes their paths; CABLESTAB_ROOT is the workspace root.
"""

import csv
import math
import os
import pathlib
import shutil
import subprocess
import tempfile

import numpy as np
import pytest
from fmpy import extract, read_model_description

ROOT = pathlib.Path(os.environ.get("CABLESTAB_ROOT", pathlib.Path(__file__).resolve().parents[2]))
FMU2 = ROOT / "target/fmu/CableRobot.fmu"
FMU3 = ROOT / "target/fmu/CableRobot-fmi3.fmu"
CLI = pathlib.Path(os.environ.get("CABLESTAB_CLI", ROOT / "target/debug/cablestab"))
# The Linux x86-64 library the FMUs hold (cargo xtask test passes its path).
LIBRARY = pathlib.Path(os.environ.get("CABLESTAB_LIBRARY", ROOT / "target/release/libcablestab_fmu.so"))

INPUTS = ["x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "fex", "fey", "fez"]
RELATIVE = 1e-9


def record_columns():
    """The core's pose record (docs/SPEC.md section 11), as `cablestab batch` names it:
    the output columns after the inputs, without the text column `reason`."""
    with tempfile.TemporaryDirectory() as tmp:
        source = pathlib.Path(tmp, "poses.csv")
        target = pathlib.Path(tmp, "results.csv")
        source.write_text("t," + ",".join(INPUTS[:9]) + "\n0,30,40,10,0,0,0,0,0,0\n")
        subprocess.run([str(CLI), "batch", "--input", str(source), "--output", str(target)], check=True, capture_output=True)
        header = target.read_text().splitlines()[0].split(",")
    return header[header.index("az") + 1 : header.index("reason")]


# The record: every column the FMU and `cablestab batch` both report.
SHARED = record_columns()
# Columns that depend on the solver's history (the warm start), not on the pose alone.
HISTORY = {"iterations"}


def spiral(t, radius=10.0, omega=0.2 * math.pi, centre=(18.5, 20.0), z0=10.0, v0=0.0, a=-0.2):
    """The paper's spiral (docs/SPEC.md section 5): position, velocity, acceleration at t."""
    t = np.asarray(t, dtype=float)
    s, c = np.sin(omega * t), np.cos(omega * t)
    return {
        "x": radius * c + centre[0],
        "y": radius * s + centre[1],
        "z": z0 + v0 * t + 0.5 * a * t * t,
        "vx": -radius * omega * s,
        "vy": radius * omega * c,
        "vz": v0 + a * t,
        "ax": -radius * omega**2 * c,
        "ay": -radius * omega**2 * s,
        "az": np.full_like(t, a),
        "fex": np.zeros_like(t),
        "fey": np.zeros_like(t),
        "fez": np.zeros_like(t),
    }


def spiral_signals(stop=10.0, step=0.01):
    """The spiral as an fmpy input signal table."""
    times = np.linspace(0.0, stop, int(round(stop / step)) + 1)
    pose = spiral(times)
    table = np.zeros(len(times), dtype=[("time", float)] + [(name, float) for name in INPUTS])
    table["time"] = times
    for name in INPUTS:
        table[name] = pose[name]
    return table


def cli_batch(rows, model="catenary", robot=None, extra=()):
    """Runs `cablestab batch` on rows (dicts with t and the INPUTS) and returns its
    output rows as dicts of floats; `robot` is a robot description as JSON text
    (default: the paper's robot), `extra` more options (`--speed-limit`)."""
    with tempfile.TemporaryDirectory() as tmp:
        source = pathlib.Path(tmp, "poses.csv")
        target = pathlib.Path(tmp, "results.csv")
        with open(source, "w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(["t"] + INPUTS)
            for row in rows:
                writer.writerow([repr(float(row["t"]))] + [repr(float(row[name])) for name in INPUTS])
        config = []
        if robot is not None:
            pathlib.Path(tmp, "robot.json").write_text(robot)
            config = ["--config", str(pathlib.Path(tmp, "robot.json"))]
        subprocess.run(
            [str(CLI), "batch", "--input", str(source), "--output", str(target), "--model", model, *config, *extra],
            check=True,
            capture_output=True,
        )
        with open(target) as f:
            # An empty cell (a quantity that does not exist, docs/SPEC.md section 11)
            # is the FMU's 0.
            return [{k: v if k == "reason" else float(v or 0) for k, v in row.items()} for row in csv.DictReader(f)]


def close(a, b, relative=RELATIVE, absolute=1e-12):
    return abs(a - b) <= relative * max(abs(a), abs(b)) + absolute


def assert_matches_cli(result, model="catenary", inputs_from=None):
    """Every row of an fmpy result agrees with `cablestab batch` on the same poses.

    `inputs_from` gives the poses; by default the recorded input columns."""
    if inputs_from is None:
        rows = [{"t": r["time"], **{name: r[name] for name in INPUTS}} for r in result]
    else:
        rows = inputs_from
    expected = cli_batch(rows, model)
    assert len(expected) == len(result)
    mismatches = []
    for k, (got, want) in enumerate(zip(result, expected)):
        # The same record, zeros included (docs/SPEC.md section 11).
        for name in SHARED:
            if name not in HISTORY and not close(float(got[name]), want[name]):
                mismatches.append(f"row {k} t={got['time']}: {name} FMU {got[name]!r} CLI {want[name]!r}")
        assert abs(got["residual"]) < 1e-9
    assert not mismatches, "\n".join(mismatches[:20]) + f"\n({len(mismatches)} mismatches)"
    return expected


@pytest.fixture(scope="session")
def unzipped():
    """Both FMUs extracted once: {2: (dir, description), 3: (dir, description)}."""
    dirs = {}
    for version, fmu in [(2, FMU2), (3, FMU3)]:
        directory = extract(str(fmu))
        dirs[version] = (directory, read_model_description(directory))
    yield dirs
    for directory, _ in dirs.values():
        shutil.rmtree(directory, ignore_errors=True)


def vrs(description, *names):
    by_name = {v.name: v.valueReference for v in description.modelVariables}
    return [by_name[n] for n in names]
