//! The tension distribution: equilibrium, bounds and optimality against slow,
//! independent methods written here.

use cablestab::{tension_distribution, CableModel, CableSpan, CableState, Constraint, PoseInput, Robot, SolveError};
use proptest::prelude::*;

fn pose(position: [f64; 3], acceleration: [f64; 3]) -> PoseInput {
    PoseInput {
        position,
        acceleration,
        ..PoseInput::default()
    }
}

fn spans(robot: &Robot, p: [f64; 3]) -> [CableSpan; 4] {
    std::array::from_fn(|i| CableSpan::between(p, robot.pulley(i), 1e-9, i).unwrap())
}

fn variance(t: &[f64; 4]) -> f64 {
    let mean = t.iter().sum::<f64>() / 4.0;
    t.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 4.0
}

/// The load the cables must carry for a pose at rest or accelerating.
fn load(robot: &Robot, p: &PoseInput) -> [f64; 3] {
    p.required_force(robot)
}

/// With H_1 fixed, solves the three equilibrium equations for H_2..H_4 by Newton with a
/// finite-difference Jacobian: a point of the solution curve found without the solver.
fn curve_point(robot: &Robot, s: &[CableSpan; 4], force: [f64; 3], h1: f64, guess: [f64; 3]) -> Option<[f64; 4]> {
    let w = robot.cable_weight_per_length();
    let residual = |h: [f64; 4]| -> Option<[f64; 3]> {
        let mut r = [-force[0], -force[1], -force[2]];
        for i in 0..4 {
            if h[i].is_nan() || h[i] <= 0.0 {
                return None;
            }
            let cable = CableState::catenary(&s[i], w, h[i]);
            r[0] += h[i] * s[i].direction[0];
            r[1] += h[i] * s[i].direction[1];
            r[2] += cable.vertical_force_effector;
        }
        Some(r)
    };
    let mut x = guess;
    for _ in 0..50 {
        let r = residual([h1, x[0], x[1], x[2]])?;
        let mut jac = nalgebra::Matrix3::zeros();
        for k in 0..3 {
            let mut y = x;
            let step = 1e-6 * x[k].abs().max(1.0);
            y[k] += step;
            let ry = residual([h1, y[0], y[1], y[2]])?;
            for row in 0..3 {
                jac[(row, k)] = (ry[row] - r[row]) / step;
            }
        }
        let delta = jac.lu().solve(&nalgebra::Vector3::new(-r[0], -r[1], -r[2]))?;
        for k in 0..3 {
            x[k] += delta[k];
        }
        if delta.amax() < 1e-11 * x.iter().fold(0.0f64, |a, b| a.max(b.abs())) {
            return Some([h1, x[0], x[1], x[2]]);
        }
    }
    None
}

fn feasible(robot: &Robot, s: &[CableSpan; 4], h: &[f64; 4]) -> Option<[f64; 4]> {
    let spec = robot.spec();
    let w = robot.cable_weight_per_length();
    let mut t = [0.0; 4];
    for i in 0..4 {
        let c = CableState::catenary(&s[i], w, h[i]);
        if c.tension_effector < spec.tension_min
            || c.tension_pulley > spec.tension_max
            || c.sag_ratio > spec.sag_ratio_max
        {
            return None;
        }
        t[i] = c.tension_effector;
    }
    Some(t)
}

/// The smallest variance among feasible points of a fine scan in H_1.
fn scanned_minimum(robot: &Robot, p: &PoseInput, around: &[f64; 4]) -> Option<f64> {
    let s = spans(robot, p.position);
    let force = load(robot, p);
    let mut best: Option<f64> = None;
    let mut guess = [around[1], around[2], around[3]];
    let (lo, hi) = (0.3 * around[0], 3.0 * around[0]);
    let steps = 6000;
    for k in 0..=steps {
        let h1 = lo + (hi - lo) * k as f64 / steps as f64;
        if let Some(h) = curve_point(robot, &s, force, h1, guess) {
            guess = [h[1], h[2], h[3]];
            if let Some(t) = feasible(robot, &s, &h) {
                let v = variance(&t);
                best = Some(best.map_or(v, |b: f64| b.min(v)));
            }
        }
    }
    best
}

#[test]
fn catenary_optimum_is_not_beaten_by_a_fine_scan() {
    let robot = Robot::default();
    let cases = [
        pose([28.5, 20.0, 10.0], [-3.947842, 0.0, -0.2]),
        pose([50.0, 45.0, 15.0], [0.0, 0.0, 0.0]),
        pose([80.0, 20.0, 5.0], [1.0, -2.0, 0.5]),
        pose([18.5, 30.0, 0.0], [0.0, -3.9, -0.2]),
        pose([60.0, 70.0, 18.0], [0.5, 0.5, 0.0]),
    ];
    for p in cases {
        let solved = tension_distribution(&robot, CableModel::Catenary, &p, None).unwrap();
        let h = solved.horizontal_forces();
        let best = scanned_minimum(&robot, &p, &h).expect("the scan finds feasible points");
        let ours = variance(&solved.tensions());
        assert!(
            ours <= best * (1.0 + 1e-9),
            "at {:?}: solver variance {ours} > scanned {best}",
            p.position
        );
        // The scan is fine enough to mean something: its best point comes within 1 N^2
        // of the solver (the grid step in H_1 limits it, about 0.1 N^2 at the centre).
        assert!(best <= ours * 1.01 + 1.0, "scan {best} far above solver {ours}");
    }
}

#[test]
fn straight_closed_form_matches_brute_force() {
    let robot = Robot::default();
    for p in [
        pose([28.5, 20.0, 10.0], [-3.947842, 0.0, -0.2]),
        pose([70.0, 60.0, 3.0], [1.0, 1.0, 1.0]),
    ] {
        let solved = tension_distribution(&robot, CableModel::Straight, &p, None).unwrap();
        let ours = variance(&solved.tensions());
        // Brute force: every H_1 on a fine grid, the rest from the linear equations.
        let s = spans(&robot, p.position);
        let force = load(&robot, &p);
        let mut best = f64::INFINITY;
        let h1_star = solved.horizontal_forces()[0];
        for k in 0..=200_000 {
            let h1 = h1_star * (0.5 + k as f64 / 200_000.0);
            let m = nalgebra::Matrix3::from_fn(|row, col| {
                let i = col + 1;
                match row {
                    0 => s[i].direction[0],
                    1 => s[i].direction[1],
                    _ => s[i].chord_slope(),
                }
            });
            let rhs = nalgebra::Vector3::new(
                force[0] - h1 * s[0].direction[0],
                force[1] - h1 * s[0].direction[1],
                force[2] - h1 * s[0].chord_slope(),
            );
            let rest = m.lu().solve(&rhs).unwrap();
            let h = [h1, rest[0], rest[1], rest[2]];
            let t: [f64; 4] = std::array::from_fn(|i| h[i] * s[i].chord_length() / s[i].horizontal);
            let spec = robot.spec();
            if t.iter().all(|&x| x >= spec.tension_min && x <= spec.tension_max) {
                best = best.min(variance(&t));
            }
        }
        assert!(ours <= best * (1.0 + 1e-12), "{ours} > {best}");
        assert!(best <= ours * (1.0 + 1e-6), "{best} vs {ours}");
    }
}

#[test]
fn binding_sag_constraint_is_reported_and_respected() {
    // Low and near a corner, the long cables are lightly loaded and the sag limit binds.
    let robot = Robot::default();
    let mut binding_seen = false;
    let mut infeasible_checked = false;
    for x in [10.0, 15.0, 20.0, 25.0, 30.0] {
        for z in [2.0, 5.0, 8.0] {
            let p = pose([x, 10.0, z], [0.0, 0.0, 0.0]);
            match tension_distribution(&robot, CableModel::Catenary, &p, None) {
                Ok(solved) => {
                    for c in &solved.cables {
                        assert!(
                            c.sag_ratio <= robot.spec().sag_ratio_max * (1.0 + 1e-9),
                            "{x} {z} {c:?}"
                        );
                    }
                    binding_seen |= solved.cables.iter().any(|c| (c.sag_ratio - 0.1).abs() < 1e-9);
                }
                Err(SolveError::Infeasible(why)) => {
                    assert!(
                        why.binding.iter().any(|c| matches!(c, Constraint::SagRatio { .. })),
                        "{why}"
                    );
                    // The independent scan agrees that nothing is feasible here.
                    let straight = tension_distribution(&robot, CableModel::Straight, &p, None).unwrap();
                    assert_eq!(
                        scanned_minimum(&robot, &p, &straight.horizontal_forces()),
                        None,
                        "at {:?}",
                        p.position
                    );
                    infeasible_checked = true;
                }
                Err(e) => panic!("{e}"),
            }
        }
    }
    assert!(binding_seen, "expected the sag limit to bind near a corner");
    assert!(infeasible_checked, "expected an infeasible pose near the corner");
}

#[test]
fn infeasible_pose_names_its_binding_constraints() {
    let robot = Robot::default();
    // Outside the frame in plan view: some cable would have to push.
    let p = pose([120.0, 45.0, 10.0], [0.0, 0.0, 0.0]);
    for model in CableModel::ALL {
        match tension_distribution(&robot, model, &p, None) {
            Err(SolveError::Infeasible(why)) => assert!(!why.binding.is_empty(), "{model:?}"),
            other => panic!("{model:?}: expected infeasible, got {other:?}"),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Every returned distribution balances the load to 1e-9 relative and keeps the bounds.
    #[test]
    fn returned_distributions_balance_and_respect_bounds(
        x in 5.0..95.0f64, y in 5.0..85.0f64, z in 0.0..20.0f64,
        ax in -4.0..4.0f64, ay in -4.0..4.0f64, az in -2.0..2.0f64,
        catenary in any::<bool>(),
    ) {
        let robot = Robot::default();
        let model = if catenary { CableModel::Catenary } else { CableModel::Straight };
        let p = pose([x, y, z], [ax, ay, az]);
        if let Ok(d) = tension_distribution(&robot, model, &p, None) {
            prop_assert!(d.residual < 1e-9, "residual {}", d.residual);
            let spec = robot.spec();
            for c in &d.cables {
                prop_assert!(c.tension_effector >= spec.tension_min * (1.0 - 1e-9));
                prop_assert!(c.tension_pulley <= spec.tension_max * (1.0 + 1e-9));
                prop_assert!(c.tension_effector.is_finite() && c.horizontal_force > 0.0);
            }
            let [lower, upper] = d.lambda_interval.expect("a single pose reports its interval");
            prop_assert!(d.lambda >= lower - 1e-6 && d.lambda <= upper + 1e-6);
            // A warm start from a neighbour reaches the same optimum.
            let near = pose([x + 0.05, y, z], [ax, ay, az]);
            if let (Ok(cold), Ok(warm)) = (
                tension_distribution(&robot, model, &near, None),
                tension_distribution(&robot, model, &near, Some(&d.horizontal_forces())),
            ) {
                for (a, b) in cold.tensions().iter().zip(warm.tensions()) {
                    prop_assert!((a - b).abs() <= 1e-8 * a.abs());
                }
            }
        }
    }
}
