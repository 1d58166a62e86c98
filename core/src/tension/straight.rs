//! Straight cables: the closed form (docs/SPEC.md section 3).
//!
//! `H = H_p + lambda n` with `H_p = J^T (J J^T)^-1 F` the minimum-norm solution, so
//! `T = a + lambda b` with `a_i = s_i H_p,i`, `b_i = s_i n_i`, `s_i = |B_i - P| / l_i`.
//! The variance is the quadratic `(1/4) sum ((a_i - mean a) + lambda (b_i - mean b))^2`,
//! minimised at `lambda* = -sum (a_i - mean a)(b_i - mean b) / sum (b_i - mean b)^2`
//! and clamped to the interval the bounds `T_min <= T_i <= T_max` leave.

use nalgebra::Vector4;

use super::{solve3, Constraint, Infeasibility, Problem, SolveError, TensionDistribution};
use crate::cable::CableModel;

/// The straight-cable optimum, possibly outside the bounds, with the bound interval.
pub(crate) struct StraightOptimum {
    pub particular: Vector4<f64>,
    pub unconstrained_lambda: f64,
    pub interval: [f64; 2],
    pub lower_binding: Option<Constraint>,
    pub upper_binding: Option<Constraint>,
}

impl StraightOptimum {
    pub fn new(problem: &Problem) -> Self {
        let j = &problem.chord_matrix;
        let gram = j * j.transpose();
        // Full rank is checked in Problem::new, so the Gram matrix is invertible.
        // The Gram system by the adjugate (cheaper than an LU; the residual check of
        // section 10.2 guards the result).
        let particular = j.transpose() * solve3(&gram, &problem.force).unwrap_or_default();
        let secant = Vector4::from_fn(|i, _| problem.spans[i].chord_length() / problem.spans[i].horizontal);
        let a = particular.component_mul(&secant);
        let b = problem.null.component_mul(&secant);
        let (a_mean, b_mean) = (a.mean(), b.mean());
        let spread: f64 = b.iter().map(|bi| (bi - b_mean).powi(2)).sum();
        let covariance: f64 = a
            .iter()
            .zip(b.iter())
            .map(|(ai, bi)| (ai - a_mean) * (bi - b_mean))
            .sum();
        // A flat variance (spread 0) leaves every lambda optimal; the lower end of the
        // interval is then chosen below, the least-tension distribution.
        let unconstrained_lambda = if spread > 0.0 {
            -covariance / spread
        } else {
            f64::NEG_INFINITY
        };

        let mut interval = [f64::NEG_INFINITY, f64::INFINITY];
        let (mut lower_binding, mut upper_binding) = (None, None);
        for i in 0..4 {
            // T_i = a_i + lambda b_i must lie in [T_min, T_max].
            let bounds = [
                (problem.tension_min, Constraint::TensionMin { cable: i }),
                (problem.tension_max, Constraint::TensionMax { cable: i }),
            ];
            if b[i] == 0.0 {
                if a[i] < problem.tension_min {
                    lower_binding = Some(bounds[0].1);
                    interval = [f64::INFINITY, f64::NEG_INFINITY];
                } else if a[i] > problem.tension_max {
                    upper_binding = Some(bounds[1].1);
                    interval = [f64::INFINITY, f64::NEG_INFINITY];
                }
                continue;
            }
            for (index, (bound, constraint)) in bounds.into_iter().enumerate() {
                let crossing = (bound - a[i]) / b[i];
                // For b > 0 the lower tension bound is a lower bound on lambda.
                let is_lower = (b[i] > 0.0) == (index == 0);
                if is_lower && crossing > interval[0] {
                    interval[0] = crossing;
                    lower_binding = Some(constraint);
                } else if !is_lower && crossing < interval[1] {
                    interval[1] = crossing;
                    upper_binding = Some(constraint);
                }
            }
        }
        StraightOptimum {
            particular,
            unconstrained_lambda,
            interval,
            lower_binding,
            upper_binding,
        }
    }

    pub fn is_feasible(&self) -> bool {
        self.interval[0] <= self.interval[1]
    }

    /// The optimum lambda, clamped into the feasible interval (the middle of the
    /// empty interval when infeasible, a starting guess for the catenary solver).
    pub fn lambda(&self) -> f64 {
        let [lower, upper] = self.interval;
        if lower > upper {
            0.5 * (lower + upper)
        } else {
            self.unconstrained_lambda.max(lower).min(upper)
        }
    }

    pub fn horizontal_forces(&self, problem: &Problem, lambda: f64) -> Vector4<f64> {
        self.particular + problem.null * lambda
    }

    pub fn infeasibility(&self) -> Infeasibility {
        Infeasibility {
            binding: self.lower_binding.into_iter().chain(self.upper_binding).collect(),
            lambda_interval: Some(self.interval),
        }
    }
}

pub(crate) fn solve(problem: &Problem) -> Result<TensionDistribution, SolveError> {
    let optimum = StraightOptimum::new(problem);
    if !optimum.is_feasible() {
        return Err(SolveError::Infeasible(optimum.infeasibility()));
    }
    let forces = optimum.horizontal_forces(problem, optimum.lambda());
    problem.distribution(CableModel::Straight, &forces, Some(optimum.interval), 0)
}
