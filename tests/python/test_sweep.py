"""examples/design_sweep.py on a 2-worker LocalCluster gives the serial result."""

import importlib.util
import sys

import numpy as np
import pandas as pd

from conftest import ROOT


def load_example():
    spec = importlib.util.spec_from_file_location("design_sweep", ROOT / "examples/design_sweep.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["design_sweep"] = module
    spec.loader.exec_module(module)
    return module


def test_sweep_on_a_local_cluster_equals_the_serial_sweep(tmp_path, capsys):
    sweep = load_example()
    args = ["--heights", "14,24", "--masses", "10,90", "--densities", "0.1,0.5", "--z", "12",
            "--nx", "13", "--ny", "11", "--workers", "2", "--compare-serial", "--out", str(tmp_path)]
    sweep.main(args)
    printed = capsys.readouterr().out
    assert "same result: True" in printed
    frame = pd.read_parquet(tmp_path / "sweep.parquet")
    assert (tmp_path / "sweep.png").stat().st_size > 10_000
    grid = sweep.designs([14, 24], [10, 90], [0.1, 0.5])
    serial = sweep.sweep_serial(grid, 12.0, 13, 11)
    pd.testing.assert_frame_equal(frame, serial)
    assert list(frame.columns) == sweep.DESIGN + sweep.METRICS
    assert len(frame) == 8 and (frame["poses"] == 13 * 11).all()
    # The metrics move with the design, and a design with no stable pose has no statistics.
    assert frame["stable_fraction"].nunique() > 3
    assert frame["omega_s_min"].isna().sum() == (frame["stable_fraction"] == 0).sum() == 1
    assert (frame["stable_fraction"] <= frame["feasible_fraction"]).all()
    stable = frame["stable_fraction"] > 0
    assert (frame.loc[stable, "omega_s_min"] <= frame.loc[stable, "omega_s_median"]).all()


def test_one_robot_row_is_its_evaluate():
    sweep = load_example()
    import cablestab

    design = {"pulley_height": 20.0, "end_effector_mass": 35.0, "cable_density": 0.2}
    row = sweep.summarise(design, 9.0, 9, 7)
    robot = sweep.robot_of(design)
    assert robot.to_dict()["pulleys"][1] == [100.0, 0.0, 20.0]
    record = cablestab.evaluate(robot, sweep.plane_poses(robot, 9.0, 9, 7))
    assert row["stable_fraction"] == record["stable"].mean()
    assert row["omega_s_min"] == record["omega_s"][record["stable"]].min()
    tb = np.column_stack([record[f"TB{i}"] for i in range(1, 5)])
    assert row["tension_max"] == tb.max()
