//! What real cables add to a pose report (docs/SPEC.md section 12.5): the winch
//! lengths, the stretches and the lowest natural frequency, computed in one pass from
//! a solved distribution. Every pose report carries them
//! ([`crate::evaluation::PoseReport::real_cables`]).

use serde::{Deserialize, Serialize};

use crate::elastic::ElasticError;
use crate::pose::cable_spans;
use crate::robot::Robot;
use crate::stiffness::{stiffness_matrix, Stiffness};
use crate::tension::TensionDistribution;
use crate::winch::cable_states;

/// The real-cable outputs of one pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RealCables {
    /// Unstrained lengths `L0_i` the winches pay out, m (section 12.2).
    pub unstrained_lengths: [f64; 4],
    /// Stretches `L_i - L0_i`, m (0 for inextensible cables).
    pub stretches: [f64; 4],
    /// Lowest natural frequency f_min of the end-effector with the winches locked, Hz
    /// (section 12.4); `None` when the stiffness is not defined (straight inextensible
    /// cables hold P rigidly) or not positive definite (unstable).
    pub lowest_frequency: Option<f64>,
}

/// The real-cable outputs of a distribution solved at `position`: the winch lengths and
/// stretches of [`cable_states`] and f_min of their stiffness
/// ([`Stiffness::lowest_frequency_of`]).
pub fn real_cables(
    robot: &Robot,
    position: [f64; 3],
    distribution: &TensionDistribution,
) -> Result<RealCables, ElasticError> {
    let spans = cable_spans(robot, position)?;
    let states = cable_states(robot, &spans, distribution)?;
    let lowest_frequency = stiffness_matrix(robot, distribution.model, &spans, &states)
        .and_then(|k| Stiffness::lowest_frequency_of(k, robot.spec().end_effector_mass));
    Ok(RealCables {
        unstrained_lengths: states.map(|s| s.unstrained_length),
        stretches: states.map(|s| s.stretch),
        lowest_frequency,
    })
}
