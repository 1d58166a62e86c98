//! `cablestab._core`: the core for Python (PyO3, numpy arrays in and out).
//!
//! This crate only translates: arrays and keyword arguments in, the core's
//! [`cablestab::record::COLUMNS`] and reports out, [`cablestab::InputError`] as the
//! Python exception `cablestab.InputError`. The pure-Python package around it
//! (`cablestab/__init__.py`) adds pandas DataFrames and documentation.

mod error;
mod evaluate;
mod plan;
mod plant;
mod records;
mod robot;
mod speed;
mod tools;

use cablestab::record::{ColumnKind, COLUMNS};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// The pose record's columns as `(name, unit, kind, description)` tuples, kind one of
/// `"flag"`, `"count"`, `"real"` (docs/SPEC.md section 11).
fn columns(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyTuple>>> {
    COLUMNS
        .iter()
        .map(|c| PyTuple::new(py, [c.name, c.unit, kind_name(c.kind), c.description]))
        .collect()
}

/// The name of a column kind in Python.
pub(crate) fn kind_name(kind: ColumnKind) -> &'static str {
    match kind {
        ColumnKind::Flag => "flag",
        ColumnKind::Count => "count",
        ColumnKind::Real => "real",
    }
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("InputError", py.get_type::<error::InputError>())?;
    m.add("COLUMNS", columns(py)?)?;
    m.add("POSE_COLUMNS", evaluate::POSE_COLUMNS.to_vec())?;
    m.add("CHUNK", cablestab::batch::CHUNK)?;
    m.add_class::<robot::PyRobot>()?;
    m.add_function(wrap_pyfunction!(evaluate::evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate::pose, m)?)?;
    m.add_function(wrap_pyfunction!(tools::paper_study, m)?)?;
    m.add_function(wrap_pyfunction!(tools::gra, m)?)?;
    m.add_function(wrap_pyfunction!(tools::cable, m)?)?;
    m.add_function(wrap_pyfunction!(tools::workspace, m)?)?;
    m.add_function(wrap_pyfunction!(plant::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(speed::speed_limit, m)?)?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    Ok(())
}
