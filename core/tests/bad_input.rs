//! Every bad input of the core issue gives an error naming the field, or a flag.

use cablestab::{tension_distribution, CableModel, InputError, PoseEvaluator, PoseInput, Robot, RobotSpec, SolveError};

fn field_of(spec: RobotSpec) -> String {
    Robot::new(spec).expect_err("must be rejected").field().to_string()
}

#[test]
fn robot_fields_are_validated() {
    let base = RobotSpec::default;
    assert_eq!(
        field_of(RobotSpec {
            end_effector_mass: 0.0,
            ..base()
        }),
        "robot.end_effector_mass"
    );
    assert_eq!(
        field_of(RobotSpec {
            end_effector_mass: f64::NAN,
            ..base()
        }),
        "robot.end_effector_mass"
    );
    assert_eq!(
        field_of(RobotSpec {
            cable_density: -1.0,
            ..base()
        }),
        "robot.cable_density"
    );
    assert_eq!(
        field_of(RobotSpec {
            tension_min: 0.0,
            ..base()
        }),
        "robot.tension_min"
    );
    assert_eq!(
        field_of(RobotSpec {
            tension_max: f64::INFINITY,
            ..base()
        }),
        "robot.tension_max"
    );
    assert_eq!(
        field_of(RobotSpec {
            tension_min: 500.0,
            tension_max: 500.0,
            ..base()
        }),
        "robot.tension_min"
    );
    assert_eq!(
        field_of(RobotSpec {
            sag_ratio_max: 0.0,
            ..base()
        }),
        "robot.sag_ratio_max"
    );
    assert_eq!(
        field_of(RobotSpec {
            speed_max: -2.0,
            ..base()
        }),
        "robot.speed_max"
    );
    assert_eq!(field_of(RobotSpec { gravity: 0.0, ..base() }), "robot.gravity");
    let mut pulleys = base().pulleys;
    pulleys[2][1] = f64::NAN;
    assert_eq!(field_of(RobotSpec { pulleys, ..base() }), "robot.pulleys[2].y");
    let mut coincident = base().pulleys;
    coincident[3] = coincident[0];
    assert_eq!(
        field_of(RobotSpec {
            pulleys: coincident,
            ..base()
        }),
        "robot.pulleys[3]"
    );
    let collinear = [
        [0.0, 0.0, 23.0],
        [30.0, 0.0, 23.0],
        [60.0, 0.0, 23.0],
        [100.0, 0.0, 23.0],
    ];
    assert_eq!(
        field_of(RobotSpec {
            pulleys: collinear,
            ..base()
        }),
        "robot.pulleys"
    );
}

#[test]
fn malformed_files_name_the_field_or_line() {
    let err = serde_json::from_str::<Robot>(r#"{"end_effector_mass": -3}"#).unwrap_err();
    assert!(err.to_string().contains("robot.end_effector_mass"), "{err}");
    let err = serde_json::from_str::<Robot>(r#"{"end_effector_mas": 3}"#).unwrap_err();
    assert!(err.to_string().contains("end_effector_mas"), "{err}");
    let err = toml::from_str::<Robot>("cable_density = 0.2\ntension_min = \"ten\"\n").unwrap_err();
    assert!(
        err.to_string().contains("line 2") || err.to_string().contains("tension_min"),
        "{err}"
    );
    // A partial file takes the paper's values for the rest.
    let robot: Robot = toml::from_str("end_effector_mass = 80.0\n").unwrap();
    assert_eq!(robot.spec().end_effector_mass, 80.0);
    assert_eq!(robot.spec().tension_max, 10_000.0);
    let round_trip: Robot = serde_json::from_str(&serde_json::to_string(&robot).unwrap()).unwrap();
    assert_eq!(round_trip, robot);
    let with_top = Robot::new(RobotSpec {
        midline_top: Some(20.5),
        ..robot.spec().clone()
    })
    .unwrap();
    for r in [&robot, &with_top] {
        let text = toml::to_string(r).unwrap();
        assert_eq!(&toml::from_str::<Robot>(&text).unwrap(), r, "{text}");
    }
}

fn input_error(pose: PoseInput) -> InputError {
    match tension_distribution(&Robot::default(), CableModel::Catenary, &pose, None) {
        Err(SolveError::Input(e)) => e,
        other => panic!("expected an input error, got {other:?}"),
    }
}

#[test]
fn bad_poses_are_errors() {
    let mut pose = PoseInput::at_rest([50.0, 45.0, 10.0]);
    pose.position[0] = f64::NAN;
    assert_eq!(input_error(pose).field(), "pose.position.x");
    let mut pose = PoseInput::at_rest([50.0, 45.0, 10.0]);
    pose.acceleration[2] = f64::INFINITY;
    assert_eq!(input_error(pose).field(), "pose.acceleration.z");
    let under = input_error(PoseInput::at_rest([100.0, 90.0, 5.0]));
    assert_eq!(under.field(), "pose.position");
    assert!(under.to_string().contains("pulley 3"), "{under}");
    // At the pulleys' height the straight structure matrix loses rank.
    let flat = input_error(PoseInput::at_rest([50.0, 45.0, 23.0]));
    assert!(flat.to_string().contains("rank"), "{flat}");
}

#[test]
fn speed_above_v_max_is_flagged_not_hidden() {
    let context = PoseEvaluator::new(Robot::default(), CableModel::Straight).unwrap();
    let pose = PoseInput {
        velocity: [12.0, 0.0, 0.0],
        ..PoseInput::at_rest([50.0, 40.0, 10.0])
    };
    let report = context.evaluate(&pose, None).unwrap();
    assert!(report.stability.flags.speed_exceeded);
    assert_eq!(report.stability.velocity_factor, 0.0);
    assert_eq!(report.stability.omega_d, 0.0);
    assert!(report.stability.omega_s > 0.0);
}

#[test]
fn infeasible_pose_has_zero_stability_and_no_nan() {
    let context = PoseEvaluator::new(Robot::default(), CableModel::Catenary).unwrap();
    let report = context
        .evaluate(&PoseInput::at_rest([130.0, 45.0, 10.0]), None)
        .unwrap();
    assert!(!report.feasible());
    assert!(!report.stability.flags.stable);
    assert_eq!((report.stability.omega_s, report.stability.omega_d), (0.0, 0.0));
    assert!(report.infeasibility.is_some());
}

#[test]
fn a_given_midline_top_must_be_feasible() {
    let spec = RobotSpec {
        midline_top: Some(22.9),
        ..RobotSpec::default()
    };
    let err = PoseEvaluator::new(Robot::new(spec).unwrap(), CableModel::Straight).unwrap_err();
    assert_eq!(err.field(), "robot.midline_top");
}
