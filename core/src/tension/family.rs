//! Every distribution of one pose, not only the optimum: the one-parameter family
//! of equilibria of docs/SPEC.md section 3, point by point.
//!
//! The family is the solution curve of `sum_i H_i [u_i; tan(gamma_P,i)] = F`,
//! parametrised by `lambda = n . H` (`n` the unit null vector of the chord structure
//! matrix, as in [`TensionDistribution::lambda`]). For straight cables it is the line
//! `H = H_p + lambda n`; for catenaries, [`EquilibriumFamily::at`] solves the four
//! equations `[u_x . H; u_y . H; sum V_P,i(H_i); n . H] = [F_x; F_y; F_z; lambda]` by
//! Newton from a nearby point of the curve. This is what an envelope of the family
//! (the extremes over every distribution that keeps the bounds) is traced with.

use nalgebra::{Matrix4, Vector4};

use super::constraint::Limits;
use super::straight::StraightOptimum;
use super::{Problem, SolveError, TensionDistribution};
use crate::cable::CableModel;
use crate::elastic::catenary_end_forces;
use crate::error::InputError;
use crate::pose::PoseInput;
use crate::robot::Robot;

const MAX_ITERATIONS: u32 = 60;
/// Relative Newton step at which the iteration stops (quadratic convergence leaves
/// an error of the order of its square).
const STEP_TOLERANCE: f64 = 1e-12;
/// Relative bound violation that [`EquilibriumFamily::keeps_bounds`] tolerates, the
/// solver's own (docs/SPEC.md section 10.2).
pub const BOUND_TOLERANCE: f64 = 1e-9;
const METHOD: &str = "point of the family of equilibria";

/// The family of equilibria at one pose for one cable model.
#[derive(Debug, Clone)]
pub struct EquilibriumFamily {
    problem: Problem,
    model: CableModel,
}

impl EquilibriumFamily {
    /// The family of `robot` at `pose` for `model`; the same input checks as
    /// [`super::tension_distribution`].
    pub fn new(robot: &Robot, model: CableModel, pose: &PoseInput) -> Result<Self, InputError> {
        Ok(EquilibriumFamily {
            problem: Problem::new(robot, pose)?,
            model,
        })
    }

    /// The unit null vector `n` of the chord structure matrix (`n_1 > 0`): the
    /// parameter of the family is `lambda = n . H`, and for straight cables `n` is
    /// the family's direction.
    pub fn null_vector(&self) -> [f64; 4] {
        self.problem.null.into()
    }

    /// The distribution of the family with `n . H = lambda`, its equilibrium residual
    /// checked (at most [`super::RESIDUAL_TOLERANCE`]). Straight cables: the closed form
    /// `H = H_p + lambda n` (`start` unused). Catenaries: Newton on the four equations
    /// from the horizontal forces `start` (a point of the curve nearby), each step cut
    /// so that every H keeps a tenth of its value; `NotConverged` when it leaves
    /// `H > 0`, stalls, or the equations cannot be evaluated. The bounds are not
    /// applied: see [`Self::keeps_bounds`].
    pub fn at(&self, lambda: f64, start: &[f64; 4]) -> Result<TensionDistribution, SolveError> {
        let problem = &self.problem;
        if self.model == CableModel::Straight {
            let h = StraightOptimum::new(problem).horizontal_forces(problem, lambda);
            return self.checked(lambda, &h, 0);
        }
        let mut h = Vector4::from_column_slice(start);
        if !h.iter().all(|x| x.is_finite() && *x > 0.0) {
            return Err(SolveError::not_converged(METHOD, 0, f64::INFINITY));
        }
        for iteration in 1..=MAX_ITERATIONS {
            let vertical: [[f64; 3]; 4] =
                std::array::from_fn(|i| catenary_end_forces(&problem.material, &problem.spans[i], h[i], i).1);
            let jacobian = Matrix4::from_fn(|row, i| match row {
                0 => problem.spans[i].direction[0],
                1 => problem.spans[i].direction[1],
                2 => vertical[i][1],
                _ => problem.null[i],
            });
            let residual = Vector4::new(
                (0..4).map(|i| problem.spans[i].direction[0] * h[i]).sum::<f64>() - problem.force[0],
                (0..4).map(|i| problem.spans[i].direction[1] * h[i]).sum::<f64>() - problem.force[1],
                vertical.iter().map(|v| v[0]).sum::<f64>() - problem.force[2],
                problem.null.dot(&h) - lambda,
            );
            let Some(step) = jacobian
                .lu()
                .solve(&-residual)
                .filter(|s| s.iter().all(|x| x.is_finite()))
            else {
                break;
            };
            let fraction = (0..4).fold(1.0_f64, |f, i| {
                if step[i] < -0.9 * h[i] {
                    f.min(-0.9 * h[i] / step[i])
                } else {
                    f
                }
            });
            h += step * fraction;
            if fraction == 1.0 && step.amax() <= STEP_TOLERANCE * h.amax() {
                return self.checked(lambda, &h, iteration);
            }
        }
        Err(SolveError::not_converged(METHOD, MAX_ITERATIONS, f64::INFINITY))
    }

    /// The distribution at `h`, refused unless its residual passes the solver's check
    /// and `n . H` is `lambda` to 1e-9 of the forces' scale.
    fn checked(&self, lambda: f64, h: &Vector4<f64>, iterations: u32) -> Result<TensionDistribution, SolveError> {
        let distribution = self.problem.distribution(self.model, h, None, iterations)?;
        let scale = h.amax().max(self.problem.force_scale());
        let off = (distribution.lambda - lambda).abs() / scale;
        if off > super::RESIDUAL_TOLERANCE {
            return Err(SolveError::not_converged(METHOD, iterations, off));
        }
        Ok(distribution)
    }

    /// True when `distribution` keeps every bound of docs/SPEC.md section 3 to the
    /// relative [`BOUND_TOLERANCE`]: `T_P,i >= T_min`, `T_B,i <= T_max` and, for
    /// catenaries, `d_i / l_i <= r_max` (straight cables have no sag).
    pub fn keeps_bounds(&self, distribution: &TensionDistribution) -> bool {
        let problem = &self.problem;
        Limits {
            material: problem.material,
            tension_min: problem.tension_min,
            tension_max: problem.tension_max,
            sag_ratio_max: problem.sag_ratio_max,
        }
        .keeps_bounds(&distribution.cables, BOUND_TOLERANCE)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tension::tension_distribution;

    #[test]
    fn the_optimum_is_a_point_of_its_family() {
        let robot = Robot::default();
        let pose = PoseInput {
            acceleration: [-3.947842, 0.0, -0.2],
            velocity: [0.0, std::f64::consts::TAU, 0.0],
            ..PoseInput::at_rest([28.5, 20.0, 10.0])
        };
        for model in CableModel::ALL {
            let optimum = tension_distribution(&robot, model, &pose, None).unwrap();
            let family = EquilibriumFamily::new(&robot, model, &pose).unwrap();
            // From a start 20 % off, Newton returns to the optimum's forces.
            let start = optimum.horizontal_forces().map(|h| 1.2 * h);
            let point = family.at(optimum.lambda, &start).unwrap();
            for (a, b) in point.tensions().iter().zip(optimum.tensions()) {
                assert!((a - b).abs() <= 1e-8 * b, "{model:?}: {a} vs {b}");
            }
            assert!(family.keeps_bounds(&point));
        }
    }

    #[test]
    fn a_point_that_cannot_be_reached_is_an_error_not_a_guess() {
        let robot = Robot::default();
        let pose = PoseInput::at_rest([40.0, 30.0, 12.0]);
        let start = tension_distribution(&robot, CableModel::Catenary, &pose, None)
            .unwrap()
            .horizontal_forces();
        for model in CableModel::ALL {
            let family = EquilibriumFamily::new(&robot, model, &pose).unwrap();
            for lambda in [f64::NAN, f64::INFINITY, -f64::INFINITY] {
                assert!(matches!(
                    family.at(lambda, &start),
                    Err(SolveError::NotConverged { .. })
                ));
            }
        }
        let family = EquilibriumFamily::new(&robot, CableModel::Catenary, &pose).unwrap();
        // A lambda no positive forces reach, and starts outside H > 0.
        assert!(family.at(1e300, &start).is_err());
        for bad in [0.0, -1.0, 5e-324, f64::NAN] {
            let mut h = start;
            h[2] = bad;
            assert!(matches!(family.at(0.0, &h), Err(SolveError::NotConverged { .. })));
        }
    }
}
