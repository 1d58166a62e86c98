//! The jerk bound of a plan (docs/SPEC.md section 15.7): a pass after TOPP-RA, which is
//! second order, that slows the profile where the jerk between grid points exceeds
//! `j_max`.
//!
//! The jerk of interval i is the finite difference of the grid poses' accelerations,
//! `|a_{i+1} - a_i| / dt_i` with `a_i = P'(s_i) u_i + P''(s_i) x_i` (the pose of grid
//! point i, [`super::Plan::poses`]) and `dt_i = 2 ds_i / (sqrt(x_i) + sqrt(x_{i+1}))`:
//! the discrete form of `j = P''' s-dot^3 + 3 P'' s-dot s-ddot + P' s-dddot`. A path end
//! at rest adds `|a_0| / dt_0` (resp. `|a_N| / dt_{N-1}`): the acceleration is zero
//! before the start and after the end.
//!
//! Two candidates, the faster kept: jerk-limited backward and forward sweeps under the
//! TOPP-RA profile ([`passes`], the double-S construction of L. Biagiotti and C.
//! Melchiorri, *Trajectory Planning for Automatic Machines and Robots*, 2008, section
//! 3.4, on the grid), and a local lowering of the profile ([`shave`]). Then every changed
//! `(x, u)` pair is re-checked by the core ([`GridPoint::check`] and its interval's
//! poses); where one is refused the cap is lowered there and the whole is repeated. The
//! result is within the bound, not time-optimal.

use super::admissible::{pose_at, GridPoint, Limit};
use super::path::PathPoint;
use super::sets::Search;

/// Least points on either side of a jerk above `j_max` over which its factor tapers to 1.
pub const TAPER: usize = 3;
/// Most rounds of lowering before the pass says it did not converge.
pub const MAX_ROUNDS: usize = 200_000;
/// Most rounds of re-checking by the core.
pub const MAX_CHECKS: usize = 60;
/// A lowered jerk aims this far below `j_max`, so that rounding never leaves it above.
const AIM: f64 = 1.0 - 1e-3;

/// Why the jerk pass gave no plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum JerkFailure {
    /// The jerks were still above `j_max` after [`MAX_ROUNDS`] rounds.
    NotConverged,
    /// The pair of this point (0-based) is still refused after [`MAX_CHECKS`] rounds.
    Refused(usize, Limit),
}

/// One jerk of the profile and the points whose x it depends on.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Term {
    jerk: f64,
    first: usize,
    last: usize,
}

/// `u_i = (x_{i+1} - x_i) / (2 ds_i)`, the last point's the last interval's.
pub(crate) fn accelerations_of(x: &[f64], parameters: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut u: Vec<f64> = (0..n - 1)
        .map(|i| (x[i + 1] - x[i]) / (2.0 * (parameters[i + 1] - parameters[i])))
        .collect();
    u.push(u[n - 2]);
    u
}

/// The jerks of the profile `x` (module doc), with the points each depends on.
fn terms(path: &[PathPoint], parameters: &[f64], x: &[f64], u: &[f64], at_rest: [bool; 2]) -> Vec<Term> {
    let n = x.len();
    let a: Vec<[f64; 3]> = (0..n).map(|i| pose_at(&path[i], x[i], u[i]).acceleration).collect();
    // An interval at rest at both ends never ends: not within any bound.
    let dt = |i: usize| 2.0 * (parameters[i + 1] - parameters[i]) / (x[i].sqrt() + x[i + 1].sqrt());
    let mut terms = Vec::with_capacity(n + 1);
    if at_rest[0] {
        terms.push(Term {
            jerk: crate::pose::norm3(a[0]) / dt(0),
            first: 0,
            last: 1,
        });
    }
    for i in 0..n - 1 {
        let change: [f64; 3] = std::array::from_fn(|k| a[i + 1][k] - a[i][k]);
        terms.push(Term {
            jerk: if x[i] == 0.0 && x[i + 1] == 0.0 {
                f64::INFINITY
            } else {
                crate::pose::norm3(change) / dt(i)
            },
            first: i,
            last: (i + 2).min(n - 1),
        });
    }
    if at_rest[1] {
        terms.push(Term {
            jerk: crate::pose::norm3(a[n - 1]) / dt(n - 2),
            first: n - 2,
            last: n - 1,
        });
    }
    terms
}

/// The largest jerk of the profile `(x, u)` (module doc).
pub(crate) fn largest(path: &[PathPoint], parameters: &[f64], x: &[f64], u: &[f64], at_rest: [bool; 2]) -> f64 {
    terms(path, parameters, x, u, at_rest)
        .iter()
        .map(|t| t.jerk)
        .fold(0.0, f64::max)
}

/// Lowers `x` until every jerk is within `j_max` (the ends, `x_0` and `x_N`, kept): each
/// jerk j above multiplies x at its points by `(j_max / j)^(2/3)`, tapered to 1 over as
/// many points as the change of acceleration needs at `j_max`. Returns
/// the rounds taken, `None` after [`MAX_ROUNDS`].
fn shave(path: &[PathPoint], parameters: &[f64], x: &mut [f64], at_rest: [bool; 2], j_max: f64) -> Option<usize> {
    let n = x.len();
    let mut factor = vec![1.0; n];
    for round in 0..MAX_ROUNDS {
        let terms = terms(path, parameters, x, &accelerations_of(x, parameters), at_rest);
        // A jerk that is not a number (0 / 0 where x is 0 on both sides) is not within.
        let over: Vec<&Term> = terms.iter().filter(|t| t.jerk.is_nan() || t.jerk > j_max).collect();
        if over.is_empty() {
            return Some(round);
        }
        factor.fill(1.0);
        for term in over {
            let f = if term.jerk.is_finite() {
                (AIM * j_max / term.jerk).powf(2.0 / 3.0)
            } else {
                0.5
            };
            // The change of acceleration needs `jump / j_max` seconds: the taper spans
            // as many intervals as that takes.
            let needed = term.jerk / j_max;
            let taper = if needed.is_finite() {
                (needed.ceil() as usize).clamp(TAPER, n)
            } else {
                n
            };
            let from = term.first.saturating_sub(taper);
            let to = (term.last + taper).min(n - 1);
            for (k, slot) in factor.iter_mut().enumerate().take(to + 1).skip(from) {
                let outside = term.first.saturating_sub(k).max(k.saturating_sub(term.last));
                let weight = 1.0 - outside as f64 / (taper + 1) as f64;
                *slot = f64::min(*slot, 1.0 - (1.0 - f) * weight);
            }
        }
        for k in 1..n - 1 {
            x[k] *= factor[k];
        }
    }
    None
}

/// The profile `x` (of TOPP-RA, with its `u`, under the controllable sets' tops `tops`) lowered until every jerk is within
/// `j_max` and every changed pair is admitted by the core; `x` and `u` are unchanged
/// when the jerk is already within. Returns the rounds of lowering taken.
#[allow(clippy::too_many_arguments)]
pub(crate) fn limit(
    points: &[GridPoint],
    parameters: &[f64],
    x: &mut [f64],
    u: &mut [f64],
    tops: &[f64],
    at_rest: [bool; 2],
    [j_max, a_max]: [f64; 2],
    search: &mut Search,
) -> Result<usize, JerkFailure> {
    let path: Vec<PathPoint> = points.iter().map(|p| p.point).collect();
    let n = x.len();
    if terms(&path, parameters, x, u, at_rest).iter().all(|t| t.jerk <= j_max) {
        return Ok(0);
    }
    let (original_x, original_u) = (x.to_vec(), u.to_vec());
    let mut rounds = 0;
    let mut refused = (0, Limit::Solver);
    let mut cap = x.to_vec();
    let mut tops: Vec<f64> = tops.iter().zip(x.iter()).map(|(t, x)| t.max(*x)).collect();
    for _ in 0..MAX_CHECKS {
        rounds += smooth(&path, parameters, &mut cap, &mut tops, x, at_rest, [j_max, a_max])?;
        let new_u = accelerations_of(x, parameters);
        let mut admitted = true;
        for i in 0..n - 1 {
            if x[i] == original_x[i] && new_u[i] == original_u[i] {
                continue;
            }
            let point = &points[i];
            search.evaluations += 1;
            let verdict = point
                .check(x[i], new_u[i], &mut search.warm)
                .and_then(|()| point.check_interval(x[i], new_u[i], &mut search.warm, &mut search.evaluations));
            if let Err(limit) = verdict {
                if admitted {
                    refused = (i, limit);
                }
                admitted = false;
                for k in [i, i + 1] {
                    if k > 0 && k < n - 1 {
                        cap[k] = 0.95 * x[k];
                        tops[k] = tops[k].min(cap[k]);
                    }
                }
            }
        }
        if admitted {
            u.copy_from_slice(&new_u);
            return Ok(rounds);
        }
    }
    Err(JerkFailure::Refused(refused.0, refused.1))
}

/// Rounds of passes, each under a cap lowered where the last had a jerk above
/// `j_max`, before the fallback of lowering the profile itself ([`shave`]).
const PASS_ROUNDS: usize = 60;

/// A profile `x` under `cap` with every jerk within `j_max`: the faster of [`shave`]
/// from `cap` and the passes ([`passes`], the cap lowered by 3 % at the points of each
/// jerk above it, at most [`PASS_ROUNDS`] times). Returns the rounds.
fn smooth(
    path: &[PathPoint],
    parameters: &[f64],
    cap: &mut [f64],
    tops: &mut [f64],
    x: &mut [f64],
    at_rest: [bool; 2],
    [j_max, a_max]: [f64; 2],
) -> Result<usize, JerkFailure> {
    let n = x.len();
    let mut shaved = cap.to_vec();
    let shaving = shave(path, parameters, &mut shaved, at_rest, j_max).ok_or(JerkFailure::NotConverged)?;
    let mut passed = None;
    for round in 0..PASS_ROUNDS {
        let profile = passes(path, parameters, [cap, tops], at_rest, [j_max, a_max]);
        let terms = terms(
            path,
            parameters,
            &profile,
            &accelerations_of(&profile, parameters),
            at_rest,
        );
        let over: Vec<&Term> = terms.iter().filter(|t| t.jerk.is_nan() || t.jerk > j_max).collect();
        if over.is_empty() {
            passed = Some((profile, round + 1));
            break;
        }
        for term in over {
            for k in term.first.max(1)..=term.last.min(n - 2) {
                cap[k] = cap[k].min(0.97 * profile[k]);
                tops[k] = tops[k].min(0.97 * profile[k]);
            }
        }
    }
    // The faster of the two profiles, both within j_max.
    match passed {
        Some((profile, rounds)) if duration(parameters, &profile) < duration(parameters, &shaved) => {
            x.copy_from_slice(&profile);
            Ok(rounds)
        }
        _ => {
            x.copy_from_slice(&shaved);
            Ok(shaving)
        }
    }
}

/// The duration of the profile `x`: the sum of `2 ds / (sqrt(x_i) + sqrt(x_{i+1}))`.
pub(crate) fn duration(parameters: &[f64], x: &[f64]) -> f64 {
    (0..x.len() - 1)
        .map(|i| 2.0 * (parameters[i + 1] - parameters[i]) / (x[i].sqrt() + x[i + 1].sqrt()))
        .sum()
}

/// The geometry a pass needs, in the order it runs: steps `ds_i`, `P'` and `P''`.
struct Track {
    ds: Vec<f64>,
    tangent: Vec<[f64; 3]>,
    curvature: Vec<[f64; 3]>,
}

impl Track {
    fn new(path: &[PathPoint], parameters: &[f64], reversed: bool) -> Self {
        let n = path.len();
        let order: Vec<usize> = if reversed {
            (0..n).rev().collect()
        } else {
            (0..n).collect()
        };
        let sign = if reversed { -1.0 } else { 1.0 };
        Track {
            ds: (0..n - 1)
                .map(|k| (parameters[order[k + 1]] - parameters[order[k]]).abs())
                .collect(),
            tangent: order.iter().map(|&i| path[i].tangent.map(|t| sign * t)).collect(),
            curvature: order.iter().map(|&i| path[i].curvature).collect(),
        }
    }

    fn acceleration(&self, i: usize, x: f64, u: f64) -> [f64; 3] {
        std::array::from_fn(|k| self.tangent[i][k] * u + self.curvature[i][k] * x)
    }

    /// The u with `|a(x, u) - previous| <= radius` at point i: a quadratic in u.
    fn within(&self, i: usize, x: f64, previous: [f64; 3], radius: f64) -> Option<[f64; 2]> {
        let t = self.tangent[i];
        let w: [f64; 3] = std::array::from_fn(|k| self.curvature[i][k] * x - previous[k]);
        let a = crate::vec3::dot(&t, &t);
        let b = crate::vec3::dot(&t, &w);
        let c = crate::vec3::dot(&w, &w) - radius * radius;
        let discriminant = b * b - a * c;
        (discriminant >= 0.0 && a > 0.0).then(|| [(-b - discriminant.sqrt()) / a, (-b + discriminant.sqrt()) / a])
    }
}

/// One jerk-limited greedy pass under the cap `cap` (x only, `cap[0]` the start): at
/// each point the largest u whose acceleration differs from the last by at most
/// `j_max dt`, that keeps `x` under the cap at the next point and, looking ahead, can
/// still ramp its tangential acceleration `alpha` down to zero before the cap's speed
/// (`v + alpha^2 / (2 j_max)` below it over the ramp's distance). Where no u does, it
/// keeps to the cap (a jerk the caller sees and lowers).
fn greedy(track: &Track, cap: &[f64], at_rest: bool, j_max: f64, a_max: f64) -> Vec<f64> {
    let n = cap.len();
    let mut x = vec![0.0; n];
    x[0] = cap[0];
    let mut previous = [0.0; 3];
    let speed_cap: Vec<f64> = (0..n)
        .map(|k| cap[k].sqrt() * crate::pose::norm3(track.tangent[k]))
        .collect();
    let mut distance = vec![0.0; n];
    for k in 1..n {
        distance[k] = distance[k - 1] + track.ds[k - 1] * crate::pose::norm3(track.tangent[k - 1]);
    }
    for i in 0..n - 1 {
        let ds = track.ds[i];
        let dt = |u: f64| 2.0 * ds / (x[i].sqrt() + (x[i] + 2.0 * ds * u).max(0.0).sqrt());
        let land = (cap[i + 1] - x[i]) / (2.0 * ds);
        let floor = -x[i] / (2.0 * ds);
        // The jerk into this interval, over the shorter of the two intervals around the
        // point: the same bound whichever way the path is run.
        let dt_before = (i > 0).then(|| 2.0 * track.ds[i - 1] / (x[i - 1].sqrt() + x[i].sqrt()));
        let rate = |u: f64| {
            if i == 0 && !at_rest {
                return true;
            }
            let dt = dt_before.map_or(dt(u), |before| before.min(dt(u)));
            let a = track.acceleration(i, x[i], u);
            crate::pose::norm3(std::array::from_fn::<f64, 3, _>(|k| a[k] - previous[k])) <= AIM * j_max * dt
        };
        let tangent = crate::pose::norm3(track.tangent[i]);
        let ahead = |u: f64| {
            let alpha = tangent * u;
            if alpha <= 0.0 {
                return true;
            }
            // The ramp of alpha down to zero at j_max from the next point, sampled in
            // time, must stay under the cap's speed where it gets to.
            let speed = (x[i] + 2.0 * ds * u).max(0.0).sqrt() * tangent;
            let duration = alpha / j_max;
            for m in 1..=16 {
                let t = duration * f64::from(m) / 16.0;
                let v = speed + alpha * t - 0.5 * j_max * t * t;
                let d = distance[i + 1] + speed * t + 0.5 * alpha * t * t - j_max * t * t * t / 6.0;
                let k = distance.partition_point(|&e| e < d);
                if k >= n || speed_cap[k].min(speed_cap[k - 1]) < v {
                    return false;
                }
            }
            true
        };
        // a_max on the accelerating side (braking is the reversed pass's accelerating).
        let within_a_max = |u: f64| u <= 0.0 || crate::pose::norm3(track.acceleration(i, x[i], u)) <= a_max;
        let keeps = |u: f64| u <= land && within_a_max(u) && ahead(u);
        let u = choose(&rate, &keeps, i, x[i], previous, dt_before, floor, land, track, j_max);
        x[i + 1] = (x[i] + 2.0 * ds * u).clamp(0.0, cap[i + 1]);
        previous = track.acceleration(i, x[i], (x[i + 1] - x[i]) / (2.0 * ds));
    }
    x[n - 1] = cap[n - 1];
    x
}

/// The largest u with `rate(u)` (true on an interval around the u whose acceleration
/// is `previous`) and `keeps(u)` (true below a threshold), by bisection; where none has
/// both, the smallest with `rate` (a jerk or a cap the caller sees).
#[allow(clippy::too_many_arguments)]
fn choose(
    rate: &dyn Fn(f64) -> bool,
    keeps: &dyn Fn(f64) -> bool,
    i: usize,
    x: f64,
    previous: [f64; 3],
    dt_before: Option<f64>,
    floor: f64,
    land: f64,
    track: &Track,
    j_max: f64,
) -> f64 {
    let window = match dt_before {
        Some(dt) => track.within(i, x, previous, AIM * j_max * dt),
        None => Some([floor, land.max(floor)]),
    };
    let Some([lo, hi]) = window else {
        return land.max(floor);
    };
    let (lo, hi) = (lo.max(floor), hi.max(floor));
    let centre = if dt_before.is_some() {
        0.5 * (lo + hi)
    } else {
        floor.max(0.0).min(hi)
    };
    let bisect = |mut good: f64, mut bad: f64, test: &dyn Fn(f64) -> bool| {
        for _ in 0..60 {
            let middle = 0.5 * (good + bad);
            if test(middle) {
                good = middle;
            } else {
                bad = middle;
            }
        }
        good
    };
    let both = |u: f64| rate(u) && keeps(u);
    if both(hi) {
        return hi;
    }
    if !rate(centre) {
        return centre.min(land).max(floor);
    }
    if keeps(centre) {
        return bisect(centre, hi, &both);
    }
    let least = if rate(lo) { lo } else { bisect(centre, lo, rate) };
    if keeps(least) {
        bisect(least, centre, keeps)
    } else {
        least.min(land).max(floor)
    }
}

/// A jerk-limited profile under `cap`: a backward pass (the path reversed) under the
/// controllable sets' tops `tops` makes the cap the end can be reached from, a forward
/// pass keeps under it and `cap`.
fn passes(
    path: &[PathPoint],
    parameters: &[f64],
    caps: [&[f64]; 2],
    at_rest: [bool; 2],
    [j_max, a_max]: [f64; 2],
) -> Vec<f64> {
    let [cap, tops] = caps;
    let reversed: Vec<f64> = tops.iter().zip(cap).map(|(t, c)| t.min(*c)).rev().collect();
    let mut back = greedy(&Track::new(path, parameters, true), &reversed, at_rest[1], j_max, a_max);
    back.reverse();
    let back: Vec<f64> = back.iter().zip(cap).map(|(b, c)| b.min(*c)).collect();
    greedy(&Track::new(path, parameters, false), &back, at_rest[0], j_max, a_max)
}
