//! The logic of the bindings, in plain Rust on `serde_json::Value`, testable natively.
//!
//! Every function returns an [`ApiError`] (message and, where the core names one, the
//! field) instead of panicking. Objects go out through `serde_json::Value`, where a
//! non-finite number becomes `null`; series are checked by [`check_series`].

use std::collections::BTreeMap;

use cablestab::batch::evaluate_warm;
use cablestab::binding::BindingConstraint;
use cablestab::cable::{catenary_profile, tension_profile};
use cablestab::evaluation::{PoseEvaluator, PoseReport};
use cablestab::forward::{forward_statics, ForwardError, ForwardInput};
use cablestab::gra::{self, Criterion, GraOptions};
use cablestab::pose::cable_spans;
use cablestab::record::{self, ColumnKind, COLUMNS, COLUMN_COUNT};
use cablestab::single_cable::CableGiven;
use cablestab::speed_limit::{Motion, SpeedLimit, SpeedLimitError};
use cablestab::study::{paper_study, StudyParameters};
use cablestab::tension::{closest_bound, BoundRatios};
use cablestab::workspace::{workspace_row, workspace_row_moving, MapMotion, WorkspaceCell, WorkspaceGrid};
use cablestab::{CableModel, InputError, PoseInput, Robot, RobotSpec};
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

/// A failure as the page shows it: the core's message and the field it names.
#[derive(Debug, Clone, PartialEq)]
pub struct ApiError {
    pub message: String,
    /// Dotted path such as `robot.tension_min`, when known.
    pub field: Option<String>,
}

impl ApiError {
    pub fn plain(message: impl Into<String>) -> Self {
        ApiError {
            message: message.into(),
            field: None,
        }
    }

    /// From a deserialisation message: the core's validation messages start with the
    /// dotted field path and a colon (`robot.tension_min: must be positive, got -1`).
    pub fn from_message(message: &str) -> Self {
        let field = message
            .split_once(": ")
            .map(|(head, _)| head)
            .filter(|head| !head.is_empty() && !head.contains(' '))
            .map(str::to_string);
        ApiError {
            message: message.to_string(),
            field,
        }
    }
}

impl From<InputError> for ApiError {
    fn from(error: InputError) -> Self {
        ApiError {
            message: error.to_string(),
            field: Some(error.field().to_string()),
        }
    }
}

fn json_of<T: serde::Serialize>(value: &T) -> Result<Value, ApiError> {
    serde_json::to_value(value).map_err(|e| ApiError::plain(format!("internal: {e}")))
}

/// Fails when a series holds NaN or an infinity (the page must never see one).
pub fn check_series(values: &[f64], name: &str) -> Result<(), ApiError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(k) => Err(ApiError::plain(format!(
            "{name}: sample {} is not a finite number ({})",
            k + 1,
            values[k]
        ))),
    }
}

fn model_of(name: &str) -> Result<CableModel, ApiError> {
    name.parse::<CableModel>().map_err(ApiError::from)
}

/// The pose record's columns: name, unit, description and kind.
pub fn record_columns() -> Value {
    let kind = |k: ColumnKind| match k {
        ColumnKind::Flag => "flag",
        ColumnKind::Count => "count",
        ColumnKind::Real => "real",
    };
    COLUMNS
        .iter()
        .map(|c| json!({"name": c.name, "unit": c.unit, "description": c.description, "kind": kind(c.kind)}))
        .collect()
}

/// The pose record of a report: its values in the order of [`record_columns`]
/// (docs/SPEC.md section 11).
/// (null for a quantity that does not exist: `record::defined`).
fn record_of(report: &PoseReport) -> Value {
    let defined = record::defined(Some(report));
    record::values(Ok(report))
        .iter()
        .zip(defined)
        .map(|(&v, d)| if d { finite_or_null(v) } else { Value::Null })
        .collect()
}

/// The most cells a side of a workspace map, the most samples of a study, the most
/// poses of a trajectory: the page states them before it is asked.
pub const GRID_CELLS: std::ops::RangeInclusive<usize> = 2..=1000;
pub const SAMPLES: std::ops::RangeInclusive<usize> = 2..=100_000;
pub const MAX_POSES: usize = 100_000;

/// The limits of the page's inputs: `{grid: [min, max], samples: [min, max], poses}`.
pub fn limits() -> Value {
    json!({
        "grid": [GRID_CELLS.start(), GRID_CELLS.end()],
        "samples": [SAMPLES.start(), SAMPLES.end()],
        "poses": MAX_POSES,
    })
}

/// The robot's numbers ([`cablestab::robot_fields::ROBOT_FIELDS`]), in order: `{field,
/// unit, label, symbol, absent}` (`absent`: what an empty optional field means, or
/// null). The page's robot form is built from here, its values from [`default_robot`].
pub fn robot_fields() -> Value {
    cablestab::robot_fields::ROBOT_FIELDS
        .iter()
        .map(|r| json!({"field": r.field, "unit": r.unit, "label": r.label, "symbol": r.symbol, "absent": r.absent}))
        .collect()
}

/// The paper's study inputs (docs/SPEC.md sections 1 and 5): `{spiral, pose,
/// cable_weight}`, its spiral, the spiral's pose at t = 0 and the paper robot's cable
/// weight per metre `rho g`, N/m. The page's defaults are read from here.
pub fn paper_defaults() -> Value {
    let spiral = cablestab::trajectory::Spiral::default();
    json!({
        "spiral": json_of(&spiral).unwrap_or(Value::Null),
        "pose": json_of(&spiral.pose(0.0)).unwrap_or(Value::Null),
        "cable_weight": Robot::default().cable_weight_per_length(),
    })
}

/// The paper's robot with every field filled in.
pub fn default_robot() -> Value {
    json_of(&Robot::default()).unwrap_or(Value::Null)
}

/// Validates a robot and returns it with every field filled in.
pub fn validate_robot(spec: RobotSpec) -> Result<Value, ApiError> {
    json_of(&Robot::new(spec)?)
}

/// The single-cable calculator plus its profile; a cable whose numbers overflow is an
/// error at the field at fault ([`crate::page::check_cable`]).
pub fn solve_cable(span: f64, rise: f64, weight: f64, given: CableGiven, points: usize) -> Result<Value, ApiError> {
    let state = cablestab::single_cable::solve_cable(span, rise, weight, given)?;
    let geometry = cablestab::CableSpan {
        horizontal: span,
        vertical: rise,
        direction: [1.0, 0.0],
    };
    let profile = catenary_profile(&geometry, weight, state.horizontal_force, points.clamp(2, 2000));
    crate::page::check_cable(&state, &profile, &given, span, rise)?;
    let mut value = json_of(&state)?;
    value["profile"] = json_of(&profile)?;
    Ok(value)
}

/// The dotted path of the first key of `given` that `known` (the parsed value
/// serialised back) does not have; objects only, arrays are compared element-wise.
pub fn unknown_field(given: &Value, known: &Value, path: &str) -> Option<String> {
    match (given, known) {
        (Value::Object(g), Value::Object(k)) => g.iter().find_map(|(key, value)| {
            let here = format!("{path}.{key}");
            match k.get(key) {
                // An explicit null for a field that serialises to nothing is harmless.
                None if value.is_null() => None,
                None => Some(here),
                Some(inner) => unknown_field(value, inner, &here),
            }
        }),
        (Value::Array(g), Value::Array(k)) => g
            .iter()
            .zip(k)
            .enumerate()
            .find_map(|(i, (a, b))| unknown_field(a, b, &format!("{path}[{i}]"))),
        _ => None,
    }
}

/// A workspace grid from the page.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridInput {
    pub height: f64,
    pub nx: usize,
    pub ny: usize,
    pub x_range: [f64; 2],
    pub y_range: [f64; 2],
}

impl GridInput {
    /// The core's grid.
    pub fn grid(&self) -> WorkspaceGrid {
        WorkspaceGrid {
            height: self.height,
            nx: self.nx,
            ny: self.ny,
            x_range: self.x_range,
            y_range: self.y_range,
        }
    }
}

/// One row of the workspace map.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub y: f64,
    pub x: Vec<f64>,
    pub omega_s: Vec<f64>,
    pub feasible: Vec<u8>,
}

/// A trajectory's pose records: one series per record column, and the reasons.
pub struct Trajectory {
    /// `(column name, values)` in the record's order.
    pub series: Vec<(String, Vec<f64>)>,
    /// Why each pose has zeros or a clamped f(v) ("" when nothing is).
    pub reasons: Vec<String>,
    /// Per column, 1 where its quantity exists (`record::defined`), in the series' order.
    pub defined: Vec<Vec<u8>>,
    /// The binding-constraint code of each pose (`cablestab::binding::BindingConstraint`).
    pub binding: Vec<u8>,
}

/// The study: named series and a JSON summary (tables, extremes, z_M).
#[derive(Debug, Clone)]
pub struct Study {
    pub series: Vec<(String, Vec<f64>)>,
    pub summary: Value,
}

fn gra_error(error: impl std::fmt::Display) -> ApiError {
    ApiError::from_message(&error.to_string())
}

/// GRA of sequences: `(degrees, ranks)`.
pub fn gra_sequences(
    reference: &[f64],
    comparisons: &[Vec<f64>],
    options: &GraOptions,
) -> Result<(Vec<f64>, Vec<usize>), ApiError> {
    let result = gra::sequences(reference, comparisons, options).map_err(gra_error)?;
    Ok((result.degrees, result.ranks))
}

/// GRA of a decision matrix: `(degrees, ranks)`.
pub fn gra_decision_matrix(
    alternatives: &[Vec<f64>],
    criteria: &[Criterion],
    options: &GraOptions,
) -> Result<(Vec<f64>, Vec<usize>), ApiError> {
    let result = gra::decision_matrix(alternatives, criteria, options).map_err(gra_error)?;
    Ok((result.degrees, result.ranks))
}

/// A validated robot with a pose evaluator per cable model.
pub struct Calculator {
    robot: Robot,
    straight: PoseEvaluator,
    catenary: PoseEvaluator,
}

impl Calculator {
    pub fn new(spec: RobotSpec) -> Result<Self, ApiError> {
        let robot = Robot::new(spec)?;
        Ok(Calculator {
            straight: PoseEvaluator::new(robot.clone(), CableModel::Straight)?,
            catenary: PoseEvaluator::new(robot.clone(), CableModel::Catenary)?,
            robot,
        })
    }

    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    pub fn robot_json(&self) -> Value {
        json_of(&self.robot).unwrap_or(Value::Null)
    }

    fn context(&self, model: CableModel) -> &PoseEvaluator {
        match model {
            CableModel::Straight => &self.straight,
            CableModel::Catenary => &self.catenary,
        }
    }

    pub fn midline_top(&self) -> Value {
        json!({
            "straight": finite_or_null(self.straight.midline_top()),
            "catenary": finite_or_null(self.catenary.midline_top()),
            "centre": self.robot.midline(),
        })
    }

    /// The core's report of one pose, as the CLI prints it.
    pub fn report(&self, pose: &PoseInput, model: CableModel) -> Result<PoseReport, ApiError> {
        Ok(self.context(model).evaluate(pose, None)?)
    }

    /// The report as JSON plus `profiles`: 3D points of each cable from P to B_i
    /// (the catenary's actual shape; the chord for straight cables).
    pub fn pose(&self, pose: &PoseInput, model: &str) -> Result<Value, ApiError> {
        let model = model_of(model)?;
        let report = self.report(pose, model)?;
        let mut value = json_of(&report)?;
        value["record"] = record_of(&report);
        value["reason"] = record::reason(Ok(&report), self.robot.spec().speed_max)
            .map_or(Value::Null, |r| Value::String(r.to_string()));
        value["profiles"] = self.profiles(pose, &report, model)?;
        value["tensions"] = self.tensions(pose, &report, model)?;
        value["bounds"] = bounds_of(self.robot.spec(), &report);
        value["below_lowest_pulley"] = json!(self.robot.below_lowest_pulley(pose.position[2]));
        value["lowest_pulley"] = json!(self.robot.lowest_pulley_height());
        value["spans"] = json_of(&cable_spans(&self.robot, pose.position)?)?;
        value["cable_weight"] = json!(self.robot.cable_weight_per_length());
        Ok(value)
    }

    /// The tension at each point of `profiles`, per cable (the core's
    /// `cable::tension_profile`); null where P is infeasible.
    fn tensions(&self, pose: &PoseInput, report: &PoseReport, model: CableModel) -> Result<Value, ApiError> {
        let Some(distribution) = &report.distribution else {
            return Ok(Value::Null);
        };
        self.tension_curves(
            pose.position,
            model,
            distribution.cables.map(|c| Some(c.horizontal_force)),
        )
    }

    /// The tension along each cable at the points of [`Self::curves`]; 0 along a slack
    /// cable (`None`).
    fn tension_curves(
        &self,
        position: [f64; 3],
        model: CableModel,
        forces: [Option<f64>; 4],
    ) -> Result<Value, ApiError> {
        let spans = cable_spans(&self.robot, position)?;
        let weight = self.robot.cable_weight_per_length();
        let curves: Vec<Vec<f64>> = (0..4)
            .map(|i| match (model, forces[i]) {
                (CableModel::Catenary, Some(h)) => tension_profile(model, &spans[i], weight, h, PROFILE_POINTS),
                (CableModel::Straight, Some(h)) => tension_profile(model, &spans[i], weight, h, 2),
                (_, None) => vec![0.0; 2],
            })
            .collect();
        json_of(&curves)
    }

    pub fn pose_both(&self, pose: &PoseInput) -> Result<Value, ApiError> {
        Ok(json!({
            "straight": self.pose(pose, "straight")?,
            "catenary": self.pose(pose, "catenary")?,
        }))
    }

    fn profiles(&self, pose: &PoseInput, report: &PoseReport, model: CableModel) -> Result<Value, ApiError> {
        let Some(distribution) = &report.distribution else {
            return Ok(Value::Null);
        };
        let forces = distribution.cables.map(|c| Some(c.horizontal_force));
        self.curves(pose.position, model, forces)
    }

    /// 3D points of each cable from `position` to B_i: the catenary of horizontal force
    /// `H_i` (the chord for straight cables); a slack cable (`None`) is drawn as its chord.
    fn curves(&self, position: [f64; 3], model: CableModel, forces: [Option<f64>; 4]) -> Result<Value, ApiError> {
        let spans = cable_spans(&self.robot, position)?;
        let p = position;
        let weight = self.robot.cable_weight_per_length();
        let curves: Vec<Vec<[f64; 3]>> = (0..4)
            .map(|i| {
                let span = &spans[i];
                let points = match (model, forces[i]) {
                    (CableModel::Catenary, Some(h)) => catenary_profile(span, weight, h, PROFILE_POINTS),
                    _ => vec![[0.0, 0.0], [span.horizontal, span.vertical]],
                };
                points
                    .iter()
                    .map(|[s, z]| [p[0] + s * span.direction[0], p[1] + s * span.direction[1], p[2] + z])
                    .collect()
            })
            .collect();
        json_of(&curves)
    }

    /// Forward statics for one model (docs/SPEC.md section 12.3): where the end-effector
    /// rests for the unstrained lengths and load of `input`. The core's solution as JSON
    /// plus `profiles` (as for [`Self::pose`]; a slack cable is its chord).
    pub fn forward(&self, input: &ForwardInput, model: &str) -> Result<Value, ApiError> {
        let model = model_of(model)?;
        let solution = forward_statics(&self.robot, model, input).map_err(|e| match e {
            ForwardError::Input(e) => ApiError::from(e),
            other => ApiError::plain(other.to_string()),
        })?;
        let forces = solution.cables.map(|c| c.taut.then_some(c.horizontal_force));
        let mut value = json_of(&solution)?;
        value["profiles"] = self.curves(solution.position, model, forces)?;
        value["tensions"] = self.tension_curves(solution.position, model, forces)?;
        Ok(value)
    }

    pub fn workspace_grid(&self, height: f64, nx: usize, ny: usize) -> Result<Value, ApiError> {
        check_grid_size(nx, ny)?;
        let grid = WorkspaceGrid::over_frame(&self.robot, height, nx, ny);
        Ok(json!({
            "height": grid.height, "nx": grid.nx, "ny": grid.ny,
            "x_range": grid.x_range, "y_range": grid.y_range,
        }))
    }

    pub fn workspace_row(&self, grid: &GridInput, model: &str, row: usize) -> Result<Row, ApiError> {
        check_grid_size(grid.nx, grid.ny)?;
        if row >= grid.ny {
            return Err(ApiError::plain(format!(
                "row: must be below ny = {}, got {row}",
                grid.ny
            )));
        }
        let cells = workspace_row(self.context(model_of(model)?), &grid.grid(), row)?;
        Ok(Row {
            y: cells.first().map_or(f64::NAN, |c| c.y),
            x: cells.iter().map(|c| c.x).collect(),
            omega_s: cells
                .iter()
                .map(|c| {
                    if c.stable && c.omega_s.is_finite() {
                        c.omega_s
                    } else {
                        0.0
                    }
                })
                .collect(),
            feasible: cells.iter().map(|c| u8::from(c.stable)).collect(),
        })
    }

    /// The speed limit at a pose for one model (docs/SPEC.md section 14.2): `values` is
    /// `[x, y, z, ux, uy, uz, accel_along, kx, ky, kz]` (position, direction, tangential
    /// acceleration, curvature vector; no external force). Plain numbers rather than an
    /// object: deserialising one added 2.5 KB to the module (size budget: docs/browser.md).
    pub fn speed_limit(&self, values: &[f64], model: &str) -> Result<SpeedLimit, ApiError> {
        let Ok(v) = <[f64; 10]>::try_from(values) else {
            return Err(ApiError {
                message: format!(
                    "speed limit: expected 10 numbers (x, y, z, ux, uy, uz, accel_along, kx, ky, kz), got {}",
                    values.len()
                ),
                field: Some("speed limit".into()),
            });
        };
        let motion = Motion {
            direction: [v[3], v[4], v[5]],
            acceleration: v[6],
            curvature: [v[7], v[8], v[9]],
            external_force: [0.0; 3],
        };
        SpeedLimit::at(self.context(model_of(model)?), [v[0], v[1], v[2]], &motion).map_err(|e| match e {
            SpeedLimitError::Input(e) => ApiError::from(e),
            other => ApiError::plain(other.to_string()),
        })
    }

    /// A pose sequence in order, each warm-started from the previous: one series per
    /// column of the core's pose record (docs/SPEC.md section 11, the columns of
    /// `cablestab batch`), and the reason of each pose ("" when none). A pose that cannot
    /// be evaluated (under a pulley) is a row of zeros with its reason, as in the batch.
    pub fn trajectory(&self, poses: &[PoseInput], model: &str) -> Result<Trajectory, ApiError> {
        if poses.is_empty() || poses.len() > MAX_POSES {
            return Err(ApiError {
                message: format!("poses: need between 1 and {MAX_POSES} poses, got {}", poses.len()),
                field: Some("poses".into()),
            });
        }
        for (i, pose) in poses.iter().enumerate() {
            pose.validate().map_err(|e| ApiError {
                message: format!("poses[{i}]: {e}"),
                field: Some(format!("poses[{i}]")),
            })?;
        }
        let context = self.context(model_of(model)?);
        let speed_max = self.robot.spec().speed_max;
        let mut series: Vec<Vec<f64>> = (0..COLUMN_COUNT).map(|_| Vec::with_capacity(poses.len())).collect();
        let mut defined: Vec<Vec<u8>> = (0..COLUMN_COUNT).map(|_| Vec::with_capacity(poses.len())).collect();
        let mut reasons = Vec::with_capacity(poses.len());
        let mut binding = Vec::with_capacity(poses.len());
        evaluate_warm(context, poses, |_, evaluation| {
            for (column, value) in series.iter_mut().zip(record::values(evaluation)) {
                column.push(value);
            }
            for (column, d) in defined.iter_mut().zip(record::defined(evaluation.ok())) {
                column.push(u8::from(d));
            }
            reasons.push(record::reason(evaluation, speed_max).map_or_else(String::new, |r| r.to_string()));
            binding.push(BindingConstraint::of(evaluation).code());
        });
        let series = COLUMNS.iter().map(|c| c.name.to_string()).zip(series).collect();
        Ok(Trajectory {
            series,
            reasons,
            defined,
            binding,
        })
    }

    /// The paper study: series by name, and a summary without the series.
    pub fn paper_study(&self, params: &StudyParameters) -> Result<Study, ApiError> {
        if !SAMPLES.contains(&params.samples) {
            return Err(ApiError {
                message: format!(
                    "samples: must be between {} and {}, got {}",
                    SAMPLES.start(),
                    SAMPLES.end(),
                    params.samples
                ),
                field: Some("samples".into()),
            });
        }
        let study = paper_study(&self.robot, params)?;
        let mut series: Vec<(String, Vec<f64>)> = vec![
            ("times".into(), study.times.clone()),
            ("x".into(), study.positions.iter().map(|p| p[0]).collect()),
            ("y".into(), study.positions.iter().map(|p| p[1]).collect()),
            ("z".into(), study.positions.iter().map(|p| p[2]).collect()),
            ("speed".into(), study.speeds.clone()),
        ];
        for (name, omega) in ["omega_d11", "omega_d12", "omega_d21", "omega_d22"]
            .iter()
            .zip(&study.omega)
        {
            series.push((name.to_string(), omega.clone()));
        }
        series.push(("epsilon".into(), study.epsilon.clone()));
        for tensions in &study.tensions {
            for i in 0..4 {
                series.push((
                    format!("{}_T{}", tensions.model.name(), i + 1),
                    tensions.series.iter().map(|t| t[i]).collect(),
                ));
            }
        }
        let mut summary = json_of(&study)?;
        if let Value::Object(map) = &mut summary {
            for key in ["times", "positions", "speeds", "omega", "epsilon"] {
                map.remove(key);
            }
            if let Some(Value::Array(models)) = map.get_mut("tensions") {
                for model in models {
                    if let Value::Object(m) = model {
                        m.remove("series");
                    }
                }
            }
        }
        Ok(Study { series, summary })
    }
}

/// The motion of a map's cells from the page: `[vx, vy, vz]` m/s, or `[speed, ux, uy,
/// uz]` (the core's `MapMotion::with_speed`); with `speed_limit`, the speed limit along
/// the velocity's direction (a velocity of zero has none: an error).
pub fn map_motion(values: &[f64], speed_limit: bool) -> Result<MapMotion, ApiError> {
    let mut motion = match *values {
        [vx, vy, vz] => MapMotion {
            velocity: [vx, vy, vz],
            speed_limit_direction: None,
        },
        [speed, ux, uy, uz] => MapMotion::with_speed(speed, [ux, uy, uz])?,
        _ => {
            return Err(ApiError {
                message: format!(
                    "motion: expected 3 numbers (vx, vy, vz) or 4 (speed, ux, uy, uz), got {}",
                    values.len()
                ),
                field: Some("motion".into()),
            })
        }
    };
    motion.speed_limit_direction = None;
    if speed_limit {
        if motion.velocity == [0.0; 3] {
            return Err(ApiError {
                message: "motion: the speed limit needs a direction of motion: give a velocity or a direction".into(),
                field: Some("motion".into()),
            });
        }
        motion.speed_limit_direction = Some(motion.velocity);
    }
    Ok(motion)
}

/// Row `row` of the map over `grid` for cells moving as `motion` says: the core's
/// `workspace_row_moving`, with the page's grid limits.
pub fn map_row(
    context: &PoseEvaluator,
    grid: &GridInput,
    row: usize,
    motion: &MapMotion,
) -> Result<Vec<WorkspaceCell>, ApiError> {
    check_grid_size(grid.nx, grid.ny)?;
    Ok(workspace_row_moving(context, &grid.grid(), row, motion)?)
}

/// The most stable cell of an `nx` x `ny` grid over the frame at `height` (the core's
/// `most_stable_cell`): `{omega_s, x, y}`, or null when no cell is stable.
pub fn most_stable_cell(context: &PoseEvaluator, height: f64, nx: usize, ny: usize) -> Result<Value, ApiError> {
    check_grid_size(nx, ny)?;
    let grid = WorkspaceGrid::over_frame(context.robot(), height, nx, ny);
    let best = cablestab::workspace::most_stable_cell(context, &grid)?;
    Ok(best.map_or(Value::Null, |c| json!({"omega_s": c.omega_s, "x": c.x, "y": c.y})))
}

/// Points of a catenary's drawn profile, and of its tensions.
const PROFILE_POINTS: usize = 33;

/// How close each cable of a feasible pose is to its bounds (the core's
/// `BoundRatios` and `closest_bound`): `{cables: [{tension_max, tension_min, sag_ratio,
/// closest}], closest: {cable, bound, ratio}}` (cable 0-based), null where infeasible.
fn bounds_of(spec: &RobotSpec, report: &PoseReport) -> Value {
    let Some(distribution) = &report.distribution else {
        return Value::Null;
    };
    let cables: Vec<Value> = distribution
        .cables
        .iter()
        .map(|c| {
            let ratios = BoundRatios::of_robot_cable(spec, c);
            let mut value = serde_json::to_value(ratios).unwrap_or(Value::Null);
            value["closest"] = serde_json::to_value(ratios.closest().0).unwrap_or(Value::Null);
            value
        })
        .collect();
    let (cable, bound, ratio) = closest_bound(spec, &distribution.cables);
    json!({"cables": cables, "closest": {"cable": cable, "bound": bound, "ratio": finite_or_null(ratio)}})
}

/// The single-cable calculator's cable against the bounds of `spec` (the core's
/// `BoundRatios::of_free_cable`): the three ratios and whether each bound holds.
pub fn free_cable_bounds(spec: &RobotSpec, end_tensions: [f64; 2], sag_ratio: f64) -> Value {
    let r = BoundRatios::of_free_cable(spec, end_tensions, sag_ratio);
    let holds = r.holds();
    json!({
        "tension_max": finite_or_null(r.tension_max), "tension_min": finite_or_null(r.tension_min),
        "sag_ratio": finite_or_null(r.sag_ratio),
        "holds": {"tension_max": holds[0], "tension_min": holds[1], "sag_ratio": holds[2]},
        "within": r.within(),
    })
}

/// Grids of [`GRID_CELLS`] cells a side; an error names the side at fault.
pub fn check_grid_size(nx: usize, ny: usize) -> Result<(), ApiError> {
    for (name, n) in [("nx", nx), ("ny", ny)] {
        if !GRID_CELLS.contains(&n) {
            return Err(ApiError {
                message: format!(
                    "grid.{name}: must be between {} and {}, got {n}",
                    GRID_CELLS.start(),
                    GRID_CELLS.end()
                ),
                field: Some(format!("grid.{name}")),
            });
        }
    }
    Ok(())
}

fn finite_or_null(value: f64) -> Value {
    if value.is_finite() {
        json!(value)
    } else {
        Value::Null
    }
}

/// Series by name as a map (for tests and exports).
pub fn series_map(study: &Study) -> BTreeMap<&str, &[f64]> {
    study.series.iter().map(|(k, v)| (k.as_str(), v.as_slice())).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_robot_fields_are_the_paper_robot_s_numbers() {
        let fields = robot_fields();
        let robot = default_robot();
        let fields = fields.as_array().unwrap();
        assert_eq!(fields.len(), cablestab::robot_fields::ROBOT_FIELDS.len());
        assert_eq!(fields[5]["field"], json!("robot.pulleys[1].z"));
        let density = fields.iter().find(|f| f["field"] == "robot.cable_density").unwrap();
        assert!(robot["cable_density"].is_number());
        assert_eq!(
            (&density["label"], &density["unit"]),
            (&json!("Cable density"), &json!("kg/m"))
        );
        let stiffness = fields.iter().find(|f| f["field"] == "robot.cable_stiffness").unwrap();
        assert_eq!(stiffness["absent"], json!("inextensible"));
    }

    #[test]
    fn the_paper_defaults_are_the_spiral_at_its_start() {
        let defaults = paper_defaults();
        assert_eq!(defaults["pose"]["position"], json!([28.5, 20.0, 10.0]));
        assert_eq!(defaults["spiral"]["centre"], json!([18.5, 20.0]));
        assert_eq!(defaults["pose"]["acceleration"][2], json!(-0.2));
        assert_eq!(defaults["cable_weight"], json!(0.188 * 9.8));
    }

    #[test]
    fn default_robot_has_every_field() {
        let robot = default_robot();
        assert_eq!(robot["cable_density"], json!(0.188));
        assert_eq!(robot["pulleys"][2], json!([100.0, 90.0, 23.0]));
    }

    #[test]
    fn bad_robot_names_the_field() {
        let spec = RobotSpec {
            tension_min: -1.0,
            ..RobotSpec::default()
        };
        let error = validate_robot(spec).unwrap_err();
        assert_eq!(error.field.as_deref(), Some("robot.tension_min"));
        assert!(error.message.contains("must be positive"), "{}", error.message);
    }

    #[test]
    fn unknown_fields_are_found() {
        let known = json!({"a": 1, "b": {"c": 2}, "d": [{"e": 1}]});
        assert_eq!(unknown_field(&json!({"a": 1}), &known, "x"), None);
        assert_eq!(unknown_field(&json!({"f": 1}), &known, "x").as_deref(), Some("x.f"));
        assert_eq!(unknown_field(&json!({"f": null}), &known, "x"), None);
        assert_eq!(
            unknown_field(&json!({"b": {"g": 1}}), &known, "x").as_deref(),
            Some("x.b.g")
        );
        assert_eq!(
            unknown_field(&json!({"d": [{"h": 1}]}), &known, "x").as_deref(),
            Some("x.d[0].h")
        );
    }

    #[test]
    fn message_field_is_parsed() {
        let e = ApiError::from_message("robot.gravity: must be positive, got 0");
        assert_eq!(e.field.as_deref(), Some("robot.gravity"));
        let e = ApiError::from_message("unknown field `foo`, expected one of ...");
        assert_eq!(e.field, None);
    }

    #[test]
    fn single_cable_matches_the_worked_numbers() {
        let value = solve_cable(100.0, 13.0, 0.188 * 9.8, CableGiven::HorizontalForce(800.0), 11).unwrap();
        let close = |key: &str, want: f64| {
            let got = value[key].as_f64().unwrap();
            assert!((got - want).abs() <= 1e-6 * want.abs(), "{key}: {got} vs {want}");
        };
        close("tension_effector", 800.080682);
        close("tension_pulley", 824.031882);
        close("length", 101.060757);
        close("sag", 2.906094);
        assert_eq!(value["profile"].as_array().unwrap().len(), 11);
        let last = &value["profile"][10];
        assert!((last[0].as_f64().unwrap() - 100.0).abs() < 1e-9);
        assert!((last[1].as_f64().unwrap() - 13.0).abs() < 1e-6);
    }

    #[test]
    fn single_cable_errors_are_messages() {
        let error = solve_cable(100.0, 13.0, 1.8, CableGiven::Length(50.0), 11).unwrap_err();
        assert_eq!(error.field.as_deref(), Some("length"));
        let error = solve_cable(-1.0, 13.0, 1.8, CableGiven::HorizontalForce(1.0), 11).unwrap_err();
        assert_eq!(error.field.as_deref(), Some("span"));
    }

    #[test]
    fn series_with_nan_are_rejected() {
        assert!(check_series(&[1.0, 2.0], "a").is_ok());
        let error = check_series(&[1.0, f64::NAN], "omega").unwrap_err();
        assert!(error.message.starts_with("omega: sample 2"), "{}", error.message);
    }

    #[test]
    fn pose_reports_both_models_with_profiles() {
        let calc = Calculator::new(RobotSpec::default()).unwrap();
        let pose = PoseInput {
            position: [28.5, 20.0, 10.0],
            acceleration: [-3.947842, 0.0, -0.2],
            ..PoseInput::default()
        };
        let both = calc.pose_both(&pose).unwrap();
        let straight = &both["straight"]["distribution"]["cables"];
        let want = [849.2521, 442.2346, 270.6154, 423.5681];
        for (i, w) in want.iter().enumerate() {
            let t = straight[i]["tension_effector"].as_f64().unwrap();
            assert!((t - w).abs() < 1e-3, "cable {}: {t}", i + 1);
        }
        assert_eq!(both["catenary"]["profiles"].as_array().unwrap().len(), 4);
        assert_eq!(both["catenary"]["profiles"][0].as_array().unwrap().len(), 33);
        let end = &both["catenary"]["profiles"][1][32];
        assert!((end[0].as_f64().unwrap() - 100.0).abs() < 1e-9);
        assert!((end[2].as_f64().unwrap() - 23.0).abs() < 1e-6);
    }

    #[test]
    fn the_winch_lengths_of_a_pose_give_it_back_through_forward() {
        let calc = Calculator::new(RobotSpec::default()).unwrap();
        let position = [30.0, 40.0, 15.0];
        for model in ["catenary", "straight"] {
            let report = calc.pose(&PoseInput::at_rest(position), model).unwrap();
            let lengths: Vec<f64> = report["real_cables"]["unstrained_lengths"]
                .as_array()
                .unwrap()
                .iter()
                .map(|l| l.as_f64().unwrap())
                .collect();
            // Straight inextensible cables: four consistent lengths hold P exactly.
            let input = ForwardInput {
                lengths: lengths.clone().try_into().unwrap(),
                external_force: [0.0; 3],
                guess: None,
            };
            let solution = calc.forward(&input, model).unwrap();
            for (k, want) in position.iter().enumerate() {
                let got = solution["position"][k].as_f64().unwrap();
                assert!((got - want).abs() < 1e-8, "{model}: {got} vs {want}");
            }
            assert_eq!(solution["profiles"].as_array().unwrap().len(), 4);
            let end = &solution["profiles"][2].as_array().unwrap().last().unwrap().clone();
            assert!((end[0].as_f64().unwrap() - 100.0).abs() < 1e-9, "{model}: {end}");
            assert!((end[2].as_f64().unwrap() - 23.0).abs() < 1e-6, "{model}: {end}");
        }
    }

    #[test]
    fn forward_refuses_bad_lengths_naming_them() {
        let calc = Calculator::new(RobotSpec::default()).unwrap();
        let input = ForwardInput {
            lengths: [50.0, -1.0, 80.0, 60.0],
            external_force: [0.0; 3],
            guess: None,
        };
        let error = calc.forward(&input, "catenary").unwrap_err();
        assert_eq!(error.field.as_deref(), Some("forward.lengths[1]"));
        // Lengths far too short to reach the end-effector anywhere: an error, no pose.
        let short = ForwardInput {
            lengths: [1.0; 4],
            ..input
        };
        assert!(calc.forward(&short, "catenary").is_err());
        assert!(calc.forward(&short, "straight").is_err());
    }

    #[test]
    fn pose_under_a_pulley_is_an_error_not_a_panic() {
        let calc = Calculator::new(RobotSpec::default()).unwrap();
        let error = calc
            .pose(&PoseInput::at_rest([0.0, 0.0, 10.0]), "catenary")
            .unwrap_err();
        assert_eq!(error.field.as_deref(), Some("pose.position"));
        let error = calc
            .pose(&PoseInput::at_rest([50.0, 45.0, 10.0]), "elastic")
            .unwrap_err();
        assert_eq!(error.field.as_deref(), Some("model"));
    }

    #[test]
    fn the_speed_limit_is_the_cores_and_bad_directions_name_the_field() {
        let calc = Calculator::new(RobotSpec {
            omega_min: 0.02,
            ..RobotSpec::default()
        })
        .unwrap();
        let values = [40.0, 30.0, 10.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let got = calc.speed_limit(&values, "catenary").unwrap();
        let context = calc.context(CableModel::Catenary);
        let want = SpeedLimit::at(context, [40.0, 30.0, 10.0], &Motion::along([1.0, 1.0, 0.0])).unwrap();
        assert_eq!(got, want);
        assert_eq!(got.values()[1], 2.0);
        let mut bad = values;
        bad[3..6].fill(0.0);
        let error = calc.speed_limit(&bad, "straight").unwrap_err();
        assert_eq!(error.field.as_deref(), Some("direction"));
        assert!(calc.speed_limit(&values[..9], "straight").is_err());
    }

    #[test]
    fn workspace_rows_have_nx_cells() {
        let calc = Calculator::new(RobotSpec::default()).unwrap();
        let grid: GridInput = serde_json::from_value(calc.workspace_grid(10.0, 11, 7).unwrap()).unwrap();
        for row in 0..7 {
            let r = calc.workspace_row(&grid, "straight", row).unwrap();
            assert_eq!(r.x.len(), 11);
            assert!(r.omega_s.iter().all(|v| v.is_finite()));
        }
        assert!(calc.workspace_row(&grid, "straight", 7).is_err());
        assert!(calc.workspace_grid(10.0, 1, 7).is_err());
    }

    #[test]
    fn study_series_are_finite_and_named() {
        let calc = Calculator::new(RobotSpec::default()).unwrap();
        let input = StudyParameters {
            samples: 51,
            ..StudyParameters::default()
        };
        let study = calc.paper_study(&input).unwrap();
        let map = series_map(&study);
        for name in ["times", "x", "omega_d22", "epsilon", "catenary_T4", "straight_T1"] {
            assert_eq!(map[name].len(), 51, "{name}");
            check_series(map[name], name).unwrap();
        }
        assert_eq!(study.summary["sensitivity"].as_array().unwrap().len(), 2);
        assert!(study.summary.get("times").is_none());
    }

    #[test]
    fn trajectory_series_follow_the_poses() {
        let calc = Calculator::new(RobotSpec::default()).unwrap();
        let spiral = cablestab::trajectory::Spiral::default();
        let poses: Vec<PoseInput> = (0..21).map(|k| spiral.pose(k as f64 * 0.5)).collect();
        let trajectory = calc.trajectory(&poses, "catenary").unwrap();
        let map: BTreeMap<_, _> = trajectory.series.iter().map(|(k, v)| (k.as_str(), v)).collect();
        assert_eq!(map.len(), COLUMN_COUNT);
        assert_eq!(map["T1"].len(), 21);
        assert!(map["feasible"].iter().all(|&f| f == 1.0));
        assert!(map["stable"].iter().all(|&f| f == 1.0));
        assert!(trajectory.reasons.iter().all(String::is_empty));
        let single = calc.report(&poses[7], CableModel::Catenary).unwrap();
        let t = single.distribution.unwrap().cables[2].tension_effector;
        assert!((map["T3"][7] - t).abs() <= 1e-9 * t);
        assert!(calc.trajectory(&[], "catenary").is_err());
    }

    #[test]
    fn a_trajectory_has_the_binding_code_of_each_record_from_the_same_solve() {
        let calc = Calculator::new(RobotSpec::default()).unwrap();
        let poses = [
            PoseInput::at_rest([50.0, 45.0, 10.0]),
            PoseInput::at_rest([1.0, 1.0, 10.0]),
            PoseInput::at_rest([0.0, 0.0, 20.0]),
        ];
        let trajectory = calc.trajectory(&poses, "catenary").unwrap();
        let stable = &trajectory.series[record::index_of("stable").unwrap()].1;
        for (code, stable) in trajectory.binding.iter().zip(stable) {
            assert_eq!(*code == 0, *stable == 1.0);
        }
        assert_eq!(trajectory.binding[2], BindingConstraint::Unevaluated.code());
    }

    #[test]
    fn a_map_row_is_the_cores_row_at_the_motion_given_either_way() {
        let calc = Calculator::new(RobotSpec::default()).unwrap();
        let context = calc.context(CableModel::Catenary);
        let grid = GridInput {
            height: 10.0,
            nx: 11,
            ny: 10,
            x_range: [0.0, 100.0],
            y_range: [0.0, 90.0],
        };
        let by_velocity = map_motion(&[3.0, 4.0, 0.0], true).unwrap();
        let by_speed = map_motion(&[5.0, 0.6, 0.8, 0.0], true).unwrap();
        let close = |a: [f64; 3], b: [f64; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-15);
        assert!(close(by_velocity.velocity, by_speed.velocity));
        let row = map_row(context, &grid, 4, &by_velocity).unwrap();
        let core = workspace_row_moving(context, &grid.grid(), 4, &by_velocity).unwrap();
        assert_eq!(row, core);
        assert!(row.iter().any(|c| c.speed_limit > 0.0));
        let still = map_motion(&[0.0, 0.0, 0.0], false).unwrap();
        assert_eq!(still.speed_limit_direction, None);
        for bad in [&[1.0, 2.0][..], &[0.0, 0.0, 0.0]] {
            assert_eq!(map_motion(bad, true).unwrap_err().field.as_deref(), Some("motion"));
        }
        assert_eq!(
            map_motion(&[-1.0, 1.0, 0.0, 0.0], false).unwrap_err().field.as_deref(),
            Some("speed")
        );
        let best = most_stable_cell(context, 10.0, 11, 10).unwrap();
        assert!(best["omega_s"].as_f64().unwrap() > 0.0);
        assert_eq!(
            most_stable_cell(context, 10.0, 1, 10).unwrap_err().field.as_deref(),
            Some("grid.nx")
        );
    }

    #[test]
    fn a_pose_has_its_bounds_and_tensions_along_its_profiles() {
        let calc = Calculator::new(RobotSpec::default()).unwrap();
        let value = calc.pose(&PoseInput::at_rest([50.0, 45.0, 10.0]), "catenary").unwrap();
        let cables = value["distribution"]["cables"].as_array().unwrap();
        let t_b = cables[1]["tension_pulley"].as_f64().unwrap();
        let spec = calc.robot().spec();
        assert_eq!(
            value["bounds"]["cables"][1]["tension_max"].as_f64().unwrap(),
            t_b / spec.tension_max
        );
        assert_eq!(value["below_lowest_pulley"], json!(true));
        let tensions = value["tensions"][1].as_array().unwrap();
        assert_eq!(tensions.len(), value["profiles"][1].as_array().unwrap().len());
        assert!((tensions.last().unwrap().as_f64().unwrap() - t_b).abs() <= 1e-9 * t_b);
        let high = calc.pose(&PoseInput::at_rest([50.0, 45.0, 30.0]), "catenary").unwrap();
        assert_eq!(high["below_lowest_pulley"], json!(false));
        assert_eq!(high["bounds"], Value::Null);
        let free = free_cable_bounds(spec, [spec.tension_max * 2.0, spec.tension_min], 0.0);
        assert_eq!(free["holds"]["tension_max"], json!(false));
        assert_eq!(free["within"], json!(false));
    }

    #[test]
    fn trajectory_keeps_a_pose_under_a_pulley_as_a_row_with_its_reason() {
        let calc = Calculator::new(RobotSpec::default()).unwrap();
        let poses = [
            PoseInput::at_rest([30.0, 40.0, 10.0]),
            PoseInput::at_rest([0.0, 0.0, 10.0]),
        ];
        let trajectory = calc.trajectory(&poses, "catenary").unwrap();
        let map: BTreeMap<_, _> = trajectory.series.iter().map(|(k, v)| (k.as_str(), v)).collect();
        assert_eq!(map["feasible"].as_slice(), &[1.0, 0.0]);
        assert_eq!(map["T1"][1], 0.0);
        assert!(
            trajectory.reasons[1].contains("directly under pulley 1"),
            "{}",
            trajectory.reasons[1]
        );
    }

    #[test]
    fn gra_options_are_checked() {
        let reference = vec![1.0, 2.0, 3.0, 2.5];
        let comparisons = vec![vec![1.0, 2.1, 2.9, 2.4], vec![3.0, 1.0, 2.0, 4.0]];
        let (degrees, ranks) = gra_sequences(&reference, &comparisons, &GraOptions::default()).unwrap();
        assert!(degrees[0] > degrees[1]);
        assert_eq!(ranks, vec![1, 2]);
        let bad = GraOptions {
            zeta: 0.0,
            ..GraOptions::default()
        };
        assert!(gra_sequences(&reference, &comparisons, &bad).is_err());
        let constant = vec![vec![1.0, 1.0, 1.0, 1.0]];
        let error = gra_sequences(&reference, &constant, &GraOptions::default()).unwrap_err();
        assert!(!error.message.is_empty());
    }
}
