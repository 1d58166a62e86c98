//! The admissible set of one grid point (docs/SPEC.md section 15.2): which
//! `(x, u) = (s-dot^2, s-ddot)` the core accepts there, by evaluating the pose itself.

use serde::{Deserialize, Serialize};

use super::path::PathPoint;
use super::verdict::evaluate;
use super::PlanLimits;
use crate::evaluation::PoseEvaluator;
use crate::pose::{norm3, PoseInput};
use crate::tension::{Constraint, Infeasibility, TensionDistribution};
use crate::trajectory::TrajectoryWarmStart;
use crate::vec3::dot;

/// What keeps a pose of the plan from being faster: the limit that fails just beyond it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Limit {
    /// `|v| <= v_max`.
    SpeedMax,
    /// `|a| <= a_max`.
    AccelerationMax,
    /// The jerk bound `jerk_max` (docs/SPEC.md section 15.7).
    JerkMax,
    /// `Omega_d >= omega_min`.
    Margin,
    /// A cable bound of the distribution at P (docs/SPEC.md section 3).
    Cable {
        /// The constraint that closes the feasible interval.
        constraint: Constraint,
    },
    /// The index is undefined: Q, the midline point at P's height, is infeasible.
    Unstable,
    /// The tension solver did not converge (counted as a failure, never as a pass).
    Solver,
    /// A corner of a polyline: the end-effector stops there.
    Corner,
    /// The speed asked at the end of the path.
    EndSpeed,
}

impl std::fmt::Display for Limit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Limit::SpeedMax => write!(f, "v_max"),
            Limit::AccelerationMax => write!(f, "a_max"),
            Limit::JerkMax => write!(f, "jerk_max"),
            Limit::Margin => write!(f, "Omega_d >= omega_min"),
            Limit::Cable { constraint } => write!(f, "{constraint}"),
            Limit::Unstable => write!(f, "stability (Q infeasible)"),
            Limit::Solver => write!(f, "solver did not converge"),
            Limit::Corner => write!(f, "corner"),
            Limit::EndSpeed => write!(f, "end speed"),
        }
    }
}

/// One grid point with what its evaluations share: the path geometry, Q's distribution
/// (it depends on the height only) and the limits.
pub(crate) struct GridPoint<'a> {
    pub point: PathPoint,
    context: &'a PoseEvaluator,
    midline: Result<TensionDistribution, Infeasibility>,
    limits: &'a PlanLimits,
    /// `|P'|^2`.
    tangent_squared: f64,
    /// Local shrink factor of the admissible set (verification, section 15.4): a pair
    /// is admitted only if it and `(x, u) / shrink` both are.
    pub shrink: f64,
    /// Times the set was shrunk.
    pub shrunk: u32,
    /// The path between this point and the next, as the plan's check samples it,
    /// with each sample's distance from this point: `|v| <= v_max` and `|a| <= a_max`
    /// are closed forms, kept on the whole interval (`x` grows by `2 u ds`).
    pub interval: Vec<(f64, PathPoint)>,
    /// Q at each sample of `interval`, for [`Self::check_interval`].
    pub interval_midlines: Vec<Result<TensionDistribution, Infeasibility>>,
    /// The verdict at rest, `(x, u) = (0, 0)`, with P's forces there when P is
    /// feasible, once [`Self::remember_rest`] has it: the searches ask for rest
    /// again and again (every shrink factor gives the same pose).
    rest: Option<(Verdict, Option<[f64; 4]>)>,
    /// The parts of the closed forms at each sample of `interval` that depend on
    /// neither x nor u, for [`Self::closed_form_window`].
    interval_forms: Vec<SampleForms>,
}

/// The closed forms of a check pose `ds` past its grid point, reached with `(x, u)`
/// (velocity `t sqrt(x + 2 u ds)`, acceleration `(t + 2 ds c) u + c x`): the parts that
/// depend on neither x nor u.
#[derive(Debug, Clone, Copy)]
struct SampleForms {
    ds: f64,
    /// `|t + 2 ds c|^2`.
    slope_squared: f64,
    /// `(t + 2 ds c) . c`.
    slope_curvature: f64,
    /// `|c|^2`.
    curvature_squared: f64,
    /// `v_max^2 / |t|^2`.
    speed_bound: f64,
}

impl SampleForms {
    fn new(ds: f64, point: &PathPoint, v_max: f64) -> Self {
        let (t, c) = (&point.tangent, &point.curvature);
        let slope: [f64; 3] = std::array::from_fn(|k| t[k] + 2.0 * ds * c[k]);
        SampleForms {
            ds,
            slope_squared: dot(&slope, &slope),
            slope_curvature: dot(&slope, c),
            curvature_squared: dot(c, c),
            speed_bound: v_max * v_max / dot(t, t),
        }
    }
}

/// The outcome of one pose: admitted, or the limit that fails.
pub(crate) type Verdict = Result<(), Limit>;

impl<'a> GridPoint<'a> {
    /// Prepares point `point`, solving Q once; `Err` when the core refuses the position
    /// (under a pulley, rank-deficient).
    pub fn new(
        context: &'a PoseEvaluator,
        limits: &'a PlanLimits,
        point: PathPoint,
        warm: Option<&[f64; 4]>,
    ) -> Result<Self, crate::InputError> {
        let midline = context.midline_at(point.position[2], warm)?;
        Ok(GridPoint {
            point,
            context,
            midline,
            limits,
            tangent_squared: dot(&point.tangent, &point.tangent),
            shrink: 1.0,
            shrunk: 0,
            interval: Vec::new(),
            interval_midlines: Vec::new(),
            rest: None,
            interval_forms: Vec::new(),
        })
    }

    /// Q's horizontal forces, the warm start of the next point's Q.
    pub fn midline_forces(&self) -> Option<[f64; 4]> {
        self.midline.as_ref().ok().map(TensionDistribution::horizontal_forces)
    }

    /// The largest x that `v_max` allows: `|P'|^2 x <= v_max^2`.
    pub fn speed_bound(&self) -> f64 {
        self.limits.v_max * self.limits.v_max / self.tangent_squared
    }

    /// The u-window of `|P' u + P'' x| <= a_max` at `x` (a quadratic in u), `None` when
    /// the normal part alone exceeds a_max.
    pub fn acceleration_window(&self, x: f64) -> Option<[f64; 2]> {
        let (t, c) = (&self.point.tangent, &self.point.curvature);
        // |t|^2 u^2 + 2 (t.c) x u + |c|^2 x^2 - a_max^2 <= 0.
        let a = self.tangent_squared;
        let b = dot(t, c) * x;
        let rest = dot(c, c) * x * x - self.limits.a_max * self.limits.a_max;
        let discriminant = b * b - a * rest;
        if discriminant < 0.0 {
            return None;
        }
        let root = discriminant.sqrt();
        Some([(-b - root) / a, (-b + root) / a])
    }

    /// The u that the closed forms of [`Self::check`] admit at `x`: `|a| <= a_max` here
    /// and at each check pose (`|(t + 2 ds c) u + c x| <= a_max`, a quadratic in u),
    /// `|v| <= v_max` at each check pose (`u <= (v_max^2 / |t|^2 - x) / (2 ds)`), with the
    /// shrink factor; `None` when they admit none. A superset of the admitted u.
    pub fn closed_form_window(&self, x: f64) -> Option<[f64; 2]> {
        let window = self.closed_form_window_unshrunk(x)?;
        if self.shrink >= 1.0 {
            return Some(window);
        }
        let [lo, hi] = self.closed_form_window_unshrunk(x / self.shrink)?;
        let (lo, hi) = (window[0].max(lo * self.shrink), window[1].min(hi * self.shrink));
        (lo <= hi).then_some([lo, hi])
    }

    fn closed_form_window_unshrunk(&self, x: f64) -> Option<[f64; 2]> {
        let limits = self.limits;
        if x < 0.0 || self.tangent_squared * x > limits.v_max * limits.v_max {
            return None;
        }
        let [mut lo, mut hi] = self.acceleration_window(x)?;
        for form in &self.interval_forms {
            let a = form.slope_squared;
            let b = form.slope_curvature * x;
            let rest = form.curvature_squared * x * x - limits.a_max * limits.a_max;
            let discriminant = b * b - a * rest;
            if discriminant < 0.0 || a <= 0.0 {
                return None;
            }
            let root = discriminant.sqrt();
            lo = lo.max((-b - root) / a);
            hi = hi.min((-b + root) / a);
            hi = hi.min((form.speed_bound - x) / (2.0 * form.ds));
        }
        // A hair inside, so that the closed forms' rounding never refuses the ends.
        let margin = 1e-9 * (hi - lo).abs().max(1e-300);
        (lo <= hi).then_some([lo + margin.min(0.5 * (hi - lo)), hi - margin.min(0.5 * (hi - lo))])
    }

    /// The pose at `(x, u)`: `v = P' sqrt(x)`, `a = P' u + P'' x`.
    pub fn pose(&self, x: f64, u: f64) -> PoseInput {
        pose_at(&self.point, x, u)
    }

    /// Whether `(x, u)` is admissible (with the shrink factor), and if not which limit
    /// fails. `warm` is the horizontal forces at a nearby P (`None`: a cold start),
    /// updated when P is solved.
    pub fn check(&self, x: f64, u: f64, warm: &mut Option<[f64; 4]>) -> Verdict {
        self.check_unshrunk(x, u, warm)?;
        if self.shrink < 1.0 {
            self.check_unshrunk(x / self.shrink, u / self.shrink, warm)?;
        }
        Ok(())
    }

    /// Keeps the verdict at rest (from [`Self::check`] at `(0, 0)`) and `warm` as it
    /// left it, P's forces when P was feasible: later checks at rest give both back
    /// without solving again.
    pub fn remember_rest(&mut self, verdict: Verdict, warm: Option<[f64; 4]>) {
        self.rest = Some((verdict, warm.filter(|_| feasible_at_p(verdict))));
    }

    /// Sets the samples of the interval to the next point, solving Q at each.
    pub fn set_interval(&mut self, interval: Vec<(f64, PathPoint)>) -> Result<(), crate::InputError> {
        // Equally spaced heights: each Q starts from the forces the last ones predict.
        let mut along = TrajectoryWarmStart::default();
        along.record_midline(self.midline_forces());
        self.interval_midlines = Vec::with_capacity(interval.len());
        for (_, point) in &interval {
            let midline = self
                .context
                .midline_at(point.position[2], along.midline_start().as_ref())?;
            along.record_midline(midline.as_ref().ok().map(TensionDistribution::horizontal_forces));
            self.interval_midlines.push(midline);
        }
        let v_max = self.limits.v_max;
        self.interval_forms = interval
            .iter()
            .map(|(ds, point)| SampleForms::new(*ds, point, v_max))
            .collect();
        self.interval = interval;
        Ok(())
    }

    /// The core's verdict on the poses between this point and the next when the plan
    /// leaves here with `(x, u)`: `x + 2 u ds` and `u` at each sample (docs/SPEC.md
    /// section 15.4).
    /// `evaluations` counts the poses evaluated.
    /// The poses are equally spaced samples of one motion: each starts from the forces
    /// the last ones predict ([`TrajectoryWarmStart::effector_start`], docs/SPEC.md
    /// section 10.5), the first from `warm`.
    pub fn check_interval(&self, x: f64, u: f64, warm: &mut Option<[f64; 4]>, evaluations: &mut usize) -> Verdict {
        let mut along = TrajectoryWarmStart {
            effector: *warm,
            ..TrajectoryWarmStart::default()
        };
        for ((ds, point), midline) in self.interval.iter().zip(&self.interval_midlines) {
            let pose = pose_at(point, (x + 2.0 * u * ds).max(0.0), u);
            *evaluations += 1;
            let mut start = along.effector_start();
            let verdict = evaluate(self.context, &pose, midline, self.limits.omega_min, &mut start);
            let solved = start.filter(|_| feasible_at_p(verdict));
            along.record_effector(solved);
            *warm = solved.or(*warm);
            verdict?;
        }
        Ok(())
    }

    fn check_unshrunk(&self, x: f64, u: f64, warm: &mut Option<[f64; 4]>) -> Verdict {
        let limits = self.limits;
        if x < 0.0 || self.tangent_squared * x > limits.v_max * limits.v_max * (1.0 + 1e-12) {
            return Err(Limit::SpeedMax);
        }
        let pose = self.pose(x, u);
        if norm3(pose.acceleration) > limits.a_max * (1.0 + 1e-12) {
            return Err(Limit::AccelerationMax);
        }
        for (ds, point) in &self.interval {
            let later = pose_at(point, x + 2.0 * u * ds, u);
            if norm3(later.acceleration) > limits.a_max * (1.0 + 1e-12) {
                return Err(Limit::AccelerationMax);
            }
            if norm3(later.velocity) > limits.v_max * (1.0 + 1e-12) {
                return Err(Limit::SpeedMax);
            }
        }
        if let (true, Some((verdict, forces))) = (x == 0.0 && u == 0.0, self.rest) {
            *warm = forces.or(*warm);
            return verdict;
        }
        evaluate(self.context, &pose, &self.midline, limits.omega_min, warm)
    }
}

/// True when a verdict says that P has a feasible distribution (the evaluation then
/// left P's forces as the warm start).
fn feasible_at_p(verdict: Verdict) -> bool {
    matches!(verdict, Ok(()) | Err(Limit::Margin | Limit::Unstable))
}

/// The pose at `(x, u)` of a path point.
pub(crate) fn pose_at(point: &PathPoint, x: f64, u: f64) -> PoseInput {
    let speed = x.max(0.0).sqrt();
    let (t, c) = (point.tangent, point.curvature);
    PoseInput {
        position: point.position,
        velocity: t.map(|t| t * speed),
        acceleration: std::array::from_fn(|k| t[k] * u + c[k] * x),
        external_force: [0.0; 3],
    }
}
