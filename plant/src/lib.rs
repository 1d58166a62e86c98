//! # cablestab-plant-fmu
//!
//! `CableRobotPlant`: the cable robot as a dynamic system for closed-loop
//! co-simulation, FMI 2.0 and FMI 3.0, Model Exchange and Co-Simulation, in one shared
//! library. The winches' unstrained lengths and an external force go in; the
//! end-effector moves, swings and loads its cables (the core's
//! [`cablestab::plant`], docs/SPEC.md section 13).
//!
//! - [`variables`]: the one table of variables;
//! - [`feedforward`]: the winch lengths along the paper's spiral (examples, benchmark);
//! - [`model`]: the [`cablestab_fmi::Model`] of the unit: the core's plant behind the
//!   FMU's values;
//! - [`fmi2`], [`fmi3`]: every function of the standard headers, exported unprefixed
//!   (written by [`cablestab_fmi::export_fmi!`]).
//!
//! The FMI layer (call sequence, logging, FMU states, the description writer) is the
//! crate [`cablestab_fmi`], shared with the calculator FMU `CableRobot`.

pub mod feedforward;
pub mod model;
pub mod variables;

cablestab_fmi::export_fmi!(crate::model::PlantModel);
