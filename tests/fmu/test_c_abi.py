"""The C program of tests/c_abi (built by `cargo xtask test` with the system C
compiler against fmu/include/cablestab.h) against `cablestab pose`."""

import json
import math
import subprocess

import pytest

from conftest import CLI, ROOT, close

PROGRAM = ROOT / "target/c_abi/test_c_abi"


def c_result(model):
    run = subprocess.run([str(PROGRAM), model], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    values = {}
    for line in run.stdout.splitlines():
        name, value = line.split()
        values[name] = value
    return values


def cli_pose(model):
    w = 0.2 * math.pi
    args = ["--x", "28.5", "--y", "20", "--z", "10", "--vy", repr(10 * w), "--ax", repr(-10 * w * w), "--az", "-0.2"]
    run = subprocess.run([str(CLI), "pose", *args, "--model", model, "--json"], check=True, capture_output=True, text=True)
    return json.loads(run.stdout)


@pytest.mark.parametrize("model", ["catenary", "straight"])
def test_c_program_matches_cli(model):
    got = c_result(model)
    want = cli_pose(model)
    cables = want["distribution"]["cables"]
    assert got["feasible"] == "1"
    for i, cable in enumerate(cables, start=1):
        for name, key in [("T", "tension_effector"), ("TB", "tension_pulley"), ("H", "horizontal_force"), ("L", "length"), ("sag", "sag")]:
            assert close(float(got[f"{name}{i}"]), cable[key]), f"{name}{i}"
    s = want["stability"]
    for name, value in [
        ("omega_s", s["omega_s"]),
        ("f_v", s["velocity_factor"]),
        ("omega_d", s["omega_d"]),
        ("R_Th", s["factors"]["tension_horizontal"]),
        ("R_sh", s["factors"]["position_horizontal"]),
        ("R_Tv", s["factors"]["tension_vertical"]),
        ("R_sv", s["factors"]["position_vertical"]),
    ]:
        assert close(float(got[name]), value), name
