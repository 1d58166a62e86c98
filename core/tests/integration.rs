//! The core's integration tests, one module per file beside this one, in one test
//! program: `cargo test -p cablestab --test integration` runs them all, and a module's
//! name filters them (`cargo test -p cablestab --test integration tidy::`).

mod bad_input;
mod catenary_identities;
// Its robots carry an axial stiffness EA, which a core without `elastic` refuses.
#[cfg(feature = "elastic")]
mod door_edges;
#[cfg(feature = "elastic")]
mod elastic;
mod envelope;
#[cfg(feature = "elastic")]
mod forward_statics;
mod gra_by_hand;
mod never_lies;
mod no_nan;
mod paper_study;
mod plan;
mod plan_jerk;
#[cfg(feature = "elastic")]
mod plant;
mod solver_properties;
mod speed_limit;
#[cfg(feature = "elastic")]
mod stiffness;
mod tension_optimality;
mod tidy;
mod worked_numbers;
