//! Directional and adjoint derivatives of the outputs with respect to the inputs
//! (`fmi2GetDirectionalDerivative`, `fmi3GetDirectionalDerivative`,
//! `fmi3GetAdjointDerivative`).
//!
//! What is exact and what is not (docs/fmu.md, "Derivatives"):
//!
//! - `T1..T4`, `TB1..TB4`, `H1..H4`: exact, from the core's tension sensitivity (the
//!   implicit-function theorem on the optimality system, one 4x4 solve;
//!   [`cablestab::sensitivity`]). Their derivative in the velocity is 0 (a point mass).
//!   At an active bound it is the derivative of the active branch (one-sided where the
//!   bound would become inactive).
//! - `pose_x, pose_y, pose_z`: exact (the identity on `x, y, z`).
//! - `feasible`, `weakest_cable`, `residual`, the other flags and the speed limit's
//!   binding code and cable: 0 (piecewise constant, or rounding).
//!
//! Which is which for the record's outputs is an attribute of each column
//! (`record::COLUMNS`, `Column::derivative`), not read off the outputs' names.
//! - every other output (`L`, `sag`, `sag_ratio`, `omega_s`, `f_v`, `omega_d`, `margin`,
//!   the four factors, `speed_limit`): central differences of the unit's own evaluation, step
//!   `1e-6 max(1, |u|)` per input `u` (about 8 significant digits).
//!
//! With the built-in spiral (`trajectory_source = 1`) and at an infeasible pose no
//! output depends on the inputs locally: every derivative is 0.

use cablestab::record::{Derivative, COLUMNS};
use cablestab::sensitivity::{tension_sensitivity, Jacobian, TensionSensitivity};
use cablestab::trajectory::TrajectoryWarmStart;
use cablestab::{solve_tensions, SolveOptions};

use crate::model::{compute, PoseSource, Setup};
use crate::variables::{by_name, by_vr, vr, Causality, COUNT, FIRST_OUTPUT};

/// Relative step of the central differences.
const STEP: f64 = 1e-6;

/// Where an output's derivative comes from.
enum Source {
    /// A row of the core's Jacobian: which one, and the cable.
    Exact(fn(&TensionSensitivity) -> &Jacobian, usize),
    /// `pose_x..pose_z`: the identity on input `x + axis`.
    Position(u32),
    /// Piecewise constant or rounding: 0.
    Zero,
    /// Central differences of the evaluation.
    Differences,
}

/// Where the derivative of `output` comes from: the record column's
/// [`record::Derivative`] for the record's outputs; the identity for `pose_x..pose_z`;
/// for the speed limit's outputs, differences of v* and 0 for its binding code and
/// cable (piecewise constant).
fn source(output: u32) -> Source {
    let record = (output >= FIRST_OUTPUT)
        .then(|| COLUMNS.get((output - FIRST_OUTPUT) as usize))
        .flatten();
    if let Some(column) = record {
        return match column.derivative {
            Derivative::Exact { rows, cable } => Source::Exact(rows, cable),
            Derivative::Zero => Source::Zero,
            Derivative::Differences => Source::Differences,
        };
    }
    if (vr::POSE_X..=vr::POSE_Z).contains(&output) {
        Source::Position(output - vr::POSE_X)
    } else if output == vr::SPEED_LIMIT {
        Source::Differences
    } else {
        Source::Zero
    }
}

/// The value reference of output `name`.
fn output(name: &str) -> usize {
    by_name(name).map_or(0, |v| v.vr as usize)
}

/// The column of the core's Jacobian for input `input`, `None` for the velocity.
fn parameter(input: u32) -> Option<usize> {
    match input {
        vr::X..=vr::Z => Some((input - vr::X) as usize),
        vr::AX..=vr::AZ => Some(3 + (input - vr::AX) as usize),
        vr::FX..=vr::FZ => Some(6 + (input - vr::FX) as usize),
        _ => None,
    }
}

/// Checks that `unknowns` are outputs and `knowns` inputs; the message otherwise.
pub fn check(function: &str, unknowns: &[u32], knowns: &[u32]) -> Result<(), String> {
    for &r in unknowns {
        if !by_vr(r).is_some_and(|v| v.causality == Causality::Output) {
            return Err(format!("{function}: unknown vr {r} is not an output"));
        }
    }
    for &r in knowns {
        if !by_vr(r).is_some_and(|v| v.causality == Causality::Input) {
            return Err(format!("{function}: known vr {r} is not an input"));
        }
    }
    Ok(())
}

/// The evaluated instance data the derivatives start from.
pub struct Point<'a> {
    /// The solved robot and options.
    pub setup: &'a Setup,
    /// Every value, outputs evaluated.
    pub values: &'a [f64; COUNT],
    /// Time, s.
    pub time: f64,
    /// The warm starts of the evaluation (for the differences).
    pub warm: TrajectoryWarmStart,
}

/// `J[u][k] = d unknowns[u] / d knowns[k]` at `point`, row-major.
pub fn jacobian(point: &Point, unknowns: &[u32], knowns: &[u32]) -> Result<Vec<f64>, String> {
    let mut j = vec![0.0; unknowns.len() * knowns.len()];
    let from_inputs = matches!(point.setup.source, PoseSource::Inputs);
    if !from_inputs || point.values[vr::FEASIBLE as usize] == 0.0 {
        return Ok(j);
    }
    let needs_exact = unknowns.iter().any(|&u| matches!(source(u), Source::Exact(..)));
    let sensitivity = if needs_exact {
        let context = &point.setup.context;
        let pose = point.setup.pose(point.values, point.time);
        let h = ["H1", "H2", "H3", "H4"].map(|name| point.values[output(name)]);
        let options = SolveOptions { lambda_interval: false };
        let distribution = solve_tensions(context.robot(), context.model(), &pose, Some(&h), options)
            .map_err(|e| format!("the pose no longer solves: {e}"))?;
        Some(tension_sensitivity(context.robot(), context.model(), &pose, &distribution).map_err(|e| e.to_string())?)
    } else {
        None
    };
    let needs_differences = unknowns.iter().any(|&u| matches!(source(u), Source::Differences));
    for (k, &known) in knowns.iter().enumerate() {
        let differences = if needs_differences {
            Some(central_difference(point, known)?)
        } else {
            None
        };
        for (u, &unknown) in unknowns.iter().enumerate() {
            j[u * knowns.len() + k] = match source(unknown) {
                Source::Exact(rows, cable) => match (parameter(known), &sensitivity) {
                    (Some(p), Some(s)) => rows(s)[cable][p],
                    _ => 0.0,
                },
                Source::Position(axis) => (known == vr::X + axis) as u8 as f64,
                Source::Zero => 0.0,
                Source::Differences => differences.as_ref().map_or(0.0, |d| d[unknown as usize]),
            };
        }
    }
    Ok(j)
}

/// `(outputs(u + d) - outputs(u - d)) / 2d` for input `known`, every value reference.
fn central_difference(point: &Point, known: u32) -> Result<Vec<f64>, String> {
    let value = point.values[known as usize];
    let step = STEP * value.abs().max(1.0);
    let at = |offset: f64| -> Result<[f64; COUNT], String> {
        let mut values = *point.values;
        values[known as usize] = value + offset;
        let mut warm = point.warm;
        compute(point.setup, &mut values, point.time, &mut warm)
            .map_err(|e| format!("cannot evaluate the pose moved by {offset:e} in vr {known}: {e}"))?;
        Ok(values)
    };
    let (plus, minus) = (at(step)?, at(-step)?);
    Ok((0..COUNT).map(|r| (plus[r] - minus[r]) / (2.0 * step)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::start_values;

    fn point_in_inputs_mode() -> (Setup, [f64; COUNT], TrajectoryWarmStart) {
        let mut values = start_values();
        values[vr::TRAJECTORY_SOURCE as usize] = 0.0;
        values[vr::FX as usize] = 4.0;
        let setup = Setup::new(&values).unwrap();
        let mut warm = TrajectoryWarmStart::default();
        compute(&setup, &mut values, 0.0, &mut warm).unwrap();
        (setup, values, warm)
    }

    #[test]
    fn exact_rows_agree_with_differences_and_zeros_where_promised() {
        let (setup, values, warm) = point_in_inputs_mode();
        let point = Point {
            setup: &setup,
            values: &values,
            time: 0.0,
            warm,
        };
        let unknowns = ["T1", "T3", "TB2", "H4", "pose_y", "feasible"].map(|n| output(n) as u32);
        let knowns = [vr::X, vr::Z, vr::VY, vr::AZ, vr::FX];
        let j = jacobian(&point, &unknowns, &knowns).unwrap();
        for (k, &known) in knowns.iter().enumerate() {
            let d = central_difference(&point, known).unwrap();
            for (u, &unknown) in unknowns.iter().enumerate() {
                let exact = j[u * knowns.len() + k];
                let scale = exact.abs().max(1e-3);
                assert!(
                    (exact - d[unknown as usize]).abs() <= 1e-6 * scale.max(1.0),
                    "d vr {unknown} / d vr {known}: exact {exact}, differences {}",
                    d[unknown as usize]
                );
            }
        }
        assert_eq!(j[4 * knowns.len()], 0.0); // pose_y by x
        assert_eq!(j[4 * knowns.len() + 1], 0.0); // pose_y by z
        assert_eq!(j[2], 0.0); // T1 by vy: exactly 0
    }

    #[test]
    fn every_output_has_the_source_of_its_record_column() {
        use cablestab::record::ColumnKind;
        for (i, column) in COLUMNS.iter().enumerate() {
            let source = source(FIRST_OUTPUT + i as u32);
            match column.kind {
                ColumnKind::Flag | ColumnKind::Count => assert!(matches!(source, Source::Zero), "{}", column.name),
                ColumnKind::Real => {}
            }
        }
        assert!(matches!(source(output("TB3") as u32), Source::Exact(_, 2)));
        assert!(matches!(source(output("T1") as u32), Source::Exact(_, 0)));
        assert!(matches!(source(output("sag_ratio2") as u32), Source::Differences));
        assert!(matches!(source(output("residual") as u32), Source::Zero));
        assert!(matches!(source(vr::POSE_Y), Source::Position(1)));
        assert!(matches!(source(vr::SPEED_LIMIT), Source::Differences));
        assert!(matches!(source(vr::SPEED_LIMIT + 1), Source::Zero));
    }

    #[test]
    fn only_outputs_by_inputs() {
        assert!(check("f", &[vr::T1], &[vr::X]).is_ok());
        assert!(check("f", &[vr::X], &[vr::X]).unwrap_err().contains("not an output"));
        assert!(check("f", &[vr::T1], &[vr::MASS]).unwrap_err().contains("not an input"));
    }
}
