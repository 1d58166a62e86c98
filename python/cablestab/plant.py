"""The plant from Python: the core's dynamics of the plant FMU (docs/SPEC.md section 13)
driven by a table of winch lengths."""

from __future__ import annotations

from typing import Any, Optional, Sequence

import numpy as np

from . import _core
from ._frames import RobotLike, input_error, is_frame
from .winch import LENGTHS


def simulate(
    robot: RobotLike,
    lengths: Any,
    times: Any = None,
    model: str = "catenary",
    *,
    damping: float = 1.0,
    axial_damping_ratio: float = 0.0,
    tolerance: float = 1e-9,
    position: Optional[Sequence[float]] = None,
    velocity: Optional[Sequence[float]] = None,
    guess: Optional[Sequence[float]] = None,
) -> Any:
    """Drives the plant of ``robot`` (its ``cable_stiffness`` is required) with the
    winch ``lengths``: a DataFrame with ``time`` and ``L0_1``..``L0_4`` (as
    ``winch_lengths`` gives), or an (N, 4) array with the sample ``times`` [s].

    One Co-Simulation step per pair of samples, each sample's lengths held over its
    step, as an FMU importer feeds the plant FMU; the plant FMU's defaults for
    ``model``, ``damping`` [N s/m], ``axial_damping_ratio`` and ``tolerance`` [m].
    The plant starts at rest on the first lengths (forward statics, Newton from
    ``guess`` [m] when given: the plant FMU's ``start_at_rest`` starts from its x0, y0,
    z0, default 28.5, 20, 10), or at ``position`` [m] with ``velocity`` [m/s] (to
    start on a moving trajectory). Driven by the same lengths at the same steps, it
    gives the plant FMU's Co-Simulation outputs bit for bit. Returns a DataFrame: ``time``,
    ``x, y, z``, ``vx, vy, vz``, the tensions ``T1..T4`` (end-effector) and
    ``TB1..TB4`` (pulley) [N], ``slack1..slack4``, ``events`` (cables going slack or
    taut inside the step that ends at the row) and ``energy`` [J]. Raises
    ``InputError`` naming the row the plant cannot follow (``lengths[k]``).
    """
    import pandas as pd

    if is_frame(lengths):
        missing = [c for c in LENGTHS if c not in lengths.columns]
        if missing:
            raise input_error("lengths", f"missing column(s) {', '.join(missing)}")
        if times is None:
            if "time" not in lengths.columns:
                raise input_error("times", "give the sample times (or a column time)")
            times = lengths["time"]
        lengths = lengths[LENGTHS]
    try:
        table = np.ascontiguousarray(np.asarray(lengths, dtype=np.float64))
        stamps = np.ascontiguousarray(np.asarray(times, dtype=np.float64))
    except (TypeError, ValueError) as error:
        raise input_error("lengths", f"not an array of numbers ({error})") from None
    if table.ndim != 2 or stamps.ndim != 1:
        raise input_error("lengths", f"expected (N, 4) lengths and (N,) times, got {table.shape} and {stamps.shape}")
    start = None if position is None else [float(v) for v in position]
    speed = None if velocity is None else [float(v) for v in velocity]
    first = None if guess is None else [float(v) for v in guess]
    result = _core.simulate(robot, stamps, table, model, damping, axial_damping_ratio, tolerance, start, speed,
                            first)
    return pd.DataFrame(result)
