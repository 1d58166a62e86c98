//! WebAssembly bindings of the `cablestab` core for the browser calculator.
//!
//! The JavaScript surface is small and flat: plain objects in (the same JSON shapes as
//! the CLI's robot files and pose reports), plain objects out, series as
//! `Float64Array`. Every failure is a thrown JS `Error` carrying the core's message and,
//! where the core names one, the dotted path of the offending field in `error.field`.
//! Nothing returns NaN: non-finite numbers in objects become `null`, and a non-finite
//! value in a series is an error.
//!
//! The logic lives in [`api`], plain Rust on `serde_json::Value`, so that it is tested
//! natively; this file only converts between `JsValue` and those values.

pub mod api;
pub mod page;
pub mod plan;

use js_sys::{Array, Float64Array, Object, Reflect, Uint32Array};
use serde::Serialize;
use wasm_bindgen::prelude::*;

use api::ApiError;
use cablestab::workspace::WorkspaceCell;

/// How a map row's series reads a cell.
type CellValue<T> = fn(&WorkspaceCell) -> T;

fn js_error(error: ApiError) -> JsValue {
    let js = js_sys::Error::new(&error.message);
    if let Some(field) = &error.field {
        let _ = Reflect::set(&js, &"field".into(), &JsValue::from_str(field));
    }
    js.into()
}

fn to_js(value: &serde_json::Value) -> Result<JsValue, JsValue> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| js_error(ApiError::plain(e.to_string())))
}

fn from_js<T: serde::de::DeserializeOwned + Serialize>(value: JsValue, what: &str) -> Result<T, JsValue> {
    let value = defaulted(value);
    // Only shape errors come from here (the core validates after): name the argument.
    let typed: T = serde_wasm_bindgen::from_value(value.clone()).map_err(|e| shape_error(what, &e))?;
    let known = serde_json::to_value(&typed).map_err(|e| shape_error(what, &e))?;
    refuse_unknown_fields(value, &known, what)?;
    Ok(typed)
}

// The non-generic parts of `from_js` stay out of its copies (one per argument type),
// which keeps the browser module within its size budget.

/// A missing argument means "all defaults": an empty object.
#[inline(never)]
fn defaulted(value: JsValue) -> JsValue {
    if value.is_undefined() || value.is_null() {
        Object::new().into()
    } else {
        value
    }
}

/// serde's message about the argument `what`, without the "Error: " that
/// serde-wasm-bindgen's errors (JavaScript errors) print first. An unknown field is
/// named as the typo check below names it (`robot.mas`), so the page can point at it.
#[inline(never)]
fn shape_error(what: &str, error: &dyn std::fmt::Display) -> JsValue {
    let text = error.to_string();
    let text = text.strip_prefix("Error: ").unwrap_or(&text);
    let unknown = text
        .strip_prefix("unknown field `")
        .and_then(|rest| rest.split('`').next());
    js_error(match unknown {
        Some(name) => ApiError {
            message: format!("{what}: unknown field `{name}`"),
            field: Some(format!("{what}.{name}")),
        },
        None => ApiError {
            message: format!("{what}: {text}"),
            field: Some(what.into()),
        },
    })
}

/// serde-wasm-bindgen looks up known fields only, so a typo would pass silently:
/// compare the keys given with the fields of the parsed value serialised back.
#[inline(never)]
fn refuse_unknown_fields(value: JsValue, known: &serde_json::Value, what: &str) -> Result<(), JsValue> {
    let given: serde_json::Value = serde_wasm_bindgen::from_value(value).map_err(|e| shape_error(what, &e))?;
    match api::unknown_field(&given, known, what) {
        Some(path) => {
            let (parent, name) = path.rsplit_once('.').unwrap_or((what, &path));
            Err(js_error(ApiError {
                message: format!("{parent}: unknown field `{name}`"),
                field: Some(path.clone()),
            }))
        }
        None => Ok(()),
    }
}

fn float64(values: &[f64], name: &str) -> Result<Float64Array, JsValue> {
    api::check_series(values, name).map_err(js_error)?;
    Ok(Float64Array::from(values))
}

fn set(target: &Object, key: &str, value: &JsValue) {
    let _ = Reflect::set(target, &JsValue::from_str(key), value);
}

/// The columns of the pose record (docs/SPEC.md section 11), in order: `{name, unit,
/// description, kind}` with kind `"flag"`, `"count"` or `"real"`. Exports and tables take
/// their names and units from here.
#[wasm_bindgen(js_name = recordColumns)]
pub fn record_columns() -> Result<JsValue, JsValue> {
    to_js(&api::record_columns())
}

/// The limits of the page's inputs, stated before they are met: `{grid: [min, max]}`
/// cells a side of a workspace map, `samples: [min, max]` of the study, `poses`, the
/// most rows of a trajectory.
#[wasm_bindgen(js_name = inputLimits)]
pub fn input_limits() -> Result<JsValue, JsValue> {
    to_js(&api::limits())
}

/// The robot's numbers, one object each: `{field, parameter, unit, label, symbol,
/// description, default, absent}` (docs/SPEC.md section 1); the robot form's fields.
#[wasm_bindgen(js_name = robotFields)]
pub fn robot_fields() -> Result<JsValue, JsValue> {
    to_js(&api::robot_fields())
}

/// The paper's study inputs: `{spiral, pose, cable_weight}`, its spiral (docs/SPEC.md
/// section 5), the spiral's pose at t = 0 and the cable weight per metre rho g (N/m).
#[wasm_bindgen(js_name = paperDefaults)]
pub fn paper_defaults() -> Result<JsValue, JsValue> {
    to_js(&api::paper_defaults())
}

/// The paper's camera robot, every field filled in (docs/SPEC.md section 1).
#[wasm_bindgen(js_name = defaultRobot)]
pub fn default_robot() -> Result<JsValue, JsValue> {
    to_js(&api::default_robot())
}

/// Validates a robot object (missing fields take the paper's values) and returns it
/// with every field filled in; throws the core's message otherwise.
#[wasm_bindgen(js_name = validateRobot)]
pub fn validate_robot(robot: JsValue) -> Result<JsValue, JsValue> {
    let spec: cablestab::RobotSpec = from_js(robot, "robot")?;
    to_js(&api::validate_robot(spec).map_err(js_error)?)
}

/// The single-cable calculator (docs/SPEC.md section 7). `given` is `{horizontal_force: H}` or
/// `{length: L}`. Returns the cable state plus its profile (`points` pairs of
/// horizontal distance and height above the low end). A cable whose numbers overflow
/// (H far too small for its span) is an error naming the field at fault (`span`,
/// `rise`, `horizontal_force` or `length`), never an object of nulls.
#[wasm_bindgen(js_name = solveCable)]
pub fn solve_cable(span: f64, rise: f64, weight: f64, given: JsValue, points: usize) -> Result<JsValue, JsValue> {
    let given: cablestab::single_cable::CableGiven = from_js(given, "given")?;
    to_js(&api::solve_cable(span, rise, weight, given, points).map_err(js_error)?)
}

/// How a cable of the single-cable calculator (its end tensions and sag ratio, as
/// `solveCable` gives them) keeps the bounds of `robot` (the core's
/// `BoundRatios::of_free_cable`): `{tension_max, tension_min, sag_ratio, holds:
/// {tension_max, tension_min, sag_ratio}, within}`, each ratio 1 at its bound.
#[wasm_bindgen(js_name = cableBounds)]
pub fn cable_bounds(
    robot: JsValue,
    tension_effector: f64,
    tension_pulley: f64,
    sag_ratio: f64,
) -> Result<JsValue, JsValue> {
    let spec: cablestab::RobotSpec = from_js(robot, "robot")?;
    to_js(&api::free_cable_bounds(
        &spec,
        [tension_effector, tension_pulley],
        sag_ratio,
    ))
}

/// A robot with the pose evaluators of both cable models (z_M computed once).
#[wasm_bindgen]
pub struct Calculator {
    inner: api::Calculator,
}

#[wasm_bindgen]
impl Calculator {
    /// Builds the calculator; throws the core's message for a bad robot.
    #[wasm_bindgen(constructor)]
    pub fn new(robot: JsValue) -> Result<Calculator, JsValue> {
        let spec: cablestab::RobotSpec = from_js(robot, "robot")?;
        Ok(Calculator {
            inner: api::Calculator::new(spec).map_err(js_error)?,
        })
    }

    /// The robot, every field filled in.
    pub fn robot(&self) -> Result<JsValue, JsValue> {
        to_js(&self.inner.robot_json())
    }

    /// `{straight, catenary, centre}`: the height z_M of the top of the midline per model,
    /// and the midline's centre `[x_c, y_c]` (centroid of the pulleys, docs/SPEC.md section 4).
    #[wasm_bindgen(js_name = midlineTop)]
    pub fn midline_top(&self) -> Result<JsValue, JsValue> {
        to_js(&self.inner.midline_top())
    }

    /// One pose for one model (`"straight"` or `"catenary"`): the core's PoseReport,
    /// plus `record` (the pose record's values in the order of `recordColumns()`),
    /// `reason` (why numbers are zero or f(v) is clamped, or null) and `profiles` (3D
    /// points of each cable) for drawing.
    pub fn pose(&self, pose: JsValue, model: &str) -> Result<JsValue, JsValue> {
        let pose: cablestab::PoseInput = from_js(pose, "pose")?;
        to_js(&self.inner.pose(&pose, model).map_err(js_error)?)
    }

    /// One pose for both models: `{straight, catenary}`.
    #[wasm_bindgen(js_name = poseBoth)]
    pub fn pose_both(&self, pose: JsValue) -> Result<JsValue, JsValue> {
        let pose: cablestab::PoseInput = from_js(pose, "pose")?;
        to_js(&self.inner.pose_both(&pose).map_err(js_error)?)
    }

    /// Forward statics (docs/SPEC.md section 12.3) for one model: `input` is
    /// `{lengths: [L0_1..L0_4] (m), external_force: [x, y, z] (N), guess: [x, y, z] | null}`;
    /// returns `{position, cables: [{taut, horizontal_force, vertical_force_effector,
    /// tension_effector, tension_pulley, stretch}], stiffness, stable, iterations,
    /// continued, residual, profiles}`. Lengths the cables cannot reach with are an
    /// error naming `forward.lengths[i]` or the cable.
    pub fn forward(&self, input: JsValue, model: &str) -> Result<JsValue, JsValue> {
        let input: cablestab::forward::ForwardInput = from_js(input, "forward")?;
        to_js(&self.inner.forward(&input, model).map_err(js_error)?)
    }

    /// The speed limit at a pose for one model (docs/SPEC.md section 14.2): `values` is
    /// `[x, y, z, ux, uy, uz, accel_along, kx, ky, kz]` (position m, direction, tangential
    /// acceleration m/s^2, curvature vector 1/m towards the centre of the turn; zeros for a
    /// straight pass); returns `{speed, admissible_at_rest, code, cable, text}` (code: 1
    /// v_max, 2 margin, 3 T_min, 4 T_max, 5 sag limit, 6 equilibrium, 7 midline point Q;
    /// cable 1..4 or 0). A zero or non-finite direction is an error naming `direction`.
    #[wasm_bindgen(js_name = speedLimit)]
    pub fn speed_limit(&self, values: Vec<f64>, model: &str) -> Result<JsValue, JsValue> {
        let limit = self.inner.speed_limit(&values, model).map_err(js_error)?;
        let [speed, code, cable] = limit.values();
        let out = Object::new();
        set(&out, "speed", &JsValue::from_f64(speed));
        set(
            &out,
            "admissible_at_rest",
            &JsValue::from_bool(limit.admissible_at_rest),
        );
        set(&out, "code", &JsValue::from_f64(code));
        set(&out, "cable", &JsValue::from_f64(cable));
        set(&out, "text", &JsValue::from_str(&limit.binding.to_string()));
        Ok(out.into())
    }

    /// The workspace grid over the frame at `height` (`{height, nx, ny, x_range, y_range}`).
    #[wasm_bindgen(js_name = workspaceGrid)]
    pub fn workspace_grid(&self, height: f64, nx: usize, ny: usize) -> Result<JsValue, JsValue> {
        to_js(&self.inner.workspace_grid(height, nx, ny).map_err(js_error)?)
    }

    /// A trajectory: an array of poses, evaluated in order with warm starts. Returns
    /// one Float64Array per column of the pose record (`feasible`, `stable`, `T1`..,
    /// `omega_d`, ...: see `recordColumns()`), `reason`, an array of strings, and
    /// `defined`, one Uint8Array per column: 1 where its quantity exists (a tension
    /// where P is feasible, the index where it is defined), 0 where its value is a 0
    /// that stands for nothing.
    pub fn trajectory(&self, poses: JsValue, model: &str) -> Result<JsValue, JsValue> {
        let poses: Vec<cablestab::PoseInput> = from_js(poses, "poses")?;
        let trajectory = self.inner.trajectory(&poses, model).map_err(js_error)?;
        let out = Object::new();
        for (name, values) in &trajectory.series {
            set(&out, name, &float64(values, name)?.into());
        }
        let reasons: Array = trajectory.reasons.iter().map(|r| JsValue::from_str(r)).collect();
        set(&out, "reason", &reasons.into());
        let defined = Object::new();
        for ((name, _), mask) in trajectory.series.iter().zip(&trajectory.defined) {
            set(&defined, name, &js_sys::Uint8Array::from(&mask[..]).into());
        }
        set(&out, "defined", &defined.into());
        set(
            &out,
            "binding",
            &js_sys::Uint8Array::from(&trajectory.binding[..]).into(),
        );
        Ok(out.into())
    }

    /// The paper's study (docs/SPEC.md section 5) with `params` (`{spiral, duration, samples}`,
    /// missing fields = paper defaults). Series are Float64Arrays.
    #[wasm_bindgen(js_name = paperStudy)]
    pub fn paper_study(&self, params: JsValue) -> Result<JsValue, JsValue> {
        let params: cablestab::study::StudyParameters = from_js(params, "study")?;
        let study = self.inner.paper_study(&params).map_err(js_error)?;
        let out = Object::new();
        for (name, series) in &study.series {
            set(&out, name, &float64(series, name)?.into());
        }
        set(&out, "summary", &to_js(&study.summary)?);
        Ok(out.into())
    }
}

/// Grey relational analysis of sequences (docs/SPEC.md section 6): `reference` a
/// Float64Array, `comparisons` an array of them, `options`
/// `{zeta, normalisation: "min-max"|"initial"|"mean", extremes: "global"|"per-sequence", weights}`
/// (missing fields: zeta 0.5, min-max, global).
/// Returns `{degrees: Float64Array, ranks: Uint32Array}` (rank 1 = strongest).
#[wasm_bindgen(js_name = graSequences)]
pub fn gra_sequences(reference: Vec<f64>, comparisons: Array, options: JsValue) -> Result<JsValue, JsValue> {
    let comparisons = arrays(&comparisons)?;
    let options: cablestab::gra::GraOptions = from_js(options, "gra")?;
    let result = api::gra_sequences(&reference, &comparisons, &options).map_err(js_error)?;
    gra_to_js(&result.0, &result.1)
}

fn arrays(values: &Array) -> Result<Vec<Vec<f64>>, JsValue> {
    values
        .iter()
        .enumerate()
        .map(|(i, value)| {
            if value.is_instance_of::<Float64Array>() {
                Ok(Float64Array::from(value).to_vec())
            } else {
                serde_wasm_bindgen::from_value::<Vec<f64>>(value)
                    .map_err(|e| js_error(ApiError::plain(format!("sequence {}: {e}", i + 1))))
            }
        })
        .collect()
}

fn gra_to_js(degrees: &[f64], ranks: &[usize]) -> Result<JsValue, JsValue> {
    let out = Object::new();
    set(&out, "degrees", &float64(degrees, "degrees")?.into());
    let ranks: Vec<u32> = ranks.iter().map(|&r| r as u32).collect();
    set(&out, "ranks", &Uint32Array::from(&ranks[..]).into());
    Ok(out.into())
}

// ---------------------------------------------------------------- the page's views

/// The pose at time `t` of the study's spiral (docs/SPEC.md section 5, Eq. 26): `{position,
/// velocity, acceleration, external_force}`; `study` as for `paperStudy`.
#[wasm_bindgen(js_name = spiralPose)]
pub fn spiral_pose(study: JsValue, t: f64) -> Result<JsValue, JsValue> {
    let study: cablestab::study::StudyParameters = from_js(study, "study")?;
    let pose = page::spiral_pose(&study.spiral, t).map_err(js_error)?;
    to_js(&serde_json::to_value(pose).map_err(|e| js_error(ApiError::plain(e.to_string())))?)
}

/// `points` positions `[x, y, z]` of the study's spiral from 0 to its duration.
#[wasm_bindgen(js_name = spiralPath)]
pub fn spiral_path(params: JsValue, points: usize) -> Result<JsValue, JsValue> {
    let params: cablestab::study::StudyParameters = from_js(params, "study")?;
    let path = page::spiral_path(&params, points).map_err(js_error)?;
    to_js(&serde_json::json!(path))
}

/// The paper's Table 3, Table 4 and minimum eps, as the core holds them (docs/SPEC.md 8.7, 8.8).
#[wasm_bindgen(js_name = paperTables)]
pub fn paper_tables() -> Result<JsValue, JsValue> {
    to_js(&page::paper_tables())
}

/// A CSV cell read as JavaScript's unary + reads it (`None`: empty or NaN).
fn js_number(cell: &str) -> Option<f64> {
    let value = JsValue::from_str(cell).unchecked_into_f64();
    (!cell.is_empty() && !value.is_nan()).then_some(value)
}

/// Parses a trajectory CSV in the CLI's `batch` input format (`t,x,y,z,vx,vy,vz,ax,ay,az`
/// and optionally `fex,fey,fez`): `{t, speed: Float64Array, poses: [...]}`; bad input
/// names its line and column.
#[wasm_bindgen(js_name = parseTrajectoryCsv)]
pub fn parse_trajectory_csv(name: &str, text: &str) -> Result<JsValue, JsValue> {
    let number = |cell: &str| {
        // Unary + of JavaScript, as Number(cell).
        let value = JsValue::from_str(cell).unchecked_into_f64();
        (!cell.is_empty() && !value.is_nan()).then_some(value)
    };
    let (times, poses) = page::parse_trajectory_csv(name, text, number).map_err(js_error)?;
    let out = Object::new();
    set(&out, "t", &float64(&times, "t")?.into());
    let speeds: Vec<f64> = poses.iter().map(cablestab::PoseInput::speed).collect();
    set(&out, "speed", &float64(&speeds, "speed")?.into());
    set(
        &out,
        "poses",
        &to_js(&serde_json::to_value(poses).map_err(|e| js_error(ApiError::plain(e.to_string())))?)?,
    );
    Ok(out.into())
}

/// The fastest safe plan along a path (docs/SPEC.md section 15), as `cablestab plan`
/// makes it: `input` as [`plan::PlanInput`] (`{path_csv, name, curve, model, a_max,
/// v_max, omega_min, start_speed, end_speed, points, per_interval}`; `path_csv` null
/// for the paper's spiral); returns what [`plan::plan_path`] describes. Bad input
/// throws a message naming its field (`plan.a_max`, `path[3]`).
#[wasm_bindgen(js_name = planPath)]
pub fn plan_path(robot: JsValue, input: JsValue) -> Result<JsValue, JsValue> {
    let spec: cablestab::RobotSpec = from_js(robot, "robot")?;
    let input: plan::PlanInput = from_js(input, "plan")?;
    to_js(&plan::plan_path(spec, &input, &js_number).map_err(js_error)?)
}

/// The workspace map's quantities for one model, built once per worker.
#[wasm_bindgen]
pub struct MapCalculator {
    context: cablestab::PoseEvaluator,
}

#[wasm_bindgen]
impl MapCalculator {
    /// `robot` as for [`Calculator`]; `model` `"straight"` or `"catenary"`.
    #[wasm_bindgen(constructor)]
    pub fn new(robot: JsValue, model: &str) -> Result<MapCalculator, JsValue> {
        let spec: cablestab::RobotSpec = from_js(robot, "robot")?;
        let robot = cablestab::Robot::new(spec).map_err(|e| js_error(e.into()))?;
        let model: cablestab::CableModel = model.parse().map_err(|e: cablestab::InputError| js_error(e.into()))?;
        let context = cablestab::PoseEvaluator::new(robot, model).map_err(|e| js_error(e.into()))?;
        Ok(MapCalculator { context })
    }

    /// Row `row` of `grid` (the core's `workspace_row_moving`): every cell moving with
    /// `motion`, `[vx, vy, vz]` m/s or `[speed, ux, uy, uz]` (a speed along a direction),
    /// and with `speed_limit` the speed limit along the velocity's direction. Float64Arrays
    /// `x`, `omega_s`, `omega_d`, `margin`, `speed_limit`, `tension_max` (0 where the index
    /// is undefined) and Uint8Arrays `binding` (the core's `BindingConstraint` codes: 0
    /// defined, 1 T_min, 2 T_max, 3 sag ratio, 4 no equilibrium, 5 Q infeasible, 6 not
    /// evaluable), `feasible` (P), `stable` (the index defined) and `within_margin`.
    pub fn row(&self, grid: JsValue, row: usize, motion: Vec<f64>, speed_limit: bool) -> Result<JsValue, JsValue> {
        let grid: api::GridInput = from_js(grid, "grid")?;
        let motion = api::map_motion(&motion, speed_limit).map_err(js_error)?;
        let cells = api::map_row(&self.context, &grid, row, &motion).map_err(js_error)?;
        let out = Object::new();
        set(&out, "y", &JsValue::from_f64(cells.first().map_or(f64::NAN, |c| c.y)));
        let reals: [(&str, CellValue<f64>); 6] = [
            ("x", |c| c.x),
            ("omega_s", |c| c.omega_s),
            ("omega_d", |c| c.omega_d),
            ("margin", |c| c.margin),
            ("speed_limit", |c| c.speed_limit),
            ("tension_max", |c| c.max_tension),
        ];
        for (name, value) in reals {
            let values: Vec<f64> = cells.iter().map(value).collect();
            set(&out, name, &float64(&values, name)?.into());
        }
        let flags: [(&str, CellValue<u8>); 4] = [
            ("binding", |c| c.binding.code()),
            ("feasible", |c| u8::from(c.feasible)),
            ("stable", |c| u8::from(c.stable)),
            ("within_margin", |c| u8::from(c.within_margin)),
        ];
        for (name, value) in flags {
            let values: Vec<u8> = cells.iter().map(value).collect();
            set(&out, name, &js_sys::Uint8Array::from(&values[..]).into());
        }
        Ok(out.into())
    }

    /// The most stable cell of an `nx` x `ny` grid over the frame at `height` (the
    /// core's `most_stable_cell`): `{omega_s, x, y}` or null (a reference for one pose's
    /// Omega_s).
    #[wasm_bindgen(js_name = bestOmegaS)]
    pub fn best_omega_s(&self, height: f64, nx: usize, ny: usize) -> Result<JsValue, JsValue> {
        to_js(&api::most_stable_cell(&self.context, height, nx, ny).map_err(js_error)?)
    }
}
