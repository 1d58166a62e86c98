"""The plan's winch lengths drive the plant FMU `CableRobotPlant` (docs/SPEC.md section
15.5, docs/fmu.md): for a planned spiral and a planned straight move, the plant follows
the plan within the stated error, and `cablestab batch` finds Omega_d >= omega_min along
the plant's actual motion (its positions, velocities and accelerations)."""

import csv
import functools
import pathlib
import subprocess
import tempfile

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import CLI
from plant import LENGTHS, PLANTS, POSITION, VELOCITY, start_values

IDS = ["fmi2", "fmi3"]
# The plan keeps a margin of MARGIN above the omega_min the plant is held to: the plant
# does not follow the plan exactly (its cables are elastic and it swings).
OMEGA_MIN = 0.01
MARGIN = 0.002
# Stated in docs/fmu.md: the largest distance between the plant and the plan.
FOLLOW_ERROR = 0.02  # m
STRAIGHT = "x,y,z\n30,30,10\n70,50,12\n"


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    names, values = rows[0], np.array([[float(v) for v in r] for r in rows[1:]])
    return {n: values[:, k] for k, n in enumerate(names)}


@functools.cache
def planned(kind):
    """`cablestab plan` for the spiral or the straight move, with the plant's EA: its
    poses and winch lengths."""
    [stiffness] = start_values(PLANTS[0], ["cable_stiffness"])
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        if kind == "spiral":
            source = ["--spiral", "--a-max", "5", "--v-max", "9"]
        else:
            (tmp / "path.csv").write_text(STRAIGHT)
            source = ["--path", str(tmp / "path.csv"), "--a-max", "1", "--v-max", "5"]
        command = [str(CLI), "plan", *source, "--omega-min", repr(OMEGA_MIN + MARGIN)]
        command += ["--cable-stiffness", repr(float(stiffness)), "--per-interval", "10", "--output", str(tmp)]
        subprocess.run(command, check=True, capture_output=True)
        return read_csv(tmp / "plan.csv"), read_csv(tmp / "winches.csv"), float(stiffness)


def batch(stiffness, columns):
    """`cablestab batch` of poses given as columns t,x,y,z,vx,...,az."""
    with tempfile.TemporaryDirectory() as tmp:
        source, target = pathlib.Path(tmp, "poses.csv"), pathlib.Path(tmp, "results.csv")
        names = ["t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"]
        rows = np.column_stack([columns[n] for n in names])
        source.write_text(",".join(names) + "\n" + "\n".join(",".join(repr(float(v)) for v in r) for r in rows) + "\n")
        command = [str(CLI), "batch", "--input", str(source), "--output", str(target)]
        subprocess.run(command + ["--cable-stiffness", repr(stiffness)], check=True, capture_output=True)
        with open(target) as f:
            reader = csv.DictReader(f)
            return [(float(r["feasible"]), float(r["stable"]), float(r["omega_d"])) for r in reader]


@pytest.mark.parametrize("kind", ["spiral", "straight"])
@pytest.mark.parametrize("fmu", PLANTS, ids=IDS)
def test_the_plant_follows_the_plan_and_keeps_the_margin(fmu, kind):
    poses, winches, stiffness = planned(kind)
    table = np.zeros(len(winches["time"]), dtype=[(n, float) for n in ["time"] + LENGTHS])
    for name in ["time"] + LENGTHS:
        table[name] = winches[name]
    start = {"start_at_rest": False, "damping": 0.0}
    start.update({f"{n}0": poses[n][0] for n in POSITION})
    duration = float(winches["time"][-1])
    result = simulate_fmu(
        str(fmu),
        fmi_type="CoSimulation",
        stop_time=duration,
        output_interval=1e-3,
        input=table,
        start_values=start,
        output=POSITION + VELOCITY + ["ax", "ay", "az"],
    )
    times = result["time"]
    reference = {n: np.interp(times, poses["t"], poses[n]) for n in POSITION}
    gap = np.sqrt(sum((result[n] - reference[n]) ** 2 for n in POSITION))
    print(f"{fmu.name} {kind}: {duration:.3f} s, largest distance from the plan {gap.max() * 100:.3f} cm")
    assert gap.max() < FOLLOW_ERROR
    motion = {"t": times, **{n: result[n] for n in POSITION + VELOCITY + ["ax", "ay", "az"]}}
    records = batch(stiffness, {k: v[::10] for k, v in motion.items()})
    worst = min(r[2] for r in records)
    print(f"{fmu.name} {kind}: least Omega_d along the plant's motion {worst:.6f}")
    assert all(r[0] == 1.0 and r[1] == 1.0 for r in records)
    assert worst >= OMEGA_MIN
