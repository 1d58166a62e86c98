"""Design sweeps: a grid of robots from a small declarative spec, each robot's
workspace at one height summarised in a row, ranked by one objective, in this process
or on a ``dask.distributed`` cluster (the same bits either way).

A spec is a dict, or a TOML file of the same shape::

    [base]                      # optional: Robot fields every design starts from
    tension_max = 9000.0

    [grid]                      # every combination of these values, the first slowest
    pulley_height = [16.0, 20.0, 24.0]
    end_effector_mass = [20.0, 40.0]
    cable_stiffness = [1.0e5, 1.0e6]

    [workspace]                 # the static poses each design is judged on
    z = 10.0
    nx = 101
    ny = 91
    model = "catenary"

    [rank]
    objective = "stable_fraction"   # one of METRICS
    sense = "max"                   # or "min"
    best = 5

A grid field is any field of ``Robot`` (``cable_density``, ``tension_min``,
``cable_stiffness``, ``pulleys``, ...), ``weights.p1`` (and ``p2``, ``q1``, ``q2``),
or one of the frame's shape: ``pulley_height`` (every pulley at this z),
``frame_x`` and ``frame_y`` (the frame's length along x or y, the pulleys stretched
about the first one's x or y).
"""

from __future__ import annotations

import itertools
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np

from . import evaluate
from ._core import Robot
from ._frames import input_error

#: What each design's row reports besides its design.
METRICS = ["poses", "feasible_fraction", "stable_fraction", "omega_s_min", "omega_s_median", "tension_max"]
#: Grid fields that set the frame's shape rather than one Robot field.
FRAME_FIELDS = ["pulley_height", "frame_x", "frame_y"]
#: The sections of a spec and their defaults.
DEFAULTS: Dict[str, Dict[str, Any]] = {
    "base": {},
    "grid": {},
    "workspace": {"z": 10.0, "nx": 101, "ny": 91, "model": "catenary"},
    "rank": {"objective": "stable_fraction", "sense": "max", "best": 5},
}
_WEIGHTS = ["p1", "p2", "q1", "q2"]


def _grid_fields() -> List[str]:
    fields = list(Robot().to_dict())
    return fields + [f"weights.{w}" for w in _WEIGHTS] + FRAME_FIELDS


def load_spec(spec: Union[Mapping[str, Any], str, "os.PathLike[str]"]) -> Dict[str, Any]:
    """The spec (a dict, or the path of a TOML file) checked and completed with the
    defaults. Raises ``InputError`` naming the part at fault (``sweep.grid.mass``)."""
    if not isinstance(spec, Mapping):
        spec = _read_toml(spec)
    unknown = [k for k in spec if k not in DEFAULTS]
    if unknown:
        raise input_error(f"sweep.{unknown[0]}", f"unknown section (expected one of {', '.join(DEFAULTS)})")
    out = {name: {**defaults, **dict(spec.get(name, {}))} for name, defaults in DEFAULTS.items()}
    _check_grid(out["grid"])
    for section in ["workspace", "rank"]:
        extra = [k for k in out[section] if k not in DEFAULTS[section]]
        if extra:
            raise input_error(f"sweep.{section}.{extra[0]}",
                              f"unknown field (expected one of {', '.join(DEFAULTS[section])})")
    if out["rank"]["objective"] not in METRICS:
        raise input_error("sweep.rank.objective", f"expected one of {', '.join(METRICS)}, "
                                                  f"got {out['rank']['objective']!r}")
    if out["rank"]["sense"] not in ("max", "min"):
        raise input_error("sweep.rank.sense", f"expected max or min, got {out['rank']['sense']!r}")
    best = out["rank"]["best"]
    if isinstance(best, bool) or not isinstance(best, int) or best < 1:
        raise input_error("sweep.rank.best", f"must be a whole number of at least 1, got {best!r}")
    return out


def _read_toml(path: Any) -> Dict[str, Any]:
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        import tomli as tomllib  # type: ignore[no-redef]
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError) as error:
        raise input_error(str(path), str(error)) from None


def _check_grid(grid: Dict[str, Any]) -> None:
    known = _grid_fields()
    for field, values in grid.items():
        if field not in known:
            raise input_error(f"sweep.grid.{field}", f"unknown field (expected one of {', '.join(known)})")
        if isinstance(values, (str, bytes)) or not isinstance(values, Sequence) or len(values) == 0:
            raise input_error(f"sweep.grid.{field}", f"expected a non-empty list of values, got {values!r}")


def designs(spec: Mapping[str, Any]) -> List[Dict[str, Any]]:
    """Every combination of the grid's values, the first field slowest."""
    grid = load_spec(spec)["grid"]
    names = list(grid)
    return [dict(zip(names, values)) for values in itertools.product(*grid.values())]


def robot_fields(base: Mapping[str, Any], design: Mapping[str, Any]) -> Dict[str, Any]:
    """The Robot fields of one design: the paper's robot, then `base`, then the
    design (frame shape first, so a design's own `pulleys` would be stretched)."""
    fields = Robot(dict(base)).to_dict()
    pulleys = np.asarray(fields["pulleys"], dtype=float)
    if "pulleys" in design:
        pulleys = np.asarray(design["pulleys"], dtype=float)
    for axis, name in [(0, "frame_x"), (1, "frame_y")]:
        if name in design:
            low, high = pulleys[:, axis].min(), pulleys[:, axis].max()
            if high == low:
                raise input_error(f"sweep.grid.{name}", "the base pulleys have no extent along this axis")
            pulleys[:, axis] = low + (pulleys[:, axis] - low) * (float(design[name]) / (high - low))
    if "pulley_height" in design:
        pulleys[:, 2] = float(design["pulley_height"])
    fields["pulleys"] = pulleys.tolist()
    weights = dict(fields["weights"])
    for name, value in design.items():
        if name.startswith("weights."):
            weights[name.split(".", 1)[1]] = value
        elif name not in FRAME_FIELDS and name != "pulleys":
            fields[name] = value
    fields["weights"] = weights
    return fields


def _robot(base: Mapping[str, Any], design: Mapping[str, Any]) -> Robot:
    """The validated robot of a design; a bad one is named with its design."""
    try:
        return Robot(robot_fields(base, design))
    except Exception as error:
        field = getattr(error, "field", "sweep.grid")
        raise input_error(field, f"{str(error).removeprefix(field + ': ')} (design {dict(design)})") from None


def plane_poses(robot: Robot, z: float, nx: int, ny: int) -> np.ndarray:
    """Static poses (N, 9) on an nx x ny grid over the pulleys' bounding box at height
    z, row after row (neighbours follow each other, which the warm start likes)."""
    pulleys = np.asarray(robot.to_dict()["pulleys"])
    xs = np.linspace(pulleys[:, 0].min(), pulleys[:, 0].max(), nx)
    ys = np.linspace(pulleys[:, 1].min(), pulleys[:, 1].max(), ny)
    gx, gy = np.meshgrid(xs, ys)
    poses = np.zeros((nx * ny, 9))
    poses[:, 0], poses[:, 1], poses[:, 2] = gx.ravel(), gy.ravel(), z
    return poses


_RECORD = ["feasible", "stable", "omega_s", "TB1", "TB2", "TB3", "TB4"]


def summarise(base: Mapping[str, Any], design: Mapping[str, Any], workspace: Mapping[str, Any],
              threads: Optional[int] = None) -> Dict[str, Any]:
    """One design's row: its values and the metrics of its workspace plane, for the
    robot of ``design`` over the fields ``base`` (``robot_fields``), the poses of the
    spec's ``workspace`` section, on at most ``threads`` threads. A design with no
    stable (or feasible) pose has missing statistics, never made-up ones."""
    robot = _robot(base, design)
    poses = plane_poses(robot, float(workspace["z"]), int(workspace["nx"]), int(workspace["ny"]))
    record = evaluate(robot, poses, model=workspace["model"], columns=_RECORD, threads=threads)
    stable, feasible = record["stable"], record["feasible"]
    omega = record["omega_s"][stable]
    pulley_tensions = np.column_stack([record[f"TB{i}"] for i in range(1, 5)])[feasible]
    row: Dict[str, Any] = {name: _cell(value) for name, value in design.items()}
    row["poses"] = len(stable)
    row["feasible_fraction"] = float(feasible.mean())
    row["stable_fraction"] = float(stable.mean())
    row["omega_s_min"] = float(omega.min()) if omega.size else None
    row["omega_s_median"] = float(np.median(omega)) if omega.size else None
    row["tension_max"] = float(pulley_tensions.max()) if pulley_tensions.size else None
    return row


def _cell(value: Any) -> Any:
    """A design value as a table cell (a pulley list as text)."""
    return repr(value) if isinstance(value, (list, tuple)) else value


def table(rows: List[Dict[str, Any]], spec: Mapping[str, Any]) -> Any:
    """The rows as a DataFrame: the grid's fields, then ``METRICS``; missing statistics
    are pandas' NA (nullable Float64)."""
    import pandas as pd

    frame = pd.DataFrame(rows, columns=list(load_spec(spec)["grid"]) + METRICS)
    return frame.astype({name: "Float64" for name in ["omega_s_min", "omega_s_median", "tension_max"]})


def best(frame: Any, spec: Mapping[str, Any]) -> Any:
    """The ``rank.best`` best designs by ``rank.objective`` (largest first for
    ``sense = "max"``); ties keep the grid's order, designs without a value come last."""
    rank = load_spec(spec)["rank"]
    ordered = frame.sort_values(rank["objective"], ascending=rank["sense"] == "min", kind="mergesort",
                                na_position="last")
    return ordered.head(rank["best"])


def run_serial(spec: Mapping[str, Any]) -> Any:
    """The sweep of ``spec`` (a dict or a TOML path, see ``load_spec``) in this
    process, one design after another (each on all cores)."""
    spec = load_spec(spec)
    rows = [summarise(spec["base"], d, spec["workspace"]) for d in designs(spec)]
    return table(rows, spec)


def run_on(client: Any, spec: Mapping[str, Any]) -> Any:
    """The sweep of ``spec`` mapped over a ``dask.distributed`` ``client``, one task per design, each
    on one thread (the workers are the parallelism). The designs are checked here
    first, so a bad spec fails before any task runs."""
    spec = load_spec(spec)
    grid = designs(spec)
    for design in grid:
        _robot(spec["base"], design)
    futures = client.map(summarise, [spec["base"]] * len(grid), grid, [spec["workspace"]] * len(grid),
                         threads=1, pure=False)
    return table(client.gather(futures), spec)


def run_distributed(spec: Mapping[str, Any], scheduler: Optional[str] = None, workers: Optional[int] = None) -> Any:
    """The sweep of ``spec`` on the scheduler at address ``scheduler`` (its workers need
    ``cablestab``), or on a ``LocalCluster`` of ``workers`` processes (default one per
    core), one thread each. The cluster this starts is closed before returning, the
    client first, so no connection is left to fail."""
    from dask.distributed import Client, LocalCluster

    if scheduler is not None:
        with Client(scheduler) as client:
            return run_on(client, spec)
    import os

    count = workers or os.cpu_count() or 1
    with LocalCluster(n_workers=count, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            return run_on(client, spec)
