//! What stops a pose from having a stability index, as one code per pose: the colours
//! of the page's binding-constraint map and trajectory view (docs/SPEC.md sections 3
//! and 4). The code of a pose is read off its report, so a map cell and a trajectory
//! row of the same pose get the same code.

use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::evaluation::PoseReport;
use crate::tension::Constraint;

/// Why a pose has no index, or [`BindingConstraint::Defined`] when it has one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BindingConstraint {
    /// P and its midline point Q are feasible: the index is defined (code 0).
    #[default]
    Defined,
    /// At P the first binding constraint is a cable's `T_P >= T_min` (code 1).
    TensionMin,
    /// At P the first binding constraint is a cable's `T_B <= T_max` (code 2).
    TensionMax,
    /// At P the first binding constraint is a cable's sag ratio `d/l <= r_max` (code 3).
    SagRatio,
    /// No distribution with positive horizontal forces balances the load at P (code 4).
    Equilibrium,
    /// P is feasible but its midline point Q is not (code 5).
    Midline,
    /// The pose could not be evaluated at all, for example directly under a pulley
    /// (code 6).
    Unevaluated,
}

impl BindingConstraint {
    /// Every code, in the order of [`BindingConstraint::code`].
    pub const ALL: [BindingConstraint; 7] = [
        BindingConstraint::Defined,
        BindingConstraint::TensionMin,
        BindingConstraint::TensionMax,
        BindingConstraint::SagRatio,
        BindingConstraint::Equilibrium,
        BindingConstraint::Midline,
        BindingConstraint::Unevaluated,
    ];

    /// The code of an evaluation: the first binding constraint at P when P is
    /// infeasible, [`BindingConstraint::Midline`] when only Q is, [`BindingConstraint::Unevaluated`] for
    /// an error.
    pub fn of(evaluation: Result<&PoseReport, &InputError>) -> BindingConstraint {
        let Ok(report) = evaluation else {
            return BindingConstraint::Unevaluated;
        };
        if let Some(why) = &report.infeasibility {
            return match why.binding.first() {
                Some(Constraint::TensionMin { .. }) => BindingConstraint::TensionMin,
                Some(Constraint::TensionMax { .. }) => BindingConstraint::TensionMax,
                Some(Constraint::SagRatio { .. }) => BindingConstraint::SagRatio,
                Some(Constraint::Equilibrium) | None => BindingConstraint::Equilibrium,
            };
        }
        if report.midline_infeasibility.is_some() {
            return BindingConstraint::Midline;
        }
        BindingConstraint::Defined
    }

    /// Its number, 0 to 6 in the order of the variants.
    pub fn code(self) -> u8 {
        self as u8
    }

    /// Its name in the doors (`defined`, `tension_min`, ..., `unevaluated`).
    pub fn name(self) -> &'static str {
        match self {
            BindingConstraint::Defined => "defined",
            BindingConstraint::TensionMin => "tension_min",
            BindingConstraint::TensionMax => "tension_max",
            BindingConstraint::SagRatio => "sag_ratio",
            BindingConstraint::Equilibrium => "equilibrium",
            BindingConstraint::Midline => "midline",
            BindingConstraint::Unevaluated => "unevaluated",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{CableModel, PoseEvaluator, PoseInput, Robot};

    #[test]
    fn codes_follow_the_variants_and_the_report() {
        for (i, b) in BindingConstraint::ALL.into_iter().enumerate() {
            assert_eq!(usize::from(b.code()), i);
        }
        let context = PoseEvaluator::new(Robot::default(), CableModel::Catenary).unwrap();
        let at = |p: [f64; 3]| {
            let evaluation = context.evaluate(&PoseInput::at_rest(p), None);
            BindingConstraint::of(evaluation.as_ref())
        };
        assert_eq!(at([50.0, 45.0, 10.0]), BindingConstraint::Defined);
        // Near a corner the far cables cannot stay within their bounds.
        assert_ne!(at([1.0, 1.0, 10.0]), BindingConstraint::Defined);
        assert_eq!(at([0.0, 0.0, 20.0]), BindingConstraint::Unevaluated);
        // Every infeasible cell of a map is one of the constraint codes.
        let robot = context.robot().clone();
        let grid = crate::workspace::WorkspaceGrid::over_frame(&robot, 10.0, 11, 10);
        let map = crate::workspace::workspace_map(&context, &grid).unwrap();
        for cell in &map.cells {
            assert_eq!(cell.stable, cell.binding == BindingConstraint::Defined, "{cell:?}");
        }
    }
}
