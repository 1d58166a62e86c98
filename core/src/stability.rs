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
use crate::elastic::ElasticError;
use crate::error::InputError;
use crate::pose::PoseInput;
use crate::real_cables::{real_cables, RealCables};
use crate::robot::Robot;
use crate::tension::{
    solve_tensions, tension_distribution, Infeasibility, SolveError, SolveOptions, TensionDistribution,
};

/// Trajectory samples skip the lambda interval (see [`SolveOptions`]).
const TRAJECTORY: SolveOptions = SolveOptions { lambda_interval: false };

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

/// Everything the core says about one pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoseReport {
    /// The pose evaluated.
    pub pose: PoseInput,
    /// The cable model used.
    pub model: CableModel,
    /// The tension distribution at P, when feasible.
    pub distribution: Option<TensionDistribution>,
    /// Why P has no distribution, when infeasible.
    pub infeasibility: Option<Infeasibility>,
    /// Why Q, the midline point at P's height, has no distribution, when infeasible
    /// (the index is then 0 even if P is feasible).
    pub midline_infeasibility: Option<Infeasibility>,
    /// The stability index.
    pub stability: Stability,
    /// Winch lengths, stretches and f_min at P (docs/SPEC.md section 12.5), when P is
    /// feasible and they could be computed.
    pub real_cables: Option<RealCables>,
    /// Why a feasible P has no real-cable outputs (a per-cable elastic solve failed);
    /// the pose record gives it as the reason (docs/SPEC.md section 11).
    #[serde(skip)]
    pub real_cables_failure: Option<ElasticError>,
}

impl PoseReport {
    /// True when P has a feasible distribution (`feasible` of docs/SPEC.md section 4).
    pub fn feasible(&self) -> bool {
        self.distribution.is_some()
    }

    /// True when the stability index is defined (`stable` of docs/SPEC.md section 4):
    /// P and its midline point Q are both feasible.
    pub fn stable(&self) -> bool {
        self.stability.flags.stable
    }

    /// The lowest natural frequency f_min with the winches locked, Hz (docs/SPEC.md
    /// section 12.4), when P is feasible and its stiffness positive definite.
    pub fn lowest_frequency(&self) -> Option<f64> {
        self.real_cables.as_ref()?.lowest_frequency
    }

    /// The largest tension of the four cables at either end, `max_i max(T_P,i, T_B,i)`,
    /// N, when P is feasible.
    pub fn largest_tension(&self) -> Option<f64> {
        let cables = &self.distribution.as_ref()?.cables;
        Some(
            cables
                .iter()
                .map(|c| c.tension_effector.max(c.tension_pulley))
                .fold(0.0, f64::max),
        )
    }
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
    fn of(distribution: &TensionDistribution) -> Self {
        let cable = distribution.cables[distribution.weakest_cable()];
        WeakestCable {
            tension: cable.tension_effector,
            chord_slope: cable.chord_slope,
        }
    }
}

/// Warm starts carried from one trajectory sample to the next: the horizontal forces
/// at P and at Q, and those of the last three samples, from which the next sample's
/// start is predicted (docs/SPEC.md section 10.5).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TrajectoryWarmStart {
    /// Horizontal forces at the previous P (the last feasible one).
    pub effector: Option<[f64; 4]>,
    /// Horizontal forces at the previous Q (the last feasible one).
    pub midline: Option<[f64; 4]>,
    /// Horizontal forces at P of the last three samples evaluated, the latest first;
    /// `None` for a sample whose P was infeasible, and before the trajectory began.
    pub effector_recent: [Option<[f64; 4]>; 3],
    /// The same at Q.
    pub midline_recent: [Option<[f64; 4]>; 3],
}

impl TrajectoryWarmStart {
    /// The start of the next P (docs/SPEC.md section 10.5): [`predicted_start`] of the
    /// recent forces at P.
    pub fn effector_start(&self) -> Option<[f64; 4]> {
        predicted_start(self.effector, &self.effector_recent)
    }

    /// The start of the next Q: [`predicted_start`] of the recent forces at Q.
    pub fn midline_start(&self) -> Option<[f64; 4]> {
        predicted_start(self.midline, &self.midline_recent)
    }

    /// Records the outcome of a sample at P (docs/SPEC.md section 10.5): its forces,
    /// `None` when infeasible or failed, which breaks the history the start is
    /// extrapolated from (the last feasible forces stay the warm start).
    pub fn record_effector(&mut self, solved: Option<[f64; 4]>) {
        record(&mut self.effector, &mut self.effector_recent, solved);
    }

    /// Forgets the samples the next start would be extrapolated from, keeping the last
    /// feasible forces as the start: for evaluations not equally spaced in time (an
    /// integrator's stages), where an extrapolation assumes they are.
    pub fn forget_history(&mut self) {
        self.effector_recent = [None; 3];
        self.midline_recent = [None; 3];
    }

    /// Records the outcome of a sample at Q, as [`Self::record_effector`] at P.
    pub fn record_midline(&mut self, solved: Option<[f64; 4]>) {
        record(&mut self.midline, &mut self.midline_recent, solved);
    }
}

fn record(last: &mut Option<[f64; 4]>, recent: &mut [Option<[f64; 4]>; 3], solved: Option<[f64; 4]>) {
    *recent = [solved, recent[0], recent[1]];
    if solved.is_some() {
        *last = solved;
    }
}

/// The Newton start for the next sample of a trajectory from the horizontal forces of
/// its last three samples `recent` (latest first) and the last feasible ones `last`
/// (docs/SPEC.md section 10.5): the quadratic extrapolation `3 H_k - 3 H_k-1 + H_k-2`
/// when the three samples were feasible in a row, else the linear `2 H_k - H_k-1` when
/// the last two were, else `last`; an extrapolation that moves any force out of
/// `(H_k / 2, 2 H_k)` is not trusted and the next lower order is tried. The start only
/// decides where Newton begins (it stops at the same tolerance); samples equally spaced
/// in time make the extrapolation exact to second order.
pub fn predicted_start(last: Option<[f64; 4]>, recent: &[Option<[f64; 4]>; 3]) -> Option<[f64; 4]> {
    let plausible = |h: [f64; 4], latest: &[f64; 4]| (0..4).all(|i| h[i] > 0.5 * latest[i] && h[i] < 2.0 * latest[i]);
    // The recent forces describe `last` only if it is the latest sample's (a caller may
    // have set `last` itself).
    let [Some(latest), before, earliest] = recent else {
        return last;
    };
    if last != Some(*latest) {
        return last;
    }
    let Some(before) = before else { return last };
    if let Some(earliest) = earliest {
        let quadratic = std::array::from_fn(|i| 3.0 * (latest[i] - before[i]) + earliest[i]);
        if plausible(quadratic, latest) {
            return Some(quadratic);
        }
    }
    let linear = std::array::from_fn(|i| 2.0 * latest[i] - before[i]);
    Some(if plausible(linear, latest) { linear } else { *latest })
}

/// A robot and cable model with the top of the midline M solved once (z_M cached).
#[derive(Debug, Clone)]
pub struct StabilityContext {
    robot: Robot,
    model: CableModel,
    midline_top: f64,
    top: WeakestCable,
    velocity_influence: bool,
}

impl StabilityContext {
    /// Prepares the index for `robot` and `model`: takes z_M from the robot, or
    /// computes it as the highest midline point with a feasible static distribution
    /// (bisection to 1 mm).
    pub fn new(robot: Robot, model: CableModel) -> Result<Self, InputError> {
        let midline_top = match robot.spec().midline_top {
            Some(z) => z,
            None => highest_feasible_midline_point(&robot, model)?,
        };
        let [xc, yc] = robot.midline();
        let top = match tension_distribution(&robot, model, &PoseInput::at_rest([xc, yc, midline_top]), None) {
            Ok(distribution) => WeakestCable::of(&distribution),
            Err(SolveError::Input(e)) => {
                return Err(InputError::invalid(
                    "robot.midline_top",
                    format!("cannot be solved: {e}"),
                ))
            }
            Err(e @ SolveError::NotConverged { .. }) => {
                return Err(InputError::invalid(
                    "robot.midline_top",
                    format!("solver did not converge: {e}"),
                ))
            }
            Err(SolveError::Infeasible(why)) => {
                return Err(InputError::invalid(
                    "robot.midline_top",
                    format!("z_M = {midline_top} m has no feasible static distribution ({why})"),
                ))
            }
        };
        Ok(StabilityContext {
            robot,
            model,
            midline_top,
            top,
            velocity_influence: true,
        })
    }

    /// The same context with the velocity function left out of every index it forms
    /// (the FMU's `velocity_influence = false`): f(v) = 1 and `Omega_d = Omega_s` at every
    /// speed, so `speed_exceeded` is never set, the margin is `Omega_s - omega_min`,
    /// `within_margin` ignores v_max and no reason speaks of the speed. Every output
    /// that reads the index (the record, the speed limit) follows.
    pub fn without_velocity_influence(self) -> Self {
        StabilityContext {
            velocity_influence: false,
            ..self
        }
    }

    /// Whether f(v) enters the index ([`Self::without_velocity_influence`]).
    pub fn velocity_influence(&self) -> bool {
        self.velocity_influence
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The cable model.
    pub fn model(&self) -> CableModel {
        self.model
    }

    /// Height z_M of the top of the midline, m.
    pub fn midline_top(&self) -> f64 {
        self.midline_top
    }

    /// The weakest cable at M.
    pub fn top(&self) -> WeakestCable {
        self.top
    }

    /// Evaluates one pose; `warm_start` is the horizontal forces at a nearby P.
    pub fn evaluate(&self, pose: &PoseInput, warm_start: Option<&[f64; 4]>) -> Result<PoseReport, InputError> {
        let mut warm = TrajectoryWarmStart {
            effector: warm_start.copied(),
            ..TrajectoryWarmStart::default()
        };
        self.evaluate_along(pose, &mut warm)
    }

    /// Evaluates one sample of a trajectory, starting P and Q from the forces predicted
    /// by the previous samples ([`TrajectoryWarmStart::effector_start`]) and updating
    /// `warm` for the next.
    pub fn evaluate_along(&self, pose: &PoseInput, warm: &mut TrajectoryWarmStart) -> Result<PoseReport, InputError> {
        // A sample that fails is recorded as infeasible: the next start then does not
        // extrapolate across it.
        let midline = pose
            .validate()
            .and_then(|()| self.midline_at(pose.position[2], warm.midline_start().as_ref()));
        let q = midline.as_ref().ok().and_then(|q| q.as_ref().ok());
        warm.record_midline(q.map(TensionDistribution::horizontal_forces));
        let report = midline.and_then(|q| self.evaluate_given_midline(pose, warm.effector_start().as_ref(), &q));
        let p = report.as_ref().ok().and_then(|r| r.distribution.as_ref());
        warm.record_effector(p.map(TensionDistribution::horizontal_forces));
        report
    }

    /// The static distribution at Q = (x_c, y_c, z), or why Q is infeasible.
    pub fn midline_at(
        &self,
        height: f64,
        warm_start: Option<&[f64; 4]>,
    ) -> Result<Result<TensionDistribution, Infeasibility>, InputError> {
        let [xc, yc] = self.robot.midline();
        let pose = PoseInput::at_rest([xc, yc, height]);
        match solve_tensions(&self.robot, self.model, &pose, warm_start, TRAJECTORY) {
            Ok(d) => Ok(Ok(d)),
            Err(SolveError::Infeasible(why)) => Ok(Err(why)),
            Err(SolveError::Input(e)) => Err(e),
            Err(e @ SolveError::NotConverged { .. }) => Err(not_converged(e)),
        }
    }

    /// Evaluates a pose whose midline point Q is already solved ([`Self::midline_at`]).
    pub fn evaluate_given_midline(
        &self,
        pose: &PoseInput,
        warm_start: Option<&[f64; 4]>,
        midline: &Result<TensionDistribution, Infeasibility>,
    ) -> Result<PoseReport, InputError> {
        // A single pose reports the lambda interval; trajectory samples skip it.
        let options = if warm_start.is_some() {
            TRAJECTORY
        } else {
            SolveOptions::default()
        };
        let (distribution, infeasibility) = match solve_tensions(&self.robot, self.model, pose, warm_start, options) {
            Ok(d) => (Some(d), None),
            Err(SolveError::Infeasible(why)) => (None, Some(why)),
            Err(SolveError::Input(e)) => return Err(e),
            Err(e @ SolveError::NotConverged { .. }) => return Err(not_converged(e)),
        };
        let (real_cables, real_cables_failure) = match &distribution {
            Some(d) => match real_cables(&self.robot, pose.position, d) {
                Ok(cables) => (Some(cables), None),
                Err(e) => (None, Some(e)),
            },
            None => (None, None),
        };
        let stability = self.stability_of(distribution.as_ref(), midline.as_ref().ok(), pose.speed());
        Ok(PoseReport {
            pose: *pose,
            model: self.model,
            distribution,
            infeasibility,
            midline_infeasibility: midline.as_ref().err().cloned(),
            stability,
            real_cables,
            real_cables_failure,
        })
    }
}

impl StabilityContext {
    /// The index of a pose at `speed` from its distribution at P and at Q (docs/SPEC.md
    /// section 4), with the margin of section 14.1: `margin = Omega_d - omega_min` and
    /// `within_margin` when the index is defined, `|v| <= v_max` and the margin is not
    /// negative. Everything is 0 (and false) but f(v) when P or Q is infeasible.
    pub fn stability_of(
        &self,
        effector: Option<&TensionDistribution>,
        midline: Option<&TensionDistribution>,
        speed: f64,
    ) -> Stability {
        let spec = self.robot.spec();
        let (velocity_factor, speed_exceeded) = if self.velocity_influence {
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
        let m = self.top;
        let factors = StabilityFactors {
            tension_horizontal: p.tension / q.tension,
            position_horizontal: p.chord_slope / q.chord_slope,
            tension_vertical: q.tension / m.tension,
            position_vertical: m.chord_slope / q.chord_slope,
        };
        let omega_s = static_index(&factors, &self.robot);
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
}

/// A pose the solver could not answer, until the pose record reports it as a reason.
fn not_converged(error: SolveError) -> InputError {
    InputError::invalid("pose", format!("solver did not converge: {error}"))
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::Spiral;

    #[test]
    fn the_start_extrapolates_only_a_consecutive_plausible_history() {
        let h = |k: f64| [100.0 + k, 200.0 + 2.0 * k * k, 300.0, 400.0 - k];
        let recent = [Some(h(2.0)), Some(h(1.0)), Some(h(0.0))];
        // Quadratic: exact on a quadratic history.
        assert_eq!(predicted_start(Some(h(2.0)), &recent), Some(h(3.0)));
        // Two in a row: linear.
        let linear = predicted_start(Some(h(2.0)), &[recent[0], recent[1], None]).unwrap();
        assert_eq!(linear, [103.0, 214.0, 300.0, 397.0]);
        // A broken history or a start set by the caller: the last forces.
        assert_eq!(
            predicted_start(Some(h(2.0)), &[recent[0], None, recent[2]]),
            Some(h(2.0))
        );
        assert_eq!(predicted_start(Some(h(5.0)), &recent), Some(h(5.0)));
        assert_eq!(predicted_start(None, &[None; 3]), None);
        // An extrapolation past half or twice the last forces is not trusted.
        // 3 (100 - 10) + 1 > 200: linear, 190.
        let jump = [Some([100.0; 4]), Some([10.0; 4]), Some([1.0; 4])];
        assert_eq!(predicted_start(Some([100.0; 4]), &jump), Some([190.0; 4]));
        // -30 and 40 both below 50: the last forces.
        let fall = [Some([100.0; 4]), Some([160.0; 4]), Some([150.0; 4])];
        assert_eq!(predicted_start(Some([100.0; 4]), &fall), Some([100.0; 4]));
        let steep = [Some([100.0; 4]), Some([60.0; 4]), Some([10.0; 4])];
        assert_eq!(predicted_start(Some([100.0; 4]), &steep), Some([130.0; 4]));
    }

    #[test]
    fn a_failed_sample_breaks_the_history_but_keeps_the_warm_start() {
        let mut warm = TrajectoryWarmStart::default();
        warm.record_effector(Some([1.0; 4]));
        warm.record_effector(Some([2.0; 4]));
        assert_eq!(warm.effector_start(), Some([3.0; 4]));
        warm.record_effector(None);
        assert_eq!(warm.effector, Some([2.0; 4]));
        assert_eq!(warm.effector_start(), Some([2.0; 4]));
        warm.record_effector(Some([4.0; 4]));
        assert_eq!(warm.effector_start(), Some([4.0; 4]));
    }

    #[test]
    fn predicted_starts_reach_the_same_distributions_in_fewer_iterations() {
        let context = StabilityContext::new(Robot::default(), CableModel::Catenary).unwrap();
        let spiral = Spiral::default();
        let (mut predicted, mut last_only) = (TrajectoryWarmStart::default(), TrajectoryWarmStart::default());
        let (mut iterations, mut iterations_last_only) = (0, 0);
        for k in 0..400 {
            let pose = spiral.pose(k as f64 * 0.01);
            let a = context.evaluate_along(&pose, &mut predicted).unwrap();
            // The start of before the predictor: the last solution alone.
            last_only.forget_history();
            let b = context.evaluate_along(&pose, &mut last_only).unwrap();
            let (a, b) = (a.distribution.unwrap(), b.distribution.unwrap());
            for (x, y) in a.tensions().iter().zip(b.tensions()) {
                assert!((x - y).abs() <= 1e-9 * y, "sample {k}: {x} against {y}");
            }
            assert!(a.residual <= crate::tension::RESIDUAL_TOLERANCE);
            iterations += a.iterations;
            iterations_last_only += b.iterations;
        }
        assert!(
            iterations * 4 < iterations_last_only * 3,
            "{iterations} against {iterations_last_only}"
        );
    }
}
