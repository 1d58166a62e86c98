"""A design sweep on Dask: which pulley height, end-effector mass and cable density
give the largest stable workspace?

For each robot of a grid over pulley height (m), end-effector mass (kg) and cable
density (kg/m), the static poses of an x-y grid over the frame at one height are
evaluated with ``cablestab.evaluate``; the robot's row gives the feasible and stable
fractions of that workspace, the minimum and median Omega_s over its stable poses and
the largest tension at a pulley (N). The robots are mapped over ``dask.distributed``:
a ``LocalCluster`` by default, or the scheduler at ``--scheduler ADDRESS`` (the code is
the same). The result is a pandas DataFrame written to Parquet, and a figure.

    python examples/design_sweep.py --out target/sweep
    python examples/design_sweep.py --scheduler tcp://10.0.0.5:8786 --out target/sweep

Every worker needs ``cablestab`` installed (``pip install ./python``).
"""

from __future__ import annotations

import argparse
import itertools
import time
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence

import numpy as np
import pandas as pd

import cablestab

#: The design variables, in the order of the grid.
DESIGN = ["pulley_height", "end_effector_mass", "cable_density"]
#: What each robot's row reports besides its design.
METRICS = ["poses", "feasible_fraction", "stable_fraction", "omega_s_min", "omega_s_median", "tension_max"]


def designs(heights: Sequence[float], masses: Sequence[float], densities: Sequence[float]) -> List[Dict[str, float]]:
    """Every combination, heights slowest."""
    return [dict(zip(DESIGN, map(float, values))) for values in itertools.product(heights, masses, densities)]


def robot_of(design: Dict[str, float]) -> cablestab.Robot:
    """The paper's robot with the pulleys at `pulley_height` and the design's mass and density."""
    fields = cablestab.Robot().to_dict()
    fields["pulleys"] = [[x, y, design["pulley_height"]] for x, y, _ in fields["pulleys"]]
    fields["end_effector_mass"] = design["end_effector_mass"]
    fields["cable_density"] = design["cable_density"]
    return cablestab.Robot(fields)


def plane_poses(robot: cablestab.Robot, z: float, nx: int, ny: int) -> np.ndarray:
    """Static poses (N, 9) on an nx x ny grid over the pulleys' bounding box at height z,
    row after row (neighbours follow each other, which the warm start likes)."""
    pulleys = np.asarray(robot.to_dict()["pulleys"])
    xs = np.linspace(pulleys[:, 0].min(), pulleys[:, 0].max(), nx)
    ys = np.linspace(pulleys[:, 1].min(), pulleys[:, 1].max(), ny)
    gx, gy = np.meshgrid(xs, ys)
    poses = np.zeros((nx * ny, 9))
    poses[:, 0], poses[:, 1], poses[:, 2] = gx.ravel(), gy.ravel(), z
    return poses


def summarise(design: Dict[str, float], z: float, nx: int, ny: int, model: str = "catenary",
              threads: Optional[int] = None) -> Dict[str, Any]:
    """One robot's row: its design and the metrics of its workspace at height z."""
    robot = robot_of(design)
    record = cablestab.evaluate(robot, plane_poses(robot, z, nx, ny), model=model, threads=threads)
    stable = record["stable"]
    omega = record["omega_s"][stable]
    pulley_tensions = np.column_stack([record[f"TB{i}"] for i in range(1, 5)])[record["feasible"]]
    row: Dict[str, Any] = dict(design)
    row["poses"] = len(stable)
    row["feasible_fraction"] = float(record["feasible"].mean())
    row["stable_fraction"] = float(stable.mean())
    # No stable pose: the statistics are missing (pd.NA), never a made-up number.
    row["omega_s_min"] = float(omega.min()) if omega.size else pd.NA
    row["omega_s_median"] = float(np.median(omega)) if omega.size else pd.NA
    row["tension_max"] = float(pulley_tensions.max()) if pulley_tensions.size else pd.NA
    return row


def frame_of(rows: List[Dict[str, Any]]) -> pd.DataFrame:
    frame = pd.DataFrame(rows, columns=DESIGN + METRICS)
    return frame.astype({name: "Float64" for name in ["omega_s_min", "omega_s_median", "tension_max"]})


def sweep_serial(grid: List[Dict[str, float]], z: float, nx: int, ny: int, model: str = "catenary") -> pd.DataFrame:
    """The sweep in this process, one robot after another (each on all cores)."""
    return frame_of([summarise(d, z, nx, ny, model) for d in grid])


def sweep(client, grid: List[Dict[str, float]], z: float, nx: int, ny: int, model: str = "catenary") -> pd.DataFrame:
    """The sweep mapped over a `dask.distributed` client: one task per robot, each on
    one thread (the workers' threads are the parallelism)."""
    if __name__ != "__main__":
        # Imported (a test, a notebook): the workers import the tasks' module by name,
        # so send them this file (run as a script, the tasks travel by value).
        client.upload_file(__file__)
    futures = client.map(summarise, grid, z=z, nx=nx, ny=ny, model=model, threads=1, pure=False)
    return frame_of(client.gather(futures))


def figure(frame: pd.DataFrame, path: Path, z: float) -> None:
    """Stable fraction against pulley height, one line per mass, one panel per density."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    densities = sorted(frame["cable_density"].unique())
    fig, axes = plt.subplots(1, len(densities), figsize=(4.2 * len(densities), 3.6), sharey=True, squeeze=False)
    for ax, density in zip(axes[0], densities):
        part = frame[frame["cable_density"] == density]
        for mass, line in part.groupby("end_effector_mass"):
            ax.plot(line["pulley_height"], 100 * line["stable_fraction"], marker="o", label=f"{mass:g} kg")
        ax.set_title(f"cable density {density:g} kg/m")
        ax.set_xlabel("pulley height [m]")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel(f"stable workspace at z = {z:g} m [%]")
    axes[0][-1].legend(title="end-effector mass")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def floats(text: str) -> List[float]:
    return [float(v) for v in text.split(",")]


def main(argv: Optional[Sequence[str]] = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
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
    parser.add_argument("--out", type=Path, default=Path("target/sweep"), help="directory for sweep.parquet and sweep.png")
    args = parser.parse_args(argv)

    from dask.distributed import Client, LocalCluster

    grid = designs(args.heights, args.masses, args.densities)
    poses = len(grid) * args.nx * args.ny
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        import os

        workers = args.workers or os.cpu_count() or 1
        client = Client(LocalCluster(n_workers=workers, threads_per_worker=1, processes=True))
    with client:
        started = time.perf_counter()
        frame = sweep(client, grid, args.z, args.nx, args.ny, args.model)
        elapsed = time.perf_counter() - started
    print(f"{len(grid)} robots, {poses} poses in {elapsed:.2f} s on Dask ({poses / elapsed:,.0f} poses/s)")
    if args.compare_serial:
        started = time.perf_counter()
        serial = sweep_serial(grid, args.z, args.nx, args.ny, args.model)
        serial_elapsed = time.perf_counter() - started
        print(f"serially: {serial_elapsed:.2f} s ({poses / serial_elapsed:,.0f} poses/s); "
              f"Dask / serial time {elapsed / serial_elapsed:.2f}; same result: {frame.equals(serial)}")
    args.out.mkdir(parents=True, exist_ok=True)
    frame.to_parquet(args.out / "sweep.parquet")
    figure(frame, args.out / "sweep.png", args.z)
    best = frame.sort_values("stable_fraction", ascending=False).head(5)
    print(best.to_string(index=False))
    print(f"wrote {args.out / 'sweep.parquet'} and {args.out / 'sweep.png'}")


if __name__ == "__main__":
    main()
