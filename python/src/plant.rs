//! `simulate`: the core's plant ([`cablestab::plant`], the dynamics of the plant FMU)
//! driven by a table of winch lengths, one Co-Simulation step per pair of samples.

use cablestab::plant::{Plant, PlantError, PlantInput, PlantSpec, PlantState};
use cablestab::CableModel;
use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::{from_core, input_error, model};
use crate::robot::robot_arg;

/// A plant error at sample `k` as an `InputError` naming that row of the table.
fn at_row(k: usize, error: PlantError) -> PyErr {
    match error {
        PlantError::Input(e) => from_core(e),
        other => input_error(&format!("lengths[{k}]"), other),
    }
}

/// The start state: at rest on the first lengths (forward statics from `guess`, as
/// the plant FMU's `start_at_rest` from x0, y0, z0), or `position` with `velocity`
/// (zero when not given).
fn start_state(
    plant: &mut Plant,
    first: &PlantInput,
    position: Option<[f64; 3]>,
    velocity: Option<[f64; 3]>,
    guess: Option<[f64; 3]>,
) -> PyResult<PlantState> {
    match position {
        None if velocity.is_some() => Err(input_error("velocity", "give the start position with it")),
        None => plant.rest_state(first, guess).map_err(|e| match e {
            PlantError::Input(e) if e.field() == "plant.guess" => input_error("guess", e),
            e => at_row(0, e),
        }),
        Some(_) if guess.is_some() => Err(input_error(
            "guess",
            "a guess of the rest state is for a start at rest, not with a start position",
        )),
        Some(position) => Ok(PlantState {
            position,
            velocity: velocity.unwrap_or([0.0; 3]),
        }),
    }
}

/// One output row: time, state, the four cables, events of the step, energy.
struct Row {
    state: PlantState,
    tensions: [f64; 4],
    pulley_tensions: [f64; 4],
    slack: [bool; 4],
    events: u32,
    energy: f64,
}

fn row(plant: &mut Plant, state: PlantState, input: &PlantInput, events: u32, k: usize) -> PyResult<Row> {
    let evaluation = plant.evaluate(&state, input).map_err(|e| at_row(k, e))?;
    let energy = plant.energy(&state, input).map_err(|e| at_row(k, e))?;
    Ok(Row {
        state,
        tensions: evaluation.cables.map(|c| c.tension_end_effector),
        pulley_tensions: evaluation.cables.map(|c| c.tension_pulley),
        slack: evaluation.cables.map(|c| c.slack),
        events,
        energy,
    })
}

/// simulate(robot, times, lengths, model="catenary", damping=1.0,
///          axial_damping_ratio=0.0, tolerance=1e-9, position=None, velocity=None,
///          guess=None)
///     -> dict of arrays
///
/// The plant (docs/SPEC.md section 13) from `position`/`velocity` (default: at rest on
/// the first lengths, forward statics from `guess`), one step from each time of `times` (N,) to the next, the winch
/// lengths `lengths` (N, 4) of the step's start held over it, as an FMU importer feeds
/// the plant FMU. Rows: `x, y, z` (m), `vx, vy, vz` (m/s), `T1..T4`, `TB1..TB4` (N),
/// `slack1..slack4`, `events` (slack/taut events inside the step ending there) and
/// `energy` (J).
#[pyfunction]
#[pyo3(signature = (robot, times, lengths, model="catenary", damping=1.0, axial_damping_ratio=0.0,
                    tolerance=1e-9, position=None, velocity=None, guess=None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    py: Python<'py>,
    robot: Option<&Bound<'py, PyAny>>,
    times: PyReadonlyArray1<'py, f64>,
    lengths: PyReadonlyArray2<'py, f64>,
    model: &str,
    damping: f64,
    axial_damping_ratio: f64,
    tolerance: f64,
    position: Option<[f64; 3]>,
    velocity: Option<[f64; 3]>,
    guess: Option<[f64; 3]>,
) -> PyResult<Bound<'py, PyDict>> {
    let robot = robot_arg(robot)?;
    let model: CableModel = self::model(model)?;
    let times = times.as_array().to_vec();
    let lengths = lengths.as_array();
    if lengths.ncols() != 4 || lengths.nrows() != times.len() || times.len() < 2 {
        return Err(input_error(
            "lengths",
            format!(
                "expected ({}, 4) lengths, one row per time (at least 2), got {:?}",
                times.len(),
                lengths.shape()
            ),
        ));
    }
    let inputs: Vec<PlantInput> = lengths
        .rows()
        .into_iter()
        .map(|r| PlantInput {
            unstrained_lengths: [r[0], r[1], r[2], r[3]],
            external_force: [0.0; 3],
        })
        .collect();
    let spec = PlantSpec {
        robot,
        model,
        damping,
        axial_damping_ratio,
    };
    let rows = py.detach(|| -> PyResult<Vec<Row>> {
        let mut plant = Plant::new(spec).map_err(from_core)?;
        let mut state = start_state(&mut plant, &inputs[0], position, velocity, guess)?;
        let mut rows = vec![row(&mut plant, state, &inputs[0], 0, 0)?];
        for k in 1..inputs.len() {
            let dt = times[k] - times[k - 1];
            if !dt.is_finite() || dt <= 0.0 {
                return Err(input_error(&format!("times[{k}]"), "the times must increase strictly"));
            }
            let step = plant
                .step(&state, &inputs[k - 1], dt, tolerance)
                .map_err(|e| at_row(k - 1, e))?;
            state = step.state;
            rows.push(row(&mut plant, state, &inputs[k], step.events, k)?);
        }
        Ok(rows)
    })?;
    let dict = PyDict::new(py);
    let real = |f: &dyn Fn(&Row) -> f64| PyArray1::from_vec(py, rows.iter().map(f).collect());
    dict.set_item("time", PyArray1::from_vec(py, times.clone()))?;
    for (j, name) in ["x", "y", "z"].iter().enumerate() {
        dict.set_item(*name, real(&|r| r.state.position[j]))?;
    }
    for (j, name) in ["vx", "vy", "vz"].iter().enumerate() {
        dict.set_item(*name, real(&|r| r.state.velocity[j]))?;
    }
    for i in 0..4 {
        dict.set_item(format!("T{}", i + 1), real(&|r| r.tensions[i]))?;
    }
    for i in 0..4 {
        dict.set_item(format!("TB{}", i + 1), real(&|r| r.pulley_tensions[i]))?;
    }
    for i in 0..4 {
        let slack: Vec<bool> = rows.iter().map(|r| r.slack[i]).collect();
        dict.set_item(format!("slack{}", i + 1), PyArray1::from_vec(py, slack))?;
    }
    let events: Vec<i64> = rows.iter().map(|r| i64::from(r.events)).collect();
    dict.set_item("events", PyArray1::from_vec(py, events))?;
    dict.set_item("energy", real(&|r| r.energy))?;
    Ok(dict)
}
