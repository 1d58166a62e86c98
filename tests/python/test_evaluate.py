"""`evaluate` and `pose` against `cablestab batch` and `cablestab pose` on the same inputs."""

import csv

import numpy as np
import pandas as pd
import pytest

import cablestab
from conftest import plain

ROBOT_TOML = """
end_effector_mass = 60.0
cable_density = 0.25
tension_max = 9000.0
pulleys = [[0.0, 0.0, 25.0], [100.0, 0.0, 24.0], [100.0, 90.0, 25.0], [0.0, 90.0, 24.0]]
"""


def batch_csv(cli, tmp_path, poses, model, config=None):
    """Runs `cablestab batch` on `poses` and returns its rows as dicts of text."""
    source, target = tmp_path / "poses.csv", tmp_path / "out.csv"
    header = ["t"] + cablestab.POSE_COLUMNS[: poses.shape[1]]
    with open(source, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(header)
        for i, row in enumerate(poses):
            writer.writerow([i] + [repr(float(v)) for v in row])
    args = ["batch", "--input", source, "--output", target, "--model", model]
    if config is not None:
        args += ["--config", config]
    cli(*args)
    with open(target, newline="") as f:
        return list(csv.DictReader(f))


def assert_same_as_batch(result, rows):
    assert list(result) == [c[0] for c in cablestab.COLUMNS] + ["reason"]
    assert all(len(v) == len(rows) for v in result.values())
    for name, _, kind, _ in cablestab.COLUMNS:
        # An empty cell (a quantity that does not exist, docs/SPEC.md section 11) is
        # the arrays' 0.
        written = [r[name] or "0" for r in rows]
        if kind == "real":
            expected = np.array([float(v) for v in written])
            assert result[name].dtype == np.float64
            # Bit for bit: the CLI writes the shortest text that reads back exactly.
            assert np.array_equal(result[name].view(np.uint64), expected.view(np.uint64)), name
        else:
            expected = np.array([int(v) for v in written])
            assert result[name].dtype == (np.bool_ if kind == "flag" else np.int64), name
            assert np.array_equal(result[name].astype(np.int64), expected), name
    assert list(result["reason"]) == [r["reason"] for r in rows]


@pytest.mark.parametrize("model", ["catenary", "straight"])
def test_spiral_matches_batch_bit_for_bit(cli, tmp_path, spiral, model):
    _, poses, _ = spiral
    result = cablestab.evaluate(None, poses, model=model)
    assert_same_as_batch(result, batch_csv(cli, tmp_path, poses, model))
    assert result["feasible"].all() and result["stable"].all()


def test_robot_file_forces_and_bad_poses_match_batch(cli, tmp_path):
    config = tmp_path / "robot.toml"
    config.write_text(ROBOT_TOML)
    robot = cablestab.Robot.from_file(config)
    assert robot.to_dict()["end_effector_mass"] == 60.0
    rng = np.random.default_rng(7)
    n = 3000
    poses = np.zeros((n, 12))
    poses[:, 0] = rng.uniform(-5.0, 105.0, n)
    poses[:, 1] = rng.uniform(-5.0, 95.0, n)
    poses[:, 2] = rng.uniform(0.0, 24.0, n)
    poses[:, 3:6] = rng.normal(0.0, 4.0, (n, 3))
    poses[:, 6:9] = rng.normal(0.0, 0.5, (n, 3))
    poses[:, 9:12] = rng.normal(0.0, 50.0, (n, 3))
    poses[10, :3] = [0.0, 0.0, 10.0]  # under a pulley: not evaluated, kept with its reason
    result = cablestab.evaluate(robot, poses)
    rows = batch_csv(cli, tmp_path, poses, "catenary", config)
    assert_same_as_batch(result, rows)
    assert result["reason"][10].startswith("not evaluated")
    # The sample has every kind of row: feasible, infeasible, unstable, too fast.
    assert 0 < result["feasible"].sum() < n
    assert (result["feasible"] & ~result["stable"]).any()
    assert result["speed_exceeded"].any()


def test_elastic_robot_matches_batch(cli, tmp_path, spiral):
    """The paper's robot with EA = 2e5 N along the spiral: the record, winch lengths and
    stretches among it, as the CLI writes it."""
    config = tmp_path / "robot.toml"
    config.write_text("cable_stiffness = 2.0e5\n")
    robot = cablestab.Robot.from_file(config)
    assert robot.to_dict()["cable_stiffness"] == 2.0e5
    poses = spiral[1][::10]
    result = cablestab.evaluate(robot, poses)
    assert_same_as_batch(result, batch_csv(cli, tmp_path, poses, "catenary", config))
    assert result["feasible"].all()
    for i in range(1, 5):
        assert (result[f"stretch{i}"] > 0.0).all()
        assert (result[f"L0_{i}"] < result[f"L{i}"]).all()


def test_dataframe_in_and_out(spiral):
    times, poses, _ = spiral
    frame = pd.DataFrame(poses, columns=cablestab.POSE_COLUMNS[:9])
    frame.insert(0, "t", times)
    frame.index = frame.index + 100
    out = cablestab.evaluate(None, frame, frame=True)
    assert isinstance(out, pd.DataFrame)
    assert list(out.index) == list(frame.index)
    direct = cablestab.evaluate(None, poses)
    for name in direct:
        assert np.array_equal(out[name].to_numpy(), direct[name]), name
    with pytest.raises(cablestab.InputError) as error:
        cablestab.evaluate(None, frame.drop(columns=["vy"]))
    assert error.value.field == "poses" and "vy" in str(error.value)


def test_pose_matches_cli_pose_and_the_record(cli):
    args = dict(x=28.5, y=20.0, z=10.0, vx=1.5, vy=-0.5, vz=0.2, ax=0.1, ay=0.0, az=-0.2, fex=3.0, fey=0.0, fez=-10.0)
    flags = [f"--{k}={v}" for k, v in args.items()]
    for model in ["catenary", "straight"]:
        detail = cablestab.pose(None, **args, model=model, detail=True)
        assert plain(detail) == cli("pose", *flags, "--model", model, "--json", parse_json=True)
        record = cablestab.pose(None, **args, model=model)
        row = cablestab.evaluate(None, np.array([list(args.values())]), model=model)
        assert list(record) == list(row)
        for name, value in record.items():
            assert value == row[name][0], name
        assert record["T1"] == detail["distribution"]["cables"][0]["tension_effector"]
