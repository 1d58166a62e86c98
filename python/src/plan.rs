//! `plan`: the fastest safe plan along a path (docs/SPEC.md section 15), as `cablestab
//! plan` makes it: the same core call with the same options, its poses, profile,
//! segments and winch lengths as arrays.

use cablestab::plan::{plan as core_plan, Curve, Path, Plan, PlanError, PlanLimits, PlanOptions};
use cablestab::trajectory::Spiral;
use cablestab::{PoseEvaluator, Robot, RobotSpec};
use numpy::{PyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::{input_error, model, to_python, whole};
use crate::robot::robot_arg;

/// The core's field as the keyword that sets it: `plan.a_max` is `a_max`, the
/// waypoint `path[k]` (counted from 1) is `path[k - 1]` (counted from 0), its
/// coordinate kept (`path[k].y`).
fn keyword(field: &str) -> String {
    if let Some(name) = field.strip_prefix("plan.") {
        return name.to_string();
    }
    let waypoint = field
        .strip_prefix("path[")
        .and_then(|rest| rest.split_once(']'))
        .and_then(|(k, rest)| Some((k.parse::<usize>().ok()?, rest)));
    match waypoint {
        Some((k, rest)) if k > 0 => format!("path[{}]{rest}", k - 1),
        _ => field.to_string(),
    }
}

/// A core error as an `InputError` named by the keyword.
fn from_input(error: cablestab::InputError) -> PyErr {
    let text = error.to_string();
    let message = text.strip_prefix(&format!("{}: ", error.field())).unwrap_or(&text);
    input_error(&keyword(error.field()), message)
}

/// Why no plan was made, named by what the user can change.
fn from_plan(error: PlanError) -> PyErr {
    let text = error.to_string();
    match error {
        PlanError::Input(e) => from_input(e),
        PlanError::StartSpeed { .. } => input_error("start_speed", text.trim_start_matches("plan.start_speed: ")),
        PlanError::EndSpeed { .. } => input_error("end_speed", text.trim_start_matches("plan.end_speed: ")),
        PlanError::NotVerified { .. } => input_error("points", text),
        _ => input_error("path", text),
    }
}

/// The robot with the overrides `cablestab plan` takes as flags.
fn robot_with(robot: Robot, omega_min: Option<f64>, cable_stiffness: Option<f64>) -> PyResult<Robot> {
    if omega_min.is_none() && cable_stiffness.is_none() {
        return Ok(robot);
    }
    let spec = robot.spec().clone();
    let spec = RobotSpec {
        omega_min: omega_min.unwrap_or(spec.omega_min),
        cable_stiffness: cable_stiffness.or(spec.cable_stiffness),
        ..spec
    };
    Robot::new(spec).map_err(|e| {
        let field = e.field().trim_start_matches("robot.").to_string();
        let text = e.to_string();
        input_error(&field, text.strip_prefix(&format!("{}: ", e.field())).unwrap_or(&text))
    })
}

/// The path: the waypoints `(N, 3)` through `curve`, or the paper's spiral.
fn path_of(robot: &Robot, waypoints: Option<PyReadonlyArray2<'_, f64>>, curve: &str) -> PyResult<Path> {
    let curve: Curve = curve.parse().map_err(from_input)?;
    let Some(waypoints) = waypoints else {
        return Path::spiral(Spiral::default(), 10.0).map_err(from_input);
    };
    let view = waypoints.as_array();
    if view.ncols() != 3 {
        return Err(input_error(
            "path",
            format!("expected an (N, 3) array of x, y, z waypoints, got {:?}", view.shape()),
        ));
    }
    let points: Vec<[f64; 3]> = view.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect();
    Path::through(robot, &points, curve).map_err(from_input)
}

/// Columns of `(name, values)` into `dict`.
fn put<'py>(dict: &Bound<'py, PyDict>, columns: Vec<(&str, Vec<f64>)>) -> PyResult<()> {
    for (name, values) in columns {
        dict.set_item(name, PyArray1::from_vec(dict.py(), values))?;
    }
    Ok(())
}

/// The plan's poses (plan.csv's columns), `per_interval` per grid interval.
fn poses_dict<'py>(py: Python<'py>, plan: &Plan, per_interval: usize) -> PyResult<Bound<'py, PyDict>> {
    let poses = plan.poses(per_interval);
    let column = |f: &dyn Fn(&(f64, cablestab::PoseInput)) -> f64| poses.iter().map(f).collect::<Vec<f64>>();
    let dict = PyDict::new(py);
    let mut columns = vec![("t", column(&|p| p.0))];
    for (k, name) in ["x", "y", "z"].into_iter().enumerate() {
        columns.push((name, column(&|p| p.1.position[k])));
    }
    for (k, name) in ["vx", "vy", "vz"].into_iter().enumerate() {
        columns.push((name, column(&|p| p.1.velocity[k])));
    }
    for (k, name) in ["ax", "ay", "az"].into_iter().enumerate() {
        columns.push((name, column(&|p| p.1.acceleration[k])));
    }
    put(&dict, columns)?;
    Ok(dict)
}

/// The grid (profile.csv's columns): the speed beside the limit curve, the binding.
fn profile_dict<'py>(py: Python<'py>, plan: &Plan) -> PyResult<Bound<'py, PyDict>> {
    let column = |f: &dyn Fn(&cablestab::plan::GridSample) -> f64| plan.grid.iter().map(f).collect::<Vec<f64>>();
    let dict = PyDict::new(py);
    put(
        &dict,
        vec![
            ("s", column(&|g| g.s)),
            ("t", column(&|g| g.t)),
            ("x", column(&|g| g.position[0])),
            ("y", column(&|g| g.position[1])),
            ("z", column(&|g| g.position[2])),
            ("speed", column(&|g| g.speed)),
            ("speed_limit", column(&|g| g.speed_limit)),
        ],
    )?;
    let phases: Vec<String> = plan.grid.iter().map(|g| g.binding.phase.to_string()).collect();
    let limits: Vec<String> = plan.grid.iter().map(|g| g.binding.limit.to_string()).collect();
    dict.set_item("phase", phases)?;
    dict.set_item("limit", limits)?;
    Ok(dict)
}

/// The winch lengths of the plan's poses (winches.csv's columns).
fn winches_dict<'py>(
    py: Python<'py>,
    plan: &Plan,
    context: &PoseEvaluator,
    per_interval: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let rows = py
        .detach(|| plan.winch_lengths(context, per_interval))
        .map_err(|e| input_error("winches", e))?;
    let dict = PyDict::new(py);
    let mut columns = vec![("time", rows.iter().map(|r| r.0).collect())];
    for (i, name) in ["L0_1", "L0_2", "L0_3", "L0_4"].into_iter().enumerate() {
        columns.push((name, rows.iter().map(|r| r.1[i]).collect()));
    }
    put(&dict, columns)?;
    Ok(dict)
}

/// plan(robot, path, a_max, v_max=None, start_speed=0.0, end_speed=0.0, points=200,
///      per_interval=1, curve="spline", model="catenary", omega_min=None,
///      cable_stiffness=None, winches=True, jerk_max=None) -> dict
///
/// The fastest safe plan (docs/SPEC.md section 15) along `path`, an (N, 3) array of
/// x, y, z waypoints (m), or None for the paper's spiral (10 s), with `cablestab
/// plan`'s options: `a_max` (m/s^2), `v_max` (m/s, default the robot's speed_max),
/// the start and end speeds (m/s), the grid `points`, the poses `per_interval`, the
/// `curve` ("spline" or "polyline"), the cable `model`, and the robot's `omega_min`
/// and `cable_stiffness` (N) overridden when given, and `jerk_max` (m/s^3, a bound on
/// the jerk, section 15.7; None: no bound). Returns `duration` (s),
/// `evaluations`, `repairs`, `poses` and `profile` (dicts of arrays, as plan.csv and
/// profile.csv), `segments` (as `--json`) and, with `winches`, the winch lengths (as
/// winches.csv) and `jerk` (with `jerk_max`: the summary `plan --json` gives).
#[pyfunction]
#[pyo3(signature = (robot, path, a_max, v_max=None, start_speed=0.0, end_speed=0.0, points=None,
                    per_interval=None, curve="spline", model="catenary", omega_min=None,
                    cable_stiffness=None, winches=true, jerk_max=None))]
#[allow(clippy::too_many_arguments)]
pub fn plan<'py>(
    py: Python<'py>,
    robot: Option<&Bound<'py, PyAny>>,
    path: Option<PyReadonlyArray2<'py, f64>>,
    a_max: f64,
    v_max: Option<f64>,
    start_speed: f64,
    end_speed: f64,
    points: Option<&Bound<'py, PyAny>>,
    per_interval: Option<&Bound<'py, PyAny>>,
    curve: &str,
    model: &str,
    omega_min: Option<f64>,
    cable_stiffness: Option<f64>,
    winches: bool,
    jerk_max: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let robot = robot_with(robot_arg(robot)?, omega_min, cable_stiffness)?;
    let model = self::model(model)?;
    let points = points.map_or(Ok(PlanOptions::default().points), |p| whole("points", p, 2))?;
    let per_interval = per_interval.map_or(Ok(1), |p| whole("per_interval", p, 1))?;
    if per_interval > 1000 {
        return Err(input_error(
            "per_interval",
            format!("must be between 1 and 1000, got {per_interval}"),
        ));
    }
    let path = path_of(&robot, path, curve)?;
    let (context, plan) = py.detach(|| -> PyResult<_> {
        let context = PoseEvaluator::new(robot, model).map_err(from_input)?;
        let limits = PlanLimits {
            v_max: v_max.unwrap_or(context.robot().spec().speed_max),
            start_speed,
            end_speed,
            jerk_max,
            ..PlanLimits::new(&context, a_max)
        };
        let options = PlanOptions {
            points,
            ..PlanOptions::default()
        };
        let plan = core_plan(&context, &path, &limits, &options).map_err(from_plan)?;
        Ok((context, plan))
    })?;
    let dict = PyDict::new(py);
    dict.set_item("duration", plan.duration)?;
    dict.set_item("evaluations", plan.evaluations)?;
    dict.set_item("repairs", plan.repairs)?;
    dict.set_item("poses", poses_dict(py, &plan, per_interval)?)?;
    dict.set_item("profile", profile_dict(py, &plan)?)?;
    dict.set_item("segments", to_python(py, &plan.segments())?)?;
    if winches {
        dict.set_item("winches", winches_dict(py, &plan, &context, per_interval)?)?;
    }
    if let Some(jerk) = &plan.jerk {
        dict.set_item("jerk", to_python(py, jerk)?)?;
    }
    Ok(dict)
}
