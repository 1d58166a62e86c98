//! WebAssembly bindings of the `cablestab` core for the browser calculator (issue 4).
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

use js_sys::{Array, Float64Array, Object, Reflect, Uint32Array};
use serde::Serialize;
use wasm_bindgen::prelude::*;

use api::ApiError;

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
    // A missing argument means "all defaults": an empty object.
    let value = if value.is_undefined() || value.is_null() {
        Object::new().into()
    } else {
        value
    };
    // Only shape errors come from here (the core validates after): name the argument.
    let shape = |message: String, field: String| {
        js_error(ApiError {
            message,
            field: Some(field),
        })
    };
    let typed: T =
        serde_wasm_bindgen::from_value(value.clone()).map_err(|e| shape(format!("{what}: {e}"), what.into()))?;
    // serde-wasm-bindgen looks up known fields only, so a typo would pass silently:
    // compare the keys given with the fields of the result.
    let given: serde_json::Value =
        serde_wasm_bindgen::from_value(value).map_err(|e| shape(format!("{what}: {e}"), what.into()))?;
    let known = serde_json::to_value(&typed).map_err(|e| shape(format!("{what}: {e}"), what.into()))?;
    if let Some(path) = api::unknown_field(&given, &known, what) {
        let (parent, name) = path.rsplit_once('.').unwrap_or((what, &path));
        return Err(shape(format!("{parent}: unknown field `{name}`"), path.clone()));
    }
    Ok(typed)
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

/// The paper's camera robot, every field filled in (SPEC section 1).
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

/// The single-cable calculator (SPEC section 7). `given` is `{horizontal_force: H}` or
/// `{length: L}`. Returns the cable state plus its profile (`points` pairs of
/// horizontal distance and height above the low end).
#[wasm_bindgen(js_name = solveCable)]
pub fn solve_cable(span: f64, rise: f64, weight: f64, given: JsValue, points: usize) -> Result<JsValue, JsValue> {
    let given: cablestab::single_cable::CableGiven = from_js(given, "given")?;
    to_js(&api::solve_cable(span, rise, weight, given, points).map_err(js_error)?)
}

/// A robot with the stability contexts of both cable models (z_M computed once).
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

    /// `{straight, catenary}`: the height z_M of the top of the midline per model.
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

    /// The workspace grid over the frame at `height` (`{height, nx, ny, x_range, y_range}`).
    #[wasm_bindgen(js_name = workspaceGrid)]
    pub fn workspace_grid(&self, height: f64, nx: usize, ny: usize) -> Result<JsValue, JsValue> {
        to_js(&self.inner.workspace_grid(height, nx, ny).map_err(js_error)?)
    }

    /// One row (fixed y) of the workspace map: `{x, y, feasible: Uint8Array, omega_s}`
    /// with `omega_s` 0 where infeasible.
    #[wasm_bindgen(js_name = workspaceRow)]
    pub fn workspace_row(&self, grid: JsValue, model: &str, row: usize) -> Result<JsValue, JsValue> {
        let grid: api::GridInput = from_js(grid, "grid")?;
        let row = self.inner.workspace_row(&grid, model, row).map_err(js_error)?;
        let out = Object::new();
        set(&out, "y", &JsValue::from_f64(row.y));
        set(&out, "x", &float64(&row.x, "x")?.into());
        set(&out, "omega_s", &float64(&row.omega_s, "omega_s")?.into());
        set(&out, "feasible", &js_sys::Uint8Array::from(&row.feasible[..]).into());
        Ok(out.into())
    }

    /// A trajectory: an array of poses, evaluated in order with warm starts. Returns
    /// one Float64Array per column of the pose record (`feasible`, `stable`, `T1`..,
    /// `omega_d`, ...: see `recordColumns()`), and `reason`, an array of strings.
    pub fn trajectory(&self, poses: JsValue, model: &str) -> Result<JsValue, JsValue> {
        let poses: Vec<cablestab::PoseInput> = from_js(poses, "poses")?;
        let trajectory = self.inner.trajectory(&poses, model).map_err(js_error)?;
        let out = Object::new();
        for (name, values) in &trajectory.series {
            set(&out, name, &float64(values, name)?.into());
        }
        let reasons: Array = trajectory.reasons.iter().map(|r| JsValue::from_str(r)).collect();
        set(&out, "reason", &reasons.into());
        Ok(out.into())
    }

    /// The paper's study (SPEC section 5) with `params` (`{spiral, duration, samples}`,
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

/// Grey relational analysis of sequences (SPEC section 6): `reference` a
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

/// Grey relational analysis of a decision matrix: `alternatives` an array of
/// Float64Arrays (one per alternative, one value per criterion), `criteria` an array of
/// `"larger-better"` / `"smaller-better"`.
#[wasm_bindgen(js_name = graDecisionMatrix)]
pub fn gra_decision_matrix(alternatives: Array, criteria: JsValue, options: JsValue) -> Result<JsValue, JsValue> {
    let alternatives = arrays(&alternatives)?;
    let criteria: Vec<cablestab::gra::Criterion> = from_js(criteria, "criteria")?;
    let options: cablestab::gra::GraOptions = from_js(options, "gra")?;
    let result = api::gra_decision_matrix(&alternatives, &criteria, &options).map_err(js_error)?;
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
