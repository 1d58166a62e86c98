"""Every door emits the same pose record (docs/SPEC.md section 11): `cablestab batch`,
the C ABI (the program of tests/c_abi) and both FMUs, on poses that are ordinary,
unstable (P feasible, its midline point Q not), over v_max, infeasible and under a
pulley, with inextensible cables and with the cable stiffness EA set (the winch
lengths, stretches and f_min of docs/SPEC.md section 12 then all change). The browser's
door is compared in www/tests/api.test.mjs."""

import csv
import io
import json
import math
import subprocess

import pytest
from fmpy.fmi1 import FMICallException

from conftest import HISTORY, INPUTS, ROOT, SHARED, cli_batch, close, vrs
from test_contract import get_real, set_real, slave

PROGRAM = ROOT / "target/c_abi/test_c_abi"
W = 0.2 * math.pi

# (what it shows, x y z vx vy vz ax ay az fex fey fez)
POSES = [
    ("spiral at t = 0", [28.5, 20, 10, 0, 10 * W, 0, -10 * W * W, 0, -0.2, 0, 0, 0]),
    ("unstable: Q infeasible", [50, 45, 22.2, 0, 0, 0, 0, 0, -9, 0, 0, 0]),
    ("over v_max", [28.5, 20, 10, 0, 12, 0, -3.9, 0, -0.2, 0, 0, 0]),
    ("external force", [60, 50, 5, 1, 2, 0, 0.5, 0, 0, 100, -50, 200]),
    ("infeasible: cables cannot push", [30, 40, 10, 0, 0, 0, 0, 0, 0, 0, 0, 1e6]),
    ("infeasible: above the pulleys", [50, 45, 30, 0, 0, 0, 0, 0, 0, 0, 0, 0]),
    ("under pulley 1", [0, 0, 10, 0, 0, 0, 0, 0, 0, 0, 0, 0]),
]
UNDER_PULLEY = 6
# Cable stiffness EA, N: absent (inextensible) and a soft steel rope.
STIFFNESSES = [None, 1e6]
REAL_CABLES = [f"{c}{n}" for c in ("L0_", "stretch") for n in range(1, 5)] + ["f_min"]


def robot_json(stiffness):
    return None if stiffness is None else json.dumps({"cable_stiffness": stiffness})


def reference(model, stiffness=None):
    rows = [{"t": 0.0, **dict(zip(INPUTS, values))} for _, values in POSES]
    return cli_batch(rows, model, robot_json(stiffness))


def c_records(model, stiffness=None):
    stdin = "".join(" ".join(repr(float(v)) for v in values) + "\n" for _, values in POSES)
    robot = robot_json(stiffness)
    arguments = [str(PROGRAM), model] + ([] if robot is None else [robot])
    run = subprocess.run(arguments, input=stdin, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    lines = [line for line in run.stdout.splitlines() if not line.startswith("#")]
    return list(csv.DictReader(io.StringIO("\n".join(lines))))


def assert_same_record(got, want, door, what):
    for name in SHARED:
        if name in HISTORY:
            continue
        assert close(float(got[name]), want[name]), f"{door}, {what}: {name} = {got[name]}, CLI {want[name]}"


@pytest.mark.parametrize("stiffness", STIFFNESSES)
@pytest.mark.parametrize("model", ["catenary", "straight"])
def test_c_abi_emits_the_batch_record(model, stiffness):
    want = reference(model, stiffness)
    got = c_records(model, stiffness)
    assert [k for k in got[0] if k not in ("status", "reason")] == SHARED
    for (what, _), g, w in zip(POSES, got, want):
        assert_same_record(g, w, "C ABI", what)
        # The kind of reason agrees; the binding constraints named after it may differ at
        # ties (Q on the midline is symmetric, and which cables bind first then depends
        # on the start point).
        assert g["reason"].split(":")[0] == w["reason"].split(":")[0], what
        assert g["status"] == ("-1" if what == POSES[UNDER_PULLEY][0] else "0"), what


def test_the_poses_show_every_case():
    want = reference("catenary")
    flags = [(r["feasible"], r["stable"], r["speed_exceeded"]) for r in want]
    assert flags == [(1, 1, 0), (1, 0, 0), (1, 1, 1), (1, 1, 0), (0, 0, 0), (0, 0, 0), (0, 0, 0)]
    assert want[1]["T1"] > 0 and want[1]["omega_d"] == 0, "unstable keeps its tensions, not its index"
    assert "midline point Q" in want[1]["reason"]
    assert "v_max" in want[2]["reason"] and want[2]["f_v"] == 0
    assert "directly under pulley 1" in want[UNDER_PULLEY]["reason"]


@pytest.mark.parametrize("model", ["catenary", "straight"])
def test_the_real_cable_columns_change_with_the_stiffness(model):
    """The doors are compared on columns that carry the stiffness: a feasible pose
    stretches its cables only when EA is set, and every door must pass EA through."""
    rigid, elastic = reference(model), reference(model, 1e6)
    for r, e in zip(rigid, elastic):
        if not r["feasible"]:
            assert all(r[name] == 0 for name in REAL_CABLES)
            continue
        for n in range(1, 5):
            assert r[f"stretch{n}"] == 0 and e[f"stretch{n}"] > 0
            assert e[f"L0_{n}"] < r[f"L0_{n}"]
        # Straight inextensible cables are rigid: f_min is 0 by convention (SPEC 12.5).
        assert (r["f_min"] == 0) == (model == "straight") and e["f_min"] > 0


@pytest.mark.parametrize("stiffness", STIFFNESSES)
@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("model", ["catenary", "straight"])
def test_fmu_emits_the_batch_record(unzipped, version, model, stiffness):
    want = reference(model, stiffness)
    for k, (what, values) in enumerate(POSES):
        fmu, md, _ = slave(unzipped, version, name=f"door{k}")
        if version == 2:
            fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        integer = fmu.setInteger if version == 2 else fmu.setInt32
        integer(vrs(md, "trajectory_source", "cable_model"), [0, 1 if model == "straight" else 2])
        set_real(fmu, version, vrs(md, *INPUTS), values)
        if stiffness is not None:
            set_real(fmu, version, vrs(md, "cable_stiffness"), [stiffness])
        try:
            fmu.exitInitializationMode()
            fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)
            refused = False
        except FMICallException:
            refused = True
        assert refused == (k == UNDER_PULLEY), what
        got = dict(zip(SHARED, get_real(fmu, version, vrs(md, *SHARED))))
        assert_same_record(got, want[k], f"FMI {version}", what)
        fmu.freeInstance()


# The speed limit along each pose's own path (docs/SPEC.md section 14.2): the moving
# poses above, a tight turn where a bound binds, and a margin that binds on the spiral.
SPEED_LIMIT = ["speed_limit", "speed_limit_binding", "speed_limit_cable"]
SPEED_POSES = [
    POSES[0][1],
    [50, 45, 22.2, 1, 0, 0, 0, 0, -9, 0, 0, 0],
    POSES[2][1],
    POSES[3][1],
    [30, 40, 12, 3, 0, 0, 0, 18, 0, 0, 0, 0],
    [40, 30, 10, 0, 0, 0, 0, 0, 0, 0, 0, 0],
]
MARGIN = json.dumps({"omega_min": 0.02})


def speed_reference(model):
    rows = [{"t": 0.0, **dict(zip(INPUTS, values))} for values in SPEED_POSES]
    return cli_batch(rows, model, MARGIN, extra=["--speed-limit"])


def test_the_speed_poses_show_every_binding():
    codes = [r["speed_limit_binding"] for r in speed_reference("catenary")]
    # Margin on the spiral, Q infeasible (so at rest too), margin over v_max, a cable
    # bound (the sag limit) in a turn of radius 0.5 m, not computed at rest.
    assert codes == [2, 7, 2, 2, 5, 0], codes


@pytest.mark.parametrize("model", ["catenary", "straight"])
def test_c_abi_gives_the_batch_speed_limit(model):
    want = speed_reference(model)
    stdin = "".join(" ".join(repr(float(v)) for v in values) + "\n" for values in SPEED_POSES)
    run = subprocess.run([str(PROGRAM), model, MARGIN, "speed-limit"], input=stdin, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    lines = [line for line in run.stdout.splitlines() if not line.startswith("#")]
    got = list(csv.DictReader(io.StringIO("\n".join(lines))))
    for k, (g, w) in enumerate(zip(got, want)):
        for name in SPEED_LIMIT + ["margin", "within_margin"]:
            assert float(g[name]) == w[name], f"pose {k}: {name} C {g[name]}, CLI {w[name]}"


@pytest.mark.parametrize("version", [2, 3])
def test_fmu_gives_the_batch_speed_limit_only_when_asked(unzipped, version):
    want = speed_reference("catenary")
    for k, values in enumerate(SPEED_POSES):
        for asked in [False, True]:
            fmu, md, _ = slave(unzipped, version, name=f"speed{k}{asked}")
            if version == 2:
                fmu.setupExperiment(startTime=0.0)
            fmu.enterInitializationMode()
            integer = fmu.setInteger if version == 2 else fmu.setInt32
            integer(vrs(md, "trajectory_source"), [0])
            boolean = fmu.setBoolean
            boolean(vrs(md, "speed_limit_outputs"), [asked])
            set_real(fmu, version, vrs(md, *INPUTS), values)
            set_real(fmu, version, vrs(md, "omega_min"), [0.02])
            fmu.exitInitializationMode()
            fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)
            got = dict(zip(SPEED_LIMIT + ["margin"], get_real(fmu, version, vrs(md, *SPEED_LIMIT, "margin"))))
            assert close(got["margin"], want[k]["margin"]), k
            for name in SPEED_LIMIT:
                expected = want[k][name] if asked else 0.0
                assert got[name] == expected, f"FMI {version} pose {k} asked {asked}: {name} {got[name]}, CLI {expected}"
            fmu.freeInstance()
