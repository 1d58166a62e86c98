"""Closed-loop co-simulation of the plant FMU from Python (docs/fmu.md,
"Closed-loop co-simulation"): a PD controller on the pose error commands the four
winch lengths every 1 ms; a push of 200 N in x at t = 0.5 s.

    target/python-venv/bin/python tests/fmu/closed_loop.py [fmi2|fmi3]

prints the steady offset, the settling time (2 % band) and the overshoot of x."""

import sys

import numpy as np
from fmpy import extract, read_model_description

from plant import LENGTHS, PLANT2, PLANT3, POSITION, START, VELOCITY, Plant, PoseController, start_values, step_response

STEP = 1e-3
PUSH = 200.0
KP, KD = 2e5, 1e4


def run(version, steps=3000, push_at=500, control=True):
    """The loop over `steps` communication steps (without `control`, the lengths
    stay at the feed-forward: the winches locked); returns times, x and the step
    response (offset, settling time, overshoot)."""
    fmu = PLANT2 if version == 2 else PLANT3
    directory = extract(str(fmu))
    [stiffness] = start_values(fmu, ["cable_stiffness"])
    controller = PoseController(START, start_values(fmu, LENGTHS), stiffness, KP, KD)
    plant = Plant((directory, read_model_description(directory)), version)
    times, xs = [], []
    for k in range(steps):
        position, velocity = plant.get(POSITION), plant.get(VELOCITY)
        if k == push_at:
            plant.set(["fex"], [PUSH])
        if control:
            plant.set(LENGTHS, controller.lengths_for(position, velocity))
        plant.step(STEP)
        times.append(plant.time)
        xs.append(plant.get(["x"])[0])
    plant.free()
    times, xs = np.array(times), np.array(xs)
    after = times >= push_at * STEP
    settling, overshoot = step_response(times[after], xs[after], xs[-1], START[0])
    return times, xs, (xs[-1] - START[0], settling, overshoot)


if __name__ == "__main__":
    version = 3 if sys.argv[1:] == ["fmi3"] else 2
    for label, control in [("PD control", True), ("winches locked", False)]:
        _, _, (offset, settling, overshoot) = run(version, control=control)
        print(
            f"{label}: push {PUSH:.0f} N in x at t = 0.5 s (kp = {KP:.0f} N/m, kd = {KD:.0f} N s/m): "
            f"offset {offset * 1e3:.3f} mm, settling time (2 %) {settling:.3f} s, overshoot {overshoot * 100:.1f} %"
        )
