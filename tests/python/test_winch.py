"""Winch lengths along a trajectory: the record's L0 columns, their rates, and the
plant FMU's input file."""

import numpy as np
import pandas as pd
import pytest

import cablestab


def test_straight_inextensible_lengths_are_the_distances_and_rates_their_derivative(spiral):
    """Straight inextensible cables: L0_i = |P - B_i| and dL0_i/dt = (P - B_i) / |P - B_i| . v
    (an oracle of the test's own); the finite differences agree to O(dt^2)."""
    times, poses, _ = spiral
    table = cablestab.winch_lengths(None, poses, times, model="straight")
    assert list(table.columns) == ["time"] + cablestab.winch.LENGTHS + cablestab.winch.RATES
    pulleys = np.asarray(cablestab.Robot().to_dict()["pulleys"])
    for i in range(4):
        chord = poses[:, :3] - pulleys[i]
        distance = np.linalg.norm(chord, axis=1)
        assert np.allclose(table[f"L0_{i + 1}"], distance, rtol=1e-12, atol=0.0)
        exact = np.einsum("ij,ij->i", chord, poses[:, 3:6]) / distance
        # dt = 2 ms on the spiral: the central differences are within 1e-4 m/s.
        assert np.abs(table[f"dL0_{i + 1}"] - exact).max() < 1e-4


def test_catenary_lengths_are_the_bits_of_evaluate(spiral):
    times, poses, _ = spiral
    robot = cablestab.Robot(cable_stiffness=1.0e6)
    table = cablestab.winch_lengths(robot, pd.DataFrame(poses, columns=cablestab.MOTION_COLUMNS).assign(t=times))
    record = cablestab.evaluate(robot, poses, columns=cablestab.winch.LENGTHS)
    for name in cablestab.winch.LENGTHS:
        assert np.array_equal(table[name].to_numpy().view(np.uint64), record[name].view(np.uint64))
    assert (table["time"].to_numpy() == times).all()


def test_the_fmu_input_file_reads_back_exactly(spiral, tmp_path):
    times, poses, _ = spiral
    table = cablestab.winch_lengths(None, poses[:200], times[:200])
    path = tmp_path / "lengths.csv"
    cablestab.write_fmu_input(table, path)
    lines = path.read_text().splitlines()
    assert lines[0] == "time,L0_1,L0_2,L0_3,L0_4" and len(lines) == 201
    back = np.genfromtxt(path, delimiter=",", names=True)
    for name in ["time"] + cablestab.winch.LENGTHS:
        assert np.array_equal(back[name], table[name].to_numpy()), name


def test_a_pose_without_lengths_and_bad_times_are_named(spiral):
    times, poses, _ = spiral
    bad = poses[:50].copy()
    bad[17, 2] = 22.99  # at the pulleys' height: infeasible
    with pytest.raises(cablestab.InputError) as error:
        cablestab.winch_lengths(None, bad, times[:50])
    assert error.value.field == "poses[17]" and "no winch lengths" in str(error.value)
    backwards = times[:50].copy()
    backwards[30] = backwards[29]
    with pytest.raises(cablestab.InputError) as error:
        cablestab.winch_lengths(None, poses[:50], backwards)
    assert error.value.field == "times[30]"
    with pytest.raises(cablestab.InputError) as error:
        cablestab.winch_lengths(None, poses[:50])
    assert error.value.field == "times"
    with pytest.raises(cablestab.InputError) as error:
        cablestab.winch_lengths(None, poses[:1], times[:1])
    assert error.value.field == "poses"
