//! The continuous states, their derivatives, their nominals and the event indicators
//! as whole vectors.

use super::{Instance, Status};
use crate::Model;

impl<M: Model> Instance<M> {
    /// Checks the length `n` of a state vector (`expected` states) or of the event
    /// indicators; an Error names both.
    pub(super) fn check_length(&self, function: &str, n: usize, expected: usize, what: &str) -> Result<(), Status> {
        if n == expected {
            return Ok(());
        }
        if M::INFO.states.is_empty() && M::INFO.event_indicators.is_empty() {
            self.error(&format!(
                "{function}: the unit has no continuous states or event indicators (n must be 0, got {n})"
            ));
        } else {
            self.error(&format!(
                "{function}: the unit has {expected} {what} (n must be {expected}, got {n})"
            ));
        }
        Err(Status::Error)
    }

    /// `fmiXGetContinuousStates` (`derivatives = false`) and
    /// `fmiXGetDerivatives` / `fmi3GetContinuousStateDerivatives` (`true`) into `out`.
    pub fn get_states(&mut self, function: &str, out: Option<&mut [f64]>, derivatives: bool) -> Status {
        let vrs = if derivatives {
            M::INFO.derivatives
        } else {
            M::INFO.states
        };
        self.read_vector(function, out, vrs, "continuous states", derivatives)
    }

    /// `fmiXGetEventIndicators` into `out`.
    pub fn get_event_indicators(&mut self, function: &str, out: Option<&mut [f64]>) -> Status {
        self.read_vector(function, out, M::INFO.event_indicators, "event indicators", true)
    }

    /// The values of `vrs` into `out`, after an evaluation when `computed` ones are
    /// stale.
    pub(super) fn read_vector(
        &mut self,
        function: &str,
        out: Option<&mut [f64]>,
        vrs: &[u32],
        what: &str,
        computed: bool,
    ) -> Status {
        let Some(out) = out else {
            self.error(&format!("{function}: null argument"));
            return Status::Error;
        };
        if let Err(status) = self.check_length(function, out.len(), vrs.len(), what) {
            return status;
        }
        let status = if computed {
            self.refresh_derivatives(function)
        } else {
            Status::Ok
        };
        for (slot, &r) in out.iter_mut().zip(vrs) {
            *slot = self.values[r as usize];
        }
        status
    }

    /// `fmiXGetNominalsOfContinuousStates`: 1 for every state.
    pub fn get_nominals(&self, function: &str, out: Option<&mut [f64]>) -> Status {
        let Some(out) = out else {
            self.error(&format!("{function}: null argument"));
            return Status::Error;
        };
        if let Err(status) = self.check_length(function, out.len(), M::INFO.states.len(), "continuous states") {
            return status;
        }
        out.fill(1.0);
        Status::Ok
    }

    /// `fmiXSetContinuousStates`: finite values only, naming the state.
    pub fn set_states(&mut self, function: &str, x: Option<&[f64]>) -> Status {
        let Some(x) = x else {
            self.error(&format!("{function}: null argument"));
            return Status::Error;
        };
        let states = M::INFO.states;
        if let Err(status) = self.check_length(function, x.len(), states.len(), "continuous states") {
            return status;
        }
        if let Some((value, &r)) = x.iter().zip(states).find(|(value, _)| !value.is_finite()) {
            let name = Self::variables()[r as usize].name;
            self.error(&format!("{function}: {name} = {value}: must be a finite number"));
            return Status::Error;
        }
        for (&value, &r) in x.iter().zip(states) {
            self.values[r as usize] = value;
        }
        self.stale();
        Status::Ok
    }
}
