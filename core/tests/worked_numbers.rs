//! docs/SPEC.md section 9: the worked numbers for self-checks.

use cablestab::{tension_distribution, CableModel, CableSpan, CableState, PoseInput, Robot};

fn close(actual: f64, expected: f64, decimals: i32) {
    let tolerance = 0.5 * 10f64.powi(-decimals);
    assert!(
        (actual - expected).abs() <= tolerance,
        "{actual} differs from {expected} by more than {tolerance}"
    );
}

#[test]
fn one_catenary_matches_the_spec() {
    let span = CableSpan {
        horizontal: 100.0,
        vertical: 13.0,
        direction: [1.0, 0.0],
    };
    let cable = CableState::catenary(&span, 0.188 * 9.8, 800.0);
    close(cable.slope_effector, 0.014203, 6);
    close(cable.slope_pulley, 0.246946, 6);
    close(cable.length, 101.060757, 6);
    close(cable.tension_effector, 800.080682, 6);
    close(cable.tension_pulley, 824.031882, 6);
    close(cable.sag, 2.906094, 6);
}

#[test]
fn straight_cables_at_the_spiral_start_match_the_spec() {
    let pose = PoseInput {
        position: [28.5, 20.0, 10.0],
        acceleration: [-3.947842, 0.0, -0.2],
        ..PoseInput::default()
    };
    let solved = tension_distribution(&Robot::default(), CableModel::Straight, &pose, None).unwrap();
    let expected = [849.2521, 442.2346, 270.6154, 423.5681];
    for (t, e) in solved.tensions().iter().zip(expected) {
        // The spec rounds the acceleration to 6 decimals; 1e-3 N covers that.
        assert!((t - e).abs() < 2e-3, "{t} vs {e}");
    }
    assert!(solved.residual < 1e-12);
}

#[test]
fn catenary_at_the_spiral_start_is_feasible_and_balanced() {
    let pose = PoseInput {
        position: [28.5, 20.0, 10.0],
        acceleration: [-3.947842, 0.0, -0.2],
        ..PoseInput::default()
    };
    let solved = tension_distribution(&Robot::default(), CableModel::Catenary, &pose, None).unwrap();
    println!("{:#?}", solved);
    assert!(solved.residual < 1e-9);
}
