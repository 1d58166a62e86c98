"""cablestab: tensions and stability of long-span 4-1 cable robots.

A point-mass end-effector hangs from four cables (straight or catenary). For each pose
the core solves the exact min-variance tension distribution within the bounds, and the
stability index Omega_s and Omega_d of the paper (docs/SPEC.md). This package is the
Rust core with numpy arrays in and out; every result column has the name of the pose
record (``cablestab.COLUMNS``), the same as ``cablestab batch`` writes.

Functions (all SI units: m, m/s, m/s^2, N, kg):

- ``Robot(**fields)``, ``Robot.from_file("robot.toml")``: the robot (paper's by default);
- ``evaluate(robot, poses, columns=...)``: the record of many poses, (N, 9) or (N, 12)
  arrays or a DataFrame, on all cores, only the columns asked for;
- ``evaluate_batches(robot, batches)``, ``evaluate_parquet(robot, source, target)``:
  tables larger than memory, batch by batch, in constant memory;
- ``pose(robot, x, y, z, ...)``: one pose;
- ``winch_lengths(robot, poses, times)``: L0_1..L0_4 and their rates along a
  trajectory; ``write_fmu_input(table, path)``: the plant FMU's input file; ``simulate(robot,
  lengths)``: the plant FMU's dynamics driven by those lengths;
- ``speed_limit(robot, poses, directions)``: the speed limit v* at every pose and what
  binds, as ``cablestab batch --speed-limit``;
- ``plan(robot, path, a_max)``: the fastest safe plan along a path, as ``cablestab plan``;
- ``workspace(robot, z, quantity=..., velocity=...)``: a map over the frame at height z,
  as ``cablestab map``;
- ``paper_study()``, ``gra(data)``, ``cable(span, rise, weight, ...)``.

Bad input raises ``InputError`` (a ``ValueError``) whose ``field`` names the value at fault.
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Sequence

import numpy as np

from . import _core
from ._core import CHUNK, COLUMNS, POSE_COLUMNS, InputError, Robot
from ._frames import FORCE_COLUMNS, MOTION_COLUMNS, RobotLike
from ._frames import column_names as _column_names
from ._frames import input_error as _input_error
from ._frames import inputs_of as _inputs_of
from ._frames import is_frame as _is_frame
from ._frames import number_kind as _number_kind
from ._frames import pose_array as _pose_array
from ._frames import real as _real
from ._frames import records as _records
from ._frames import text as _text
from ._frames import with_inputs as _with_inputs
from .batches import BATCH_ROWS, evaluate_batches, evaluate_parquet
from .plant import simulate
from .safe import BINDINGS, plan, speed_limit
from .winch import winch_lengths, write_fmu_input

__all__ = [
    "BATCH_ROWS",
    "BINDINGS",
    "CHUNK",
    "COLUMNS",
    "POSE_COLUMNS",
    "InputError",
    "Robot",
    "cable",
    "evaluate",
    "evaluate_batches",
    "evaluate_parquet",
    "gra",
    "paper_study",
    "plan",
    "pose",
    "simulate",
    "speed_limit",
    "winch_lengths",
    "workspace",
    "write_fmu_input",
]



def evaluate(
    robot: RobotLike,
    poses: Any,
    model: str = "catenary",
    *,
    columns: Optional[Sequence[str]] = None,
    frame: bool = False,
    keep_input: bool = True,
    threads: Optional[int] = None,
) -> Any:
    """The pose record of every pose (docs/SPEC.md section 11), on all cores.

    Parameters
    ----------
    robot : Robot, dict of Robot fields, or None (the paper's camera robot)
    poses : (N, 9) or (N, 12) array, or a pandas DataFrame
        Columns x, y, z [m], vx, vy, vz [m/s], ax, ay, az [m/s^2], and optionally the
        external force fex, fey, fez [N] (``POSE_COLUMNS``). A DataFrame is read by
        these column names (other columns, such as ``t``, are ignored by the core).
    model : "catenary" or "straight"
    columns : names of ``COLUMNS`` and/or ``"reason"`` to compute and return, in
        this order (default: every column, then ``reason``)
    frame : return a pandas DataFrame (with the index of a DataFrame input)
    keep_input : with ``frame=True``, put the input's columns first (all of a
        DataFrame's, or ``POSE_COLUMNS`` of an array)
    threads : at most this many threads (default: all cores; never more than the
        cores or the chunks of ``CHUNK`` poses)

    Returns
    -------
    dict of numpy arrays, one per column asked for: float64 for reals (``T1``..``T4``
    [N], ``omega_s``, ``omega_d``, ...), bool for flags (``feasible``, ``stable``,
    ...), int64 for counts (``weakest_cable``, ``iterations``), and ``reason`` a
    pandas Categorical of texts ("" where nothing is zeroed or clamped; without pandas
    an object array of str). An infeasible pose has zeros and its reason, as
    ``cablestab batch`` writes it.

    Poses run in chunks of ``CHUNK`` (1024), each warm-started along itself, so
    consecutive poses of a trajectory are fastest. Raises ``InputError`` for NaN or
    infinity (``field`` like ``poses[3].vx``), a missing value (NA), a column that is
    not of real numbers (bool, complex, text), a bad shape, no rows, an unknown name
    in ``columns``, a bad robot or model; ``MemoryError`` when the result does not fit
    (``evaluate_batches`` and ``evaluate_parquet`` run in constant memory). The GIL
    is released while the core computes.
    """
    index = poses.index if _is_frame(poses) else None
    array = _pose_array(poses)
    result = _records(robot, array, model, threads, _column_names(columns))
    if not frame:
        return result
    return _with_inputs(result, _inputs_of(poses, array), index, keep_input)


def pose(
    robot: RobotLike,
    x: float,
    y: float,
    z: float,
    vx: float = 0.0,
    vy: float = 0.0,
    vz: float = 0.0,
    ax: float = 0.0,
    ay: float = 0.0,
    az: float = 0.0,
    fex: float = 0.0,
    fey: float = 0.0,
    fez: float = 0.0,
    model: str = "catenary",
    detail: bool = False,
) -> Dict[str, Any]:
    """One pose of ``robot`` (a Robot, a dict of its fields, or None: the paper's):
    position x, y, z [m], velocity vx, vy, vz [m/s], acceleration ax, ay, az
    [m/s^2], external force fex, fey, fez [N]; ``model`` "catenary" or "straight".

    Returns the pose record as a dict of Python numbers (the columns of ``evaluate``
    and ``reason``), or with ``detail=True`` the whole report: the distribution at P
    (per cable ``tension_effector``, ``tension_pulley``, ``horizontal_force``,
    ``length``, ``sag``, ...), the stability factors and indices, the flags; the same
    as ``cablestab pose --json``. Raises ``InputError`` (e.g. a pose under a pulley).
    """
    values = [_real(name, value) for name, value in zip(POSE_COLUMNS, (x, y, z, vx, vy, vz, ax, ay, az, fex, fey, fez))]
    return _core.pose(robot, *values, model, detail)


def _arrays(value: Any) -> Any:
    """Lists of numbers (or of rows of numbers) become numpy arrays, recursively."""
    if isinstance(value, dict):
        return {k: _arrays(v) for k, v in value.items()}
    if isinstance(value, list):
        if value and all(isinstance(v, (int, float, list)) and not isinstance(v, bool) for v in value):
            try:
                array = np.array(value)
            except ValueError:
                array = None
            if array is not None and array.dtype.kind in "fi":
                return array
        return [_arrays(v) for v in value]
    return value


def paper_study(
    robot: RobotLike = None, accel: float = -0.2, duration: float = 10.0, samples: int = 1001
) -> Dict[str, Any]:
    """The paper's study (docs/SPEC.md section 5) of ``robot`` (None: the paper's).

    Both cable models along the spiral with vertical acceleration ``accel`` [m/s^2],
    over ``duration`` [s] in ``samples`` samples. Returns the data of ``cablestab study
    paper --json`` with series as arrays: ``times`` [s], ``positions`` (N, 3) [m],
    ``speeds`` [m/s], ``omega`` (4, N) = Omega_d,11, Omega_d,12, Omega_d,21, Omega_d,22,
    ``epsilon`` and ``epsilon_min``, ``tensions`` (per model ``series`` (N, 4) [N],
    ``min``, ``max``), ``sensitivity`` (Table 4 for zeta 0.5 and 0.6), ``midline_top``
    [m] for straight and catenary.
    """
    return _arrays(_core.paper_study(robot, _real("accel", accel), _real("duration", duration), samples))


def gra(
    data: Any,
    mode: str = "sequences",
    *,
    criteria: Optional[Sequence[str]] = None,
    normalise: str = "min-max",
    zeta: float = 0.5,
    extremes: str = "global",
    weights: Optional[Sequence[float]] = None,
) -> Dict[str, Any]:
    """Grey relational analysis (docs/SPEC.md section 6), as ``cablestab gra``.

    ``data`` is a 2-D array or a DataFrame (rows are samples or alternatives).
    ``mode="sequences"``: column 0 is the reference, the others are compared with it.
    ``mode="decision"``: rows are alternatives, columns criteria, each ``"max"``
    (larger is better) or ``"min"`` in ``criteria`` (default all ``"max"``).
    ``normalise``: "min-max", "initial" or "mean"; ``zeta`` in (0, 1];
    ``extremes``: "global" or "per-sequence"; ``weights``: per sample (sequences) or
    per criterion (decision).

    Returns ``degrees`` (float64) and ``ranks`` (int64, 1 = strongest), one per
    comparison or alternative, and ``names`` when ``data`` is a DataFrame.
    """
    names = None
    if _is_frame(data):
        names = list(data.columns[1:]) if mode == "sequences" else list(data.index)
    try:
        array = np.asarray(data)
        if array.dtype.kind == "O":
            array = array.astype(np.float64)
    except (TypeError, ValueError) as error:
        raise _input_error("data", f"not an array of numbers ({error})") from None
    _number_kind("data", array.dtype, "the array")
    array = array.astype(np.float64, copy=False)
    if array.ndim != 2:
        raise _input_error("data", f"expected a 2-D array, got {array.ndim} dimension(s)")
    result = _core.gra(array, mode, None if criteria is None else list(criteria), normalise, zeta, extremes,
                       None if weights is None else [float(w) for w in weights])
    if names is not None:
        result["names"] = names
    return result


def cable(
    span: float,
    rise: float,
    weight: float,
    *,
    horizontal_force: Optional[float] = None,
    length: Optional[float] = None,
) -> Dict[str, float]:
    """One catenary on its own (docs/SPEC.md section 7), as ``cablestab cable``.

    ``span`` l [m], ``rise`` c of the pulley end over the low end [m], ``weight`` per
    metre w [N/m], and either ``horizontal_force`` H [N] (forward) or ``length`` L [m]
    (H is solved for). Returns ``horizontal_force`` [N], ``tension_effector`` and
    ``tension_pulley`` [N], ``vertical_force_effector`` [N], ``slope_effector``,
    ``slope_pulley``, ``chord_slope``, ``length`` [m], ``sag`` [m], ``sag_ratio``.
    """
    optional = lambda name, value: None if value is None else _real(name, value)
    return _core.cable(_real("span", span), _real("rise", rise), _real("weight", weight),
                       optional("horizontal_force", horizontal_force), optional("length", length))


def workspace(
    robot: RobotLike,
    z: float,
    nx: int = 101,
    ny: int = 91,
    model: str = "catenary",
    *,
    quantity: str = "omega_s",
    velocity: Optional[Sequence[float]] = None,
    speed: Optional[float] = None,
    direction: Optional[Sequence[float]] = None,
) -> Dict[str, np.ndarray]:
    """A map of poses of ``robot`` over its frame at height ``z`` [m], for cables of
    ``model`` "catenary" or "straight", as ``cablestab map``, bit for bit.

    An ``nx`` by ``ny`` grid over the pulleys' bounding box, every cell at rest or
    moving with ``velocity`` (vx, vy, vz) [m/s], or at ``speed`` [m/s] along
    ``direction`` (ux, uy, uz, any length). ``quantity`` is one of "omega_s" (the
    static index), "f_min" (the lowest natural frequency, Hz), "max_tension" (N),
    "omega_d" (the dynamic index at the velocity), "margin" (Omega_d - omega_min) or
    "speed_limit" (v* [m/s] along ``direction``, else along the velocity).

    Returns ``x`` (nx,) and ``y`` (ny,) [m], and (ny, nx) arrays: ``feasible`` (P and
    its midline point Q feasible), ``stable``, ``within_margin`` (bool),
    ``omega_s`` and the ``quantity`` (0 where infeasible). Rows run on all cores.
    Raises ``InputError`` for an unknown quantity, a velocity out of range, a zero
    direction, speed without direction or with velocity, and "speed_limit" with
    neither a direction nor a velocity.
    """
    three = lambda name, value: None if value is None else [_real(f"{name}[{i}]", v) for i, v in
                                                             enumerate(_vector(name, value))]
    return _core.workspace(robot, _real("z", z), nx, ny, _text("model", model), _text("quantity", quantity),
                           three("velocity", velocity),
                           None if speed is None else _real("speed", speed), three("direction", direction))


def _vector(name: str, value: Any) -> list:
    """A 3-vector argument as a list of 3, or an ``InputError`` naming ``name``."""
    try:
        items = list(value)
    except TypeError:
        raise _input_error(name, f"expected 3 numbers, got {value!r}") from None
    if len(items) != 3:
        raise _input_error(name, f"expected 3 numbers, got {len(items)}")
    return items
