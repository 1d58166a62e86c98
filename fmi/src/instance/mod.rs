//! One FMU instance, shared by the FMI 2.0 and FMI 3.0 layers: the values, the call
//! state and what the model keeps between evaluations.
//!
//! Everything an instance needs lives in it (no global mutable state), so any number
//! of instances can run, each in its own thread.
//!
//! - [`state`]: the return status and the call-sequence state bits;
//! - [`logger`]: logging through the importer's callback;
//! - [`snapshot`]: the copy an FMU state holds, and its byte form;
//! - `evaluation`: building the model, evaluating, stepping, derivatives;
//! - `vectors`: the state vector, its derivatives and the event indicators;
//! - [`ffi`]: the instance behind a C pointer, the FMU states behind C pointers, C
//!   arrays and strings.

mod evaluation;
pub mod ffi;
pub mod logger;
pub mod snapshot;
pub mod state;
#[cfg(test)]
mod tests;
mod vectors;

pub use ffi::{call, guarded, slice, slice_mut, string};
pub use logger::{LogSink, Logger, LOG_CATEGORIES};
pub use snapshot::Snapshot;
pub use state::{Interface, State, Status};

use crate::variables::{start_values, Causality, Kind, Variable};
use crate::Model;

/// One FMU instance of model `M`.
pub struct Instance<M: Model> {
    /// The instance name given at instantiation.
    pub name: String,
    /// Model Exchange or Co-Simulation.
    pub interface: Interface,
    /// The call-sequence state.
    pub state: State,
    /// Every variable's value, indexed by value reference.
    pub values: Vec<f64>,
    /// Current time, s.
    pub time: f64,
    /// Logging.
    pub logger: Logger,
    /// The model built from the parameters (none before the first evaluation).
    model: Option<M>,
    /// What the model keeps between evaluations, while no model is built.
    saved: M::Saved,
    /// Outputs are stale (an input, a parameter, a state or the time changed).
    dirty: bool,
    /// The state derivatives and event indicators are stale (as `dirty`, but an
    /// evaluation of the derivatives alone clears it).
    derivatives_dirty: bool,
}
impl<M: Model> Instance<M> {
    /// A fresh instance with the start values.
    pub fn new(name: String, interface: Interface, logger: Logger) -> Self {
        Instance {
            name,
            interface,
            state: State::Instantiated,
            values: start_values(M::INFO.variables),
            time: 0.0,
            logger,
            model: None,
            saved: M::Saved::default(),
            dirty: true,
            derivatives_dirty: true,
        }
    }

    fn variables() -> &'static [Variable] {
        M::INFO.variables
    }

    /// Logs an error.
    pub fn error(&self, message: &str) {
        self.logger.log(Status::Error, "logStatusError", message);
    }

    /// Back to the start values, state Instantiated (`fmiXReset`). The built model is
    /// kept when the start parameters equal the ones it was built from.
    pub fn reset(&mut self) {
        self.values = start_values(Self::variables());
        self.time = 0.0;
        self.stale();
        self.state = State::Instantiated;
        self.load(&M::Saved::default());
        if !self.model.as_ref().is_some_and(|m| m.built_from(&self.values)) {
            self.model = None;
        }
    }

    /// What the model keeps between evaluations, built or not.
    fn saved(&self) -> M::Saved {
        self.model.as_ref().map_or_else(|| self.saved.clone(), M::save)
    }

    fn load(&mut self, saved: &M::Saved) {
        self.saved = saved.clone();
        if let Some(model) = self.model.as_mut() {
            model.load(saved);
        }
    }

    /// Checks that every value reference exists and has type `kind` (without
    /// allocating: this runs on every get and set); tells whether any is an output
    /// that an evaluation computes. The continuous states are outputs too, but after
    /// initialisation their values are the current ones (set by the importer or by
    /// the last step), so reading them alone evaluates nothing.
    fn check(&self, function: &str, vrs: &[u32], kind: Kind) -> Result<bool, Status> {
        let mut any_output = false;
        let states_current = !self.state.before_initialization_end();
        for &r in vrs {
            match Self::variables().get(r as usize) {
                Some(v) if v.kind == kind => {
                    let computed = !(states_current && M::INFO.states.contains(&r));
                    any_output |= v.causality == Causality::Output && computed;
                }
                Some(v) => {
                    self.error(&format!(
                        "{function}: variable {} (vr {r}) is of type {:?}, not {kind:?}",
                        v.name, v.kind
                    ));
                    return Err(Status::Error);
                }
                None => {
                    self.error(&format!("{function}: unknown value reference {r}"));
                    return Err(Status::Error);
                }
            }
        }
        Ok(any_output)
    }

    /// Sets values of type `kind`, `value(i)` for `vrs[i]`. Refuses outputs and
    /// time, parameters after initialisation (they are fixed), and NaN or infinite
    /// reals, naming the variable; nothing is changed then.
    pub fn set(&mut self, function: &str, kind: Kind, vrs: &[u32], value: &dyn Fn(usize) -> f64) -> Status {
        if let Err(status) = self.check(function, vrs, kind) {
            return status;
        }
        let parameters_settable = self.state.before_initialization_end();
        for (i, &r) in vrs.iter().enumerate() {
            let v = &Self::variables()[r as usize];
            let value = value(i);
            let problem = match v.causality {
                Causality::Output | Causality::Independent => {
                    Some(format!("{} is an {} and cannot be set", v.name, v.causality.name()))
                }
                Causality::Local => Some(format!("{} is computed by the unit and cannot be set", v.name)),
                Causality::Parameter if !parameters_settable => Some(format!(
                    "parameter {} is fixed after initialisation (reset the instance to change it)",
                    v.name
                )),
                _ if !value.is_finite() => Some(format!("{} = {value}: must be a finite number", v.name)),
                _ => None,
            };
            if let Some(problem) = problem {
                self.error(&format!("{function}: {problem}"));
                return Status::Error;
            }
        }
        for (i, &r) in vrs.iter().enumerate() {
            self.values[r as usize] = value(i);
        }
        self.stale();
        Status::Ok
    }

    /// Whether the current state may evaluate the model (not after an error, a
    /// termination or a failed step).
    fn can_evaluate(&self) -> bool {
        !matches!(
            self.state,
            State::Error | State::Fatal | State::Terminated | State::StepFailed
        )
    }

    /// Reads values of type `kind` into `out`, evaluating first when outputs are
    /// stale. Inputs the model cannot evaluate give `Discard` in Model Exchange (the
    /// importer may retry with other inputs) and zero outputs.
    pub fn get(&mut self, function: &str, kind: Kind, vrs: &[u32], out: &mut dyn FnMut(usize, f64)) -> Status {
        let wants_outputs = match self.check(function, vrs, kind) {
            Ok(any) => any,
            Err(status) => return status,
        };
        let mut status = Status::Ok;
        if self.dirty && wants_outputs && self.can_evaluate() {
            status = self.evaluate(function);
        }
        for (i, &r) in vrs.iter().enumerate() {
            let independent = Self::variables()[r as usize].causality == Causality::Independent;
            out(
                i,
                if independent {
                    self.time
                } else {
                    self.values[r as usize]
                },
            );
        }
        status
    }

    /// Marks every output stale.
    fn stale(&mut self) {
        self.dirty = true;
        self.derivatives_dirty = true;
    }

    /// Sets every output but the continuous states to zero (a failed evaluation:
    /// never NaN).
    fn zero_outputs(&mut self) {
        for (value, v) in self.values.iter_mut().zip(Self::variables()) {
            if v.causality == Causality::Output && !M::INFO.states.contains(&v.vr) {
                *value = 0.0;
            }
        }
    }

    /// A copy of the state.
    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            state: self.state,
            values: self.values.clone(),
            time: self.time,
            saved: self.saved(),
            dirty: self.dirty,
        }
    }

    /// Restores a copy, the call state with the values (FMI 2.0 section 2.1.8: the
    /// master may go back to a stored state after an Error or a Discard). The
    /// parameters change only together with the state: a copy taken before the end
    /// of initialisation brings the instance back before it, where they are settable
    /// anyway, so no fixed parameter ever changes in an initialised instance. The
    /// model is rebuilt (before what it saved is restored, so that the continuation
    /// is bit-identical) only for an initialised copy whose parameters differ; an
    /// uninitialised one builds it at `ExitInitializationMode`.
    pub fn restore(&mut self, function: &str, snapshot: &Snapshot<M>) -> Status {
        if !snapshot.state.belongs_to(self.interface) {
            self.error(&format!(
                "{function}: the state was saved in {:?}, which a {:?} instance has not",
                snapshot.state, self.interface
            ));
            return Status::Error;
        }
        self.values.clone_from(&snapshot.values);
        self.time = snapshot.time;
        self.dirty = snapshot.dirty;
        self.derivatives_dirty = snapshot.dirty;
        self.state = snapshot.state;
        let initialized = !snapshot.state.before_initialization_end();
        if initialized {
            if let Err(status) = self.ensure_model(function) {
                return status;
            }
        } else if !self.model.as_ref().is_some_and(|m| m.built_from(&self.values)) {
            self.model = None;
        }
        self.load(&snapshot.saved);
        Status::Ok
    }

    /// Moves to `state` (the enter/terminate functions whose only work is the move).
    pub fn enter(&mut self, state: State) -> Status {
        self.state = state;
        Status::Ok
    }

    /// Refuses a capability the description declares absent: Error, naming `why`.
    pub fn unsupported(&self, function: &str, why: &str) -> Status {
        self.error(&format!("{function}: not supported ({why})"));
        Status::Error
    }

    /// For the getters and setters of a type the unit has no variables of: an empty
    /// call is fine, any value reference is an Error saying the unit has no `what`.
    pub fn no_variables(&self, function: &str, nvr: usize, what: &str) -> Status {
        if nvr == 0 {
            Status::Ok
        } else {
            self.error(&format!("{function}: the unit has no {what}"));
            Status::Error
        }
    }
}
