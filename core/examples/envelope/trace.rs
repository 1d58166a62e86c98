//! The feasible part of one pose's family of equilibria, traced along lambda.
//!
//! From a point of the curve the trace walks both ways in lambda (steps that move
//! every H by about 1 %, shorter where two infeasible points break no common bound,
//! so that no feasible arc is stepped over), brackets every change of feasibility
//! between two traced points and bisects it to 1e-12 of the step. Every H_i is monotone in lambda along
//! the curve and every bound is monotone in its cable's H on the taut branch, so the
//! feasible set is one interval and a walk may stop at the first point where a
//! violated bound gets worse the way it walks; the trace checks the monotonicity
//! it relies on (a sign change of some dH_i is reported, not ignored).

use cablestab::{SolveError, TensionDistribution};

/// A curve of distributions parametrised by lambda.
pub trait Curve {
    /// The point at `lambda`, by Newton from the horizontal forces `start`.
    fn at(&self, lambda: f64, start: &[f64; 4]) -> Result<TensionDistribution, SolveError>;
    /// T_min, T_max, r_max.
    fn bounds(&self) -> [f64; 3];
}

/// A bound one cable breaks, with whether it grows worse as H of that cable grows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Violation {
    pub cable: usize,
    pub what: &'static str,
    pub worse_with_more_force: bool,
}

/// The bounds `distribution` breaks, each to the relative tolerance 1e-9.
pub fn violations(bounds: [f64; 3], distribution: &TensionDistribution) -> Vec<Violation> {
    let [t_min, t_max, r_max] = bounds;
    let tol = 1e-9;
    let mut out = Vec::new();
    for (cable, c) in distribution.cables.iter().enumerate() {
        let v = |what, worse_with_more_force| Violation {
            cable,
            what,
            worse_with_more_force,
        };
        if c.tension_effector.min(c.tension_pulley) < t_min * (1.0 - tol) {
            out.push(v("T_min", false));
        }
        if c.tension_effector.max(c.tension_pulley) > t_max * (1.0 + tol) {
            out.push(v("T_max", true));
        }
        if c.sag_ratio > r_max * (1.0 + tol) {
            out.push(v("sag ratio", false));
        }
    }
    out
}

/// What the trace of one pose found.
#[derive(Debug, Clone)]
pub struct Trace {
    /// Every traced feasible point in increasing lambda, the bisected ends first and
    /// last; empty when the pose is infeasible.
    pub feasible: Vec<TensionDistribution>,
    /// Number of separate feasible arcs met (1 for a feasible pose).
    pub arcs: usize,
    /// The violations that stopped the walk, below and above.
    pub stops: [Vec<Violation>; 2],
    /// The sign of dH_i/dlambda along the curve.
    pub directions: [f64; 4],
    /// Largest equilibrium residual over every traced point.
    pub worst_residual: f64,
}

/// Why a trace failed.
#[derive(Debug)]
pub enum TraceError {
    /// Newton could not continue the curve (step halved below 1e-12 of lambda's scale).
    Stalled(SolveError),
    /// Some dH_i/dlambda changed sign: the interval argument does not hold here.
    NotMonotone,
    /// The walk took more steps than its cap.
    TooLong,
}

impl std::fmt::Display for TraceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TraceError::Stalled(e) => write!(f, "the curve could not be continued: {e}"),
            TraceError::NotMonotone => write!(f, "some H_i is not monotone in lambda"),
            TraceError::TooLong => write!(f, "the walk took more than {MAX_STEPS} steps"),
        }
    }
}

const MAX_STEPS: usize = 20_000;
const RELATIVE_STEP: f64 = 0.01;
const BISECTIONS: usize = 200;

struct Walk<'a, C: Curve> {
    curve: &'a C,
    directions: [f64; 4],
    worst_residual: f64,
}

impl<C: Curve> Walk<'_, C> {
    fn feasible(&self, d: &TensionDistribution) -> bool {
        violations(self.curve.bounds(), d).is_empty()
    }

    fn note(&mut self, d: &TensionDistribution) {
        self.worst_residual = self.worst_residual.max(d.residual);
    }

    /// Records the sign of each dH_i from `a` to `b` (lambda increasing from a to b
    /// when `sense > 0`); false when a sign differs from one seen before.
    fn monotone(&mut self, a: &TensionDistribution, b: &TensionDistribution, sense: f64) -> bool {
        let (ha, hb) = (a.horizontal_forces(), b.horizontal_forces());
        for i in 0..4 {
            let s = (hb[i] - ha[i]) * sense;
            if s == 0.0 {
                continue;
            }
            let s = s.signum();
            if self.directions[i] == 0.0 {
                self.directions[i] = s;
            } else if self.directions[i] != s {
                return false;
            }
        }
        true
    }

    /// Bisects between a feasible and an infeasible point; returns the feasible end
    /// of the final bracket (width at most 1e-12 of the starting one, or where no
    /// float lies between the two).
    fn bisect(
        &mut self,
        feasible: TensionDistribution,
        infeasible: TensionDistribution,
    ) -> Result<TensionDistribution, TraceError> {
        let (mut good, mut bad) = (feasible, infeasible);
        let width = (bad.lambda - good.lambda).abs();
        for _ in 0..BISECTIONS {
            let mid = 0.5 * (good.lambda + bad.lambda);
            if (bad.lambda - good.lambda).abs() <= 1e-12 * width || mid == good.lambda || mid == bad.lambda {
                break;
            }
            let point = self
                .curve
                .at(mid, &good.horizontal_forces())
                .map_err(TraceError::Stalled)?;
            self.note(&point);
            if self.feasible(&point) {
                good = point;
            } else {
                bad = point;
            }
        }
        Ok(good)
    }

    /// Walks from `start` in the sense of `sense` (+1 or -1) until a violated bound
    /// gets worse the way it walks; returns the feasible points met (bisected ends
    /// included) in walking order, the number of arcs entered, and the stop.
    fn walk(
        &mut self,
        start: &TensionDistribution,
        sense: f64,
    ) -> Result<(Vec<TensionDistribution>, usize, Vec<Violation>), TraceError> {
        let scale = start.horizontal_forces().iter().fold(0.0_f64, |m, h| m.max(*h));
        let least = start.horizontal_forces().iter().fold(f64::INFINITY, |m, h| m.min(*h));
        let mut step = RELATIVE_STEP * least;
        let mut previous = start.clone();
        let mut points = Vec::new();
        let mut arcs = 0;
        for _ in 0..MAX_STEPS {
            let point = match self
                .curve
                .at(previous.lambda + sense * step, &previous.horizontal_forces())
            {
                Ok(p) => p,
                Err(e) => {
                    step *= 0.5;
                    if step <= 1e-12 * scale {
                        return Err(TraceError::Stalled(e));
                    }
                    continue;
                }
            };
            self.note(&point);
            if !self.monotone(&previous, &point, sense) {
                return Err(TraceError::NotMonotone);
            }
            let (was, is) = (self.feasible(&previous), self.feasible(&point));
            // Between two infeasible points a bound broken at both stays broken
            // between them (it is monotone in lambda); without one, a feasible arc
            // narrower than the step may lie between: take a shorter step.
            if !was && !is && step > 1e-12 * scale {
                let before = violations(self.curve.bounds(), &previous);
                if !violations(self.curve.bounds(), &point)
                    .iter()
                    .any(|v| before.contains(v))
                {
                    step *= 0.5;
                    continue;
                }
            }
            if was && !is {
                points.push(self.bisect(previous.clone(), point.clone())?);
            } else if !was && is {
                arcs += 1;
                points.push(self.bisect(point.clone(), previous.clone())?);
            }
            if is {
                points.push(point.clone());
            } else {
                // A bound that worsens the way we walk stays broken from here on.
                let stop: Vec<Violation> = violations(self.curve.bounds(), &point)
                    .into_iter()
                    .filter(|v| {
                        let more = self.directions[v.cable] * sense > 0.0;
                        self.directions[v.cable] != 0.0 && v.worse_with_more_force == more
                    })
                    .collect();
                if !stop.is_empty() {
                    return Ok((points, arcs, stop));
                }
            }
            let change = (0..4)
                .map(|i| {
                    let (a, b) = (previous.horizontal_forces()[i], point.horizontal_forces()[i]);
                    (b - a).abs() / a.abs().min(b.abs())
                })
                .fold(0.0_f64, f64::max);
            step *= (RELATIVE_STEP / change.max(1e-300)).clamp(0.5, 2.0);
            previous = point;
        }
        Err(TraceError::TooLong)
    }
}

/// Traces the feasible part of `curve` from its point `start`.
pub fn trace<C: Curve>(curve: &C, start: &TensionDistribution) -> Result<Trace, TraceError> {
    let mut walk = Walk {
        curve,
        directions: [0.0; 4],
        worst_residual: start.residual,
    };
    let (mut below, arcs_below, stop_below) = walk.walk(start, -1.0)?;
    let (above, arcs_above, stop_above) = walk.walk(start, 1.0)?;
    let inside = walk.feasible(start);
    below.reverse();
    let mut feasible = below;
    if inside {
        feasible.push(start.clone());
    }
    feasible.extend(above);
    // An arc through the start is entered once however many walks meet it.
    let arcs = arcs_below + arcs_above + usize::from(inside);
    Ok(Trace {
        feasible,
        arcs,
        stops: [stop_below, stop_above],
        directions: walk.directions,
        worst_residual: walk.worst_residual,
    })
}

impl Trace {
    /// The largest `T_P` and `T_B` of any traced feasible point, with its lambda.
    pub fn largest(&self) -> Option<([f64; 2], f64)> {
        self.feasible
            .iter()
            .map(|d| {
                let t_p = d.tensions().iter().fold(0.0_f64, |m, t| m.max(*t));
                let t_b = d.cables.iter().fold(0.0_f64, |m, c| m.max(c.tension_pulley));
                ([t_p, t_b], d.lambda)
            })
            .max_by(|a, b| a.0[1].total_cmp(&b.0[1]))
    }

    /// The largest smallest `T_P` over the feasible interval: `min_i T_P,i` rises
    /// with lambda while its cable's H rises with lambda, so its maximum is at an
    /// end or where the weakest cable switches from one that rises to one that
    /// falls; that switch is bracketed between traced points and bisected.
    pub fn best_smallest<C: Curve>(&self, curve: &C) -> Result<Option<(f64, f64)>, TraceError> {
        let smallest = |d: &TensionDistribution| d.tensions()[d.weakest_cable()];
        let rising = |d: &TensionDistribution| self.directions[d.weakest_cable()] > 0.0;
        let Some(k) = (0..self.feasible.len())
            .max_by(|&a, &b| smallest(&self.feasible[a]).total_cmp(&smallest(&self.feasible[b])))
        else {
            return Ok(None);
        };
        let mut best = (smallest(&self.feasible[k]), self.feasible[k].lambda);
        let (lo, hi) = (k.saturating_sub(1), (k + 1).min(self.feasible.len() - 1));
        let (mut a, mut b) = (self.feasible[lo].clone(), self.feasible[hi].clone());
        if !rising(&a) || rising(&b) {
            return Ok(Some(best));
        }
        let width = b.lambda - a.lambda;
        for _ in 0..BISECTIONS {
            let mid = 0.5 * (a.lambda + b.lambda);
            if b.lambda - a.lambda <= 1e-12 * width || mid == a.lambda || mid == b.lambda {
                break;
            }
            let point = curve.at(mid, &a.horizontal_forces()).map_err(TraceError::Stalled)?;
            if rising(&point) {
                a = point;
            } else {
                b = point;
            }
        }
        for d in [&a, &b] {
            if smallest(d) > best.0 {
                best = (smallest(d), d.lambda);
            }
        }
        Ok(Some(best))
    }
}
