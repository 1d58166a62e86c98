//! Properties of the solver contract (docs/SPEC.md section 10): feasibility is
//! monotone in every bound, no output holds a NaN or infinity, every returned
//! distribution balances the load to 1e-9, and the answer does not depend on the
//! unit of length.

use cablestab::single_cable::{solve_cable, CableGiven};
use cablestab::{tension_distribution, CableModel, PoseInput, Robot, RobotSpec, SolveError, TensionDistribution};
use proptest::prelude::*;
use proptest::test_runner::{RngAlgorithm, TestRng, TestRunner};

fn variance(t: &[f64; 4]) -> f64 {
    let mean = t.iter().sum::<f64>() / 4.0;
    t.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 4.0
}

fn accelerating(position: [f64; 3], acceleration: [f64; 3]) -> PoseInput {
    PoseInput {
        position,
        acceleration,
        ..PoseInput::default()
    }
}

/// A returned distribution is finite and balances the load to 1e-9.
fn honest(d: &TensionDistribution) -> bool {
    d.residual <= 1e-9
        && d.residual.is_finite()
        && d.lambda.is_finite()
        && d.cables.iter().all(|c| c.is_finite() && c.horizontal_force > 0.0)
}

/// The tight answer, when feasible, stays feasible under the loose bounds and its
/// variance is not exceeded there: `Ok(true)` when that was checked, `Ok(false)` when
/// the tight problem is proven infeasible or refuses the input (nothing to check). A
/// tight problem that did not converge fails: it is neither solved nor proven
/// infeasible.
fn check_monotone(tight: &RobotSpec, loose: &RobotSpec, pose: &PoseInput) -> Result<bool, TestCaseError> {
    let solve =
        |spec: &RobotSpec| tension_distribution(&Robot::new(spec.clone()).unwrap(), CableModel::Catenary, pose, None);
    let narrow = match solve(tight) {
        Ok(narrow) => narrow,
        Err(SolveError::Infeasible(_) | SolveError::Input(_)) => return Ok(false),
        Err(e) => return Err(TestCaseError::fail(format!("the tight problem: {e}"))),
    };
    prop_assert!(honest(&narrow), "{narrow:?}");
    let wide = solve(loose);
    prop_assert!(wide.is_ok(), "lost by loosening: {wide:?}");
    let wide = wide.unwrap();
    prop_assert!(honest(&wide), "{wide:?}");
    let (v_narrow, v_wide) = (variance(&narrow.tensions()), variance(&wide.tensions()));
    let scale = narrow.tensions().iter().sum::<f64>() / 4.0;
    prop_assert!(
        v_wide <= v_narrow + 1e-7 * scale * scale,
        "variance raised by loosening: {v_wide} > {v_narrow}"
    );
    Ok(true)
}

/// Cases of each monotonicity property of the paper's robot, and how many must be
/// feasible under the tight bounds (17 to 31 are, from the fixed seed).
const CASES: (u32, u32) = (48, 12);
/// The same for random robots, whose tight bounds are mostly infeasible (80 are
/// feasible).
const RANDOM_ROBOT_CASES: (u32, u32) = (480, 40);

/// Runs `cases` cases of `strategy` through `check` from a fixed seed (the same cases
/// every run) and fails unless at least `at_least` of them were feasible under the
/// tight bounds, so that the comparison really ran.
fn counted<S: Strategy>(
    (cases, at_least): (u32, u32),
    strategy: S,
    check: impl Fn(S::Value) -> Result<bool, TestCaseError>,
) {
    let config = ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    };
    let rng = TestRng::deterministic_rng(RngAlgorithm::ChaCha);
    let checked = std::cell::Cell::new(0u32);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let result = runner.run(&strategy, |value| {
        if check(value)? {
            checked.set(checked.get() + 1);
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    assert!(
        checked.get() >= at_least,
        "only {} of {cases} cases were feasible under the tight bounds (at least {at_least} wanted)",
        checked.get()
    );
}

fn random_pose() -> impl Strategy<Value = PoseInput> {
    (
        0.0..100.0f64,
        0.0..90.0f64,
        -40.0..20.0f64,
        prop::array::uniform3(-10.0..10.0f64),
    )
        .prop_map(|(x, y, z, a)| accelerating([x, y, z], a))
}

#[test]
fn raising_the_sag_limit_never_loses_a_pose() {
    counted(
        CASES,
        (random_pose(), 0.02..2.0f64, 1.0..20.0f64),
        |(pose, r, factor)| {
            let tight = RobotSpec {
                sag_ratio_max: r,
                ..RobotSpec::default()
            };
            let loose = RobotSpec {
                sag_ratio_max: (r * factor).min(1e3),
                ..RobotSpec::default()
            };
            check_monotone(&tight, &loose, &pose)
        },
    );
}

/// Deep sag limits, up to the largest accepted r_max.
#[test]
fn the_deepest_sag_limit_keeps_every_pose() {
    counted(CASES, (random_pose(), 0.3..50.0f64), |(pose, r)| {
        let tight = RobotSpec {
            sag_ratio_max: r,
            ..RobotSpec::default()
        };
        let loose = RobotSpec {
            sag_ratio_max: 1e3,
            ..RobotSpec::default()
        };
        check_monotone(&tight, &loose, &pose)
    });
}

#[test]
fn raising_t_max_never_loses_a_pose() {
    counted(
        CASES,
        (random_pose(), 300.0..3000.0f64, 1.0..10.0f64),
        |(pose, t, factor)| {
            let tight = RobotSpec {
                tension_max: t,
                sag_ratio_max: 0.3,
                ..RobotSpec::default()
            };
            let loose = RobotSpec {
                tension_max: t * factor,
                sag_ratio_max: 0.3,
                ..RobotSpec::default()
            };
            check_monotone(&tight, &loose, &pose)
        },
    );
}

#[test]
fn lowering_t_min_never_loses_a_pose() {
    counted(
        CASES,
        (random_pose(), 1.0..400.0f64, 0.0..1.0f64),
        |(pose, t, factor)| {
            let tight = RobotSpec {
                tension_min: t,
                sag_ratio_max: 0.3,
                ..RobotSpec::default()
            };
            let loose = RobotSpec {
                tension_min: (t * factor).max(1e-3),
                sag_ratio_max: 0.3,
                ..RobotSpec::default()
            };
            check_monotone(&tight, &loose, &pose)
        },
    );
}

/// Random robots, loads and bounds: loosening any one bound by a factor keeps every
/// feasible pose, and the tight problem never fails to converge.
#[test]
fn random_robots_are_monotone_in_every_bound() {
    let robot = (
        5.0..300.0f64,
        5.0..300.0f64,
        3.0..80.0f64,
        -0.3..0.3f64,
        0.001..3.0f64,
        0.1..500.0f64,
    );
    let bounds = (0.1..200.0f64, 10.0..50_000.0f64, 0.01..0.5f64);
    let load = (
        -0.2..1.2f64,
        -0.2..1.2f64,
        -0.5..1.1f64,
        -20.0..20.0f64,
        -20.0..20.0f64,
        0..3u8,
        1.0..10.0f64,
    );
    counted(RANDOM_ROBOT_CASES, (robot, bounds, load), |(robot, bounds, load)| {
        let (width, depth, height, skew, density, mass) = robot;
        let (tension_min, tension_span, sag) = bounds;
        let (fx, fy, fz, ax, az, which, factor) = load;
        let tight = RobotSpec {
            pulleys: [
                [0.0, 0.0, height],
                [width, skew * depth, height * (1.0 + skew)],
                [width, depth, height],
                [skew * width, depth, height * (1.0 - skew)],
            ],
            cable_density: density,
            end_effector_mass: mass,
            tension_min,
            tension_max: tension_min + tension_span,
            sag_ratio_max: sag,
            ..RobotSpec::default()
        };
        if Robot::new(tight.clone()).is_err() {
            return Ok(false);
        }
        let mut loose = tight.clone();
        match which {
            0 => loose.sag_ratio_max *= factor,
            1 => loose.tension_max *= factor,
            _ => loose.tension_min /= factor,
        }
        let pose = accelerating([fx * width, fy * depth, fz * height], [ax, 0.0, az]);
        check_monotone(&tight, &loose, &pose)
    });
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Robots and poses over many orders of magnitude: an error, or finite numbers
    /// with a residual below 1e-9.
    #[test]
    fn any_finite_input_gives_an_error_or_an_honest_answer(
        log_size in -2.0..11.5f64, aspect in 0.2..5.0f64, log_height in -2.0..11.5f64,
        log_density in -60.0..3.0f64, log_mass in -6.0..12.0f64,
        log_t_min in -6.0..8.0f64, log_t_ratio in 0.01..20.0f64, log_sag in -3.0..3.0f64,
        fx in -0.5..1.5f64, fy in -0.5..1.5f64, fz in -2.0..1.2f64,
        log_accel in -3.0..6.0f64, direction in prop::array::uniform3(-1.0..1.0f64),
        catenary in any::<bool>(),
    ) {
        let (size, height) = (10f64.powf(log_size), 10f64.powf(log_height));
        let spec = RobotSpec {
            pulleys: [
                [0.0, 0.0, height],
                [size, 0.0, height],
                [size, size * aspect, height * 0.9],
                [0.0, size * aspect, height],
            ],
            cable_density: 10f64.powf(log_density),
            end_effector_mass: 10f64.powf(log_mass),
            tension_min: 10f64.powf(log_t_min),
            tension_max: 10f64.powf(log_t_min + log_t_ratio),
            sag_ratio_max: 10f64.powf(log_sag),
            ..RobotSpec::default()
        };
        let Ok(robot) = Robot::new(spec) else { return Ok(()) };
        let accel = 10f64.powf(log_accel);
        let pose = accelerating(
            [fx * size, fy * size * aspect, fz * height],
            direction.map(|d| d * accel),
        );
        let model = if catenary { CableModel::Catenary } else { CableModel::Straight };
        match tension_distribution(&robot, model, &pose, None) {
            Ok(d) => {
                prop_assert!(honest(&d), "{d:?}");
                if let Some([lo, hi]) = d.lambda_interval {
                    prop_assert!(!lo.is_nan() && !hi.is_nan() && lo <= hi);
                }
            }
            Err(e) => prop_assert!(!e.to_string().contains("NaN"), "{e}"),
        }
    }

    /// The same robot in millimetres (lengths x 1000, density / 1000, so that every
    /// force is unchanged) has the same feasibility and the same tensions.
    #[test]
    fn a_robot_scaled_by_a_thousand_gives_the_same_answer(pose in random_pose(), r in 0.05..1.0f64, catenary in any::<bool>()) {
        let metres = RobotSpec { sag_ratio_max: r, ..RobotSpec::default() };
        let millimetres = RobotSpec {
            pulleys: metres.pulleys.map(|p| p.map(|x| x * 1e3)),
            cable_density: metres.cable_density / 1e3,
            ..metres.clone()
        };
        let model = if catenary { CableModel::Catenary } else { CableModel::Straight };
        let scaled = PoseInput { position: pose.position.map(|x| x * 1e3), ..pose };
        let a = tension_distribution(&Robot::new(metres).unwrap(), model, &pose, None);
        let b = tension_distribution(&Robot::new(millimetres).unwrap(), model, &scaled, None);
        match (a, b) {
            (Ok(a), Ok(b)) => {
                for (x, y) in a.tensions().iter().zip(b.tensions()) {
                    prop_assert!((x - y).abs() <= 1e-6 * x.abs().max(1.0), "{x} vs {y}");
                }
            }
            (Err(SolveError::Infeasible(_)), Err(SolveError::Infeasible(_))) => {}
            (Err(SolveError::Input(_)), Err(SolveError::Input(_))) => {}
            (a, b) => prop_assert!(false, "metres {a:?}, millimetres {b:?}"),
        }
    }

    /// The single-cable calculator: forward and inverse give finite numbers or an
    /// error, and the inverse reproduces the length it was given.
    #[test]
    fn single_cable_is_finite_or_refused(
        log_span in -3.0..12.0f64, rise_ratio in -3.0..3.0f64, log_weight in -120.0..10.0f64,
        log_h in -10.0..16.0f64, log_excess in -10.0..8.0f64,
    ) {
        let (span, weight) = (10f64.powf(log_span), 10f64.powf(log_weight));
        let rise = rise_ratio * span;
        if let Ok(c) = solve_cable(span, rise, weight, CableGiven::HorizontalForce(10f64.powf(log_h))) {
            prop_assert!(c.is_finite(), "{c:?}");
        }
        let chord = span.hypot(rise);
        let length = chord * (1.0 + 10f64.powf(log_excess));
        if let Ok(c) = solve_cable(span, rise, weight, CableGiven::Length(length)) {
            prop_assert!(c.is_finite(), "{c:?}");
            prop_assert!((c.length - length).abs() <= 1e-9 * length, "L {} vs {length}", c.length);
        }
    }
}
