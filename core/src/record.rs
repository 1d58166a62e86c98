//! The pose record: one flat row per pose, the same through every door
//! (docs/SPEC.md section 11).
//!
//! [`COLUMNS`] is the one table of what a pose gives: name, unit, description, which
//! inputs it depends on, and how to read it off a [`PoseReport`]. The CLI's batch
//! columns, the FMU's output variables, the C ABI's record and the browser's series
//! and exports are all derived from it, so no door flattens a report by hand and no
//! two doors can disagree on what "feasible" means.
//!
//! The rule of the zeros (docs/SPEC.md section 11): when `feasible` is 0 every cable
//! column, `residual` and `iterations` are 0; when `stable` is 0 `omega_s`, `omega_d`,
//! `margin`, `within_margin` and the four factors are 0. `f_v` is defined by the speed alone and always given.
//! A pose that cannot be evaluated at all (for example directly under a pulley) has
//! every column 0 ([`UNEVALUATED`]) and its error as the reason.

use std::fmt;

use crate::cable::CableState;
use crate::elastic::ElasticError;
use crate::error::InputError;
use crate::evaluation::PoseReport;
use crate::sensitivity::{Jacobian, TensionSensitivity};
use crate::tension::Infeasibility;

pub use crate::pose_columns::Inputs;

/// What kind of number a column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnKind {
    /// 0 or 1.
    Flag,
    /// A non-negative integer (a cable number, an iteration count).
    Count,
    /// A real number.
    Real,
}

/// How a door gets a column's derivative with respect to the pose inputs (the FMU's
/// directional and adjoint derivatives, docs/fmu.md "Derivatives").
#[derive(Clone, Copy)]
pub enum Derivative {
    /// Exact: row `cable` of one Jacobian of the tension sensitivity (the
    /// implicit-function theorem on the optimality system, [`crate::sensitivity`]);
    /// 0 in the velocity (a point mass).
    Exact {
        /// The Jacobian: end-effector tensions, pulley tensions or horizontal forces.
        rows: fn(&TensionSensitivity) -> &Jacobian,
        /// The cable (0-based).
        cable: usize,
    },
    /// 0: the column is piecewise constant (a flag, a count) or rounding (the residual).
    Zero,
    /// Central differences of the evaluation.
    Differences,
}

impl fmt::Debug for Derivative {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Derivative::Exact { cable, .. } => write!(f, "Exact {{ cable: {cable} }}"),
            Derivative::Zero => f.write_str("Zero"),
            Derivative::Differences => f.write_str("Differences"),
        }
    }
}

/// One column of the pose record.
#[derive(Clone, Copy)]
pub struct Column {
    /// Name, the same in every door (`T1`, `omega_d`, ...).
    pub name: &'static str,
    /// SI unit; `"1"` for dimensionless numbers, flags and counts.
    pub unit: &'static str,
    /// One line for people.
    pub description: &'static str,
    /// Flag, count or real.
    pub kind: ColumnKind,
    /// The inputs it depends on.
    pub depends: Inputs,
    /// Its value in a report, following the rule of the zeros.
    pub value: fn(&PoseReport) -> f64,
    /// Where its derivative in the pose inputs comes from.
    pub derivative: Derivative,
}

impl fmt::Debug for Column {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Column")
            .field("name", &self.name)
            .field("unit", &self.unit)
            .finish()
    }
}

/// Cable `i` at P, when P is feasible.
fn cable(report: &PoseReport, i: usize) -> Option<&CableState> {
    report.distribution.as_ref().map(|d| &d.cables[i])
}

fn flag(value: bool) -> f64 {
    if value {
        1.0
    } else {
        0.0
    }
}

/// The winch of cable `i` at P: its unstrained length and stretch (docs/SPEC.md 12.2).
struct Winch {
    unstrained_length: f64,
    stretch: f64,
}

/// Winch `i` at P, when P is feasible and its real-cable outputs were computed.
fn winch(report: &PoseReport, i: usize) -> Option<Winch> {
    report.real_cables.as_ref().map(|c| Winch {
        unstrained_length: c.unstrained_lengths[i],
        stretch: c.stretches[i],
    })
}

/// Builds [`COLUMNS`]: `cables` rows become four columns (`T1`..`T4`), read as
/// `source(report, i).field` (`cable` or `winch`), the others one. A `cables` row's
/// derivative is `Exact` (the sensitivity's Jacobian of the same field name) or
/// `Differences`; a single row's is `Zero` or `Differences`.
macro_rules! columns {
    (@rows [$($done:tt)*]) => { [$($done)*] };
    (@rows [$($done:tt)*] cables $name:literal, $unit:literal, $deps:ident, $deriv:ident, $desc:literal, $source:ident . $field:ident; $($rest:tt)*) => {
        columns!(@rows [$($done)*
            columns!(@cable $name, $unit, $deps, $deriv, $desc, $source, $field, "1", 0),
            columns!(@cable $name, $unit, $deps, $deriv, $desc, $source, $field, "2", 1),
            columns!(@cable $name, $unit, $deps, $deriv, $desc, $source, $field, "3", 2),
            columns!(@cable $name, $unit, $deps, $deriv, $desc, $source, $field, "4", 3),
        ] $($rest)*)
    };
    (@rows [$($done:tt)*] $kind:ident $name:literal, $unit:literal, $deps:ident, $deriv:ident, $desc:literal, $value:expr; $($rest:tt)*) => {
        columns!(@rows [$($done)*
            Column { name: $name, unit: $unit, description: $desc, kind: ColumnKind::$kind,
                     depends: Inputs::$deps, value: $value, derivative: Derivative::$deriv },
        ] $($rest)*)
    };
    (@cable $name:literal, $unit:literal, $deps:ident, $deriv:ident, $desc:literal, $source:ident, $field:ident, $n:literal, $i:literal) => {
        Column { name: concat!($name, $n), unit: $unit, description: concat!($desc, " of cable ", $n),
                 kind: ColumnKind::Real, depends: Inputs::$deps, value: |r| $source(r, $i).map_or(0.0, |c| c.$field),
                 derivative: columns!(@derivative $deriv, $field, $i) }
    };
    (@derivative Exact, $field:ident, $i:literal) => { Derivative::Exact { rows: |s| &s.$field, cable: $i } };
    (@derivative Differences, $field:ident, $i:literal) => { Derivative::Differences };
}

/// The pose record, in its order (docs/SPEC.md section 11).
pub const COLUMNS: &[Column] = &columns! { @rows []
    Flag "feasible", "1", LOAD, Zero, "1 when a tension distribution within the bounds exists at P", |r| flag(r.feasible());
    Flag "stable", "1", LOAD, Zero, "1 when the stability index is defined (P and its midline point Q feasible)", |r| flag(r.stable());
    Flag "speed_exceeded", "1", VELOCITY, Zero, "1 when |v| > v_max (f(v) clamped at 0)", |r| flag(r.stability.flags.speed_exceeded);
    Flag "index_outside_unit", "1", ALL, Zero, "1 when Omega_s or Omega_d lies outside [0, 1]", |r| flag(r.stability.flags.index_outside_unit);
    Flag "within_margin", "1", ALL, Zero, "1 when the index is defined, |v| <= v_max and Omega_d >= omega_min", |r| flag(r.stability.flags.within_margin);
    cables "T", "N", LOAD, Exact, "Tension at the end-effector T_P", cable.tension_effector;
    cables "TB", "N", LOAD, Exact, "Tension at the pulley T_B", cable.tension_pulley;
    cables "H", "N", LOAD, Exact, "Horizontal force H", cable.horizontal_force;
    cables "L", "m", LOAD, Differences, "Length L", cable.length;
    cables "sag", "m", LOAD, Differences, "Sag d (largest vertical gap to the chord)", cable.sag;
    cables "sag_ratio", "1", LOAD, Differences, "Sag-to-span ratio d / l", cable.sag_ratio;
    cables "L0_", "m", LOAD, Differences, "Unstrained length L0 the winch pays out", winch.unstrained_length;
    cables "stretch", "m", LOAD, Differences, "Stretch L - L0", winch.stretch;
    Real "omega_s", "1", LOAD, Differences, "Static stability index Omega_s", |r| r.stability.omega_s;
    Real "f_v", "1", VELOCITY, Differences, "Velocity function f(v) = 1 - |v|^2 / v_max^2, clamped at 0", |r| r.stability.velocity_factor;
    Real "omega_d", "1", ALL, Differences, "Dynamic stability index Omega_d = Omega_s f(v)", |r| r.stability.omega_d;
    Real "margin", "1", ALL, Differences, "Margin Omega_d - omega_min (0 when the index is undefined)", |r| r.stability.margin;
    Real "R_Th", "1", LOAD, Differences, "Horizontal tension factor T_P,min / T_Q,min", |r| r.stability.factors.tension_horizontal;
    Real "R_sh", "1", LOAD, Differences, "Horizontal position factor tan(gamma_P) / tan(gamma_Q)", |r| r.stability.factors.position_horizontal;
    Real "R_Tv", "1", LOAD, Differences, "Vertical tension factor T_Q,min / T_M,min", |r| r.stability.factors.tension_vertical;
    Real "R_sv", "1", LOAD, Differences, "Vertical position factor tan(gamma_M) / tan(gamma_Q)", |r| r.stability.factors.position_vertical;
    Real "f_min", "Hz", LOAD, Differences, "Lowest natural frequency with the winches locked (0 when undefined: straight inextensible cables are rigid, or K is not positive definite)",
        |r| r.lowest_frequency().unwrap_or(0.0);
    Count "weakest_cable", "1", LOAD, Zero, "Cable with the smallest tension at P, 1..4 (0 when infeasible)",
        |r| r.distribution.as_ref().map_or(0.0, |d| (d.weakest_cable() + 1) as f64);
    Real "residual", "1", LOAD, Zero, "Relative equilibrium residual of the distribution at P", |r| r.distribution.as_ref().map_or(0.0, |d| d.residual);
    Count "iterations", "1", LOAD, Zero, "Newton iterations of the distribution at P", |r| r.distribution.as_ref().map_or(0.0, |d| f64::from(d.iterations));
};

/// Number of columns of the record.
pub const COLUMN_COUNT: usize = COLUMNS.len();

/// The record of a pose that could not be evaluated: every column 0.
pub const UNEVALUATED: [f64; COLUMN_COUNT] = [0.0; COLUMN_COUNT];

/// The position of the column called `name`.
pub fn index_of(name: &str) -> Option<usize> {
    COLUMNS.iter().position(|c| c.name == name)
}

/// The record of an evaluation: the report's columns, or [`UNEVALUATED`] for an error.
pub fn values(evaluation: Result<&PoseReport, &InputError>) -> [f64; COLUMN_COUNT] {
    match evaluation {
        Ok(report) => std::array::from_fn(|i| (COLUMNS[i].value)(report)),
        Err(_) => UNEVALUATED,
    }
}

/// Whether each column of an evaluation's record holds a quantity that exists
/// (docs/SPEC.md section 11): the flags and `f_v` always; the index and its factors
/// when the pose is stable; `L0_i`, `stretch_i` when the winch lengths were solved;
/// `f_min` when a lowest frequency is defined; every other column when P is
/// feasible. A pose that could not be evaluated has its flags only. CSV doors leave
/// the other cells empty; the FMU and the C ABI keep the zeros and the flags.
/// `report` is `None` for a pose that could not be evaluated.
pub fn defined(report: Option<&PoseReport>) -> [bool; COLUMN_COUNT] {
    std::array::from_fn(|i| {
        let column = &COLUMNS[i];
        report.map_or(column.kind == ColumnKind::Flag, |report| exists(column, report))
    })
}

fn exists(column: &Column, report: &PoseReport) -> bool {
    match column.name {
        "f_v" => true,
        "omega_s" | "omega_d" | "R_Th" | "R_sh" | "R_Tv" | "R_sv" => report.stable(),
        "f_min" => report.lowest_frequency().is_some(),
        name if name.starts_with("L0_") || name.starts_with("stretch") => report.real_cables.is_some(),
        _ => column.kind == ColumnKind::Flag || report.feasible(),
    }
}

/// Why a record has zeros or a clamped f(v): the first that applies of P infeasible,
/// Q infeasible, the winch lengths unsolved, speed above v_max (docs/SPEC.md section 11).
#[derive(Debug, Clone, PartialEq)]
pub enum Reason<'a> {
    /// The pose could not be evaluated at all.
    Unevaluated(&'a InputError),
    /// No distribution within the bounds at P.
    Infeasible(&'a Infeasibility),
    /// P is feasible but its midline point Q is not: the index is undefined.
    MidlineInfeasible(&'a Infeasibility),
    /// P is feasible but a cable's winch length could not be solved: `L0_i`,
    /// `stretch_i` and `f_min` are 0 (docs/SPEC.md section 12.5).
    RealCables(&'a ElasticError),
    /// `|v| > v_max`: f(v) = 0, so Omega_d = 0.
    SpeedExceeded {
        /// The speed |v|, m/s.
        speed: f64,
        /// The limit v_max, m/s.
        speed_max: f64,
    },
}

impl fmt::Display for Reason<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Reason::Unevaluated(error) => write!(f, "not evaluated: {error}"),
            Reason::Infeasible(why) => write!(f, "at P: {why}"),
            Reason::MidlineInfeasible(why) => write!(f, "at the midline point Q (index undefined): {why}"),
            Reason::RealCables(why) => write!(f, "winch lengths and f_min not computed: {why}"),
            Reason::SpeedExceeded { speed, speed_max } => {
                write!(f, "speed {speed} m/s above v_max = {speed_max} m/s: f(v) = 0")
            }
        }
    }
}

/// The reason of an evaluation's record, `None` when nothing is zeroed or clamped.
pub fn reason<'a>(evaluation: Result<&'a PoseReport, &'a InputError>, speed_max: f64) -> Option<Reason<'a>> {
    let report = match evaluation {
        Ok(report) => report,
        Err(error) => return Some(Reason::Unevaluated(error)),
    };
    if let Some(why) = &report.infeasibility {
        return Some(Reason::Infeasible(why));
    }
    if let Some(why) = &report.midline_infeasibility {
        return Some(Reason::MidlineInfeasible(why));
    }
    if let Some(why) = &report.real_cables_failure {
        return Some(Reason::RealCables(why));
    }
    report.stability.flags.speed_exceeded.then(|| Reason::SpeedExceeded {
        speed: report.pose.speed(),
        speed_max,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_cables_numbered() {
        for (i, c) in COLUMNS.iter().enumerate() {
            assert_eq!(index_of(c.name), Some(i), "duplicate {}", c.name);
        }
        assert_eq!(COLUMNS[index_of("T1").unwrap() + 3].name, "T4");
        assert_eq!(
            COLUMNS[index_of("sag_ratio3").unwrap()].description,
            "Sag-to-span ratio d / l of cable 3"
        );
    }

    #[test]
    fn the_real_cable_columns_follow_the_sag_ratios_and_the_factors() {
        let at = |name: &str| index_of(name).unwrap();
        assert_eq!(at("L0_1"), at("sag_ratio4") + 1);
        assert_eq!(at("stretch1"), at("L0_4") + 1);
        assert_eq!(at("f_min"), at("R_sv") + 1);
        assert_eq!(COLUMNS[at("L0_2")].unit, "m");
        assert_eq!(COLUMNS[at("f_min")].unit, "Hz");
    }

    #[test]
    fn without_the_velocity_influence_every_output_ignores_the_speed() {
        let robot = crate::Robot::default();
        let speed_max = robot.spec().speed_max;
        let omega_min = robot.spec().omega_min;
        let applied = crate::PoseEvaluator::new(robot, crate::CableModel::Catenary).unwrap();
        let ignored = applied.clone().without_velocity_influence();
        assert!(applied.velocity_influence() && !ignored.velocity_influence());
        let pose = crate::PoseInput {
            velocity: [0.0, 2.0 * speed_max, 0.0],
            ..crate::PoseInput::at_rest([50.0, 45.0, 10.0])
        };
        let at = |name: &str| index_of(name).unwrap();
        let clamped = applied.evaluate(&pose, None).unwrap();
        let record = values(Ok(&clamped));
        assert_eq!(
            [record[at("f_v")], record[at("speed_exceeded")], record[at("omega_d")]],
            [0.0, 1.0, 0.0]
        );
        assert!(matches!(
            reason(Ok(&clamped), speed_max),
            Some(Reason::SpeedExceeded { .. })
        ));
        let report = ignored.evaluate(&pose, None).unwrap();
        let record = values(Ok(&report));
        assert_eq!(record[at("f_v")], 1.0);
        assert_eq!(record[at("speed_exceeded")], 0.0);
        assert_eq!(record[at("omega_d")], record[at("omega_s")]);
        assert_eq!(record[at("margin")], record[at("omega_s")] - omega_min);
        assert_eq!(record[at("within_margin")], flag(record[at("margin")] >= 0.0));
        let unit = (0.0..=1.0).contains(&record[at("omega_s")]);
        assert_eq!(record[at("index_outside_unit")], flag(!unit));
        assert_eq!(reason(Ok(&report), speed_max), None);
        // The tensions do not see the option.
        assert_eq!(record[at("T1")], values(Ok(&clamped))[at("T1")]);
    }

    fn record_at(robot: crate::Robot, model: crate::CableModel, position: [f64; 3]) -> [f64; COLUMN_COUNT] {
        let context = crate::PoseEvaluator::new(robot, model).unwrap();
        let report = context.evaluate(&crate::PoseInput::at_rest(position), None).unwrap();
        values(Ok(&report))
    }

    #[test]
    fn inextensible_catenaries_pay_out_their_arc_length_and_swing() {
        let record = record_at(crate::Robot::default(), crate::CableModel::Catenary, [30.0, 60.0, 14.0]);
        for n in 1..=4 {
            let (l, l0) = (
                record[index_of(&format!("L{n}")).unwrap()],
                record[index_of(&format!("L0_{n}")).unwrap()],
            );
            assert!(l0 > 0.0);
            assert_eq!(l0.to_bits(), l.to_bits(), "cable {n}");
            assert_eq!(record[index_of(&format!("stretch{n}")).unwrap()], 0.0);
        }
        let f_min = record[index_of("f_min").unwrap()];
        assert!(f_min > 0.01 && f_min < 10.0, "f_min {f_min}");
    }

    #[test]
    fn straight_inextensible_cables_have_no_frequency_and_an_infeasible_pose_no_lengths() {
        let record = record_at(crate::Robot::default(), crate::CableModel::Straight, [30.0, 60.0, 14.0]);
        assert!(record[index_of("L0_1").unwrap()] > 0.0);
        assert_eq!(record[index_of("f_min").unwrap()], 0.0);
        let outside = record_at(
            crate::Robot::default(),
            crate::CableModel::Catenary,
            [50.0, 45.0, 22.99],
        );
        assert_eq!(outside[index_of("feasible").unwrap()], 0.0);
        for name in ["L0_1", "L0_4", "stretch2", "f_min"] {
            assert_eq!(outside[index_of(name).unwrap()], 0.0, "{name}");
        }
    }

    #[cfg(feature = "elastic")]
    #[test]
    fn elastic_cables_stretch_under_their_tension() {
        let robot = |ea| {
            crate::Robot::new(crate::RobotSpec {
                cable_stiffness: Some(ea),
                ..crate::RobotSpec::default()
            })
            .unwrap()
        };
        for model in [crate::CableModel::Straight, crate::CableModel::Catenary] {
            let soft = record_at(robot(1e5), model, [30.0, 60.0, 14.0]);
            let stiff = record_at(robot(1e7), model, [30.0, 60.0, 14.0]);
            for n in 1..=4 {
                let stretch = |r: &[f64; COLUMN_COUNT]| r[index_of(&format!("stretch{n}")).unwrap()];
                assert!(stretch(&soft) > 0.0, "{model:?} cable {n}");
                // A hundred times stiffer cables stretch about a hundred times less.
                let ratio = stretch(&soft) / stretch(&stiff);
                assert!((50.0..200.0).contains(&ratio), "{model:?} cable {n}: {ratio}");
                let length = soft[index_of(&format!("L{n}")).unwrap()];
                let l0 = soft[index_of(&format!("L0_{n}")).unwrap()];
                assert!((length - l0 - stretch(&soft)).abs() < 1e-9 * length);
            }
            // Softer cables make a softer suspension.
            let f_min = |r: &[f64; COLUMN_COUNT]| r[index_of("f_min").unwrap()];
            assert!(f_min(&soft) > 0.0 && f_min(&soft) < f_min(&stiff), "{model:?}");
        }
    }

    #[test]
    fn only_the_quantities_that_exist_are_defined() {
        let at = |name: &str| index_of(name).unwrap();
        let evaluate = |model, position| {
            let context = crate::PoseEvaluator::new(crate::Robot::default(), model).unwrap();
            context.evaluate(&crate::PoseInput::at_rest(position), None).unwrap()
        };
        let inside = evaluate(crate::CableModel::Catenary, [30.0, 60.0, 14.0]);
        assert!(defined(Some(&inside)).iter().all(|&d| d));
        // Straight inextensible cables are rigid: no f_min, everything else there.
        let rigid = defined(Some(&evaluate(crate::CableModel::Straight, [30.0, 60.0, 14.0])));
        assert!(!rigid[at("f_min")] && rigid[at("T1")] && rigid[at("omega_d")]);
        let outside = evaluate(crate::CableModel::Catenary, [50.0, 45.0, 22.99]);
        let d = defined(Some(&outside));
        for name in ["feasible", "stable", "speed_exceeded", "f_v"] {
            assert!(d[at(name)], "{name}");
        }
        for name in [
            "T1",
            "TB4",
            "sag_ratio2",
            "L0_1",
            "stretch3",
            "omega_s",
            "omega_d",
            "R_sv",
            "f_min",
            "weakest_cable",
            "residual",
            "iterations",
        ] {
            assert!(!d[at(name)], "{name}");
        }
        let unevaluated = defined(None);
        assert!(COLUMNS
            .iter()
            .zip(unevaluated)
            .all(|(c, d)| d == (c.kind == ColumnKind::Flag)));
    }
}
