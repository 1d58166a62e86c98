//! The core's verdict on one pose of a plan (docs/SPEC.md section 15.2), computing only
//! what the plan needs: the distribution at P, the index from it and Q's, and
//! `Omega_d >= omega_min`. No pose report and no real-cable outputs (winch lengths,
//! stretches, f_min: docs/SPEC.md section 12.5), which a plan's verdict does not use.

use super::admissible::{Limit, Verdict};
use crate::pose::PoseInput;
use crate::stability::StabilityContext;
use crate::tension::{solve_tensions, Constraint, Infeasibility, SolveError, SolveOptions, TensionDistribution};

/// The verdict of a pose whose Q is solved: `Ok` when P has a feasible distribution,
/// the index is defined (Q feasible) and `Omega_d >= omega_min` (docs/SPEC.md sections
/// 3, 4 and 15.2); else the limit that fails: the first binding constraint of P's
/// infeasibility, [`Limit::Unstable`] when Q is infeasible, [`Limit::Margin`], or
/// [`Limit::Solver`] when the solver refused the pose or did not converge (a failure,
/// never a pass).
///
/// The same verdict, with the same solve, as [`StabilityContext::evaluate_given_midline`]
/// read by the plan: P is solved from `warm` (the horizontal forces at a nearby P; a
/// cold start, with the lambda interval, when `None`), and `warm` becomes P's forces
/// when P is feasible.
pub(crate) fn evaluate(
    context: &StabilityContext,
    pose: &PoseInput,
    midline: &Result<TensionDistribution, Infeasibility>,
    omega_min: f64,
    warm: &mut Option<[f64; 4]>,
) -> Verdict {
    let options = SolveOptions {
        lambda_interval: warm.is_none(),
    };
    let distribution = match solve_tensions(context.robot(), context.model(), pose, warm.as_ref(), options) {
        Ok(distribution) => distribution,
        Err(SolveError::Infeasible(why)) => {
            let constraint = why.binding.first().copied().unwrap_or(Constraint::Equilibrium);
            return Err(Limit::Cable { constraint });
        }
        Err(SolveError::Input(_) | SolveError::NotConverged { .. }) => return Err(Limit::Solver),
    };
    *warm = Some(distribution.horizontal_forces());
    let Ok(q) = midline else {
        return Err(Limit::Unstable);
    };
    let stability = context.stability_of(Some(&distribution), Some(q), pose.speed());
    if stability.omega_d < omega_min {
        return Err(Limit::Margin);
    }
    Ok(())
}
