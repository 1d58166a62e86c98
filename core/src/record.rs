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
//! column, `residual` and `iterations` are 0; when `stable` is 0 `omega_s`, `omega_d`
//! and the four factors are 0. `f_v` is defined by the speed alone and always given.
//! A pose that cannot be evaluated at all (for example directly under a pulley) has
//! every column 0 ([`UNEVALUATED`]) and its error as the reason.

use std::fmt;

use crate::cable::CableState;
use crate::error::InputError;
use crate::stability::PoseReport;
use crate::tension::Infeasibility;

/// Which inputs of a pose a column depends on (a bit set).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Inputs(u8);

impl Inputs {
    /// The position P.
    pub const POSITION: Inputs = Inputs(1);
    /// The velocity v.
    pub const VELOCITY: Inputs = Inputs(2);
    /// The acceleration a.
    pub const ACCELERATION: Inputs = Inputs(4);
    /// The external force f_e.
    pub const EXTERNAL_FORCE: Inputs = Inputs(8);
    /// What the tension distribution needs: `F = m_p (a + g e_z) - f_e` at P (not the
    /// velocity: the end-effector is a point mass).
    pub const LOAD: Inputs = Inputs(1 | 4 | 8);
    /// Every input.
    pub const ALL: Inputs = Inputs(15);

    /// Whether every input of `other` is in this set.
    pub const fn contains(self, other: Inputs) -> bool {
        self.0 & other.0 == other.0
    }
}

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

/// Builds [`COLUMNS`]: `cables` rows become four columns (`T1`..`T4`), the others one.
macro_rules! columns {
    (@rows [$($done:tt)*]) => { [$($done)*] };
    (@rows [$($done:tt)*] cables $name:literal, $unit:literal, $deps:ident, $desc:literal, $field:ident; $($rest:tt)*) => {
        columns!(@rows [$($done)*
            columns!(@cable $name, $unit, $deps, $desc, $field, "1", 0),
            columns!(@cable $name, $unit, $deps, $desc, $field, "2", 1),
            columns!(@cable $name, $unit, $deps, $desc, $field, "3", 2),
            columns!(@cable $name, $unit, $deps, $desc, $field, "4", 3),
        ] $($rest)*)
    };
    (@rows [$($done:tt)*] $kind:ident $name:literal, $unit:literal, $deps:ident, $desc:literal, $value:expr; $($rest:tt)*) => {
        columns!(@rows [$($done)*
            Column { name: $name, unit: $unit, description: $desc, kind: ColumnKind::$kind,
                     depends: Inputs::$deps, value: $value },
        ] $($rest)*)
    };
    (@cable $name:literal, $unit:literal, $deps:ident, $desc:literal, $field:ident, $n:literal, $i:literal) => {
        Column { name: concat!($name, $n), unit: $unit, description: concat!($desc, " of cable ", $n),
                 kind: ColumnKind::Real, depends: Inputs::$deps, value: |r| cable(r, $i).map_or(0.0, |c| c.$field) }
    };
}

/// The pose record, in its order (docs/SPEC.md section 11).
pub const COLUMNS: &[Column] = &columns! { @rows []
    Flag "feasible", "1", LOAD, "1 when a tension distribution within the bounds exists at P", |r| flag(r.feasible());
    Flag "stable", "1", LOAD, "1 when the stability index is defined (P and its midline point Q feasible)", |r| flag(r.stable());
    Flag "speed_exceeded", "1", VELOCITY, "1 when |v| > v_max (f(v) clamped at 0)", |r| flag(r.stability.flags.speed_exceeded);
    Flag "index_outside_unit", "1", ALL, "1 when Omega_s or Omega_d lies outside [0, 1]", |r| flag(r.stability.flags.index_outside_unit);
    cables "T", "N", LOAD, "Tension at the end-effector T_P", tension_effector;
    cables "TB", "N", LOAD, "Tension at the pulley T_B", tension_pulley;
    cables "H", "N", LOAD, "Horizontal force H", horizontal_force;
    cables "L", "m", LOAD, "Length L", length;
    cables "sag", "m", LOAD, "Sag d (largest vertical gap to the chord)", sag;
    cables "sag_ratio", "1", LOAD, "Sag-to-span ratio d / l", sag_ratio;
    Real "omega_s", "1", LOAD, "Static stability index Omega_s", |r| r.stability.omega_s;
    Real "f_v", "1", VELOCITY, "Velocity function f(v) = 1 - |v|^2 / v_max^2, clamped at 0", |r| r.stability.velocity_factor;
    Real "omega_d", "1", ALL, "Dynamic stability index Omega_d = Omega_s f(v)", |r| r.stability.omega_d;
    Real "R_Th", "1", LOAD, "Horizontal tension factor T_P,min / T_Q,min", |r| r.stability.factors.tension_horizontal;
    Real "R_sh", "1", LOAD, "Horizontal position factor tan(gamma_P) / tan(gamma_Q)", |r| r.stability.factors.position_horizontal;
    Real "R_Tv", "1", LOAD, "Vertical tension factor T_Q,min / T_M,min", |r| r.stability.factors.tension_vertical;
    Real "R_sv", "1", LOAD, "Vertical position factor tan(gamma_M) / tan(gamma_Q)", |r| r.stability.factors.position_vertical;
    Count "weakest_cable", "1", LOAD, "Cable with the smallest tension at P, 1..4 (0 when infeasible)",
        |r| r.distribution.as_ref().map_or(0.0, |d| (d.weakest_cable() + 1) as f64);
    Real "residual", "1", LOAD, "Relative equilibrium residual of the distribution at P", |r| r.distribution.as_ref().map_or(0.0, |d| d.residual);
    Count "iterations", "1", LOAD, "Newton iterations of the distribution at P", |r| r.distribution.as_ref().map_or(0.0, |d| f64::from(d.iterations));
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

/// Why a record has zeros or a clamped f(v): the first that applies of P infeasible,
/// Q infeasible, speed above v_max (docs/SPEC.md section 11).
#[derive(Debug, Clone, PartialEq)]
pub enum Reason<'a> {
    /// The pose could not be evaluated at all.
    Unevaluated(&'a InputError),
    /// No distribution within the bounds at P.
    Infeasible(&'a Infeasibility),
    /// P is feasible but its midline point Q is not: the index is undefined.
    MidlineInfeasible(&'a Infeasibility),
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
}
