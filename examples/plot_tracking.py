"""Plots how far the plant FMU strays from the paper's spiral when it is fed the
spiral's winch lengths forward, and the cause: the damping force c |v| that the
feed-forward does not compensate, taken up by the softest mode of the robot,
stiffness m_p (2 pi f_min)^2 (docs/fmu.md, "Feed-forward along the paper's spiral").

    python examples/plot_tracking.py target/spiral_lengths.csv target/tracking.csv \
        target/fmu/CableRobotPlant.fmu docs/plant-tracking.png

`spiral_lengths.csv` is what the plant's `spiral_lengths` example writes (time, the
four lengths and the reference pose x_ref .. vz_ref); `tracking.csv` is fmpy's result
with the columns x, y, z and f_min. The damping c and the mass m_p are the FMU's start
values, read from its modelDescription.xml.
"""

import sys

import matplotlib
import numpy as np
from fmpy import read_model_description

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)


def start_value(description, name):
    """The start value of the FMU variable `name`, as a float."""
    for variable in description.modelVariables:
        if variable.name == name:
            return float(variable.start)
    sys.exit(f"the FMU has no variable {name}")


def main(lengths_csv, tracking_csv, fmu, target):
    reference = np.genfromtxt(lengths_csv, delimiter=",", names=True)
    result = np.genfromtxt(tracking_csv, delimiter=",", names=True)
    time = result["time"]
    at = {n: np.interp(time, reference["time"], reference[n + "_ref"]) for n in ("x", "y", "z", "vx", "vy", "vz")}
    distance = np.sqrt(sum((result[n] - at[n]) ** 2 for n in ("x", "y", "z")))
    description = read_model_description(fmu)
    damping, mass = start_value(description, "damping"), start_value(description, "m_p")
    speed = np.sqrt(at["vx"] ** 2 + at["vy"] ** 2 + at["vz"] ** 2)
    predicted = damping * speed / (mass * (2 * np.pi * result["f_min"]) ** 2)

    figure, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), dpi=100, sharex=True)
    top.plot(time, 100 * distance, label="distance from the spiral |P - P_ref|")
    top.plot(time, 100 * predicted, "--", label="c |v| / (m_p (2 pi f_min)^2)")
    top.set_ylabel("cm")
    top.set_title(f"Feed-forward along the spiral (damping {damping:g} N s/m, m_p {mass:g} kg)")
    top.legend(loc="lower right")
    top.grid(True, alpha=0.3)
    bottom.plot(time, result["f_min"], color="tab:green")
    bottom.set_ylabel("f_min [Hz]")
    bottom.set_xlabel("time [s]")
    bottom.grid(True, alpha=0.3)
    figure.tight_layout()
    figure.savefig(target)
    print(f"largest distance {100 * distance.max():.2f} cm, estimate {100 * predicted.max():.2f} cm; wrote {target}")


if __name__ == "__main__":
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    main(*sys.argv[1:])
