//! Catenary cables: the exact optimum by Newton on the KKT system (SPEC section 3).
//!
//! With `f(H) = (1/4) sum (T_i - mean T)^2` and the equilibrium `g(H) = 0`
//! (`g = [sum u_x,i H_i - F_x; sum u_y,i H_i - F_y; sum V_P,i(H_i) - F_z]`), the
//! unconstrained optimum on the solution curve solves
//! `grad f - J^T nu = 0, g = 0` (7 equations). Every cable quantity depends on its own
//! H_i only, so exact first and second derivatives come from second-order dual numbers.
//! Bounds are handled on the curve: each endpoint of the feasible lambda interval is a
//! point where one constraint is active, found by Newton on `[g = 0; g_j(H_j) = 0]`.
//! The optimum is the KKT point when it lies inside, otherwise the nearer endpoint
//! (the variance is unimodal along the curve).

use nalgebra::{Matrix3x4, Matrix4, SMatrix, SVector, Vector3, Vector4};

use super::constraint::{Constraint, ForceRange, Limits};
use super::straight::StraightOptimum;
use super::{Infeasibility, Problem, SolveError, SolveOptions, TensionDistribution};
use crate::cable::CableModel;
use crate::elastic::catenary_end_forces;

const MAX_ITERATIONS: u32 = 60;
/// Relative step size at which Newton stops, the step applied. Convergence is
/// quadratic, so the error left after a step of 1e-9 |H| is of order 1e-18 |H|:
/// waiting for a step at round-off level would cost one more iteration per solve.
const STEP_TOLERANCE: f64 = 1e-9;
/// Relative constraint violation tolerated in a returned distribution.
const FEASIBILITY_TOLERANCE: f64 = 1e-9;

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
            (point.tension[i], point.vertical[i]) = catenary_end_forces(&problem.material, &problem.spans[i], h[i]);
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

    /// Jacobian of `g`: rows `u_x`, `u_y`, `dV_P/dH`.
    fn jacobian(&self, problem: &Problem) -> Matrix3x4<f64> {
        Matrix3x4::from_fn(|row, i| match row {
            0 => problem.spans[i].direction[0],
            1 => problem.spans[i].direction[1],
            _ => self.vertical[i][1],
        })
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

/// Newton on the KKT system from `start`. Returns H and the iteration count, or
/// `None` when Newton leaves the region H > 0 or does not converge.
fn kkt_point(problem: &Problem, start: Vector4<f64>) -> Option<(Vector4<f64>, u32)> {
    let mut h = start;
    let mut multipliers: Option<Vector3<f64>> = None;
    for iteration in 1..=MAX_ITERATIONS {
        let point = CurvePoint::new(problem, &h);
        let jacobian = point.jacobian(problem);
        let tension_mean = point.tension.iter().map(|t| t[0]).sum::<f64>() / 4.0;
        let gradient = Vector4::from_fn(|i, _| 0.5 * (point.tension[i][0] - tension_mean) * point.tension[i][1]);
        // First iterate: least-squares multipliers from grad f = J^T nu.
        let nu = multipliers.unwrap_or_else(|| {
            (jacobian * jacobian.transpose())
                .lu()
                .solve(&(jacobian * gradient))
                .unwrap_or_default()
        });
        let mut kkt = SMatrix::<f64, 7, 7>::zeros();
        let mut rhs = SVector::<f64, 7>::zeros();
        for i in 0..4 {
            for k in 0..4 {
                let mean_term = if i == k { 0.75 } else { -0.25 };
                kkt[(i, k)] = 0.5 * mean_term * point.tension[i][1] * point.tension[k][1];
            }
            kkt[(i, i)] +=
                0.5 * (point.tension[i][0] - tension_mean) * point.tension[i][2] - nu[2] * point.vertical[i][2];
            for row in 0..3 {
                kkt[(i, 4 + row)] = -jacobian[(row, i)];
                kkt[(4 + row, i)] = jacobian[(row, i)];
            }
        }
        let stationarity = gradient - jacobian.transpose() * nu;
        let equilibrium = point.equilibrium(problem, &h);
        for i in 0..4 {
            rhs[i] = -stationarity[i];
        }
        for row in 0..3 {
            rhs[4 + row] = -equilibrium[row];
        }
        let delta = kkt.lu().solve(&rhs)?;
        let step = Vector4::new(delta[0], delta[1], delta[2], delta[3]);
        if !step.iter().all(|s| s.is_finite()) {
            return None;
        }
        let fraction = fraction_to_boundary(&h, &step);
        h += step * fraction;
        multipliers = Some(nu + Vector3::new(delta[4], delta[5], delta[6]) * fraction);
        if fraction == 1.0 && converged(&h, &step) {
            return Some((h, iteration));
        }
    }
    None
}

/// Newton on `[g(H) = 0; extra(H) = 0]` where `extra` is one scalar equation given as
/// `(value, gradient)`. Used for the curve point with a given lambda and for the
/// points where one constraint is active.
fn solve_on_curve<F>(problem: &Problem, start: Vector4<f64>, extra: F) -> Option<(Vector4<f64>, u32)>
where
    F: Fn(&Vector4<f64>) -> (f64, Vector4<f64>),
{
    let mut h = start;
    for iteration in 1..=MAX_ITERATIONS {
        let point = CurvePoint::new(problem, &h);
        let jacobian = point.jacobian(problem);
        let equilibrium = point.equilibrium(problem, &h);
        let (value, gradient) = extra(&h);
        let matrix = Matrix4::from_fn(|row, i| if row < 3 { jacobian[(row, i)] } else { gradient[i] });
        let rhs = -Vector4::new(equilibrium[0], equilibrium[1], equilibrium[2], value);
        let step = matrix.lu().solve(&rhs)?;
        if !step.iter().all(|s| s.is_finite()) {
            return None;
        }
        let fraction = fraction_to_boundary(&h, &step);
        h += step * fraction;
        if fraction == 1.0 && converged(&h, &step) {
            return Some((h, iteration));
        }
    }
    None
}

/// `dH/dlambda` along the curve: `[J; n^T] t = e_4`.
fn tangent(problem: &Problem, h: &Vector4<f64>) -> Option<Vector4<f64>> {
    let jacobian = CurvePoint::new(problem, h).jacobian(problem);
    let matrix = Matrix4::from_fn(|row, i| if row < 3 { jacobian[(row, i)] } else { problem.null[i] });
    matrix.lu().solve(&Vector4::new(0.0, 0.0, 0.0, 1.0))
}

/// One end of the feasible interval.
#[derive(Clone, Copy)]
struct Endpoint {
    lambda: f64,
    h: Vector4<f64>,
    constraint: Constraint,
}

/// Walks from `origin` along the curve in `direction` (+1 or -1 in lambda) to the
/// first point where some H_i reaches an end of its range. At each step H(lambda) is
/// linearised; the cable predicted to reach its bound first (possibly behind, when it
/// is already out of range) is pinned there and the curve point found by Newton, until
/// the pinned cable is itself the first. `None` when Newton fails.
fn endpoint(
    problem: &Problem,
    ranges: &[ForceRange; 4],
    origin: &Vector4<f64>,
    direction: f64,
    iterations: &mut u32,
) -> Option<Endpoint> {
    let mut h = *origin;
    for _ in 0..8 {
        let t = tangent(problem, &h)?;
        let mut first: Option<(f64, usize, f64, Constraint)> = None;
        for (cable, range) in ranges.iter().enumerate() {
            let rate = t[cable] * direction;
            let (bound, constraint) = if rate > 0.0 {
                (range.upper, range.upper_constraint)
            } else {
                (range.lower, range.lower_constraint)
            };
            if rate == 0.0 || !bound.is_finite() {
                continue;
            }
            let distance = (bound - h[cable]) / rate;
            if first.is_none_or(|(d, ..)| distance < d) {
                first = Some((distance, cable, bound, constraint));
            }
        }
        let (distance, cable, bound, constraint) = first?;
        if (h[cable] - bound).abs() <= FEASIBILITY_TOLERANCE * bound {
            return Some(Endpoint {
                lambda: problem.null.dot(&h),
                h,
                constraint,
            });
        }
        let predicted = h + t * (distance * direction);
        let mut start = Vector4::from_fn(|i, _| predicted[i].max(0.5 * h[i]));
        start[cable] = bound;
        let (next, spent) = solve_on_curve(problem, start, |x: &Vector4<f64>| {
            let mut gradient = Vector4::zeros();
            gradient[cable] = 1.0;
            (x[cable] - bound, gradient)
        })?;
        *iterations += spent;
        h = next;
    }
    None
}

/// Which endpoint of the feasible interval is the optimum when the curve point `h`
/// (the unconstrained optimum) breaks bounds: -1 for the lower endpoint (`h` lies
/// below the interval), +1 for the upper; `None` when `h` breaks nothing or breaks
/// bounds that point to both sides.
fn repair_direction(problem: &Problem, ranges: &[ForceRange; 4], h: &Vector4<f64>) -> Option<f64> {
    let t = tangent(problem, h)?;
    let mut direction = None;
    for (i, range) in ranges.iter().enumerate() {
        // Moving lambda by +1 changes H_i by t_i: a low H_i is restored by moving
        // with sign(t_i), a high one against it.
        let needed = if h[i] < range.lower * (1.0 - FEASIBILITY_TOLERANCE) {
            t[i].signum()
        } else if h[i] > range.upper * (1.0 + FEASIBILITY_TOLERANCE) {
            -t[i].signum()
        } else {
            continue;
        };
        // Restoring by increasing lambda means the interval lies above: its lower end.
        let side = -needed;
        match direction {
            None => direction = Some(side),
            Some(d) if d != side => return None,
            Some(_) => {}
        }
    }
    direction
}

/// The constraints that `h` breaks.
fn violated(ranges: &[ForceRange; 4], h: &Vector4<f64>) -> Vec<Constraint> {
    let mut broken = Vec::new();
    for (range, &force) in ranges.iter().zip(h.iter()) {
        if force < range.lower * (1.0 - FEASIBILITY_TOLERANCE) {
            broken.push(range.lower_constraint);
        }
        if force > range.upper * (1.0 + FEASIBILITY_TOLERANCE) {
            broken.push(range.upper_constraint);
        }
    }
    broken
}

/// Golden-section search of the variance over `[lower, upper]` in lambda, each point
/// projected onto the curve: the slow, sure path when Newton on the KKT system fails.
fn minimise_on_interval(
    problem: &Problem,
    lower: &Endpoint,
    upper: &Endpoint,
    iterations: &mut u32,
) -> Option<Vector4<f64>> {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let project = |lambda: f64, guess: Vector4<f64>, iterations: &mut u32| -> Option<(Vector4<f64>, f64)> {
        let (h, spent) = solve_on_curve(problem, guess, |h: &Vector4<f64>| {
            (problem.null.dot(h) - lambda, problem.null)
        })?;
        *iterations += spent;
        Some((h, CurvePoint::new(problem, &h).variance()))
    };
    let (mut a, mut b) = (lower.lambda, upper.lambda);
    let mut guess = 0.5 * (lower.h + upper.h);
    let mut c = b - ratio * (b - a);
    let mut d = a + ratio * (b - a);
    let (mut hc, mut fc) = project(c, guess, iterations)?;
    let (mut hd, mut fd) = project(d, hc, iterations)?;
    while (b - a) > 1e-10 * (a.abs() + b.abs()).max(1.0) {
        if fc < fd {
            b = d;
            d = c;
            hd = hc;
            fd = fc;
            c = b - ratio * (b - a);
            guess = hd;
            (hc, fc) = project(c, guess, iterations)?;
        } else {
            a = c;
            c = d;
            hc = hd;
            fc = fd;
            d = a + ratio * (b - a);
            guess = hc;
            (hd, fd) = project(d, guess, iterations)?;
        }
    }
    let best = if fc < fd { hc } else { hd };
    let ends = [lower.h, upper.h];
    let variance_of = |h: &Vector4<f64>| CurvePoint::new(problem, h).variance();
    ends.into_iter()
        .chain(std::iter::once(best))
        .min_by(|x, y| variance_of(x).total_cmp(&variance_of(y)))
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
    // The KKT point from the warm start, computed once for both paths below.
    let warm_kkt = warm_start
        .map(|w| Vector4::from_column_slice(w))
        .filter(|w| w.iter().all(|x| x.is_finite() && *x > 0.0))
        .and_then(|w| kkt_point(problem, w));
    // Fast path along trajectories: a warm-started KKT point that keeps every bound
    // is the optimum (the variance is unimodal on the curve); only the interval,
    // which nobody asked for, is left out.
    if let (false, Some((h, iterations))) = (options.lambda_interval, warm_kkt) {
        let distribution = problem.distribution(CableModel::Catenary, &h, None, iterations);
        if limits.keeps_bounds(&distribution.cables, FEASIBILITY_TOLERANCE) {
            return Ok(distribution);
        }
    }
    let mut ranges = Vec::with_capacity(4);
    for cable in 0..4 {
        match limits.catenary_range(cable, &problem.spans[cable]) {
            Ok(range) => ranges.push(range),
            Err(binding) => {
                return Err(SolveError::Infeasible(Infeasibility {
                    binding: binding.to_vec(),
                    lambda_interval: None,
                }))
            }
        }
    }
    let ranges: [ForceRange; 4] = [ranges[0], ranges[1], ranges[2], ranges[3]];
    let no_equilibrium = || {
        SolveError::Infeasible(Infeasibility {
            binding: vec![Constraint::Equilibrium],
            lambda_interval: None,
        })
    };

    // Start from the warm start, else from the straight optimum, each H kept inside
    // its range so that the catenary formulas stay on the taut branch.
    let straight = StraightOptimum::new(problem);
    let straight_start =
        straight
            .horizontal_forces(problem, straight.lambda())
            .map(|x| if x.is_finite() { x } else { 0.0 });
    let straight_start = Vector4::from_fn(|i, _| straight_start[i].max(ranges[i].lower).min(ranges[i].upper));
    let mut iterations = 0;
    let kkt = warm_kkt.or_else(|| kkt_point(problem, straight_start));
    let origin = match kkt {
        Some((h, spent)) => {
            iterations += spent;
            h
        }
        None => {
            let lambda = problem.null.dot(&straight_start);
            let (h, spent) = solve_on_curve(problem, straight_start, |h: &Vector4<f64>| {
                (problem.null.dot(h) - lambda, problem.null)
            })
            .ok_or_else(no_equilibrium)?;
            iterations += spent;
            h
        }
    };
    // Without the interval wanted, a KKT point that breaks a bound needs only the
    // endpoint on the side it breaks: when that endpoint keeps every bound it is the
    // optimum. Anything else takes the full path below.
    if !options.lambda_interval && kkt.is_some() {
        if let Some(direction) = repair_direction(problem, &ranges, &origin) {
            if let Some(end) = endpoint(problem, &ranges, &origin, direction, &mut iterations) {
                if violated(&ranges, &end.h).is_empty() {
                    return Ok(problem.distribution(CableModel::Catenary, &end.h, None, iterations));
                }
            }
        }
    }
    let lower = endpoint(problem, &ranges, &origin, -1.0, &mut iterations);
    let upper = endpoint(problem, &ranges, &origin, 1.0, &mut iterations);
    let interval = [
        lower.map_or(f64::NEG_INFINITY, |e| e.lambda),
        upper.map_or(f64::INFINITY, |e| e.lambda),
    ];
    let infeasible = |binding: Vec<Constraint>| {
        SolveError::Infeasible(Infeasibility {
            binding,
            lambda_interval: Some(interval),
        })
    };
    if interval[0] > interval[1] {
        return Err(infeasible(
            lower.into_iter().chain(upper).map(|e| e.constraint).collect(),
        ));
    }
    let origin_lambda = problem.null.dot(&origin);
    let chosen = match (kkt.is_some(), lower, upper) {
        (true, Some(lo), _) if origin_lambda < lo.lambda => lo.h,
        (true, _, Some(hi)) if origin_lambda > hi.lambda => hi.h,
        (true, _, _) => origin,
        (false, Some(lo), Some(hi)) => {
            minimise_on_interval(problem, &lo, &hi, &mut iterations).ok_or_else(no_equilibrium)?
        }
        (false, _, _) => return Err(no_equilibrium()),
    };
    let broken = violated(&ranges, &chosen);
    if !broken.is_empty() {
        return Err(infeasible(broken));
    }
    Ok(problem.distribution(CableModel::Catenary, &chosen, Some(interval), iterations))
}
