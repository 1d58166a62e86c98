//! The stability index (docs/SPEC.md section 4).
//!
//! For a pose P the index compares the weakest cable (smallest `T_P`) at P with the
//! weakest cable at Q, the midline point at P's height, and Q with M, the top of the
//! midline:
//!
//! | factor | definition |
//! |---|---|
//! | R_Th | `T_P,min / T_Q,min` |
//! | R_sh | `tan(gamma_P) / tan(gamma_Q)` (chord slopes) |
//! | R_Tv | `T_Q,min / T_M,min` |
//! | R_sv | `tan(gamma_M) / tan(gamma_Q)` |
//!
//! `Omega_s = (p1 R_Th + p2 R_sh)(q1 R_Tv + q2 R_sv)`, `f(v) = 1 - |v|^2 / v_max^2`
//! (clamped at 0) and `Omega_d = Omega_s f(v)`.

use serde::{Deserialize, Serialize};

use crate::cable::CableModel;
use crate::error::InputError;
use crate::pose::PoseInput;
use crate::robot::Robot;
use crate::tension::{solve_tensions, SolveError, SolveOptions, TensionDistribution};

/// Trajectory samples skip the lambda interval (see [`SolveOptions`]).
pub(crate) const TRAJECTORY: SolveOptions = SolveOptions { lambda_interval: false };

/// Bisection tolerance on z_M, m (docs/SPEC.md section 4: 1 mm, or 8 ulps of the
/// height where those are coarser, section 10.4).
pub const MIDLINE_TOLERANCE: f64 = 1e-3;

/// The four factors of docs/SPEC.md section 4.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct StabilityFactors {
    /// Horizontal tension factor `R_Th = T_P,min / T_Q,min`.
    pub tension_horizontal: f64,
    /// Horizontal position factor `R_sh = tan(gamma_P) / tan(gamma_Q)`.
    pub position_horizontal: f64,
    /// Vertical tension factor `R_Tv = T_Q,min / T_M,min`.
    pub tension_vertical: f64,
    /// Vertical position factor `R_sv = tan(gamma_M) / tan(gamma_Q)`.
    pub position_vertical: f64,
}

/// What the index says about itself beyond its value (docs/SPEC.md section 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct StabilityFlags {
    /// The index is defined: P and its midline point Q both have a feasible
    /// distribution (M is solved once per robot). When false, Omega_s = Omega_d = 0
    /// and the four factors are 0 by definition.
    pub stable: bool,
    /// `|v| > v_max`: f(v) was clamped at 0.
    pub speed_exceeded: bool,
    /// Omega_s or Omega_d lies outside [0, 1] (the paper's range holds only "generally").
    pub index_outside_unit: bool,
    /// The pose keeps the user's margin (docs/SPEC.md section 14.1): the index is
    /// defined, `|v| <= v_max` and `Omega_d >= omega_min`.
    pub within_margin: bool,
}

/// The stability of one pose.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Stability {
    /// The four factors (all 0 when infeasible).
    pub factors: StabilityFactors,
    /// Static index Omega_s.
    pub omega_s: f64,
    /// Velocity function f(v).
    pub velocity_factor: f64,
    /// Dynamic index `Omega_d = Omega_s f(v)`.
    pub omega_d: f64,
    /// `Omega_d - omega_min` (docs/SPEC.md section 14.1); 0 when the index is undefined.
    pub margin: f64,
    /// Index (0-based) of the weakest cable at P, when feasible.
    pub weakest_cable: Option<usize>,
    /// Flags.
    pub flags: StabilityFlags,
}

/// The weakest cable of a solved pose: its tension `T_P` and chord slope `c/l`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WeakestCable {
    /// Smallest tension at the end-effector end, N.
    pub tension: f64,
    /// That cable's chord slope `c / l`.
    pub chord_slope: f64,
}

impl WeakestCable {
    /// The weakest cable of `distribution`.
    pub fn of(distribution: &TensionDistribution) -> Self {
        let cable = distribution.cables[distribution.weakest_cable()];
        WeakestCable {
            tension: cable.tension_effector,
            chord_slope: cable.chord_slope,
        }
    }
}

/// The index of a pose at `speed` from its distribution at P and at Q and the weakest
/// cable `top` at M (docs/SPEC.md
/// section 4), with the margin of section 14.1: `margin = Omega_d - omega_min` and
/// `within_margin` when the index is defined, `|v| <= v_max` and the margin is not
/// negative. Everything is 0 (and false) but f(v) when P or Q is infeasible. Without
/// `velocity_influence`, f(v) = 1 at every speed and `speed_exceeded` is never set.
pub fn index_of(
    robot: &Robot,
    top: WeakestCable,
    effector: Option<&TensionDistribution>,
    midline: Option<&TensionDistribution>,
    speed: f64,
    velocity_influence: bool,
) -> Stability {
    let spec = robot.spec();
    let (velocity_factor, speed_exceeded) = if velocity_influence {
        velocity_factor(speed, spec.speed_max)
    } else {
        (1.0, false)
    };
    let (Some(d), Some(q)) = (effector, midline) else {
        return Stability {
            velocity_factor,
            flags: StabilityFlags {
                speed_exceeded,
                ..StabilityFlags::default()
            },
            ..Stability::default()
        };
    };
    let (p, q) = (WeakestCable::of(d), WeakestCable::of(q));
    let m = top;
    let factors = StabilityFactors {
        tension_horizontal: p.tension / q.tension,
        position_horizontal: p.chord_slope / q.chord_slope,
        tension_vertical: q.tension / m.tension,
        position_vertical: m.chord_slope / q.chord_slope,
    };
    let omega_s = static_index(&factors, robot);
    let omega_d = omega_s * velocity_factor;
    let margin = omega_d - spec.omega_min;
    let unit = 0.0..=1.0;
    Stability {
        factors,
        omega_s,
        velocity_factor,
        omega_d,
        margin,
        weakest_cable: Some(d.weakest_cable()),
        flags: StabilityFlags {
            stable: true,
            speed_exceeded,
            index_outside_unit: !unit.contains(&omega_s) || !unit.contains(&omega_d),
            within_margin: !speed_exceeded && margin >= 0.0,
        },
    }
}

/// `Omega_s = (p1 R_Th + p2 R_sh)(q1 R_Tv + q2 R_sv)`.
pub fn static_index(factors: &StabilityFactors, robot: &Robot) -> f64 {
    let w = robot.spec().weights;
    (w.p1 * factors.tension_horizontal + w.p2 * factors.position_horizontal)
        * (w.q1 * factors.tension_vertical + w.q2 * factors.position_vertical)
}

/// The velocity function `f(v) = 1 - v^2 / v_max^2`, clamped at 0; the flag is true
/// when it was clamped (`|v| > v_max`).
pub fn velocity_factor(speed: f64, speed_max: f64) -> (f64, bool) {
    let value = 1.0 - (speed / speed_max).powi(2);
    if value < 0.0 {
        (0.0, true)
    } else {
        (value, false)
    }
}

/// The highest point of the vertical midline where a static distribution is
/// feasible, by bisection below the lowest pulley (where no cable can hold the
/// end-effector up) to [`MIDLINE_TOLERANCE`], or a few ulps of the height where
/// those are coarser (docs/SPEC.md sections 4 and 10.4). A height where the solver
/// does not converge stops the search with an error rather than steering it.
pub fn highest_feasible_midline_point(robot: &Robot, model: CableModel) -> Result<f64, InputError> {
    let [xc, yc] = robot.midline();
    let feasible = |z: f64| match solve_tensions(robot, model, &PoseInput::at_rest([xc, yc, z]), None, TRAJECTORY) {
        Ok(_) => Ok(true),
        Err(SolveError::Infeasible(_)) => Ok(false),
        Err(SolveError::Input(e)) => Err(e),
        Err(e @ SolveError::NotConverged { .. }) => Err(InputError::invalid(
            "robot.midline_top",
            format!("cannot be computed: at z = {z} m the solver did not converge: {e}"),
        )),
    };
    let top = robot.lowest_pulley_height();
    let mut high = top;
    let mut drop = 1.0;
    let mut low = high - drop;
    while !feasible(low)? {
        high = low;
        drop *= 2.0;
        low = top - drop;
        if drop > 1e5 * robot.size().max(1.0) {
            return Err(InputError::invalid(
                "robot",
                "no point of the vertical midline has a feasible static distribution",
            ));
        }
    }
    let tolerance = MIDLINE_TOLERANCE.max(8.0 * f64::EPSILON * top.abs().max(low.abs()));
    // Each step halves the bracket, which starts below 1e5 robot sizes: 200 steps
    // reach any tolerance above the float spacing.
    for _ in 0..200 {
        if high - low <= tolerance {
            return Ok(low);
        }
        let middle = 0.5 * (low + high);
        if feasible(middle)? {
            low = middle;
        } else {
            high = middle;
        }
    }
    Err(InputError::invalid(
        "robot.midline_top",
        format!("the bisection for z_M did not reach {tolerance:e} m in 200 steps"),
    ))
}
