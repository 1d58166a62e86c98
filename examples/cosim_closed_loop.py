"""The calculator drives the plant: a closed co-simulation under libcosim.

The calculator FMU (`CableRobot.fmu`) follows its built-in spiral and outputs, at each
communication step, the winch lengths L0_1..L0_4 that hold the end-effector on it; they
are connected to the plant FMU's (`CableRobotPlant.fmu`) inputs of the same names. The
plant starts on the spiral's start state (position and velocity, not at rest: a plant at
rest fed a trajectory that starts at 6.28 m/s lags it by metres). The robot is read
from the units' parameters: every parameter the two share (pulleys, masses, bounds,
cable model and axial stiffness EA) is given the plant's value in the calculator too,
so the lengths are computed for the robot that is simulated. The calculator's default
EA is 0 (inextensible: L0 = L) and the plant's is 1e6 N: chained as they come, the
cables would be paid out for inextensible cables and the camera would hang 0.7 m low.

    pip install libcosimpy
    cargo xtask fmu
    python examples/cosim_closed_loop.py target/fmu/CableRobot.fmu \\
        target/fmu/CableRobotPlant.fmu --output target/cosim-loop.csv

prints the parameters it aligned and the largest distance between the plant's position
and the spiral; writes time, the spiral's position and the plant's.
"""

import argparse
import math
import pathlib
import sys
import xml.etree.ElementTree as ET
import zipfile

from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

NANOSECONDS = 1_000_000_000
LENGTHS = ["L0_1", "L0_2", "L0_3", "L0_4"]
REFERENCE = ["pose_x", "pose_y", "pose_z"]
POSITION = ["x", "y", "z"]
# The plant's start state and the calculator's inputs that hold the spiral at t = 0
# (their start values, docs/fmu.md).
START_STATE = {"x0": "x", "y0": "y", "z0": "z", "vx0": "vx", "vy0": "vy", "vz0": "vz"}


def variables(fmu):
    """{name: (value reference, causality, start as a number or None, type)} of an FMI
    2.0 unit, its type the element's tag: Real, Integer or Boolean."""
    with zipfile.ZipFile(fmu) as archive:
        root = ET.fromstring(archive.read("modelDescription.xml"))
    found = {}
    for v in root.find("ModelVariables"):
        typed = v[0]
        start = typed.get("start")
        start = None if start is None else float({"true": 1, "false": 0}.get(start, start))
        found[v.get("name")] = (int(v.get("valueReference")), v.get("causality"), start, typed.tag)
    return found


def set_start(execution, slave, variable, value):
    """Sets a start value of the type the variable declares."""
    vr, _, _, kind = variable
    if kind == "Boolean":
        execution.boolean_initial_value(slave, vr, bool(value))
    elif kind == "Integer":
        execution.integer_initial_value(slave, vr, int(value))
    else:
        execution.real_initial_value(slave, vr, float(value))


def aligned_robot(calculator, plant):
    """The shared parameters whose start values differ: {name: (calculator's, plant's)}."""
    shared = [n for n, v in plant.items() if v[1] == "parameter" and n in calculator and calculator[n][1] == "parameter"]
    return {n: (calculator[n][2], plant[n][2]) for n in shared if calculator[n][2] != plant[n][2]}


def run(calculator_fmu, plant_fmu, step, stop):
    """Runs the loop; returns (changed parameters, times, spiral positions, plant positions)."""
    calculator, plant = variables(calculator_fmu), variables(plant_fmu)
    execution = CosimExecution.from_step_size(step * NANOSECONDS)
    c = execution.add_local_slave(CosimLocalSlave(fmu_path=str(calculator_fmu), instance_name="calculator"))
    p = execution.add_local_slave(CosimLocalSlave(fmu_path=str(plant_fmu), instance_name="plant"))
    changed = aligned_robot(calculator, plant)
    for name, (_, value) in changed.items():
        set_start(execution, c, calculator[name], value)
    set_start(execution, p, plant["start_at_rest"], False)
    for state, pose in START_STATE.items():
        set_start(execution, p, plant[state], calculator[pose][2])
    for name in LENGTHS:
        execution.connect_real_variables(c, calculator[name][0], p, plant[name][0])
    observer = CosimObserver.create_time_series()
    execution.add_observer(observer)
    watched = [(c, calculator[n][0]) for n in REFERENCE] + [(p, plant[n][0]) for n in POSITION]
    for slave, vr in watched:
        observer.start_time_series(slave, vr, CosimVariableType.REAL)
    if not execution.simulate_until(stop * NANOSECONDS):
        raise RuntimeError("libcosim stopped before the end: see its log above")
    samples = int(round(stop / step)) + 1
    series = [observer.time_series_real_samples(slave, vr, from_step=0, sample_count=samples) for slave, vr in watched]
    steps = [s[1] for s in series]
    if any(s != steps[0] for s in steps):
        raise RuntimeError("the observed series are not sampled at the same steps")
    times = [t / NANOSECONDS for t in series[0][0]]
    reference = list(zip(*[s[2] for s in series[:3]]))
    position = list(zip(*[s[2] for s in series[3:]]))
    return changed, times, reference, position


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("calculator", type=pathlib.Path, help="CableRobot.fmu (FMI 2.0)")
    parser.add_argument("plant", type=pathlib.Path, help="CableRobotPlant.fmu (FMI 2.0)")
    parser.add_argument("--step", type=float, default=1e-3, help="communication step in s (default 0.001)")
    parser.add_argument("--stop", type=float, default=10.0, help="stop time in s (default 10)")
    parser.add_argument("--output", type=pathlib.Path, help="CSV of time, the spiral's and the plant's position")
    levels = [level.name.lower() for level in CosimLogLevel]
    parser.add_argument("--log-level", choices=levels, default="warning", help="libcosim's log (default warning)")
    args = parser.parse_args(argv)
    log_output_level(CosimLogLevel[args.log_level.upper()])
    changed, times, reference, position = run(args.calculator, args.plant, args.step, args.stop)
    for name, (was, now) in changed.items():
        print(f"calculator {name}: {was} -> {now} (the plant's)")
    gaps = [math.dist(r, q) for r, q in zip(reference, position)]
    worst = max(range(len(gaps)), key=gaps.__getitem__)
    print(f"{len(times)} steps of {args.step} s: largest distance from the spiral {gaps[worst] * 100:.2f} cm at t = {times[worst]:.3f} s")
    if args.output:
        with open(args.output, "w") as out:
            out.write("time,x_ref,y_ref,z_ref,x,y,z\n")
            for t, r, q in zip(times, reference, position):
                out.write(",".join(repr(v) for v in (t, *r, *q)) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
