//! Catenary cables: the exact optimum by Newton on the KKT system (docs/SPEC.md section 3).
//!
//! With `f(H) = (1/4) sum (T_i - mean T)^2` and the equilibrium `g(H) = 0`
//! (`g = [sum u_x,i H_i - F_x; sum u_y,i H_i - F_y; sum V_P,i(H_i) - F_z]`), the
//! unconstrained optimum on the solution curve solves
//! `grad f - J^T nu = 0, g = 0` (7 equations). Every cable quantity depends on its own
//! H_i only, so exact first and second derivatives come from second-order dual numbers.
//! Bounds are per-cable ranges of H on the taut branch (`ForceRange`,
//! docs/SPEC.md section 10.3). Fast paths: the KKT point (from the warm start, else
//! from the straight optimum with half the cable weights) when it keeps every range,
//! and along trajectories the end of the feasible interval on the side it breaks.
//! The full path brackets every end of every feasible arc on the faces of the box of
//! ranges (`faces`), runs Newton on the KKT system from each, and takes the candidate
//! in the box with the least variance: feasibility is then monotone in every bound,
//! and "infeasible" means that the curve meets no face of the box.

use nalgebra::{Matrix3x4, Matrix4, SMatrix, SVector, Vector3, Vector4};

use super::constraint::{Constraint, ForceRange, Limits};
use super::faces::face_points;
use super::straight::StraightOptimum;
use super::{Infeasibility, Problem, SolveError, SolveOptions, TensionDistribution};
use crate::cable::{catenary_end_derivatives, CableModel};

const MAX_ITERATIONS: u32 = 60;
/// Relative step size at which Newton stops, the step applied. Convergence is
/// quadratic, so the error left after a step of 1e-9 |H| is of order 1e-18 |H|:
/// waiting for a step at round-off level would cost one more iteration per solve.
const STEP_TOLERANCE: f64 = 1e-9;
/// Relative constraint violation tolerated in a returned distribution.
const FEASIBILITY_TOLERANCE: f64 = 1e-9;
/// A squared scaled residual at round-off level: the damped Newton accepts any step
/// that lands below it.
const ROUND_OFF_MERIT: f64 = 1e-26;
/// Linearise-and-pin steps of one endpoint search.
const MAX_WALK_STEPS: u32 = 60;
const ENDPOINT_METHOD: &str = "end of the feasible lambda interval (catenary)";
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
            (point.tension[i], point.vertical[i]) = catenary_end_derivatives(&problem.spans[i], problem.weight, h[i]);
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
        let jacobian = point.jacobian(problem);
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
    let jacobian = CurvePoint::new(problem, h).jacobian(problem);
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

/// The straight optimum of the load with half of each cable's chord weight added,
/// `F_z + (w/2) sum_i |B_i - P|`: a taut catenary pulls P like a straight cable that
/// carries half its own weight (`V_P ~ H c/l - w L/2`), so this start lies close to
/// the curve.
fn half_weight_start(problem: &Problem, ranges: &[ForceRange; 4]) -> Vector4<f64> {
    let mut loaded = problem.clone();
    loaded.force[2] += 0.5 * problem.weight * problem.spans.iter().map(|s| s.chord_length()).sum::<f64>();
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
        weight: problem.weight,
        tension_min: problem.tension_min,
        tension_max: problem.tension_max,
        sag_ratio_max: problem.sag_ratio_max,
    };
    // The KKT point from the warm start, computed once for both paths below.
    let warm_kkt = warm_start
        .map(|w| Vector4::from_column_slice(w))
        .filter(|w| w.iter().all(|x| x.is_finite() && *x > 0.0))
        .and_then(|w| kkt_point(problem, w));
    // Fast path along trajectories: a warm-started KKT point on the taut branch
    // that keeps every bound is the optimum (the variance is unimodal on the
    // curve); only the interval, which nobody asked for, is left out.
    if let (false, Some((h, iterations))) = (options.lambda_interval, warm_kkt) {
        let taut = CurvePoint::new(problem, &h).tension.iter().all(|t| t[1] >= 0.0);
        if let (true, Ok(distribution)) = (taut, problem.distribution(CableModel::Catenary, &h, None, iterations)) {
            if limits.keeps_bounds(&distribution.cables, FEASIBILITY_TOLERANCE) {
                return Ok(distribution);
            }
        }
    }
    let ranges = force_ranges(problem, &limits)?;
    horizontal_balance(problem, &ranges)?;

    let start = half_weight_start(problem, &ranges);
    let mut iterations = 0;
    let kkt = warm_kkt.or_else(|| kkt_point(problem, start));
    if let Some((h, spent)) = kkt {
        iterations += spent;
        // Fast path: a KKT point that keeps every bound is the optimum (the variance
        // is unimodal on the curve); only the interval, when nobody asked for it, is
        // left out.
        if !options.lambda_interval && violated(&ranges, &h).is_empty() {
            if let Ok(distribution) = problem.distribution(CableModel::Catenary, &h, None, iterations) {
                return Ok(distribution);
            }
        }
    }
    if let (false, Some((origin, _))) = (options.lambda_interval, kkt) {
        if let Some(d) = repaired(problem, &ranges, &origin, &mut iterations) {
            return Ok(d);
        }
    }
    best_in_box(problem, &ranges, kkt.map(|(h, _)| h), iterations)
}

/// Without the interval wanted, a KKT point `origin` that breaks a bound needs only
/// the endpoint on the side it breaks: when that endpoint keeps every bound it is
/// the optimum. `None` sends the pose to the full path.
fn repaired(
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
    if !kkt.is_some_and(|h| violated(ranges, &h).is_empty()) {
        for point in &faces.points {
            if let Some((h, spent)) = kkt_point(problem, *point) {
                iterations += spent;
                candidates.push(h);
            }
        }
    }
    let feasible: Vec<Vector4<f64>> = candidates
        .into_iter()
        .filter(|h| h.iter().all(|x| x.is_finite() && *x > 0.0) && violated(ranges, h).is_empty())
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

/// Proven infeasibility of the horizontal equations alone: `sum_i H_i u_i = F_xy`
/// with every H_i in its range asks F_xy to lie in the zonotope
/// `sum_i [lower_i, upper_i] u_i`, a convex polygon whose edge normals are the
/// perpendiculars of the u_i. A load outside any of them cannot be balanced.
fn horizontal_balance(problem: &Problem, ranges: &[ForceRange; 4]) -> Result<(), SolveError> {
    let force = [problem.force[0], problem.force[1]];
    for span in &problem.spans {
        for sign in [1.0, -1.0] {
            let normal = [-span.direction[1] * sign, span.direction[0] * sign];
            let along = |d: [f64; 2]| normal[0] * d[0] + normal[1] * d[1];
            let support: f64 = problem
                .spans
                .iter()
                .zip(ranges)
                .map(|(s, r)| {
                    let rate = along(s.direction);
                    (r.lower * rate).max(r.upper * rate)
                })
                .sum();
            let slack = FEASIBILITY_TOLERANCE * problem.force_scale().max(ranges.iter().map(|r| r.upper).sum());
            if along(force) > support + slack {
                return Err(SolveError::Infeasible(Infeasibility {
                    binding: vec![Constraint::Equilibrium],
                    lambda_interval: None,
                }));
            }
        }
    }
    Ok(())
}
