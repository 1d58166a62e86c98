"""A design sweep on Dask: which robot of a grid keeps the most of its workspace stable?

The grid comes from a spec (``cablestab.sweep``: a TOML file, ``--spec``), or from the
flags below for the classic grid of pulley height (m), end-effector mass (kg) and cable
density (kg/m). For each robot, the static poses of an x-y grid over the frame at one
height are evaluated with ``cablestab.evaluate``; its row gives the feasible and stable
fractions of that plane, the minimum and median Omega_s over its stable poses and the
largest tension at a pulley (N). The robots are mapped over ``dask.distributed``: a
``LocalCluster`` by default, or the scheduler at ``--scheduler ADDRESS`` (the code is
the same). It writes the whole table and the best designs to Parquet, and a figure.

    python examples/design_sweep.py --out target/sweep
    python examples/design_sweep.py --spec my-sweep.toml --out target/sweep
    python examples/design_sweep.py --scheduler tcp://10.0.0.5:8786 --out target/sweep

Every worker needs ``cablestab`` installed (``pip install ./python``).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence

import pandas as pd

from cablestab import sweep


def floats(text: str) -> List[float]:
    return [float(v) for v in text.split(",")]


def spec_of(args: argparse.Namespace) -> Dict[str, Any]:
    """The spec: the file's, or the classic grid of the flags."""
    if args.spec is not None:
        return sweep.load_spec(args.spec)
    return sweep.load_spec({
        "grid": {"pulley_height": args.heights, "end_effector_mass": args.masses, "cable_density": args.densities},
        "workspace": {"z": args.z, "nx": args.nx, "ny": args.ny, "model": args.model},
    })


def figure(frame: pd.DataFrame, spec: Dict[str, Any], path: Path) -> None:
    """The objective against the grid's first field, one line per value of the second,
    one panel per value of the third (further fields: their first value only)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fields = list(spec["grid"])
    objective = spec["rank"]["objective"]
    x, lines, panels = (fields + [None, None, None])[:3]
    for extra in fields[3:]:
        frame = frame[frame[extra] == frame[extra].iloc[0]]
    panel_values = sorted(frame[panels].unique()) if panels else [None]
    fig, axes = plt.subplots(1, len(panel_values), figsize=(4.2 * len(panel_values), 3.6), sharey=True,
                             squeeze=False)
    for ax, value in zip(axes[0], panel_values):
        part = frame if panels is None else frame[frame[panels] == value]
        groups = part.groupby(lines) if lines else [(None, part)]
        for key, line in groups:
            ax.plot(line[x], line[objective], marker="o", label=None if key is None else f"{key:g}")
        if panels is not None:
            ax.set_title(f"{panels} {value:g}")
        ax.set_xlabel(x)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel(f"{objective} at z = {spec['workspace']['z']:g} m")
    if lines:
        axes[0][-1].legend(title=lines)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv: Optional[Sequence[str]] = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--spec", type=Path, help="a sweep spec (TOML, see cablestab.sweep); replaces the grid flags")
    parser.add_argument("--heights", type=floats, default=floats("16,18,20,22,24,26,28"), help="pulley heights, m")
    parser.add_argument("--masses", type=floats, default=floats("20,40,60,80"), help="end-effector masses, kg")
    parser.add_argument("--densities", type=floats, default=floats("0.1,0.188,0.3"), help="cable densities, kg/m")
    parser.add_argument("--z", type=float, default=10.0, help="height of the workspace plane, m")
    parser.add_argument("--nx", type=int, default=101, help="grid points along x")
    parser.add_argument("--ny", type=int, default=91, help="grid points along y")
    parser.add_argument("--model", default="catenary", choices=["catenary", "straight"])
    parser.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler (default: a LocalCluster)")
    parser.add_argument("--workers", type=int, default=None, help="LocalCluster workers (default: one per core)")
    parser.add_argument("--compare-serial", action="store_true", help="also run serially; check and time both")
    parser.add_argument("--out", type=Path, default=Path("target/sweep"),
                        help="directory for sweep.parquet, best.parquet and sweep.png")
    args = parser.parse_args(argv)

    spec = spec_of(args)
    grid = sweep.designs(spec)
    poses = len(grid) * spec["workspace"]["nx"] * spec["workspace"]["ny"]
    started = time.perf_counter()
    frame = sweep.run_distributed(spec, scheduler=args.scheduler, workers=args.workers)
    elapsed = time.perf_counter() - started
    print(f"{len(grid)} robots, {poses} poses in {elapsed:.2f} s on Dask ({poses / elapsed:,.0f} poses/s)")
    if args.compare_serial:
        started = time.perf_counter()
        serial = sweep.run_serial(spec)
        serial_elapsed = time.perf_counter() - started
        print(f"serially: {serial_elapsed:.2f} s ({poses / serial_elapsed:,.0f} poses/s); "
              f"Dask / serial time {elapsed / serial_elapsed:.2f}; same result: {frame.equals(serial)}")
    args.out.mkdir(parents=True, exist_ok=True)
    best = sweep.best(frame, spec)
    frame.to_parquet(args.out / "sweep.parquet")
    best.to_parquet(args.out / "best.parquet")
    figure(frame, spec, args.out / "sweep.png")
    rank = spec["rank"]
    order = "largest" if rank["sense"] == "max" else "smallest"
    print(f"The {len(best)} best robots of {len(grid)} by {rank['objective']} ({order} first):")
    print(best.to_string(index=False))
    print(f"wrote {args.out / 'sweep.parquet'}, {args.out / 'best.parquet'} and {args.out / 'sweep.png'}")


if __name__ == "__main__":
    main()
