"""The plant from Python: driven by the winch lengths of the spiral, it follows the
spiral within the figure docs/fmu.md states; bad tables are named."""

import numpy as np
import pytest

import cablestab

# docs/fmu.md: "The end-effector stays within 2.5 cm of the spiral over the 10 s
# (0.7 cm with `damping 0`)".
TRACKING = 0.025
TRACKING_UNDAMPED = 0.01


@pytest.fixture(scope="module")
def spiral_run(cli, tmp_path_factory):
    """The first 2 s of the spiral every 1 ms and its winch lengths (the plant FMU's
    default robot: EA = 1e6 N)."""
    path = tmp_path_factory.mktemp("plant") / "spiral.csv"
    cli("spiral", "--samples", 10001, "--output", path)
    data = np.genfromtxt(path, delimiter=",", names=True)[:2001]
    poses = np.column_stack([data[c] for c in cablestab.MOTION_COLUMNS])
    robot = cablestab.Robot(cable_stiffness=1.0e6)
    return robot, poses, cablestab.winch_lengths(robot, poses, data["t"])


@pytest.mark.parametrize("damping,bound", [(1.0, TRACKING), (0.0, TRACKING_UNDAMPED)])
def test_the_plant_follows_the_spiral_on_its_winch_lengths(spiral_run, damping, bound):
    robot, poses, lengths = spiral_run
    run = cablestab.simulate(robot, lengths, damping=damping, position=poses[0, :3], velocity=poses[0, 3:6])
    assert list(run["time"]) == list(lengths["time"])
    error = np.linalg.norm(run[["x", "y", "z"]].to_numpy() - poses[:, :3], axis=1)
    assert error.max() < bound, error.max()
    assert error[1:].max() > 0.0
    # Catenary cables always pull: no cable goes slack on the spiral.
    assert not run[[f"slack{i}" for i in range(1, 5)]].to_numpy().any() and (run["events"] == 0).all()
    assert (run[["T1", "T2", "T3", "T4"]].to_numpy() > 0).all()
    assert np.isfinite(run["energy"]).all()


def test_undamped_energy_is_conserved_at_rest():
    """Held lengths from the rest state: the plant stays at rest and keeps its energy."""
    robot = cablestab.Robot(cable_stiffness=1.0e6)
    record = cablestab.evaluate(robot, np.array([[40.0, 50.0, 12.0, 0, 0, 0, 0, 0, 0]]))
    lengths = np.tile([record[f"L0_{i}"][0] for i in range(1, 5)], (101, 1))
    run = cablestab.simulate(robot, lengths, np.linspace(0.0, 1.0, 101), damping=0.0)
    start = run.loc[0, ["x", "y", "z"]].to_numpy(dtype=float)
    assert np.allclose(start, [40.0, 50.0, 12.0], atol=1e-6)
    drift = np.abs(run[["x", "y", "z"]].to_numpy() - start).max()
    assert drift < 1e-6, drift
    assert np.ptp(run["energy"]) <= 1e-9 * abs(run["energy"].iloc[0]) + 1e-6


def test_bad_plant_tables_are_named():
    lengths = np.tile([60.0, 70.0, 80.0, 70.0], (5, 1))
    times = np.arange(5.0)
    with pytest.raises(cablestab.InputError) as error:
        cablestab.simulate(None, lengths, times)
    assert error.value.field == "robot.cable_stiffness"
    robot = cablestab.Robot(cable_stiffness=1.0e6)
    with pytest.raises(cablestab.InputError) as error:
        cablestab.simulate(robot, lengths[:, :3], times)
    assert error.value.field == "lengths"
    backwards = times.copy()
    backwards[3] = 1.0
    with pytest.raises(cablestab.InputError) as error:
        cablestab.simulate(robot, lengths, backwards, position=[40.0, 50.0, 12.0])
    assert error.value.field == "times[3]"
