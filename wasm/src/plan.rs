//! The page's Plan card on the core's plan (docs/SPEC.md section 15): the fastest safe
//! plan along waypoints given as CSV text (columns x,y,z, the `--path` file of
//! `cablestab plan`) or along the paper's spiral, with the files `cablestab plan --output`
//! writes: the poses in `batch`'s input format, the profile and the winch lengths.

use cablestab::plan::{files, plan, Curve, Path, Plan, PlanError, PlanLimits, PlanOptions};
use cablestab::trajectory::Spiral;
use cablestab::{PoseEvaluator, Robot, RobotSpec};
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

use crate::api::{check_series, ApiError};

/// Duration of the built-in spiral, s (the CLI's `plan --spiral`).
pub const SPIRAL_DURATION: f64 = 10.0;

/// What the card asks for. Missing fields take the CLI's defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PlanInput {
    /// Waypoints, CSV text with columns x,y,z (m); `None`: the paper's spiral.
    pub path_csv: Option<String>,
    /// The file's name, for messages.
    pub name: String,
    /// `"spline"` or `"polyline"`.
    pub curve: String,
    /// `"catenary"` or `"straight"`.
    pub model: String,
    /// Largest acceleration, m/s^2 (required).
    pub a_max: Option<f64>,
    /// Largest speed, m/s (default: the robot's speed_max).
    pub v_max: Option<f64>,
    /// Least Omega_d accepted (default: the robot's omega_min).
    pub omega_min: Option<f64>,
    /// Speed at the start, m/s.
    pub start_speed: f64,
    /// Speed at the end, m/s.
    pub end_speed: f64,
    /// Grid points along the path.
    pub points: usize,
    /// Poses per grid interval in the plan and winch tables.
    pub per_interval: usize,
}

impl Default for PlanInput {
    fn default() -> Self {
        PlanInput {
            path_csv: None,
            name: "path".into(),
            curve: "spline".into(),
            model: "catenary".into(),
            a_max: None,
            v_max: None,
            omega_min: None,
            start_speed: 0.0,
            end_speed: 0.0,
            points: PlanOptions::default().points,
            per_interval: 1,
        }
    }
}

fn path_error(message: String) -> ApiError {
    ApiError {
        message,
        field: Some("path".into()),
    }
}

/// The waypoints of CSV text with columns x, y, z in any order (comma-separated, or by
/// semicolons or tabs with decimal commas), each cell read by `number` (`None`: not a
/// number); a message names the line and column.
pub fn parse_waypoints(
    name: &str,
    text: &str,
    number: &dyn Fn(&str) -> Option<f64>,
) -> Result<Vec<[f64; 3]>, ApiError> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or_else(|| {
        path_error(format!(
            "{name}: no waypoints (need a header x,y,z and a row per point)"
        ))
    })?;
    let sep = [';', '\t']
        .into_iter()
        .find(|&c| header.contains(c) && !header.contains(','))
        .unwrap_or(',');
    let headers: Vec<&str> = header.split(sep).map(|h| h.trim().trim_matches('"')).collect();
    let mut columns = [0usize; 3];
    for (slot, axis) in columns.iter_mut().zip(["x", "y", "z"]) {
        *slot = headers
            .iter()
            .position(|h| *h == axis)
            .ok_or_else(|| path_error(format!("{name}: missing column {axis:?} (need x,y,z)")))?;
    }
    let mut points = Vec::new();
    for (index, line) in lines {
        let cells: Vec<&str> = line.split(sep).map(|c| c.trim().trim_matches('"')).collect();
        let mut point = [0.0; 3];
        for ((slot, &c), axis) in point.iter_mut().zip(&columns).zip(["x", "y", "z"]) {
            let cell = cells.get(c).copied().unwrap_or("");
            let text = if sep == ',' {
                cell.to_string()
            } else {
                cell.replace(',', ".")
            };
            *slot = number(&text).ok_or_else(|| {
                path_error(format!(
                    "{name}: line {}, column {axis}: {cell:?} is not a number",
                    index + 1
                ))
            })?;
        }
        points.push(point);
    }
    Ok(points)
}

/// The core's refusal as the card shows it: input errors keep their field (`plan.a_max`,
/// `path[3]`); a point of the path that fails names the path.
fn plan_error(error: PlanError) -> ApiError {
    let field = match &error {
        PlanError::Input(e) => e.field().to_string(),
        PlanError::StartSpeed { .. } => "plan.start_speed".into(),
        PlanError::EndSpeed { .. } => "plan.end_speed".into(),
        PlanError::NotVerified { .. } => "plan.points".into(),
        _ => "path".into(),
    };
    ApiError {
        message: error.to_string(),
        field: Some(field),
    }
}

/// The path of `input`: its waypoints through the robot's workspace, or the spiral.
fn path_of(robot: &Robot, input: &PlanInput, number: &dyn Fn(&str) -> Option<f64>) -> Result<Path, ApiError> {
    match &input.path_csv {
        Some(text) => {
            let curve: Curve = input.curve.parse().map_err(ApiError::from)?;
            let waypoints = parse_waypoints(&input.name, text, number)?;
            Path::through(robot, &waypoints, curve).map_err(ApiError::from)
        }
        None => Path::spiral(Spiral::default(), SPIRAL_DURATION).map_err(ApiError::from),
    }
}

/// The plan of `input` for `spec`: `{duration, length, points, evaluations, repairs,
/// limits, grid: {s, t, x, y, z, speed, speed_limit, segment}, segments: [{s, t, points,
/// phase, limit, kind, cable, text}], poses (one a grid point), plan_csv, profile_csv,
/// winches_csv, winches_error}`. `segment` gives each grid point the segment of the interval that
/// starts there; `cable` is 1..4 where a cable bound binds, else 0. `number` reads a
/// cell of `path_csv` (the page passes JavaScript's `Number`, which keeps Rust's float
/// parser out of the module).
pub fn plan_path(spec: RobotSpec, input: &PlanInput, number: &dyn Fn(&str) -> Option<f64>) -> Result<Value, ApiError> {
    let robot = Robot::new(spec).map_err(ApiError::from)?;
    let model: cablestab::CableModel = input.model.parse().map_err(ApiError::from)?;
    let a_max = input.a_max.ok_or_else(|| ApiError {
        message: "plan.a_max: the largest acceleration is required".into(),
        field: Some("plan.a_max".into()),
    })?;
    if !(1..=1000).contains(&input.per_interval) {
        return Err(ApiError {
            message: format!(
                "plan.per_interval: must be between 1 and 1000, got {}",
                input.per_interval
            ),
            field: Some("plan.per_interval".into()),
        });
    }
    let path = path_of(&robot, input, number)?;
    let context = PoseEvaluator::new(robot, model).map_err(ApiError::from)?;
    let defaults = PlanLimits::new(&context, a_max);
    let limits = PlanLimits {
        v_max: input.v_max.unwrap_or(defaults.v_max),
        omega_min: input.omega_min.unwrap_or(defaults.omega_min),
        start_speed: input.start_speed,
        end_speed: input.end_speed,
        ..defaults
    };
    let options = PlanOptions {
        points: input.points,
        ..PlanOptions::default()
    };
    let plan = plan(&context, &path, &limits, &options).map_err(plan_error)?;
    plan_json(&context, &plan, &limits, input.per_interval)
}

fn plan_json(
    context: &PoseEvaluator,
    plan: &Plan,
    limits: &PlanLimits,
    per_interval: usize,
) -> Result<Value, ApiError> {
    let segments = plan.segments();
    // One pose per grid point, for the 3D view.
    let plan_poses = plan.poses(1);
    let mut segment_of = vec![0usize; plan.grid.len()];
    for (k, segment) in segments.iter().enumerate() {
        for slot in &mut segment_of[segment.points[0]..=segment.points[1]] {
            *slot = k;
        }
    }
    let series = |name: &str, f: &dyn Fn(&cablestab::plan::GridSample) -> f64| -> Result<Value, ApiError> {
        let values: Vec<f64> = plan.grid.iter().map(f).collect();
        check_series(&values, name)?;
        Ok(json!(values))
    };
    let grid = json!({
        "s": series("s", &|g| g.s)?,
        "t": series("t", &|g| g.t)?,
        "x": series("x", &|g| g.position[0])?,
        "y": series("y", &|g| g.position[1])?,
        "z": series("z", &|g| g.position[2])?,
        "speed": series("speed", &|g| g.speed)?,
        "speed_limit": series("speed_limit", &|g| g.speed_limit)?,
        "segment": segment_of,
    });
    let segments: Vec<Value> = segments.iter().map(segment_json).collect();
    let poses: Vec<&cablestab::PoseInput> = plan_poses.iter().map(|(_, p)| p).collect();
    let (winches, winches_error) =
        match files::winches_csv(plan, context, per_interval).map_err(|e| format!("winch lengths: {e}")) {
            Ok(text) => (Value::String(text), Value::Null),
            Err(message) => (Value::Null, Value::String(message)),
        };
    Ok(json!({
        "duration": plan.duration,
        "length": plan.path().length(),
        "points": plan.grid.len(),
        "evaluations": plan.evaluations,
        "repairs": plan.repairs,
        "limits": limits,
        "grid": grid,
        "segments": segments,
        "poses": json_poses(&poses)?,
        "plan_csv": files::poses_csv(plan, per_interval),
        "profile_csv": files::profile_csv(plan),
        "winches_csv": winches,
        "winches_error": winches_error,
    }))
}

fn json_poses(poses: &[&cablestab::PoseInput]) -> Result<Value, ApiError> {
    serde_json::to_value(poses).map_err(|e| ApiError::plain(format!("internal: {e}")))
}

fn segment_json(segment: &cablestab::plan::Segment) -> Value {
    use cablestab::plan::Limit;
    use cablestab::Constraint;
    let limit = segment.binding.limit;
    let cable = match limit {
        Limit::Cable {
            constraint:
                Constraint::TensionMin { cable } | Constraint::TensionMax { cable } | Constraint::SagRatio { cable },
        } => cable + 1,
        _ => 0,
    };
    let kind = match limit {
        Limit::Cable { constraint } => serde_json::to_value(constraint)
            .ok()
            .and_then(|v| v.get("kind").cloned())
            .unwrap_or(Value::Null),
        other => serde_json::to_value(other)
            .ok()
            .and_then(|v| v.get("kind").cloned())
            .unwrap_or(Value::Null),
    };
    json!({
        "s": segment.s,
        "t": segment.t,
        "points": segment.points,
        "phase": segment.binding.phase.to_string(),
        "limit": limit.to_string(),
        "kind": kind,
        "cable": cable,
        "text": segment.binding.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rust's parser, as the CLI reads its `--path` file.
    fn number(cell: &str) -> Option<f64> {
        cell.parse().ok()
    }

    fn plan_path(spec: RobotSpec, input: &PlanInput) -> Result<Value, ApiError> {
        super::plan_path(spec, input, &number)
    }

    fn input(csv: Option<&str>, a_max: f64) -> PlanInput {
        PlanInput {
            path_csv: csv.map(str::to_string),
            a_max: Some(a_max),
            points: 40,
            ..PlanInput::default()
        }
    }

    const LINE: &str = "x,y,z\n30,30,10\n70,60,10\n";

    #[test]
    fn a_straight_line_plans_and_writes_the_cli_files() {
        let out = plan_path(RobotSpec::default(), &input(Some(LINE), 1.0)).unwrap();
        let duration = out["duration"].as_f64().unwrap();
        assert!(duration > 0.0 && duration.is_finite());
        let plan_csv = out["plan_csv"].as_str().unwrap();
        assert!(plan_csv.starts_with("t,x,y,z,vx,vy,vz,ax,ay,az\n"));
        assert_eq!(plan_csv.lines().count(), 1 + 40);
        let winches = out["winches_csv"].as_str().unwrap();
        assert!(winches.starts_with("time,L0_1,L0_2,L0_3,L0_4\n"));
        assert_eq!(winches.lines().count(), 1 + 40);
        let last = plan_csv.lines().last().unwrap();
        let t: f64 = last.split(',').next().unwrap().parse().unwrap();
        assert!((t - duration).abs() <= 1e-9 * duration, "{t} vs {duration}");
        let segment = out["grid"]["segment"].as_array().unwrap();
        assert_eq!(segment.len(), 40);
        assert_eq!(out["poses"].as_array().unwrap().len(), 40);
        assert!(out["segments"].as_array().unwrap().len() >= 2);
    }

    #[test]
    fn a_larger_a_max_is_never_slower() {
        let slow = plan_path(RobotSpec::default(), &input(Some(LINE), 0.5)).unwrap();
        let fast = plan_path(RobotSpec::default(), &input(Some(LINE), 2.0)).unwrap();
        assert!(fast["duration"].as_f64().unwrap() <= slow["duration"].as_f64().unwrap());
    }

    fn refused(input: &PlanInput) -> ApiError {
        plan_path(RobotSpec::default(), input).unwrap_err()
    }

    #[test]
    fn bad_input_names_its_field() {
        let field = |i: &PlanInput| refused(i).field.unwrap();
        assert_eq!(field(&input(Some("x,y,z\n30,30,10\n"), 1.0)), "path");
        assert_eq!(field(&input(Some("x,y,z\n30,30,10\n30,30,10\n"), 1.0)), "path[2]");
        assert_eq!(field(&input(Some("x,y,z\n30,30,10\nNaN,30,10\n"), 1.0)), "path[2].x");
        assert_eq!(field(&input(Some("x,y,z\n30,30,10\n300,30,10\n"), 1.0)), "path[2]");
        assert_eq!(field(&input(Some(LINE), 0.0)), "plan.a_max");
        assert_eq!(field(&input(Some(LINE), -1.0)), "plan.a_max");
        for omega in [-0.1, 1.0, f64::NAN] {
            let i = PlanInput {
                omega_min: Some(omega),
                ..input(Some(LINE), 1.0)
            };
            assert_eq!(field(&i), "plan.omega_min");
        }
        let none = PlanInput {
            a_max: None,
            ..input(Some(LINE), 1.0)
        };
        assert_eq!(field(&none), "plan.a_max");
        let e = refused(&input(Some("x,y,z\n30,30,10\n40,abc,10\n"), 1.0));
        assert_eq!(e.message, "path: line 3, column y: \"abc\" is not a number");
        let e = refused(&input(Some("x,z\n30,10\n"), 1.0));
        assert!(e.message.contains("missing column \"y\""), "{}", e.message);
        let e = refused(&input(Some("x,y,z\n30,30,10\n300,30,10\n"), 1.0));
        assert!(e.message.contains("outside the workspace"), "{}", e.message);
    }

    #[test]
    fn semicolons_and_decimal_commas_read_as_commas() {
        let a = parse_waypoints("p", "x;y;z\n30,5;30;10\n70;60;10,25\n", &number).unwrap();
        assert_eq!(a, vec![[30.5, 30.0, 10.0], [70.0, 60.0, 10.25]]);
        let b = parse_waypoints("p", "z,x,y\n10,30.5,30\n10.25,70,60\n", &number).unwrap();
        assert_eq!(a, b);
    }
}
