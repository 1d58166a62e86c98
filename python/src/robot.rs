//! `cablestab.Robot`: a validated robot (docs/SPEC.md section 1) from keyword fields,
//! a dict or a TOML/JSON file, with the paper's values for every field not given.

use std::path::PathBuf;

use cablestab::{Robot, RobotSpec};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use pythonize::depythonize;

use crate::error::{from_core, input_error, to_python};

/// A 4-1 cable robot, validated on construction (docs/SPEC.md section 1).
///
/// `Robot(spec=None, **fields)`: from a dict `spec` and/or keyword fields (keywords
/// win); every field not given takes the paper's value (the camera robot of its
/// Table 1). `Robot.from_file("robot.toml")` reads the CLI's `--config` file (a .toml
/// or .json file). Fields, SI units:
///
/// - `pulleys`: 4x3 pulley exit points B_1..B_4, m (base frame, z up);
/// - `cable_density`: kg/m; `end_effector_mass`: kg;
/// - `tension_min`, `tension_max`: tension bounds, N;
/// - `sag_ratio_max`: sag-to-span limit (catenary model); `gravity`: m/s^2;
/// - `speed_max`: v_max of f(v), m/s; `weights`: dict p1, p2, q1, q2 of Omega_s;
/// - `midline_top`: z_M, m, or None to compute it;
/// - `cable_stiffness`: axial stiffness EA of each cable, N, or None for inextensible
///   cables (docs/SPEC.md section 12);
/// - `omega_min`: the least Omega_d accepted, in [0, 1), default 0 (docs/SPEC.md 14.1).
///
/// Raises `InputError` naming the field (`robot.tension_min`, `robot.pulleys[0].z`).
#[pyclass(name = "Robot", module = "cablestab", frozen)]
#[derive(Clone)]
pub struct PyRobot {
    pub robot: Robot,
}

/// The fields as a plain dict (numpy arrays become lists).
fn spec_dict<'py>(py: Python<'py>, spec: &RobotSpec) -> PyResult<Bound<'py, PyDict>> {
    let value = to_python(py, spec)?;
    Ok(value.cast_into::<PyDict>()?)
}

/// `value.tolist()` for numpy arrays and scalars, so serde sees lists and floats.
fn plain<'py>(value: Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    if value.hasattr("tolist")? {
        value.call_method0("tolist")
    } else {
        Ok(value)
    }
}

/// Refuses a bool anywhere in `value` (Python would take `True` as 1), naming it as
/// the core names its fields: `robot.pulleys[2].z` (counted from 0), `robot.weights.q1`.
fn refuse_bools(field: &str, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
    use pyo3::types::{PyBool, PyList};
    if value.is_instance_of::<PyBool>() {
        return Err(input_error(field, format!("must be a number, got {}", value.repr()?)));
    }
    if let Ok(list) = value.cast::<PyList>() {
        for (i, item) in list.iter().enumerate() {
            let inner = if name == "pulleys" && field.contains('[') {
                format!("{field}.{}", ["x", "y", "z"].get(i).unwrap_or(&"?"))
            } else {
                format!("{field}[{i}]")
            };
            refuse_bools(&inner, name, &item)?;
        }
    } else if let Ok(dict) = value.cast::<PyDict>() {
        for (key, item) in dict.iter() {
            refuse_bools(&format!("{field}.{key}"), name, &item)?;
        }
    }
    Ok(())
}

/// The spec of `fields` over the paper's defaults; an unknown or mistyped field is
/// named (serde alone would not say which one failed).
fn spec_from(py: Python<'_>, fields: &Bound<'_, PyDict>) -> PyResult<RobotSpec> {
    let defaults = spec_dict(py, &RobotSpec::default())?;
    let merged = defaults.copy()?;
    for (key, value) in fields.iter() {
        let name: String = key
            .extract()
            .map_err(|_| input_error("robot", "field names must be strings"))?;
        if !defaults.contains(&name)? {
            let known: Vec<String> = defaults.keys().iter().map(|k| k.to_string()).collect();
            return Err(input_error(
                &format!("robot.{name}"),
                format!("unknown field (expected one of {})", known.join(", ")),
            ));
        }
        let value = plain(value)?;
        refuse_bools(&format!("robot.{name}"), &name, &value)?;
        let alone = defaults.copy()?;
        alone.set_item(&name, &value)?;
        if let Err(e) = depythonize::<RobotSpec>(alone.as_any()) {
            return Err(input_error(&format!("robot.{name}"), e));
        }
        merged.set_item(&name, value)?;
    }
    depythonize::<RobotSpec>(merged.as_any()).map_err(|e| input_error("robot", e))
}

/// Reads a TOML or JSON file (by extension, any other refused) as the CLI's
/// `--config` does.
fn spec_from_file(path: &PathBuf) -> PyResult<RobotSpec> {
    let shown = path.display().to_string();
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    if extension != "toml" && extension != "json" {
        let got = if extension.is_empty() {
            "no extension".to_string()
        } else {
            format!(".{extension}")
        };
        return Err(input_error(
            &shown,
            format!("a robot file must be a .toml or .json file, got {got}"),
        ));
    }
    let text = std::fs::read_to_string(path).map_err(|e| input_error(&shown, e))?;
    let is_json = extension == "json";
    if is_json {
        serde_json::from_str(&text).map_err(|e| input_error(&shown, e))
    } else {
        toml::from_str(&text).map_err(|e| input_error(&shown, e.to_string().trim().replace('\n', " ")))
    }
}

#[pymethods]
impl PyRobot {
    /// Robot(spec=None, **fields)
    ///
    /// A robot from a dict `spec` and/or keyword fields (keywords win); every field
    /// not given takes the paper's value (the camera robot of Table 1). Fields, SI
    /// units: `pulleys` (4x3, m), `cable_density` (kg/m), `end_effector_mass` (kg),
    /// `tension_min`, `tension_max` (N), `sag_ratio_max` (1), `gravity` (m/s^2),
    /// `speed_max` (m/s), `weights` (dict p1, p2, q1, q2), `midline_top` (m, or None
    /// to compute z_M), `cable_stiffness` (EA, N, or None for inextensible cables),
    /// `omega_min` (the least Omega_d accepted, in [0, 1)). Raises `InputError` naming
    /// the field.
    #[new]
    #[pyo3(signature = (spec=None, **fields))]
    fn new(py: Python<'_>, spec: Option<&Bound<'_, PyDict>>, fields: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let all = PyDict::new(py);
        if let Some(spec) = spec {
            all.update(spec.as_mapping())?;
        }
        if let Some(fields) = fields {
            all.update(fields.as_mapping())?;
        }
        let robot = Robot::new(spec_from(py, &all)?).map_err(from_core)?;
        Ok(PyRobot { robot })
    }

    /// Robot.from_file(path): a robot from a .toml or .json file (by extension; any
    /// other is refused), the format of the CLI's `--config`.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let robot = Robot::new(spec_from_file(&path)?).map_err(from_core)?;
        Ok(PyRobot { robot })
    }

    /// The fields as a dict (the keywords of `Robot(...)`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        spec_dict(py, self.robot.spec())
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PyRobot>().is_ok_and(|o| o.get().robot == self.robot)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!("cablestab.Robot({})", self.to_dict(py)?.repr()?))
    }

    /// Pickling (for multiprocessing and Dask): rebuilt from its dict.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let args = PyTuple::new(py, [slf.get().to_dict(py)?])?;
        PyTuple::new(py, [slf.get_type().into_any(), args.into_any()])
    }
}

/// The robot argument of a function: a `Robot`, a dict of fields, or None (the paper's).
pub fn robot_arg(value: Option<&Bound<'_, PyAny>>) -> PyResult<Robot> {
    let Some(value) = value.filter(|v| !v.is_none()) else {
        return Ok(Robot::default());
    };
    if let Ok(robot) = value.cast::<PyRobot>() {
        return Ok(robot.get().robot.clone());
    }
    if let Ok(dict) = value.cast::<PyDict>() {
        return Robot::new(spec_from(value.py(), dict)?).map_err(from_core);
    }
    Err(input_error(
        "robot",
        "expected a cablestab.Robot, a dict of its fields or None",
    ))
}
