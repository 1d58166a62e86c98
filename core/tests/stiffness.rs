//! Stiffness with the winches locked and natural frequencies (docs/SPEC.md section
//! 12.4): K against central finite differences of the cable forces and of the forward
//! statics, symmetry, the straight-cable classical limit, frequencies.

use cablestab::cable::CableSpan;
use cablestab::elastic::{solve_for_length, CableMaterial};
use cablestab::forward::{forward_statics, ForwardInput};
use cablestab::pose::cable_spans;
use cablestab::real_cables::real_cables;
use cablestab::stiffness::{
    catenary_cable_stiffness, pose_stiffness, stiffness_matrix, straight_cable_stiffness, Stiffness,
};
use cablestab::winch::cable_states;
use cablestab::{tension_distribution, CableModel, PoseEvaluator, PoseInput, Robot, RobotSpec};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

fn robot(ea: Option<f64>, density: f64) -> Robot {
    Robot::new(RobotSpec {
        cable_stiffness: ea,
        cable_density: density,
        ..RobotSpec::default()
    })
    .unwrap()
}

/// Net catenary force on P at `position` with the unstrained lengths fixed.
fn cable_force(robot: &Robot, lengths: &[f64; 4], position: [f64; 3]) -> Vector3<f64> {
    let material = robot.cable_material(CableModel::Catenary);
    let spans = cable_spans(robot, position).unwrap();
    let mut force = Vector3::zeros();
    for (i, span) in spans.iter().enumerate() {
        let (state, _) = solve_for_length(&material, span, lengths[i], None, i).unwrap();
        force += Vector3::new(
            state.horizontal_force * span.direction[0],
            state.horizontal_force * span.direction[1],
            state.vertical_force_effector,
        );
    }
    force
}

fn relative_matrix_error(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

/// K at a solved catenary pose and the lengths that lock it.
fn locked(robot: &Robot, pose: &PoseInput) -> Option<(Matrix3<f64>, [f64; 4])> {
    let d = tension_distribution(robot, CableModel::Catenary, pose, None).ok()?;
    let spans = cable_spans(robot, pose.position).unwrap();
    let states = cable_states(robot, &spans, &d).unwrap();
    let k = stiffness_matrix(robot, CableModel::Catenary, &spans, &states).unwrap();
    Some((k, states.map(|s| s.unstrained_length)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    #[test]
    fn k_is_minus_the_force_gradient_and_symmetric(
        x in 15.0..85.0f64, y in 15.0..75.0f64, z in 3.0..18.0f64, elastic in any::<bool>(), ea in 1e5..1e7f64,
    ) {
        let robot = robot(elastic.then_some(ea), 0.188);
        let pose = PoseInput::at_rest([x, y, z]);
        let Some((k, lengths)) = locked(&robot, &pose) else { return Ok(()) };
        prop_assert!((k - k.transpose()).norm() <= 1e-12 * k.norm());
        // Central differences with one Richardson extrapolation (error ~ step^4): a
        // nearly taut inextensible catenary's force is sharply curved in P.
        let central = |step: f64| {
            let mut numeric = Matrix3::zeros();
            for j in 0..3 {
                let (mut up, mut down) = (pose.position, pose.position);
                up[j] += step;
                down[j] -= step;
                let column = -(cable_force(&robot, &lengths, up) - cable_force(&robot, &lengths, down)) / (2.0 * step);
                numeric.set_column(j, &column);
            }
            numeric
        };
        let numeric = (central(1e-5) * 4.0 - central(2e-5)) / 3.0;
        let error = relative_matrix_error(&k, &numeric);
        prop_assert!(error < 1e-6, "relative error {error:e}");
    }
}

#[test]
fn k_inverse_is_the_compliance_of_the_forward_statics() {
    // dP/df_e = K^-1: push the end-effector and let forward statics find where it goes.
    let robot = robot(Some(2e6), 0.188);
    let pose = PoseInput::at_rest([35.0, 50.0, 12.0]);
    let (k, lengths) = locked(&robot, &pose).unwrap();
    let compliance = k.try_inverse().unwrap();
    let step = 1e-2; // N
    let mut numeric = Matrix3::zeros();
    for j in 0..3 {
        let at = |sign: f64| {
            let mut external_force = [0.0; 3];
            external_force[j] = sign * step;
            let input = ForwardInput {
                lengths,
                external_force,
                guess: Some(pose.position),
            };
            Vector3::from(forward_statics(&robot, CableModel::Catenary, &input).unwrap().position)
        };
        numeric.set_column(j, &((at(1.0) - at(-1.0)) / (2.0 * step)));
    }
    let error = relative_matrix_error(&compliance, &numeric);
    assert!(error < 1e-6, "relative error {error:e}");
}

#[test]
fn a_weightless_elastic_catenary_has_the_classical_straight_stiffness() {
    // w -> 0: EA / L0 along the cable, T / |B - P| across it.
    let span = CableSpan {
        horizontal: 60.0,
        vertical: 15.0,
        direction: [0.6, 0.8],
    };
    let ea = 5e5;
    let tension = 2000.0;
    let chord = span.chord_length();
    let l0 = chord / (1.0 + tension / ea);
    let classical = straight_cable_stiffness(&span, tension, l0, ea);
    let material = CableMaterial {
        weight: 1e-9,
        stiffness: Some(ea),
    };
    let (state, _) = solve_for_length(&material, &span, l0, None, 0).unwrap();
    let k = catenary_cable_stiffness(&material, &span, &state);
    let error = relative_matrix_error(&k, &classical);
    assert!(error < 1e-6, "relative error {error:e}");
    // Along the cable EA/L0, across T/|B - P|.
    let along = Vector3::new(0.6 * 60.0 / chord, 0.8 * 60.0 / chord, 15.0 / chord);
    assert!(((along.transpose() * k * along)[0] - ea / l0).abs() < 1e-6 * ea / l0);
    let across = Vector3::new(-0.8, 0.6, 0.0);
    assert!(((across.transpose() * k * across)[0] - tension / chord).abs() < 1e-6 * tension / chord);
}

#[test]
fn frequencies_are_the_square_roots_of_the_eigenvalues_over_the_mass() {
    let robot = robot(Some(1e6), 0.188);
    let context = PoseEvaluator::new(robot.clone(), CableModel::Catenary).unwrap();
    let report = context.evaluate(&PoseInput::at_rest([30.0, 60.0, 14.0]), None).unwrap();
    let stiffness = pose_stiffness(&robot, report.pose.position, report.distribution.as_ref().unwrap()).unwrap();
    let mass = robot.spec().end_effector_mass;
    let frequencies = stiffness.frequencies.unwrap();
    for (k, frequency) in frequencies.iter().enumerate() {
        let expected = (stiffness.eigenvalues[k] / mass).sqrt() / (2.0 * std::f64::consts::PI);
        assert!((frequency - expected).abs() < 1e-12 * expected);
        // Each eigenvector is one: K v = lambda v.
        let v = Vector3::from(stiffness.eigenvectors[k]);
        let m = Matrix3::from_fn(|r, c| stiffness.matrix[r][c]);
        assert!((m * v - v * stiffness.eigenvalues[k]).norm() < 1e-9 * stiffness.eigenvalues[2]);
    }
    assert!(frequencies[0] <= frequencies[1] && frequencies[1] <= frequencies[2]);
    assert_eq!(stiffness.lowest_frequency(), Some(frequencies[0]));
    // The lateral swing of a 50 kg camera on ~100 m cables: well under 1 Hz.
    assert!(
        frequencies[0] > 0.01 && frequencies[0] < 1.0,
        "f_min {}",
        frequencies[0]
    );
}

#[test]
fn an_indefinite_matrix_is_unstable() {
    let k = Matrix3::from_diagonal(&Vector3::new(-5.0, 10.0, 20.0));
    let stiffness = Stiffness::new(k, 1.0);
    assert!(!stiffness.positive_definite());
    assert_eq!(stiffness.lowest_frequency(), None);
}

#[test]
fn straight_inextensible_cables_are_rigid_and_the_others_are_not() {
    let pose = PoseInput::at_rest([30.0, 60.0, 14.0]);
    for (model, ea, rigid) in [
        (CableModel::Straight, None, true),
        (CableModel::Straight, Some(1e6), false),
        (CableModel::Catenary, None, false),
    ] {
        let robot = robot(ea, 0.188);
        let context = PoseEvaluator::new(robot.clone(), model).unwrap();
        let report = context.evaluate(&pose, None).unwrap();
        let d = report.distribution.as_ref().unwrap();
        assert_eq!(
            pose_stiffness(&robot, pose.position, d).is_none(),
            rigid,
            "{model:?} {ea:?}"
        );
    }
    // The winch lengths exist for every one of them.
    let robot = robot(None, 0.188);
    let d = tension_distribution(&robot, CableModel::Straight, &pose, None).unwrap();
    assert!(real_cables(&robot, pose.position, &d).is_ok());
}

#[test]
fn the_real_cable_outputs_of_a_report_agree_with_their_parts() {
    let robot = robot(Some(1e6), 0.188);
    let context = PoseEvaluator::new(robot.clone(), CableModel::Catenary).unwrap();
    let report = context.evaluate(&PoseInput::at_rest([30.0, 60.0, 14.0]), None).unwrap();
    let real = report.real_cables.unwrap();
    let (position, d) = (report.pose.position, report.distribution.as_ref().unwrap());
    let states = cable_states(&robot, &cable_spans(&robot, position).unwrap(), d).unwrap();
    assert_eq!(real.unstrained_lengths, states.map(|s| s.unstrained_length));
    assert_eq!(real.stretches, states.map(|s| s.stretch));
    let frequencies = cablestab::stiffness::natural_frequencies(&robot, position, d).unwrap();
    assert_eq!(real.lowest_frequency, Some(frequencies[0]));
    // An infeasible pose has none (the rule of the zeros).
    let outside = context
        .evaluate(&PoseInput::at_rest([50.0, 45.0, 22.99]), None)
        .unwrap();
    assert!(!outside.feasible());
    assert!(outside.real_cables.is_none());
}
