//! The plan (docs/SPEC.md section 15): time-optimal, safe between its grid points,
//! the trapezoid where only v_max and a_max bind, monotone in its bounds, and clear
//! about bad input.

use cablestab::plan::{plan, Curve, Limit, Path, Phase, Plan, PlanError, PlanLimits, PlanOptions};
use cablestab::trajectory::Spiral;
use cablestab::{CableModel, Robot, StabilityContext};

fn context(model: CableModel) -> StabilityContext {
    StabilityContext::new(Robot::default(), model).unwrap()
}

fn straight(context: &StabilityContext) -> Path {
    Path::through(context.robot(), &[[30.0, 30.0, 10.0], [70.0, 50.0, 12.0]], Curve::Spline).unwrap()
}

fn limits(context: &StabilityContext, v_max: f64, a_max: f64) -> PlanLimits {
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
        println!("v {v} a {a}: {} s against {closed_form} s, {} evaluations", plan.duration, plan.evaluations);
        assert!(
            (plan.duration - closed_form).abs() <= 2e-3 * closed_form,
            "v_max {v}, a_max {a}: {} s against {closed_form} s",
            plan.duration
        );
        assert!(plan.duration >= closed_form * (1.0 - 1e-9));
        for segment in plan.segments() {
            assert!(
                matches!(segment.binding.limit, Limit::SpeedMax | Limit::AccelerationMax | Limit::EndSpeed),
                "{segment:?}"
            );
        }
    }
}
