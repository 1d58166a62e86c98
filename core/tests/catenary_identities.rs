//! docs/SPEC.md section 2 identities as property tests over random geometry.

use cablestab::cable::catenary_profile;
use cablestab::{CableSpan, CableState};
use proptest::prelude::*;

fn span(horizontal: f64, vertical: f64) -> CableSpan {
    CableSpan {
        horizontal,
        vertical,
        direction: [1.0, 0.0],
    }
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// `V_B - V_P = w L` and `T_B - T_P = w c`.
    #[test]
    fn end_forces_carry_the_cable_weight(l in 1.0..200.0f64, c in -30.0..60.0f64, w in 0.1..5.0f64, h in 50.0..20_000.0f64) {
        let cable = CableState::catenary(&span(l, c), w, h);
        let vertical_pulley = h * cable.slope_pulley;
        prop_assert!(relative(vertical_pulley - cable.vertical_force_effector, w * cable.length) < 1e-9);
        prop_assert!((cable.tension_pulley - cable.tension_effector - w * c).abs() < 1e-9 * cable.tension_pulley);
    }

    /// As rho -> 0 the catenary tends to the straight cable.
    #[test]
    fn light_cable_tends_to_the_straight_cable(l in 1.0..200.0f64, c in -30.0..60.0f64, h in 50.0..20_000.0f64) {
        let straight = CableState::straight(&span(l, c), h);
        let light = CableState::catenary(&span(l, c), 1e-7, h);
        prop_assert!(relative(light.tension_effector, straight.tension_effector) < 1e-6);
        prop_assert!(relative(light.length, straight.length) < 1e-6);
        prop_assert!((light.slope_effector - straight.slope_effector).abs() < 1e-6);
        prop_assert!(light.sag < 1e-6 * l);
    }

    /// The profile ends at the pulley, its arc length is L and its largest gap to the
    /// chord is the sag d, all from an independent numerical profile.
    #[test]
    fn profile_length_and_sag_match_the_formulas(l in 5.0..150.0f64, c in -20.0..40.0f64, w in 0.5..3.0f64, h in 100.0..5_000.0f64) {
        let s = span(l, c);
        let cable = CableState::catenary(&s, w, h);
        let points = catenary_profile(&s, w, h, 20_001);
        let last = points[points.len() - 1];
        prop_assert!((last[0] - l).abs() < 1e-9 * l);
        prop_assert!((last[1] - c).abs() < 1e-7 * l);
        let arc: f64 = points.windows(2).map(|p| (p[1][0] - p[0][0]).hypot(p[1][1] - p[0][1])).sum();
        prop_assert!(relative(arc, cable.length) < 1e-6, "arc {} vs L {}", arc, cable.length);
        let gap = points.iter().map(|p| c / l * p[0] - p[1]).fold(f64::NEG_INFINITY, f64::max);
        prop_assert!((gap - cable.sag).abs() < 1e-6 * l, "gap {} vs sag {}", gap, cable.sag);
    }
}

#[test]
fn single_cable_inverse_recovers_the_horizontal_force() {
    use cablestab::single_cable::{solve_cable, CableGiven};
    for (l, c, w, h) in [
        (100.0, 13.0, 1.8424, 800.0),
        (40.0, -5.0, 0.5, 20.0),
        (150.0, 30.0, 3.0, 50_000.0),
    ] {
        let forward = solve_cable(l, c, w, CableGiven::HorizontalForce(h)).unwrap();
        let inverse = solve_cable(l, c, w, CableGiven::Length(forward.length)).unwrap();
        assert!(
            relative(inverse.horizontal_force, h) < 1e-8,
            "{} vs {h}",
            inverse.horizontal_force
        );
    }
}
