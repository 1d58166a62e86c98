"""The pose tables of the package's functions: numpy arrays and DataFrames in, checked
and converted to float64 for the core; the core's lean result out as a dict or a
DataFrame."""

from __future__ import annotations

from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np

from . import _core
from ._core import InputError, POSE_COLUMNS, Robot

RobotLike = Union[Robot, Mapping[str, Any], None]

#: Positions, velocities and accelerations: the columns of an (N, 9) pose array.
MOTION_COLUMNS: List[str] = POSE_COLUMNS[:9]
#: The external force: the three more columns of an (N, 12) pose array.
FORCE_COLUMNS: List[str] = POSE_COLUMNS[9:]


def input_error(field: str, message: str) -> InputError:
    error = InputError(f"{field}: {message}")
    error.field = field
    return error


def real(field: str, value: Any) -> float:
    """A scalar argument as a float; a bool, a complex number, text or anything else
    that is not a real number is an `InputError` naming `field` (Python would take
    `True` as 1, and the core's conversion would raise a bare TypeError)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise input_error(field, f"must be a real number, got {value!r}")
    return float(value)


def text(field: str, value: Any) -> str:
    """A named choice (a model, a quantity, a curve) as a str, or an `InputError`
    naming `field` (the core's conversion would raise a bare TypeError)."""
    if not isinstance(value, str):
        raise input_error(field, f"must be a name (a str), got {value!r}")
    return value


def is_frame(value: Any) -> bool:
    return type(value).__name__ == "DataFrame" and hasattr(value, "columns")


def number_kind(field: str, dtype: Any, what: str) -> None:
    """Refuses a dtype that is not a real number: bools, complex, text, dates."""
    kind = getattr(dtype, "kind", "O")
    if kind not in "fiu":
        raise input_error(field, f"{what} has dtype {dtype}, expected real numbers (float or int)")


def frame_column(frame: Any, name: str) -> np.ndarray:
    """Column `name` of a DataFrame as float64; a missing value (NA) of a nullable
    column is named by its row (its position, counted from 0)."""
    column = frame[name]
    number_kind(f"poses.{name}", column.dtype, f"column {name}")
    if not isinstance(column.dtype, np.dtype):
        missing = np.asarray(column.isna(), dtype=bool)
        if missing.any():
            raise input_error(f"poses[{int(np.argmax(missing))}].{name}", "is missing (NA)")
    return column.to_numpy(dtype=np.float64)


def frame_poses(poses: Any) -> np.ndarray:
    """The pose columns of a DataFrame, read by name, as an (N, 9|12) float64 array."""
    missing = [c for c in MOTION_COLUMNS if c not in poses.columns]
    if missing:
        raise input_error("poses", f"missing column(s) {', '.join(missing)} (need {', '.join(MOTION_COLUMNS)})")
    forces = [c in poses.columns for c in FORCE_COLUMNS]
    if any(forces) and not all(forces):
        raise input_error("poses", "give all of fex, fey, fez or none")
    names = MOTION_COLUMNS + (FORCE_COLUMNS if all(forces) else [])
    array = np.empty((len(poses), len(names)), dtype=np.float64)
    for k, name in enumerate(names):
        array[:, k] = frame_column(poses, name)
    return array


def pose_array(poses: Any) -> np.ndarray:
    """The poses as a float64 (N, 9|12) array; a DataFrame is read by column name.
    Only real numbers pass: bools, complex numbers, text and missing values are
    refused, naming them."""
    if is_frame(poses):
        return frame_poses(poses)
    try:
        array = np.asarray(poses)
        if array.dtype.kind == "O":
            array = array.astype(np.float64)
    except (TypeError, ValueError) as error:
        raise input_error("poses", f"not an array of numbers ({error})") from None
    number_kind("poses", array.dtype, "the array")
    if array.ndim != 2:
        raise input_error("poses", f"expected a 2-D (N, 9) or (N, 12) array, got {array.ndim} dimension(s)")
    return array.astype(np.float64, copy=False)


def column_names(columns: Optional[Sequence[str]]) -> Optional[List[str]]:
    """`columns=` as a list of names (checked by the core against ``COLUMNS``)."""
    if columns is None:
        return None
    if isinstance(columns, str):
        raise input_error("columns", f"expected a list of column names, got the string {columns!r}")
    try:
        names = list(columns)
    except TypeError:
        raise input_error("columns", f"expected a list of column names, got {type(columns).__name__}") from None
    for name in names:
        if not isinstance(name, str):
            raise input_error("columns", f"column names are strings, got {name!r}")
    return names


def reasons(codes: np.ndarray, table: List[str]) -> Any:
    """The reasons as a pandas Categorical (codes into the distinct texts), or without
    pandas an object array of those texts (each text one shared str)."""
    try:
        import pandas as pd
    except ImportError:
        return np.array(table, dtype=object)[codes]
    return pd.Categorical.from_codes(codes, categories=table)


def records(robot: RobotLike, array: np.ndarray, model: str, threads: Optional[int],
             names: Optional[List[str]], first_row: int = 0) -> Dict[str, Any]:
    """The core's lean result, in the order asked for, `reason` a categorical."""
    result, table = _core.evaluate(robot, array, model, threads, names, first_row)
    if "reason" in result:
        result["reason"] = reasons(result["reason"], table)
    order = names if names is not None else list(result)
    return {name: result[name] for name in order}


def inputs_of(table: Any, array: np.ndarray) -> Any:
    """The input columns a result keeps: a DataFrame's own, or ``POSE_COLUMNS`` of an
    array (as a DataFrame)."""
    if is_frame(table):
        return table
    import pandas as pd

    return pd.DataFrame(array, columns=POSE_COLUMNS[: array.shape[1]])


def with_inputs(result: Dict[str, Any], inputs: Any, index: Any, keep_input: bool) -> Any:
    """The result as a DataFrame, after the input's columns when `keep_input`."""
    import pandas as pd

    out = pd.DataFrame(result, index=index)
    if not keep_input:
        return out
    clash = [c for c in out.columns if c in inputs.columns]
    if clash:
        raise input_error("poses", f"input column(s) {', '.join(map(str, clash))} have the names of result "
                                    "columns; rename them or pass keep_input=False")
    return pd.concat([inputs, out], axis=1)
