//! The searches of one grid point (docs/SPEC.md section 15.3): the u-interval at a
//! fixed x, the largest x with a non-empty interval (the limit curve), and the largest
//! x from which the next point's controllable set can be reached.
//!
//! Every search brackets a boundary between a pair the core admitted and one it
//! refused and bisects it; the answer is always the admitted end, so an inexact
//! boundary makes the plan slower, never unsafe.

use super::admissible::{GridPoint, Limit};

/// Bisection steps are capped; each halves the bracket, so 200 reach any tolerance
/// above the float spacing.
const MAX_STEPS: usize = 200;

/// The admitted end of a bisection between `good` (admitted, with its witness) and `bad`
/// (refused), either the larger: halves the bracket until `close(good, bad)` or after
/// [`MAX_STEPS`] halvings. `admit(t, witness)` gives the witness of an admitted `t` (an
/// admitted u, or `()`), seeded with the last admitted one. Returns the admitted end and
/// its witness: a point that was tested, never the middle of the last bracket.
fn last_admitted<W>(
    (mut good, mut witness): (f64, W),
    mut bad: f64,
    close: impl Fn(f64, f64) -> bool,
    mut admit: impl FnMut(f64, &W) -> Option<W>,
) -> (f64, W) {
    for _ in 0..MAX_STEPS {
        if close(good, bad) {
            break;
        }
        let middle = 0.5 * (good + bad);
        match admit(middle, &witness) {
            Some(admitted) => {
                good = middle;
                witness = admitted;
            }
            None => bad = middle,
        }
    }
    (good, witness)
}

/// The accelerations u at `x` that the closed forms (v_max, a_max) admit and that land
/// in `next` from `step` away: `x + 2 step u` within `next`.
fn closed_form_landing(point: &GridPoint, x: f64, next: [f64; 2], step: f64) -> Option<[f64; 2]> {
    let [lo, hi] = point.closed_form_window(x)?;
    let lo = lo.max((next[0] - x) / (2.0 * step));
    let hi = hi.min((next[1] - x) / (2.0 * step));
    (lo <= hi).then_some([lo, hi])
}

/// An admitted pair `(x, u)` found by a search and the limit that fails just beyond it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Boundary {
    pub x: f64,
    pub u: f64,
    pub limit: Limit,
}

/// The searches' shared state: the warm start and the evaluation count.
pub(crate) struct Search {
    pub warm: Option<[f64; 4]>,
    pub evaluations: usize,
    /// Relative tolerance of every bisection.
    pub tolerance: f64,
}

impl Search {
    fn check(&mut self, point: &GridPoint, x: f64, u: f64) -> Result<(), Limit> {
        self.evaluations += 1;
        point.check(x, u, &mut self.warm)
    }

    /// Bisects between `good` (admitted) and `bad` (refused with `limit`) along
    /// `pair(t)` for t in [good, bad], to `tolerance` in t; returns the admitted end
    /// and the limit of the refused one.
    pub fn bisect(
        &mut self,
        point: &GridPoint,
        pair: impl Fn(f64) -> (f64, f64),
        mut good: f64,
        mut bad: f64,
        mut limit: Limit,
        tolerance: f64,
    ) -> (f64, Limit) {
        for _ in 0..MAX_STEPS {
            if (bad - good).abs() <= tolerance {
                break;
            }
            let middle = 0.5 * (good + bad);
            let (x, u) = pair(middle);
            match self.check(point, x, u) {
                Ok(()) => good = middle,
                Err(l) => {
                    bad = middle;
                    limit = l;
                }
            }
        }
        (good, limit)
    }

    /// Some admitted u at `x`: `hints` first, then points spread over the a_max window
    /// (on a log scale around the first hint, then evenly). `None` when none is
    /// admitted, which the callers treat as an empty interval (slower, never unsafe).
    pub fn admitted_u(&mut self, point: &GridPoint, x: f64, hints: &[f64]) -> Option<f64> {
        let window = point.acceleration_window(x)?;
        self.admitted_within(point, x, window, hints)
    }

    /// [`Self::admitted_u`] within `[lo, hi]`.
    pub fn admitted_within(&mut self, point: &GridPoint, x: f64, [lo, hi]: [f64; 2], hints: &[f64]) -> Option<f64> {
        if lo > hi {
            return None;
        }
        let attempt = |search: &mut Self, u: f64| {
            let u = u.clamp(lo, hi);
            search.check(point, x, u).is_ok().then_some(u)
        };
        for &u in hints {
            if let Some(u) = attempt(self, u) {
                return Some(u);
            }
        }
        let centre = hints.first().copied().unwrap_or(0.0).clamp(lo, hi);
        let width = hi - lo;
        let mut step = width / 256.0;
        while step < width {
            for u in [centre - step, centre + step] {
                if (lo..=hi).contains(&u) {
                    if let Some(u) = attempt(self, u) {
                        return Some(u);
                    }
                }
            }
            step *= 2.0;
        }
        (0..=8).find_map(|k| attempt(self, lo + width * k as f64 / 8.0))
    }

    /// The limit curve at a point: the largest x whose u-interval is not empty, below
    /// `v_max` and the x where the curvature alone takes a_max, with an admitted u.
    /// `seed` is an admitted u at rest, if any; `None` when no admitted x was found.
    pub fn limit_curve(&mut self, point: &GridPoint, hint: f64, seed: Option<f64>) -> Option<Boundary> {
        let speed = point.speed_bound();
        // The normal part of P'' x alone must stay within a_max: the window at x exists.
        let (mut top, mut top_limit) = (speed, Limit::SpeedMax);
        if point.acceleration_window(top).is_none() {
            let within = |x: f64, _: &()| point.acceleration_window(x).map(|_| ());
            (top, ()) = last_admitted((0.0, ()), top, |good, bad| bad - good <= 1e-12 * bad, within);
            top_limit = Limit::AccelerationMax;
        }
        if let Some(u) = self.admitted_u(point, top, &[hint, 0.0]) {
            return Some(Boundary {
                x: top,
                u,
                limit: top_limit,
            });
        }
        let mut limit = self.check(point, top, hint).err().unwrap_or(top_limit);
        // A seed: rest when admitted, else the first admitted x of top / 2^k.
        let (good, good_u) = match seed {
            Some(u) => (0.0, u),
            None => {
                let found = (1..=30).find_map(|k| {
                    let x = top * 0.5f64.powi(k);
                    self.admitted_u(point, x, &[hint, 0.0]).map(|u| (x, u))
                });
                found?
            }
        };
        // Bisection on x between the seed and `top`.
        let tolerance = self.tolerance;
        let (good, good_u) = last_admitted(
            (good, good_u),
            top,
            |good, bad| bad - good <= tolerance * bad,
            |x, &u| {
                let admitted = self.admitted_u(point, x, &[u, hint]);
                if admitted.is_none() {
                    limit = self.check(point, x, u).err().unwrap_or(limit);
                }
                admitted
            },
        );
        Some(Boundary {
            x: good,
            u: good_u,
            limit,
        })
    }

    /// The largest x of this point's controllable set: admitted with a u that lands in
    /// `[next_lo, next_hi]` at the next point, `step` away (`x' = x + 2 step u`).
    /// `curve` is the limit curve, `estimate` a guess of the braking u. `None` when no
    /// such x was found.
    pub fn reach_top(
        &mut self,
        point: &GridPoint,
        curve: Boundary,
        next: [f64; 2],
        step: f64,
        estimate: f64,
    ) -> Option<(Boundary, bool)> {
        if let Some(found) = self.reach_top_by_closed_forms(point, curve, next, step) {
            return Some(found);
        }
        let [next_lo, next_hi] = next;
        let land_hi = |x: f64| (next_hi - x) / (2.0 * step);
        let land_lo = |x: f64| (next_lo - x) / (2.0 * step);
        let (xm, um) = (curve.x, curve.u);
        if (land_lo(xm)..=land_hi(xm)).contains(&um) {
            return Some((curve, false));
        }
        if um < land_lo(xm) {
            // Even the limit curve's u does not reach the next set: try its lower edge.
            let u = land_lo(xm);
            if self.check(point, xm, u).is_ok() {
                return Some((Boundary { u, ..curve }, false));
            }
            return self.reach_top_by_intervals(point, curve, next, step);
        }
        // The limit curve would overshoot: brake. On the line u = land_hi(x) the
        // admitted x form a band ending where braking meets its limit.
        let on_line = |x: f64| (x, land_hi(x));
        let bad_limit = match self.check(point, xm, land_hi(xm)) {
            Ok(()) => {
                return Some((
                    Boundary {
                        u: land_hi(xm),
                        ..curve
                    },
                    false,
                ))
            }
            Err(limit) => limit,
        };
        let window = point.acceleration_window(xm).map_or(1.0, |[lo, hi]| hi - lo);
        let guess = (next_hi - 2.0 * step * estimate).clamp(0.0, xm);
        let mut inside = None;
        for offset in [0.0, 1.0 / 64.0, -1.0 / 64.0, 1.0 / 8.0, -1.0 / 8.0, 0.5, 1.0] {
            let x = (guess - 2.0 * step * window * offset).clamp(0.0, xm);
            let (x, u) = on_line(x);
            if self.check(point, x, u).is_ok() {
                inside = Some(x);
                break;
            }
        }
        let inside = match inside {
            Some(x) => x,
            None => return self.reach_top_by_intervals(point, curve, next, step),
        };
        // Bracket the band's end from `inside` by doubling steps before bisecting.
        let (mut good, mut bad, mut limit) = (inside, xm, bad_limit);
        let mut stride = 2.0 * step * window / 256.0;
        while good + stride < bad {
            let (x, u) = on_line(good + stride);
            match self.check(point, x, u) {
                Ok(()) => good += stride,
                Err(l) => {
                    bad = good + stride;
                    limit = l;
                    break;
                }
            }
            stride *= 2.0;
        }
        let tolerance = self.tolerance * 1e-2 * bad.max(f64::MIN_POSITIVE);
        let (x, limit) = self.bisect(point, on_line, good, bad, limit, tolerance);
        Some((
            Boundary {
                x,
                u: land_hi(x),
                limit,
            },
            true,
        ))
    }

    /// The smallest x of this point's controllable set, given its largest `top`:
    /// 0 when rest lands in the next set, else the start of the band of admitted x on
    /// the line `u = (next_lo - x) / (2 step)`; `top.x` itself when that band is not
    /// found (a smaller set: slower, never unsafe). `hint` is a guess of that start
    /// (the neighbours' bottoms extrapolated): the start of the band that holds the
    /// hint is bracketed from it first ([`Self::bracket_bottom`]) and bisected to the
    /// tolerance; rest on the line, the closed forms' bottom and a band found from
    /// guesses spread over the line come only when that fails.
    pub fn reach_bottom(&mut self, point: &GridPoint, top: Boundary, next: [f64; 2], step: f64, hint: f64) -> f64 {
        let land_lo = |x: f64| (next[0] - x) / (2.0 * step);
        if next[0] <= 0.0 && self.check(point, 0.0, 0.0).is_ok() {
            return 0.0;
        }
        if next[0] <= 0.0 {
            return self.reach_bottom_by_intervals(point, top, next, step);
        }
        let on_line = |x: f64| (x, land_lo(x));
        let tolerance = self.tolerance * 1e-2 * top.x.max(f64::MIN_POSITIVE);
        if let Some((good, bad)) = self.bracket_bottom(point, on_line, hint, top.x, tolerance) {
            return self
                .bisect(point, on_line, good, bad, Limit::AccelerationMax, tolerance)
                .0;
        }
        let (x0, u0) = on_line(0.0);
        if self.check(point, x0, u0).is_ok() {
            return 0.0;
        }
        if let Some(x) = self.reach_bottom_by_closed_forms(point, top, next, step) {
            return x;
        }
        let window = point.acceleration_window(top.x).map_or(1.0, |[lo, hi]| hi - lo);
        let guess = (next[0] - 2.0 * step * top.u).clamp(0.0, top.x);
        let mut inside = None;
        for offset in [0.0, 1.0 / 64.0, -1.0 / 64.0, 1.0 / 8.0, -1.0 / 8.0, 0.5, -0.5] {
            let x = (guess + 2.0 * step * window * offset).clamp(0.0, top.x);
            let (x, u) = on_line(x);
            if self.check(point, x, u).is_ok() {
                inside = Some(x);
                break;
            }
        }
        let Some(inside) = inside else {
            return self.reach_bottom_by_intervals(point, top, next, step);
        };
        self.bisect(point, on_line, inside, 0.0, Limit::AccelerationMax, tolerance)
            .0
    }

    /// A bracket `(good, bad)` of the start of the band of admitted x on `on_line`
    /// (good admitted, bad refused or 0, good > bad) from `hint` in `(0, top)`: steps of
    /// 8 `tolerance` from it, doubling, down from an admitted hint or up from a refused
    /// one, at most 24 of them (up to 1.3e8 `tolerance` away). `None` when the hint is
    /// outside `(0, top)` or no bracket was found that way.
    fn bracket_bottom(
        &mut self,
        point: &GridPoint,
        on_line: impl Fn(f64) -> (f64, f64),
        hint: f64,
        top: f64,
        tolerance: f64,
    ) -> Option<(f64, f64)> {
        if !(hint > 0.0 && hint < top) {
            return None;
        }
        let admitted = |search: &mut Self, x: f64| {
            let (x, u) = on_line(x);
            search.check(point, x, u).is_ok()
        };
        let going_down = admitted(self, hint);
        let (mut from, mut stride) = (hint, 8.0 * tolerance);
        for _ in 0..24 {
            let to = if going_down {
                (from - stride).max(0.0)
            } else {
                (from + stride).min(top)
            };
            if to == from {
                return None;
            }
            match (going_down, admitted(self, to)) {
                // The band reaches x = 0: no bracket (rest on the line is the answer).
                (true, true) if to == 0.0 => return None,
                (true, false) => return Some((from, to)),
                (false, true) => return Some((to, from)),
                _ => {}
            }
            from = to;
            stride *= 2.0;
        }
        None
    }

    /// [`Self::reach_top`] where only the closed forms (v_max, a_max) bind: the largest
    /// x whose closed-form window meets the landing range, by bisection on the closed
    /// forms alone, then one evaluation by the core. The closed forms admit a superset
    /// of the admissible set, so an answer the core admits is the largest; `None` (and
    /// the general search) when it does not.
    fn reach_top_by_closed_forms(
        &mut self,
        point: &GridPoint,
        curve: Boundary,
        next: [f64; 2],
        step: f64,
    ) -> Option<(Boundary, bool)> {
        // A corner's pose passes at any speed the closed forms allow, but the
        // end-effector stops there: its limit curve (x = 0) is the set's top.
        if curve.limit == Limit::Corner {
            return None;
        }
        let landing = |x: f64| closed_form_landing(point, x, next, step);
        let top = point.speed_bound();
        // A seed inside the landing range's x (an interval): rest, the limit curve, the
        // next point's top.
        let seed = [0.0, curve.x, next[1]]
            .into_iter()
            .find(|&x| x <= top && landing(x).is_some())?;
        let good = if landing(top).is_some() {
            top
        } else {
            let lands = |x: f64, _: &()| landing(x).map(|_| ());
            last_admitted((seed, ()), top, |good, bad| bad - good <= 1e-12 * bad, lands).0
        };
        let [lo, hi] = landing(good)?;
        let u = curve.u.clamp(lo, hi);
        self.check(point, good, u).ok()?;
        // On the closed forms' own limit curve, or braking.
        let on_curve = point
            .closed_form_window(good * (1.0 + 1e-9) + f64::MIN_POSITIVE)
            .is_none()
            || good == top;
        let limit = if good == top {
            Limit::SpeedMax
        } else {
            Limit::AccelerationMax
        };
        Some((Boundary { x: good, u, limit }, !on_curve))
    }

    /// [`Self::reach_top`] by the intervals themselves: bisection on x of "the
    /// interval at x meets the landing range", each test a full interval search.
    fn reach_top_by_intervals(
        &mut self,
        point: &GridPoint,
        curve: Boundary,
        next: [f64; 2],
        step: f64,
    ) -> Option<(Boundary, bool)> {
        let land = |x: f64| [(next[0] - x) / (2.0 * step), (next[1] - x) / (2.0 * step)];
        let reach = |search: &mut Self, x: f64, hint: f64| -> Option<f64> {
            let [lo, hi] = land(x);
            let [wlo, whi] = point.acceleration_window(x)?;
            let (lo, hi) = (lo.max(wlo), hi.min(whi));
            if lo > hi {
                return None;
            }
            search
                .admitted_u(point, x, &[hint.clamp(lo, hi), lo, hi])
                .filter(|u| (lo..=hi).contains(u))
        };
        let start = (0.0, reach(self, 0.0, curve.u)?);
        let limit = curve.limit;
        let tolerance = self.tolerance;
        let (good, good_u) = last_admitted(
            start,
            curve.x,
            |good, bad| bad - good <= tolerance * bad,
            |x, &u| reach(self, x, u),
        );
        Some((
            Boundary {
                x: good,
                u: good_u,
                limit,
            },
            true,
        ))
    }

    /// [`Self::reach_bottom`] where only the closed forms bind: the smallest x whose
    /// closed-form window meets the landing range (bisection between 0 and `top.x`),
    /// then one evaluation by the core; `None` when it refuses.
    fn reach_bottom_by_closed_forms(
        &mut self,
        point: &GridPoint,
        top: Boundary,
        next: [f64; 2],
        step: f64,
    ) -> Option<f64> {
        let landing = |x: f64| closed_form_landing(point, x, next, step);
        landing(top.x)?;
        let lands = |x: f64, _: &()| landing(x).map(|_| ());
        let (good, ()) = last_admitted((top.x, ()), 0.0, |good, bad| good - bad <= 1e-12 * good, lands);
        let [lo, hi] = landing(good)?;
        let u = top.u.clamp(lo, hi);
        self.check(point, good, u).ok().map(|()| good)
    }

    /// An admitted u at `x` landing in `next` from `step` away, trying `hint` first.
    fn landing_u(&mut self, point: &GridPoint, x: f64, next: [f64; 2], step: f64, hint: f64) -> Option<f64> {
        let [wlo, whi] = point.acceleration_window(x)?;
        let lo = ((next[0] - x) / (2.0 * step)).max(wlo);
        let hi = ((next[1] - x) / (2.0 * step)).min(whi);
        if lo > hi {
            return None;
        }
        let candidates = [hint, lo, hi, 0.0]
            .into_iter()
            .chain((1..4).map(|k| lo + (hi - lo) * k as f64 / 4.0));
        for u in candidates {
            let u = u.clamp(lo, hi);
            if self.check(point, x, u).is_ok() {
                return Some(u);
            }
        }
        None
    }

    /// The smallest x that lands in `next` by bisection on x between 0 and `top.x`,
    /// each test a search for a landing u ([`Self::landing_u`]).
    fn reach_bottom_by_intervals(&mut self, point: &GridPoint, top: Boundary, next: [f64; 2], step: f64) -> f64 {
        if self.landing_u(point, 0.0, next, step, top.u).is_some() {
            return 0.0;
        }
        // The bottom only narrows the set (slower, never unsafe) and the forward pass
        // keeps to the top: 1e-2 is enough.
        let lands = |x: f64, &u: &f64| self.landing_u(point, x, next, step, u);
        last_admitted((top.x, top.u), 0.0, |good, bad| good - bad <= 1e-2 * good, lands).0
    }
}
