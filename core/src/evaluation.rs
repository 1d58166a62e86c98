//! The evaluation of one whole pose (docs/SPEC.md sections 4, 11 and 12.5): a robot and
//! cable model with z_M solved once ([`PoseEvaluator`]), the tension distributions
//! at P and at its midline point Q, the stability index of [`crate::stability`] and the
//! real-cable outputs of [`crate::real_cables`], gathered in one [`PoseReport`].

use serde::{Deserialize, Serialize};

use crate::cable::CableModel;
use crate::elastic::ElasticError;
use crate::error::InputError;
use crate::pose::PoseInput;
use crate::real_cables::{real_cables, RealCables};
use crate::robot::Robot;
use crate::stability::{highest_feasible_midline_point, index_of, Stability, WeakestCable, TRAJECTORY};
use crate::tension::{
    solve_tensions, tension_distribution, Infeasibility, SolveError, SolveOptions, TensionDistribution,
};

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

/// A robot and cable model with the top of the midline M solved once (z_M cached).
#[derive(Debug, Clone)]
pub struct PoseEvaluator {
    robot: Robot,
    model: CableModel,
    midline_top: f64,
    top: WeakestCable,
    velocity_influence: bool,
}

impl PoseEvaluator {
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
        Ok(PoseEvaluator {
            robot,
            model,
            midline_top,
            top,
            velocity_influence: true,
        })
    }

    /// The same evaluator with the velocity function left out of every index it forms
    /// (the FMU's `velocity_influence = false`): f(v) = 1 and `Omega_d = Omega_s` at every
    /// speed, so `speed_exceeded` is never set, the margin is `Omega_s - omega_min`,
    /// `within_margin` ignores v_max and no reason speaks of the speed. Every output
    /// that reads the index (the record, the speed limit) follows.
    pub fn without_velocity_influence(self) -> Self {
        PoseEvaluator {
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
        pose.validate()?;
        let midline = self.midline_at(pose.position[2], None)?;
        self.evaluate_given_midline(pose, warm_start, &midline)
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

impl PoseEvaluator {
    /// The index of a pose at `speed` from its distribution at P and at Q
    /// ([`index_of`] with this robot's weakest cable at M, docs/SPEC.md sections 4
    /// and 14.1).
    pub fn stability_of(
        &self,
        effector: Option<&TensionDistribution>,
        midline: Option<&TensionDistribution>,
        speed: f64,
    ) -> Stability {
        index_of(&self.robot, self.top, effector, midline, speed, self.velocity_influence)
    }
}

/// A pose the solver could not answer, until the pose record reports it as a reason.
fn not_converged(error: SolveError) -> InputError {
    InputError::invalid("pose", format!("solver did not converge: {error}"))
}
