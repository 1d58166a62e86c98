"""`simulate` is the plant FMU's Co-Simulation, bit for bit at the same steps: the
core's plant driven by the same winch lengths through fmpy (FMI 2.0 and 3.0), started
on a moving trajectory or at rest, with catenary cables and with straight ones that go
slack. `cargo xtask test` packs the FMUs around the dev library (the package's profile)
and passes their paths in CABLESTAB_PLANT_FMUS."""

import os

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

import cablestab
from conftest import ROOT

LENGTHS = ["L0_1", "L0_2", "L0_3", "L0_4"]
COMPARED = ["x", "y", "z", "vx", "vy", "vz", "T1", "T2", "T3", "T4", "TB1", "TB2", "TB3", "TB4",
            "slack1", "slack2", "slack3", "slack4", "energy"]


def plant_fmus():
    given = os.environ.get("CABLESTAB_PLANT_FMUS")
    if given:
        return given.split(os.pathsep)
    folder = ROOT / "target/python-fmu"
    return [str(folder / "CableRobotPlant.fmu"), str(folder / "CableRobotPlant-fmi3.fmu")]


@pytest.fixture(scope="module", params=plant_fmus(), ids=["fmi2", "fmi3"])
def fmu(request):
    path = request.param
    assert os.path.exists(path), f"{path}: packed by `cargo xtask test` (xtask/src/python.rs)"
    return extract(path), read_model_description(path), 3 if path.endswith("-fmi3.fmu") else 2


def co_simulation(fmu, times, lengths, parameters, at_rest, start=None):
    """Steps the FMU as `simulate` documents: each sample's lengths held over the step
    from it, the outputs read at every sample (after setting its lengths)."""
    directory, description, version = fmu
    refs = {v.name: v.valueReference for v in description.modelVariables}
    kind = FMU2Slave if version == 2 else FMU3Slave
    slave = kind(guid=description.guid, unzipDirectory=directory,
                 modelIdentifier=description.coSimulation.modelIdentifier, instanceName="plant")
    reals = slave.setReal if version == 2 else slave.setFloat64
    get = slave.getReal if version == 2 else slave.getFloat64
    slave.instantiate()
    if version == 2:
        slave.setupExperiment(startTime=float(times[0]))
    slave.enterInitializationMode()
    slave.setBoolean([refs["start_at_rest"]], [at_rest])
    if version == 2:
        slave.setInteger([refs["cable_model"]], [parameters.pop("cable_model")])
    else:
        slave.setInt32([refs["cable_model"]], [parameters.pop("cable_model")])
    for name, value in {**parameters, **(start or {})}.items():
        reals([refs[name]], [float(value)])
    reals([refs[n] for n in LENGTHS], [float(v) for v in lengths[0]])
    slave.exitInitializationMode()
    outputs = [refs[n] for n in COMPARED]
    rows = [get(outputs)]
    for k in range(1, len(times)):
        slave.doStep(currentCommunicationPoint=float(times[k - 1]), communicationStepSize=float(times[k] - times[k - 1]))
        reals([refs[n] for n in LENGTHS], [float(v) for v in lengths[k]])
        rows.append(get(outputs))
    slave.terminate()
    slave.freeInstance()
    return np.array(rows)


def assert_same_bits(fmu_rows, run):
    ours = run[COMPARED].to_numpy(dtype=float)
    differing = np.argwhere(fmu_rows != ours)
    assert len(differing) == 0, (f"{len(differing)} values differ, first at row {differing[0][0]} "
                                 f"({COMPARED[differing[0][1]]}): {fmu_rows[tuple(differing[0])]!r} "
                                 f"!= {ours[tuple(differing[0])]!r}")


@pytest.fixture(scope="module")
def spiral_lengths(spiral):
    """The first 1.2 s of the spiral (5000 samples over 10 s: 2 ms steps) and its winch
    lengths for EA = 1e6 N (the plant FMU's default robot)."""
    times, poses, _ = spiral
    robot = cablestab.Robot(cable_stiffness=1.0e6)
    return robot, poses[:601], cablestab.winch_lengths(robot, poses[:601], times[:601])


@pytest.mark.parametrize("damping,axial", [(1.0, 0.0), (0.0, 0.05)])
def test_simulate_is_the_fmu_on_the_spiral(fmu, spiral_lengths, damping, axial):
    robot, poses, table = spiral_lengths
    run = cablestab.simulate(robot, table, damping=damping, axial_damping_ratio=axial, tolerance=1e-8,
                             position=poses[0, :3], velocity=poses[0, 3:6])
    start = dict(zip(["x0", "y0", "z0", "vx0", "vy0", "vz0"], poses[0, :6]))
    rows = co_simulation(fmu, table["time"].to_numpy(), table[LENGTHS].to_numpy(),
                         {"cable_model": 2, "damping": damping, "axial_damping_ratio": axial, "tolerance": 1e-8},
                         False, start)
    assert_same_bits(rows, run)
    assert np.ptp(run["x"]) > 1.0  # it moved


def test_simulate_is_the_fmu_with_straight_cables_going_slack(fmu):
    """From rest, cable 1 paid out by 2 m in 1 s: it goes slack (events), the robot swings."""
    robot = cablestab.Robot(cable_stiffness=1.0e6)
    record = cablestab.evaluate(robot, np.array([[40.0, 35.0, 12.0, 0, 0, 0, 0, 0, 0]]), "straight")
    held = np.array([record[n][0] for n in LENGTHS])
    times = np.linspace(0.0, 1.5, 301)
    lengths = np.tile(held, (len(times), 1))
    lengths[:, 0] += 2.0 * np.clip(times, 0.0, 1.0)
    run = cablestab.simulate(robot, lengths, times, "straight", damping=5.0, position=[40.0, 35.0, 12.0])
    rows = co_simulation(fmu, times, lengths, {"cable_model": 1, "damping": 5.0}, False,
                         {"x0": 40.0, "y0": 35.0, "z0": 12.0})
    assert_same_bits(rows, run)
    assert run["slack1"].any() and run["events"].sum() >= 1


def test_simulate_from_rest_is_the_fmu_started_at_rest(fmu):
    """Started at rest on the first lengths (forward statics from the same guess, the
    FMU's x0, y0, z0, here the default 28.5, 20, 10)."""
    robot = cablestab.Robot(cable_stiffness=1.0e6)
    record = cablestab.evaluate(robot, np.array([[28.5, 20.0, 10.0, 0, 0, 0, 0, 0, 0]]))
    held = np.array([record[n][0] for n in LENGTHS])
    times = np.linspace(0.0, 0.5, 51)
    lengths = held - 0.01 * np.outer(times, [1.0, -1.0, 1.0, -1.0])
    run = cablestab.simulate(robot, lengths, times, guess=[28.5, 20.0, 10.0])
    rows = co_simulation(fmu, times, lengths, {"cable_model": 2}, True)
    assert_same_bits(rows, run)
    assert abs(run["x"].iloc[0] - 28.5) < 1e-6
