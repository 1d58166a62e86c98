//! `evaluate` (many poses, numpy arrays) and `pose` (one pose): the pose record of
//! the core ([`cablestab::record`]) in the chunks of [`cablestab::batch`], as
//! `cablestab batch` computes it.

use cablestab::batch::CHUNK;
use cablestab::record::{self, ColumnKind, COLUMNS};
use cablestab::sensitivity::DetailedReport;
use cablestab::{pose_columns, PoseEvaluator, Robot};
use numpy::ndarray::ArrayView2;
use numpy::{PyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyMemoryError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::{from_core, input_error, model, to_python, whole};
use crate::records::{self, Lean, Values};
use crate::robot::robot_arg;

/// The input columns of a pose, in the order of an (N, 12) array; an (N, 9) array
/// has no external force: the core's pose columns
/// ([`cablestab::pose_columns::POSE_COLUMNS`]), the names of `cablestab batch`'s input.
pub const POSE_COLUMNS: [&str; 12] = cablestab::pose_columns::NAMES;

/// Refuses a non-finite value of `view`, named by its row in the whole table
/// (`first_row` + its row here) and its column.
fn check_finite(view: &ArrayView2<'_, f64>, first_row: usize) -> PyResult<()> {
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
    for (i, row) in view.rows().into_iter().enumerate() {
        if let Some(k) = row.iter().position(|v| !v.is_finite()) {
            return Err(input_error(
                &format!("poses[{}].{}", first_row + i, POSE_COLUMNS[k]),
                format!("must be a finite number, got {}", row[k]),
            ));
        }
    }
    Ok(())
}

/// The columns asked for as indices into `COLUMNS`, and whether `reason` is among
/// them (all of them, in the record's order, when `None`).
fn selection(names: Option<Vec<String>>) -> PyResult<(Vec<usize>, bool)> {
    let Some(names) = names else {
        return Ok(((0..COLUMNS.len()).collect(), true));
    };
    if names.is_empty() {
        return Err(input_error("columns", "asks for no column"));
    }
    let mut columns = Vec::with_capacity(names.len());
    let mut reason = false;
    for name in &names {
        if name == "reason" {
            if reason {
                return Err(input_error("columns", "\"reason\" is asked for twice"));
            }
            reason = true;
            continue;
        }
        match record::index_of(name) {
            Some(i) if !columns.contains(&i) => columns.push(i),
            Some(_) => return Err(input_error("columns", format!("{name:?} is asked for twice"))),
            None => {
                let known: Vec<&str> = COLUMNS.iter().map(|c| c.name).collect();
                return Err(input_error(
                    "columns",
                    format!(
                        "unknown column {name:?} (expected reason or one of {})",
                        known.join(", ")
                    ),
                ));
            }
        }
    }
    Ok((columns, reason))
}

/// Threads for `chunks` chunks when `threads` are asked for: never more than the
/// machine's cores or the chunks (the result does not depend on the number).
pub(crate) fn pool_size(threads: usize, chunks: usize) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    threads.min(cores).min(chunks.max(1))
}

/// Runs `work` on a pool of `threads` threads, or on rayon's global pool (all cores).
pub(crate) fn on_threads<T: Send>(threads: Option<usize>, work: impl FnOnce() -> T + Send) -> PyResult<T> {
    match threads {
        None => Ok(work()),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| input_error("threads", e))?;
            Ok(pool.install(work))
        }
    }
}

/// The lean result as a dict of arrays (float64 reals, bool flags, int64 counts, int32
/// reason codes), and the table of distinct reasons the codes index.
fn lean_dict<'py>(py: Python<'py>, lean: Lean) -> PyResult<(Bound<'py, PyDict>, Vec<String>)> {
    let dict = PyDict::new(py);
    for (c, values) in lean.columns {
        let name = COLUMNS[c].name;
        match values {
            Values::Real(v) => dict.set_item(name, PyArray1::from_vec(py, v))?,
            Values::Flag(v) => dict.set_item(name, PyArray1::from_vec(py, v))?,
            Values::Count(v) => dict.set_item(name, PyArray1::from_vec(py, v))?,
        }
    }
    if let Some(codes) = lean.codes {
        dict.set_item("reason", PyArray1::from_vec(py, codes))?;
    }
    Ok((dict, lean.reasons))
}

fn context(robot: Robot, model_name: &str) -> PyResult<PoseEvaluator> {
    PoseEvaluator::new(robot, model(model_name)?).map_err(from_core)
}

/// evaluate(robot, poses, model="catenary", threads=None, columns=None, first_row=None)
///     -> (dict of arrays, reasons)
///
/// The pose record of every row of `poses`, an (N, 9) float64 array of x, y, z (m),
/// vx, vy, vz (m/s), ax, ay, az (m/s^2), or (N, 12) with fex, fey, fez (N): only the
/// `columns` named (all by default, `"reason"` among them). Chunks of `CHUNK` rows,
/// their boundaries on multiples of `CHUNK` counted from `first_row` (the number of
/// the first row in a larger table), run in parallel, each warm-started along itself,
/// as `cablestab batch` does. `reason` holds int32 codes into `reasons`, the table of
/// distinct texts ("" first: nothing zeroed or clamped). Raises `MemoryError` when the
/// result does not fit.
#[pyfunction]
#[pyo3(signature = (robot, poses, model="catenary", threads=None, columns=None, first_row=None))]
pub fn evaluate<'py>(
    py: Python<'py>,
    robot: Option<&Bound<'py, PyAny>>,
    poses: PyReadonlyArray2<'py, f64>,
    model: &str,
    threads: Option<&Bound<'py, PyAny>>,
    columns: Option<Vec<String>>,
    first_row: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyDict>, Vec<String>)> {
    let robot = robot_arg(robot)?;
    let threads = match threads.filter(|t| !t.is_none()) {
        Some(t) => Some(whole("threads", t, 1)?),
        None => None,
    };
    let first_row = match first_row.filter(|f| !f.is_none()) {
        Some(f) => whole("first_row", f, 0)?,
        None => 0,
    };
    let (columns, reasons) = selection(columns)?;
    let view = poses.as_array();
    check_finite(&view, first_row)?;
    if view.nrows() == 0 {
        return Err(input_error("poses", "has no rows"));
    }
    let model = model.to_string();
    let chunks = view.nrows().div_ceil(CHUNK) + 1;
    let lean = py.detach(|| {
        let context = context(robot, &model)?;
        let work = || records::evaluate(&context, &view, first_row, &columns, reasons);
        on_threads(threads.map(|n| pool_size(n, chunks)), work)
    })?;
    let lean = lean.map_err(|_| {
        let rows = poses.as_array().nrows();
        PyMemoryError::new_err(format!(
            "evaluate: the result of {rows} poses ({} MB) could not be allocated; ask for \
             fewer columns or evaluate the poses in batches (cablestab.evaluate_batches)",
            records::result_bytes(rows, &columns, reasons).div_ceil(1 << 20)
        ))
    })?;
    lean_dict(py, lean)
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
    let pose = pose_columns::pose_of(&[x, y, z, vx, vy, vz, ax, ay, az, fex, fey, fez]);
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
