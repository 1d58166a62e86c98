"""Design sweeps from a spec: any robot field, serial and on a real `distributed`
scheduler with worker processes (the same bits), ranked, and a clean shutdown."""

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

import cablestab
from cablestab import sweep
from conftest import ROOT

SPEC = {
    "base": {"tension_max": 12000.0},
    "grid": {
        "pulley_height": [14.0, 24.0],
        "end_effector_mass": [10.0, 90.0],
        "cable_stiffness": [2.0e5, None],
        "frame_x": [80.0],
        "weights.p1": [0.5],
    },
    "workspace": {"z": 12.0, "nx": 13, "ny": 11},
    "rank": {"objective": "omega_s_median", "best": 3},
}


def test_a_spec_varies_any_field_and_a_row_is_its_robot_s_evaluate():
    grid = sweep.designs(SPEC)
    assert len(grid) == 8 and grid[1] == {"pulley_height": 14.0, "end_effector_mass": 10.0,
                                          "cable_stiffness": None, "frame_x": 80.0, "weights.p1": 0.5}
    fields = sweep.robot_fields(SPEC["base"], grid[0])
    # The frame is 80 m long along x now, every pulley at 14 m, the base's T_max kept.
    assert [p[0] for p in fields["pulleys"]] == [0.0, 80.0, 80.0, 0.0]
    assert {p[2] for p in fields["pulleys"]} == {14.0}
    assert fields["tension_max"] == 12000.0 and fields["cable_stiffness"] == 2.0e5
    robot = cablestab.Robot(fields)
    row = sweep.summarise(SPEC["base"], grid[0], sweep.load_spec(SPEC)["workspace"])
    record = cablestab.evaluate(robot, sweep.plane_poses(robot, 12.0, 13, 11))
    assert row["stable_fraction"] == record["stable"].mean()
    assert row["omega_s_min"] == record["omega_s"][record["stable"]].min()
    assert row["tension_max"] == np.column_stack([record[f"TB{i}"] for i in range(1, 5)]).max()


def test_the_serial_table_ranks_by_the_objective():
    frame = sweep.run_serial(SPEC)
    assert list(frame.columns) == list(SPEC["grid"]) + sweep.METRICS
    assert len(frame) == 8 and (frame["poses"] == 13 * 11).all()
    assert frame["stable_fraction"].nunique() >= 2
    assert (frame["stable_fraction"] <= frame["feasible_fraction"]).all()
    best = sweep.best(frame, SPEC)
    assert len(best) == 3
    ranked = frame["omega_s_median"].dropna().sort_values(ascending=False)
    assert list(best["omega_s_median"]) == list(ranked.head(3))
    # The extensible cables move the results: EA is in the grid for a reason.
    stiff, elastic = frame[frame["cable_stiffness"].isna()], frame[frame["cable_stiffness"].notna()]
    assert not np.array_equal(stiff["omega_s_median"].to_numpy(), elastic["omega_s_median"].to_numpy())


def test_a_real_scheduler_with_worker_processes_gives_the_serial_bits():
    """A `distributed` scheduler and two nanny worker processes (not threads): the
    table it gathers equals the serial one bit for bit."""
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            pids = client.run(lambda: __import__("os").getpid())
            assert len(set(pids.values())) == 2 and __import__("os").getpid() not in pids.values()
            distributed = sweep.run_on(client, SPEC)
    serial = sweep.run_serial(SPEC)
    pd.testing.assert_frame_equal(distributed, serial)
    for name in sweep.METRICS:
        a = distributed[name].to_numpy(dtype=float, na_value=np.nan)
        b = serial[name].to_numpy(dtype=float, na_value=np.nan)
        assert np.array_equal(a.view(np.uint64), b.view(np.uint64)), name


@pytest.mark.parametrize("spec,field", [
    ({"grid": {"mass": [1.0]}}, "sweep.grid.mass"),
    ({"grid": {"weights.p9": [0.1]}}, "sweep.grid.weights.p9"),
    ({"grid": {"tension_min": 5.0}}, "sweep.grid.tension_min"),
    ({"grid": {"tension_min": []}}, "sweep.grid.tension_min"),
    ({"grids": {}}, "sweep.grids"),
    ({"workspace": {"height": 3.0}}, "sweep.workspace.height"),
    ({"rank": {"objective": "speed"}}, "sweep.rank.objective"),
    ({"rank": {"sense": "up"}}, "sweep.rank.sense"),
    ({"rank": {"best": 0}}, "sweep.rank.best"),
    ({"grid": {"tension_min": [20000.0]}}, "robot.tension_min"),
])
def test_a_bad_spec_names_its_field(spec, field):
    with pytest.raises(cablestab.InputError) as error:
        sweep.run_serial(spec)
    assert error.value.field == field, str(error.value)


def test_the_example_runs_a_toml_spec_on_a_local_cluster_and_shuts_it_down_cleanly(tmp_path):
    spec = tmp_path / "sweep.toml"
    spec.write_text("""
[grid]
pulley_height = [14.0, 24.0]
end_effector_mass = [10.0, 90.0]
cable_density = [0.1, 0.5]

[workspace]
z = 12.0
nx = 13
ny = 11
""")
    done = subprocess.run([sys.executable, str(ROOT / "examples/design_sweep.py"), "--spec", str(spec),
                           "--workers", "2", "--compare-serial", "--out", str(tmp_path)],
                          capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "same result: True" in done.stdout
    assert "The 5 best robots of 8 by stable_fraction (largest first):" in done.stdout
    for noise in ["CommClosedError", "Traceback", "still alive", "killing"]:
        assert noise not in done.stderr, done.stderr
    frame = pd.read_parquet(tmp_path / "sweep.parquet")
    best = pd.read_parquet(tmp_path / "best.parquet")
    assert len(frame) == 8 and len(best) == 5
    pd.testing.assert_frame_equal(best.reset_index(drop=True), sweep.best(frame, sweep.load_spec(spec))
                                  .reset_index(drop=True))
    assert (tmp_path / "sweep.png").stat().st_size > 10_000
    assert frame["omega_s_min"].isna().sum() == (frame["stable_fraction"] == 0).sum() == 1
