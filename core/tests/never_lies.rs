//! A solver that never lies, on examples at its edges: each iterative method
//! converges or says it did not, bounds are monotone, and magnitudes past double
//! precision are refused naming the field.

use cablestab::gra::{self, GraOptions};
use cablestab::single_cable::{solve_cable, CableGiven};
use cablestab::stability::highest_feasible_midline_point;
use cablestab::study::{paper_study, StudyParameters};
use cablestab::trajectory::{sample_times, Spiral, MAX_SAMPLES};
use cablestab::{tension_distribution, CableModel, InputError, PoseInput, Robot, RobotSpec, SolveError};

fn robot(spec: RobotSpec) -> Robot {
    Robot::new(spec).unwrap()
}

fn variance(t: &[f64; 4]) -> f64 {
    let mean = t.iter().sum::<f64>() / 4.0;
    t.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 4.0
}

fn input_error(result: Result<impl std::fmt::Debug, SolveError>) -> InputError {
    match result {
        Err(SolveError::Input(e)) => e,
        other => panic!("expected an input error, got {other:?}"),
    }
}

#[test]
fn loosening_the_sag_limit_keeps_the_pose_feasible() {
    let pose = PoseInput {
        position: [94.97706385120529, 37.04588168135296, -35.860865664833995],
        acceleration: [-2.5430685347205966, -2.1379853444314723, -7.088092402791272],
        ..PoseInput::default()
    };
    let solve = |sag_ratio_max: f64| {
        let robot = robot(RobotSpec {
            sag_ratio_max,
            ..RobotSpec::default()
        });
        tension_distribution(&robot, CableModel::Catenary, &pose, None)
    };
    let tight = solve(0.5).expect("feasible with r_max = 0.5");
    let mut last = variance(&tight.tensions());
    for sag_ratio_max in [1.0, 2.0, 5.0] {
        let loose = solve(sag_ratio_max).unwrap_or_else(|e| panic!("r_max = {sag_ratio_max}: {e}"));
        let v = variance(&loose.tensions());
        assert!(
            v <= last * (1.0 + 1e-9),
            "r_max = {sag_ratio_max}: variance {v} > {last}"
        );
        assert!(loose.residual <= 1e-9);
        last = v;
    }
}

#[test]
fn deep_sag_limits_keep_the_midline_top() {
    let reference = highest_feasible_midline_point(&Robot::default(), CableModel::Catenary).unwrap();
    assert!((reference - 21.758).abs() < 2e-3, "{reference}");
    for sag_ratio_max in [1.0, 60.0, 80.0, 200.0, 1e3] {
        let spec = RobotSpec {
            sag_ratio_max,
            ..RobotSpec::default()
        };
        let z = highest_feasible_midline_point(&robot(spec), CableModel::Catenary)
            .unwrap_or_else(|e| panic!("r_max = {sag_ratio_max}: {e}"));
        assert!((z - reference).abs() <= 1e-3, "r_max = {sag_ratio_max}: z_M = {z}");
    }
    let past = Robot::new(RobotSpec {
        sag_ratio_max: 1e4,
        ..RobotSpec::default()
    });
    assert_eq!(past.unwrap_err().field(), "robot.sag_ratio_max");
}

#[test]
fn far_pulleys_and_huge_spans_are_refused_not_looped_on() {
    let mut high = RobotSpec::default();
    for pulley in &mut high.pulleys {
        pulley[2] = 1e13;
    }
    assert_eq!(Robot::new(high).unwrap_err().field(), "robot.pulleys[0].z");
    let mut wide = RobotSpec::default();
    for pulley in &mut wide.pulleys {
        pulley[0] *= 1e148;
        pulley[1] *= 1e148;
    }
    assert_eq!(Robot::new(wide).unwrap_err().field(), "robot.pulleys[1].x");
    // Pulleys at 1e11 m are within the limit: z_M is found, to a tolerance that the
    // float spacing there allows, without looping.
    let mut tall = RobotSpec::default();
    for pulley in &mut tall.pulleys {
        pulley[2] = 1e11;
    }
    let z = highest_feasible_midline_point(&robot(tall), CableModel::Straight).unwrap();
    assert!(z < 1e11 && z > 1e11 - 1e3, "{z}");
}

#[test]
fn single_cable_inverse_answers_or_refuses() {
    let long = solve_cable(100.0, 13.0, 1.8, CableGiven::Length(1e6)).unwrap();
    assert!((long.length - 1e6).abs() <= 1e-9 * 1e6, "L = {}", long.length);
    assert!(long.horizontal_force > 0.0 && long.horizontal_force.is_finite());
    for length in [100.9, 101.06, 150.0, 1e3, 1e5, 1e9] {
        let cable = solve_cable(100.0, 13.0, 1.8, CableGiven::Length(length)).unwrap();
        assert!(
            (cable.length - length).abs() <= 1e-9 * length,
            "{length}: {}",
            cable.length
        );
    }
    let slack = solve_cable(100.0, 13.0, 1.8, CableGiven::HorizontalForce(0.1)).unwrap_err();
    assert_eq!(slack.field(), "horizontal_force");
    let light = solve_cable(100.0, 13.0, 1e-310, CableGiven::HorizontalForce(800.0)).unwrap_err();
    assert_eq!(light.field(), "weight");
}

#[test]
fn loads_past_double_precision_are_refused_naming_the_field() {
    let heavy = Robot::new(RobotSpec {
        end_effector_mass: 1e308,
        ..RobotSpec::default()
    });
    assert_eq!(heavy.unwrap_err().field(), "robot.end_effector_mass");
    let at = |pose: PoseInput| tension_distribution(&Robot::default(), CableModel::Catenary, &pose, None);
    let mut pose = PoseInput::at_rest([50.0, 45.0, 10.0]);
    pose.acceleration[2] = 1e308;
    assert_eq!(input_error(at(pose)).field(), "pose.acceleration.z");
    let mut pose = PoseInput::at_rest([50.0, 45.0, 10.0]);
    pose.external_force[0] = -1e308;
    assert_eq!(input_error(at(pose)).field(), "pose.external_force.x");
    let weighted = Robot::new(RobotSpec {
        weights: cablestab::StabilityWeights {
            p1: 1e308,
            ..Default::default()
        },
        ..RobotSpec::default()
    });
    assert_eq!(weighted.unwrap_err().field(), "robot.weights.p1");
    let strong = Robot::new(RobotSpec {
        tension_max: 1e300,
        sag_ratio_max: 1e300,
        ..RobotSpec::default()
    });
    assert_eq!(strong.unwrap_err().field(), "robot.tension_max");
    // The largest accepted load either solves with a small residual or says why not.
    let mut pose = PoseInput::at_rest([50.0, 45.0, 10.0]);
    pose.acceleration[2] = 1e15 / 50.0;
    for model in CableModel::ALL {
        match tension_distribution(&Robot::default(), model, &pose, None) {
            Ok(d) => assert!(d.residual <= 1e-9 && d.cables.iter().all(|c| c.is_finite())),
            Err(SolveError::Infeasible(_)) => {}
            Err(e) => panic!("{model:?}: {e}"),
        }
    }
}

#[test]
fn grey_relational_degrees_stay_finite_at_the_ends_of_double_precision() {
    let reference = vec![-1e308, 0.0, 1e308, 5e307];
    let comparisons = vec![vec![1.0, 2.0, 4.0, 3.0], vec![1e308, -1e308, 0.0, 1.0]];
    let result = gra::sequences(&reference, &comparisons, &GraOptions::default()).unwrap();
    assert!(
        result.degrees.iter().all(|d| d.is_finite() && *d > 0.0 && *d <= 1.0),
        "{result:?}"
    );
    let plain = gra::sequences(
        &[1.0, 3.0, 2.0],
        &[vec![2.0, 1.0, 5.0], vec![1.0, 4.0, 2.0]],
        &GraOptions::default(),
    )
    .unwrap();
    for weights in [vec![1e308; 3], vec![5e-324; 3], vec![2.0; 3]] {
        let options = GraOptions {
            weights: Some(weights.clone()),
            ..GraOptions::default()
        };
        let weighted = gra::sequences(&[1.0, 3.0, 2.0], &[vec![2.0, 1.0, 5.0], vec![1.0, 4.0, 2.0]], &options).unwrap();
        for (a, b) in weighted.degrees.iter().zip(&plain.degrees) {
            assert!((a - b).abs() <= 1e-15, "weights {weights:?}: {a} vs {b}");
        }
    }
    let initial = GraOptions {
        normalisation: gra::Normalisation::Initial,
        ..GraOptions::default()
    };
    let err = gra::sequences(&[1e-308, 1e308, 1.0], &[vec![1.0, 2.0, 3.0]], &initial).unwrap_err();
    assert!(err.to_string().contains("reference"), "{err}");
}

#[test]
fn sample_counts_have_a_documented_limit() {
    for samples in [usize::MAX, 100_000_000, 1_000_000_000_000, MAX_SAMPLES + 1] {
        assert_eq!(sample_times(10.0, samples).unwrap_err().field(), "samples");
    }
    let parameters = StudyParameters {
        samples: usize::MAX,
        ..StudyParameters::default()
    };
    assert_eq!(
        paper_study(&Robot::default(), &parameters).unwrap_err().field(),
        "samples"
    );
    assert_eq!(sample_times(1e300, 11).unwrap_err().field(), "duration");
}

#[test]
fn spiral_parameters_that_overflow_are_refused() {
    let spiral = Spiral {
        acceleration: 1e308,
        ..Spiral::default()
    };
    assert_eq!(spiral.validate().unwrap_err().field(), "spiral.acceleration");
    // Within the limits, every pose of the longest spiral is finite.
    let extreme = Spiral {
        radius: 1e12,
        angular_speed: 1e12,
        centre: [-1e12, 1e12],
        start_height: 1e12,
        start_speed: -1e12,
        acceleration: 1e12,
    };
    extreme.validate().unwrap();
    let pose = extreme.pose(1e12);
    for v in pose.position.iter().chain(&pose.velocity).chain(&pose.acceleration) {
        assert!(v.is_finite());
    }
}

#[test]
fn robot_files_with_wrong_array_lengths_are_refused() {
    let five = "pulleys = [[0, 0, 23], [100, 0, 23], [100, 90, 23], [0, 90, 23], [50, 50, 23]]\n";
    let err = toml::from_str::<Robot>(five).unwrap_err().to_string();
    assert!(err.contains("robot.pulleys") && err.contains("got 5"), "{err}");
    let four_coordinates = "pulleys = [[0, 0, 23, 1], [100, 0, 23], [100, 90, 23], [0, 90, 23]]\n";
    let err = toml::from_str::<Robot>(four_coordinates).unwrap_err().to_string();
    assert!(
        err.contains("robot.pulleys[0]") && err.contains("3 coordinates"),
        "{err}"
    );
    let three = "pulleys = [[0, 0, 23], [100, 0, 23], [100, 90, 23]]\n";
    assert!(toml::from_str::<Robot>(three).is_err());
    for json in ["[]", "[1, 2]", "3", "\"robot\""] {
        assert!(serde_json::from_str::<Robot>(json).is_err(), "{json} accepted");
        assert!(
            serde_json::from_str::<RobotSpec>(json).is_err(),
            "{json} accepted as a spec"
        );
    }
    let weights = "[weights]\np1 = 0.5\np2 = 0.5\nq1 = 0.5\nq2 = 0.5\n";
    assert!(toml::from_str::<Robot>(weights).is_ok());
    assert!(serde_json::from_str::<Robot>(r#"{"weights": [0.5, 0.5, 0.5, 0.5]}"#).is_err());
    let good = "pulleys = [[0, 0, 23], [100, 0, 23], [100, 90, 23], [0, 90, 23]]\n";
    assert_eq!(toml::from_str::<Robot>(good).unwrap(), Robot::default());
}

#[test]
fn a_map_has_a_documented_cell_limit() {
    use cablestab::workspace::{workspace_map, WorkspaceGrid};
    let robot = Robot::default();
    let context = cablestab::PoseEvaluator::new(robot.clone(), CableModel::Straight).unwrap();
    let grid = WorkspaceGrid::over_frame(&robot, 10.0, 10_000, 10_000);
    assert_eq!(workspace_map(&context, &grid).unwrap_err().field(), "grid");
}
