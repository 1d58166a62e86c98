"""The plant FMU `CableRobotPlant` (docs/SPEC.md section 13): validation, rest, energy, a slack
event, Model Exchange against Co-Simulation, and a closed loop with a PD controller
in Python."""

import json
import pathlib
import subprocess
import tempfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

import closed_loop
from conftest import CLI
from plant import (
    LENGTHS,
    PLANT2,
    PLANT3,
    PLANTS,
    POSITION,
    PULLEYS,
    START,
    TENSIONS,
    VELOCITY,
    spiral_feed_forward,
    start_values,
)

IDS = ["fmi2", "fmi3"]


@pytest.mark.parametrize("fmu", PLANTS, ids=IDS)
def test_validate(fmu):
    assert validate_fmu(str(fmu)) == []


@pytest.mark.parametrize("fmu", PLANTS, ids=IDS)
def test_six_states_and_four_event_indicators(fmu):
    md = read_model_description(str(fmu))
    assert md.numberOfEventIndicators == 4
    assert [d.variable.name for d in md.derivatives] == VELOCITY + ["ax", "ay", "az"]
    assert [d.variable.derivative.name for d in md.derivatives] == POSITION + VELOCITY
    if md.fmiVersion == "3.0":
        assert [e.variable.name for e in md.eventIndicators] == [f"event_indicator{i}" for i in range(1, 5)]


def inverse_solution(position, model="catenary"):
    """The inverse solution at a static pose (`cablestab pose` with the plant's cable
    stiffness): the tensions at the end-effector and, for straight elastic cables,
    the unstrained lengths L0_i = |B_i - P| / (1 + T_i / EA)."""
    [stiffness] = start_values(PLANT2, ["cable_stiffness"])
    with tempfile.TemporaryDirectory() as tmp:
        config = pathlib.Path(tmp, "robot.toml")
        config.write_text(f"cable_stiffness = {float(stiffness)!r}\n")
        x, y, z = (repr(float(v)) for v in position)
        command = [str(CLI), "pose", "--config", str(config), "--model", model, "--x", x, "--y", y, "--z", z]
        out = subprocess.run(command + ["--json"], check=True, capture_output=True, text=True).stdout
    tensions = np.array([c["tension_effector"] for c in json.loads(out)["distribution"]["cables"]])
    chords = np.linalg.norm(PULLEYS - np.asarray(position), axis=1)
    return tensions, chords / (1.0 + tensions / stiffness)


@pytest.mark.parametrize("kind", ["CoSimulation", "ModelExchange"])
def test_lengths_held_at_the_inverse_solution_settle_at_its_pose(kind):
    """Started 0.3 m away with damping, the default lengths (the winch lengths of the
    start pose) bring the end-effector back to that pose, with its tensions."""
    offset = {"x0": START[0] + 0.3, "y0": START[1] - 0.2, "z0": START[2] + 0.1}
    result = simulate_fmu(
        str(PLANT2),
        fmi_type=kind,
        stop_time=30.0,
        output_interval=0.05,
        relative_tolerance=1e-10,
        start_values={"start_at_rest": False, "damping": 300.0, **offset},
        output=POSITION + VELOCITY + TENSIONS,
    )
    final = np.array([result[name][-1] for name in POSITION])
    assert np.abs(final - START).max() <= 1e-6, final - START
    assert np.abs([result[n][0] for n in POSITION] - START).max() > 0.1
    tensions = np.array([result[name][-1] for name in TENSIONS])
    expected, _ = inverse_solution(START)
    assert np.abs(tensions / expected - 1).max() <= 1e-6, (tensions, expected)


def test_start_at_rest_is_the_rest_pose_of_the_start_lengths():
    result = simulate_fmu(str(PLANT3), stop_time=1.0, output_interval=0.1, output=POSITION + VELOCITY)
    for k, name in enumerate(POSITION):
        assert abs(result[name][0] - START[k]) <= 1e-6
        assert abs(result[name][-1] - START[k]) <= 1e-6
    assert max(abs(result[name]).max() for name in VELOCITY) <= 1e-6


@pytest.mark.parametrize("fmu", PLANTS, ids=IDS)
def test_without_damping_model_exchange_conserves_energy(fmu):
    """CVode over 10 s of free swinging from 1 m off the rest pose: the mechanical
    energy (kinetic + gravity + the cables' strain energy and weight) stays within
    1e-6 relative."""
    result = simulate_fmu(
        str(fmu),
        fmi_type="ModelExchange",
        solver="CVode",
        stop_time=10.0,
        output_interval=0.01,
        relative_tolerance=1e-11,
        start_values={"start_at_rest": False, "damping": 0.0, "x0": START[0] + 1.0, "z0": START[2] - 0.5},
        output=["energy", "x", "vx"],
    )
    energy = result["energy"]
    drift = np.abs(energy / energy[0] - 1).max()
    print(f"{fmu.name}: energy {energy[0]:.6f} J, largest relative drift over 10 s {drift:.2e}")
    assert drift <= 1e-6
    assert np.abs(result["vx"]).max() > 0.1  # it does swing


def ramp(name, start, end, values):
    """An fmpy input table: `name` held at values[0] until `start`, linear to
    values[1] at `end`, held afterwards."""
    table = np.zeros(3, dtype=[("time", float), (name, float)])
    table["time"] = [0.0, start, end]
    table[name] = [values[0], values[0], values[1]]
    table = np.concatenate([table, np.array([(end + 100.0, values[1])], dtype=table.dtype)])
    return table


@pytest.mark.parametrize("fmu", PLANTS, ids=IDS)
def test_lengthening_a_cable_makes_it_slack_at_a_located_event(fmu):
    """Straight cables: L0_3 paid out by 0.2 m over 1 s. Cable 3 goes slack where its
    indicator crosses zero: Model Exchange locates the event (fmpy records the state
    before and after it at the same time, the indicator at zero); in Co-Simulation the
    flag changes in the step where the indicator changes sign. The end-effector moves
    on, held by three cables. (fmpy holds inputs between output points, in both
    interfaces, so the ramp reaches the unit as small steps; CVode at a tolerance of
    1e-8 passes them.)"""
    _, lengths = inverse_solution(START, "straight")
    l3 = lengths[2]
    common = dict(
        stop_time=3.0,
        output_interval=0.01,
        start_values={"cable_model": 1, "damping": 50.0, **dict(zip(LENGTHS, lengths))},
        input=ramp("L0_3", 0.5, 1.5, [l3, l3 + 0.2]),
        output=["slack3", "event_indicator3", "T3", "x", "y", "z", "T1", "T2", "T4"],
    )
    me = simulate_fmu(str(fmu), fmi_type="ModelExchange", relative_tolerance=1e-8, record_events=True, **common)
    times = me["time"]
    [at] = np.nonzero(times[1:] == times[:-1])[0]  # the one event
    t_event = times[at]
    assert 0.5 < t_event < 1.5
    assert abs(me["event_indicator3"][at]) <= 1e-6  # located on the zero crossing
    assert me["slack3"][at - 1] == 0.0 and me["slack3"][at + 1] == 1.0
    cs = simulate_fmu(str(fmu), fmi_type="CoSimulation", **common)
    first = int(np.argmax(cs["slack3"] == 1.0))
    assert 0.5 < cs["time"][first] < 1.5 and cs["slack3"][first - 1] == 0.0
    assert cs["event_indicator3"][first - 1] > 0.0 >= cs["event_indicator3"][first]
    for result in (me, cs):
        assert result["slack3"][-1] == 1.0 and result["T3"][-1] == 0.0
        assert all(min(result[t]) > 0.0 for t in ["T1", "T2", "T4"])
        moved = np.linalg.norm([result[n][-1] - result[n][0] for n in POSITION])
        assert moved > 0.01, moved  # the end-effector went on, on three cables
    print(f"{fmu.name}: cable 3 slack at t = {t_event:.6f} s")


@pytest.mark.parametrize("fmu", PLANTS, ids=IDS)
def test_model_exchange_and_co_simulation_agree(fmu):
    """A free swing with the default damping from 0.5 m off the rest pose: fmpy's
    CVode (Model Exchange) and the unit's own integrator (Co-Simulation, 1 ms steps)
    agree to 1e-6 m at every output point."""
    common = dict(
        stop_time=3.0,
        output_interval=0.01,
        start_values={"start_at_rest": False, "x0": START[0] + 0.5, "y0": START[1] + 0.3},
        output=POSITION,
    )
    me = simulate_fmu(str(fmu), fmi_type="ModelExchange", relative_tolerance=1e-11, **common)
    cs = simulate_fmu(str(fmu), fmi_type="CoSimulation", step_size=1e-3, **common)
    assert len(me) == len(cs)
    gap = max(np.abs(me[n] - cs[n]).max() for n in POSITION)
    print(f"{fmu.name}: largest ME-CS position difference over 3 s {gap:.2e} m")
    assert gap <= 1e-6
    assert max(np.abs(cs[n] - cs[n][0]).max() for n in POSITION) > 0.1


@pytest.mark.parametrize("version", [2, 3])
def test_closed_loop_pd_holds_the_pose_against_a_force_step(version):
    """A PD controller in Python commands the winch lengths every 1 ms
    (tests/fmu/closed_loop.py); a 200 N push in x at t = 0.5 s. The loop holds the
    pose before the push, settles after it, and gives way far less than the robot with
    its winches locked. Settling time and overshoot are printed (docs/fmu.md)."""
    times, xs, (offset, settling, overshoot) = closed_loop.run(version)
    _, _, (locked, _, _) = closed_loop.run(version, control=False)
    print(
        f"fmi{version}: steady offset {offset * 1e3:.3f} mm (winches locked {locked * 1e3:.3f} mm), "
        f"settling (2 %) {settling:.3f} s, overshoot {overshoot * 100:.1f} %"
    )
    assert np.abs(xs[times < 0.5] - START[0]).max() <= 1e-6  # held before the push
    assert 0.0 < offset < locked / 5
    assert settling < 0.5
    assert overshoot < 0.25




@pytest.mark.parametrize("fmu", PLANTS, ids=IDS)
def test_the_plant_follows_the_spiral_fed_forward(fmu):
    """L0_i(t) of the spiral's inverse solution drive the plant (Co-Simulation, 1 ms
    steps) from the spiral's start state: it follows the spiral, and what it misses is
    the uncompensated damping force c v over the softest mode's stiffness
    m_p (2 pi f_min)^2 (the swing at f_min): a few cm with c = 1 N s/m, under 1 cm
    without."""
    table = spiral_feed_forward(1e-3)
    s = table[0]
    start = {"start_at_rest": False, "x0": s["x_ref"], "y0": s["y_ref"], "z0": s["z_ref"]}
    start.update({"vx0": s["vx_ref"], "vy0": s["vy_ref"], "vz0": s["vz_ref"]})
    [damping, mass] = start_values(fmu, ["damping", "m_p"])
    errors = {}
    for c in (damping, 0.0):
        result = simulate_fmu(
            str(fmu),
            fmi_type="CoSimulation",
            stop_time=10.0,
            output_interval=1e-3,
            input=table[["time"] + LENGTHS],
            start_values={**start, "damping": c},
            output=POSITION + ["f_min"],
        )
        gap = np.sqrt(sum((result[n] - table[n + "_ref"]) ** 2 for n in POSITION))
        errors[c] = (gap.max(), result["f_min"])
        print(f"{fmu.name}: damping {c} N s/m, largest distance from the spiral {gap.max() * 100:.2f} cm")
    with_damping, f_min = errors[damping]
    speed = np.hypot(table["vx_ref"], table["vy_ref"]).max()
    predicted = damping * speed / (mass * (2 * np.pi * f_min.min()) ** 2)
    assert 0.5 * predicted < with_damping < 2.0 * predicted, (with_damping, predicted)
    assert errors[0.0][0] < 0.01


@pytest.mark.parametrize("version", [2, 3])
def test_reading_the_outputs_never_changes_the_motion(version):
    """The outputs are solved from copies of the steps' warm starts (docs/SPEC.md 13.4):
    a master that reads every output after every step and one that reads none get the
    same bits of the state."""
    from fmpy import extract

    from plant import Plant

    fmu = PLANT2 if version == 2 else PLANT3
    directory = extract(str(fmu))
    lengths = start_values(fmu, LENGTHS)
    finals = []
    for reading in (True, False):
        plant = Plant((directory, read_model_description(directory)), version, start={"x0": 29.0})
        for k in range(200):
            plant.set(LENGTHS, lengths + 0.002 * np.sin(0.05 * k) * np.array([1.0, -1.0, 1.0, -1.0]))
            plant.step(0.005)
            if reading:
                plant.get(TENSIONS + ["energy", "omega_d", "f_min", "sag1"])
        finals.append(plant.get(POSITION + VELOCITY))
        plant.free()
    assert finals[0].tolist() == finals[1].tolist()
    assert abs(finals[0][0] - START[0]) > 1e-6  # it moved
