//! The fastest safe plan along a path (docs/SPEC.md section 15): time-optimal path
//! parametrisation by reachability analysis (TOPP-RA; H. Pham and Q.-C. Pham, "A new
//! approach to time-optimal path parameterization based on reachability analysis",
//! IEEE Transactions on Robotics 34(3), 2018) on a grid along the path.
//!
//! At grid point i with path point `P(s_i)`, tangent `P'` and curvature vector `P''`,
//! a speed `s-dot` and a path acceleration `s-ddot` give `v = P' s-dot` and
//! `a = P' s-ddot + P'' s-dot^2`. With `x = s-dot^2` and `u = s-ddot`, the admissible
//! set of the point is every `(x, u)` whose pose the core accepts: feasible, stable,
//! `Omega_d >= omega_min`, `|v| <= v_max`, `|a| <= a_max`. It is found by evaluating
//! poses ([`admissible`]), never by a linearisation. The backward pass computes the
//! controllable sets `K_i = [lo_i, hi_i]` (`x_i` from which the end can be reached);
//! the forward pass takes at each point the largest admitted u that lands in the next
//! set (`x_{i+1} = x_i + 2 (s_{i+1} - s_i) u_i`). The plan is then checked between the
//! grid points and, where a pose between them fails, the sets of the two points around
//! it are shrunk and the plan made again (section 15.4). A jerk bound is a pass after
//! TOPP-RA that lowers the profile where it is exceeded (section 15.7).

pub mod admissible;
pub mod files;
mod jerk;
pub mod path;
mod sets;
mod verdict;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::error::{finite, positive, InputError};
use crate::evaluation::PoseEvaluator;
use crate::pose::{norm3, PoseInput};
use crate::trajectory::TrajectoryWarmStart;
pub use admissible::Limit;
use admissible::{pose_at, GridPoint};
pub use path::{Curve, Path, PathPoint};
use sets::{Boundary, Search};

/// Most grid points of a plan (docs/SPEC.md section 15.1): each keeps its check poses
/// with their Q, a few kB.
pub const MAX_POINTS: usize = 100_000;
/// Most rounds of shrinking after a failed check between grid points.
pub const MAX_REPAIRS: usize = 12;

/// The bounds a plan keeps (docs/SPEC.md section 15.1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanLimits {
    /// Largest speed `|v|`, m/s; at most the robot's `speed_max` (the v_max of f(v)).
    pub v_max: f64,
    /// Largest acceleration `|a|`, m/s^2.
    pub a_max: f64,
    /// Largest jerk `|da/dt|` between grid points, m/s^3 (docs/SPEC.md section 15.7);
    /// `None`: not bounded.
    pub jerk_max: Option<f64>,
    /// Least Omega_d accepted, in [0, 1).
    pub omega_min: f64,
    /// Speed at the start of the path, m/s.
    pub start_speed: f64,
    /// Speed at the end of the path, m/s.
    pub end_speed: f64,
}

impl PlanLimits {
    /// Limits for `context`'s robot: `v_max` its `speed_max`, `omega_min` its
    /// `omega_min` (the margin, docs/SPEC.md 14.1), starting and ending at rest.
    pub fn new(context: &PoseEvaluator, a_max: f64) -> Self {
        PlanLimits {
            v_max: context.robot().spec().speed_max,
            a_max,
            jerk_max: None,
            omega_min: context.robot().spec().omega_min,
            start_speed: 0.0,
            end_speed: 0.0,
        }
    }

    /// Checks every bound, naming the field (`plan.a_max`, ...).
    pub fn validate(&self, context: &PoseEvaluator) -> Result<(), InputError> {
        let speed_max = context.robot().spec().speed_max;
        positive("plan.v_max", self.v_max)?;
        if self.v_max > speed_max {
            return Err(InputError::invalid(
                "plan.v_max",
                format!(
                    "must be at most the robot's speed_max ({speed_max} m/s, the v_max of f(v)), got {} m/s",
                    self.v_max
                ),
            ));
        }
        positive("plan.a_max", self.a_max)?;
        crate::robot::at_most("plan.a_max", self.a_max, crate::robot::MAX_COORDINATE, "m/s^2")?;
        if let Some(jerk) = self.jerk_max {
            positive("plan.jerk_max", jerk)?;
        }
        finite("plan.omega_min", self.omega_min)?;
        if !(0.0..1.0).contains(&self.omega_min) {
            return Err(InputError::invalid(
                "plan.omega_min",
                format!("must be in [0, 1), got {}", self.omega_min),
            ));
        }
        for (field, speed) in [
            ("plan.start_speed", self.start_speed),
            ("plan.end_speed", self.end_speed),
        ] {
            finite(field, speed)?;
            if speed < 0.0 || speed > self.v_max {
                return Err(InputError::invalid(
                    field,
                    format!("must be in [0, v_max = {} m/s], got {speed} m/s", self.v_max),
                ));
            }
        }
        Ok(())
    }
}

/// How finely a plan is made.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanOptions {
    /// Grid points along the path, both ends included (corners of a polyline are added).
    pub points: usize,
    /// Relative tolerance of every boundary search (docs/SPEC.md section 15.3).
    pub tolerance: f64,
    /// Poses checked per grid interval after planning (at least 1: the interval's end).
    pub check_per_interval: usize,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            points: 200,
            tolerance: 1e-4,
            check_per_interval: 10,
        }
    }
}

impl PlanOptions {
    fn validate(&self) -> Result<(), InputError> {
        if !(2..=MAX_POINTS).contains(&self.points) {
            return Err(InputError::invalid(
                "plan.points",
                format!("must be between 2 and {MAX_POINTS}, got {}", self.points),
            ));
        }
        positive("plan.tolerance", self.tolerance)?;
        if self.tolerance >= 0.1 {
            return Err(InputError::invalid(
                "plan.tolerance",
                format!("must be below 0.1, got {}", self.tolerance),
            ));
        }
        if !(1..=1000).contains(&self.check_per_interval) {
            return Err(InputError::invalid(
                "plan.check_per_interval",
                format!("must be between 1 and 1000, got {}", self.check_per_interval),
            ));
        }
        Ok(())
    }
}

/// What the plan does on an interval.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// The path acceleration is the largest admitted.
    Accelerating,
    /// The speed is on the limit curve (the largest admitted at the point).
    LimitCurve,
    /// Braking for what comes: the speed is the largest from which the rest of the path
    /// can still be kept.
    Braking,
}

impl std::fmt::Display for Phase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Phase::Accelerating => "accelerating",
            Phase::LimitCurve => "limit curve",
            Phase::Braking => "braking",
        })
    }
}

/// The constraint that binds on an interval, and how.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Binding {
    /// What the plan does.
    pub phase: Phase,
    /// The limit that keeps it from being faster.
    pub limit: Limit,
}

impl std::fmt::Display for Binding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.phase, self.limit)
    }
}

/// One grid point of a plan.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GridSample {
    /// Path parameter s.
    pub s: f64,
    /// Time, s.
    pub t: f64,
    /// `x = s-dot^2`.
    pub x: f64,
    /// `u = s-ddot` on the interval that starts here (the last point: the last interval's).
    pub u: f64,
    /// Position, m.
    pub position: [f64; 3],
    /// Speed `|v|`, m/s.
    pub speed: f64,
    /// The limit curve: the largest admitted speed at this point, m/s.
    pub speed_limit: f64,
    /// What binds on the interval that starts here (the last point: the end).
    pub binding: Binding,
}

/// A plan: the grid with its speeds and times.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    path: Path,
    /// The grid points.
    pub grid: Vec<GridSample>,
    /// Duration, s.
    pub duration: f64,
    /// Poses the core evaluated.
    pub evaluations: usize,
    /// Rounds of shrinking after a failed check between grid points.
    pub repairs: usize,
    /// What the jerk bound did, when one was given.
    pub jerk: Option<JerkReport>,
}

/// What the jerk bound did to a plan (docs/SPEC.md section 15.7).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JerkReport {
    /// Duration of the plan without the jerk bound, s.
    pub unbounded_duration: f64,
    /// Largest jerk of the plan without the bound, m/s^3.
    pub unbounded_jerk: f64,
    /// Largest jerk of the plan, m/s^3 (at most `jerk_max`).
    pub largest_jerk: f64,
    /// Rounds of lowering the profile (0: the bound did not bind).
    pub rounds: usize,
}

/// A run of intervals with the same binding.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// Path parameter at its start and end.
    pub s: [f64; 2],
    /// Times at its start and end, s.
    pub t: [f64; 2],
    /// Grid points at its start and end (0-based).
    pub points: [usize; 2],
    /// What binds.
    pub binding: Binding,
}

impl Plan {
    /// The path planned.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The plan's poses with their times, `per_interval` per grid interval (at
    /// `s_i + k (s_{i+1} - s_i) / per_interval`) and the end: constant u on each
    /// interval, `x` linear in s, `t` from `dt = 2 ds / (sqrt(x_a) + sqrt(x_b))`.
    pub fn poses(&self, per_interval: usize) -> Vec<(f64, PoseInput)> {
        let per_interval = per_interval.max(1);
        let mut poses = Vec::with_capacity((self.grid.len() - 1) * per_interval + 1);
        for pair in self.grid.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            for k in 0..per_interval {
                let s = a.s + (b.s - a.s) * k as f64 / per_interval as f64;
                poses.push(self.pose_within(a, s));
            }
        }
        let last = &self.grid[self.grid.len() - 1];
        let before = &self.grid[self.grid.len() - 2];
        poses.push(self.pose_within(before, last.s));
        poses
    }

    /// The pose at `s` on the interval starting at `a`.
    fn pose_within(&self, a: &GridSample, s: f64) -> (f64, PoseInput) {
        let x = (a.x + 2.0 * a.u * (s - a.s)).max(0.0);
        let denominator = a.x.sqrt() + x.sqrt();
        let t = if s == a.s {
            a.t
        } else {
            a.t + 2.0 * (s - a.s) / denominator
        };
        (t, pose_at(&self.path.at(s), x, a.u))
    }

    /// The largest jerk of the plan (docs/SPEC.md 15.7): `|a_{i+1} - a_i| / dt_i` of its
    /// grid poses, with `|a_0| / dt_0` and `|a_N| / dt_{N-1}` at a path end at rest.
    pub fn largest_jerk(&self) -> f64 {
        let path: Vec<PathPoint> = self.grid.iter().map(|g| self.path.at(g.s)).collect();
        let s: Vec<f64> = self.grid.iter().map(|g| g.s).collect();
        let x: Vec<f64> = self.grid.iter().map(|g| g.x).collect();
        let u: Vec<f64> = self.grid.iter().map(|g| g.u).collect();
        let at_rest = [x[0] == 0.0, x[x.len() - 1] == 0.0];
        jerk::largest(&path, &s, &x, &u, at_rest)
    }

    /// The runs of intervals with the same binding.
    pub fn segments(&self) -> Vec<Segment> {
        let mut segments: Vec<Segment> = Vec::new();
        for (i, pair) in self.grid.windows(2).enumerate() {
            let (a, b) = (&pair[0], &pair[1]);
            match segments.last_mut() {
                Some(last) if last.binding == a.binding => {
                    last.s[1] = b.s;
                    last.t[1] = b.t;
                    last.points[1] = i + 1;
                }
                _ => segments.push(Segment {
                    s: [a.s, b.s],
                    t: [a.t, b.t],
                    points: [i, i + 1],
                    binding: a.binding,
                }),
            }
        }
        segments
    }
}

/// Why no plan was made.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanError {
    /// A bad input, naming its field.
    #[error(transparent)]
    Input(#[from] InputError),
    /// A point of the path that fails even at rest.
    #[error("path point {point} of {points} (s = {s:.6}, at ({:.6}, {:.6}, {:.6}) m) fails at rest and at every speed tried: {limit}", position[0], position[1], position[2])]
    AtRest {
        /// The point (1-based).
        point: usize,
        /// Grid points.
        points: usize,
        /// Its path parameter.
        s: f64,
        /// Its position, m.
        position: [f64; 3],
        /// Why.
        limit: Limit,
    },
    /// The core refuses a point of the path itself (for example under a pulley).
    #[error("path point {point} of {points} (s = {s:.6}, at ({:.6}, {:.6}, {:.6}) m): {reason}", position[0], position[1], position[2])]
    PointRefused {
        /// The point (1-based).
        point: usize,
        /// Grid points.
        points: usize,
        /// Its path parameter.
        s: f64,
        /// Its position, m.
        position: [f64; 3],
        /// The core's message.
        reason: String,
    },
    /// The start speed is outside the speeds from which the path can be kept.
    #[error("plan.start_speed: {speed} m/s is outside [{:.6}, {:.6}] m/s, the speeds from which the path can be kept", allowed[0], allowed[1])]
    StartSpeed {
        /// The speed asked, m/s.
        speed: f64,
        /// The allowed range, m/s.
        allowed: [f64; 2],
    },
    /// The end speed is above the limit curve at the end.
    #[error("plan.end_speed: {speed} m/s is above the speed limit at the end of the path ({allowed:.6} m/s, {limit})")]
    EndSpeed {
        /// The speed asked, m/s.
        speed: f64,
        /// The largest admitted, m/s.
        allowed: f64,
        /// What limits it.
        limit: Limit,
    },
    /// No admitted pair of a point reaches the next point's controllable set.
    #[error("path point {point}: no admitted speed and acceleration reach the rest of the path ({limit})")]
    Unreachable {
        /// The point (1-based).
        point: usize,
        /// The limit found.
        limit: Limit,
    },
    /// The plan could not leave rest.
    #[error("path point {point}: the plan cannot leave rest ({limit})")]
    Stalled {
        /// The point (1-based).
        point: usize,
        /// What holds it.
        limit: Limit,
    },
    /// The jerk pass did not bring every jerk within `jerk_max`.
    #[error("plan.jerk_max: the jerk could not be brought within {jerk_max} m/s^3 after {rounds} rounds of slowing down; use a larger jerk_max or fewer points")]
    JerkNotConverged {
        /// The bound asked, m/s^3.
        jerk_max: f64,
        /// Rounds taken.
        rounds: usize,
    },
    /// The slower profile the jerk bound needs is refused by the core at a point.
    #[error(
        "plan.jerk_max: slowing down to keep the jerk within {jerk_max} m/s^3 makes path point {point} fail ({limit})"
    )]
    JerkRefused {
        /// The bound asked, m/s^3.
        jerk_max: f64,
        /// The point (1-based).
        point: usize,
        /// What fails.
        limit: Limit,
    },
    /// Poses between grid points still failed after every round of shrinking.
    #[error("between path points {point} and {}: a pose still fails ({limit}) after {MAX_REPAIRS} rounds of slowing down; use more points", point + 1)]
    NotVerified {
        /// The interval's first point (1-based).
        point: usize,
        /// What fails.
        limit: Limit,
    },
}

/// The grid: `points` equally spaced parameters, with the path's corners added.
fn grid(path: &Path, points: usize) -> Vec<f64> {
    let length = path.length();
    let mut s: Vec<f64> = (0..points).map(|k| length * k as f64 / (points - 1) as f64).collect();
    let spacing = length / (points - 1) as f64;
    for &corner in path.corners() {
        let k = s.partition_point(|&v| v < corner);
        if s[k] - corner > 1e-9 * spacing && corner - s[k - 1] > 1e-9 * spacing {
            s.insert(k, corner);
        } else if s[k] - corner <= 1e-9 * spacing {
            s[k] = corner;
        } else {
            s[k - 1] = corner;
        }
    }
    s
}

/// The fastest plan along `path` within `limits` (docs/SPEC.md section 15).
pub fn plan(
    context: &PoseEvaluator,
    path: &Path,
    limits: &PlanLimits,
    options: &PlanOptions,
) -> Result<Plan, PlanError> {
    limits.validate(context)?;
    options.validate()?;
    let parameters = grid(path, options.points);
    let corners: Vec<bool> = parameters.iter().map(|s| path.corners().contains(s)).collect();
    let mut search = Search {
        warm: None,
        evaluations: 0,
        tolerance: options.tolerance,
    };
    let (mut points, rest) = prepare(context, limits, path, &parameters, options, &mut search)?;
    let n = points.len();
    let mut curves: Vec<Option<Boundary>> = vec![None; n];
    for round in 0..=MAX_REPAIRS {
        for i in 0..n {
            if curves[i].is_none() {
                curves[i] = Some(if corners[i] {
                    Boundary {
                        x: 0.0,
                        u: 0.0,
                        limit: Limit::Corner,
                    }
                } else {
                    let hint = if i > 0 { curves[i - 1].map_or(0.0, |c| c.u) } else { 0.0 };
                    let seed = rest[i].is_ok().then_some(0.0);
                    search.limit_curve(&points[i], hint, seed).ok_or_else(|| {
                        let at = points[i].point;
                        PlanError::AtRest {
                            point: i + 1,
                            points: n,
                            s: at.s,
                            position: at.position,
                            limit: rest[i].err().unwrap_or(Limit::Solver),
                        }
                    })?
                });
            }
        }
        let curve: Vec<Boundary> = curves.iter().map(|c| c.expect("computed above")).collect();
        let sets = backward(&points, &curve, limits, &parameters, &mut search)?;
        let (mut x, mut u, mut bindings, failures) = forward(&points, &curve, &sets, limits, &parameters, &mut search)?;
        if failures.is_empty() {
            let jerk = limits
                .jerk_max
                .map(|j_max| {
                    let tops: Vec<f64> = sets.iter().map(|set| set.0[1]).collect();
                    let profile = (&mut x, &mut u, &mut bindings);
                    bound_jerk(&points, &parameters, limits, j_max, &tops, profile, &mut search)
                })
                .transpose()?;
            let mut plan = finish(path, points, &parameters, &x, &u, &curve, bindings, &search, round)?;
            plan.jerk = jerk.map(|(rounds, unbounded_duration, unbounded_jerk)| JerkReport {
                unbounded_duration,
                unbounded_jerk,
                largest_jerk: plan.largest_jerk(),
                rounds,
            });
            return Ok(plan);
        }
        if round == MAX_REPAIRS {
            let (i, limit) = failures[0];
            return Err(PlanError::NotVerified { point: i + 1, limit });
        }
        // Shrinking a point by 0.25 % first and twice as much each time keeps the plan
        // within a fraction of a percent of the grid's optimum where the check passes.
        for &(j, _) in &failures {
            let point = &mut points[j];
            point.shrink *= 1.0 - 0.0025 * f64::from(1u32 << point.shrunk.min(8));
            point.shrunk += 1;
            curves[j] = None;
        }
    }
    unreachable!("the last round returns")
}

/// Applies the jerk bound to the profile `(x, u)` (docs/SPEC.md 15.7), labelling the
/// intervals it changed; returns the rounds taken, the unbounded duration and jerk.
fn bound_jerk(
    points: &[GridPoint],
    parameters: &[f64],
    limits: &PlanLimits,
    j_max: f64,
    tops: &[f64],
    (x, u, bindings): (&mut Vec<f64>, &mut Vec<f64>, &mut Vec<Binding>),
    search: &mut Search,
) -> Result<(usize, f64, f64), PlanError> {
    let path: Vec<PathPoint> = points.iter().map(|p| p.point).collect();
    let at_rest = [limits.start_speed == 0.0, limits.end_speed == 0.0];
    let unbounded = (
        jerk::duration(parameters, x),
        jerk::largest(&path, parameters, x, u, at_rest),
    );
    let before = x.clone();
    let rounds =
        jerk::limit(points, parameters, x, u, tops, at_rest, [j_max, limits.a_max], search).map_err(|failure| {
            match failure {
                jerk::JerkFailure::NotConverged => PlanError::JerkNotConverged {
                    jerk_max: j_max,
                    rounds: jerk::MAX_ROUNDS,
                },
                jerk::JerkFailure::Refused(i, limit) => PlanError::JerkRefused {
                    jerk_max: j_max,
                    point: i + 1,
                    limit,
                },
            }
        })?;
    for i in 0..x.len() - 1 {
        if x[i] != before[i] || x[i + 1] != before[i + 1] {
            let phase = if u[i] > 0.0 {
                Phase::Accelerating
            } else {
                Phase::Braking
            };
            bindings[i] = Binding {
                phase,
                limit: Limit::JerkMax,
            };
        }
    }
    Ok((rounds, unbounded.0, unbounded.1))
}

/// The grid points with Q solved, and the verdict of each at rest.
#[allow(clippy::type_complexity)]
fn prepare<'a>(
    context: &'a PoseEvaluator,
    limits: &'a PlanLimits,
    path: &Path,
    parameters: &[f64],
    options: &PlanOptions,
    search: &mut Search,
) -> Result<(Vec<GridPoint<'a>>, Vec<Result<(), Limit>>), PlanError> {
    let mut points = Vec::with_capacity(parameters.len());
    let mut rest = Vec::with_capacity(parameters.len());
    // Q along the grid, each from the forces the last ones predict (docs/SPEC.md 10.5).
    let mut midlines = TrajectoryWarmStart::default();
    for (k, &s) in parameters.iter().enumerate() {
        let at = path.at(s);
        let fail = |limit: Limit| PlanError::AtRest {
            point: k + 1,
            points: parameters.len(),
            s,
            position: at.position,
            limit,
        };
        let refused = |e: InputError| PlanError::PointRefused {
            point: k + 1,
            points: parameters.len(),
            s,
            position: at.position,
            reason: e.to_string(),
        };
        let point = GridPoint::new(context, limits, at, midlines.midline_start().as_ref()).map_err(refused)?;
        midlines.record_midline(point.midline_forces());
        search.evaluations += 1;
        let verdict = point.check(0.0, 0.0, &mut search.warm);
        if verdict == Err(Limit::Solver) {
            // Refused by the core, or not solved: its own message says which.
            if let Err(e) = context.evaluate(&PoseInput::at_rest(at.position), None) {
                return Err(refused(e));
            }
        }
        // Q is the same at every speed: an unstable point fails at all of them.
        if verdict == Err(Limit::Unstable) || (point.midline_forces().is_none()) {
            return Err(fail(Limit::Unstable));
        }
        rest.push(verdict);
        let mut point = point;
        point.remember_rest(verdict, search.warm);
        if let Some(&next) = parameters.get(k + 1) {
            let per = options.check_per_interval;
            let interval = (1..=per)
                .map(|j| {
                    let ds = (next - s) * j as f64 / per as f64;
                    (ds, path.at(s + ds))
                })
                .collect();
            point.set_interval(interval).map_err(refused)?;
        }
        points.push(point);
    }
    Ok((points, rest))
}

/// The controllable sets `K_i`, with the binding of each top (docs/SPEC.md 15.3).
fn backward(
    points: &[GridPoint],
    curve: &[Boundary],
    limits: &PlanLimits,
    parameters: &[f64],
    search: &mut Search,
) -> Result<Vec<([f64; 2], Boundary, Binding)>, PlanError> {
    let n = points.len();
    let last = &points[n - 1];
    let end_x = limits.end_speed * limits.end_speed / norm3(last.point.tangent).powi(2);
    if end_x > curve[n - 1].x || search.admitted_u(last, end_x, &[curve[n - 1].u, 0.0]).is_none() {
        return Err(PlanError::EndSpeed {
            speed: limits.end_speed,
            allowed: curve[n - 1].x.sqrt() * norm3(last.point.tangent),
            limit: curve[n - 1].limit,
        });
    }
    let end = Boundary {
        x: end_x,
        u: 0.0,
        limit: Limit::EndSpeed,
    };
    let mut sets = vec![
        (
            [end_x, end_x],
            end,
            Binding {
                phase: Phase::LimitCurve,
                limit: Limit::EndSpeed
            }
        );
        n
    ];
    for i in (0..n - 1).rev() {
        let step = parameters[i + 1] - parameters[i];
        let next = sets[i + 1].0;
        let estimate = sets[i + 1].1.u;
        let (top, braking) =
            search
                .reach_top(&points[i], curve[i], next, step, estimate)
                .ok_or(PlanError::Unreachable {
                    point: i + 1,
                    limit: curve[i].limit,
                })?;
        // The bottoms of the next two sets, extrapolated: where this one's is looked for.
        let after = sets.get(i + 2).map_or(next[0], |set| set.0[0]);
        let hint = if after > 0.0 { 2.0 * next[0] - after } else { next[0] };
        let bottom = search.reach_bottom(&points[i], top, next, step, hint).min(top.x);
        let binding = if braking {
            Binding {
                phase: Phase::Braking,
                limit: top.limit,
            }
        } else {
            Binding {
                phase: Phase::LimitCurve,
                limit: top.limit,
            }
        };
        sets[i] = ([bottom, top.x], top, binding);
    }
    Ok(sets)
}

/// The forward pass: from the start speed, the largest admitted u landing in the next
/// set; returns x, u and the binding of each interval.
#[allow(clippy::type_complexity)]
fn forward(
    points: &[GridPoint],
    curve: &[Boundary],
    sets: &[([f64; 2], Boundary, Binding)],
    limits: &PlanLimits,
    parameters: &[f64],
    search: &mut Search,
) -> Result<(Vec<f64>, Vec<f64>, Vec<Binding>, Vec<(usize, Limit)>), PlanError> {
    let n = points.len();
    let mut failures = Vec::new();
    let tangent = norm3(points[0].point.tangent);
    let start = limits.start_speed * limits.start_speed / (tangent * tangent);
    let [lo0, hi0] = sets[0].0;
    if start > hi0 * (1.0 + 1e-12) || start < lo0 * (1.0 - 1e-12) {
        return Err(PlanError::StartSpeed {
            speed: limits.start_speed,
            allowed: [lo0.sqrt() * tangent, hi0.sqrt() * tangent],
        });
    }
    let mut x = vec![0.0; n];
    let mut u = vec![0.0; n];
    let mut bindings = vec![sets[n - 1].2; n];
    x[0] = start.min(hi0);
    for i in 0..n - 1 {
        let point = &points[i];
        let step = parameters[i + 1] - parameters[i];
        let [lo, hi] = sets[i + 1].0;
        let (land_lo, land_hi) = ((lo - x[i]) / (2.0 * step), (hi - x[i]) / (2.0 * step));
        let window = point.acceleration_window(x[i]).ok_or(PlanError::Unreachable {
            point: i + 1,
            limit: Limit::AccelerationMax,
        })?;
        // The closed forms bound the admitted u (a superset): no pose is evaluated
        // beyond them.
        let bounds = point.closed_form_window(x[i]).unwrap_or(window);
        let (bottom, top) = (land_lo.max(bounds[0]), land_hi.min(bounds[1]));
        let top_binding = if land_hi <= bounds[1] {
            sets[i + 1].2
        } else {
            Binding {
                phase: Phase::Accelerating,
                limit: Limit::AccelerationMax,
            }
        };
        let (chosen, binding) = match search_top(search, point, x[i], bottom, top, sets[i].1, u[i.saturating_sub(1)]) {
            Ok(()) => (top, top_binding),
            Err(Some((inside, limit))) => {
                let tolerance = search.tolerance * (window[1] - window[0]);
                let (chosen, limit) = search.bisect(point, |v| (x[i], v), inside, top, limit, tolerance);
                (
                    chosen,
                    Binding {
                        phase: Phase::Accelerating,
                        limit,
                    },
                )
            }
            Err(None) => {
                return Err(PlanError::Unreachable {
                    point: i + 1,
                    limit: sets[i].1.limit,
                })
            }
        };
        // The poses up to the next point must pass too: the largest u that keeps them.
        let (chosen, binding) = match point.check_interval(x[i], chosen, &mut search.warm, &mut search.evaluations) {
            Ok(()) => (chosen, binding),
            Err(limit) => {
                let keeps = |search: &mut Search, v: f64| {
                    search.evaluations += 1;
                    point.check(x[i], v, &mut search.warm).is_ok()
                        && point
                            .check_interval(x[i], v, &mut search.warm, &mut search.evaluations)
                            .is_ok()
                };
                if keeps(search, bottom) {
                    let tolerance = search.tolerance * (window[1] - window[0]);
                    let (mut good, mut bad) = (bottom, chosen);
                    while bad - good > tolerance {
                        let middle = 0.5 * (good + bad);
                        if keeps(search, middle) {
                            good = middle;
                        } else {
                            bad = middle;
                        }
                    }
                    (
                        good,
                        Binding {
                            phase: Phase::Accelerating,
                            limit,
                        },
                    )
                } else {
                    failures.push((i, limit));
                    (bottom, binding)
                }
            }
        };
        u[i] = chosen;
        bindings[i] = label(binding, x[i], curve[i], &sets[i + 1], x[i] + 2.0 * step * chosen);
        x[i + 1] = (x[i] + 2.0 * step * chosen).clamp(0.0, hi);
        if x[i] == 0.0 && x[i + 1] == 0.0 {
            return Err(PlanError::Stalled {
                point: i + 1,
                limit: binding.limit,
            });
        }
    }
    u[n - 1] = u[n - 2];
    Ok((x, u, bindings, failures))
}

/// The binding of an interval from `x` to `next_x`: on the limit curve when `x` is
/// within 1e-3 of it, braking when it lands on the top of a braking set, else what
/// the forward step found.
fn label(found: Binding, x: f64, curve: Boundary, next: &([f64; 2], Boundary, Binding), next_x: f64) -> Binding {
    if curve.limit != Limit::Corner && x >= curve.x * (1.0 - 1e-3) && x > 0.0 {
        return Binding {
            phase: Phase::LimitCurve,
            limit: curve.limit,
        };
    }
    let (set, _, binding) = next;
    if binding.phase == Phase::Braking && next_x >= set[1] * (1.0 - 1e-9) {
        return *binding;
    }
    found
}

/// `Ok` when `top` is admitted at `x`; else an admitted u in `[bottom, top]` and the
/// limit at `top`, or `None` when none was found.
fn search_top(
    search: &mut Search,
    point: &GridPoint,
    x: f64,
    bottom: f64,
    top: f64,
    set_top: Boundary,
    previous: f64,
) -> Result<(), Option<(f64, Limit)>> {
    search.evaluations += 1;
    let limit = match point.check(x, top, &mut search.warm) {
        Ok(()) => return Ok(()),
        Err(limit) => limit,
    };
    let hints = [set_top.u, previous, 0.0, bottom];
    match search.admitted_within(point, x, [bottom, top], &hints) {
        Some(u) => Err(Some((u, limit))),
        None => Err(None),
    }
}

/// The plan from the last pass.
#[allow(clippy::too_many_arguments)]
fn finish(
    path: &Path,
    points: Vec<GridPoint>,
    parameters: &[f64],
    x: &[f64],
    u: &[f64],
    curve: &[Boundary],
    bindings: Vec<Binding>,
    search: &Search,
    repairs: usize,
) -> Result<Plan, PlanError> {
    let mut t = 0.0;
    let mut grid = Vec::with_capacity(points.len());
    for (i, point) in points.iter().enumerate() {
        if i > 0 {
            let denominator = x[i - 1].sqrt() + x[i].sqrt();
            t += 2.0 * (parameters[i] - parameters[i - 1]) / denominator;
        }
        let tangent = norm3(point.point.tangent);
        grid.push(GridSample {
            s: parameters[i],
            t,
            x: x[i],
            u: u[i],
            position: point.point.position,
            speed: x[i].sqrt() * tangent,
            speed_limit: curve[i].x.sqrt() * tangent,
            binding: bindings[i],
        });
    }
    Ok(Plan {
        path: path.clone(),
        duration: t,
        grid,
        evaluations: search.evaluations,
        repairs,
        jerk: None,
    })
}

/// Why a plan's pose has no winch lengths.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("the pose at t = {time} s has no winch lengths: {reason}")]
pub struct WinchError {
    /// Time of the pose, s.
    pub time: f64,
    /// Why.
    pub reason: String,
}

impl Plan {
    /// The winch lengths `L0_1..L0_4` (unstrained, with the robot's EA; docs/SPEC.md
    /// section 12.2) of [`Self::poses`], with their times: the table a plant is fed.
    pub fn winch_lengths(
        &self,
        context: &PoseEvaluator,
        per_interval: usize,
    ) -> Result<Vec<(f64, [f64; 4])>, WinchError> {
        let mut warm = TrajectoryWarmStart::default();
        self.poses(per_interval)
            .into_iter()
            .map(|(time, pose)| {
                let fail = |reason: String| WinchError { time, reason };
                let report = context
                    .evaluate_along(&pose, &mut warm)
                    .map_err(|e| fail(e.to_string()))?;
                match (&report.real_cables, &report.real_cables_failure) {
                    (Some(cables), _) => Ok((time, cables.unstrained_lengths)),
                    (None, Some(e)) => Err(fail(e.to_string())),
                    (None, None) => Err(fail("the pose is infeasible".to_string())),
                }
            })
            .collect()
    }
}
