//! # cablestab-fmi
//!
//! The model-independent part of the cablestab FMUs, after the split of the Modelica
//! Association's Reference FMUs (`model.c` beside `fmi2Functions.c` and
//! `fmi3Functions.c`): the call-sequence state machine with one allowed-state mask per
//! function, logging, FMU state snapshots, every function of the FMI 2.0 and FMI 3.0
//! headers as a generic `unsafe fn name<M: Model>(..)`, and `modelDescription.xml`
//! written from the model's variable table.
//!
//! Nothing here is `#[no_mangle]`: a `cdylib` exports every such symbol of its `rlib`
//! dependencies, and two FMUs export the same names. Each FMU crate implements
//! [`Model`] and calls [`export_fmi!`] once, which expands one list of every function
//! (name, arguments, result) into the thin `#[no_mangle] extern "C"` wrappers for its
//! model. Each function takes its name string and allowed-state mask from its name
//! alone (`function!`, after Reference-FMUs' `BEGIN_FUNCTION`).
//!
//! - [`variables`]: the kinds a variable table is made of;
//! - [`description`]: `modelDescription.xml` (both standards) and
//!   `documentation/index.html` from [`ModelInfo`];
//! - [`instance`]: one instance (values, call state, logging, snapshots, panic guard);
//! - [`fmi2`], [`fmi3`]: the functions of both standards with their masks.

/// The name string and the allowed-state mask of an FMI function from its name, after
/// Reference-FMUs' `BEGIN_FUNCTION(F)` (`#F` and `MASK_##F`): `named!(fmi2Terminate)` is
/// `("fmi2Terminate", mask::fmi2Terminate)`, `mask` being the calling standard's module.
macro_rules! named {
    ($name:ident) => {
        (stringify!($name), mask::$name)
    };
}

/// The body of an FMI function that takes an instance, after Reference-FMUs'
/// `BEGIN_FUNCTION(F)` .. `END_FUNCTION()`: `function!(fmi2Terminate(c), |inst| body)`
/// runs `body` on the instance behind `c` through [`instance::call`] (the allowed-state
/// check, the panic guard) with the name and mask of [`named!`], and converts the status
/// with the calling module's `status`. In `|inst, function| body`, `function` is the
/// name string.
macro_rules! function {
    ($name:ident($instance:expr), |$inst:pat_param $(, $function:ident)?| $body:expr) => {{
        let (name, mask) = named!($name);
        status(unsafe {
            $crate::instance::call::<M>($instance, name, mask, |$inst| {
                $(let $function = name;)?
                $body
            })
        })
    }};
}

pub mod description;
mod export;
pub mod fmi2;
pub mod fmi3;
pub mod instance;
pub mod variables;

use instance::{Logger, Status};
use variables::Variable;

/// What the description and the instance need to know about a model: fixed facts,
/// one constant per model ([`Model::INFO`]).
#[derive(Debug)]
pub struct ModelInfo {
    /// The model identifier: the binary's file name and the FMU's name.
    pub identifier: &'static str,
    /// The one-line `description` attribute of the model description.
    pub description: &'static str,
    /// What `documentation/index.html` says about the model before the variable
    /// table (HTML paragraphs).
    pub documentation: &'static str,
    /// The description of each log category, in the order of
    /// [`instance::LOG_CATEGORIES`].
    pub log_descriptions: [&'static str; instance::LOG_CATEGORIES.len()],
    /// Every variable, value references equal to the indices.
    pub variables: &'static [Variable],
    /// The continuous states (value references), in the order of the state vector.
    pub states: &'static [u32],
    /// The time derivative of each state (value references, each with
    /// `derivative_of` the state).
    pub derivatives: &'static [u32],
    /// The event indicators (value references of real outputs), in order.
    pub event_indicators: &'static [u32],
    /// Whether every output depends on time (a built-in trajectory).
    pub outputs_depend_on_time: bool,
    /// `DefaultExperiment`: start, stop and step size, s.
    pub default_experiment: [f64; 3],
    /// Directional (and, in FMI 3, adjoint) derivatives of the outputs are provided.
    pub provides_derivatives: bool,
    /// The first 8 bytes of a serialised FMU state.
    pub state_magic: &'static [u8; 8],
    /// The version of the serialised FMU state.
    pub state_version: u32,
    /// The `generationTool` attribute.
    pub generation_tool: &'static str,
}

/// A model behind the generic FMI layer. The instance keeps every variable's value in
/// one array indexed by value reference (`values`); the continuous states are
/// variables too, so a snapshot of the values holds them.
pub trait Model: Sized + 'static {
    /// What the model keeps between evaluations besides the values (warm starts,
    /// flags), which an FMU state saves and restores.
    type Saved: Clone + Default + std::fmt::Debug;
    /// The facts of the model.
    const INFO: ModelInfo;
    /// Size in bytes of a serialised [`Self::Saved`].
    const SAVED_SIZE: usize;
    /// Whether [`Model::step`] advances the states only, leaving the other outputs to
    /// the next read (a master that reads only the states pays for no evaluation).
    const STEP_LEAVES_OUTPUTS_STALE: bool = false;

    /// The model for the parameter values in `values`, validated; the error names the
    /// parameter as the user knows it.
    fn build(values: &[f64]) -> Result<Self, String>;
    /// Whether this model was built from the parameter values in `values` (compared
    /// bit for bit: a parameter set to the same value keeps the model).
    fn built_from(&self, values: &[f64]) -> bool;
    /// The `logEvents` line after building.
    fn built_message(&self) -> String;
    /// Evaluates at `time` with the inputs and states in `values` and writes every
    /// output. The status says how it went (and what was logged): Warning or
    /// Discard are logged here, through `logger`.
    fn evaluate(&mut self, values: &mut [f64], time: f64, function: &str, logger: &Logger) -> Status;
    /// Writes the state derivatives and the event indicators only (the Model
    /// Exchange solver's fast path); by default the whole [`Model::evaluate`].
    fn derivatives(&mut self, values: &mut [f64], time: f64, function: &str, logger: &Logger) -> Status {
        self.evaluate(values, time, function, logger)
    }
    /// One Co-Simulation step from `time` by `step` with the inputs held, then the
    /// outputs at `time + step` (or only the states, with
    /// [`Model::STEP_LEAVES_OUTPUTS_STALE`]). On Discard the values of the states are
    /// those at `time` (the step did not happen). By default (no states) the
    /// evaluation at the end of the step.
    fn step(&mut self, values: &mut [f64], time: f64, step: f64, function: &str, logger: &Logger) -> Status {
        self.evaluate(values, time + step, function, logger)
    }
    /// Checks the arguments of a derivative request before anything is evaluated.
    fn check_derivative(function: &str, _unknowns: &[u32], _knowns: &[u32]) -> Result<(), String> {
        Err(format!("{function}: not supported (the unit provides no derivatives)"))
    }
    /// `J[u][k] = d unknowns[u] / d knowns[k]` at the current point, row-major.
    fn jacobian(
        &mut self,
        _values: &[f64],
        _time: f64,
        _unknowns: &[u32],
        _knowns: &[u32],
    ) -> Result<Vec<f64>, String> {
        Err("the unit provides no derivatives".into())
    }
    /// What the next evaluation needs from the previous ones.
    fn save(&self) -> Self::Saved;
    /// Restores what [`Model::save`] gave.
    fn load(&mut self, saved: &Self::Saved);
    /// Appends the bytes of `saved` (exactly [`Model::SAVED_SIZE`]) to `out` and
    /// returns up to 7 flag bits stored in the state's flag byte.
    fn write_saved(saved: &Self::Saved, out: &mut Vec<u8>) -> u8;
    /// Reads what [`Model::write_saved`] wrote (`bytes` has [`Model::SAVED_SIZE`]).
    fn read_saved(flags: u8, bytes: &[u8]) -> Result<Self::Saved, String>;
}

/// Little-endian `f64`s at `bytes` (the serialised state's number format).
pub fn read_f64s<const N: usize>(bytes: &[u8]) -> [f64; N] {
    std::array::from_fn(|i| f64::from_le_bytes(bytes[8 * i..8 * i + 8].try_into().expect("8 bytes")))
}

/// Appends `values` little-endian to `out`.
pub fn write_f64s(values: &[f64], out: &mut Vec<u8>) {
    for v in values {
        out.extend_from_slice(&v.to_le_bytes());
    }
}
