//! Winch lengths: the unstrained length each winch pays out at a solved pose
//! (inverse kinematics with sag and stretch, docs/SPEC.md section 12.2).

use serde::{Deserialize, Serialize};

use crate::cable::{CableModel, CableSpan};
use crate::elastic::{solve_for_force, CableMaterial, ElasticError, ElasticState};
use crate::pose::cable_spans;
use crate::robot::Robot;
use crate::stability::PoseReport;
use crate::tension::TensionDistribution;

/// The four winch lengths of a pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WinchLengths {
    /// Unstrained lengths `L0_i`, m: what winch i must command.
    pub unstrained: [f64; 4],
    /// Stretches `L_i - L0_i`, m (0 for inextensible cables).
    pub stretch: [f64; 4],
}

/// The cable material of a robot for a cable model: the straight model is massless.
pub fn material(robot: &Robot, model: CableModel) -> CableMaterial {
    CableMaterial {
        weight: match model {
            CableModel::Straight => 0.0,
            CableModel::Catenary => robot.cable_weight_per_length(),
        },
        stiffness: robot.spec().cable_stiffness,
    }
}

/// The four cables of a distribution as elastic states: for each cable its `H_i` and
/// span give `V_P,i` and `L0_i` from Irvine's equations (straight elastic:
/// `L0 = |B - P| / (1 + T / EA)`; inextensible: `L0` = arc length, stretch 0).
pub fn cable_states(
    robot: &Robot,
    spans: &[CableSpan; 4],
    distribution: &TensionDistribution,
) -> Result<[ElasticState; 4], ElasticError> {
    let material = material(robot, distribution.model);
    let state = |i: usize| solve_for_force(&material, &spans[i], distribution.cables[i].horizontal_force, i);
    Ok([state(0)?, state(1)?, state(2)?, state(3)?])
}

/// The winch lengths of a distribution solved at `position` (see [`cable_states`]).
pub fn winch_lengths_of(
    robot: &Robot,
    position: [f64; 3],
    distribution: &TensionDistribution,
) -> Result<WinchLengths, ElasticError> {
    let spans = cable_spans(robot, position)?;
    let states = cable_states(robot, &spans, distribution)?;
    Ok(WinchLengths {
        unstrained: states.map(|s| s.unstrained_length),
        stretch: states.map(|s| s.stretch),
    })
}

/// The winch lengths of a pose report, `None` when P is infeasible (the rule of the
/// zeros of docs/SPEC.md section 10) or an elastic solve fails.
pub fn winch_lengths(robot: &Robot, report: &PoseReport) -> Option<WinchLengths> {
    let distribution = report.distribution.as_ref()?;
    winch_lengths_of(robot, report.pose.position, distribution).ok()
}
