//! The cables of a solved pose as elastic states: the unstrained length each winch
//! pays out and the stretch (inverse kinematics with sag and stretch, docs/SPEC.md
//! section 12.2); [`crate::real_cables::real_cables`] gives them with f_min.

use crate::cable::{CableModel, CableSpan, CableState};
use crate::elastic::{solve_for_force, CableMaterial, ElasticError, ElasticState};
use crate::robot::Robot;
use crate::tension::TensionDistribution;

/// The four cables of a distribution as elastic states: for each cable its `H_i` and
/// span give `V_P,i` and `L0_i` from Irvine's equations (straight elastic:
/// `L0 = |B - P| / (1 + T / EA)`; inextensible: `L0` = arc length, stretch 0). A
/// catenary's state is read off the distribution's cable state where it can be
/// (`solved_state`), so a solved pose is not solved again.
pub fn cable_states(
    robot: &Robot,
    spans: &[CableSpan; 4],
    distribution: &TensionDistribution,
) -> Result<[ElasticState; 4], ElasticError> {
    let material = robot.cable_material(distribution.model);
    let state = |i: usize| {
        let cable = &distribution.cables[i];
        match solved_state(&material, distribution.model, cable) {
            Some(state) => Ok(state),
            None => solve_for_force(&material, &spans[i], cable.horizontal_force, i),
        }
    };
    Ok([state(0)?, state(1)?, state(2)?, state(3)?])
}

/// The elastic state of a catenary as the distribution solved it (docs/SPEC.md 12.2):
/// inextensible, `L0` is the arc length `L` it reports (the same closed form);
/// elastic, `V_B = V_P + w L0` gives `L0 = (V_B - V_P) / w` from the two end forces it
/// reports, when `w L0` keeps at least 1e-3 of the larger `|V|` (at most 1e3 ulps
/// lost in the difference); `None` otherwise and for straight cables, whose closed form
/// is as cheap.
fn solved_state(material: &CableMaterial, model: CableModel, cable: &CableState) -> Option<ElasticState> {
    if model != CableModel::Catenary {
        return None;
    }
    let (h, v) = (cable.horizontal_force, cable.vertical_force_effector);
    let unstrained_length = match material.elastic_stiffness() {
        None => cable.length,
        Some(_) => {
            let vertical_pulley = cable.slope_pulley * h;
            let weight = vertical_pulley - v;
            let kept = 1e-3 * vertical_pulley.abs().max(v.abs());
            if weight.is_nan() || !kept.is_finite() || weight < kept {
                return None;
            }
            weight / material.weight
        }
    };
    Some(ElasticState {
        horizontal_force: h,
        vertical_force_effector: v,
        unstrained_length,
        stretch: cable.length - unstrained_length,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::cable_spans;
    #[cfg(feature = "elastic")]
    use crate::robot::RobotSpec;
    use crate::trajectory::Spiral;

    /// The states read off a distribution are the ones a new solve finds.
    fn read_off_equals_solved(robot: &Robot, model: CableModel, tolerance: f64) {
        let spiral = Spiral::default();
        for k in 0..40 {
            let pose = spiral.pose(k as f64 * 0.25);
            let d = crate::tension_distribution(robot, model, &pose, None).unwrap();
            let spans = cable_spans(robot, pose.position).unwrap();
            let read = cable_states(robot, &spans, &d).unwrap();
            let material = robot.cable_material(model);
            for i in 0..4 {
                let solved = solve_for_force(&material, &spans[i], d.cables[i].horizontal_force, i).unwrap();
                let close = |a: f64, b: f64| (a - b).abs() <= tolerance * b.abs().max(1e-300);
                assert!(close(read[i].unstrained_length, solved.unstrained_length), "{k} {i}");
                assert!(close(read[i].vertical_force_effector, solved.vertical_force_effector));
                assert!((read[i].stretch - solved.stretch).abs() <= tolerance * solved.unstrained_length);
            }
        }
    }

    #[test]
    fn inextensible_catenaries_are_read_off_bit_for_bit() {
        read_off_equals_solved(&Robot::default(), CableModel::Catenary, 0.0);
        read_off_equals_solved(&Robot::default(), CableModel::Straight, 0.0);
    }

    #[cfg(feature = "elastic")]
    #[test]
    fn elastic_catenaries_are_read_off_to_round_off() {
        for ea in [1e4, 1e6, 1e9] {
            let robot = Robot::new(RobotSpec {
                cable_stiffness: Some(ea),
                ..RobotSpec::default()
            })
            .unwrap();
            read_off_equals_solved(&robot, CableModel::Catenary, 1e-12);
        }
    }
}
