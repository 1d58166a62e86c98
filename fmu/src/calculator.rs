//! The calculator as a [`Model`] of the generic FMI layer: parameters to a solved
//! robot ([`Setup`]), one evaluation per pose ([`compute`]) with the logging of
//! infeasibility, the warm starts an FMU state saves, the derivatives.
//!
//! The unit has no continuous states and no events: every output is an algebraic
//! function of the pose, so Co-Simulation and Model Exchange give the same numbers.

use cablestab::trajectory::TrajectoryWarmStart;
use cablestab_fmi::instance::{Logger, Status};
use cablestab_fmi::{read_f64s, write_f64s, Model, ModelInfo};

use crate::derivatives::{self, Point};
use crate::model::{compute, describe, Outcome, Setup};
use crate::variables::{COUNT, VARIABLES};

/// The solved robot with what the next evaluation needs from the previous one.
#[derive(Debug, Clone)]
pub struct Calculator {
    setup: Setup,
    saved: Saved,
}

/// What an evaluation leaves for the next: the warm starts of P and Q and whether
/// the pose was infeasible (to warn only on entering infeasibility).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Saved {
    warm: TrajectoryWarmStart,
    infeasible: bool,
}

/// The values as the model's fixed-size array (the instance holds one value per
/// variable of [`VARIABLES`]).
fn array(values: &[f64]) -> &[f64; COUNT] {
    values.try_into().expect("one value per variable")
}

fn array_mut(values: &mut [f64]) -> &mut [f64; COUNT] {
    values.try_into().expect("one value per variable")
}

const DOCUMENTATION: &str = "<p>Cable tensions and dynamic stability index of a 4-1 cable robot \
(point-mass end-effector on four catenary or straight cables). Each evaluation solves the exact min-variance \
tension distribution and the stability index of the cablestab core. No continuous states: the outputs are \
algebraic functions of the pose (and of time when <code>trajectory_source = 1</code>, the paper's spiral, so a \
bare simulation over the default 0..10 s reproduces the paper's study).</p>\n<p>An infeasible pose gives \
<code>feasible = 0</code> and zero tension and stability outputs, with one warning each time the robot enters \
infeasibility. A NaN or infinite value is refused with an error naming the variable.</p>";

impl Model for Calculator {
    type Saved = Saved;
    const INFO: ModelInfo = ModelInfo {
        identifier: "CableRobot",
        description: "Cable tensions and dynamic stability index of a 4-1 cable robot \
                      (point-mass end-effector on four catenary or straight cables)",
        documentation: DOCUMENTATION,
        log_descriptions: [
            "Entering and leaving infeasible poses, (re)building the robot",
            "Warnings, such as an infeasible pose",
            "Steps that cannot be computed and may be retried",
            "Errors: illegal calls, bad values",
            "Internal failures; the instance cannot be used any more",
            "Every FMI call (verbose)",
        ],
        variables: VARIABLES,
        states: &[],
        derivatives: &[],
        event_indicators: &[],
        outputs_depend_on_time: true,
        default_experiment: [0.0, 10.0, 0.01],
        provides_derivatives: true,
        state_magic: b"CBLSTAB\0",
        // Version 3: the forces of the last three samples (the predicted start); version
        // 2 had only the last ones, version 1 no call state.
        state_version: 3,
        generation_tool: concat!("cablestab-fmu ", env!("CARGO_PKG_VERSION")),
    };
    /// The warm starts of P and Q and the forces of their last three samples (4 forces
    /// each, zeros when absent: 8 x 32 bytes), then one byte of which of the six recent
    /// ones are present.
    const SAVED_SIZE: usize = 8 * 32 + 1;

    fn build(values: &[f64]) -> Result<Self, String> {
        let setup = Setup::new(array(values)).map_err(|e| e.0)?;
        Ok(Calculator {
            setup,
            saved: Saved::default(),
        })
    }

    fn built_from(&self, values: &[f64]) -> bool {
        self.setup.matches(array(values))
    }

    fn built_message(&self) -> String {
        let context = &self.setup.context;
        format!(
            "robot ready: {} cables, z_M = {} m",
            context.model().name(),
            context.midline_top()
        )
    }

    fn evaluate(&mut self, values: &mut [f64], time: f64, function: &str, logger: &Logger) -> Status {
        let result = compute(&self.setup, array_mut(values), time, &mut self.saved.warm);
        match result {
            Ok(Outcome::Feasible) => {
                if self.saved.infeasible {
                    logger.log(
                        Status::Ok,
                        "logEvents",
                        &format!("t = {time} s: the pose is feasible again"),
                    );
                }
                self.saved.infeasible = false;
                Status::Ok
            }
            Ok(Outcome::Infeasible(why)) => {
                // The pose is the world's, not an error: Warning on entering
                // infeasibility (the call that logs the warning returns it), OK while
                // the robot stays infeasible.
                let entering = !self.saved.infeasible;
                if entering {
                    let reason = match why {
                        Some(why) => why,
                        None => "the midline point Q at this height has no feasible static distribution".into(),
                    };
                    logger.log(
                        Status::Warning,
                        "logStatusWarning",
                        &format!("t = {time} s: the robot enters infeasibility ({reason}); outputs are 0"),
                    );
                }
                self.saved.infeasible = true;
                if entering {
                    Status::Warning
                } else {
                    Status::Ok
                }
            }
            Err(e) => {
                // Outputs stay zero (feasible = 0) until an input, parameter or the time
                // changes: a getter after a discarded step reads them without retrying.
                crate::model::zero_outputs(array_mut(values));
                let message = format!("{function}: t = {time} s: cannot evaluate the pose: {}", describe(&e));
                logger.log(Status::Discard, "logStatusDiscard", &message);
                Status::Discard
            }
        }
    }

    fn check_derivative(function: &str, unknowns: &[u32], knowns: &[u32]) -> Result<(), String> {
        derivatives::check(function, unknowns, knowns)
    }

    fn jacobian(&mut self, values: &[f64], time: f64, unknowns: &[u32], knowns: &[u32]) -> Result<Vec<f64>, String> {
        let point = Point {
            setup: &self.setup,
            values: array(values),
            time,
            warm: self.saved.warm,
        };
        derivatives::jacobian(&point, unknowns, knowns)
    }

    fn save(&self) -> Saved {
        self.saved
    }

    fn load(&mut self, saved: &Saved) {
        self.saved = *saved;
    }

    /// Flags: infeasible, warm P, warm Q (bits 1..3 of the state's flag byte, as in
    /// version 2 before the layer was split off); the recent forces P then Q, latest
    /// first, with their presence in the last byte (bit k for the k-th of the six). All
    /// of it: a restored instance predicts the same starts and so continues bit for bit.
    fn write_saved(saved: &Saved, out: &mut Vec<u8>) -> u8 {
        let warm = &saved.warm;
        let recent: Vec<_> = warm.effector_recent.iter().chain(&warm.midline_recent).collect();
        for forces in [&warm.effector, &warm.midline]
            .into_iter()
            .chain(recent.iter().copied())
        {
            write_f64s(&forces.unwrap_or([0.0; 4]), out);
        }
        out.push(recent.iter().enumerate().map(|(k, f)| (f.is_some() as u8) << k).sum());
        saved.infeasible as u8 | (warm.effector.is_some() as u8) << 1 | (warm.midline.is_some() as u8) << 2
    }

    fn read_saved(flags: u8, bytes: &[u8]) -> Result<Saved, String> {
        let present = bytes[8 * 32];
        let recent = |k: usize| (present >> k & 1 != 0).then(|| read_f64s::<4>(&bytes[32 * (k + 2)..]));
        Ok(Saved {
            warm: TrajectoryWarmStart {
                effector: (flags & 2 != 0).then(|| read_f64s::<4>(bytes)),
                midline: (flags & 4 != 0).then(|| read_f64s::<4>(&bytes[32..])),
                effector_recent: [recent(0), recent(1), recent(2)],
                midline_recent: [recent(3), recent(4), recent(5)],
            },
            infeasible: flags & 1 != 0,
        })
    }
}

#[cfg(test)]
mod tests {
    use std::cell::RefCell;
    use std::ffi::c_void;
    use std::rc::Rc;

    use cablestab_fmi::description::FmiVersion;
    use cablestab_fmi::instance::{call, Instance, Interface, LogSink, Snapshot, State};

    use super::*;
    use crate::description::{model_description, token};

    fn instance(log: Rc<RefCell<Vec<(Status, String)>>>) -> Box<Instance<Calculator>> {
        let sink: LogSink = Box::new(move |s, _, m| log.borrow_mut().push((s, m.to_string())));
        Box::new(Instance::new(
            "t".into(),
            Interface::CoSimulation,
            Logger::new(Some(sink), false),
        ))
    }

    #[test]
    fn a_panic_is_caught_logged_and_fatal() {
        let log = Rc::new(RefCell::new(Vec::new()));
        let pointer = Box::into_raw(instance(log.clone())) as *mut c_void;
        let all = u32::MAX;
        let status = unsafe { call::<Calculator>(pointer, "fmi2DoStep", all, |_| panic!("boom")) };
        assert_eq!(status, Status::Fatal);
        assert!(log
            .borrow()
            .iter()
            .any(|(s, m)| *s == Status::Fatal && m.contains("boom")));
        // Fatal: nothing but free is allowed any more.
        let reset = unsafe { call::<Calculator>(pointer, "fmi2Reset", all & !State::Fatal.bit(), |_| Status::Ok) };
        assert_eq!(reset, Status::Error);
        drop(unsafe { Box::from_raw(pointer as *mut Instance<Calculator>) });
    }

    #[test]
    fn snapshot_bytes_round_trip() {
        let mut inst = instance(Rc::new(RefCell::new(Vec::new())));
        inst.state = State::StepMode;
        assert_eq!(inst.do_step("step", 0.0, 0.5), Status::Ok);
        let snapshot = inst.snapshot();
        let bytes = snapshot.serialize();
        assert_eq!(bytes.len(), Snapshot::<Calculator>::serialized_size());
        let back = Snapshot::<Calculator>::deserialize(&bytes).unwrap();
        assert_eq!(back.serialize(), bytes);
        assert!(Snapshot::<Calculator>::deserialize(&bytes[1..]).is_err());
        // The warm starts are in it (flags 2 and 3 of the flag byte), and after one
        // step one sample of each in the recent forces (bits 0 and 3 of the last byte).
        assert_eq!(bytes.len(), 8 + 4 + 4 + 4 + 8 * VARIABLES.len() + 8 + 1 + 257);
        assert_eq!(bytes[bytes.len() - Calculator::SAVED_SIZE - 1] >> 2 & 3, 3);
        assert_eq!(bytes[bytes.len() - 1], 0b1001);
    }

    #[test]
    fn saved_warm_starts_round_trip_with_every_presence() {
        let forces = |k: f64| Some([k, k + 0.25, k + 0.5, k + 0.75]);
        for mask in [0u8, 0b101010, 0b010101, 0b111111] {
            let pick = |k: usize| forces(k as f64).filter(|_| mask >> k & 1 != 0);
            let saved = Saved {
                warm: TrajectoryWarmStart {
                    effector: pick(0),
                    midline: forces(9.0),
                    effector_recent: [pick(0), pick(1), pick(2)],
                    midline_recent: [pick(3), pick(4), pick(5)],
                },
                infeasible: mask & 1 != 0,
            };
            let mut bytes = Vec::new();
            let flags = Calculator::write_saved(&saved, &mut bytes);
            assert_eq!(bytes.len(), Calculator::SAVED_SIZE);
            assert_eq!(Calculator::read_saved(flags, &bytes).unwrap(), saved, "{mask:b}");
        }
    }

    #[test]
    fn tokens_differ_per_version_and_are_stable() {
        assert_ne!(token(FmiVersion::Fmi2), token(FmiVersion::Fmi3));
        assert_eq!(token(FmiVersion::Fmi2), token(FmiVersion::Fmi2));
        assert!(model_description(FmiVersion::Fmi2).contains(&token(FmiVersion::Fmi2)));
    }

    #[test]
    fn units_through_declared_types_and_one_for_dimensionless() {
        for version in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
            let xml = model_description(version);
            // No unit attribute on a variable: only type definitions carry units.
            let variables = &xml[xml.find("<ModelVariables>").unwrap()..];
            assert!(!variables.contains(" unit="), "{version:?}");
            assert!(xml.contains("<Unit name=\"1\">"));
            let omega = variables
                .lines()
                .skip_while(|l| !l.contains("\"omega_s\""))
                .take(3)
                .collect::<String>();
            assert!(omega.contains("declaredType=\"Dimensionless\""), "{omega}");
        }
        assert_eq!(
            model_description(FmiVersion::Fmi2)
                .matches("canNotUseMemoryManagementFunctions=\"true\"")
                .count(),
            2
        );
    }

    #[test]
    fn every_output_depends_on_time() {
        let xml = model_description(FmiVersion::Fmi3);
        assert_eq!(xml.matches("<Output ").count(), xml.matches("dependencies=\"0").count());
    }
}
