//! # cablestab-fmu
//!
//! The cablestab core as an FMI 2.0 and FMI 3.0 unit (Co-Simulation and Model
//! Exchange) and as a small C API, all in one shared library.
//!
//! The split mirrors the Modelica Association's Reference FMUs:
//!
//! - [`variables`]: the one table of variables (value references, causality, units,
//!   start values, dependencies);
//! - [`description`]: `modelDescription.xml` for both standards and
//!   `documentation/index.html`, generated from that table;
//! - [`model`]: the only code that calls the core, computing every output;
//! - [`instance`]: the state shared by both standards (values, call state, logging,
//!   FMU state snapshots, panic guard);
//! - [`derivatives`]: directional and adjoint derivatives of the outputs;
//! - [`fmi2`], [`fmi3`]: every function of the standard headers, exported
//!   unprefixed, with the allowed states of each;
//! - [`c_abi`]: `cablestab_*` functions for embedding (header by cbindgen).
//!
//! Nothing is global: every instance owns its state, so any number of instances can
//! run, each in its own thread.

pub mod c_abi;
pub mod derivatives;
pub mod description;
pub mod fmi2;
pub mod fmi3;
pub mod instance;
pub mod model;
pub mod variables;
