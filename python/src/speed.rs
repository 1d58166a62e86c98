//! `speed_limit`: the speed limit v* at many poses (docs/SPEC.md section 14.2), each
//! as `cablestab batch --speed-limit` computes it ([`SpeedLimit::at`], no warm start,
//! so the rows are independent and run in parallel).

use cablestab::speed_limit::{Motion, SpeedLimit};
use cablestab::{PoseEvaluator, PoseInput};
use numpy::ndarray::ArrayView2;
use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use std::collections::HashMap;

use crate::error::{from_core, input_error, model, whole};
use crate::evaluate::{on_threads, pool_size};
use crate::records::pose_at;
use crate::robot::robot_arg;

/// One row's answer: v*, the binding's code and cable (the three columns of
/// [`cablestab::speed_limit::COLUMNS`]) and its text.
struct Row {
    values: [f64; 3],
    text: String,
}

/// A non-finite value of an (N, width) array, named `name[row]` (`.column` if given).
fn check_finite(name: &str, view: &ArrayView2<'_, f64>, columns: &[&str]) -> PyResult<()> {
    for (i, row) in view.rows().into_iter().enumerate() {
        if let Some(k) = row.iter().position(|v| !v.is_finite()) {
            let field = match columns.get(k) {
                Some(c) => format!("{name}[{i}].{c}"),
                None => format!("{name}[{i}]"),
            };
            return Err(input_error(&field, format!("must be a finite number, got {}", row[k])));
        }
    }
    Ok(())
}

/// The motions asked for: each pose's own ([`Motion::of_pose`]) without `directions`.
struct Motions<'a> {
    directions: Option<ArrayView2<'a, f64>>,
    accelerations: Option<numpy::ndarray::ArrayView1<'a, f64>>,
    curvatures: Option<ArrayView2<'a, f64>>,
}

impl Motions<'_> {
    /// The motion of row `i` of `pose`, or the core's reason it has none.
    fn of(&self, i: usize, pose: &PoseInput) -> Result<Motion, String> {
        let Some(directions) = &self.directions else {
            return Motion::of_pose(pose).map_err(|e| e.to_string());
        };
        let triple = |v: &ArrayView2<'_, f64>| [v[[i, 0]], v[[i, 1]], v[[i, 2]]];
        Ok(Motion {
            direction: triple(directions),
            acceleration: self.accelerations.as_ref().map_or(0.0, |a| a[i]),
            curvature: self.curvatures.as_ref().map_or([0.0; 3], triple),
            external_force: pose.external_force,
        })
    }
}

/// v* at row `i`; a pose without a motion, or where the core cannot find v*, is the
/// row `cablestab batch --speed-limit` writes: zeros and why.
fn row(context: &PoseEvaluator, view: &ArrayView2<'_, f64>, motions: &Motions<'_>, i: usize) -> Row {
    let pose = pose_at(view, i);
    let limit = motions
        .of(i, &pose)
        .and_then(|m| SpeedLimit::at(context, pose.position, &m).map_err(|e| e.to_string()));
    match limit {
        Ok(limit) => Row {
            values: limit.values(),
            text: if limit.admissible_at_rest {
                limit.binding.to_string()
            } else {
                format!("not admissible at rest: {}", limit.binding)
            },
        },
        Err(why) => Row {
            values: [0.0; 3],
            text: format!("not computed: {why}"),
        },
    }
}

/// Checks the shapes and values of the motion arrays against `rows` poses.
fn check_motions(rows: usize, motions: &Motions<'_>) -> PyResult<()> {
    let shape = |name: &str, got: &[usize], wanted: &[usize]| {
        if got == wanted {
            Ok(())
        } else {
            Err(input_error(
                name,
                format!("expected shape {wanted:?}, one per pose, got {got:?}"),
            ))
        }
    };
    if motions.directions.is_none() && (motions.accelerations.is_some() || motions.curvatures.is_some()) {
        return Err(input_error(
            "directions",
            "give the directions with accelerations or curvatures (without, each pose's own motion is used)",
        ));
    }
    if let Some(d) = &motions.directions {
        shape("directions", d.shape(), &[rows, 3])?;
        check_finite("directions", d, &[])?;
        if let Some(i) = d.rows().into_iter().position(|r| r.iter().all(|&v| v == 0.0)) {
            return Err(input_error(
                &format!("directions[{i}]"),
                "must not be zero (a direction of motion)",
            ));
        }
    }
    if let Some(a) = &motions.accelerations {
        shape("accelerations", a.shape(), &[rows])?;
        if let Some(i) = a.iter().position(|v| !v.is_finite()) {
            return Err(input_error(
                &format!("accelerations[{i}]"),
                format!("must be a finite number, got {}", a[i]),
            ));
        }
    }
    if let Some(c) = &motions.curvatures {
        shape("curvatures", c.shape(), &[rows, 3])?;
        check_finite("curvatures", c, &[])?;
    }
    Ok(())
}

/// speed_limit(robot, poses, directions=None, accelerations=None, curvatures=None,
///             model="catenary", threads=None) -> (dict of arrays, texts)
///
/// v* (m/s) at every row of `poses` ((N, 9) or (N, 12), as `evaluate`'s) along
/// `directions` (N, 3) with the tangential `accelerations` (N,) (m/s^2, default 0)
/// and the path's `curvatures` (N, 3) (1/m, default 0), the external force from the
/// poses; without `directions`, each pose's own motion (the direction of its velocity,
/// the parts of its acceleration along and across it), as `cablestab batch
/// --speed-limit`. Returns `speed_limit`, `speed_limit_binding` (1 v_max, 2 margin,
/// 3 T_min, 4 T_max, 5 sag limit, 6 equilibrium, 7 midline point Q, 0 not computed),
/// `speed_limit_cable` (1..4, 0 none) and `binding`, int32 codes into the texts.
#[pyfunction]
#[pyo3(signature = (robot, poses, directions=None, accelerations=None, curvatures=None,
                    model="catenary", threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn speed_limit<'py>(
    py: Python<'py>,
    robot: Option<&Bound<'py, PyAny>>,
    poses: PyReadonlyArray2<'py, f64>,
    directions: Option<PyReadonlyArray2<'py, f64>>,
    accelerations: Option<PyReadonlyArray1<'py, f64>>,
    curvatures: Option<PyReadonlyArray2<'py, f64>>,
    model: &str,
    threads: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyDict>, Vec<String>)> {
    let robot = robot_arg(robot)?;
    let model = self::model(model)?;
    let threads = match threads.filter(|t| !t.is_none()) {
        Some(t) => Some(whole("threads", t, 1)?),
        None => None,
    };
    let view = poses.as_array();
    let columns = ["x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "fex", "fey", "fez"];
    if view.ncols() != 9 && view.ncols() != 12 {
        return Err(input_error(
            "poses",
            format!("expected an (N, 9) or (N, 12) array, got {} columns", view.ncols()),
        ));
    }
    if view.nrows() == 0 {
        return Err(input_error("poses", "has no rows"));
    }
    check_finite("poses", &view, &columns)?;
    let motions = Motions {
        directions: directions.as_ref().map(|d| d.as_array()),
        accelerations: accelerations.as_ref().map(|a| a.as_array()),
        curvatures: curvatures.as_ref().map(|c| c.as_array()),
    };
    check_motions(view.nrows(), &motions)?;
    let rows = view.nrows();
    let rows = py.detach(|| -> PyResult<Vec<Row>> {
        let context = PoseEvaluator::new(robot, model).map_err(from_core)?;
        let work = || {
            (0..rows)
                .into_par_iter()
                .map(|i| row(&context, &view, &motions, i))
                .collect()
        };
        on_threads(threads.map(|n| pool_size(n, rows)), work)
    })?;
    let mut table: Vec<String> = Vec::new();
    let mut seen: HashMap<&str, i32> = HashMap::new();
    let codes: Vec<i32> = rows
        .iter()
        .map(|r| {
            *seen.entry(r.text.as_str()).or_insert_with(|| {
                table.push(r.text.clone());
                (table.len() - 1) as i32
            })
        })
        .collect();
    let dict = PyDict::new(py);
    dict.set_item(
        "speed_limit",
        PyArray1::from_vec(py, rows.iter().map(|r| r.values[0]).collect()),
    )?;
    for (k, name) in [(1, "speed_limit_binding"), (2, "speed_limit_cable")] {
        let counts: Vec<i64> = rows.iter().map(|r| r.values[k] as i64).collect();
        dict.set_item(name, PyArray1::from_vec(py, counts))?;
    }
    dict.set_item("binding", PyArray1::from_vec(py, codes))?;
    Ok((dict, table))
}
