"""Bad input: a `cablestab.InputError` (a ValueError) naming the field, never a crash."""

import math
import pickle

import numpy as np
import pytest

import cablestab

NAN = float("nan")


def raises_field(field, call, *args, **kwargs):
    with pytest.raises(cablestab.InputError) as error:
        call(*args, **kwargs)
    assert isinstance(error.value, ValueError)
    assert error.value.field == field, str(error.value)
    assert str(error.value).startswith(field + ": ")
    return str(error.value)


@pytest.mark.parametrize("column", range(12))
def test_nan_in_poses_is_refused_naming_row_and_column(column):
    poses = np.tile([28.5, 20.0, 10.0, 0, 0, 0, 0, 0, 0, 0, 0, 0], (5, 1)).astype(float)
    poses[3, column] = NAN
    name = cablestab.POSE_COLUMNS[column]
    raises_field(f"poses[3].{name}", cablestab.evaluate, None, poses)
    poses[3, column] = math.inf
    assert "inf" in raises_field(f"poses[3].{name}", cablestab.evaluate, None, poses)


@pytest.mark.parametrize("field", ["cable_density", "end_effector_mass", "tension_min", "gravity", "speed_max",
                                   "midline_top"])
def test_nan_in_robot_is_refused(field):
    raises_field(f"robot.{field}", cablestab.Robot, **{field: NAN})


def test_nan_in_nested_robot_fields():
    pulleys = [[0.0, 0.0, 23.0], [100.0, 0.0, 23.0], [100.0, 90.0, NAN], [0.0, 90.0, 23.0]]
    raises_field("robot.pulleys[2].z", cablestab.Robot, pulleys=np.array(pulleys))
    raises_field("robot.weights.q1", cablestab.Robot, weights={"p1": 0.5, "p2": 0.5, "q1": NAN, "q2": 0.5})


def test_nan_in_every_other_function():
    raises_field("pose.position.y", cablestab.pose, None, 28.5, NAN, 10.0)
    raises_field("pose.acceleration.z", cablestab.pose, None, 28.5, 20.0, 10.0, az=NAN)
    raises_field("span", cablestab.cable, NAN, 13.0, 1.8, horizontal_force=800.0)
    raises_field("weight", cablestab.cable, 100.0, 13.0, NAN, length=101.0)
    raises_field("grid.height", cablestab.workspace, None, NAN, nx=5, ny=5)
    raises_field("spiral.acceleration", cablestab.paper_study, accel=NAN, samples=11)
    data = np.ones((4, 3)) * np.arange(4)[:, None]
    data[2, 1] = NAN
    message = raises_field("comparison 1", cablestab.gra, data)
    assert "not a finite number" in message
    assert raises_field("reference", cablestab.gra, np.zeros((0, 3))) == "reference: is empty"
    constant = np.column_stack([np.arange(4.0), np.ones(4)])
    assert raises_field("comparison 1", cablestab.gra, constant).count("comparison 1") == 1


def test_bad_shapes_models_and_options():
    raises_field("poses", cablestab.evaluate, None, np.zeros((3, 10)))
    raises_field("poses", cablestab.evaluate, None, np.zeros(9))
    raises_field("poses", cablestab.evaluate, None, [["a"] * 9])
    raises_field("model", cablestab.evaluate, None, np.zeros((1, 9)), model="elastic")
    raises_field("threads", cablestab.evaluate, None, np.zeros((1, 9)), threads=0)
    raises_field("mode", cablestab.gra, np.eye(3) + 1, mode="other")
    raises_field("criteria", cablestab.gra, np.eye(3) + 1, mode="decision", criteria=["max"])
    raises_field("zeta", cablestab.gra, np.arange(12.0).reshape(4, 3) ** 2, zeta=2.0)
    raises_field("horizontal_force", cablestab.cable, 100.0, 13.0, 1.8)
    raises_field("length", cablestab.cable, 100.0, 13.0, 1.8, horizontal_force=800.0, length=101.0)


def test_bad_robots():
    message = raises_field("robot.tension_min", cablestab.Robot, tension_min=20000.0)
    assert "tension_max" in message
    assert "expected one of" in raises_field("robot.mass", cablestab.Robot, mass=50.0)
    raises_field("robot.pulleys", cablestab.Robot, pulleys=[[0, 0, 23]])
    raises_field("robot.cable_density", cablestab.Robot, cable_density="heavy")
    raises_field("robot.end_effector_mass", cablestab.evaluate, {"end_effector_mass": -1.0}, np.zeros((1, 9)))
    raises_field("robot", cablestab.evaluate, 42, np.zeros((1, 9)))


def test_robot_files(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("end_effector_mass = -5.0\n")
    raises_field("robot.end_effector_mass", cablestab.Robot.from_file, bad)
    typo = tmp_path / "typo.toml"
    typo.write_text("end_effector_masss = 5.0\n")
    assert "end_effector_masss" in raises_field(str(typo), cablestab.Robot.from_file, typo)
    missing = tmp_path / "missing.json"
    raises_field(str(missing), cablestab.Robot.from_file, missing)


def test_infeasible_robot_is_an_error_not_a_crash():
    # z_M cannot be found when the end-effector is far too heavy for T_max.
    message = raises_field("robot", cablestab.evaluate, {"end_effector_mass": 1.0e6},
                           np.zeros((1, 9)))
    assert "midline" in message


def test_robot_round_trips_through_dict_and_pickle():
    robot = cablestab.Robot({"end_effector_mass": 30.0}, cable_density=0.2, midline_top=19.5)
    fields = robot.to_dict()
    assert fields["end_effector_mass"] == 30.0 and fields["cable_density"] == 0.2
    assert fields["pulleys"][2] == [100.0, 90.0, 23.0]
    assert cablestab.Robot(fields) == robot
    assert pickle.loads(pickle.dumps(robot)) == robot
    assert robot != cablestab.Robot()
