//! Irvine's elastic catenary (docs/SPEC.md section 12.1): the closed forms against the
//! plain formulas and numerical integration, the straight (w -> 0) and inextensible
//! (EA -> inf) limits, both solve directions, and the elastic tension distribution.

use cablestab::cable::{CableSpan, CableState};
use cablestab::elastic::{elastic_sag, irvine_spans, solve_for_force, solve_for_length, CableMaterial};
use cablestab::real_cables::real_cables;
use cablestab::{tension_distribution, CableModel, PoseInput, Robot, RobotSpec};
use proptest::prelude::*;

const W: f64 = 0.188 * 9.8;

fn span(l: f64, c: f64) -> CableSpan {
    CableSpan {
        horizontal: l,
        vertical: c,
        direction: [1.0, 0.0],
    }
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Irvine's equations written literally, with the 1/w differences.
fn plain_irvine(w: f64, ea: f64, h: f64, v: f64, l0: f64) -> [f64; 3] {
    let vb = v + w * l0;
    let (tp, tb) = ((h * h + v * v).sqrt(), (h * h + vb * vb).sqrt());
    let l = h * l0 / ea + h / w * ((vb / h).asinh() - (v / h).asinh());
    let c = l0 * (v + vb) / (2.0 * ea) + (tb - tp) / w;
    let integral = |t: f64| 0.5 * (t * (h * h + t * t).sqrt() + h * h * (t / h).asinh());
    let stretched = l0 + (integral(vb) - integral(v)) / (w * ea);
    [l, c, stretched]
}

/// `x(s), z(s), L(s)` by Simpson integration of `dx/ds = H (1/EA + 1/T)`,
/// `dz/ds = V (1/EA + 1/T)`, `dL/ds = 1 + T / EA`.
fn integrated(w: f64, ea: f64, h: f64, v: f64, l0: f64) -> [f64; 3] {
    let n = 20_000;
    let step = l0 / n as f64;
    let mut sum = [0.0; 3];
    for k in 0..=n {
        let weight = if k == 0 || k == n {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let vs = v + w * step * k as f64;
        let t = (h * h + vs * vs).sqrt();
        let f = [h * (1.0 / ea + 1.0 / t), vs * (1.0 / ea + 1.0 / t), 1.0 + t / ea];
        for i in 0..3 {
            sum[i] += weight * f[i];
        }
    }
    sum.map(|s| s * step / 3.0)
}

#[test]
fn closed_forms_equal_the_plain_formulas_and_the_integrals() {
    for (h, v, l0, ea) in [
        (800.0, 120.0, 101.0, 2e6),
        (300.0, -40.0, 60.0, 5e5),
        (2000.0, -150.0, 130.0, 1e7),
        (50.0, 5.0, 30.0, 1e4),
    ] {
        let material = CableMaterial {
            weight: W,
            stiffness: Some(ea),
        };
        let spans = irvine_spans(&material, h, v, l0);
        let got = [spans.horizontal, spans.vertical, l0 + spans.stretch];
        let plain = plain_irvine(W, ea, h, v, l0);
        let numeric = integrated(W, ea, h, v, l0);
        for i in 0..3 {
            assert!(relative(got[i], plain[i]) < 1e-11, "{i}: {} vs {}", got[i], plain[i]);
            assert!(
                (got[i] - numeric[i]).abs() < 1e-9 * l0,
                "{i}: {} vs {}",
                got[i],
                numeric[i]
            );
        }
    }
}

#[test]
fn the_straight_limit_is_the_stretched_chord() {
    // w -> 0: the chord has direction (H, V) / T and length L0 (1 + T / EA).
    let (h, v, l0, ea): (f64, f64, f64, f64) = (900.0, 200.0, 80.0, 1e6);
    let t = (h * h + v * v).sqrt();
    let stretched = l0 * (1.0 + t / ea);
    for weight in [0.0, 1e-12, 1e-8] {
        let material = CableMaterial {
            weight,
            stiffness: Some(ea),
        };
        let spans = irvine_spans(&material, h, v, l0);
        // The weight bends the chord by about w L0 / V of itself.
        let tolerance = 1e-14 + weight * l0 / v;
        assert!(relative(l0 + spans.stretch, stretched) < tolerance, "w = {weight}");
        assert!(
            relative(spans.horizontal, stretched * h / t) < tolerance,
            "w = {weight}"
        );
        assert!(relative(spans.vertical, stretched * v / t) < tolerance, "w = {weight}");
    }
}

#[test]
fn the_inextensible_closed_forms_are_the_catenary_of_spec_section_2() {
    for (l, c, h) in [(100.0, 13.0, 800.0), (40.0, -5.0, 120.0), (130.0, 23.0, 9000.0)] {
        let s = span(l, c);
        let rigid = CableState::catenary(&s, W, h);
        let material = CableMaterial {
            weight: W,
            stiffness: None,
        };
        let spans = irvine_spans(&material, h, rigid.vertical_force_effector, rigid.length);
        assert!(relative(spans.horizontal, l) < 1e-12);
        assert!((spans.vertical - c).abs() < 1e-12 * l);
        assert_eq!(spans.stretch, 0.0);
        let sag = elastic_sag(&material, s.chord_slope(), h, rigid.vertical_force_effector);
        assert!(relative(sag, rigid.sag) < 1e-9, "{sag} vs {}", rigid.sag);
    }
}

#[test]
fn the_sag_is_the_largest_gap_to_the_chord() {
    let material = CableMaterial {
        weight: W,
        stiffness: Some(3e5),
    };
    let (h, l) = (400.0, 90.0);
    let s = span(l, 20.0);
    let state = solve_for_force(&material, &s, h, 0).unwrap();
    let k = s.chord_slope();
    // Gap k x(s) - z(s) at points of the cable, x and z from the closed forms.
    let largest = (0..=4000)
        .map(|i| {
            let part = state.unstrained_length * i as f64 / 4000.0;
            let p = irvine_spans(&material, h, state.vertical_force_effector, part);
            k * p.horizontal - p.vertical
        })
        .fold(0.0, f64::max);
    let sag = elastic_sag(&material, k, h, state.vertical_force_effector);
    assert!(sag >= largest && sag - largest < 1e-6, "{sag} vs {largest}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn both_directions_invert_each_other(
        l in 5.0..140.0f64, c in -10.0..40.0f64, h in 30.0..5000.0f64, ea in 1e4..1e8f64,
    ) {
        let s = span(l, c);
        let material = CableMaterial { weight: W, stiffness: Some(ea) };
        let state = solve_for_force(&material, &s, h, 0).unwrap();
        let spans = irvine_spans(&material, h, state.vertical_force_effector, state.unstrained_length);
        prop_assert!((spans.horizontal - l).abs() < 1e-11 * l);
        prop_assert!((spans.vertical - c).abs() < 1e-11 * l);
        prop_assert!(state.stretch > 0.0);
        let (back, _) = solve_for_length(&material, &s, state.unstrained_length, None, 0).unwrap();
        prop_assert!(relative(back.horizontal_force, h) < 1e-8, "{} vs {h}", back.horizontal_force);
        prop_assert!((back.vertical_force_effector - state.vertical_force_effector).abs() < 1e-8 * h);
    }

    #[test]
    fn a_stiff_cable_tends_to_the_inextensible_catenary(
        l in 5.0..140.0f64, c in -10.0..40.0f64, h in 30.0..5000.0f64,
    ) {
        let s = span(l, c);
        let rigid = CableState::catenary(&s, W, h);
        let stiff = CableMaterial { weight: W, stiffness: Some(1e16) };
        let state = solve_for_force(&stiff, &s, h, 0).unwrap();
        // Stretch ~ T L / EA: far below 1e-9 of the length (T < 1e5 N here).
        prop_assert!(relative(state.unstrained_length, rigid.length) < 1e-9);
        prop_assert!((state.vertical_force_effector - rigid.vertical_force_effector).abs() < 1e-8 * rigid.tension_effector);
        // EA (L - L0) is the integral of the tension: between H L and T_max L.
        let integral = state.stretch * 1e16;
        prop_assert!(integral >= h * rigid.length * (1.0 - 1e-6));
        prop_assert!(integral <= rigid.tension_effector.max(rigid.tension_pulley) * rigid.length * (1.0 + 1e-6));
    }
}

fn elastic_robot(ea: Option<f64>) -> Robot {
    Robot::new(RobotSpec {
        cable_stiffness: ea,
        ..RobotSpec::default()
    })
    .unwrap()
}

#[test]
fn absent_stiffness_changes_nothing() {
    let pose = PoseInput::at_rest([30.0, 40.0, 15.0]);
    let default = tension_distribution(&Robot::default(), CableModel::Catenary, &pose, None).unwrap();
    let none = tension_distribution(&elastic_robot(None), CableModel::Catenary, &pose, None).unwrap();
    assert_eq!(default, none);
}

#[test]
fn the_elastic_distribution_balances_the_load_and_tends_to_the_inextensible_one() {
    let pose = PoseInput::at_rest([30.0, 40.0, 15.0]);
    let rigid = tension_distribution(&Robot::default(), CableModel::Catenary, &pose, None).unwrap();
    let stiff = tension_distribution(&elastic_robot(Some(1e14)), CableModel::Catenary, &pose, None).unwrap();
    for i in 0..4 {
        assert!(relative(stiff.cables[i].horizontal_force, rigid.cables[i].horizontal_force) < 1e-8);
    }
    // A soft cable: a different, balanced distribution whose lengths reproduce the spans.
    let robot = elastic_robot(Some(2e5));
    let soft = tension_distribution(&robot, CableModel::Catenary, &pose, None).unwrap();
    assert!(soft.residual < 1e-9, "residual {}", soft.residual);
    let lengths = real_cables(&robot, pose.position, &soft).unwrap();
    for i in 0..4 {
        assert!(lengths.stretches[i] > 0.0);
        assert!(
            relative(
                lengths.unstrained_lengths[i] + lengths.stretches[i],
                soft.cables[i].length
            ) < 1e-12
        );
        assert!(soft.cables[i].tension_pulley > soft.cables[i].tension_effector);
    }
}

#[test]
fn an_inextensible_winch_pays_out_the_arc_length() {
    let pose = PoseInput::at_rest([30.0, 40.0, 15.0]);
    let robot = Robot::default();
    for model in CableModel::ALL {
        let d = tension_distribution(&robot, model, &pose, None).unwrap();
        let lengths = real_cables(&robot, pose.position, &d).unwrap();
        for i in 0..4 {
            assert_eq!(lengths.unstrained_lengths[i], d.cables[i].length);
            assert_eq!(lengths.stretches[i], 0.0);
        }
    }
}

#[test]
fn a_straight_elastic_winch_pays_out_the_chord_less_its_stretch() {
    let pose = PoseInput::at_rest([30.0, 40.0, 15.0]);
    let ea = 1e5;
    let robot = elastic_robot(Some(ea));
    let d = tension_distribution(&robot, CableModel::Straight, &pose, None).unwrap();
    let lengths = real_cables(&robot, pose.position, &d).unwrap();
    for i in 0..4 {
        let c = d.cables[i];
        assert!(
            relative(
                lengths.unstrained_lengths[i] * (1.0 + c.tension_effector / ea),
                c.length
            ) < 1e-14
        );
    }
}

#[test]
fn cable_stiffness_must_be_positive() {
    for ea in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err = Robot::new(RobotSpec {
            cable_stiffness: Some(ea),
            ..RobotSpec::default()
        })
        .unwrap_err();
        assert_eq!(err.field(), "robot.cable_stiffness", "{ea}");
    }
    let toml: Robot = toml::from_str("cable_stiffness = 2.5e6\n").unwrap();
    assert_eq!(toml.spec().cable_stiffness, Some(2.5e6));
}

#[test]
fn a_singular_jacobian_says_so_and_names_the_cable() {
    let error = cablestab::elastic::ElasticError::SingularJacobian {
        cable: 2,
        horizontal_force: 800.0,
    };
    assert_eq!(
        error.to_string(),
        "cable 2: the elastic catenary's Jacobian is singular at H = 800 N, so its derivatives by H are undefined"
    );
}
