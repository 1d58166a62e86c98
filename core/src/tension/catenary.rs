//! Catenary cables: the exact optimum by Newton on the KKT system (docs/SPEC.md section 3).
//!
//! With `f(H) = (1/4) sum (T_i - mean T)^2` and the equilibrium `g(H) = 0`
//! (`g = [sum u_x,i H_i - F_x; sum u_y,i H_i - F_y; sum V_P,i(H_i) - F_z]`), the
//! unconstrained optimum on the solution curve solves
//! `grad f - J^T nu = 0, g = 0` (7 equations, solved as 3 with the two linear
//! horizontal equations eliminated: `kkt`). Every cable quantity depends on its own
//! H_i only, so exact first and second derivatives come from second-order dual numbers.
//! Bounds are per-cable ranges of H on the taut branch (`ForceRange`,
//! docs/SPEC.md section 10.3). Fast path, when the interval is not wanted: the KKT
//! point (from the warm start, else from the straight optimum with half the cable
//! weights) when it keeps every range. The full path brackets every end of every
//! feasible arc on the faces of the box of ranges (`faces`), runs Newton on the KKT
//! system from them when no KKT point is in the box, and takes the candidate in the
//! box with the least variance: feasibility is then monotone in every bound, and
//! "infeasible" means that the curve meets no face of the box.

use nalgebra::{Vector3, Vector4};

use super::active_face::{self, active_face_optimum, sag_limited_cable, BoundCheck};
use super::constraint::{Constraint, ForceRange, Limits};
use super::faces::face_points;
use super::kkt::{HorizontalSplit, LagrangianHessian};
use super::straight::StraightOptimum;
use super::{Infeasibility, Problem, SolveError, SolveOptions, TensionDistribution};
use crate::cable::{catenary_state_and_tension_slope, CableModel, CableState};
use crate::elastic::{catenary_end_forces, catenary_state};

const MAX_ITERATIONS: u32 = 60;
/// Relative step size at which Newton stops, the step applied. Convergence is
/// quadratic, so the error left after a step of 1e-9 |H| is of order 1e-18 |H|:
/// waiting for a step at round-off level would cost one more iteration per solve.
const STEP_TOLERANCE: f64 = 1e-9;
/// Relative constraint violation tolerated in a returned distribution.
const FEASIBILITY_TOLERANCE: f64 = 1e-9;
const OPTIMUM_METHOD: &str = "catenary minimum-variance point";

/// Per-cable values and H-derivatives at the current iterate, `[value, d/dH, d^2/dH^2]`.
struct CurvePoint {
    tension: [[f64; 3]; 4],
    vertical: [[f64; 3]; 4],
}

impl CurvePoint {
    fn new(problem: &Problem, h: &Vector4<f64>) -> Self {
        let mut point = CurvePoint {
            tension: [[0.0; 3]; 4],
            vertical: [[0.0; 3]; 4],
        };
        for i in 0..4 {
            (point.tension[i], point.vertical[i]) = catenary_end_forces(&problem.material, &problem.spans[i], h[i], i);
        }
        point
    }

    /// Equilibrium residual `g(H)`.
    fn equilibrium(&self, problem: &Problem, h: &Vector4<f64>) -> Vector3<f64> {
        let mut g = -problem.force;
        for i in 0..4 {
            g[0] += problem.spans[i].direction[0] * h[i];
            g[1] += problem.spans[i].direction[1] * h[i];
            g[2] += self.vertical[i][0];
        }
        g
    }

    fn variance(&self) -> f64 {
        variance(&self.tension.map(|t| t[0]))
    }
}

fn variance(tensions: &[f64; 4]) -> f64 {
    let mean = tensions.iter().sum::<f64>() / 4.0;
    tensions.iter().map(|t| (t - mean).powi(2)).sum::<f64>() / 4.0
}

/// Largest step fraction in (0, 1] that keeps every H above a tenth of its value.
fn fraction_to_boundary(h: &Vector4<f64>, step: &Vector4<f64>) -> f64 {
    (0..4).fold(1.0_f64, |fraction, i| {
        if step[i] < -0.9 * h[i] {
            fraction.min(-0.9 * h[i] / step[i])
        } else {
            fraction
        }
    })
}

fn converged(h: &Vector4<f64>, step: &Vector4<f64>) -> bool {
    step.amax() <= STEP_TOLERANCE * h.amax()
}

/// Newton on the KKT system from `start`, each step solved with the horizontal
/// equations eliminated (`kkt`, a 3x3 system with the solution of the 7x7 one).
/// Returns H and the iteration count, or `None` when Newton leaves the region
/// H > 0 or does not converge.
fn kkt_point(problem: &Problem, start: Vector4<f64>) -> Option<(Vector4<f64>, u32)> {
    let split = HorizontalSplit::new(problem)?;
    let mut h = start;
    let mut multiplier: Option<f64> = None;
    for iteration in 1..=MAX_ITERATIONS {
        let point = CurvePoint::new(problem, &h);
        let tension_mean = point.tension.iter().map(|t| t[0]).sum::<f64>() / 4.0;
        let gradient = Vector4::from_fn(|i, _| 0.5 * (point.tension[i][0] - tension_mean) * point.tension[i][1]);
        let vertical_slope = Vector4::from_fn(|i, _| point.vertical[i][1]);
        // First iterate: the least-squares multiplier of grad f = J^T nu.
        let nu = multiplier.unwrap_or_else(|| split.least_squares_multiplier(&gradient, &vertical_slope));
        // Hessian of the Lagrangian: f's (mean removed) and the vertical equation's.
        let hessian = LagrangianHessian {
            tension_slopes: Vector4::from_fn(|i, _| point.tension[i][1]),
            diagonal: Vector4::from_fn(|i, _| {
                0.5 * (point.tension[i][0] - tension_mean) * point.tension[i][2] - nu * point.vertical[i][2]
            }),
        };
        let equilibrium = point.equilibrium(problem, &h);
        let (step, next_multiplier) = split.step(&hessian, &gradient, &vertical_slope, &equilibrium)?;
        if !(step.iter().all(|s| s.is_finite()) && next_multiplier.is_finite()) {
            return None;
        }
        let fraction = fraction_to_boundary(&h, &step);
        h += step * fraction;
        multiplier = Some(nu + (next_multiplier - nu) * fraction);
        if fraction == 1.0 && converged(&h, &step) {
            return Some((h, iteration));
        }
    }
    None
}

/// True when `h` keeps every cable's force range (to the feasibility tolerance).
fn in_box(ranges: &[ForceRange; 4], h: &Vector4<f64>) -> bool {
    ranges.iter().zip(h.iter()).all(|(range, &force)| {
        force >= range.lower * (1.0 - FEASIBILITY_TOLERANCE) && force <= range.upper * (1.0 + FEASIBILITY_TOLERANCE)
    })
}

/// The straight optimum of the load with half of each cable's chord weight added,
/// `F_z + (w/2) sum_i |B_i - P|`: a taut catenary pulls P like a straight cable that
/// carries half its own weight (`V_P ~ H c/l - w L/2`), so this start lies close to
/// the curve.
fn half_weight_start(problem: &Problem, ranges: &[ForceRange; 4]) -> Vector4<f64> {
    let mut loaded = problem.clone();
    loaded.force[2] += 0.5 * problem.material.weight * problem.spans.iter().map(|s| s.chord_length()).sum::<f64>();
    let straight = StraightOptimum::new(&loaded);
    let h = straight.horizontal_forces(&loaded, straight.lambda());
    Vector4::from_fn(|i, _| {
        let x = if h[i].is_finite() { h[i] } else { 0.0 };
        x.max(ranges[i].lower).min(ranges[i].upper)
    })
}

/// The per-cable force ranges; a cable that cannot meet its own bounds makes the
/// pose infeasible.
fn force_ranges(problem: &Problem, limits: &Limits) -> Result<[ForceRange; 4], SolveError> {
    let range = |cable: usize| match limits.catenary_range(cable, &problem.spans[cable])? {
        Ok(range) => Ok(range),
        Err(binding) => Err(SolveError::Infeasible(Infeasibility {
            binding: binding.to_vec(),
            lambda_interval: None,
        })),
    };
    Ok([range(0)?, range(1)?, range(2)?, range(3)?])
}

pub(crate) fn solve(
    problem: &Problem,
    warm_start: Option<&[f64; 4]>,
    options: SolveOptions,
) -> Result<TensionDistribution, SolveError> {
    let limits = Limits {
        material: problem.material,
        tension_min: problem.tension_min,
        tension_max: problem.tension_max,
        sag_ratio_max: problem.sag_ratio_max,
    };
    let warm = warm_start
        .map(|w| Vector4::from_column_slice(w))
        .filter(|w| w.iter().all(|x| x.is_finite() && *x > 0.0));
    // Along a trajectory whose previous optimum sat on a cable's sag limit, that
    // face first: its arc end, when certified (`active_face`), is the answer.
    if let (true, false, Some(w)) = (active_face::ENABLED, options.lambda_interval, &warm) {
        if let Some(cable) = sag_limited_cable(problem, w) {
            if let Some(distribution) = certified_face_end(problem, &limits, cable, false, w, 0) {
                return Ok(distribution);
            }
        }
    }
    // The KKT point from the warm start, computed once for both paths below.
    let warm_kkt = warm.and_then(|w| kkt_point(problem, w));
    // Fast path along trajectories: a warm-started KKT point on the taut branch
    // that keeps every bound is the optimum (the variance is unimodal on the
    // curve); only the interval, which nobody asked for, is left out.
    if let (false, Some((h, iterations)), Some(w)) = (options.lambda_interval, warm_kkt, &warm) {
        let (cables, slopes) = states_and_tension_slopes(problem, &h);
        if let Ok(distribution) = problem.distribution_of(CableModel::Catenary, cables, &h, None, iterations) {
            match BoundCheck::of(&limits, &distribution.cables, &slopes, FEASIBILITY_TOLERANCE) {
                BoundCheck::Kept => return Ok(distribution),
                // The optimum on the one bound the KKT point breaks.
                BoundCheck::One { cable, upper } if active_face::ENABLED => {
                    if let Some(distribution) = certified_face_end(problem, &limits, cable, upper, w, iterations) {
                        return Ok(distribution);
                    }
                }
                _ => {}
            }
        }
    }
    let ranges = force_ranges(problem, &limits)?;

    let start = half_weight_start(problem, &ranges);
    let mut iterations = 0;
    let kkt = warm_kkt.or_else(|| kkt_point(problem, start));
    if let Some((h, spent)) = kkt {
        iterations += spent;
        // Fast path: a KKT point that keeps every bound is the optimum (the variance
        // is unimodal on the curve); only the interval, when nobody asked for it, is
        // left out.
        if !options.lambda_interval && in_box(&ranges, &h) {
            if let Ok(distribution) = problem.distribution(CableModel::Catenary, &h, None, iterations) {
                return Ok(distribution);
            }
        }
    }
    best_in_box(problem, &ranges, kkt.map(|(h, _)| h), iterations)
}

/// The cable states at `h` with their `dT_P/dH` (the taut-branch test), from the
/// same hyperbolic functions for inextensible cables.
fn states_and_tension_slopes(problem: &Problem, h: &Vector4<f64>) -> ([CableState; 4], [f64; 4]) {
    if problem.material.elastic_stiffness().is_some() {
        let cables = std::array::from_fn(|i| catenary_state(&problem.material, &problem.spans[i], h[i]));
        return (cables, CurvePoint::new(problem, h).tension.map(|t| t[1]));
    }
    let pairs: [_; 4] =
        std::array::from_fn(|i| catenary_state_and_tension_slope(&problem.spans[i], problem.material.weight, h[i]));
    (pairs.map(|p| p.0), pairs.map(|p| p.1))
}

/// The distribution at the arc end on the face of `cable`'s upper (or lower) bound
/// found from `start`, when it is certified a local minimum and keeps every bound
/// (`active_face`); `iterations` already spent are added to its own.
fn certified_face_end(
    problem: &Problem,
    limits: &Limits,
    cable: usize,
    upper: bool,
    start: &Vector4<f64>,
    iterations: u32,
) -> Option<TensionDistribution> {
    let (end, spent) = active_face_optimum(problem, limits, cable, upper, start, STEP_TOLERANCE)?;
    let distribution = problem
        .distribution(CableModel::Catenary, &end, None, iterations + spent)
        .ok()?;
    limits
        .keeps_bounds(&distribution.cables, FEASIBILITY_TOLERANCE)
        .then_some(distribution)
}

/// The full path: every end of every feasible arc by bracketing on the faces of the
/// box, and the KKT points reached from them; the optimum is the candidate in the
/// box with the least variance (docs/SPEC.md section 10.3).
fn best_in_box(
    problem: &Problem,
    ranges: &[ForceRange; 4],
    kkt: Option<Vector4<f64>>,
    mut iterations: u32,
) -> Result<TensionDistribution, SolveError> {
    let faces = face_points(problem, ranges);
    let variance_of = |h: &Vector4<f64>| CurvePoint::new(problem, h).variance();
    let mut candidates: Vec<Vector4<f64>> = kkt.into_iter().collect();
    candidates.extend(faces.points.iter().copied());
    // A KKT point in the box is the optimum (the variance is unimodal along the
    // curve); without one, Newton on the KKT system from each arc end looks for an
    // interior minimum of its arc.
    if !kkt.is_some_and(|h| in_box(ranges, &h)) {
        for point in &faces.points {
            if let Some((h, spent)) = kkt_point(problem, *point) {
                iterations += spent;
                candidates.push(h);
            }
        }
    }
    let feasible: Vec<Vector4<f64>> = candidates
        .into_iter()
        .filter(|h| h.iter().all(|x| x.is_finite() && *x > 0.0) && in_box(ranges, h))
        .collect();
    let Some(chosen) = feasible
        .iter()
        .copied()
        .min_by(|a, b| variance_of(a).total_cmp(&variance_of(b)))
    else {
        if faces.points.is_empty() {
            // The curve meets no face of the box: it does not enter it.
            let binding = if faces.nearest.is_empty() {
                vec![Constraint::Equilibrium]
            } else {
                faces.nearest
            };
            return Err(SolveError::Infeasible(Infeasibility {
                binding,
                lambda_interval: None,
            }));
        }
        return Err(SolveError::not_converged(OPTIMUM_METHOD, iterations, f64::INFINITY));
    };
    let lambdas = faces
        .points
        .iter()
        .copied()
        .chain(feasible.iter().copied())
        .map(|h| problem.null.dot(&h));
    let interval = lambdas.fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], l| [lo.min(l), hi.max(l)]);
    problem.distribution(CableModel::Catenary, &chosen, Some(interval), iterations)
}
