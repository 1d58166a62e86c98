//! The paper study, grey relational analysis, the single-cable calculator and the
//! workspace map: the core's functions with Python arguments (docs/SPEC.md 5, 6, 7,
//! 14.3).

use cablestab::gra::{self as core_gra, Criterion, Extremes, GraOptions, Normalisation};
use cablestab::single_cable::{solve_cable, CableGiven};
use cablestab::study::StudyParameters;
use cablestab::trajectory::Spiral;
use cablestab::workspace::{workspace_map_moving, MapMotion, MapQuantity, WorkspaceCell, WorkspaceGrid, WorkspaceMap};
use cablestab::{CableModel, PoseEvaluator};
use numpy::{PyArray1, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::{from_core, from_gra, input_error, model, to_python, whole};
use crate::robot::robot_arg;

/// paper_study(robot=None, accel=-0.2, duration=10.0, samples=None) -> dict
///
/// `samples` None means 1001.
///
/// The paper's study (docs/SPEC.md section 5): both cable models along the spiral with
/// vertical acceleration `accel` (m/s^2) over `duration` (s), Table 3, eps, Table 4.
/// The dict is the JSON of `cablestab study paper --json`.
#[pyfunction]
// pyo3 writes a negative default as `...` in the text signature: spelt out here.
#[pyo3(signature = (robot=None, accel=-0.2, duration=10.0, samples=None),
       text_signature = "(robot=None, accel=-0.2, duration=10.0, samples=None)")]
pub fn paper_study<'py>(
    py: Python<'py>,
    robot: Option<&Bound<'py, PyAny>>,
    accel: f64,
    duration: f64,
    samples: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let robot = robot_arg(robot)?;
    let samples = samples.map_or(Ok(1001), |s| whole("samples", s, 0))?;
    let parameters = StudyParameters {
        spiral: Spiral {
            acceleration: accel,
            ..Default::default()
        },
        duration,
        samples,
    };
    let study = py.detach(|| cablestab::study::paper_study(&robot, &parameters).map_err(from_core))?;
    to_python(py, &study)
}

fn normalisation(text: &str) -> PyResult<Normalisation> {
    match text {
        "min-max" => Ok(Normalisation::MinMax),
        "initial" => Ok(Normalisation::Initial),
        "mean" => Ok(Normalisation::Mean),
        other => Err(input_error(
            "normalise",
            format!("expected min-max, initial or mean, got {other:?}"),
        )),
    }
}

fn extremes(text: &str) -> PyResult<Extremes> {
    match text {
        "global" => Ok(Extremes::Global),
        "per-sequence" => Ok(Extremes::PerSequence),
        other => Err(input_error(
            "extremes",
            format!("expected global or per-sequence, got {other:?}"),
        )),
    }
}

fn criteria(given: Option<Vec<String>>, count: usize) -> PyResult<Vec<Criterion>> {
    let Some(given) = given else {
        return Ok(vec![Criterion::LargerBetter; count]);
    };
    if given.len() != count {
        return Err(input_error(
            "criteria",
            format!("{} given for {count} columns", given.len()),
        ));
    }
    given
        .iter()
        .map(|c| match c.trim() {
            "max" => Ok(Criterion::LargerBetter),
            "min" => Ok(Criterion::SmallerBetter),
            other => Err(input_error("criteria", format!("expected max or min, got {other:?}"))),
        })
        .collect()
}

/// gra(data, mode="sequences", criteria=None, normalise="min-max", zeta=0.5,
///     extremes="global", weights=None) -> dict(degrees=..., ranks=...)
///
/// Grey relational analysis (docs/SPEC.md section 6) of a 2-D array whose columns are
/// what `cablestab gra` reads from a CSV: in `"sequences"` mode column 0 is the
/// reference and the others are compared with it (rows are samples); in `"decision"`
/// mode rows are alternatives and columns criteria (`criteria` a list of "max"/"min").
#[pyfunction]
#[pyo3(signature = (data, mode="sequences", criteria=None, normalise="min-max", zeta=0.5,
                    extremes="global", weights=None))]
#[allow(clippy::too_many_arguments)]
pub fn gra<'py>(
    py: Python<'py>,
    data: PyReadonlyArray2<'py, f64>,
    mode: &str,
    criteria: Option<Vec<String>>,
    normalise: &str,
    zeta: f64,
    extremes: &str,
    weights: Option<Vec<f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let view = data.as_array();
    let columns: Vec<Vec<f64>> = view.columns().into_iter().map(|c| c.to_vec()).collect();
    let options = GraOptions {
        zeta,
        normalisation: normalisation(normalise)?,
        extremes: self::extremes(extremes)?,
        weights,
    };
    let result = match mode {
        "sequences" => {
            if columns.len() < 2 {
                return Err(input_error(
                    "data",
                    "need a reference column and at least one comparison",
                ));
            }
            py.detach(|| core_gra::sequences(&columns[0], &columns[1..], &options))
        }
        "decision" => {
            let criteria = self::criteria(criteria, columns.len())?;
            let alternatives: Vec<Vec<f64>> = view.rows().into_iter().map(|r| r.to_vec()).collect();
            py.detach(|| core_gra::decision_matrix(&alternatives, &criteria, &options))
        }
        other => {
            return Err(input_error(
                "mode",
                format!("expected sequences or decision, got {other:?}"),
            ))
        }
    }
    .map_err(from_gra)?;
    let ranks: Vec<i64> = result.ranks.iter().map(|&r| r as i64).collect();
    let dict = PyDict::new(py);
    dict.set_item("degrees", PyArray1::from_vec(py, result.degrees))?;
    dict.set_item("ranks", PyArray1::from_vec(py, ranks))?;
    Ok(dict)
}

/// cable(span, rise, weight, horizontal_force=None, length=None) -> dict
///
/// One catenary on its own (docs/SPEC.md section 7): span l (m), rise c of the pulley
/// end over the low end (m), weight per metre w (N/m), and either the horizontal force
/// H (N) or the length L (m, H solved for). The dict is `cablestab cable --json`.
#[pyfunction]
#[pyo3(signature = (span, rise, weight, horizontal_force=None, length=None))]
pub fn cable<'py>(
    py: Python<'py>,
    span: f64,
    rise: f64,
    weight: f64,
    horizontal_force: Option<f64>,
    length: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let given = match (horizontal_force, length) {
        (Some(h), None) => CableGiven::HorizontalForce(h),
        (None, Some(l)) => CableGiven::Length(l),
        (None, None) => return Err(input_error("horizontal_force", "give horizontal_force or length")),
        (Some(_), Some(_)) => return Err(input_error("length", "give horizontal_force or length, not both")),
    };
    let state = solve_cable(span, rise, weight, given).map_err(from_core)?;
    to_python(py, &state)
}

/// The cells' motion as `cablestab map` takes it: `velocity`, or `speed` along
/// `direction`; the speed limit's direction (`direction`, else the velocity's) only for
/// the quantity `speed_limit`.
fn map_motion(
    quantity: MapQuantity,
    velocity: Option<[f64; 3]>,
    speed: Option<f64>,
    direction: Option<[f64; 3]>,
) -> PyResult<MapMotion> {
    let mut motion = match (speed, direction) {
        (Some(_), _) if velocity.is_some() => {
            return Err(input_error("speed", "give velocity or speed with direction, not both"))
        }
        (Some(_), None) => return Err(input_error("direction", "give the direction of speed")),
        (Some(speed), Some(direction)) => MapMotion::with_speed(speed, direction).map_err(from_core)?,
        (None, _) => MapMotion {
            velocity: velocity.unwrap_or([0.0; 3]),
            speed_limit_direction: direction,
        },
    };
    if quantity != MapQuantity::SpeedLimit {
        motion.speed_limit_direction = None;
    } else if motion.speed_limit_direction.is_none() {
        if motion.velocity == [0.0; 3] {
            return Err(input_error(
                "direction",
                "the quantity speed_limit needs a direction of motion: give direction or a velocity",
            ));
        }
        motion.speed_limit_direction = Some(motion.velocity);
    }
    Ok(motion)
}

/// The core's `pose.velocity` (`.x`) as the keyword `velocity` (`[0]`).
fn velocity_error(error: cablestab::InputError) -> PyErr {
    let Some(rest) = error.field().strip_prefix("pose.velocity") else {
        return from_core(error);
    };
    let field = match rest {
        ".x" => "velocity[0]",
        ".y" => "velocity[1]",
        ".z" => "velocity[2]",
        _ => "velocity",
    };
    let text = error.to_string();
    input_error(
        field,
        text.strip_prefix(&format!("{}: ", error.field())).unwrap_or(&text),
    )
}

/// A grid of `(ny, nx)` values from the cells, row by row.
fn cells_2d<'py, T: numpy::Element + Copy>(
    py: Python<'py>,
    map: &WorkspaceMap,
    value: impl Fn(&WorkspaceCell) -> T,
) -> PyResult<Bound<'py, PyArray2<T>>> {
    let rows: Vec<Vec<T>> = map
        .cells
        .chunks(map.grid.nx)
        .map(|r| r.iter().map(&value).collect())
        .collect();
    PyArray2::from_vec2(py, &rows).map_err(|e| input_error("grid", e))
}

/// workspace(robot, z, nx=None, ny=None, model="catenary", quantity="omega_s",
///           velocity=None, speed=None, direction=None) -> dict
///
/// `nx`, `ny` None mean 101 and 91.
///
/// Poses over the pulleys' bounding box at height `z` (m), at rest or moving with
/// `velocity` (m/s), or `speed` (m/s) along `direction`, as `cablestab map` computes
/// them (rows on all cores): `x` (nx,), `y` (ny,), `feasible`, `stable` and
/// `within_margin` (ny, nx) bool, `omega_s` (ny, nx), and the `quantity` (omega_s,
/// f_min, max_tension, omega_d, margin or speed_limit; 0 where infeasible).
#[pyfunction]
#[pyo3(signature = (robot, z, nx=None, ny=None, model="catenary", quantity="omega_s",
                    velocity=None, speed=None, direction=None))]
#[allow(clippy::too_many_arguments)]
pub fn workspace<'py>(
    py: Python<'py>,
    robot: Option<&Bound<'py, PyAny>>,
    z: f64,
    nx: Option<&Bound<'py, PyAny>>,
    ny: Option<&Bound<'py, PyAny>>,
    model: &str,
    quantity: &str,
    velocity: Option<[f64; 3]>,
    speed: Option<f64>,
    direction: Option<[f64; 3]>,
) -> PyResult<Bound<'py, PyDict>> {
    let robot = robot_arg(robot)?;
    // Named as the core names the grid's fields (`grid.height`, `grid.nx`).
    let nx = nx.map_or(Ok(101), |n| whole("grid.nx", n, 0))?;
    let ny = ny.map_or(Ok(91), |n| whole("grid.ny", n, 0))?;
    let model = self::model(model)?;
    let quantity: MapQuantity = quantity.parse().map_err(from_core)?;
    if quantity == MapQuantity::FMin && model == CableModel::Straight && robot.spec().cable_stiffness.is_none() {
        return Err(input_error(
            "quantity",
            "f_min: straight inextensible cables hold the end-effector rigidly and have no natural \
             frequency; give the robot a cable_stiffness or use model=\"catenary\"",
        ));
    }
    let motion = map_motion(quantity, velocity, speed, direction)?;
    let grid = WorkspaceGrid::over_frame(&robot, z, nx, ny);
    let map = py.detach(|| {
        let context = PoseEvaluator::new(robot, model)?;
        workspace_map_moving(&context, &grid, &motion)
    });
    let map = map.map_err(velocity_error)?;
    let dict = PyDict::new(py);
    let xs: Vec<f64> = (0..grid.nx).map(|i| grid.x(i)).collect();
    let ys: Vec<f64> = (0..grid.ny).map(|j| grid.y(j)).collect();
    dict.set_item("x", PyArray1::from_vec(py, xs))?;
    dict.set_item("y", PyArray1::from_vec(py, ys))?;
    dict.set_item("feasible", cells_2d(py, &map, |c| c.feasible)?)?;
    dict.set_item("stable", cells_2d(py, &map, |c| c.stable)?)?;
    dict.set_item("within_margin", cells_2d(py, &map, |c| c.within_margin)?)?;
    dict.set_item("omega_s", cells_2d(py, &map, |c| c.omega_s)?)?;
    dict.set_item(quantity.name(), cells_2d(py, &map, |c| quantity.of(c))?)?;
    Ok(dict)
}
