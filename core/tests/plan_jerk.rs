//! The jerk bound of a plan (docs/SPEC.md section 15.7): it holds on every interval,
//! computed from the plan's poses alone; every pose is admitted by the core; the
//! straight move is the double-S duration to 2 %; a huge bound changes nothing; bad
//! bounds are named.

use cablestab::plan::{plan, Curve, Path, Plan, PlanError, PlanLimits, PlanOptions};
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

fn limits(context: &PoseEvaluator, v_max: f64, a_max: f64, jerk_max: Option<f64>) -> PlanLimits {
    PlanLimits {
        v_max,
        jerk_max,
        ..PlanLimits::new(context, a_max)
    }
}

fn options(points: usize) -> PlanOptions {
    PlanOptions {
        points,
        ..PlanOptions::default()
    }
}

/// The largest jerk from the poses alone: finite differences of their accelerations
/// over their times, with the acceleration zero before a start and after an end at rest.
fn jerk_of_poses(plan: &Plan) -> f64 {
    let poses = plan.poses(1);
    let mut largest: f64 = 0.0;
    let norm = |a: [f64; 3]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    for pair in poses.windows(2) {
        let ((t0, p0), (t1, p1)) = (&pair[0], &pair[1]);
        let change = std::array::from_fn(|k| p1.acceleration[k] - p0.acceleration[k]);
        largest = largest.max(norm(change) / (t1 - t0));
    }
    let (first, last) = (&poses[0], &poses[poses.len() - 1]);
    if norm(first.1.velocity) == 0.0 {
        largest = largest.max(norm(first.1.acceleration) / (poses[1].0 - first.0));
    }
    if norm(last.1.velocity) == 0.0 {
        largest = largest.max(norm(last.1.acceleration) / (last.0 - poses[poses.len() - 2].0));
    }
    largest
}

/// Every pose 10 per interval, re-evaluated by the core: feasible, stable, within the margin.
fn assert_admitted(context: &PoseEvaluator, plan: &Plan, omega_min: f64) {
    for (t, pose) in plan.poses(10) {
        let report = context.evaluate(&pose, None).unwrap();
        assert!(report.distribution.is_some() && report.stable(), "t = {t}");
        assert!(
            report.stability.omega_d >= omega_min - 1e-6,
            "t = {t}: {}",
            report.stability.omega_d
        );
    }
}

/// The double-S duration of a rest-to-rest move of length h where v_max and a_max are
/// both reached (v j >= a^2, h >= v (v / a + a / j)): h / v + v / a + a / j (L.
/// Biagiotti and C. Melchiorri, Trajectory Planning for Automatic Machines and Robots,
/// Springer 2008, section 3.4).
fn double_s(h: f64, v: f64, a: f64, j: f64) -> f64 {
    assert!(v * j >= a * a && h >= v * (v / a + a / j));
    h / v + v / a + a / j
}

#[test]
fn a_straight_move_is_the_double_s_duration_within_its_bound() {
    let context = context(CableModel::Catenary);
    let path = straight(&context);
    for (v, a, j) in [(2.0, 0.5, 0.5), (2.0, 0.5, 2.0), (1.0, 0.2, 0.1)] {
        let plan = plan(&context, &path, &limits(&context, v, a, Some(j)), &options(400)).unwrap();
        let closed_form = double_s(path.length(), v, a, j);
        let report = plan.jerk.unwrap();
        println!(
            "v {v} a {a} j {j}: {:.4} s, double-S {closed_form:.4} s, unbounded {:.4} s, largest jerk {:.4}",
            plan.duration, report.unbounded_duration, report.largest_jerk
        );
        assert!(
            (plan.duration / closed_form - 1.0).abs() <= 0.02,
            "{} s against {closed_form} s",
            plan.duration
        );
        assert!(plan.duration > report.unbounded_duration);
        let measured = jerk_of_poses(&plan);
        assert!(measured <= j * (1.0 + 1e-9), "jerk {measured} above {j}");
        assert!((measured - report.largest_jerk).abs() <= 1e-9 * j.max(measured));
        assert_admitted(&context, &plan, 0.0);
    }
}

#[test]
fn the_spiral_keeps_its_jerk_bound_and_every_pose() {
    let context = context(CableModel::Catenary);
    let path = Path::spiral(Spiral::default(), 10.0).unwrap();
    let unbounded = plan(&context, &path, &limits(&context, 5.0, 3.0, None), &options(200)).unwrap();
    let bounded = plan(&context, &path, &limits(&context, 5.0, 3.0, Some(2.0)), &options(200)).unwrap();
    let report = bounded.jerk.unwrap();
    println!(
        "spiral: {:.4} s against {:.4} s unbounded; jerk {:.4} (unbounded {:.4}), {} rounds",
        bounded.duration, unbounded.duration, report.largest_jerk, report.unbounded_jerk, report.rounds
    );
    assert_eq!(report.unbounded_duration, unbounded.duration);
    assert!(bounded.duration >= unbounded.duration);
    assert!(jerk_of_poses(&bounded) <= 2.0 * (1.0 + 1e-9));
    assert_admitted(&context, &bounded, 0.0);
}

#[test]
fn a_huge_bound_gives_the_unbounded_plan_exactly() {
    let context = context(CableModel::Catenary);
    let path = straight(&context);
    let unbounded = plan(&context, &path, &limits(&context, 2.0, 0.5, None), &options(100)).unwrap();
    let huge = plan(&context, &path, &limits(&context, 2.0, 0.5, Some(1e300)), &options(100)).unwrap();
    assert_eq!(unbounded.grid, huge.grid);
    assert_eq!(unbounded.duration, huge.duration);
    assert_eq!(huge.jerk.unwrap().rounds, 0);
}

#[test]
fn a_looser_bound_is_never_slower_on_the_straight_move() {
    let context = context(CableModel::Catenary);
    let path = straight(&context);
    let mut previous = f64::INFINITY;
    for j in [0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0] {
        let plan = plan(&context, &path, &limits(&context, 2.0, 0.5, Some(j)), &options(200)).unwrap();
        println!("j {j}: {:.4} s", plan.duration);
        assert!(
            plan.duration <= previous * (1.0 + 1e-4),
            "j {j}: {} s after {previous} s",
            plan.duration
        );
        previous = plan.duration;
    }
}

#[test]
fn bad_jerk_bounds_are_named() {
    let context = context(CableModel::Catenary);
    let path = straight(&context);
    for bad in [0.0, -1.0, -1e-300, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        match plan(&context, &path, &limits(&context, 2.0, 0.5, Some(bad)), &options(20)) {
            Err(PlanError::Input(e)) => assert!(e.to_string().contains("plan.jerk_max"), "{e}"),
            other => panic!("{bad}: {other:?}"),
        }
    }
    // A subnormal bound is valid input; the plan either keeps it or says it cannot.
    match plan(&context, &path, &limits(&context, 2.0, 0.5, Some(1e-310)), &options(20)) {
        Ok(plan) => assert!(jerk_of_poses(&plan) <= 1e-310),
        Err(e) => assert!(e.to_string().contains("plan.jerk_max"), "{e}"),
    }
}

#[test]
fn a_polyline_keeps_its_jerk_bound_through_its_corner() {
    let context = context(CableModel::Catenary);
    let path = Path::through(
        context.robot(),
        &[[30.0, 30.0, 10.0], [50.0, 30.0, 10.0], [50.0, 50.0, 11.0]],
        Curve::Polyline,
    )
    .unwrap();
    let plan = plan(&context, &path, &limits(&context, 3.0, 1.0, Some(0.8)), &options(61)).unwrap();
    let report = plan.jerk.unwrap();
    println!(
        "polyline: {:.4} s against {:.4} s unbounded, {} rounds",
        plan.duration, report.unbounded_duration, report.rounds
    );
    // The bounded plan stops where the unbounded one does, and nowhere else.
    let unbounded = cablestab::plan::plan(&context, &path, &limits(&context, 3.0, 1.0, None), &options(61)).unwrap();
    let stops = |plan: &Plan| -> Vec<usize> { (0..plan.grid.len()).filter(|&k| plan.grid[k].speed == 0.0).collect() };
    assert_eq!(stops(&plan), stops(&unbounded));
    assert!(jerk_of_poses(&plan) <= 0.8 * (1.0 + 1e-9));
    assert!(plan.duration >= report.unbounded_duration);
    assert_admitted(&context, &plan, 0.0);
}
