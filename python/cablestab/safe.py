"""Safe speed from Python: the speed limit at many poses (docs/SPEC.md section 14.2)
and the fastest safe plan along a path (section 15), the core's, as ``cablestab batch
--speed-limit`` and ``cablestab plan`` compute them."""

from __future__ import annotations

from typing import Any, Optional

import numpy as np

from . import _core
from ._frames import FORCE_COLUMNS, MOTION_COLUMNS, RobotLike, frame_column, input_error, is_frame, number_kind
from ._frames import pose_array, real, reasons, text

#: What binds above v*, by ``speed_limit_binding`` (0: not computed).
BINDINGS = ["not computed", "v_max", "margin", "T_min", "T_max", "sag limit", "equilibrium", "midline point Q"]


def _array(field: str, value: Any) -> np.ndarray:
    """`value` as a float64 array; bools, complex numbers, text are an `InputError`
    naming `field`."""
    try:
        array = np.asarray(value)
        if array.dtype.kind == "O":
            array = array.astype(np.float64)
    except (TypeError, ValueError) as error:
        raise input_error(field, f"not an array of numbers ({error})") from None
    number_kind(field, array.dtype, "the array")
    return np.ascontiguousarray(array, dtype=np.float64)


def _numbers(field: str, value: Any, shapes: list) -> np.ndarray:
    """`value` as a float64 array of one of `shapes` (the first taken as the full one, the
    others broadcast to it); anything else is an `InputError` naming `field`."""
    array = _array(field, value)
    if array.shape not in [tuple(s) for s in shapes]:
        wanted = " or ".join(str(tuple(s)) for s in shapes)
        raise input_error(field, f"expected shape {wanted}, got {array.shape}")
    return np.ascontiguousarray(np.broadcast_to(array.astype(np.float64), shapes[0]))


def _poses(poses: Any) -> np.ndarray:
    """The poses as an (N, 9|12) float64 array; positions alone ((N, 3), or a DataFrame
    with x, y, z but no velocities) are poses at rest."""
    if is_frame(poses) and not all(c in poses.columns for c in MOTION_COLUMNS[3:]):
        missing = [c for c in MOTION_COLUMNS[:3] if c not in poses.columns]
        if missing:
            raise input_error("poses", f"missing column(s) {', '.join(missing)}")
        forces = FORCE_COLUMNS if all(c in poses.columns for c in FORCE_COLUMNS) else []
        array = np.zeros((len(poses), 12 if forces else 9))
        for k, name in enumerate(MOTION_COLUMNS[:3]):
            array[:, k] = frame_column(poses, name)
        for k, name in enumerate(forces):
            array[:, 9 + k] = frame_column(poses, name)
        return array
    array = pose_array(poses)
    if array.shape[1] not in (3, 9, 12):
        raise input_error("poses", f"expected an (N, 3), (N, 9) or (N, 12) array, got {array.shape[1]} columns")
    if array.shape[1] == 3:
        return np.hstack([array, np.zeros((len(array), 6))])
    return np.ascontiguousarray(array)


def speed_limit(
    robot: RobotLike,
    poses: Any,
    directions: Any = None,
    accelerations: Any = None,
    curvatures: Any = None,
    model: str = "catenary",
    *,
    binding: bool = False,
    threads: Optional[int] = None,
) -> Any:
    """The speed limit v* [m/s] at every pose (docs/SPEC.md section 14.2): the largest
    speed at which the pose stays feasible, stable, within the margin (Omega_d >=
    ``omega_min``) and below v_max, found to 1e-10 relative by a scan of [0, v_max]
    and a bisection on the core's constraints.

    Parameters
    ----------
    robot : Robot, dict of Robot fields, or None (the paper's camera robot)
    poses : (N, 3) positions [m], an (N, 9) or (N, 12) pose array, or a DataFrame (as
        in ``evaluate``); the external force fex, fey, fez [N] is taken from it
    directions : (N, 3) or (3,) directions of motion (any length, not zero). Without
        them each pose's own motion is used, as ``cablestab batch --speed-limit``
        does: the direction of its velocity, the part of its acceleration along it
        and the curvature its normal part gives (a pose at rest has none: v* 0, not
        computed)
    accelerations : (N,) or scalar tangential acceleration [m/s^2] along the
        direction (default 0; negative: braking); only with ``directions``
    curvatures : (N, 3) or (3,) curvature vector of the path [1/m] (towards the
        centre, |kappa| = 1/radius; default 0: straight); only with ``directions``
    model : "catenary" or "straight"
    binding : also return what binds
    threads : at most this many threads (default: all cores)

    Returns
    -------
    float64 array (N,) of v*, or with ``binding=True`` a dict of it
    (``speed_limit``) and ``speed_limit_binding`` (int64: 1 v_max, 2 margin, 3 T_min,
    4 T_max, 5 sag limit, 6 equilibrium, 7 midline point Q, 0 not computed),
    ``speed_limit_cable`` (int64, 1..4, 0 when no cable binds) and ``binding``, a
    pandas Categorical of the texts (which cable and bound, "not admissible at rest:
    ..." when v* is 0 because the pose fails at rest, "not computed: ..." and why).
    These are ``batch --speed-limit``'s columns, bit for bit.

    Raises ``InputError`` for NaN or infinity (``poses[3].vx``, ``directions[3]``), a
    zero direction, wrong shapes or dtypes, no rows, accelerations or curvatures
    without directions, a bad robot or model.
    """
    array = _poses(poses)
    rows = len(array)
    if directions is None:
        for name, value in (("accelerations", accelerations), ("curvatures", curvatures)):
            if value is not None:
                raise input_error(name, "give it with directions (without, each pose's own motion is used)")
        d = a = k = None
    else:
        d = _numbers("directions", directions, [(rows, 3), (3,)])
        a = None if accelerations is None else _numbers("accelerations", accelerations, [(rows,), ()])
        k = None if curvatures is None else _numbers("curvatures", curvatures, [(rows, 3), (3,)])
    result, table = _core.speed_limit(robot, array, d, a, k, text("model", model), threads)
    if not binding:
        return result["speed_limit"]
    result["binding"] = reasons(result["binding"], table)
    return result


def plan(
    robot: RobotLike,
    path: Any,
    a_max: float,
    *,
    v_max: Optional[float] = None,
    jerk_max: Optional[float] = None,
    start_speed: float = 0.0,
    end_speed: float = 0.0,
    points: int = 200,
    per_interval: int = 1,
    curve: str = "spline",
    model: str = "catenary",
    omega_min: Optional[float] = None,
    cable_stiffness: Optional[float] = None,
    winches: bool = True,
) -> Any:
    """The fastest safe plan along ``path`` (docs/SPEC.md section 15: TOPP-RA on the
    core's pose evaluation), the same as ``cablestab plan``, bit for bit.

    Every pose on the way is feasible, stable and has Omega_d >= ``omega_min``, with
    |v| <= ``v_max`` and |a| <= ``a_max``, starting at ``start_speed`` and ending at
    ``end_speed``.

    Parameters
    ----------
    robot : Robot, dict of Robot fields, or None (the paper's camera robot)
    path : (N, 3) waypoints x, y, z [m] (at least 2, each differing from the one
        before, inside the workspace), a DataFrame with columns x, y, z, or
        ``"spiral"`` (the paper's spiral, 10 s)
    a_max : largest acceleration |a| [m/s^2], > 0
    v_max : largest speed |v| [m/s] (default: the robot's ``speed_max``)
    jerk_max : largest jerk [m/s^3] on every grid interval (docs/SPEC.md section
        15.7: a pass after TOPP-RA, not time-optimal; default: no bound)
    start_speed, end_speed : speeds at the ends [m/s] (default at rest)
    points : grid points along the path (2..100000)
    per_interval : poses per grid interval in the result (1..1000)
    curve : "spline" (natural cubic spline through the waypoints) or "polyline"
        (straight segments, a stop at every corner)
    model : "catenary" or "straight"
    omega_min : the least Omega_d accepted, in [0, 1) (default: the robot's)
    cable_stiffness : axial stiffness EA [N] of the winch lengths (default: the
        robot's, else inextensible)
    winches : compute the winch lengths of the poses (``attrs["winches"]``)

    Returns
    -------
    pandas DataFrame of the plan's poses: ``t`` [s], ``x, y, z``, ``vx, vy, vz``,
    ``ax, ay, az`` (``cablestab batch``'s input; ``evaluate`` re-checks it). Its
    ``attrs`` hold ``duration`` [s], ``evaluations`` (poses the core evaluated),
    ``repairs``, ``profile`` (a DataFrame per grid point: ``s``, ``t``, ``x, y, z``,
    ``speed`` beside ``speed_limit`` (the limit curve) [m/s], and ``phase`` and
    ``limit`` of the interval that starts there, categoricals), ``segments`` (the runs
    of one binding, as ``plan --json``) and ``winches`` (``time``, ``L0_1``..``L0_4``
    [m], the plant FMU's input table; with ``winches=True``) and, with ``jerk_max``,
    ``jerk`` (what the bound did: the durations and largest jerks, as ``plan --json``).

    Raises ``InputError`` naming the keyword (``a_max``, ``omega_min``, ...) or the
    waypoint (``path[3]``, counted from 0: NaN, repeated, outside the workspace);
    ``path`` when a point fails even at rest (its message names it and why).
    """
    import pandas as pd

    values = {"a_max": a_max, "start_speed": start_speed, "end_speed": end_speed}
    values.update({n: v for n, v in (("v_max", v_max), ("jerk_max", jerk_max), ("omega_min", omega_min),
                                     ("cable_stiffness", cable_stiffness)) if v is not None})
    checked = {name: real(name, value) for name, value in values.items()}
    if isinstance(path, str):
        if path != "spiral":
            raise input_error("path", f'expected waypoints or "spiral", got {path!r}')
        waypoints = None
    else:
        if is_frame(path):
            missing = [c for c in "xyz" if c not in path.columns]
            if missing:
                raise input_error("path", f"missing column(s) {', '.join(missing)} (need x, y, z)")
            path = np.column_stack([frame_column(path, c) for c in "xyz"])
        waypoints = _array("path", path)
        if waypoints.ndim != 2 or waypoints.shape[1] != 3:
            raise input_error("path", f"expected an (N, 3) array of x, y, z waypoints, got {waypoints.shape}")
    result = _core.plan(robot, waypoints, checked["a_max"], checked.get("v_max"), checked["start_speed"],
                        checked["end_speed"], points, per_interval, text("curve", curve), text("model", model),
                        checked.get("omega_min"), checked.get("cable_stiffness"), bool(winches),
                        checked.get("jerk_max"))
    poses = pd.DataFrame(result["poses"])
    profile = pd.DataFrame(result["profile"])
    for name in ("phase", "limit"):
        profile[name] = pd.Categorical(profile[name])
    poses.attrs.update(duration=result["duration"], evaluations=result["evaluations"],
                       repairs=result["repairs"], profile=profile, segments=result["segments"])
    if "jerk" in result:
        poses.attrs["jerk"] = result["jerk"]
    if winches:
        poses.attrs["winches"] = pd.DataFrame(result["winches"])
    return poses
