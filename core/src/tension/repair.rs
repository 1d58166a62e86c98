//! The one-sided repair of a trajectory sample (docs/SPEC.md section 10.3): when the
//! warm-started KKT point breaks bounds on one side only, the optimum is the end of
//! the feasible lambda interval on that side. It is found by walking along the
//! solution curve from the KKT point, and accepted only when it keeps every bound;
//! anything else goes to the full face search. On a spiral with the sag limit
//! active at most samples this walk costs a fifth of the face search (issue 13).
//! The browser module leaves it out for size (`mod.rs`) and takes the face search.

use nalgebra::{Matrix3x4, Matrix4, Vector4};

use super::catenary::{converged, fraction_to_boundary, violated, CurvePoint, FEASIBILITY_TOLERANCE, MAX_ITERATIONS};
use super::constraint::ForceRange;
use super::{Problem, SolveError, TensionDistribution};
use crate::cable::CableModel;

/// A squared scaled residual at round-off level: the damped Newton accepts any step
/// that lands below it.
const ROUND_OFF_MERIT: f64 = 1e-26;
/// Linearise-and-pin steps of one endpoint search.
const MAX_WALK_STEPS: u32 = 60;
const ENDPOINT_METHOD: &str = "end of the feasible lambda interval (catenary)";

/// Jacobian of the equilibrium `g`: rows `u_x`, `u_y`, `dV_P/dH`.
fn jacobian(problem: &Problem, point: &CurvePoint) -> Matrix3x4<f64> {
    Matrix3x4::from_fn(|row, i| match row {
        0 => problem.spans[i].direction[0],
        1 => problem.spans[i].direction[1],
        _ => point.vertical[i][1],
    })
}

/// Scaled squared residual of `[g(H); extra(H)]`, the merit of the damped Newton.
fn merit(problem: &Problem, point: &CurvePoint, h: &Vector4<f64>, extra: f64) -> f64 {
    let g = point.equilibrium(problem, h);
    (g.norm_squared() + extra * extra) / problem.force_scale().powi(2)
}

/// Newton on `[g(H) = 0; extra(H) = 0]` where `extra` is one scalar equation given as
/// `(value, gradient)`. Used for the curve point with a given lambda and for the
/// points where one constraint is active. Damped: a step is halved until the scaled
/// residual falls (Armijo), so that a start far from the curve cannot throw the
/// iterate away. Stops when the step is below 1e-9 |H| and the residual at round-off;
/// `None` when it does not within the iteration cap.
fn solve_on_curve<F>(problem: &Problem, start: Vector4<f64>, extra: F) -> Option<(Vector4<f64>, u32)>
where
    F: Fn(&Vector4<f64>) -> (f64, Vector4<f64>),
{
    let mut h = start;
    let mut point = CurvePoint::new(problem, &h);
    let (mut value, mut gradient) = extra(&h);
    let mut current = merit(problem, &point, &h, value);
    for iteration in 1..=MAX_ITERATIONS {
        let jacobian = jacobian(problem, &point);
        let equilibrium = point.equilibrium(problem, &h);
        let matrix = Matrix4::from_fn(|row, i| if row < 3 { jacobian[(row, i)] } else { gradient[i] });
        let rhs = -Vector4::new(equilibrium[0], equilibrium[1], equilibrium[2], value);
        let step = matrix.lu().solve(&rhs)?;
        if !step.iter().all(|s| s.is_finite()) {
            return None;
        }
        let mut fraction = fraction_to_boundary(&h, &step);
        loop {
            let trial = h + step * fraction;
            let trial_point = CurvePoint::new(problem, &trial);
            let (trial_value, trial_gradient) = extra(&trial);
            let trial_merit = merit(problem, &trial_point, &trial, trial_value);
            // Near the solution the merit sits at round-off, where it cannot fall.
            if trial_merit <= (1.0 - 1e-4 * fraction) * current || trial_merit <= ROUND_OFF_MERIT {
                h = trial;
                point = trial_point;
                (value, gradient, current) = (trial_value, trial_gradient, trial_merit);
                break;
            }
            fraction *= 0.5;
            if fraction < 1e-6 {
                return None;
            }
        }
        if fraction == 1.0 && converged(&h, &step) {
            return Some((h, iteration));
        }
    }
    None
}

/// `dH/dlambda` along the curve: `[J; n^T] t = e_4`.
fn tangent(problem: &Problem, h: &Vector4<f64>) -> Option<Vector4<f64>> {
    let jacobian = jacobian(problem, &CurvePoint::new(problem, h));
    let matrix = Matrix4::from_fn(|row, i| if row < 3 { jacobian[(row, i)] } else { problem.null[i] });
    matrix.lu().solve(&Vector4::new(0.0, 0.0, 0.0, 1.0))
}

/// Walks from `origin` along the curve in `direction` (+1 or -1 in lambda) to the
/// first point where some H_i reaches an end of its range. At each step H(lambda) is
/// linearised; the cable predicted to reach its bound first (possibly behind, when it
/// is already out of range) is pinned there and the curve point found by Newton
/// (when that fails, the walk moves part of the way in lambda and linearises again),
/// until the pinned cable is itself the first. Every H_i range is bounded, so the endpoint exists
/// whenever the curve does: failing to reach it is non-convergence, not an
/// unbounded interval.
fn endpoint(
    problem: &Problem,
    ranges: &[ForceRange; 4],
    origin: &Vector4<f64>,
    direction: f64,
    iterations: &mut u32,
) -> Result<Vector4<f64>, SolveError> {
    let failed = |iterations: u32| SolveError::not_converged(ENDPOINT_METHOD, iterations, f64::INFINITY);
    let mut h = *origin;
    for _ in 0..MAX_WALK_STEPS {
        let t = tangent(problem, &h).ok_or_else(|| failed(*iterations))?;
        let mut first: Option<(f64, usize, f64)> = None;
        for (cable, range) in ranges.iter().enumerate() {
            let rate = t[cable] * direction;
            let bound = if rate > 0.0 { range.upper } else { range.lower };
            if rate == 0.0 || !bound.is_finite() {
                continue;
            }
            let distance = (bound - h[cable]) / rate;
            if first.is_none_or(|(d, ..)| distance < d) {
                first = Some((distance, cable, bound));
            }
        }
        let (distance, cable, bound) = first.ok_or_else(|| failed(*iterations))?;
        if (h[cable] - bound).abs() <= FEASIBILITY_TOLERANCE * bound {
            return Ok(h);
        }
        let predicted = h + t * (distance * direction);
        let mut start = Vector4::from_fn(|i, _| predicted[i].max(0.5 * h[i]));
        start[cable] = bound;
        if let Some((next, spent)) = solve_on_curve(problem, start, pin(cable, bound)) {
            *iterations += spent;
            h = next;
            continue;
        }
        // The linearisation is too far off: move part of the way along the curve
        // (in lambda, each part half the last) and linearise again from there,
        // where another cable may turn out to be the first.
        let (next, spent) = part_way(problem, &h, &t, distance * direction).ok_or_else(|| failed(*iterations))?;
        *iterations += spent;
        h = next;
    }
    Err(failed(*iterations))
}

/// The equation `H_cable = value`.
fn pin(cable: usize, value: f64) -> impl Fn(&Vector4<f64>) -> (f64, Vector4<f64>) {
    move |x: &Vector4<f64>| {
        let mut gradient = Vector4::zeros();
        gradient[cable] = 1.0;
        (x[cable] - value, gradient)
    }
}

/// A curve point part of the way from the curve point `h` to `lambda(h) + change`:
/// half of the change, else a quarter, and so on, each from the tangent prediction.
fn part_way(problem: &Problem, h: &Vector4<f64>, t: &Vector4<f64>, change: f64) -> Option<(Vector4<f64>, u32)> {
    let lambda = problem.null.dot(h);
    let mut part = 0.5;
    while part > 1e-6 {
        let target = lambda + part * change;
        let predicted = h + t * (part * change);
        let start = Vector4::from_fn(|i, _| predicted[i].max(0.5 * h[i]));
        let found = solve_on_curve(problem, start, |x: &Vector4<f64>| {
            (problem.null.dot(x) - target, problem.null)
        });
        if found.is_some() {
            return found;
        }
        part *= 0.5;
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

/// Without the interval wanted, a KKT point `origin` that breaks a bound needs only
/// the endpoint on the side it breaks: when that endpoint keeps every bound it is
/// the optimum. `None` sends the pose to the full path.
pub(super) fn repaired(
    problem: &Problem,
    ranges: &[ForceRange; 4],
    origin: &Vector4<f64>,
    iterations: &mut u32,
) -> Option<TensionDistribution> {
    let direction = repair_direction(problem, ranges, origin)?;
    let end = endpoint(problem, ranges, origin, direction, iterations).ok()?;
    if !violated(ranges, &end).is_empty() {
        return None;
    }
    problem.distribution(CableModel::Catenary, &end, None, *iterations).ok()
}
