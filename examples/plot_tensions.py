"""Plots the cable tensions of an fmpy result CSV into a PNG, on a machine without a
display (matplotlib's Agg backend).

    python examples/plot_tensions.py target/spiral.csv target/spiral.png

The CSV is what `fmpy simulate ... --output-variables T1 T2 T3 T4 --output-file`
writes: a header `time,T1,...` and one row per output time.
"""

import csv
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)


def read_columns(path):
    """The CSV's columns by header name, as floats."""
    with open(path, newline="") as file:
        rows = list(csv.DictReader(file))
    if not rows:
        sys.exit(f"{path}: no rows")
    return {name: [float(row[name]) for row in rows] for name in rows[0]}


def main(source, target):
    columns = read_columns(source)
    time = columns.pop("time")
    figure, axes = plt.subplots(figsize=(8, 4.5), dpi=100)
    for name, values in columns.items():
        axes.plot(time, values, label=name)
    axes.set_xlabel("time [s]")
    axes.set_ylabel("tension at the end-effector [N]")
    axes.set_title(source)
    axes.grid(True, alpha=0.3)
    axes.legend()
    figure.tight_layout()
    figure.savefig(target)
    print(f"wrote {target}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: python examples/plot_tensions.py RESULT.csv PLOT.png")
    main(sys.argv[1], sys.argv[2])
