//! # cablestab
//!
//! Tensions and stability of long-span 4-1 cable robots: a point-mass end-effector
//! hanging from four cables. The science is `docs/SPEC.md` (shared with the project);
//! section numbers in this documentation refer to it.
//!
//! - [`robot`]: the robot description (docs/SPEC.md 1);
//! - [`cable`]: straight and catenary cables (docs/SPEC.md 2), [`single_cable`] the calculator (docs/SPEC.md 7);
//! - [`elastic`]: Irvine's elastic catenary of one cable (docs/SPEC.md 12);
//! - [`tension`]: the exact min-variance tension distribution (docs/SPEC.md 3);
//! - [`stability`]: the stability index (docs/SPEC.md 4);
//! - [`evaluation`]: one whole pose, its distributions, index and real cables, in one
//!   [`PoseReport`] (docs/SPEC.md 4, 11);
//! - [`gra`]: grey relational analysis (docs/SPEC.md 6);
//! - [`trajectory`] and [`study`]: the paper's spiral study (docs/SPEC.md 5), the warm
//!   starts along a trajectory (docs/SPEC.md 10.5);
//! - [`workspace`]: feasibility and Omega_s over a grid;
//! - [`speed_limit`]: the largest safe speed at a pose along a direction (docs/SPEC.md 14);
//! - [`plan`]: the fastest safe time-parametrisation of a path (TOPP-RA, docs/SPEC.md 15);
//! - [`forward`]: forward statics, the pose for given winch lengths (docs/SPEC.md 12);
//! - [`stiffness`]: stiffness and natural frequencies with the winches locked (docs/SPEC.md 12);
//! - [`winch`]: the cables of a solved pose as elastic states, the unstrained lengths the
//!   winches pay out (docs/SPEC.md 12);
//! - `plant` (feature `elastic`): the robot as a dynamic system, driven by winch
//!   lengths, for closed-loop co-simulation (docs/SPEC.md 13);
//! - [`real_cables`]: winch lengths, stretches and f_min of a solved pose, one type and
//!   one function (docs/SPEC.md 12);
//! - [`record`]: the pose record, the one table of outputs every door derives from;
//!   [`batch`] the records of many poses in parallel warm-started chunks;
//! - [`robot_fields`] and [`pose_columns`]: the one tables of the inputs, a robot's
//!   numbers and a pose's, that every door derives its parameters and columns from.
//!
//! The crate does no I/O; every door (CLI, FMU, browser) only translates.

#![warn(missing_docs)]

pub mod batch;
pub mod binding;
pub mod cable;
pub mod elastic;
pub mod error;
pub mod evaluation;
pub mod forward;
#[cfg(feature = "elastic")]
pub mod plant;
pub mod pose;
pub mod pose_columns;
pub mod real_cables;
pub mod record;
pub mod robot;
pub mod robot_fields;
pub mod sensitivity;
pub mod single_cable;
pub mod speed_limit;
pub mod tension;

pub use cable::{CableModel, CableSpan, CableState};
pub use error::InputError;
pub use pose::PoseInput;
pub use robot::{Robot, RobotSpec, StabilityWeights};
pub use tension::{
    solve_tensions, tension_distribution, Constraint, Infeasibility, SolveError, SolveOptions, TensionDistribution,
};
pub mod gra;
pub mod plan;
pub mod stability;
pub mod stiffness;
pub mod study;
mod symmetric3;
pub mod trajectory;
mod vec3;
pub mod winch;
pub mod workspace;

pub use evaluation::{PoseEvaluator, PoseReport};
pub use stability::{Stability, StabilityFactors, StabilityFlags};
