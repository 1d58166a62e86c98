//! The core's verdict on one pose of a plan (docs/SPEC.md section 15.2), computing only
//! what the plan needs: the distribution at P, the index from it and Q's, and
//! `Omega_d >= omega_min`. No pose report and no real-cable outputs (winch lengths,
//! stretches, f_min: docs/SPEC.md section 12.5), which a plan's verdict does not use.

use super::admissible::{Limit, Verdict};
use crate::evaluation::PoseEvaluator;
use crate::pose::PoseInput;
use crate::tension::{solve_tensions, Constraint, Infeasibility, SolveError, SolveOptions, TensionDistribution};

/// The verdict of a pose whose Q is solved: `Ok` when P has a feasible distribution,
/// the index is defined (Q feasible) and `Omega_d >= omega_min` (docs/SPEC.md sections
/// 3, 4 and 15.2); else the limit that fails: the first binding constraint of P's
/// infeasibility, [`Limit::Unstable`] when Q is infeasible, [`Limit::Margin`], or
/// [`Limit::Solver`] when the solver refused the pose or did not converge (a failure,
/// never a pass).
///
/// The same verdict, with the same solve, as [`PoseEvaluator::evaluate_given_midline`]
/// read by the plan: P is solved from `warm` (the horizontal forces at a nearby P; a
/// cold start, with the lambda interval, when `None`), and `warm` becomes P's forces
/// when P is feasible.
pub(crate) fn evaluate(
    context: &PoseEvaluator,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::admissible::pose_at;
    use crate::plan::Path;
    use crate::trajectory::Spiral;
    use crate::{CableModel, Robot};

    /// The verdict the pose report gives: what the plan read before `evaluate`.
    fn from_report(
        context: &PoseEvaluator,
        pose: &PoseInput,
        midline: &Result<TensionDistribution, Infeasibility>,
        omega_min: f64,
        warm: &mut Option<[f64; 4]>,
    ) -> Verdict {
        let report = context
            .evaluate_given_midline(pose, warm.as_ref(), midline)
            .map_err(|_| Limit::Solver)?;
        let Some(distribution) = &report.distribution else {
            let why = report.infeasibility.expect("an infeasible P says why");
            return Err(Limit::Cable {
                constraint: why.binding.first().copied().unwrap_or(Constraint::Equilibrium),
            });
        };
        *warm = Some(distribution.horizontal_forces());
        if !report.stable() {
            return Err(Limit::Unstable);
        }
        if report.stability.omega_d < omega_min {
            return Err(Limit::Margin);
        }
        Ok(())
    }

    #[test]
    fn the_verdict_and_the_warm_start_are_the_pose_reports() {
        let context = PoseEvaluator::new(Robot::default(), CableModel::Catenary).unwrap();
        let path = Path::spiral(Spiral::default(), 10.0).unwrap();
        let (mut admitted, mut cable, mut margin) = (0, 0, 0);
        for (k, omega_min) in (0..12).flat_map(|k| [(k, 0.01), (k, 0.3)]) {
            let point = path.at(path.length() * k as f64 / 11.0);
            let midline = context.midline_at(point.position[2], None).unwrap();
            // A cold start first, then each pose from the one before, as a search does.
            let (mut ours, mut theirs) = (None, None);
            for x in [0.0, 0.05, 0.3, 1.0, 1.26] {
                for u in [-3.0, -0.5, 0.0, 0.5, 3.0] {
                    let pose = pose_at(&point, x, u);
                    let verdict = evaluate(&context, &pose, &midline, omega_min, &mut ours);
                    let expected = from_report(&context, &pose, &midline, omega_min, &mut theirs);
                    assert_eq!(verdict, expected, "s index {k}, x {x}, u {u}");
                    assert_eq!(ours, theirs, "s index {k}, x {x}, u {u}: the warm start");
                    match verdict {
                        Ok(()) => admitted += 1,
                        Err(Limit::Cable { .. }) => cable += 1,
                        Err(Limit::Margin) => margin += 1,
                        Err(_) => {}
                    }
                }
            }
        }
        // Every outcome the plan sees on this path was compared.
        assert!(admitted > 0 && cable > 0 && margin > 0, "{admitted} {cable} {margin}");
    }
}
