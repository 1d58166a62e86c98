//! The plant as a [`Model`] of the generic FMI layer: parameter values to a
//! [`Plant`], the states and inputs of the instance to the core's
//! [`PlantState`] and [`PlantInput`], the core's evaluation to the outputs. The core
//! computes (docs/SPEC.md section 13); this module only translates.

use cablestab::plant::{Plant, PlantError, PlantEvaluation, PlantInput, PlantSpec, PlantState};
use cablestab::robot_fields::{robot_parameter, spec_of_parameters};
use cablestab::{CableModel, InputError, Robot};
use cablestab_fmi::instance::{Logger, Status};
use cablestab_fmi::variables::{parameter_bits, Causality};
use cablestab_fmi::{Model, ModelInfo};

use crate::variables::{vr, DERIVATIVES, EVENT_INDICATORS, STATES, VARIABLES};

/// The plant with its start and integrator options and what carries over.
#[derive(Debug, Clone)]
pub struct PlantModel {
    plant: Plant,
    /// The parameter values it was built from, bit for bit.
    parameters: Vec<u64>,
    start_at_rest: bool,
    start: PlantState,
    tolerance: f64,
    saved: Saved,
}

/// What carries over from one evaluation to the next: whether the start state was
/// placed, which cables were slack (for the log), and a copy of the plant with its
/// warm starts (in-memory FMU states restore it, so that a restored instance
/// continues bit for bit; a serialised state does not carry it).
#[derive(Debug, Clone, Default)]
pub struct Saved {
    started: bool,
    slack: [bool; 4],
    plant: Option<Plant>,
}

/// The FMU variable behind a field name of the core's errors.
pub fn fmu_name(field: &str) -> String {
    if let Some(names) = robot_parameter(field) {
        return names;
    }
    let name = match field {
        "plant.damping" => "damping",
        "plant.axial_damping_ratio" => "axial_damping_ratio",
        "plant.tolerance" => "tolerance",
        "plant.step_size" => "the communication step size",
        f if f.starts_with("plant.position") => "x, y, z",
        f if f.starts_with("plant.velocity") => "vx, vy, vz",
        f if f.starts_with("plant.unstrained_lengths") => "L0_1 .. L0_4",
        f if f.starts_with("plant.external_force") => "fex, fey, fez",
        _ => "parameters",
    };
    name.into()
}

/// One line for the log: the FMU variable(s), then the core's message.
fn describe_input(error: &InputError) -> String {
    format!("{}: {error}", fmu_name(error.field()))
}

/// One line for the log of any plant error.
fn describe(error: &PlantError) -> String {
    match error {
        PlantError::Input(e) => describe_input(e),
        other => other.to_string(),
    }
}

fn triple(values: &[f64], first: u32) -> [f64; 3] {
    std::array::from_fn(|i| values[first as usize + i])
}

/// The state in the values.
fn state_of(values: &[f64]) -> PlantState {
    PlantState {
        position: triple(values, vr::X),
        velocity: triple(values, vr::VX),
    }
}

/// The inputs in the values.
fn input_of(values: &[f64]) -> PlantInput {
    PlantInput {
        unstrained_lengths: std::array::from_fn(|i| values[vr::L0_1 as usize + i]),
        external_force: triple(values, vr::FX),
    }
}

fn write_state(values: &mut [f64], state: &PlantState) {
    values[vr::X as usize..vr::X as usize + 3].copy_from_slice(&state.position);
    values[vr::VX as usize..vr::VX as usize + 3].copy_from_slice(&state.velocity);
}

/// Writes every output of an evaluation (the states are already in the values).
fn write_outputs(values: &mut [f64], e: &PlantEvaluation, energy: f64) {
    let mut set = |first: u32, i: usize, value: f64| values[first as usize + i] = value;
    for i in 0..3 {
        set(vr::AX, i, e.acceleration[i]);
    }
    for (i, cable) in e.cables.iter().enumerate() {
        set(vr::T1, i, cable.tension_end_effector);
        set(vr::TB1, i, cable.tension_pulley);
        set(vr::SAG1, i, cable.sag);
        set(vr::SLACK1, i, cable.slack as u8 as f64);
        set(vr::INDICATOR1, i, e.event_indicators[i]);
    }
    set(vr::OMEGA_D, 0, e.stability_index.unwrap_or(0.0));
    set(vr::STABLE, 0, e.stability_index.is_some() as u8 as f64);
    set(vr::F_MIN, 0, e.lowest_frequency.unwrap_or(0.0));
    set(vr::ENERGY, 0, energy);
}

impl PlantModel {
    /// Places the start state once: the rest pose of the start lengths (from the
    /// start position as the guess) or the given start position and velocity.
    fn start(&mut self, values: &mut [f64], function: &str, logger: &Logger) -> Status {
        if self.saved.started {
            return Status::Ok;
        }
        let state = if self.start_at_rest {
            match self.plant.rest_state(&input_of(values), Some(self.start.position)) {
                Ok(state) => state,
                Err(e) => {
                    logger.log(
                        Status::Error,
                        "logStatusError",
                        &format!(
                            "{function}: start_at_rest: the start lengths have no rest state: {}",
                            describe(&e)
                        ),
                    );
                    return Status::Error;
                }
            }
        } else {
            self.start
        };
        write_state(values, &state);
        self.saved.started = true;
        logger.log(
            Status::Ok,
            "logEvents",
            &format!(
                "start state: P = ({}, {}, {}) m, v = ({}, {}, {}) m/s",
                state.position[0],
                state.position[1],
                state.position[2],
                state.velocity[0],
                state.velocity[1],
                state.velocity[2]
            ),
        );
        Status::Ok
    }

    /// Logs the cables that went slack or taut since the last evaluation.
    fn log_slack(&mut self, e: &PlantEvaluation, time: f64, logger: &Logger) {
        for (i, cable) in e.cables.iter().enumerate() {
            if cable.slack != self.saved.slack[i] {
                let what = if cable.slack { "slack" } else { "taut" };
                logger.log(
                    Status::Ok,
                    "logEvents",
                    &format!("t = {time} s: cable {} goes {what}", i + 1),
                );
                self.saved.slack[i] = cable.slack;
            }
        }
    }

    /// Logs a failed evaluation or step and says Discard.
    fn discard(function: &str, time: f64, error: &PlantError, logger: &Logger) -> Status {
        let message = format!("{function}: t = {time} s: {}", describe(error));
        logger.log(Status::Discard, "logStatusDiscard", &message);
        Status::Discard
    }
}

const DOCUMENTATION: &str = "<p>The 4-1 cable robot as a dynamic system: the end-effector, a point mass on four \
elastic cables (catenary or straight), driven by the unstrained lengths <code>L0_1..L0_4</code> the winches \
command and an external force. <code>m_p a = sum_i f_i(P, L0_i) - m_p g e_z + f_e - damping v</code>, each \
cable quasi-static in elastic equilibrium for its end points (docs/SPEC.md section 13). Six continuous states \
(position and velocity); four event indicators, one per cable, whose sign changes when a cable goes slack or \
taut.</p>\n<p>Co-Simulation integrates internally (Dormand-Prince 5(4) substeps with an error bound \
<code>tolerance</code>, events located inside the step); Model Exchange gives the derivatives to the \
importer's solver. With <code>start_at_rest = true</code> the start state is the rest pose of the start \
lengths. A NaN or infinite value is refused with an error naming the variable; a state the core cannot \
evaluate makes the call Discard.</p>";

impl Model for PlantModel {
    type Saved = Saved;
    const INFO: ModelInfo = ModelInfo {
        identifier: "CableRobotPlant",
        description: "A 4-1 cable robot as a dynamic system: winch lengths and an external force in, \
                      end-effector motion, cable tensions, slack events and stability out",
        documentation: DOCUMENTATION,
        log_descriptions: [
            "Cables going slack or taut, the start state, (re)building the plant",
            "Warnings",
            "Evaluations and steps that cannot be computed and may be retried",
            "Errors: illegal calls, bad values",
            "Internal failures; the instance cannot be used any more",
            "Every FMI call (verbose)",
        ],
        variables: VARIABLES,
        states: &STATES,
        derivatives: &DERIVATIVES,
        event_indicators: &EVENT_INDICATORS,
        outputs_depend_on_time: false,
        default_experiment: [0.0, 10.0, 0.001],
        provides_derivatives: false,
        state_magic: b"CBLPLNT\0",
        state_version: 1,
        generation_tool: concat!("cablestab-plant-fmu ", env!("CARGO_PKG_VERSION")),
    };
    const SAVED_SIZE: usize = 0;
    /// A step integrates; the outputs at its end are evaluated when read (a
    /// controller that reads only the position and velocity pays for no evaluation
    /// of the tensions, the stability index, f_min and the energy).
    const STEP_LEAVES_OUTPUTS_STALE: bool = true;

    fn build(values: &[f64]) -> Result<Self, String> {
        let v = |r: u32| values[r as usize];
        // The robot parameters; omega_min, not one of the plant's, keeps the paper's.
        let spec = spec_of_parameters(
            VARIABLES
                .iter()
                .filter(|p| p.causality == Causality::Parameter)
                .map(|p| (p.name, v(p.vr))),
        );
        let model = match v(vr::CABLE_MODEL) as i32 {
            1 => CableModel::Straight,
            2 => CableModel::Catenary,
            other => {
                return Err(format!(
                    "cable_model: must be 1 (straight) or 2 (catenary), got {other}"
                ))
            }
        };
        let tolerance = v(vr::TOLERANCE);
        if tolerance <= 0.0 {
            return Err(format!("tolerance: must be positive, got {tolerance}"));
        }
        let robot = Robot::new(spec).map_err(|e| describe_input(&e))?;
        let plant = Plant::new(PlantSpec {
            robot,
            model,
            damping: v(vr::DAMPING),
            axial_damping_ratio: v(vr::AXIAL_DAMPING),
        })
        .map_err(|e| describe_input(&e))?;
        Ok(PlantModel {
            plant,
            parameters: parameter_bits(VARIABLES, values),
            start_at_rest: v(vr::START_AT_REST) != 0.0,
            start: PlantState {
                position: triple(values, vr::X0),
                velocity: triple(values, vr::VX0),
            },
            tolerance,
            saved: Saved::default(),
        })
    }

    fn built_from(&self, values: &[f64]) -> bool {
        self.parameters == parameter_bits(VARIABLES, values)
    }

    fn built_message(&self) -> String {
        let spec = self.plant.spec();
        format!(
            "plant ready: {} cables, EA = {} N, damping = {} N s/m, axial damping ratio = {}",
            spec.model.name(),
            spec.robot.spec().cable_stiffness.unwrap_or(0.0),
            spec.damping,
            spec.axial_damping_ratio
        )
    }

    fn evaluate(&mut self, values: &mut [f64], time: f64, function: &str, logger: &Logger) -> Status {
        let status = self.start(values, function, logger);
        if status != Status::Ok {
            return status;
        }
        let (state, input) = (state_of(values), input_of(values));
        let evaluation = self
            .plant
            .evaluate(&state, &input)
            .and_then(|e| Ok((e, self.plant.energy(&state, &input)?)));
        match evaluation {
            Ok((e, energy)) => {
                write_outputs(values, &e, energy);
                self.log_slack(&e, time, logger);
                Status::Ok
            }
            Err(e) => Self::discard(function, time, &e, logger),
        }
    }

    fn derivatives(&mut self, values: &mut [f64], time: f64, function: &str, logger: &Logger) -> Status {
        let status = self.start(values, function, logger);
        if status != Status::Ok {
            return status;
        }
        match self.plant.derivatives(&state_of(values), &input_of(values)) {
            Ok(d) => {
                values[vr::AX as usize..vr::AX as usize + 3].copy_from_slice(&d.acceleration);
                for (&r, z) in EVENT_INDICATORS.iter().zip(d.event_indicators) {
                    values[r as usize] = z;
                }
                Status::Ok
            }
            Err(e) => Self::discard(function, time, &e, logger),
        }
    }

    fn step(&mut self, values: &mut [f64], time: f64, step: f64, function: &str, logger: &Logger) -> Status {
        let status = self.start(values, function, logger);
        if status != Status::Ok {
            return status;
        }
        if step > 0.0 {
            let (state, input) = (state_of(values), input_of(values));
            match self.plant.step(&state, &input, step, self.tolerance) {
                Ok(done) => {
                    if let Some(at) = done.last_event {
                        logger.log(
                            Status::Ok,
                            "logEvents",
                            &format!(
                                "t = {time} s: {} event(s) in the step, the last at t = {} s",
                                done.events,
                                time + at
                            ),
                        );
                    }
                    write_state(values, &done.state);
                }
                // A value no step can use (the master's inputs): an error naming it.
                Err(e @ PlantError::Input(_)) => {
                    let message = format!("{function}: t = {time} s: {}", describe(&e));
                    logger.log(Status::Error, "logStatusError", &message);
                    return Status::Error;
                }
                Err(e) => return Self::discard(function, time, &e, logger),
            }
        }
        Status::Ok
    }

    fn save(&self) -> Saved {
        Saved {
            plant: Some(self.plant.clone()),
            ..self.saved.clone()
        }
    }

    fn load(&mut self, saved: &Saved) {
        self.saved = Saved {
            plant: None,
            ..saved.clone()
        };
        if let Some(plant) = &saved.plant {
            self.plant = plant.clone();
        }
    }

    /// Flags: started (bit 0), slack cables (bits 1..4). The plant's warm starts are
    /// not serialised.
    fn write_saved(saved: &Saved, _out: &mut Vec<u8>) -> u8 {
        saved
            .slack
            .iter()
            .enumerate()
            .fold(saved.started as u8, |flags, (i, &s)| flags | (s as u8) << (i + 1))
    }

    fn read_saved(flags: u8, _bytes: &[u8]) -> Result<Saved, String> {
        Ok(Saved {
            started: flags & 1 != 0,
            slack: std::array::from_fn(|i| flags & (1 << (i + 1)) != 0),
            plant: None,
        })
    }
}
