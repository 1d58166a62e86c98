"""`paper_study`, `gra`, `cable` and `workspace` against the CLI on the same inputs."""

import numpy as np
import pandas as pd
import pytest

import cablestab
from conftest import plain


def test_paper_study_matches_cli_json(cli):
    study = cablestab.paper_study(accel=-0.3, duration=8.0, samples=201)
    assert isinstance(study["times"], np.ndarray) and study["positions"].shape == (201, 3)
    assert study["omega"].shape == (4, 201)
    assert study["tensions"][1]["series"].shape == (201, 4)
    expected = cli("study", "paper", "--accel", -0.3, "--duration", 8.0, "--samples", 201, "--json", parse_json=True)
    assert plain(study) == expected


def write_csv(path, names, columns):
    lines = [",".join(names)] + [",".join(repr(float(v)) for v in row) for row in zip(*columns)]
    path.write_text("\n".join(lines) + "\n")


def test_gra_sequences_matches_cli(cli, tmp_path):
    rng = np.random.default_rng(3)
    data = rng.uniform(0.0, 10.0, (40, 5))
    names = ["ref", "a", "b", "c", "d"]
    write_csv(tmp_path / "s.csv", names, data.T)
    for options, flags in [
        ({}, []),
        ({"zeta": 0.6, "normalise": "mean", "extremes": "per-sequence"},
         ["--zeta", 0.6, "--normalise", "mean", "--extremes", "per-sequence"]),
    ]:
        ours = cablestab.gra(pd.DataFrame(data, columns=names), **options)
        theirs = cli("gra", "--input", tmp_path / "s.csv", *flags, "--json", parse_json=True)
        assert ours["names"] == [i["name"] for i in theirs["items"]]
        assert ours["degrees"].tolist() == [i["degree"] for i in theirs["items"]]
        assert ours["ranks"].tolist() == [i["rank"] for i in theirs["items"]]


def test_gra_decision_matches_cli(cli, tmp_path):
    data = np.array([[3.0, 7.0, 1.5], [4.0, 2.0, 2.5], [1.0, 5.0, 0.5], [2.5, 6.0, 3.0]])
    write_csv(tmp_path / "d.csv", ["cost", "gain", "risk"], data.T)
    ours = cablestab.gra(data, mode="decision", criteria=["min", "max", "min"], weights=[1, 2, 1])
    theirs = cli("gra", "--input", tmp_path / "d.csv", "--mode", "decision", "--criteria", "min,max,min",
                 "--weights", "1,2,1", "--json", parse_json=True)
    assert ours["degrees"].tolist() == [i["degree"] for i in theirs["items"]]
    assert ours["ranks"].tolist() == [i["rank"] for i in theirs["items"]]


@pytest.mark.parametrize("given,flag", [("horizontal_force", "--horizontal-force"), ("length", "--length")])
def test_cable_both_directions_match_cli(cli, given, flag):
    value = 800.0 if given == "horizontal_force" else 101.06
    ours = cablestab.cable(100.0, 13.0, 1.8424, **{given: value})
    theirs = cli("cable", "--span", 100, "--rise", 13, "--weight", 1.8424, flag, value, "--json", parse_json=True)
    assert ours == theirs
    # The two directions are inverse: L from H gives back H.
    back = cablestab.cable(100.0, 13.0, 1.8424, length=ours["length"])
    assert back["horizontal_force"] == pytest.approx(ours["horizontal_force"], rel=1e-9)


@pytest.mark.parametrize("model", ["catenary", "straight"])
def test_workspace_matches_cli_map(cli, tmp_path, model):
    config = tmp_path / "robot.json"
    config.write_text('{"end_effector_mass": 40.0, "cable_density": 0.3}')
    robot = cablestab.Robot(end_effector_mass=40.0, cable_density=0.3)
    assert robot == cablestab.Robot.from_file(config)
    ours = cablestab.workspace(robot, 12.0, nx=31, ny=25, model=model)
    theirs = cli("map", "--config", config, "--z", 12, "--nx", 31, "--ny", 25, "--model", model, "--json",
                 parse_json=True)
    cells = theirs["cells"]
    assert ours["feasible"].shape == (25, 31) and ours["omega_s"].shape == (25, 31)
    assert 0 < ours["feasible"].sum() < 25 * 31
    assert [c["x"] for c in cells[:31]] == ours["x"].tolist()
    assert [c["y"] for c in cells[::31]] == ours["y"].tolist()
    assert [c["feasible"] for c in cells] == ours["feasible"].ravel().tolist()
    assert [c["omega_s"] for c in cells] == ours["omega_s"].ravel().tolist()
