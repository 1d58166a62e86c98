//! Exact min-variance tension distribution (docs/SPEC.md section 3).
//!
//! Equilibrium of the point mass, `sum_i H_i [u_i; tan(gamma_P,i)] = F` with
//! `F = m_p (a + g e_z) - f_e`, leaves a one-parameter family of horizontal forces.
//! The parameter is `lambda = n . H`, where `n` is the unit null vector of the chord
//! (straight-cable) structure matrix, oriented with `n_1 > 0`. Among the family the
//! solver picks the distribution that minimises `(1/4) sum_i (T_P,i - mean T_P)^2`
//! subject to `T_min <= T_P,i`, `T_B,i <= T_max` and, for catenaries, `d_i/l_i <= r_max`.

mod active_face;
mod catenary;
mod constraint;
mod faces;
pub mod family;
mod kkt;
mod straight;

use nalgebra::{Matrix3, Matrix3x4, Vector3, Vector4};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::cable::{CableModel, CableSpan, CableState};
use crate::elastic::{catenary_state, CableMaterial};
use crate::error::InputError;
use crate::pose::{cable_spans, PoseInput};
use crate::robot::Robot;
use crate::vec3::{cross, dot};

pub use constraint::{closest_bound, Bound, BoundRatios, Constraint};
pub use family::EquilibriumFamily;

/// A solved pose: the distribution that minimises the tension variance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TensionDistribution {
    /// The cable model used.
    pub model: CableModel,
    /// The four cables, in pulley order.
    pub cables: [CableState; 4],
    /// Relative equilibrium residual `|sum_i H_i [u_i; tan gamma_P,i] - F| / |F|`.
    pub residual: f64,
    /// The family parameter of this distribution, `lambda = n . H`, N.
    pub lambda: f64,
    /// The feasible interval of lambda `[lower, upper]` (infinite where unbounded);
    /// `None` when the caller did not ask for it and the optimum is interior
    /// (see [`SolveOptions::lambda_interval`]).
    pub lambda_interval: Option<[f64; 2]>,
    /// Newton iterations spent (0 for the straight closed form).
    pub iterations: u32,
}

impl TensionDistribution {
    /// Tensions at the end-effector end, `T_P,i`.
    pub fn tensions(&self) -> [f64; 4] {
        self.cables.map(|c| c.tension_effector)
    }

    /// Horizontal forces `H_i`: the warm start for the next pose of a trajectory.
    pub fn horizontal_forces(&self) -> [f64; 4] {
        self.cables.map(|c| c.horizontal_force)
    }

    /// Index (0-based) of the cable with the smallest `T_P`: the weakest constraint.
    pub fn weakest_cable(&self) -> usize {
        let tensions = self.tensions();
        (0..4).min_by(|&a, &b| tensions[a].total_cmp(&tensions[b])).unwrap_or(0)
    }
}

/// Why no distribution satisfies the bounds at a pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Infeasibility {
    /// The constraints that close the feasible interval from each side.
    pub binding: Vec<Constraint>,
    /// The (empty) interval of lambda the constraints leave, when it could be computed.
    pub lambda_interval: Option<[f64; 2]>,
}

impl std::fmt::Display for Infeasibility {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "infeasible pose, binding: ")?;
        for (i, c) in self.binding.iter().enumerate() {
            if i > 0 {
                write!(f, ", ")?;
            }
            write!(f, "{c}")?;
        }
        Ok(())
    }
}

/// Failure to produce a distribution.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolveError {
    /// The input itself is unusable.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The input is fine but no distribution satisfies the bounds.
    #[error("{0}")]
    Infeasible(Infeasibility),
    /// An iterative method stopped without reaching its tolerance: the pose is
    /// neither solved nor proven infeasible (docs/SPEC.md section 10.1).
    #[error("{method} did not converge after {iterations} iterations (relative residual {residual:.1e})")]
    NotConverged {
        /// What was being solved, in the user's words.
        method: &'static str,
        /// Iterations spent.
        iterations: u32,
        /// The relative residual left (infinite when there was no iterate to measure).
        residual: f64,
    },
}

impl SolveError {
    pub(crate) fn not_converged(method: &'static str, iterations: u32, residual: f64) -> Self {
        SolveError::NotConverged {
            method,
            iterations,
            residual,
        }
    }
}

/// Largest relative equilibrium residual of a returned distribution
/// (docs/SPEC.md section 10.2).
pub const RESIDUAL_TOLERANCE: f64 = 1e-9;

/// The data of one pose that both solvers share.
#[derive(Debug, Clone)]
pub(crate) struct Problem {
    pub spans: [CableSpan; 4],
    /// The force the cables must supply, N.
    pub force: Vector3<f64>,
    /// Unit null vector of the chord structure matrix (`n_1 > 0`).
    pub null: Vector4<f64>,
    /// Chord structure matrix, columns `[u_i; c_i / l_i]`.
    pub chord_matrix: Matrix3x4<f64>,
    /// Weight and axial stiffness of the cables (docs/SPEC.md section 12).
    pub material: CableMaterial,
    pub tension_min: f64,
    pub tension_max: f64,
    pub sag_ratio_max: f64,
}

impl Problem {
    fn new(robot: &Robot, pose: &PoseInput) -> Result<Self, InputError> {
        pose.validate_for(robot)?;
        let spans = cable_spans(robot, pose.position)?;
        let chord_matrix = Matrix3x4::from_fn(|row, i| match row {
            0 => spans[i].direction[0],
            1 => spans[i].direction[1],
            _ => spans[i].chord_slope(),
        });
        let null = null_vector(&chord_matrix).ok_or_else(|| {
            InputError::invalid(
                "pose.position",
                "the structure matrix is rank-deficient here (the cables cannot span the load, \
                 for example at the pulleys' height)",
            )
        })?;
        let spec = robot.spec();
        Ok(Problem {
            spans,
            force: Vector3::from(pose.required_force(robot)),
            null,
            chord_matrix,
            material: robot.cable_material(CableModel::Catenary),
            tension_min: spec.tension_min,
            tension_max: spec.tension_max,
            sag_ratio_max: spec.sag_ratio_max,
        })
    }

    /// Scale of the load for relative tolerances (never zero).
    fn force_scale(&self) -> f64 {
        self.force.norm().max(self.tension_min)
    }

    /// Builds the reported distribution from horizontal forces, refusing one whose
    /// relative equilibrium residual exceeds [`RESIDUAL_TOLERANCE`] or that holds a
    /// number that is not finite: such an answer would be a lie.
    fn distribution(
        &self,
        model: CableModel,
        horizontal_forces: &Vector4<f64>,
        lambda_interval: Option<[f64; 2]>,
        iterations: u32,
    ) -> Result<TensionDistribution, SolveError> {
        let cables: [CableState; 4] = std::array::from_fn(|i| match model {
            CableModel::Catenary => catenary_state(&self.material, &self.spans[i], horizontal_forces[i]),
            CableModel::Straight => CableState::straight(&self.spans[i], horizontal_forces[i]),
        });
        self.distribution_of(model, cables, horizontal_forces, lambda_interval, iterations)
    }

    /// [`Self::distribution`] of cable states already computed at `horizontal_forces`.
    fn distribution_of(
        &self,
        model: CableModel,
        cables: [CableState; 4],
        horizontal_forces: &Vector4<f64>,
        lambda_interval: Option<[f64; 2]>,
        iterations: u32,
    ) -> Result<TensionDistribution, SolveError> {
        let mut net = Vector3::zeros();
        for (i, cable) in cables.iter().enumerate() {
            net += Vector3::new(
                cable.horizontal_force * self.spans[i].direction[0],
                cable.horizontal_force * self.spans[i].direction[1],
                cable.vertical_force_effector,
            );
        }
        let residual = (net - self.force).norm() / self.force_scale();
        let lambda = self.null.dot(horizontal_forces);
        let finite = cables.iter().all(CableState::is_finite) && lambda.is_finite();
        if !(finite && residual <= RESIDUAL_TOLERANCE) {
            let method = match model {
                CableModel::Straight => "straight-cable distribution",
                CableModel::Catenary => "catenary tension distribution",
            };
            return Err(SolveError::not_converged(
                method,
                iterations,
                if residual.is_nan() { f64::INFINITY } else { residual },
            ));
        }
        Ok(TensionDistribution {
            model,
            cables,
            residual,
            lambda,
            lambda_interval,
            iterations,
        })
    }
}

/// The solution of the 3x3 system `m x = b` by the adjugate,
/// `x = (b_0 (r_1 x r_2) + b_1 (r_2 x r_0) + b_2 (r_0 x r_1)) / (r_0 . (r_1 x r_2))` for the
/// rows `r_i` of `m`: small code (the browser module has a size budget) and cheaper
/// than an LU; `None` when the determinant is 0 or the result is not finite.
pub(crate) fn solve3(m: &Matrix3<f64>, b: &Vector3<f64>) -> Option<Vector3<f64>> {
    let row = |i: usize| [m[(i, 0)], m[(i, 1)], m[(i, 2)]];
    let (r0, r1, r2) = (row(0), row(1), row(2));
    let (c0, c1, c2) = (cross(&r1, &r2), cross(&r2, &r0), cross(&r0, &r1));
    let determinant = dot(&r0, &c0);
    let x = Vector3::from_fn(|k, _| (c0[k] * b[0] + c1[k] * b[1] + c2[k] * b[2]) / determinant);
    (determinant != 0.0 && x.iter().all(|v| v.is_finite())).then_some(x)
}

/// The unit null vector of a full-rank 3x4 matrix from its signed 3x3 minors,
/// oriented with a positive first component; `None` when the rank is below 3.
pub(crate) fn null_vector(matrix: &Matrix3x4<f64>) -> Option<Vector4<f64>> {
    let c = |k: usize| [matrix[(0, k)], matrix[(1, k)], matrix[(2, k)]];
    // Each minor is the triple product of the three other columns.
    let (c0, c1, c2, c3) = (c(0), c(1), c(2), c(3));
    let (c23, c13) = (cross(&c2, &c3), cross(&c1, &c3));
    let mut null = Vector4::new(
        dot(&c1, &c23),
        -dot(&c0, &c23),
        dot(&c0, &c13),
        -dot(&c0, &cross(&c1, &c2)),
    );
    let scale = matrix.norm_squared();
    let norm = null.norm();
    if norm.is_nan() || norm <= 1e-12 * scale * scale.sqrt() {
        return None;
    }
    null /= norm;
    if null[0] < 0.0 {
        null = -null;
    }
    Some(null)
}

/// Options of [`solve_tensions`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SolveOptions {
    /// Compute the feasible lambda interval even when no bound is active. For
    /// catenaries this costs two extra curve solves and the per-cable force ranges,
    /// most of the time of a warm-started pose; trajectories leave it off.
    pub lambda_interval: bool,
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions { lambda_interval: true }
    }
}

/// Solves the min-variance tension distribution of docs/SPEC.md section 3 at `pose`,
/// reporting the feasible lambda interval.
///
/// `warm_start` is the horizontal forces of a nearby solved pose (the previous sample
/// of a trajectory); the catenary solver starts from it and usually needs two or three
/// Newton steps. The straight model is a closed form and ignores it.
pub fn tension_distribution(
    robot: &Robot,
    model: CableModel,
    pose: &PoseInput,
    warm_start: Option<&[f64; 4]>,
) -> Result<TensionDistribution, SolveError> {
    solve_tensions(robot, model, pose, warm_start, SolveOptions::default())
}

/// [`tension_distribution`] with options.
pub fn solve_tensions(
    robot: &Robot,
    model: CableModel,
    pose: &PoseInput,
    warm_start: Option<&[f64; 4]>,
    options: SolveOptions,
) -> Result<TensionDistribution, SolveError> {
    let problem = Problem::new(robot, pose)?;
    match model {
        CableModel::Straight => straight::solve(&problem),
        CableModel::Catenary => catenary::solve(&problem, warm_start, options),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve3_agrees_with_lu_and_refuses_a_singular_system() {
        let cases = [
            Matrix3::new(2.0, -1.0, 0.3, 0.5, 4.0, -2.0, 1.0, 1.0, 0.0),
            // A KKT saddle: zero in the corner.
            Matrix3::new(1e-3, 2.0, -0.7, 2.0, -5.0, 0.2, 0.7, -0.2, 0.0),
            Matrix3::new(1e6, 1.0, 0.0, 1.0, 1e-6, 1.0, 0.0, 1.0, 3.0),
        ];
        let b = Vector3::new(1.0, -2.0, 0.5);
        for m in cases {
            let (ours, lu) = (solve3(&m, &b).unwrap(), m.lu().solve(&b).unwrap());
            assert!((ours - lu).amax() <= 1e-12 * lu.amax(), "{ours} vs {lu}");
            assert!((m * ours - b).amax() <= 1e-9 * b.amax());
        }
        let singular = Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 1.0, 1.0);
        assert!(solve3(&singular, &b).is_none());
    }
}
