//! Forward statics (docs/SPEC.md section 12.3): pose -> winch lengths -> forward gives
//! the pose back, for straight and catenary cables, elastic and inextensible; slack
//! cables; bad input and lengths with no equilibrium.

use cablestab::forward::{forward_statics, ForwardError, ForwardInput};
use cablestab::real_cables::real_cables;
use cablestab::{tension_distribution, CableModel, InputError, PoseInput, Robot, RobotSpec, TensionDistribution};
use proptest::prelude::*;

fn robot(ea: Option<f64>) -> Robot {
    Robot::new(RobotSpec {
        cable_stiffness: ea,
        ..RobotSpec::default()
    })
    .unwrap()
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Inverse then forward; `None` when the pose has no feasible distribution.
fn round_trip(
    robot: &Robot,
    model: CableModel,
    pose: &PoseInput,
) -> Option<(TensionDistribution, cablestab::forward::ForwardSolution)> {
    let distribution = tension_distribution(robot, model, pose, None).ok()?;
    let lengths = real_cables(robot, pose.position, &distribution).unwrap();
    let input = ForwardInput {
        lengths: lengths.unstrained_lengths,
        external_force: pose.external_force,
        guess: None,
    };
    let solution = forward_statics(robot, model, &input).unwrap_or_else(|e| panic!("{e} at {pose:?}"));
    Some((distribution, solution))
}

fn workspace_pose() -> impl Strategy<Value = PoseInput> {
    (
        15.0..85.0f64,
        15.0..75.0f64,
        2.0..19.0f64,
        -60.0..60.0f64,
        -60.0..60.0f64,
    )
        .prop_map(|(x, y, z, fx, fy)| PoseInput {
            position: [x, y, z],
            external_force: [fx, fy, 0.0],
            ..PoseInput::default()
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn the_round_trip_gives_the_pose_back(pose in workspace_pose(), ea in 1e5..5e7f64) {
        for (model, stiffness) in [
            (CableModel::Catenary, Some(ea)),
            (CableModel::Catenary, None),
            (CableModel::Straight, Some(ea)),
            (CableModel::Straight, None),
        ] {
            let robot = robot(stiffness);
            let Some((distribution, solution)) = round_trip(&robot, model, &pose) else { continue };
            let error = distance(solution.position, pose.position);
            prop_assert!(error < 1e-9, "{model:?} EA {stiffness:?}: {error:e} m off at {:?}", pose.position);
            prop_assert!(solution.stable);
            prop_assert!(solution.residual < 1e-9, "{model:?} EA {stiffness:?} residual {:e}", solution.residual);
            for i in 0..4 {
                let (t, back) = (distribution.cables[i].tension_effector, solution.cables[i].tension_effector);
                prop_assert!(solution.cables[i].taut);
                // Elastic cables: the tensions follow from the pose, so they come back too.
                if stiffness.is_some() || model == CableModel::Catenary {
                    prop_assert!((t - back).abs() < 1e-6 * t, "{model:?} cable {i}: {t} vs {back}");
                }
            }
        }
    }
}

#[test]
fn four_inextensible_straight_cables_of_generic_lengths_leave_one_slack() {
    let robot = Robot::default();
    let pose = PoseInput::at_rest([40.0, 35.0, 12.0]);
    let d = tension_distribution(&robot, CableModel::Straight, &pose, None).unwrap();
    let mut lengths = real_cables(&robot, pose.position, &d).unwrap().unstrained_lengths;
    lengths[2] += 0.5;
    let input = ForwardInput {
        lengths,
        external_force: [0.0; 3],
        guess: None,
    };
    let solution = forward_statics(&robot, CableModel::Straight, &input).unwrap();
    assert_eq!(solution.slack(), vec![2]);
    assert_eq!(solution.cables[2].tension_effector, 0.0);
    assert!(solution.residual < 1e-12, "residual {}", solution.residual);
    for i in [0, 1, 3] {
        let b = robot.pulley(i);
        assert!((distance(solution.position, b) - lengths[i]).abs() < 1e-9);
        assert!(solution.cables[i].tension_effector > 0.0);
    }
    // The slack cable's pulley is nearer than its length.
    assert!(distance(solution.position, robot.pulley(2)) < lengths[2]);
}

#[test]
fn a_long_straight_elastic_cable_goes_slack_and_the_pose_rests_on_the_others() {
    let robot = robot(Some(1e6));
    let pose = PoseInput::at_rest([40.0, 35.0, 12.0]);
    let d = tension_distribution(&robot, CableModel::Straight, &pose, None).unwrap();
    let mut lengths = real_cables(&robot, pose.position, &d).unwrap().unstrained_lengths;
    lengths[0] += 2.0;
    let input = ForwardInput {
        lengths,
        external_force: [0.0; 3],
        guess: None,
    };
    let solution = forward_statics(&robot, CableModel::Straight, &input).unwrap();
    // Which cable lets go depends on where P settles; slack means not stretched.
    assert_eq!(solution.slack().len(), 1, "{:?}", solution.slack());
    for (i, (cable, length)) in solution.cables.iter().zip(lengths).enumerate() {
        let chord = distance(solution.position, robot.pulley(i));
        assert_eq!(cable.taut, chord > length, "cable {i}");
    }
    assert!(solution.stable);
    assert!(solution.residual < 1e-9);
}

#[test]
fn a_guess_is_used_and_gives_the_same_pose() {
    let robot = robot(Some(2e6));
    let pose = PoseInput::at_rest([60.0, 30.0, 14.0]);
    let d = tension_distribution(&robot, CableModel::Catenary, &pose, None).unwrap();
    let lengths = real_cables(&robot, pose.position, &d).unwrap().unstrained_lengths;
    let input = ForwardInput {
        lengths,
        external_force: [0.0; 3],
        guess: Some([59.0, 31.0, 13.0]),
    };
    let solution = forward_statics(&robot, CableModel::Catenary, &input).unwrap();
    assert!(distance(solution.position, pose.position) < 1e-9);
    assert!(!solution.continued);
}

#[test]
fn bad_lengths_name_the_field() {
    let input = ForwardInput {
        lengths: [50.0, -1.0, 50.0, 50.0],
        external_force: [0.0; 3],
        guess: None,
    };
    let error = forward_statics(&Robot::default(), CableModel::Catenary, &input).unwrap_err();
    match error {
        ForwardError::Input(InputError::NotPositive { field, .. }) => assert_eq!(field, "forward.lengths[1]"),
        other => panic!("unexpected {other}"),
    }
}

#[test]
fn lengths_that_cannot_reach_give_an_error_not_a_pose() {
    // Every cable far shorter than its pulley's distance from any common point.
    let input = ForwardInput {
        lengths: [10.0; 4],
        external_force: [0.0; 3],
        guess: None,
    };
    for model in CableModel::ALL {
        assert!(forward_statics(&Robot::default(), model, &input).is_err(), "{model:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Any lengths and load: a finite, balanced, reachable answer or a typed error,
    /// never a NaN, a panic or an unbalanced pose.
    #[test]
    fn any_lengths_give_a_balanced_pose_or_an_error(
        lengths in proptest::array::uniform4(1.0..200.0f64),
        fe in proptest::array::uniform3(-300.0..300.0f64),
        elastic in any::<bool>(),
    ) {
        for model in CableModel::ALL {
            let robot = robot(elastic.then_some(3e5));
            let input = ForwardInput { lengths, external_force: fe, guess: None };
            let Ok(solution) = forward_statics(&robot, model, &input) else { continue };
            prop_assert!(solution.position.iter().all(|x| x.is_finite()));
            prop_assert!(solution.residual < 1e-8, "{model:?}: residual {:e}", solution.residual);
            for (i, cable) in solution.cables.iter().enumerate() {
                prop_assert!(cable.tension_effector.is_finite() && cable.tension_effector >= 0.0);
                if !elastic {
                    // An inextensible cable is never longer than its length.
                    let chord = distance(solution.position, robot.pulley(i));
                    prop_assert!(chord <= lengths[i] * (1.0 + 1e-9), "cable {i}: {chord} > {}", lengths[i]);
                }
            }
        }
    }
}
