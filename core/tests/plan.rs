//! The plan (docs/SPEC.md section 15): time-optimal, safe between its grid points,
//! the trapezoid where only v_max and a_max bind, monotone in its bounds, and clear
//! about bad input.

use cablestab::plan::{plan, Curve, Limit, Path, Phase, Plan, PlanError, PlanLimits, PlanOptions};
use cablestab::trajectory::Spiral;
use cablestab::{CableModel, PoseEvaluator, Robot};

fn context(model: CableModel) -> PoseEvaluator {
    PoseEvaluator::new(Robot::default(), model).unwrap()
}

fn straight(context: &PoseEvaluator) -> Path {
    Path::through(
        context.robot(),
        &[[30.0, 30.0, 10.0], [70.0, 50.0, 12.0]],
        Curve::Spline,
    )
    .unwrap()
}

fn limits(context: &PoseEvaluator, v_max: f64, a_max: f64) -> PlanLimits {
    PlanLimits {
        v_max,
        ..PlanLimits::new(context, a_max)
    }
}

fn options(points: usize) -> PlanOptions {
    PlanOptions {
        points,
        ..PlanOptions::default()
    }
}

#[test]
fn a_straight_move_limited_by_v_max_and_a_max_is_the_trapezoid() {
    let context = context(CableModel::Catenary);
    let path = straight(&context);
    let distance = path.length();
    for (v, a) in [(2.0, 0.5), (5.0, 0.2), (1.0, 3.0)] {
        let plan = plan(&context, &path, &limits(&context, v, a), &options(400)).unwrap();
        let closed_form = if distance >= v * v / a {
            distance / v + v / a
        } else {
            2.0 * (distance / a).sqrt()
        };
        println!(
            "v {v} a {a}: {} s against {closed_form} s, {} evaluations",
            plan.duration, plan.evaluations
        );
        assert!(
            (plan.duration - closed_form).abs() <= 2e-3 * closed_form,
            "v_max {v}, a_max {a}: {} s against {closed_form} s",
            plan.duration
        );
        assert!(plan.duration >= closed_form * (1.0 - 1e-9));
        let bindings: Vec<(Phase, Limit)> = plan
            .segments()
            .iter()
            .map(|s| (s.binding.phase, s.binding.limit))
            .collect();
        let mut expected = vec![(Phase::Accelerating, Limit::AccelerationMax)];
        if distance >= v * v / a {
            expected.push((Phase::LimitCurve, Limit::SpeedMax));
        }
        // Braking shorter than two grid intervals is the last interval's.
        if v * v / (2.0 * a) > 2.0 * distance / 399.0 {
            expected.push((Phase::Braking, Limit::AccelerationMax));
        }
        expected.push((Phase::LimitCurve, Limit::EndSpeed));
        assert_eq!(bindings, expected, "v_max {v}, a_max {a}");
    }
}

/// The paper's spiral as a path (parameter: the spiral's own time).
fn spiral() -> Path {
    Path::spiral(Spiral::default(), 10.0).unwrap()
}

/// Whether a pose keeps every limit of the plan, by the core's own evaluation.
fn keeps(context: &PoseEvaluator, limits: &PlanLimits, pose: &cablestab::PoseInput, slack: f64) -> bool {
    let speed = pose.speed();
    let acceleration = pose.acceleration.iter().map(|a| a * a).sum::<f64>().sqrt();
    if speed > limits.v_max * (1.0 + 1e-9) || acceleration > limits.a_max * (1.0 + 1e-9) {
        return false;
    }
    match context.evaluate(pose, None) {
        Ok(report) => report.feasible() && report.stable() && report.stability.omega_d >= limits.omega_min - slack,
        Err(_) => false,
    }
}

fn spiral_limits(context: &PoseEvaluator) -> PlanLimits {
    PlanLimits {
        v_max: 9.0,
        omega_min: 0.01,
        ..PlanLimits::new(context, 5.0)
    }
}

#[test]
fn every_pose_on_a_grid_ten_times_finer_keeps_the_limits() {
    let context = context(CableModel::Catenary);
    let limits = spiral_limits(&context);
    let plan = plan(&context, &spiral(), &limits, &options(120)).unwrap();
    println!(
        "spiral: {} s, {} evaluations, {} repairs",
        plan.duration, plan.evaluations, plan.repairs
    );
    for segment in plan.segments() {
        println!("{segment:?}");
    }
    let poses = plan.poses(10);
    assert_eq!(poses.len(), 119 * 10 + 1);
    for (t, pose) in &poses {
        assert!(keeps(&context, &limits, pose, 1e-6), "t = {t}: {pose:?}");
    }
    // Times increase and end at the duration.
    assert!(poses.windows(2).all(|w| w[1].0 > w[0].0));
    assert!((poses.last().unwrap().0 - plan.duration).abs() <= 1e-9 * plan.duration);
}

/// Every segment where a limit binds: 1 % faster there (x and u times 1.01^2, a uniform
/// time scaling of the segment) makes some pose fail.
fn time_optimal(context: &PoseEvaluator, limits: &PlanLimits, plan: &Plan) {
    // The limits are kept on the whole interval: its poses at 10 per interval.
    let per = 10;
    let poses = plan.poses(per);
    let mut active = 0;
    for segment in plan.segments() {
        if matches!(segment.binding.limit, Limit::EndSpeed | Limit::Corner) {
            continue;
        }
        active += 1;
        let fails = (segment.points[0] * per..=segment.points[1] * per).any(|j| {
            let mut pose = poses[j].1;
            pose.velocity = pose.velocity.map(|v| v * 1.01);
            pose.acceleration = pose.acceleration.map(|a| a * 1.01 * 1.01);
            !keeps(context, limits, &pose, 0.0)
        });
        assert!(fails, "1 % faster keeps every limit on {segment:?}");
    }
    assert!(active > 0);
}

#[test]
fn the_plan_is_time_optimal_for_its_grid() {
    let context = context(CableModel::Catenary);
    let limits = spiral_limits(&context);
    time_optimal(
        &context,
        &limits,
        &plan(&context, &spiral(), &limits, &options(120)).unwrap(),
    );
    let path = straight(&context);
    let limits = limits_for_straight(&context);
    time_optimal(
        &context,
        &limits,
        &plan(&context, &path, &limits, &options(200)).unwrap(),
    );
}

fn limits_for_straight(context: &PoseEvaluator) -> PlanLimits {
    PlanLimits {
        omega_min: 0.05,
        ..limits(context, 8.0, 2.0)
    }
}

#[test]
fn loosening_a_bound_never_slows_the_plan() {
    let context = context(CableModel::Catenary);
    let base = spiral_limits(&context);
    let path = spiral();
    let duration =
        |context: &PoseEvaluator, limits: &PlanLimits| plan(context, &path, limits, &options(80)).unwrap().duration;
    let reference = duration(&context, &base);
    let looser = [
        PlanLimits { v_max: 10.0, ..base },
        PlanLimits { a_max: 6.0, ..base },
        PlanLimits {
            omega_min: 0.005,
            ..base
        },
        PlanLimits { omega_min: 0.0, ..base },
    ];
    for limits in looser {
        let loose = duration(&context, &limits);
        println!("{limits:?}: {loose} s against {reference} s");
        assert!(
            loose <= reference * (1.0 + 1e-4),
            "{limits:?}: {loose} s against {reference} s"
        );
    }
    // The robot's own bounds: a larger T_max, a smaller T_min, a larger r_max.
    for change in [
        |s: &mut cablestab::RobotSpec| s.tension_max *= 2.0,
        |s: &mut cablestab::RobotSpec| s.tension_min /= 2.0,
        |s: &mut cablestab::RobotSpec| s.sag_ratio_max *= 2.0,
    ] {
        let mut spec = Robot::default().spec().clone();
        spec.midline_top = Some(context.midline_top());
        change(&mut spec);
        let loose_context = PoseEvaluator::new(Robot::new(spec).unwrap(), CableModel::Catenary).unwrap();
        let loose = duration(&loose_context, &base);
        assert!(loose <= reference * (1.0 + 1e-4), "{loose} s against {reference} s");
    }
}

#[test]
fn a_path_infeasible_at_rest_names_its_first_failing_point() {
    let context = context(CableModel::Catenary);
    let top = context.midline_top();
    let path = Path::through(
        context.robot(),
        &[[50.0, 45.0, 10.0], [50.0, 45.0, top + 0.5]],
        Curve::Polyline,
    )
    .unwrap();
    let points = 101;
    let error = plan(&context, &path, &PlanLimits::new(&context, 1.0), &options(points)).unwrap_err();
    let PlanError::AtRest { point, s, position, .. } = &error else {
        panic!("{error}")
    };
    let step = path.length() / (points - 1) as f64;
    assert!(position[2] > top && position[2] - step <= top, "{error}");
    assert_eq!(*point, (s / step).round() as usize + 1);
    let message = error.to_string();
    assert!(
        message.contains(&format!("path point {point} of {points}")) && message.contains("at rest"),
        "{message}"
    );
}

#[test]
fn bad_input_names_the_field() {
    let context = context(CableModel::Catenary);
    let path = straight(&context);
    let field = |limits: PlanLimits, options: PlanOptions| match plan(&context, &path, &limits, &options) {
        Err(PlanError::Input(e)) => e.field().to_string(),
        other => panic!("{other:?}"),
    };
    let base = PlanLimits::new(&context, 1.0);
    for a_max in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(field(PlanLimits { a_max, ..base }, options(10)), "plan.a_max");
    }
    for omega_min in [-1e-300, 1.0, 2.0, f64::NAN] {
        assert_eq!(field(PlanLimits { omega_min, ..base }, options(10)), "plan.omega_min");
    }
    for v_max in [0.0, 10.5, f64::NAN] {
        assert_eq!(field(PlanLimits { v_max, ..base }, options(10)), "plan.v_max");
    }
    assert_eq!(
        field(
            PlanLimits {
                start_speed: -1.0,
                ..base
            },
            options(10)
        ),
        "plan.start_speed"
    );
    assert_eq!(
        field(
            PlanLimits {
                end_speed: 11.0,
                ..base
            },
            options(10)
        ),
        "plan.end_speed"
    );
    assert_eq!(
        field(
            PlanLimits {
                jerk_max: Some(-1.0),
                ..base
            },
            options(10)
        ),
        "plan.jerk_max"
    );
    assert_eq!(field(base, options(1)), "plan.points");
    // A point the core refuses (right under pulley 1) is named.
    let under = Path::through(context.robot(), &[[0.0, 0.0, 10.0], [20.0, 20.0, 10.0]], Curve::Spline).unwrap();
    match plan(&context, &under, &base, &options(10)) {
        Err(e @ PlanError::PointRefused { point: 1, .. }) => {
            assert!(e.to_string().contains("path point 1 of 10"), "{e}")
        }
        other => panic!("{other:?}"),
    }
    // A huge a_max is refused; with a subnormal one the first step of x = 2 ds u
    // underflows, and the plan says it cannot leave rest, naming a_max.
    assert_eq!(field(PlanLimits { a_max: 1e300, ..base }, options(10)), "plan.a_max");
    let slow = plan(&context, &path, &PlanLimits { a_max: 1e-310, ..base }, &options(10)).unwrap_err();
    assert_eq!(
        slow,
        PlanError::Stalled {
            point: 1,
            limit: Limit::AccelerationMax
        }
    );
    assert!(slow.to_string().contains("cannot leave rest (a_max)"), "{slow}");
    // A tiny but normal a_max plans a slow move: the trapezoid's 2 sqrt(D / a).
    let crawl = plan(&context, &path, &PlanLimits { a_max: 1e-6, ..base }, &options(50)).unwrap();
    let expected = 2.0 * (path.length() / 1e-6).sqrt();
    assert!(
        (crawl.duration - expected).abs() <= 1e-2 * expected,
        "{} s against {expected} s",
        crawl.duration
    );
}

/// The assumption of docs/SPEC.md section 15.2, sampled: at a fixed x the admitted u of
/// a point form one interval (no gap), on the spiral (where points need their
/// centripetal acceleration) and on a straight move with a margin.
#[test]
fn at_a_fixed_speed_the_admitted_accelerations_form_one_interval() {
    let context = context(CableModel::Catenary);
    let cases = [
        (spiral(), spiral_limits(&context)),
        (straight(&context), limits_for_straight(&context)),
    ];
    for (path, limits) in cases {
        for k in 0..=8 {
            let at = path.at(path.length() * k as f64 / 8.0);
            let tangent = at.tangent.iter().map(|t| t * t).sum::<f64>().sqrt();
            let x_top = (limits.v_max / tangent).powi(2);
            for j in 0..=6 {
                let x = x_top * j as f64 / 6.0;
                let u_top = limits.a_max / tangent;
                let admitted: Vec<bool> = (0..=120)
                    .map(|m| {
                        let u = -u_top + 2.0 * u_top * m as f64 / 120.0;
                        let pose = cablestab::PoseInput {
                            position: at.position,
                            velocity: at.tangent.map(|t| t * x.sqrt()),
                            acceleration: std::array::from_fn(|c| at.tangent[c] * u + at.curvature[c] * x),
                            external_force: [0.0; 3],
                        };
                        keeps(&context, &limits, &pose, 0.0)
                    })
                    .collect();
                let runs = admitted.windows(2).filter(|w| !w[0] && w[1]).count() + usize::from(admitted[0]);
                assert!(runs <= 1, "s = {}, x = {x}: {runs} runs of admitted u", at.s);
            }
        }
    }
}

#[test]
fn a_polyline_stops_at_its_corner_and_keeps_the_limits_between() {
    let context = context(CableModel::Catenary);
    let corner = [50.0, 30.0, 10.0];
    let path = Path::through(
        context.robot(),
        &[[30.0, 30.0, 10.0], corner, [50.0, 50.0, 11.0]],
        Curve::Polyline,
    )
    .unwrap();
    let limits = limits_for_straight(&context);
    let plan = plan(&context, &path, &limits, &options(61)).unwrap();
    // The corner is a grid point, reached at rest, with a corner binding before it.
    let at_corner = plan
        .grid
        .iter()
        .find(|g| g.position == corner)
        .expect("the corner is on the grid");
    assert_eq!(at_corner.speed, 0.0);
    assert!(
        plan.grid.iter().filter(|g| g.speed == 0.0).count() == 3,
        "start, corner, end"
    );
    assert!(plan.segments().iter().any(|s| s.binding.limit == Limit::Corner));
    for (t, pose) in plan.poses(10) {
        assert!(keeps(&context, &limits, &pose, 1e-6), "t = {t}: {pose:?}");
    }
    // Each leg is the trapezoid of its own length.
    let leg = |d: f64| {
        let (v, a) = (limits.v_max, limits.a_max);
        if d >= v * v / a {
            d / v + v / a
        } else {
            2.0 * (d / a).sqrt()
        }
    };
    let expected = leg(20.0) + leg((400.0f64 + 1.0).sqrt());
    assert!(
        plan.duration >= expected * (1.0 - 1e-9),
        "{} s against {expected} s",
        plan.duration
    );
}

#[test]
fn a_corner_between_grid_points_is_reached_at_rest() {
    // The corner falls between the equally spaced grid points and is added to the grid;
    // the closed forms (v_max, a_max) alone would let the plan through it at v_max.
    let context = context(CableModel::Catenary);
    let corner = [50.0, 45.0, 12.0];
    let path = Path::through(
        context.robot(),
        &[[30.0, 30.0, 10.0], corner, [70.0, 40.0, 10.0]],
        Curve::Polyline,
    )
    .unwrap();
    let limits = PlanLimits {
        v_max: 3.0,
        ..limits(&context, 3.0, 1.5)
    };
    let plan = plan(&context, &path, &limits, &options(50)).unwrap();
    let at_corner = plan
        .grid
        .iter()
        .find(|g| g.position == corner)
        .expect("the corner is on the grid");
    assert_eq!(at_corner.speed, 0.0);
    for g in &plan.grid {
        assert!(
            g.speed <= g.speed_limit * (1.0 + 1e-3),
            "s = {}: {} above {}",
            g.s,
            g.speed,
            g.speed_limit
        );
    }
    for (t, pose) in plan.poses(10) {
        assert!(keeps(&context, &limits, &pose, 1e-6), "t = {t}: {pose:?}");
    }
}
