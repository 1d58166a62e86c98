//! # cablestab-fmu
//!
//! The cablestab core as an FMI 2.0 and FMI 3.0 unit (Co-Simulation and Model
//! Exchange) and as a small C API, all in one shared library.
//!
//! The split mirrors the Modelica Association's Reference FMUs: the model-independent
//! FMI layer (call sequence, logging, FMU states, the description writer) is the
//! crate [`cablestab_fmi`]; this crate is the model.
//!
//! - [`variables`]: the one table of variables (value references, causality, units,
//!   start values, dependencies);
//! - [`model`]: the only code that calls the core, computing every output;
//! - [`calculator`]: the [`cablestab_fmi::Model`] of the unit (evaluation, logging of
//!   infeasibility, what an FMU state saves) and its facts;
//! - [`derivatives`]: directional and adjoint derivatives of the outputs;
//! - [`fmi2`], [`fmi3`]: every function of the standard headers, exported
//!   unprefixed (written by [`cablestab_fmi::export_fmi!`]);
//! - [`c_abi`]: `cablestab_*` functions for embedding (header by cbindgen).
//!
//! Nothing is global: every instance owns its state, so any number of instances can
//! run, each in its own thread.

pub mod c_abi;
pub mod calculator;
pub mod derivatives;
pub mod model;
pub mod variables;

cablestab_fmi::export_fmi!(crate::calculator::Calculator);

/// The model description of this unit.
pub mod description {
    pub use cablestab_fmi::description::FmiVersion;

    use crate::calculator::Calculator;
    use cablestab_fmi::Model as _;

    /// The model identifier: the binary's file name and the prefix-free FMU name.
    pub const MODEL_IDENTIFIER: &str = Calculator::INFO.identifier;

    /// `modelDescription.xml` for `version`.
    pub fn model_description(version: FmiVersion) -> String {
        cablestab_fmi::description::model_description(&Calculator::INFO, version)
    }

    /// `documentation/index.html` for `version`.
    pub fn documentation(version: FmiVersion) -> String {
        cablestab_fmi::description::documentation(&Calculator::INFO, version)
    }

    /// The GUID (FMI 2) or instantiation token (FMI 3) of `version`.
    pub fn token(version: FmiVersion) -> String {
        cablestab_fmi::description::token(&Calculator::INFO, version)
    }
}
