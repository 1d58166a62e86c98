//! Building the model from the parameters, evaluating it, stepping it, and its
//! derivatives.

use super::{Instance, Interface, Logger, State, Status};
use crate::Model;

impl<M: Model> Instance<M> {
    /// Builds the model from the parameters when they changed (or never were).
    pub(super) fn ensure_model(&mut self, function: &str) -> Result<&mut M, Status> {
        if !self.model.as_ref().is_some_and(|m| m.built_from(&self.values)) {
            match M::build(&self.values) {
                Ok(model) => {
                    self.logger.log(Status::Ok, "logEvents", &model.built_message());
                    self.saved = model.save();
                    self.model = Some(model);
                }
                Err(e) => {
                    self.error(&format!("{function}: bad parameter {e}"));
                    return Err(Status::Error);
                }
            }
        }
        Ok(self.model.as_mut().expect("just built"))
    }

    /// Runs `body` on the model (built first when the parameters changed) with the
    /// values and the logger; the outputs are current afterwards.
    pub(super) fn with_model(
        &mut self,
        function: &str,
        body: impl FnOnce(&mut M, &mut [f64], &Logger) -> Status,
    ) -> Status {
        if let Err(status) = self.ensure_model(function) {
            self.zero_outputs();
            return status;
        }
        let model = self.model.as_mut().expect("ensured");
        let status = body(model, &mut self.values, &self.logger);
        self.dirty = false;
        self.derivatives_dirty = false;
        status
    }

    /// Evaluates the model at the current time with the current inputs and states.
    pub fn evaluate(&mut self, function: &str) -> Status {
        let time = self.time;
        self.with_model(function, |model, values, logger| {
            model.evaluate(values, time, function, logger)
        })
    }

    /// Leaves initialisation: builds the model and computes the first outputs.
    pub fn exit_initialization(&mut self, function: &str) -> Status {
        let status = self.evaluate(function);
        if status >= Status::Error {
            return status;
        }
        self.state = match self.interface {
            Interface::ModelExchange => State::EventMode,
            Interface::CoSimulation => State::StepMode,
        };
        status
    }

    /// Sets the time (Model Exchange); outputs follow it.
    pub fn set_time(&mut self, time: f64) -> Status {
        if !time.is_finite() {
            self.error(&format!("SetTime: time = {time}: must be a finite number"));
            return Status::Error;
        }
        self.time = time;
        self.stale();
        Status::Ok
    }

    /// One Co-Simulation step from `current` by `step`: the outputs at the end of the
    /// step, with the inputs as set before it.
    pub fn do_step(&mut self, function: &str, current: f64, step: f64) -> Status {
        if !current.is_finite() || !step.is_finite() || step < 0.0 {
            self.error(&format!(
                "{function}: communication point {current} and step size {step} must be finite, step >= 0"
            ));
            return Status::Error;
        }
        let tolerance = 1e-9 * current.abs().max(1.0);
        if (current - self.time).abs() > tolerance {
            self.error(&format!(
                "{function}: current communication point {current} differs from the time of the unit {}",
                self.time
            ));
            return Status::Error;
        }
        self.time = current + step;
        self.stale();
        let status = self.with_model(function, |model, values, logger| {
            model.step(values, current, step, function, logger)
        });
        if status == Status::Discard {
            // The step did not happen: a retry starts from the same point.
            self.time = current;
        } else if M::STEP_LEAVES_OUTPUTS_STALE {
            // The outputs at the end of the step follow from its states: computed
            // when the master reads one.
            self.stale();
        }
        status
    }

    /// Evaluates the derivatives and event indicators when they are stale, where
    /// evaluating is allowed (the other outputs stay stale).
    pub(super) fn refresh_derivatives(&mut self, function: &str) -> Status {
        if !(self.derivatives_dirty && self.can_evaluate()) {
            return Status::Ok;
        }
        let time = self.time;
        let dirty = self.dirty;
        let status = self.with_model(function, |model, values, logger| {
            model.derivatives(values, time, function, logger)
        });
        self.dirty = dirty;
        status
    }

    /// The directional derivative `out = J seed` (`seed` over the knowns, `out` over
    /// the unknowns), or the adjoint `out = J^T seed` (`seed` over the unknowns, `out`
    /// over the knowns).
    pub fn derivative(
        &mut self,
        function: &str,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
        adjoint: bool,
    ) -> Status {
        if !M::INFO.provides_derivatives {
            return self.unsupported(function, "the unit provides no derivatives");
        }
        let (seeds, outs) = if adjoint {
            (unknowns.len(), knowns.len())
        } else {
            (knowns.len(), unknowns.len())
        };
        if seed.len() != seeds || out.len() != outs {
            self.error(&format!(
                "{function}: {} seeds and {} results for {} unknowns and {} knowns",
                seed.len(),
                out.len(),
                unknowns.len(),
                knowns.len()
            ));
            return Status::Error;
        }
        let j = match self.jacobian(function, unknowns, knowns) {
            Ok(j) => j,
            Err(status) => return status,
        };
        let n = knowns.len();
        for (i, slot) in out.iter_mut().enumerate() {
            *slot = if adjoint {
                (0..unknowns.len()).map(|u| j[u * n + i] * seed[u]).sum()
            } else {
                (0..n).map(|k| j[i * n + k] * seed[k]).sum()
            };
        }
        Status::Ok
    }

    /// `J[u][k] = d unknowns[u] / d knowns[k]` at the current point, evaluating first
    /// when stale.
    pub(super) fn jacobian(&mut self, function: &str, unknowns: &[u32], knowns: &[u32]) -> Result<Vec<f64>, Status> {
        if let Err(e) = M::check_derivative(function, unknowns, knowns) {
            self.error(&e);
            return Err(Status::Error);
        }
        if self.dirty {
            let status = self.evaluate(function);
            if status >= Status::Discard {
                return Err(status);
            }
        }
        let time = self.time;
        let Some(model) = self.model.as_mut() else {
            self.error(&format!("{function}: the unit is not initialised"));
            return Err(Status::Error);
        };
        model.jacobian(&self.values, time, unknowns, knowns).map_err(|e| {
            self.logger
                .log(Status::Discard, "logStatusDiscard", &format!("{function}: {e}"));
            Status::Discard
        })
    }
}
