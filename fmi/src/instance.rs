//! One FMU instance, shared by the FMI 2.0 and FMI 3.0 layers: the values, the call
//! state, logging, evaluation and the FMU state snapshots.
//!
//! Everything an instance needs lives in it (no global mutable state), so any number
//! of instances can run, each in its own thread.

use std::ffi::{c_char, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::variables::{start_values, Causality, Kind, Variable};
use crate::{read_f64s, write_f64s, Model};

/// The log categories every unit declares (their descriptions are the model's,
/// [`crate::ModelInfo::log_descriptions`]). Messages of the status categories are
/// always sent to the importer's callback when it has one; `logEvents` and `logCalls`
/// only when logging is on and the category is enabled.
pub const LOG_CATEGORIES: [&str; 6] = [
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logCalls",
];

/// Return status, with the numbering FMI 2.0 and FMI 3.0 share.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
#[repr(i32)]
pub enum Status {
    /// All well.
    Ok = 0,
    /// Computation continues; something was logged.
    Warning = 1,
    /// This call could not be carried out; it may be retried.
    Discard = 2,
    /// The instance is in the error state until reset.
    Error = 3,
    /// The instance cannot be used any more.
    Fatal = 4,
}

/// The call-sequence state: the union of the FMI 2.0 and FMI 3.0 state machines,
/// as bits so that each function's allowed states are one mask.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum State {
    /// After instantiation.
    Instantiated = 1,
    /// Between enter and exit initialisation mode.
    InitializationMode = 2,
    /// Model Exchange event mode.
    EventMode = 4,
    /// Model Exchange continuous-time mode.
    ContinuousTimeMode = 8,
    /// Co-Simulation, ready for a step (FMI 2 stepComplete, FMI 3 Step Mode).
    StepMode = 16,
    /// Co-Simulation step discarded (FMI 2 stepFailed).
    StepFailed = 32,
    /// After terminate.
    Terminated = 64,
    /// After an Error status: only reset, free, getters and FMU state restore.
    Error = 128,
    /// After a Fatal status: only free.
    Fatal = 256,
}

impl State {
    /// Every state, in bit order.
    pub const ALL: [State; 9] = [
        State::Instantiated,
        State::InitializationMode,
        State::EventMode,
        State::ContinuousTimeMode,
        State::StepMode,
        State::StepFailed,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    /// The bit of this state in an allowed-state mask.
    pub fn bit(self) -> u32 {
        self as u32
    }

    /// The state whose bit is `bit` (reading a serialised FMU state).
    pub fn from_bit(bit: u32) -> Option<State> {
        State::ALL.into_iter().find(|s| s.bit() == bit)
    }

    /// Whether the parameters are still settable (before `ExitInitializationMode`).
    pub fn before_initialization_end(self) -> bool {
        matches!(self, State::Instantiated | State::InitializationMode)
    }

    /// Whether an instance of `interface` can be in this state (a Model Exchange
    /// instance never steps; a Co-Simulation one has no event or continuous-time mode).
    fn belongs_to(self, interface: Interface) -> bool {
        match self {
            State::EventMode | State::ContinuousTimeMode => interface == Interface::ModelExchange,
            State::StepMode | State::StepFailed => interface == Interface::CoSimulation,
            _ => true,
        }
    }
}

/// Model Exchange or Co-Simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    /// Model Exchange: the importer sets the time and reads the outputs.
    ModelExchange,
    /// Co-Simulation: the unit advances in `doStep`.
    CoSimulation,
}

/// The importer's log callback, wrapped: `(status, category, message)`.
pub type LogSink = Box<dyn Fn(Status, &str, &str)>;

/// Logging through the importer's callback with its declared categories.
pub struct Logger {
    sink: Option<LogSink>,
    logging_on: bool,
    enabled: [bool; LOG_CATEGORIES.len()],
}

impl Logger {
    /// A logger that forwards to `sink`; with `logging_on`, every category but the
    /// verbose `logCalls` is enabled (that one only on request through
    /// `fmiXSetDebugLogging`).
    pub fn new(sink: Option<LogSink>, logging_on: bool) -> Self {
        Logger {
            sink,
            logging_on,
            enabled: std::array::from_fn(|i| LOG_CATEGORIES[i] != "logCalls"),
        }
    }

    fn category_enabled(&self, category: &str) -> bool {
        LOG_CATEGORIES
            .iter()
            .position(|name| *name == category)
            .is_some_and(|i| self.enabled[i])
    }

    /// Sends a message. Errors and fatal messages always go to the callback (an
    /// importer needs them to tell the user why a call failed); every other message,
    /// Warning and Discard included, only when logging is on and its category
    /// enabled (FMI 2.0 section 2.1.5, FMI 3.0 section 2.3.5).
    pub fn log(&self, status: Status, category: &str, message: &str) {
        let Some(sink) = &self.sink else { return };
        let always = status >= Status::Error;
        if always || (self.logging_on && self.category_enabled(category)) {
            sink(status, category, message);
        }
    }

    /// `fmiXSetDebugLogging`: switches debug logging and, when `categories` is not
    /// empty, enables exactly those categories. Unknown names are an error.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        self.logging_on = on;
        if categories.is_empty() {
            self.enabled = [on; LOG_CATEGORIES.len()];
            return Ok(());
        }
        let mut enabled = [false; LOG_CATEGORIES.len()];
        for name in categories {
            let i = LOG_CATEGORIES
                .iter()
                .position(|known| known == name)
                .ok_or_else(|| format!("unknown log category \"{name}\""))?;
            enabled[i] = on;
        }
        self.enabled = enabled;
        Ok(())
    }

    /// Whether `logCalls` messages would be sent (to avoid formatting them otherwise).
    pub fn calls_enabled(&self) -> bool {
        self.sink.is_some() && self.logging_on && self.category_enabled("logCalls")
    }
}

/// A copy of everything that determines the future of an instance, the state of the
/// call sequence included (restoring a copy restores the state machine too).
#[derive(Debug, Clone)]
pub struct Snapshot<M: Model> {
    state: State,
    values: Vec<f64>,
    time: f64,
    saved: M::Saved,
    dirty: bool,
}

/// The serialised FMU state: the model's magic and version (u32), the variable count
/// (u32), the call state (u32, its [`State`] bit), the values, the time, a flag byte
/// (bit 0 dirty, the model's 7 flag bits above) and the model's bytes
/// ([`Model::write_saved`]), all little-endian.
impl<M: Model> Snapshot<M> {
    /// Serialised size in bytes.
    pub fn serialized_size() -> usize {
        8 + 4 + 4 + 4 + 8 * M::INFO.variables.len() + 8 + 1 + M::SAVED_SIZE
    }

    /// The versioned byte form.
    pub fn serialize(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(Self::serialized_size());
        out.extend_from_slice(M::INFO.state_magic);
        out.extend_from_slice(&M::INFO.state_version.to_le_bytes());
        out.extend_from_slice(&(self.values.len() as u32).to_le_bytes());
        out.extend_from_slice(&self.state.bit().to_le_bytes());
        write_f64s(&self.values, &mut out);
        out.extend_from_slice(&self.time.to_le_bytes());
        let flags_at = out.len();
        out.push(0);
        let flags = M::write_saved(&self.saved, &mut out);
        out[flags_at] = self.dirty as u8 | flags << 1;
        out
    }

    /// Reads the byte form back; checks magic, version and size.
    pub fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        let count = M::INFO.variables.len();
        if bytes.len() != Self::serialized_size() {
            return Err(format!(
                "serialized state has {} bytes, expected {}",
                bytes.len(),
                Self::serialized_size()
            ));
        }
        if &bytes[..8] != M::INFO.state_magic {
            return Err(format!("not a serialized {} state", M::INFO.identifier));
        }
        let u32_at = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes"));
        let version = M::INFO.state_version;
        if u32_at(8) != version {
            return Err(format!(
                "serialized state version {} is not supported (expected {version})",
                u32_at(8)
            ));
        }
        if u32_at(12) as usize != count {
            return Err(format!(
                "serialized state has {} variables, expected {count}",
                u32_at(12)
            ));
        }
        let state = State::from_bit(u32_at(16))
            .ok_or_else(|| format!("serialized state has an unknown call state {}", u32_at(16)))?;
        let mut at = 20;
        let values = (0..count).map(|i| read_f64s::<1>(&bytes[at + 8 * i..])[0]).collect();
        at += 8 * count;
        let [time] = read_f64s::<1>(&bytes[at..]);
        at += 8;
        let flags = bytes[at];
        at += 1;
        Ok(Snapshot {
            state,
            values,
            time,
            saved: M::read_saved(flags >> 1, &bytes[at..])?,
            dirty: flags & 1 != 0,
        })
    }
}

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
    /// stale. A pose that cannot be evaluated gives `Discard` in Model Exchange (the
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

    /// Builds the model from the parameters when they changed (or never were).
    fn ensure_model(&mut self, function: &str) -> Result<&mut M, Status> {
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

    /// Runs `body` on the model (built first when the parameters changed) with the
    /// values and the logger; the outputs are current afterwards.
    fn with_model(&mut self, function: &str, body: impl FnOnce(&mut M, &mut [f64], &Logger) -> Status) -> Status {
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
    fn jacobian(&mut self, function: &str, unknowns: &[u32], knowns: &[u32]) -> Result<Vec<f64>, Status> {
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

    /// Checks the length `n` of a state vector (`expected` states) or of the event
    /// indicators; an Error names both.
    fn check_length(&self, function: &str, n: usize, expected: usize, what: &str) -> Result<(), Status> {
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

    /// Evaluates the derivatives and event indicators when they are stale, where
    /// evaluating is allowed (the other outputs stay stale).
    fn refresh_derivatives(&mut self, function: &str) -> Status {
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
    fn read_vector(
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

    /// `fmiXSetDebugLogging` from its C arguments.
    ///
    /// # Safety
    /// `categories` must point to `n` null or NUL-terminated strings when `n > 0`.
    pub unsafe fn set_debug_logging(
        &mut self,
        function: &str,
        on: bool,
        categories: *const *const c_char,
        n: usize,
    ) -> Status {
        let Some(pointers) = (unsafe { slice(categories, n) }) else {
            self.error(&format!("{function}: categories is null"));
            return Status::Error;
        };
        let names: Vec<String> = pointers
            .iter()
            .map(|&p| unsafe { string(p) }.unwrap_or_default())
            .collect();
        match self.logger.set_debug_logging(on, &names) {
            Ok(()) => Status::Ok,
            Err(e) => {
                self.error(&format!("{function}: {e}"));
                Status::Error
            }
        }
    }

    // The FMU state functions of both standards, from their C arguments. `term` is
    // the standard's spelling in messages ("FMUstate" in FMI 2, "FMUState" in FMI 3);
    // a state pointer is a `Box<Snapshot>` made here and freed by `free_fmu_state`.

    /// `fmiXGetFMUstate`: a copy of the state into `*slot` (reusing the copy there
    /// when it is one already).
    ///
    /// # Safety
    /// `slot` must be null or valid, and `*slot` null or a state from this library.
    pub unsafe fn get_fmu_state(&self, function: &str, term: &str, slot: *mut *mut c_void) -> Status {
        let Some(slot) = (unsafe { slot.as_mut() }) else {
            self.error(&format!("{function}: {term} is null"));
            return Status::Error;
        };
        let snapshot = self.snapshot();
        if slot.is_null() {
            *slot = Box::into_raw(Box::new(snapshot)) as *mut c_void;
        } else {
            // SAFETY: the caller guarantees a state from this library.
            unsafe { *(*slot as *mut Snapshot<M>) = snapshot };
        }
        Status::Ok
    }

    /// `fmiXSetFMUstate`: restores the state behind `state`.
    ///
    /// # Safety
    /// `state` must be null or a state from this library.
    pub unsafe fn set_fmu_state(&mut self, function: &str, term: &str, state: *mut c_void) -> Status {
        match unsafe { (state as *const Snapshot<M>).as_ref() } {
            Some(snapshot) => self.restore(function, snapshot),
            None => {
                self.error(&format!("{function}: {term} is null"));
                Status::Error
            }
        }
    }

    /// `fmiXFreeFMUstate`: frees `*slot` (if any) and nulls it.
    ///
    /// # Safety
    /// `slot` must be null or valid, and `*slot` null or a state from this library
    /// not yet freed.
    pub unsafe fn free_fmu_state(slot: *mut *mut c_void) -> Status {
        if let Some(slot) = unsafe { slot.as_mut() } {
            if !slot.is_null() {
                drop(unsafe { Box::from_raw(*slot as *mut Snapshot<M>) });
                *slot = std::ptr::null_mut();
            }
        }
        Status::Ok
    }

    /// `fmiXSerializedFMUstateSize`: every state has the same size.
    ///
    /// # Safety
    /// `size` must be null or valid.
    pub unsafe fn serialized_fmu_state_size(&self, function: &str, size: *mut usize) -> Status {
        match unsafe { size.as_mut() } {
            Some(size) => {
                *size = Snapshot::<M>::serialized_size();
                Status::Ok
            }
            None => {
                self.error(&format!("{function}: size is null"));
                Status::Error
            }
        }
    }

    /// `fmiXSerializeFMUstate`: the versioned byte form of [`Snapshot`] into the
    /// `size` bytes at `bytes`, which must be exactly its size.
    ///
    /// # Safety
    /// `state` must be null or a state from this library; `bytes` null or `size`
    /// writable bytes.
    pub unsafe fn serialize_fmu_state(
        &self,
        function: &str,
        term: &str,
        state: *mut c_void,
        bytes: *mut u8,
        size: usize,
    ) -> Status {
        let (Some(snapshot), Some(out)) = (unsafe { (state as *const Snapshot<M>).as_ref() }, unsafe {
            slice_mut(bytes, size)
        }) else {
            self.error(&format!("{function}: {term} or serializedState is null"));
            return Status::Error;
        };
        let data = snapshot.serialize();
        if data.len() != size {
            self.error(&format!("{function}: size is {size}, must be {}", data.len()));
            return Status::Error;
        }
        out.copy_from_slice(&data);
        Status::Ok
    }

    /// `fmiXDeSerializeFMUstate`: a new state in `*slot` from the `size` bytes at
    /// `bytes`.
    ///
    /// # Safety
    /// `bytes` must be null or `size` readable bytes; `slot` null or valid.
    pub unsafe fn deserialize_fmu_state(
        &self,
        function: &str,
        term: &str,
        bytes: *const u8,
        size: usize,
        slot: *mut *mut c_void,
    ) -> Status {
        let (Some(data), Some(slot)) = (unsafe { slice(bytes, size) }, unsafe { slot.as_mut() }) else {
            self.error(&format!("{function}: serializedState or {term} is null"));
            return Status::Error;
        };
        match Snapshot::<M>::deserialize(data) {
            Ok(snapshot) => {
                *slot = Box::into_raw(Box::new(snapshot)) as *mut c_void;
                Status::Ok
            }
            Err(e) => {
                self.error(&format!("{function}: {e}"));
                Status::Error
            }
        }
    }
}

/// Runs `body` on the instance behind `pointer` if the current state is in
/// `allowed`: logs and returns Error otherwise. A panic in `body` is caught, logged
/// and turned into Fatal; it never unwinds into the importer. Error and Fatal results
/// move the instance into the matching state, as the standards say.
///
/// # Safety
/// `pointer` must be null or an instance returned by this library and not yet freed,
/// used by one thread at a time.
pub unsafe fn call<M: Model>(
    pointer: *mut c_void,
    function: &str,
    allowed: u32,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> Status {
    if pointer.is_null() {
        return Status::Error;
    }
    // SAFETY: the caller guarantees a live instance used by one thread.
    let instance = unsafe { &mut *(pointer as *mut Instance<M>) };
    if instance.logger.calls_enabled() {
        instance.logger.log(Status::Ok, "logCalls", function);
    }
    if instance.state.bit() & allowed == 0 {
        let message = format!(
            "{function}: illegal call sequence (not allowed in state {:?})",
            instance.state
        );
        instance.error(&message);
        if instance.state != State::Fatal {
            instance.state = State::Error;
        }
        return Status::Error;
    }
    let result = catch_unwind(AssertUnwindSafe(|| body(&mut *instance)));
    match result {
        Ok(status) => {
            match status {
                Status::Error => instance.state = State::Error,
                Status::Fatal => instance.state = State::Fatal,
                _ => {}
            }
            status
        }
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            instance.state = State::Fatal;
            instance.logger.log(
                Status::Fatal,
                "logStatusFatal",
                &format!("{function}: internal error: {what}"),
            );
            Status::Fatal
        }
    }
}

/// Runs `body` catching panics, for functions without an instance (instantiate).
pub fn guarded<T>(fallback: T, body: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(fallback)
}

/// Reads a C array; null with `n = 0` is an empty slice.
///
/// # Safety
/// `pointer` must point to `n` valid elements when `n > 0`.
pub unsafe fn slice<'a, T>(pointer: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if pointer.is_null() {
        None
    } else {
        // SAFETY: the caller guarantees n valid elements.
        Some(unsafe { std::slice::from_raw_parts(pointer, n) })
    }
}

/// A writable C array; null with `n = 0` is an empty slice.
///
/// # Safety
/// `pointer` must point to `n` valid, writable elements when `n > 0`.
pub unsafe fn slice_mut<'a, T>(pointer: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if pointer.is_null() {
        None
    } else {
        // SAFETY: the caller guarantees n valid elements.
        Some(unsafe { std::slice::from_raw_parts_mut(pointer, n) })
    }
}

/// Reads a C string (lossy), `None` for null.
///
/// # Safety
/// `pointer` must be null or a NUL-terminated string.
pub unsafe fn string(pointer: *const c_char) -> Option<String> {
    if pointer.is_null() {
        None
    } else {
        // SAFETY: the caller guarantees a NUL-terminated string.
        Some(
            unsafe { std::ffi::CStr::from_ptr(pointer) }
                .to_string_lossy()
                .into_owned(),
        )
    }
}
