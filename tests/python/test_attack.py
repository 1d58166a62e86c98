"""A bounded generated attack over the Python package: robots, poses, counts and cables
drawn from a fixed seed among ordinary and edge values (zero, negative, 1e-300,
subnormal, 1e300, NaN, infinity, bools, complex numbers, text). Every call either
returns finite numbers (and, for a pose record, residuals within the solver's check) or
raises `InputError` naming a field; nothing else escapes, and nothing crashes."""

import math

import numpy as np

import cablestab

SEED = 20261221
CASES = 300
EDGES = [0.0, -1.0, 1e-300, 5e-324, 1e300, -1e300, math.nan, math.inf, -math.inf, True, 1e5j, "1"]


def draw(rng, ordinary):
    """An ordinary value most of the time, an edge value otherwise."""
    if rng.random() < 0.7:
        return ordinary(rng)
    return EDGES[rng.integers(len(EDGES))]


ROBOT_FIELDS = {
    "cable_density": lambda r: r.uniform(0.01, 3.0),
    "end_effector_mass": lambda r: r.uniform(1.0, 200.0),
    "tension_min": lambda r: r.uniform(0.0, 100.0),
    "tension_max": lambda r: r.uniform(1e3, 1e5),
    "sag_ratio_max": lambda r: r.uniform(0.01, 0.5),
    "gravity": lambda r: r.uniform(1.0, 20.0),
    "speed_max": lambda r: r.uniform(1.0, 30.0),
    "cable_stiffness": lambda r: r.uniform(1e5, 1e9),
    "omega_min": lambda r: r.uniform(0.0, 0.05),
}


def robot(rng):
    """A robot from a few drawn fields (the others the paper's), or an InputError."""
    names = rng.choice(list(ROBOT_FIELDS), size=rng.integers(0, 4), replace=False)
    fields = {str(n): draw(rng, ROBOT_FIELDS[str(n)]) for n in names}
    if rng.random() < 0.2:
        scale = draw(rng, lambda r: r.uniform(0.5, 3.0))
        try:
            fields["pulleys"] = [[0.0, 0.0, 23.0 * scale], [100 * scale, 0.0, 23.0], [100.0, 90.0, 23.0], [0.0, 90.0, 23.0]]
        except TypeError:
            fields["pulleys"] = [[0.0, 0.0, scale], [100.0, 0.0, 23.0], [100.0, 90.0, 23.0], [0.0, 90.0, 23.0]]
    return cablestab.Robot(**fields)


def poses(rng):
    rows = int(rng.integers(1, 6))
    base = np.column_stack([
        rng.uniform(5, 95, rows), rng.uniform(5, 85, rows), rng.uniform(0, 20, rows),
        rng.normal(0, 3, (rows, 6)),
    ])
    if rng.random() < 0.5:
        k, c = rng.integers(rows), rng.integers(9)
        value = EDGES[rng.integers(9)]  # the numeric edges
        base[k, c] = value
    return base


def assert_finite_record(record):
    for name, values in record.items():
        array = np.asarray(values)
        if array.dtype.kind in "fc":
            assert np.all(np.isfinite(array)), name
    assert np.all(np.abs(np.asarray(record["residual"])) <= 1e-9)


OUTCOMES = {"answered": 0, "refused": 0}


def attempt(call):
    """Runs `call`; an InputError must name a field of the user's words."""
    try:
        answer = call()
    except cablestab.InputError as error:
        assert error.field, str(error)
        assert str(error).startswith(error.field + ": "), str(error)
        OUTCOMES["refused"] += 1
        return None
    OUTCOMES["answered"] += 1
    return answer


def test_generated_calls_give_finite_numbers_or_name_the_field():
    for case in range(CASES):
        one_case(case)
    # Both kinds of outcome really occurred (robots and calls count separately).
    assert OUTCOMES["answered"] >= CASES // 2, OUTCOMES
    assert OUTCOMES["refused"] >= CASES // 10, OUTCOMES


def one_case(case):
    rng = np.random.default_rng([SEED, case])
    model = "catenary" if rng.random() < 0.7 else "straight"
    made = attempt(lambda: robot(rng))
    if made is None:
        return
    kind = case % 4
    if kind == 0:
        record = attempt(lambda: cablestab.evaluate(made, poses(rng), model=model, threads=int(rng.integers(1, 3))))
        if record is not None:
            assert_finite_record(record)
    elif kind == 1:
        z = draw(rng, lambda r: r.uniform(0, 20))
        nx = int(rng.integers(2, 8)) if rng.random() < 0.8 else int(rng.choice([-1, 0, 1, 10**9]))
        grid = attempt(lambda: cablestab.workspace(made, z, nx=nx, ny=5, model=model))
        if grid is not None:
            for name, values in grid.items():
                array = np.asarray(values)
                if array.dtype.kind == "f":
                    assert np.all(np.isfinite(array)), name
    elif kind == 2:
        span = draw(rng, lambda r: r.uniform(1, 200))
        rise = draw(rng, lambda r: r.uniform(-30, 30))
        weight = draw(rng, lambda r: r.uniform(0.1, 30))
        horizontal = draw(rng, lambda r: r.uniform(10, 1e4))
        result = attempt(lambda: cablestab.cable(span, rise, weight, horizontal_force=horizontal))
        if result is not None:
            for name, value in result.items():
                if isinstance(value, float):
                    assert math.isfinite(value), name
    else:
        x, y, z = (draw(rng, lambda r: r.uniform(5, 95)) for _ in range(3))
        result = attempt(lambda: cablestab.pose(made, x, y, z, model=model))
        if result is not None:
            assert_finite_record({k: v for k, v in result.items() if k != "reason"} if isinstance(result, dict) else result)
