"""Type stubs of the native module `cablestab._core` (see `cablestab` for the documented API)."""

import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

class InputError(ValueError):
    """A value the core cannot work with; `field` names it (e.g. `robot.tension_min`, `poses[3].vx`)."""

    field: str

COLUMNS: List[Tuple[str, str, str, str]]
"""The pose record: (name, unit, kind, description), kind one of "flag", "count", "real"."""
POSE_COLUMNS: List[str]
"""Input columns of a pose: x, y, z, vx, vy, vz, ax, ay, az, fex, fey, fez."""
CHUNK: int
"""Poses of one warm-started run in `evaluate`."""

RobotLike = Union["Robot", Mapping[str, Any], None]

class Robot:
    def __init__(self, spec: Optional[Mapping[str, Any]] = None, **fields: Any) -> None: ...
    @staticmethod
    def from_file(path: Union[str, os.PathLike[str]]) -> "Robot": ...
    def to_dict(self) -> Dict[str, Any]: ...
    def __eq__(self, other: object) -> bool: ...
    def __reduce__(self) -> Tuple[Any, Tuple[Dict[str, Any]]]: ...

def evaluate(
    robot: RobotLike,
    poses: npt.NDArray[np.float64],
    model: str = "catenary",
    threads: Optional[int] = None,
    columns: Optional[Sequence[str]] = None,
    first_row: Optional[int] = None,
) -> Tuple[Dict[str, np.ndarray], List[str]]:
    """The columns asked for (all by default) and `reason` as int32 codes into the
    returned list of distinct reasons ("" first)."""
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
) -> Dict[str, Any]: ...
def paper_study(
    robot: RobotLike = None, accel: float = -0.2, duration: float = 10.0, samples: Optional[int] = None
) -> Dict[str, Any]:
    """`samples` None means 1001."""
def gra(
    data: npt.NDArray[np.float64],
    mode: str = "sequences",
    criteria: Optional[Sequence[str]] = None,
    normalise: str = "min-max",
    zeta: float = 0.5,
    extremes: str = "global",
    weights: Optional[Sequence[float]] = None,
) -> Dict[str, np.ndarray]: ...
def cable(
    span: float,
    rise: float,
    weight: float,
    horizontal_force: Optional[float] = None,
    length: Optional[float] = None,
) -> Dict[str, float]: ...
def workspace(
    robot: RobotLike,
    z: float,
    nx: Optional[int] = None,
    ny: Optional[int] = None,
    model: str = "catenary",
    quantity: str = "omega_s",
    velocity: Optional[Sequence[float]] = None,
    speed: Optional[float] = None,
    direction: Optional[Sequence[float]] = None,
) -> Dict[str, np.ndarray]:
    """`nx`, `ny` None mean 101 and 91."""
def speed_limit(
    robot: RobotLike,
    poses: npt.NDArray[np.float64],
    directions: Optional[npt.NDArray[np.float64]] = None,
    accelerations: Optional[npt.NDArray[np.float64]] = None,
    curvatures: Optional[npt.NDArray[np.float64]] = None,
    model: str = "catenary",
    threads: Optional[int] = None,
) -> Tuple[Dict[str, np.ndarray], List[str]]:
    """`speed_limit`, `speed_limit_binding`, `speed_limit_cable` and `binding` as int32
    codes into the returned list of texts."""
def plan(
    robot: RobotLike,
    path: Optional[npt.NDArray[np.float64]],
    a_max: float,
    v_max: Optional[float] = None,
    start_speed: float = 0.0,
    end_speed: float = 0.0,
    points: Optional[int] = None,
    per_interval: Optional[int] = None,
    curve: str = "spline",
    model: str = "catenary",
    omega_min: Optional[float] = None,
    cable_stiffness: Optional[float] = None,
    winches: bool = True,
    jerk_max: Optional[float] = None,
) -> Dict[str, Any]:
    """`path` None is the paper's spiral; `points` None means 200, `per_interval` None 1."""
def simulate(
    robot: RobotLike,
    times: npt.NDArray[np.float64],
    lengths: npt.NDArray[np.float64],
    model: str = "catenary",
    damping: float = 1.0,
    axial_damping_ratio: float = 0.0,
    tolerance: float = 1e-9,
    position: Optional[Sequence[float]] = None,
    velocity: Optional[Sequence[float]] = None,
    guess: Optional[Sequence[float]] = None,
) -> Dict[str, np.ndarray]: ...
