"""Safe speed from Python: `speed_limit`, `workspace(quantity=, velocity=)` and `plan`
give the CLI's numbers bit for bit (`batch --speed-limit`, `pose --direction`, `map`,
`plan`), and every bad input is an InputError naming its field."""

import csv
import json

import numpy as np
import pytest

import cablestab

MOTION = ["x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"]


def write_poses(path, poses, times=None):
    """An (N, 9) array as `batch`'s input CSV, every number in its shortest exact form."""
    times = np.arange(len(poses), dtype=float) if times is None else times
    rows = [",".join(repr(float(v)) for v in (t, *p)) for t, p in zip(times, poses)]
    path.write_text("t," + ",".join(MOTION) + "\n" + "\n".join(rows) + "\n")


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def moving_poses(spiral):
    """Every 50th pose of the spiral, one at rest, one fast through a corner of the
    frame (a cable binds) and one at 9 m/s (v_max of the robot is 10 m/s)."""
    _, poses, _ = spiral
    picked = poses[::50].copy()
    extra = np.array([
        [40.0, 30.0, 10.0, 0, 0, 0, 0, 0, 0],
        [8.0, 6.0, 18.0, 2.0, 1.0, 0.5, 0.3, -0.2, 0.1],
        [50.0, 45.0, 12.0, 9.0, 0.0, 0.0, 0.0, 1.5, 0.0],
    ])
    return np.vstack([picked, extra])


def test_speed_limit_is_batch_s_bit_for_bit(cli, tmp_path, moving_poses):
    source, target = tmp_path / "poses.csv", tmp_path / "limits.csv"
    write_poses(source, moving_poses)
    cli("batch", "--input", source, "--output", target, "--speed-limit")
    rows = read_csv(target)
    result = cablestab.speed_limit(None, moving_poses, binding=True)
    assert list(result["speed_limit"]) == [float(r["speed_limit"]) for r in rows]
    assert list(result["speed_limit_binding"]) == [int(r["speed_limit_binding"]) for r in rows]
    assert list(result["speed_limit_cable"]) == [int(r["speed_limit_cable"]) for r in rows]
    assert list(cablestab.speed_limit(None, moving_poses)) == list(result["speed_limit"])
    # The pose at rest has no direction: not computed, as batch writes it.
    rest = len(moving_poses) - 3
    assert result["speed_limit_binding"][rest] == 0 and result["binding"][rest].startswith("not computed")
    assert "speed limit not computed" in rows[rest]["reason"]
    # Several bindings occur, and their texts agree with the codes.
    codes = set(result["speed_limit_binding"])
    assert {0, 1} < codes and len(codes) >= 3, codes
    for code, text in zip(result["speed_limit_binding"], result["binding"]):
        assert (code == 1) == (text == "v_max"), (code, text)
        assert (code == 2) == text.startswith("margin"), (code, text)
    assert np.isfinite(result["speed_limit"]).all() and (result["speed_limit"] <= 10.0).all()


@pytest.mark.parametrize("threads", [1, 2])
def test_speed_limit_does_not_depend_on_the_threads(moving_poses, threads):
    assert list(cablestab.speed_limit(None, moving_poses, threads=threads)) == list(
        cablestab.speed_limit(None, moving_poses))


def test_speed_limit_along_given_directions_is_pose_direction_s(cli):
    cases = [
        ([40.0, 30.0, 10.0], [1.0, 0.5, 0.0], 0.3, [0.0, 0.0, 0.01]),
        ([20.0, 15.0, 16.0], [0.0, 0.0, 1.0], -0.5, [0.02, 0.0, 0.0]),
        ([85.0, 70.0, 17.0], [1e-300, 2e-300, 0.0], 0.0, [0.0, 0.0, 0.0]),
        ([50.0, 45.0, 5.0], [3e200, -1e200, 1e200], 1.0, [0.0, 0.05, 0.0]),
    ]
    positions = np.array([c[0] for c in cases])
    directions = np.array([c[1] for c in cases])
    accelerations = np.array([c[2] for c in cases])
    curvatures = np.array([c[3] for c in cases])
    result = cablestab.speed_limit(None, positions, directions, accelerations, curvatures, binding=True)
    for k, (p, d, a, kappa) in enumerate(cases):
        report = cli("pose", "--x", p[0], "--y", p[1], "--z", p[2], "--direction", ",".join(map(repr, d)),
                     "--accel-along", a, "--curvature", ",".join(map(repr, kappa)), "--json", parse_json=True)
        assert result["speed_limit"][k] == report["speed_limit"]["speed"], k
    # One direction for every pose is broadcast; its length does not matter.
    assert list(cablestab.speed_limit(None, positions, [2.0, 1.0, 0.0])) == list(
        cablestab.speed_limit(None, positions, np.tile([1.0, 0.5, 0.0], (4, 1))))


def test_a_faster_margin_never_raises_the_speed_limit(moving_poses):
    """Metamorphic: a higher omega_min keeps fewer speeds, so v* never grows."""
    loose = cablestab.speed_limit(None, moving_poses)
    tight = cablestab.speed_limit({"omega_min": 0.05}, moving_poses)
    assert (tight <= loose).all() and (tight < loose).any()


@pytest.mark.parametrize("quantity", ["omega_s", "omega_d", "margin", "speed_limit", "max_tension", "f_min"])
def test_workspace_is_map_s_bit_for_bit(cli, quantity):
    args = ["--z", 10, "--nx", 9, "--ny", 7, "--quantity", quantity, "--omega-min", 0.02]
    map_json = cli("map", *args, "--vx", 3.0, "--vy", -1.0, "--vz", 0.5, "--json", parse_json=True)
    robot = cablestab.Robot(omega_min=0.02)
    result = cablestab.workspace(robot, 10, 9, 7, quantity=quantity, velocity=[3.0, -1.0, 0.5])
    cells = map_json["cells"]
    for name in ["feasible", "stable", "within_margin", "omega_s", quantity]:
        assert result[name].ravel().tolist() == [c[name] for c in cells], name
    assert result["x"].tolist() == sorted({c["x"] for c in cells})
    assert result["stable"].any() and not result["within_margin"].all()


def test_workspace_at_a_speed_along_a_direction_is_map_s(cli):
    map_json = cli("map", "--z", 12, "--nx", 6, "--ny", 5, "--quantity", "speed_limit", "--speed", 4,
                   "--direction", "0,2,1", "--json", parse_json=True)
    result = cablestab.workspace(None, 12, 6, 5, quantity="speed_limit", speed=4.0, direction=(0, 2, 1))
    assert result["speed_limit"].ravel().tolist() == [c["speed_limit"] for c in map_json["cells"]]
    # At rest the dynamic index is the static one, the margin omega_d - 0.
    rest = cablestab.workspace(None, 12, 6, 5, quantity="margin")
    assert (rest["margin"] == rest["omega_s"]).all()


def plan_files(cli, tmp_path, *args):
    out = tmp_path / "plan"
    summary = cli("plan", *args, "--output", out, "--json", parse_json=True)
    return summary, {name: read_csv(out / f"{name}.csv") for name in ["plan", "profile", "winches"]}


def assert_plan_matches(frame, summary, files):
    assert frame.attrs["duration"] == summary["duration"]
    assert frame.attrs["evaluations"] == summary["evaluations"]
    assert json.loads(json.dumps(frame.attrs["segments"])) == summary["segments"]
    for name in frame.columns:
        assert frame[name].tolist() == [float(r[name]) for r in files["plan"]], name
    profile = frame.attrs["profile"]
    for name in ["s", "t", "x", "y", "z", "speed", "speed_limit"]:
        assert profile[name].tolist() == [float(r[name]) for r in files["profile"]], name
    for name in ["phase", "limit"]:
        assert profile[name].astype(str).tolist() == [r[name] for r in files["profile"]], name
    winches = frame.attrs["winches"]
    for name in ["time", "L0_1", "L0_2", "L0_3", "L0_4"]:
        assert winches[name].tolist() == [float(r[name]) for r in files["winches"]], name


def test_the_plan_of_the_spiral_is_the_cli_s_bit_for_bit(cli, tmp_path):
    summary, files = plan_files(cli, tmp_path, "--spiral", "--a-max", 1.5, "--points", 40,
                                "--cable-stiffness", 1e6, "--omega-min", 0.01)
    frame = cablestab.plan(None, "spiral", 1.5, points=40, cable_stiffness=1e6, omega_min=0.01)
    assert_plan_matches(frame, summary, files)
    assert list(frame.columns) == ["t"] + MOTION
    assert frame["t"].iloc[0] == 0.0 and frame["t"].iloc[-1] == frame.attrs["duration"]


def test_a_polyline_plan_with_every_option_is_the_cli_s(cli, tmp_path):
    waypoints = np.array([[20.0, 20.0, 10.0], [60.0, 30.0, 12.0], [70.0, 60.0, 8.0]])
    path = tmp_path / "path.csv"
    path.write_text("x,y,z\n" + "\n".join(",".join(repr(float(v)) for v in p) for p in waypoints) + "\n")
    summary, files = plan_files(cli, tmp_path, "--path", path, "--curve", "polyline", "--a-max", 0.8,
                                "--v-max", 4, "--start-speed", 0.5, "--end-speed", 0.25, "--points", 30,
                                "--per-interval", 3, "--model", "straight")
    frame = cablestab.plan({}, waypoints, 0.8, v_max=4, start_speed=0.5, end_speed=0.25, points=30,
                           per_interval=3, curve="polyline", model="straight")
    assert_plan_matches(frame, summary, files)
    # A DataFrame of waypoints is read by its columns.
    import pandas as pd

    again = cablestab.plan({}, pd.DataFrame(waypoints[:, ::-1], columns=["z", "y", "x"]), 0.8, v_max=4,
                           start_speed=0.5, end_speed=0.25, points=30, per_interval=3, curve="polyline",
                           model="straight", winches=False)
    assert again.equals(frame) and "winches" not in again.attrs


def test_a_jerk_bounded_plan_is_the_cli_s_bit_for_bit(cli, tmp_path):
    summary, files = plan_files(cli, tmp_path, "--spiral", "--a-max", 3, "--v-max", 5, "--j-max", 2,
                                "--points", 60)
    frame = cablestab.plan(None, "spiral", 3.0, v_max=5.0, jerk_max=2.0, points=60)
    assert_plan_matches(frame, summary, files)
    assert frame.attrs["jerk"] == summary["jerk"]
    assert frame.attrs["jerk"]["largest_jerk"] <= 2.0
    unbounded = cablestab.plan(None, "spiral", 3.0, v_max=5.0, points=60, winches=False)
    assert "jerk" not in unbounded.attrs
    assert frame.attrs["duration"] >= unbounded.attrs["duration"]


def test_the_plan_re_checked_by_evaluate_keeps_the_margin():
    frame = cablestab.plan(None, "spiral", 1.0, points=30, omega_min=0.02, per_interval=4, winches=False)
    record = cablestab.evaluate({"omega_min": 0.02}, frame[MOTION].to_numpy())
    assert record["feasible"].all() and record["stable"].all()
    assert record["omega_d"].min() >= 0.02 - 1e-6


BAD_PLANS = [
    ({"a_max": 0.0}, "a_max"),
    ({"a_max": -1.0}, "a_max"),
    ({"a_max": float("nan")}, "a_max"),
    ({"omega_min": 1.0}, "omega_min"),
    ({"omega_min": -0.1}, "omega_min"),
    ({"v_max": 50.0}, "v_max"),
    ({"start_speed": -1.0}, "start_speed"),
    ({"jerk_max": 0.0}, "jerk_max"),
    ({"jerk_max": -1e-300}, "jerk_max"),
    ({"jerk_max": float("inf")}, "jerk_max"),
    ({"jerk_max": float("nan")}, "jerk_max"),
    ({"points": 1}, "points"),
    ({"points": 2.5}, "points"),
    ({"per_interval": 0}, "per_interval"),
    ({"curve": "bezier"}, "curve"),
    ({"model": "rope"}, "model"),
    ({"curve": 1}, "curve"),
    ({"a_max": True}, "a_max"),
    ({"path": [[20.0, 20.0, 10.0]]}, "path"),
    ({"path": [[20.0, 20.0, 10.0], [20.0, 20.0, 10.0]]}, "path[1]"),
    ({"path": [[20.0, 20.0, 10.0], [30.0, float("nan"), 10.0]]}, "path[1].y"),
    ({"path": [[20.0, 20.0, 10.0], [30.0, 20.0, 30.0]]}, "path[1]"),
    ({"path": [[20.0, 20.0], [30.0, 20.0]]}, "path"),
    ({"path": [["a", "b", "c"], ["d", "e", "f"]]}, "path"),
    ({"path": "circle"}, "path"),
]


@pytest.mark.parametrize("change,field", BAD_PLANS, ids=[f for _, f in BAD_PLANS])
def test_bad_plans_name_their_field(change, field):
    arguments = {"path": [[20.0, 20.0, 10.0], [60.0, 30.0, 12.0]], "a_max": 1.0, "points": 10, **change}
    path, a_max = arguments.pop("path"), arguments.pop("a_max")
    with pytest.raises(cablestab.InputError) as error:
        cablestab.plan(None, path, a_max, **arguments)
    assert error.value.field == field, str(error.value)


def test_a_path_that_fails_at_rest_names_its_first_failing_point():
    # Near a pulley's corner, below r_max only with slack cables: infeasible at rest.
    with pytest.raises(cablestab.InputError) as error:
        cablestab.plan({"tension_max": 600.0}, [[20.0, 20.0, 10.0], [50.0, 45.0, 10.0]], 1.0, points=10)
    assert error.value.field == "path"
    assert "path point" in str(error.value) and "fails at rest" in str(error.value)


BAD_LIMITS = [
    ({"poses": np.full((2, 9), np.nan)}, "poses[0].x"),
    ({"poses": np.zeros((0, 9))}, "poses"),
    ({"poses": np.zeros((3, 5))}, "poses"),
    ({"poses": np.array([["a"] * 9])}, "poses"),
    ({"directions": [[1.0, 0.0]] * 2}, "directions"),
    ({"directions": [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]}, "directions[0]"),
    ({"directions": [[1.0, np.inf, 0.0], [1.0, 0.0, 0.0]]}, "directions[0]"),
    ({"directions": [1.0, 0.0, 0.0], "accelerations": [0.0, np.nan]}, "accelerations[1]"),
    ({"directions": [1.0, 0.0, 0.0], "accelerations": [0.0, 1.0, 2.0]}, "accelerations"),
    ({"directions": [1.0, 0.0, 0.0], "curvatures": [[0.0, 0.0, np.nan]] * 2}, "curvatures[0]"),
    ({"accelerations": 1.0}, "accelerations"),
    ({"curvatures": [0.0, 0.0, 0.1]}, "curvatures"),
    ({"directions": [True, False, False]}, "directions"),
    ({"model": "rope"}, "model"),
    ({"model": None}, "model"),
    ({"threads": 0}, "threads"),
]


@pytest.mark.parametrize("change,field", BAD_LIMITS, ids=[f for _, f in BAD_LIMITS])
def test_bad_speed_limits_name_their_field(change, field):
    arguments = {"poses": np.array([[40.0, 30.0, 10.0, 1.0, 0, 0, 0, 0, 0]] * 2), **change}
    poses = arguments.pop("poses")
    with pytest.raises(cablestab.InputError) as error:
        cablestab.speed_limit(None, poses, **arguments)
    assert error.value.field == field, str(error.value)


BAD_MAPS = [
    ({"quantity": "speed"}, "quantity"),
    ({"quantity": 3}, "quantity"),
    ({"speed": True, "direction": [1, 0, 0]}, "speed"),
    ({"velocity": "abc"}, "velocity[0]"),
    ({"quantity": "speed_limit"}, "direction"),
    ({"velocity": [np.nan, 0.0, 0.0]}, "velocity[0]"),
    ({"velocity": [1e30, 0.0, 0.0]}, "velocity[0]"),
    ({"velocity": [1.0, 0.0]}, "velocity"),
    ({"speed": 2.0}, "direction"),
    ({"speed": -2.0, "direction": [1, 0, 0]}, "speed"),
    ({"speed": 2.0, "direction": [0, 0, 0]}, "direction"),
    ({"speed": 2.0, "direction": [1, 0, 0], "velocity": [1, 0, 0]}, "speed"),
    ({"quantity": "speed_limit", "direction": [0, 0, 0]}, "direction"),
    ({"quantity": "f_min", "model": "straight"}, "quantity"),
]


@pytest.mark.parametrize("change,field", BAD_MAPS, ids=[f for _, f in BAD_MAPS])
def test_bad_maps_name_their_field(change, field):
    with pytest.raises(cablestab.InputError) as error:
        cablestab.workspace(None, 10.0, 4, 3, **change)
    assert error.value.field == field, str(error.value)
