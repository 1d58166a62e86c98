//! `evaluate` (many poses, numpy arrays) and `pose` (one pose): the pose record of
//! the core ([`cablestab::record`]) through [`cablestab::batch`], as `cablestab batch`
//! computes it.

use cablestab::batch::{self, Records};
use cablestab::record::{self, ColumnKind, COLUMNS};
use cablestab::sensitivity::DetailedReport;
use cablestab::{PoseInput, Robot, StabilityContext};
use numpy::{PyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::error::{from_core, input_error, model, to_python};
use crate::robot::robot_arg;

/// The input columns of a pose, in the order of an (N, 12) array; an (N, 9) array
/// has no external force (the names of `cablestab batch`'s input).
pub const POSE_COLUMNS: [&str; 12] = ["x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "fex", "fey", "fez"];

/// Rows of `poses` as core poses; a non-finite value is refused, named by row and column.
fn poses_of(poses: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<PoseInput>> {
    let view = poses.as_array();
    let width = view.ncols();
    if width != 9 && width != 12 {
        return Err(input_error(
            "poses",
            format!(
                "expected an (N, 9) or (N, 12) array of {}, got {width} columns",
                POSE_COLUMNS.join(", ")
            ),
        ));
    }
    let mut out = Vec::with_capacity(view.nrows());
    for (i, row) in view.rows().into_iter().enumerate() {
        let mut v = [0.0; 12];
        for (k, (slot, &value)) in v.iter_mut().zip(row.iter()).enumerate() {
            if !value.is_finite() {
                return Err(input_error(
                    &format!("poses[{i}].{}", POSE_COLUMNS[k]),
                    format!("must be a finite number, got {value}"),
                ));
            }
            *slot = value;
        }
        out.push(PoseInput {
            position: [v[0], v[1], v[2]],
            velocity: [v[3], v[4], v[5]],
            acceleration: [v[6], v[7], v[8]],
            external_force: [v[9], v[10], v[11]],
        });
    }
    Ok(out)
}

/// Runs `work` on a pool of `threads` threads, or on rayon's global pool (all cores).
fn on_threads<T: Send>(threads: Option<usize>, work: impl FnOnce() -> T + Send) -> PyResult<T> {
    match threads {
        None => Ok(work()),
        Some(0) => Err(input_error("threads", "must be at least 1")),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| input_error("threads", e))?;
            Ok(pool.install(work))
        }
    }
}

/// The records as a dict of arrays: float64 for reals, bool for flags, int64 for
/// counts, and `reason` an object array of str ("" where nothing is zeroed or clamped).
fn records_dict<'py>(py: Python<'py>, records: Records) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (column, values) in COLUMNS.iter().zip(records.columns) {
        match column.kind {
            ColumnKind::Real => dict.set_item(column.name, PyArray1::from_vec(py, values))?,
            ColumnKind::Flag => {
                let flags: Vec<bool> = values.iter().map(|&v| v != 0.0).collect();
                dict.set_item(column.name, PyArray1::from_vec(py, flags))?
            }
            ColumnKind::Count => {
                let counts: Vec<i64> = values.iter().map(|&v| v as i64).collect();
                dict.set_item(column.name, PyArray1::from_vec(py, counts))?
            }
        }
    }
    let none = PyString::new(py, "").into_any().unbind();
    let reasons: Vec<Py<PyAny>> = records
        .reasons
        .iter()
        .map(|r| match r {
            None => none.clone_ref(py),
            Some(text) => PyString::new(py, text).into_any().unbind(),
        })
        .collect();
    dict.set_item("reason", PyArray1::from_vec(py, reasons))?;
    Ok(dict)
}

fn context(robot: Robot, model_name: &str) -> PyResult<StabilityContext> {
    StabilityContext::new(robot, model(model_name)?).map_err(from_core)
}

/// evaluate(robot, poses, model="catenary", threads=None) -> dict of arrays
///
/// The pose record of every row of `poses`, an (N, 9) array of x, y, z (m), vx, vy,
/// vz (m/s), ax, ay, az (m/s^2), or (N, 12) with fex, fey, fez (N). Chunks of 1024
/// rows run in parallel, each warm-started along itself, as `cablestab batch` does.
#[pyfunction]
#[pyo3(signature = (robot, poses, model="catenary", threads=None))]
pub fn evaluate<'py>(
    py: Python<'py>,
    robot: Option<&Bound<'py, PyAny>>,
    poses: PyReadonlyArray2<'py, f64>,
    model: &str,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let robot = robot_arg(robot)?;
    let poses = poses_of(&poses)?;
    let model = model.to_string();
    let records = py.detach(|| {
        let context = context(robot, &model)?;
        on_threads(threads, || batch::records(&context, &poses))
    })?;
    records_dict(py, records)
}

/// pose(robot, x, y, z, vx=0, ..., fez=0, model="catenary", detail=False) -> dict
///
/// One pose: its record (the columns of `evaluate`, as Python numbers, and `reason`),
/// or with `detail=True` the whole report (the JSON of `cablestab pose --json`).
#[pyfunction]
#[pyo3(signature = (robot, x, y, z, vx=0.0, vy=0.0, vz=0.0, ax=0.0, ay=0.0, az=0.0,
                    fex=0.0, fey=0.0, fez=0.0, model="catenary", detail=false))]
#[allow(clippy::too_many_arguments)]
pub fn pose<'py>(
    py: Python<'py>,
    robot: Option<&Bound<'py, PyAny>>,
    x: f64,
    y: f64,
    z: f64,
    vx: f64,
    vy: f64,
    vz: f64,
    ax: f64,
    ay: f64,
    az: f64,
    fex: f64,
    fey: f64,
    fez: f64,
    model: &str,
    detail: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let robot = robot_arg(robot)?;
    let pose = PoseInput {
        position: [x, y, z],
        velocity: [vx, vy, vz],
        acceleration: [ax, ay, az],
        external_force: [fex, fey, fez],
    };
    let model = model.to_string();
    let (report, speed_max, context) = py.detach(|| -> PyResult<_> {
        let context = context(robot, &model)?;
        let report = context.evaluate(&pose, None).map_err(from_core)?;
        Ok((report, context.robot().spec().speed_max, context))
    })?;
    if detail {
        let detailed = DetailedReport::new(context.robot(), context.model(), &pose, &report);
        return to_python(py, &detailed);
    }
    let dict = PyDict::new(py);
    for (column, value) in COLUMNS.iter().zip(record::values(Ok(&report))) {
        match column.kind {
            ColumnKind::Real => dict.set_item(column.name, value)?,
            ColumnKind::Flag => dict.set_item(column.name, value != 0.0)?,
            ColumnKind::Count => dict.set_item(column.name, value as i64)?,
        }
    }
    let why = record::reason(Ok(&report), speed_max).map_or_else(String::new, |r| r.to_string());
    dict.set_item("reason", why)?;
    Ok(dict.into_any())
}
