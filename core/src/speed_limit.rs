//! The speed limit at a pose (docs/SPEC.md section 14.2): the largest speed v* along a
//! direction u at which the pose stays feasible, stable, within the margin
//! `Omega_d >= omega_min` and below v_max, and the constraint that binds there.
//!
//! At speed v the end-effector at P moves with velocity `v u` and acceleration
//! `a u + v^2 kappa` (`kappa` the path's curvature vector, `|kappa| = 1/radius`, towards
//! the centre), so the load `F = m_p (a u + v^2 kappa + g e_z) - f_e` depends on v only
//! through the centripetal part. v* is the largest v such that **every** speed in
//! [0, v] is admissible: [`SCAN_INTERVALS`] equal steps over [0, v_max] find the first
//! speed that is not, and bisection on the admissibility predicate refines the step
//! that holds the change, to [`RELATIVE_TOLERANCE`]; both ends of the final bracket are
//! checked (the lower admissible, the upper not), and the lower is the answer.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::error::{finite, finite3, InputError};
use crate::evaluation::PoseEvaluator;
use crate::pose::PoseInput;
use crate::tension::{solve_tensions, Constraint, Infeasibility, SolveError, SolveOptions, TensionDistribution};
use crate::vec3::dot;

/// Equal steps of the scan over [0, v_max] (docs/SPEC.md section 14.2). A window of
/// inadmissible speeds narrower than v_max / 32 between two admissible steps can escape
/// the scan; with no curvature admissibility is monotone in v and nothing escapes.
pub const SCAN_INTERVALS: usize = 32;
/// Width of the final bracket of v*, relative to its upper end.
pub const RELATIVE_TOLERANCE: f64 = 1e-10;
/// Below this fraction of v_max a bracket counts as converged at 0 (a pose admissible at
/// rest but at no speed above it).
const ABSOLUTE_FLOOR: f64 = 1e-15;
/// Cap of the bisection (each step halves a bracket of at most v_max / 32).
const MAX_BISECTIONS: u32 = 200;

/// How the end-effector moves through P (docs/SPEC.md section 14.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Motion {
    /// Direction of motion u (any non-zero vector; normalised).
    pub direction: [f64; 3],
    /// Tangential acceleration a along u, m/s^2 (negative: braking).
    pub acceleration: f64,
    /// Curvature vector of the path kappa n, 1/m (zero for a straight line); the
    /// centripetal acceleration at speed v is `v^2 kappa n`. Its part along u, if any,
    /// is dropped (a curvature vector is normal to the path).
    pub curvature: [f64; 3],
    /// External force f_e on the end-effector, N.
    pub external_force: [f64; 3],
}

impl Motion {
    /// Straight along `direction` at constant speed, no external force.
    pub fn along(direction: [f64; 3]) -> Self {
        Motion {
            direction,
            acceleration: 0.0,
            curvature: [0.0; 3],
            external_force: [0.0; 3],
        }
    }

    /// The path a pose is on: u = v / |v|, a = a . u, kappa = (a - (a . u) u) / |v|^2
    /// (the normal acceleration is `|v|^2 kappa`), and the pose's external force.
    /// A pose at rest has no direction: an error naming `pose.velocity`.
    pub fn of_pose(pose: &PoseInput) -> Result<Self, InputError> {
        finite3("pose.velocity", pose.velocity)?;
        finite3("pose.acceleration", pose.acceleration)?;
        let u = unit("pose.velocity", pose.velocity)?;
        let speed = crate::pose::norm3(pose.velocity);
        let along = dot(&pose.acceleration, &u);
        let normal: [f64; 3] = std::array::from_fn(|i| (pose.acceleration[i] - along * u[i]) / (speed * speed));
        finite3("pose.acceleration", normal)
            .map_err(|_| InputError::invalid("pose.velocity", "too slow to give the path's curvature"))?;
        Ok(Motion {
            direction: u,
            acceleration: along,
            curvature: normal,
            external_force: pose.external_force,
        })
    }

    /// The unit direction u, checked (an error naming `direction`).
    pub fn unit_direction(&self) -> Result<[f64; 3], InputError> {
        unit("direction", self.direction)
    }

    /// The unit direction and the curvature normal to it, checked.
    fn checked(&self) -> Result<([f64; 3], [f64; 3]), InputError> {
        let u = unit("direction", self.direction)?;
        finite("accel_along", self.acceleration)?;
        finite3("curvature", self.curvature)?;
        let along = dot(&self.curvature, &u);
        Ok((u, std::array::from_fn(|i| self.curvature[i] - along * u[i])))
    }
}

/// `v / |v|`, scaled first so that neither 1e300 nor subnormal components overflow.
fn unit(field: &str, v: [f64; 3]) -> Result<[f64; 3], InputError> {
    finite3(field, v)?;
    let scale = v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if scale == 0.0 {
        return Err(InputError::invalid(field, "must not be zero (a direction of motion)"));
    }
    let scaled = v.map(|x| x / scale);
    let norm = crate::pose::norm3(scaled);
    Ok(scaled.map(|x| x / norm))
}

/// What stops the end-effector from going faster (docs/SPEC.md section 14.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", content = "constraints", rename_all = "snake_case")]
pub enum Binding {
    /// v* = v_max.
    SpeedMax,
    /// Above v*, `Omega_d < omega_min`.
    Margin,
    /// Above v*, P has no distribution within the bounds: the constraints that close it
    /// (a cable's T_min, T_max or sag limit, or the equilibrium).
    Bounds(Vec<Constraint>),
    /// The midline point Q at P's height is infeasible (the index is undefined at every
    /// speed): its binding constraints.
    Midline(Vec<Constraint>),
}

impl Binding {
    /// The binding kind as a number for the doors that carry no text (FMU, C ABI): 1
    /// v_max, 2 margin, 3 T_min, 4 T_max, 5 sag limit, 6 equilibrium (the first of
    /// [`Binding::Bounds`]), 7 the midline point Q; 0 is left for "not computed".
    pub fn code(&self) -> u8 {
        match self {
            Binding::SpeedMax => 1,
            Binding::Margin => 2,
            Binding::Bounds(c) => match c.first() {
                Some(Constraint::TensionMin { .. }) => 3,
                Some(Constraint::TensionMax { .. }) => 4,
                Some(Constraint::SagRatio { .. }) => 5,
                Some(Constraint::Equilibrium) | None => 6,
            },
            Binding::Midline(_) => 7,
        }
    }

    /// The cable (0-based) of the first binding bound, if any.
    pub fn cable(&self) -> Option<usize> {
        match self {
            Binding::Bounds(c) => c.first().and_then(Constraint::cable),
            _ => None,
        }
    }
}

impl std::fmt::Display for Binding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let list = |f: &mut std::fmt::Formatter<'_>, c: &[Constraint]| {
            c.iter().enumerate().try_for_each(|(i, c)| {
                let sep = if i > 0 { ", " } else { "" };
                write!(f, "{sep}{c}")
            })
        };
        match self {
            Binding::SpeedMax => write!(f, "v_max"),
            Binding::Margin => write!(f, "margin (Omega_d >= omega_min)"),
            Binding::Bounds(c) => list(f, c),
            Binding::Midline(c) => {
                write!(f, "midline point Q infeasible (")?;
                list(f, c)?;
                write!(f, ")")
            }
        }
    }
}

/// Why the speed limit could not be found.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SpeedLimitError {
    /// A bad input: the direction, the curvature, the pose or a load out of range.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The tension solver did not converge at one of the speeds tried.
    #[error("speed limit: at {speed} m/s the {error}")]
    NotConverged {
        /// The speed tried, m/s.
        speed: f64,
        /// The solver's error.
        error: SolveError,
    },
    /// The bisection did not reach its tolerance (docs/SPEC.md section 10.1).
    #[error("speed limit: the bisection stopped at [{low}, {high}] m/s after {MAX_BISECTIONS} steps")]
    Bisection {
        /// The admissible end, m/s.
        low: f64,
        /// The inadmissible end, m/s.
        high: f64,
    },
}

/// The speed limit at a pose (docs/SPEC.md section 14.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedLimit {
    /// v*, m/s: every speed in [0, v*] is admissible (0 when the pose is not, even at rest).
    pub speed: f64,
    /// What binds just above v* (or at rest, when `admissible_at_rest` is false).
    pub binding: Binding,
    /// Whether the pose is admissible at rest; when false `speed` is 0 and `binding`
    /// says why.
    pub admissible_at_rest: bool,
}

/// The three columns a speed limit adds to a record (`cablestab batch --speed-limit`,
/// the calculator FMU): name, unit, description.
pub const COLUMNS: [(&str, &str, &str); 3] = [
    ("speed_limit", "m/s", "Speed limit v* along the direction of motion (docs/SPEC.md 14.2)"),
    (
        "speed_limit_binding",
        "1",
        "What binds above v*: 1 v_max, 2 margin, 3 T_min, 4 T_max, 5 sag limit, 6 equilibrium, 7 midline point Q, 0 not computed",
    ),
    ("speed_limit_cable", "1", "Cable of the binding bound, 1..4 (0 when no cable binds)"),
];

impl SpeedLimit {
    /// v* at `position` for `motion` (docs/SPEC.md section 14.2), solving the midline
    /// point Q at P's height first: [`SpeedLimit::given_midline`] with no warm start.
    pub fn at(context: &PoseEvaluator, position: [f64; 3], motion: &Motion) -> Result<Self, SpeedLimitError> {
        let midline = context.midline_at(position[2], None)?;
        Self::given_midline(context, position, motion, None, &midline)
    }

    /// v* with Q already solved ([`PoseEvaluator::midline_at`]); `warm_start` is the
    /// horizontal forces at a nearby P (without one the first solve at P is the full
    /// search of docs/SPEC.md section 10.3, as for a single pose).
    pub fn given_midline(
        context: &PoseEvaluator,
        position: [f64; 3],
        motion: &Motion,
        warm_start: Option<&[f64; 4]>,
        midline: &Result<TensionDistribution, Infeasibility>,
    ) -> Result<Self, SpeedLimitError> {
        let (direction, curvature) = motion.checked()?;
        PoseInput {
            position,
            external_force: motion.external_force,
            ..PoseInput::default()
        }
        .validate_for(context.robot())?;
        let midline = match midline {
            Ok(q) => q,
            Err(why) => {
                return Ok(SpeedLimit {
                    speed: 0.0,
                    binding: Binding::Midline(why.binding.clone()),
                    admissible_at_rest: false,
                })
            }
        };
        let mut probe = Probe {
            context,
            position,
            direction,
            curvature,
            motion,
            midline,
            warm: warm_start.copied(),
            fixed: None,
        };
        probe.limit()
    }

    /// The record's three values ([`COLUMNS`]): v*, the binding code, the cable 1..4.
    pub fn values(&self) -> [f64; 3] {
        [
            self.speed,
            f64::from(self.binding.code()),
            self.binding.cable().map_or(0.0, |c| (c + 1) as f64),
        ]
    }
}

/// An acceleration out of the limits of docs/SPEC.md 10.4 in the user's words: at rest
/// it is the tangential acceleration's, at a speed the curvature's (its centripetal load).
fn load_error(error: InputError, speed: f64) -> InputError {
    if !error.field().starts_with("pose.acceleration") {
        return error;
    }
    let field = if speed == 0.0 { "accel_along" } else { "curvature" };
    InputError::invalid(field, format!("at {speed} m/s the load is out of range: {error}"))
}

/// Admissibility at one speed, with the solve at P carried from speed to speed.
struct Probe<'a> {
    context: &'a PoseEvaluator,
    position: [f64; 3],
    direction: [f64; 3],
    curvature: [f64; 3],
    motion: &'a Motion,
    midline: &'a TensionDistribution,
    warm: Option<[f64; 4]>,
    /// Without curvature the load does not depend on v: P is solved once.
    fixed: Option<Result<TensionDistribution, Infeasibility>>,
}

impl Probe<'_> {
    /// The pose at speed `v`: velocity `v u`, acceleration `a u + v^2 kappa`.
    fn pose(&self, v: f64) -> PoseInput {
        let (u, k, a) = (self.direction, self.curvature, self.motion.acceleration);
        PoseInput {
            position: self.position,
            velocity: u.map(|x| v * x),
            acceleration: std::array::from_fn(|i| a * u[i] + v * v * k[i]),
            external_force: self.motion.external_force,
        }
    }

    /// The distribution at P at speed `v`, or why there is none.
    fn solve(&mut self, v: f64) -> Result<Result<TensionDistribution, Infeasibility>, SpeedLimitError> {
        if let Some(fixed) = &self.fixed {
            return Ok(fixed.clone());
        }
        let context = self.context;
        let options = SolveOptions { lambda_interval: false };
        let options = if self.warm.is_some() {
            options
        } else {
            SolveOptions::default()
        };
        let solved = solve_tensions(
            context.robot(),
            context.model(),
            &self.pose(v),
            self.warm.as_ref(),
            options,
        );
        let solved = match solved {
            Ok(d) => {
                self.warm = Some(d.horizontal_forces());
                Ok(d)
            }
            Err(SolveError::Infeasible(why)) => Err(why),
            Err(SolveError::Input(e)) => return Err(load_error(e, v).into()),
            Err(error) => return Err(SpeedLimitError::NotConverged { speed: v, error }),
        };
        if self.curvature == [0.0; 3] {
            self.fixed = Some(solved.clone());
        }
        Ok(solved)
    }

    /// `None` when speed `v` is admissible, else what fails there.
    fn check(&mut self, v: f64) -> Result<Option<Binding>, SpeedLimitError> {
        if v > self.context.robot().spec().speed_max {
            return Ok(Some(Binding::SpeedMax));
        }
        let d = match self.solve(v)? {
            Ok(d) => d,
            Err(why) => return Ok(Some(Binding::Bounds(why.binding))),
        };
        let stability = self.context.stability_of(Some(&d), Some(self.midline), v);
        Ok((!stability.flags.within_margin).then_some(Binding::Margin))
    }

    /// The scan over [0, v_max], then the bisection of the first step that fails.
    fn limit(&mut self) -> Result<SpeedLimit, SpeedLimitError> {
        if let Some(binding) = self.check(0.0)? {
            return Ok(SpeedLimit {
                speed: 0.0,
                binding,
                admissible_at_rest: false,
            });
        }
        let v_max = self.context.robot().spec().speed_max;
        let mut low = 0.0;
        for k in 1..=SCAN_INTERVALS {
            let high = v_max * k as f64 / SCAN_INTERVALS as f64;
            if let Some(binding) = self.check(high)? {
                return self.bisect(low, high, binding);
            }
            low = high;
        }
        Ok(SpeedLimit {
            speed: v_max,
            binding: Binding::SpeedMax,
            admissible_at_rest: true,
        })
    }

    /// Bisection of `[low, high]`, `low` admissible and `high` not (failing by
    /// `binding`), until the bracket is [`RELATIVE_TOLERANCE`] of `high` (or `high` is
    /// below 1e-15 v_max, or no float lies between the ends); `low` is v*.
    fn bisect(&mut self, mut low: f64, mut high: f64, mut binding: Binding) -> Result<SpeedLimit, SpeedLimitError> {
        let floor = ABSOLUTE_FLOOR * self.context.robot().spec().speed_max;
        for _ in 0..MAX_BISECTIONS {
            let middle = low + 0.5 * (high - low);
            if high - low <= RELATIVE_TOLERANCE * high || high <= floor || middle <= low || middle >= high {
                return Ok(SpeedLimit {
                    speed: low,
                    binding,
                    admissible_at_rest: true,
                });
            }
            match self.check(middle)? {
                None => low = middle,
                Some(why) => {
                    high = middle;
                    binding = why;
                }
            }
        }
        Err(SpeedLimitError::Bisection { low, high })
    }
}
