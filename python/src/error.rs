//! `cablestab.InputError`: the core's typed errors as one Python exception that names
//! the field at fault.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

pyo3::create_exception!(
    cablestab,
    InputError,
    PyValueError,
    "A value the core cannot work with. `.field` names it (for example `robot.tension_min` or `poses[3].vx`)."
);

/// An `InputError` with message `"{field}: {message}"` and attribute `field`.
pub fn input_error(field: &str, message: impl std::fmt::Display) -> PyErr {
    let text = format!("{field}: {message}");
    Python::attach(|py| {
        let error = InputError::new_err(text);
        match error.value(py).setattr("field", field) {
            Ok(()) => error,
            Err(failed) => failed,
        }
    })
}

/// The core's error as an `InputError` (its message already starts with the field).
pub fn from_core(error: cablestab::InputError) -> PyErr {
    let field = error.field().to_string();
    let text = error.to_string();
    let message = text.strip_prefix(&format!("{field}: ")).unwrap_or(&text);
    input_error(&field, message)
}

/// A grey relational analysis error, named by the sequence or option at fault.
pub fn from_gra(error: cablestab::gra::GraError) -> PyErr {
    use cablestab::gra::GraError;
    let field = match &error {
        GraError::Empty { what } => what.clone(),
        GraError::LengthMismatch { sequence, .. }
        | GraError::NotFinite { sequence, .. }
        | GraError::Constant { sequence }
        | GraError::ZeroDivisor { sequence }
        | GraError::Unrepresentable { sequence } => sequence.clone(),
        GraError::Zeta(_) => "zeta".into(),
        GraError::Weights(_) => "weights".into(),
    };
    // The messages start with the culprit ("comparison 2 is constant: ..."): said once.
    let text = error.to_string();
    let message = text
        .strip_prefix(&format!("{field}: "))
        .or_else(|| text.strip_prefix(&format!("{field} ")))
        .unwrap_or(&text)
        .to_string();
    input_error(&field, message)
}

/// The cable model named `text` (`"catenary"` or `"straight"`).
pub fn model(text: &str) -> PyResult<cablestab::CableModel> {
    text.parse().map_err(from_core)
}

/// A serialisable result as plain Python data, exactly as `--json` writes it: lists
/// for arrays and tuples, `None` where JSON has null.
pub fn to_python<'py, T: serde::Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    let json = serde_json::to_value(value).map_err(|e| input_error("result", e))?;
    pythonize::pythonize(py, &json).map_err(|e| input_error("result", e))
}

/// A whole number of at least `min` (a count, a size), refusing bools, floats and
/// anything else with an `InputError` naming `field`.
pub fn whole(field: &str, value: &Bound<'_, PyAny>, min: i64) -> PyResult<usize> {
    use pyo3::types::{PyBool, PyInt};
    let is_int = value.is_instance_of::<PyInt>() || value.hasattr("__index__")?;
    if value.is_instance_of::<PyBool>() || value.get_type().name()?.to_string().starts_with("bool") || !is_int {
        return Err(input_error(
            field,
            format!("must be a whole number, got {}", value.repr()?),
        ));
    }
    let Ok(n) = value.extract::<i64>() else {
        return Err(input_error(field, format!("is too large, got {}", value.repr()?)));
    };
    if n < min {
        return Err(input_error(field, format!("must be at least {min}, got {n}")));
    }
    usize::try_from(n).map_err(|_| input_error(field, format!("is too large, got {n}")))
}
