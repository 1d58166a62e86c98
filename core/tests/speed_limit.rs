//! The speed limit at a pose (docs/SPEC.md section 14.2) against an independent check:
//! the pose evaluated as a single pose (the full search) just below and just above v*.

use cablestab::speed_limit::{Binding, Motion, SpeedLimit};
use cablestab::{CableModel, PoseEvaluator, PoseInput, Robot, RobotSpec};

const EPS: f64 = 1e-6;

fn context(spec: RobotSpec, model: CableModel) -> PoseEvaluator {
    PoseEvaluator::new(Robot::new(spec).unwrap(), model).unwrap()
}

/// The pose at speed `v` along `motion`, written out here rather than taken from the
/// module: velocity `v u`, acceleration `a u + v^2 kappa`.
fn pose_at(position: [f64; 3], motion: &Motion, v: f64) -> PoseInput {
    let n = motion.direction.iter().map(|x| x * x).sum::<f64>().sqrt();
    let u = motion.direction.map(|x| x / n);
    PoseInput {
        position,
        velocity: u.map(|x| v * x),
        acceleration: std::array::from_fn(|i| motion.acceleration * u[i] + v * v * motion.curvature[i]),
        external_force: motion.external_force,
    }
}

/// Admissible as a single pose says: stable, within the margin (which includes v <= v_max).
fn admissible(context: &PoseEvaluator, position: [f64; 3], motion: &Motion, v: f64) -> bool {
    let report = context.evaluate(&pose_at(position, motion, v), None).unwrap();
    report.stable() && report.stability.flags.within_margin
}

fn check_limit(context: &PoseEvaluator, position: [f64; 3], motion: &Motion) -> SpeedLimit {
    let limit = SpeedLimit::at(context, position, motion).unwrap();
    let v = limit.speed;
    assert!(limit.admissible_at_rest);
    assert!(v > 0.0, "{limit:?}");
    assert!(
        admissible(context, position, motion, v * (1.0 - EPS)),
        "{limit:?} below"
    );
    assert!(admissible(context, position, motion, v), "{limit:?} at");
    assert!(
        !admissible(context, position, motion, v * (1.0 + EPS)),
        "{limit:?} above"
    );
    limit
}

#[test]
fn the_margin_binds_where_the_closed_form_says() {
    // No curvature: the load does not depend on v, so Omega_d = Omega_s (1 - v^2/v_max^2)
    // and v* = v_max sqrt(1 - omega_min / Omega_s).
    let spec = RobotSpec {
        omega_min: 0.02,
        ..RobotSpec::default()
    };
    for model in [CableModel::Catenary, CableModel::Straight] {
        let context = context(spec.clone(), model);
        let position = [40.0, 30.0, 10.0];
        let limit = check_limit(&context, position, &Motion::along([1.0, 1.0, 0.0]));
        assert_eq!(limit.binding, Binding::Margin);
        let omega_s = context
            .evaluate(&PoseInput::at_rest(position), None)
            .unwrap()
            .stability
            .omega_s;
        let closed = 10.0 * (1.0 - 0.02 / omega_s).sqrt();
        assert!(
            (limit.speed - closed).abs() <= 1e-9 * closed,
            "{model:?}: {} vs {closed}",
            limit.speed
        );
    }
}

#[test]
fn without_a_margin_v_max_binds() {
    let context = context(RobotSpec::default(), CableModel::Catenary);
    let limit = SpeedLimit::at(&context, [40.0, 30.0, 10.0], &Motion::along([0.0, 1.0, 0.0])).unwrap();
    assert_eq!(limit.binding, Binding::SpeedMax);
    assert_eq!(limit.speed, 10.0);
    assert_eq!(limit.values(), [10.0, 1.0, 0.0]);
}

/// A tight circle: the centripetal load grows as v^2 until a cable bound closes P.
fn turning() -> Motion {
    Motion {
        curvature: [0.0, 2.0, 0.0],
        ..Motion::along([1.0, 0.0, 0.0])
    }
}

#[test]
fn the_centripetal_load_closes_a_cable_bound() {
    for model in [CableModel::Catenary, CableModel::Straight] {
        let context = context(RobotSpec::default(), model);
        let limit = check_limit(&context, [30.0, 40.0, 12.0], &turning());
        let Binding::Bounds(constraints) = &limit.binding else {
            panic!("{model:?}: {limit:?}");
        };
        assert!(!constraints.is_empty());
        assert!(limit.binding.cable().is_some(), "{limit:?}");
        assert!((3..=5).contains(&limit.binding.code()), "{limit:?}");
        assert!(limit.speed < 10.0);
    }
}

/// The limits of `tight` and of each of `looser` (z_M fixed: it depends on the bounds);
/// returns the bindings of `tight`, so that a caller can check the bound it loosens binds.
fn never_lower(tight: RobotSpec, looser: &[RobotSpec]) -> Vec<Binding> {
    let fixed = |spec: &RobotSpec| RobotSpec {
        midline_top: Some(20.0),
        ..spec.clone()
    };
    let base = context(fixed(&tight), CableModel::Catenary);
    let mut bindings = Vec::new();
    for position in [[30.0, 40.0, 12.0], [60.0, 50.0, 5.0], [20.0, 20.0, 15.0]] {
        for motion in [turning(), Motion::along([1.0, -1.0, 0.2])] {
            let limit = SpeedLimit::at(&base, position, &motion).unwrap();
            let v0 = limit.speed;
            bindings.push(limit.binding);
            for spec in looser {
                let loose = context(fixed(spec), CableModel::Catenary);
                let v1 = SpeedLimit::at(&loose, position, &motion).unwrap().speed;
                assert!(v1 >= v0 * (1.0 - 1e-9), "{position:?} {spec:?}: {v1} < {v0}");
            }
        }
    }
    bindings
}

#[test]
fn loosening_a_bound_never_lowers_the_limit() {
    // The bounds of P: their feasible set only grows (docs/SPEC.md section 10.3).
    let tight = RobotSpec {
        tension_max: 5000.0,
        ..RobotSpec::default()
    };
    let bindings = never_lower(
        tight.clone(),
        &[
            RobotSpec {
                tension_max: 8000.0,
                ..tight.clone()
            },
            RobotSpec {
                tension_min: 0.5 * tight.tension_min,
                ..tight.clone()
            },
            RobotSpec {
                sag_ratio_max: 2.0 * tight.sag_ratio_max,
                ..tight.clone()
            },
        ],
    );
    assert!(bindings.iter().any(|b| matches!(b, Binding::Bounds(_))), "{bindings:?}");
    // The margin and v_max, with the index itself unchanged.
    let margin = RobotSpec {
        omega_min: 0.02,
        ..tight.clone()
    };
    let bindings = never_lower(
        margin.clone(),
        &[
            RobotSpec {
                omega_min: 0.01,
                ..margin.clone()
            },
            RobotSpec {
                speed_max: 12.0,
                ..margin.clone()
            },
        ],
    );
    assert!(bindings.contains(&Binding::Margin), "{bindings:?}");
}

#[test]
fn a_pose_infeasible_at_rest_has_no_speed() {
    let context = context(RobotSpec::default(), CableModel::Catenary);
    let limit = SpeedLimit::at(&context, [50.0, 45.0, 22.99], &Motion::along([1.0, 0.0, 0.0])).unwrap();
    assert!(!limit.admissible_at_rest);
    assert_eq!(limit.speed, 0.0);
    assert!(
        matches!(limit.binding, Binding::Bounds(_) | Binding::Midline(_)),
        "{limit:?}"
    );
    assert!(limit.binding.code() >= 3);
}

#[test]
fn bad_directions_and_curvatures_name_the_field() {
    let context = context(RobotSpec::default(), CableModel::Straight);
    let p = [40.0, 30.0, 10.0];
    for bad in [[0.0; 3], [f64::NAN, 0.0, 0.0], [f64::INFINITY, 0.0, 1.0]] {
        let error = SpeedLimit::at(&context, p, &Motion::along(bad)).unwrap_err();
        assert!(error.to_string().starts_with("direction"), "{bad:?}: {error}");
    }
    let curved = Motion {
        curvature: [0.0, f64::NAN, 0.0],
        ..Motion::along([1.0, 0.0, 0.0])
    };
    assert!(SpeedLimit::at(&context, p, &curved)
        .unwrap_err()
        .to_string()
        .starts_with("curvature"));
    let accel = Motion {
        acceleration: f64::NAN,
        ..Motion::along([1.0, 0.0, 0.0])
    };
    assert!(SpeedLimit::at(&context, p, &accel)
        .unwrap_err()
        .to_string()
        .starts_with("accel_along: "));
    let at_rest = Motion::of_pose(&PoseInput::at_rest(p)).unwrap_err();
    assert_eq!(at_rest.field(), "pose.velocity");
}

#[test]
fn the_direction_is_scale_free() {
    // 1e-300, subnormal and 1e300 directions are the same direction.
    let context = context(
        RobotSpec {
            omega_min: 0.03,
            ..RobotSpec::default()
        },
        CableModel::Catenary,
    );
    let p = [35.0, 55.0, 8.0];
    let reference = SpeedLimit::at(&context, p, &Motion::along([1.0, 2.0, 0.0])).unwrap();
    for scale in [1e-300, 5e-320, 1e300] {
        let scaled = SpeedLimit::at(&context, p, &Motion::along([scale, 2.0 * scale, 0.0])).unwrap();
        assert!(
            (scaled.speed - reference.speed).abs() <= 1e-12 * reference.speed,
            "{scale}"
        );
        assert_eq!(scaled.binding, reference.binding);
    }
}

#[test]
fn a_pose_gives_its_own_path() {
    // A pose on the paper's spiral: its velocity and acceleration give the direction,
    // the tangential acceleration and the curvature; at its own speed it is admissible
    // exactly when v* is at least that speed.
    let spiral = cablestab::trajectory::Spiral::default();
    let context = context(RobotSpec::default(), CableModel::Catenary);
    let pose = spiral.pose(2.0);
    let motion = Motion::of_pose(&pose).unwrap();
    let speed = (pose.velocity.iter().map(|v| v * v).sum::<f64>()).sqrt();
    let rebuilt = pose_at(pose.position, &motion, speed);
    for i in 0..3 {
        assert!(
            (rebuilt.acceleration[i] - pose.acceleration[i]).abs() <= 1e-12 * 4.0,
            "{i}"
        );
        assert!((rebuilt.velocity[i] - pose.velocity[i]).abs() <= 1e-12 * speed);
    }
    let limit = check_limit(&context, pose.position, &motion);
    assert!(limit.speed >= speed);
}

#[test]
fn the_margin_columns_follow_omega_min() {
    let p = PoseInput {
        velocity: [3.0, 0.0, 0.0],
        ..PoseInput::at_rest([40.0, 30.0, 10.0])
    };
    let at = |omega_min: f64| {
        let c = context(
            RobotSpec {
                omega_min,
                ..RobotSpec::default()
            },
            CableModel::Catenary,
        );
        c.evaluate(&p, None).unwrap().stability
    };
    let (none, some) = (at(0.0), at(0.5));
    assert_eq!(none.margin, none.omega_d);
    assert!(none.flags.within_margin);
    assert!((some.margin - (some.omega_d - 0.5)).abs() < 1e-15);
    assert!(!some.flags.within_margin);
    for bad in [-0.1, 1.0, f64::NAN] {
        let error = Robot::new(RobotSpec {
            omega_min: bad,
            ..RobotSpec::default()
        })
        .unwrap_err();
        assert_eq!(error.field(), "robot.omega_min", "{bad}");
    }
}

#[test]
fn a_centripetal_load_past_the_limits_is_an_error_not_a_speed() {
    let context = context(RobotSpec::default(), CableModel::Straight);
    let motion = Motion {
        curvature: [0.0, 1e300, 0.0],
        ..Motion::along([1.0, 0.0, 0.0])
    };
    let error = SpeedLimit::at(&context, [40.0, 30.0, 10.0], &motion).unwrap_err();
    assert!(error.to_string().starts_with("curvature"), "{error}");
}
