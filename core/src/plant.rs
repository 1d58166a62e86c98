//! The robot as a dynamic system (docs/SPEC.md section 13): the end-effector, a point
//! mass, driven by the unstrained lengths the winches command and an external force.
//!
//! `m_p a = sum_i (f_i(P, L0_i) + d_i) - m_p g e_z + f_e - c v`: each cable is
//! quasi-static and massless in the dynamics (its weight is in its catenary), in
//! Irvine's equilibrium for its end points and L0 (warm-started from the last
//! evaluation), with an axial dashpot `d_i` of damping ratio zeta that cannot make the
//! cable push. Slack and taut are events (four indicators). [`Plant::step`] advances
//! the state with Dormand-Prince 5(4), error control and event location; the doors
//! (the `CableRobotPlant` FMU) only translate.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::cable::CableModel;
use crate::error::{finite, finite3, positive, InputError};
use crate::evaluation::PoseEvaluator;
use crate::forward::{forward_statics, ForwardError, ForwardInput};
use crate::pose::{PoseInput, MAX_SPEED};
use crate::robot::{at_most, at_most_axis, within_coordinates, Robot, MAX_COORDINATE, MAX_FORCE};
use crate::stiffness::Stiffness;
use crate::trajectory::TrajectoryWarmStart;

mod cables;
mod dynamics;
mod integrator;
mod stepping;

pub use cables::MAX_STRAIN;
use cables::{Cables, Warm};
use dynamics::{dynamics, Dynamics};

/// What the plant is: the robot, its cable model and its damping (docs/SPEC.md 13).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlantSpec {
    /// The robot; its `cable_stiffness` (EA) is required.
    pub robot: Robot,
    /// Catenary (elastic, always pulls) or straight (elastic, goes slack).
    pub model: CableModel,
    /// Viscous damping `c` on the end-effector, N s/m (>= 0).
    pub damping: f64,
    /// Axial damping ratio zeta of each cable (>= 0): the dashpot
    /// `2 zeta sqrt(k_i m_p)` along the chord, `k_i` the cable's axial stiffness.
    pub axial_damping_ratio: f64,
}

/// The continuous state: end-effector position and velocity.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PlantState {
    /// Position P, m.
    pub position: [f64; 3],
    /// Velocity v, m/s.
    pub velocity: [f64; 3],
}

/// The inputs, held over a step.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PlantInput {
    /// Unstrained lengths L0_1..L0_4 the winches command, m.
    pub unstrained_lengths: [f64; 4],
    /// External force f_e on the end-effector, N.
    pub external_force: [f64; 3],
}

/// One cable at the current state.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PlantCable {
    /// Tension at the end-effector T_P (quasi-static, without the dashpot), N.
    pub tension_end_effector: f64,
    /// Tension at the pulley T_B, N.
    pub tension_pulley: f64,
    /// Sag, m (0 for straight cables).
    pub sag: f64,
    /// Straight: `|B - P| <= L0`, the cable is not stretched and pulls nothing;
    /// catenary: `T_P < T_min`, the paper's bound (docs/SPEC.md 13.2).
    pub slack: bool,
    /// The cable's force on the end-effector, dashpot included, N.
    pub force: [f64; 3],
}

/// The derivatives and everything the outputs need at one state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantEvaluation {
    /// Acceleration a, m/s^2.
    pub acceleration: [f64; 3],
    /// The four cables.
    pub cables: [PlantCable; 4],
    /// A sign change of indicator i is cable i going slack or taut (docs/SPEC.md 13.2).
    pub event_indicators: [f64; 4],
    /// Omega_d of the pose `(P, v, a, f_e)`; `None` when the index is not defined there
    /// (P or its midline point has no feasible distribution).
    pub stability_index: Option<f64>,
    /// Lowest natural frequency f_min with the winches locked, Hz; `None` when the
    /// stiffness is not positive definite.
    pub lowest_frequency: Option<f64>,
}

/// The derivatives alone (the Model-Exchange fast path of [`Plant::evaluate`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantDerivatives {
    /// Acceleration a, m/s^2.
    pub acceleration: [f64; 3],
    /// The event indicators of [`PlantEvaluation::event_indicators`].
    pub event_indicators: [f64; 4],
}

/// What one [`Plant::step`] did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantStep {
    /// The state at the end of the step.
    pub state: PlantState,
    /// Accepted substeps.
    pub substeps: u32,
    /// Events (indicator sign changes) located inside the step.
    pub events: u32,
    /// When the last of them happened, s from the start of the step.
    pub last_event: Option<f64>,
}

/// Why the plant cannot answer.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlantError {
    /// A parameter, input or state is unusable (the field is named).
    #[error(transparent)]
    Input(#[from] InputError),
    /// One cable cannot be in equilibrium (numbered 1..4).
    #[error("cable {cable}: {message}")]
    Cable {
        /// The cable, numbered from 1.
        cable: usize,
        /// What is wrong.
        message: String,
    },
    /// An iterative method did not converge (the integrator's step size underflowed,
    /// forward statics failed).
    #[error("the plant did not converge: {0}")]
    NotConverged(String),
    /// The lengths admit no (stable) rest state.
    #[error("no rest state: {0}")]
    NoEquilibrium(String),
}

/// The plant: its spec and what carries over from one evaluation to the next (the
/// cables' warm starts, the stability index's warm start, the last substep size).
/// Clone it to snapshot the plant.
#[derive(Debug, Clone)]
pub struct Plant {
    spec: PlantSpec,
    cables: Cables,
    stability: PoseEvaluator,
    warm: [Warm; 4],
    stability_warm: TrajectoryWarmStart,
    substep: Option<f64>,
}

impl Plant {
    /// Validates `spec` (EA present, damping finite and >= 0) and solves the top of the
    /// midline z_M once for the stability index.
    pub fn new(spec: PlantSpec) -> Result<Plant, InputError> {
        let Some(stiffness) = spec.robot.spec().cable_stiffness else {
            return Err(InputError::invalid(
                "robot.cable_stiffness",
                "the plant needs the cables' axial stiffness EA (N): its cables stretch (docs/SPEC.md section 13)",
            ));
        };
        non_negative("plant.damping", spec.damping)?;
        non_negative("plant.axial_damping_ratio", spec.axial_damping_ratio)?;
        let stability = PoseEvaluator::new(spec.robot.clone(), spec.model)?;
        Ok(Plant {
            cables: Cables::new(&spec.robot, spec.model, stiffness),
            spec,
            stability,
            warm: [Warm::default(); 4],
            stability_warm: TrajectoryWarmStart::default(),
            substep: None,
        })
    }

    /// The spec.
    pub fn spec(&self) -> &PlantSpec {
        &self.spec
    }

    /// The derivatives at `state` under `input` (docs/SPEC.md 13.1):
    /// `m_p a = sum_i (f_i + d_i) - m_p g e_z + f_e - c v`, and the event indicators.
    pub fn derivatives(&mut self, state: &PlantState, input: &PlantInput) -> Result<PlantDerivatives, PlantError> {
        validate_state(state)?;
        validate_input(input)?;
        let d = self.dynamics(&Vector3::from(state.position), &Vector3::from(state.velocity), input)?;
        Ok(PlantDerivatives {
            acceleration: d.acceleration.into(),
            event_indicators: d.indicators,
        })
    }

    /// [`Self::derivatives`] with every output: tensions, sags, slack flags, forces, the
    /// stability index of the pose `(P, v, a, f_e)` and f_min (docs/SPEC.md 13.4).
    /// The cables are solved from copies of their warm starts: reading the outputs never
    /// changes the bits of the next [`Self::step`] (docs/SPEC.md 13.5).
    pub fn evaluate(&mut self, state: &PlantState, input: &PlantInput) -> Result<PlantEvaluation, PlantError> {
        validate_state(state)?;
        validate_input(input)?;
        let position = Vector3::from(state.position);
        let mut warm = self.warm;
        let d = dynamics(
            &self.spec,
            &self.cables,
            &mut warm,
            &position,
            &Vector3::from(state.velocity),
            input,
            None,
        )?;
        let mut cables = [PlantCable::default(); 4];
        let mut stiffness = Matrix3::zeros();
        for (i, cable) in d.cables.iter().enumerate() {
            let l0 = input.unstrained_lengths[i];
            stiffness += self.cables.stiffness(i, &position, cable, l0)?;
            cables[i] = PlantCable {
                tension_end_effector: cable.tension_effector,
                tension_pulley: cable.tension_pulley,
                sag: self.cables.sag(i, &position, cable)?,
                slack: !d.pulling[i],
                force: d.forces[i].into(),
            };
        }
        let pose = PoseInput {
            position: state.position,
            velocity: state.velocity,
            acceleration: d.acceleration.into(),
            external_force: input.external_force,
        };
        // The integrator's stages are not equally spaced in time (and a rejected step
        // goes back): start from the last solution, not from an extrapolation.
        self.stability_warm.forget_history();
        let report = self.stability.evaluate_along(&pose, &mut self.stability_warm)?;
        let mass = self.spec.robot.spec().end_effector_mass;
        Ok(PlantEvaluation {
            acceleration: d.acceleration.into(),
            cables,
            event_indicators: d.indicators,
            stability_index: report.stable().then_some(report.stability.omega_d),
            lowest_frequency: Stiffness::new(stiffness, mass).lowest_frequency(),
        })
    }

    /// The mechanical energy (docs/SPEC.md 13.3), J: `m_p |v|^2 / 2 + m_p g z +
    /// sum_i U_i`, `U_i` cable i's strain energy plus its weight times the height of its
    /// centre of gravity. Conserved without damping and with the inputs held. Like
    /// [`Self::evaluate`], it leaves the warm starts of the steps as they are.
    pub fn energy(&mut self, state: &PlantState, input: &PlantInput) -> Result<f64, PlantError> {
        validate_state(state)?;
        validate_input(input)?;
        let position = Vector3::from(state.position);
        let spec = self.spec.robot.spec();
        let velocity = Vector3::from(state.velocity);
        let mut energy = 0.5 * spec.end_effector_mass * velocity.norm_squared()
            + spec.end_effector_mass * spec.gravity * position[2];
        for i in 0..4 {
            let l0 = input.unstrained_lengths[i];
            let mut warm = self.warm[i];
            let cable = self.cables.at(i, &position, l0, &mut warm, false)?;
            energy += self.cables.potential(i, &position, &cable, l0)?;
        }
        Ok(energy)
    }

    /// The state at rest under `input`: the forward-statics equilibrium of the lengths
    /// and load (docs/SPEC.md 12.3), Newton from `guess` when given. An equilibrium
    /// whose stiffness is not positive definite is no rest state (it is unstable).
    pub fn rest_state(&mut self, input: &PlantInput, guess: Option<[f64; 3]>) -> Result<PlantState, PlantError> {
        validate_input(input)?;
        if let Some(g) = guess {
            finite3("plant.guess", g)?;
        }
        let forward = ForwardInput {
            lengths: input.unstrained_lengths,
            external_force: input.external_force,
            guess,
        };
        let solution = forward_statics(&self.spec.robot, self.spec.model, &forward).map_err(|e| match e {
            ForwardError::Input(e) => PlantError::Input(e),
            ForwardError::NotConverged(why) => PlantError::NotConverged(format!("forward statics: {why}")),
            ForwardError::NoEquilibrium(why) => PlantError::NoEquilibrium(why),
        })?;
        if !solution.stable {
            return Err(PlantError::NoEquilibrium(format!(
                "the equilibrium at ({}, {}, {}) m is unstable (its stiffness is not positive definite)",
                solution.position[0], solution.position[1], solution.position[2]
            )));
        }
        if self.spec.model == CableModel::Catenary {
            self.warm = solution
                .cables
                .map(|c| Warm::from_forces(c.horizontal_force, c.vertical_force_effector));
        }
        Ok(PlantState {
            position: solution.position,
            velocity: [0.0; 3],
        })
    }

    /// The dynamics at `(position, velocity)`, modes from the indicators' signs.
    fn dynamics(
        &mut self,
        position: &Vector3<f64>,
        velocity: &Vector3<f64>,
        input: &PlantInput,
    ) -> Result<Dynamics, PlantError> {
        dynamics(
            &self.spec,
            &self.cables,
            &mut self.warm,
            position,
            velocity,
            input,
            None,
        )
    }
}

fn non_negative(field: &str, value: f64) -> Result<(), InputError> {
    finite(field, value)?;
    if value < 0.0 {
        return Err(InputError::invalid(field, format!("must not be negative, got {value}")));
    }
    Ok(())
}

fn validate_state(state: &PlantState) -> Result<(), InputError> {
    finite3("plant.position", state.position)?;
    finite3("plant.velocity", state.velocity)?;
    within_coordinates("plant.position", state.position)?;
    for (axis, v) in ["x", "y", "z"].iter().zip(state.velocity) {
        at_most_axis("plant.velocity", axis, v.abs(), MAX_SPEED, "m/s in magnitude")?;
    }
    Ok(())
}

/// Finite rates that keep every length positive over the step; the input at its end.
fn validate_rates(input: &PlantInput, rates: &[f64; 4], dt: f64) -> Result<PlantInput, InputError> {
    let mut end = *input;
    for (i, &rate) in rates.iter().enumerate() {
        let field = || format!("plant.unstrained_length_rates[{i}]");
        if !rate.is_finite() {
            finite(&field(), rate)?;
        }
        end.unstrained_lengths[i] += rate * dt;
        if !end.unstrained_lengths[i].is_finite() || end.unstrained_lengths[i] <= 0.0 {
            return Err(InputError::invalid(
                field(),
                format!(
                    "{rate} m/s would shorten L0_{} = {} m to zero within the step of {dt} s",
                    i + 1,
                    input.unstrained_lengths[i]
                ),
            ));
        }
    }
    Ok(end)
}

fn validate_input(input: &PlantInput) -> Result<(), InputError> {
    for (i, &l0) in input.unstrained_lengths.iter().enumerate() {
        // The field name is only built for the error: this runs for every evaluation.
        if !(l0 > 0.0 && l0 <= MAX_COORDINATE) {
            let field = format!("plant.unstrained_lengths[{i}]");
            positive(&field, l0)?;
            at_most(&field, l0, MAX_COORDINATE, "m")?;
        }
    }
    finite3("plant.external_force", input.external_force)?;
    for (axis, f) in ["x", "y", "z"].iter().zip(input.external_force) {
        at_most_axis("plant.external_force", axis, f.abs(), MAX_FORCE, "N in magnitude")?;
    }
    Ok(())
}
