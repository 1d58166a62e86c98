//! The inequality constraints of docs/SPEC.md section 3, cable by cable.

use num_dual::Dual64;
use serde::{Deserialize, Serialize};

use super::SolveError;
use crate::cable::{catenary_end_derivatives, catenary_sag, CableSpan, CableState};
use crate::elastic::{force_curve, CableMaterial};
use crate::robot::RobotSpec;

/// A constraint that can close the feasible interval. Cable indices are 0-based;
/// messages number cables from 1 as the paper does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Constraint {
    /// `T_P,i >= T_min`.
    TensionMin {
        /// The cable (0-based).
        cable: usize,
    },
    /// `T_B,i <= T_max`.
    TensionMax {
        /// The cable (0-based).
        cable: usize,
    },
    /// `d_i / l_i <= r_max` (catenary only).
    SagRatio {
        /// The cable (0-based).
        cable: usize,
    },
    /// No distribution with positive horizontal forces balances the load at all.
    Equilibrium,
}

impl std::fmt::Display for Constraint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Constraint::TensionMin { cable } => write!(f, "T_min on cable {}", cable + 1),
            Constraint::TensionMax { cable } => write!(f, "T_max on cable {}", cable + 1),
            Constraint::SagRatio { cable } => write!(f, "sag ratio r_max on cable {}", cable + 1),
            Constraint::Equilibrium => write!(f, "equilibrium (no positive cable forces hold the load)"),
        }
    }
}

impl Constraint {
    /// The cable this constraint belongs to, if any.
    pub fn cable(&self) -> Option<usize> {
        match *self {
            Constraint::TensionMin { cable } | Constraint::TensionMax { cable } | Constraint::SagRatio { cable } => {
                Some(cable)
            }
            Constraint::Equilibrium => None,
        }
    }
}

/// The range of horizontal force one catenary may carry: `lower <= H <= upper`.
///
/// Every bound of docs/SPEC.md section 3 depends on its own cable's H only, and on
/// the taut branch (H at least where `dT/dH = 0`, section 10.3) the sag falls and both
/// end tensions grow with H, so the three constraints of a cable reduce to this
/// interval.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ForceRange {
    pub lower: f64,
    pub lower_constraint: Constraint,
    pub upper: f64,
    pub upper_constraint: Constraint,
}

/// The cable data the bounds need.
pub(crate) struct Limits {
    pub material: CableMaterial,
    pub tension_min: f64,
    pub tension_max: f64,
    pub sag_ratio_max: f64,
}

impl Limits {
    /// True when every cable keeps `T_P >= T_min`, `T_B <= T_max` and
    /// `d/l <= r_max`, each to the relative `tolerance`.
    pub fn keeps_bounds(&self, cables: &[CableState; 4], tolerance: f64) -> bool {
        cables.iter().all(|c| {
            c.tension_effector >= self.tension_min * (1.0 - tolerance)
                && c.tension_pulley <= self.tension_max * (1.0 + tolerance)
                && c.sag_ratio <= self.sag_ratio_max * (1.0 + tolerance)
        })
    }

    /// The admissible H of one catenary; `Ok(Err)` with both constraints when the
    /// cable alone cannot satisfy them (for example the sag limit needs more than
    /// T_max); `Err` when a root search did not converge.
    pub fn catenary_range(
        &self,
        cable: usize,
        span: &CableSpan,
    ) -> Result<Result<ForceRange, [Constraint; 2]>, SolveError> {
        let k = span.chord_slope();
        let weight = self.material.weight;
        // T_P, T_B and the sag ratio excess, each with its slope in H. For the
        // inextensible catenary T_B = T_P + w c (docs/SPEC.md section 2) has the slope of T_P.
        let rise_weight = weight * span.vertical;
        let elastic = self.material.elastic_stiffness().is_some();
        let curve = |h: f64| force_curve(&self.material, span, h, cable).ok();
        let tension = |h: f64| {
            if elastic {
                curve(h).map_or((f64::NAN, f64::NAN), |c| (c.tension_effector[0], c.tension_effector[1]))
            } else {
                let ([value, slope, _], _) = catenary_end_derivatives(span, weight, h);
                (value, slope)
            }
        };
        let pulley_tension = |h: f64| {
            if elastic {
                curve(h).map_or((f64::NAN, f64::NAN), |c| (c.tension_pulley[0], c.tension_pulley[1]))
            } else {
                let (value, slope) = tension(h);
                (value + rise_weight, slope)
            }
        };
        let sag_excess = |h: f64| {
            if elastic {
                curve(h).map_or((f64::NAN, f64::NAN), |c| {
                    let [sag, slope] = c.sag(&self.material, span, h);
                    (self.sag_ratio_max - sag / span.horizontal, -slope / span.horizontal)
                })
            } else {
                let excess = -(catenary_sag(span, weight, Dual64::from_re(h).derivative()) * (1.0 / span.horizontal)
                    - self.sag_ratio_max);
                (excess.re, excess.eps)
            }
        };
        // Sag limit: d(H)/l = r_max; the parabolic estimate w l sqrt(1+k^2)/(8 r_max)
        // starts Newton within a few percent.
        let guess = weight * span.horizontal * (1.0 + k * k).sqrt() / (8.0 * self.sag_ratio_max);
        let sag_force = increasing_root(&sag_excess, guess, 0.0)?;
        // Deep sags: below some H the cable's own weight makes both tensions grow
        // again as H falls (the slack branch). The range keeps to the taut branch,
        // H >= H*, where dT/dH >= 0 (docs/SPEC.md section 10.3), so that every bound
        // stays monotone in H. H* is that of the inextensible catenary: stretch moves it
        // little for a cable stiff enough to be taut (an approximation for elastic
        // cables, docs/SPEC.md section 12).
        let slope_at_sag = catenary_end_derivatives(span, weight, sag_force).0[1];
        let taut_from = if slope_at_sag < 0.0 {
            increasing_root(
                &|h| {
                    let ([_, slope, curvature], _) = catenary_end_derivatives(span, weight, h);
                    (slope, curvature)
                },
                2.0 * sag_force,
                sag_force,
            )?
        } else {
            sag_force
        };
        let mut range = ForceRange {
            lower: taut_from,
            lower_constraint: Constraint::SagRatio { cable },
            upper: f64::INFINITY,
            upper_constraint: Constraint::TensionMax { cable },
        };
        if tension(range.lower).0 < self.tension_min {
            range.lower = increasing_root(
                &|h| {
                    let (value, slope) = tension(h);
                    (value - self.tension_min, slope)
                },
                self.tension_min,
                taut_from,
            )?;
            range.lower_constraint = Constraint::TensionMin { cable };
        }
        if pulley_tension(range.lower).0 > self.tension_max {
            return Ok(Err([range.lower_constraint, range.upper_constraint]));
        }
        range.upper = increasing_root(
            &|h| {
                let (value, slope) = pulley_tension(h);
                (value - self.tension_max, slope)
            },
            self.tension_max / (1.0 + k * k).sqrt(),
            range.lower,
        )?;
        Ok(Ok(range))
    }
}

/// The root of an increasing function of H > 0 given as `(value, derivative)`, by
/// Newton safeguarded with a bracket: bisection inside it, doubling above it while
/// no positive value has been seen. `floor` is a point where the function is known
/// to be negative (or 0 when none is known); the root lies above it, and above a
/// guess where the function cannot be evaluated (NaN) at all. Stops when the
/// Newton step or the bracket is below 1e-14 of H; past the iteration cap (which
/// allows about 1000 doublings and 100 bisections, the whole range of double
/// precision) it reports non-convergence.
fn increasing_root(f: &dyn Fn(f64) -> (f64, f64), guess: f64, floor: f64) -> Result<f64, SolveError> {
    const ITERATIONS: u32 = 1200;
    let (mut lo, mut hi) = (floor, f64::INFINITY);
    let mut h = guess.max(floor);
    if !(h > 0.0 && h.is_finite()) {
        h = f64::MIN_POSITIVE.max(floor);
    }
    let mut evaluated = false;
    for _ in 0..ITERATIONS {
        let (value, slope) = f(h);
        if value == 0.0 {
            return Ok(h);
        }
        if value > 0.0 {
            hi = h;
        } else if value < 0.0 {
            lo = h;
        } else if !evaluated {
            // NaN before any number: the guess is an H so small that the heavy
            // cable's shape overflows (it grows as e^(w l / 2H); the parabolic guess
            // of a deep sag limit lands there). The root lies above: double.
            (lo, h) = (h, 2.0 * h);
            continue;
        } else {
            // NaN: H is past where the formulas can be evaluated.
            break;
        }
        evaluated = true;
        let mut next = h - value / slope;
        if !(next > lo && next < hi) {
            next = if hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                2.0 * h.max(f64::MIN_POSITIVE)
            };
        }
        if !next.is_finite() {
            break;
        }
        if (next - h).abs() <= 1e-14 * h || (hi.is_finite() && hi - lo <= 1e-15 * hi) {
            return Ok(next);
        }
        h = next;
    }
    Err(SolveError::not_converged(
        "force range of one cable (sag or tension bound)",
        ITERATIONS,
        f64::INFINITY,
    ))
}
/// How close one cable is to the bounds of docs/SPEC.md section 3, as ratios that are
/// 1 at the bound and above 1 beyond it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BoundRatios {
    /// `T_B / T_max` (the tension at the upper end over its bound).
    pub tension_max: f64,
    /// `T_min / T_P` (the bound over the tension at the lower end).
    pub tension_min: f64,
    /// `(d/l) / r_max`.
    pub sag_ratio: f64,
}

/// Which bound a [`BoundRatios`] is closest to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Bound {
    /// `T_B <= T_max`.
    TensionMax,
    /// `T_P >= T_min`.
    TensionMin,
    /// `d/l <= r_max`.
    SagRatio,
}

impl BoundRatios {
    /// A cable of the robot: `T_B / T_max`, `T_min / T_P`, `(d/l) / r_max`.
    pub fn of_robot_cable(spec: &RobotSpec, cable: &CableState) -> Self {
        BoundRatios {
            tension_max: cable.tension_pulley / spec.tension_max,
            tension_min: spec.tension_min / cable.tension_effector,
            sag_ratio: cable.sag_ratio / spec.sag_ratio_max,
        }
    }

    /// A cable on its own (the single-cable calculator, docs/SPEC.md section 7), either
    /// end of which may be the higher: of its two end tensions, the larger over `T_max`
    /// and `T_min` over the smaller; `(d/l) / r_max`.
    pub fn of_free_cable(spec: &RobotSpec, end_tensions: [f64; 2], sag_ratio: f64) -> Self {
        // A comparison, not f64::max: a tension that is not a number stays one.
        let [a, b] = end_tensions;
        let (low, high) = if a <= b { (a, b) } else { (b, a) };
        BoundRatios {
            tension_max: high / spec.tension_max,
            tension_min: spec.tension_min / low,
            sag_ratio: sag_ratio / spec.sag_ratio_max,
        }
    }

    /// The closest bound and its ratio: the largest ratio, the first of `T_max`,
    /// `T_min`, sag ratio among equal ones.
    pub fn closest(&self) -> (Bound, f64) {
        [(Bound::TensionMin, self.tension_min), (Bound::SagRatio, self.sag_ratio)]
            .into_iter()
            .fold((Bound::TensionMax, self.tension_max), |best, next| {
                if next.1 > best.1 {
                    next
                } else {
                    best
                }
            })
    }

    /// Whether each bound holds (its ratio at most 1), in the order `T_max`, `T_min`,
    /// sag ratio; a ratio that is not a number holds no bound.
    pub fn holds(&self) -> [bool; 3] {
        [self.tension_max, self.tension_min, self.sag_ratio].map(|r| r <= 1.0)
    }

    /// Whether every bound holds.
    pub fn within(&self) -> bool {
        self.holds().iter().all(|&h| h)
    }
}

/// The cable closest to its bounds among `cables` (0-based), with its bound and ratio:
/// the largest ratio of [`BoundRatios::of_robot_cable`], the first cable among equal ones.
pub fn closest_bound(spec: &RobotSpec, cables: &[CableState; 4]) -> (usize, Bound, f64) {
    (0..4)
        .map(|i| {
            let (bound, ratio) = BoundRatios::of_robot_cable(spec, &cables[i]).closest();
            (i, bound, ratio)
        })
        .fold((0, Bound::TensionMax, f64::NEG_INFINITY), |best, next| {
            if next.2 > best.2 {
                next
            } else {
                best
            }
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{CableModel, PoseEvaluator, PoseInput, Robot};

    #[test]
    fn bound_ratios_are_one_at_each_bound_and_the_closest_is_the_largest() {
        let robot = Robot::default();
        let spec = robot.spec();
        let context = PoseEvaluator::new(robot.clone(), CableModel::Catenary).unwrap();
        let report = context.evaluate(&PoseInput::at_rest([50.0, 45.0, 10.0]), None).unwrap();
        let cables = report.distribution.unwrap().cables;
        let r = BoundRatios::of_robot_cable(spec, &cables[0]);
        assert_eq!(r.tension_max, cables[0].tension_pulley / spec.tension_max);
        assert_eq!(r.tension_min, spec.tension_min / cables[0].tension_effector);
        assert_eq!(r.sag_ratio, cables[0].sag_ratio / spec.sag_ratio_max);
        assert!(r.within());
        let (cable, bound, ratio) = closest_bound(spec, &cables);
        for c in &cables {
            let all = BoundRatios::of_robot_cable(spec, c);
            assert!(all.tension_max <= ratio && all.tension_min <= ratio && all.sag_ratio <= ratio);
        }
        assert_eq!(
            BoundRatios::of_robot_cable(spec, &cables[cable]).closest(),
            (bound, ratio)
        );
        // A free cable: at T_min, at T_max, past r_max; its ends in either order.
        let at = BoundRatios::of_free_cable(spec, [spec.tension_max, spec.tension_min], spec.sag_ratio_max);
        assert_eq!([at.tension_max, at.tension_min, at.sag_ratio], [1.0; 3]);
        assert!(at.within());
        let past = BoundRatios::of_free_cable(spec, [spec.tension_min, spec.tension_max], 2.0 * spec.sag_ratio_max);
        assert_eq!(past.closest(), (Bound::SagRatio, 2.0));
        assert!(!past.within());
        assert_eq!(past.holds(), [true, true, false]);
        assert_eq!(
            BoundRatios::of_free_cable(spec, [f64::NAN, 1.0], 0.0).holds(),
            [false, false, true]
        );
        // Ties: the first of T_max, T_min, sag ratio.
        assert_eq!(at.closest().0, Bound::TensionMax);
    }
}
