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


def test_wrong_dtypes_shapes_and_no_rows():
    raises_field("poses", cablestab.evaluate, None, np.zeros((0, 9)))
    raises_field("poses", cablestab.evaluate, None, np.zeros((0, 12)))
    assert "complex" in raises_field("poses", cablestab.evaluate, None, np.zeros((2, 9), dtype=complex))
    assert "bool" in raises_field("poses", cablestab.evaluate, None, np.ones((2, 9), dtype=bool))
    raises_field("poses", cablestab.evaluate, None, [[1j] * 9])
    raises_field("poses", cablestab.evaluate, None, np.zeros((2, 3, 9)))
    raises_field("data", cablestab.gra, np.ones((4, 3), dtype=complex))
    # Integers are numbers: they are taken as float64.
    ints = cablestab.evaluate(None, np.array([[28, 20, 10, 0, 0, 0, 0, 0, 0]]), columns=["T1"])
    assert ints["T1"][0] == cablestab.evaluate(None, np.array([[28.0, 20, 10, 0, 0, 0, 0, 0, 0]]),
                                               columns=["T1"])["T1"][0]


def test_dataframe_columns_of_the_wrong_kind_are_named():
    import pandas as pd

    frame = pd.DataFrame(np.tile([28.0, 20.0, 10.0, 0, 0, 0, 0, 0, 0], (4, 1)), columns=cablestab.MOTION_COLUMNS)
    nullable = frame.astype("Int64")
    assert cablestab.evaluate(None, nullable, columns=["T1"])["T1"][0] == cablestab.evaluate(
        None, frame.astype(int), columns=["T1"])["T1"][0]
    nullable.loc[2, "vz"] = pd.NA
    assert "NA" in raises_field("poses[2].vz", cablestab.evaluate, None, nullable)
    floats = frame.astype("Float64")
    floats.loc[1, "x"] = pd.NA
    raises_field("poses[1].x", cablestab.evaluate, None, floats)
    raises_field("poses.y", cablestab.evaluate, None, frame.assign(y="20"))
    raises_field("poses.ax", cablestab.evaluate, None, frame.assign(ax=True))
    raises_field("poses.z", cablestab.evaluate, None, frame.assign(z=1j))
    raises_field("poses", cablestab.evaluate, None, frame.iloc[:0])


def test_unknown_or_repeated_columns_are_refused():
    poses = np.tile([28.5, 20.0, 10.0, 0, 0, 0, 0, 0, 0], (2, 1))
    assert "T9" in raises_field("columns", cablestab.evaluate, None, poses, columns=["T1", "T9"])
    raises_field("columns", cablestab.evaluate, None, poses, columns=["T1", "T1"])
    raises_field("columns", cablestab.evaluate, None, poses, columns=["reason", "T1", "reason"])
    raises_field("columns", cablestab.evaluate, None, poses, columns=[])
    raises_field("columns", cablestab.evaluate, None, poses, columns="T1")
    raises_field("columns", cablestab.evaluate, None, poses, columns=[1])


@pytest.mark.parametrize("value", [-1, 0, True, 2.0, "2", 10**30])
def test_bad_thread_counts_name_threads(value):
    raises_field("threads", cablestab.evaluate, None, np.zeros((1, 9)), threads=value)


def test_bad_grid_and_sample_counts_name_their_field():
    raises_field("grid.nx", cablestab.workspace, None, 10.0, nx=-1)
    raises_field("grid.ny", cablestab.workspace, None, 10.0, ny=True)
    raises_field("grid.nx", cablestab.workspace, None, 10.0, nx=10**30)
    raises_field("samples", cablestab.paper_study, samples=-1)
    raises_field("samples", cablestab.paper_study, samples=2.5)


def test_bools_are_not_numbers_in_a_robot():
    raises_field("robot.end_effector_mass", cablestab.Robot, end_effector_mass=True)
    raises_field("robot.midline_top", cablestab.Robot, midline_top=np.bool_(False))
    pulleys = [[0.0, 0.0, 23.0], [100.0, 0.0, 23.0], [100.0, 90.0, True], [0.0, 90.0, 23.0]]
    raises_field("robot.pulleys[2].z", cablestab.Robot, pulleys=pulleys)
    raises_field("robot.weights.q2", cablestab.Robot, weights={"p1": 0.5, "p2": 0.5, "q1": 0.5, "q2": True})
    raises_field("robot.cable_stiffness", cablestab.Robot, cable_stiffness=1e5j)


def test_a_robot_file_needs_a_toml_or_json_extension(tmp_path):
    assert "no extension" in raises_field("/dev/null", cablestab.Robot.from_file, "/dev/null")
    other = tmp_path / "robot.yaml"
    other.write_text("end_effector_mass: 5\n")
    assert ".yaml" in raises_field(str(other), cablestab.Robot.from_file, other)
    upper = tmp_path / "robot.TOML"
    upper.write_text("end_effector_mass = 5.0\n")
    assert cablestab.Robot.from_file(upper).to_dict()["end_effector_mass"] == 5.0


def test_a_result_too_large_for_memory_is_a_memory_error_not_a_crash():
    """10 million rows under a 1.5 GiB address space: the result (about 3.7 GB) cannot
    be allocated, and Python gets a MemoryError instead of an abort. The poses are a
    broadcast view, so they take no memory themselves; two threads keep the threads'
    own address space small on a machine with many cores."""
    import subprocess
    import sys

    code = """
import resource, numpy as np, cablestab
limit = 1536 * 2**20
resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
poses = np.broadcast_to(np.array([28.5, 20.0, 10.0, 0, 0, 0, 0, 0, 0]), (10**7, 9))
try:
    cablestab.evaluate(None, poses, threads=2)
except MemoryError as error:
    print("MemoryError:", error)
small = cablestab.evaluate(None, poses[:5000], columns=["T1"], threads=2)
print("after", small["T1"].shape)
"""
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "MemoryError: evaluate: the result of 10000000 poses" in done.stdout
    assert "after (5000,)" in done.stdout


def test_many_threads_asked_for_are_bounded_by_the_cores(spiral):
    """threads=10**6 runs on at most the machine's cores: the process never holds more
    threads than before plus the cores (sampled while the core computes)."""
    import os
    import threading

    _, poses, _ = spiral
    many = np.tile(poses, (4, 1))

    def count():
        return len(os.listdir("/proc/self/task"))

    before = count()
    seen = []
    worker = threading.Thread(target=lambda: seen.append(cablestab.evaluate(None, many, threads=10**6)))
    worker.start()
    peak = 0
    while worker.is_alive():
        peak = max(peak, count())
    worker.join()
    assert seen, "evaluate did not return"
    assert peak <= before + 1 + (os.cpu_count() or 1) + 1, (before, peak)
    serial = cablestab.evaluate(None, many, threads=1)
    assert np.array_equal(seen[0]["T1"], serial["T1"])
