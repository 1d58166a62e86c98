//! The newer doors at their edges, by generated attack: forward statics, the cable
//! stiffness EA and the end-effector mass, grey relational analysis. Every case ends
//! in a typed error naming the field, or in finite numbers that pass their own
//! residual check, recomputed here from the returned cables (docs/SPEC.md sections
//! 6, 10.2, 10.4, 12.3). Beside it, the monotonicity of feasibility (section 10.3)
//! over random robots with elastic catenaries.

use cablestab::elastic::{irvine_spans, CableMaterial};
use cablestab::forward::{forward_statics, ForwardError, ForwardInput, ForwardSolution};
use cablestab::gra::{self, Criterion, Extremes, GraOptions, Normalisation};
use cablestab::{tension_distribution, CableModel, InputError, PoseInput, Robot, RobotSpec, SolveError};
use proptest::prelude::*;

/// Numbers at the edges of double precision and of the accepted ranges.
const EDGES: [f64; 16] = [
    0.0,
    -0.0,
    -1.0,
    5e-324,
    1e-320,
    1e-300,
    1e-9,
    1.0,
    1e12,
    1e13,
    1e15,
    1e16,
    1e300,
    f64::MAX,
    f64::NAN,
    f64::INFINITY,
];

fn edge() -> impl Strategy<Value = f64> {
    prop::sample::select(EDGES.to_vec()).prop_flat_map(|x| prop_oneof![Just(x), Just(-x)])
}

fn robot(ea: Option<f64>) -> Robot {
    Robot::new(RobotSpec {
        cable_stiffness: ea,
        ..RobotSpec::default()
    })
    .unwrap()
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// The relative force misfit of a solution, recomputed from its cables and
/// position: `f_i = (H_i u_i, V_P,i)` with `u_i` the horizontal direction to B_i.
fn recomputed_residual(robot: &Robot, input: &ForwardInput, s: &ForwardSolution) -> f64 {
    let spec = robot.spec();
    let f = input.external_force;
    let load = [-f[0], -f[1], spec.end_effector_mass * spec.gravity - f[2]];
    let mut net = [0.0; 3];
    for (i, c) in s.cables.iter().enumerate() {
        let b = robot.pulley(i);
        let (dx, dy) = (b[0] - s.position[0], b[1] - s.position[1]);
        let l = dx.hypot(dy);
        if c.horizontal_force != 0.0 {
            net[0] += c.horizontal_force * dx / l;
            net[1] += c.horizontal_force * dy / l;
        }
        net[2] += c.vertical_force_effector;
    }
    distance(net, load) / distance(load, [0.0; 3])
}

/// The largest gap between a catenary's Irvine spans for its forces and length and
/// the spans between P and its pulley, m.
fn largest_span_gap(robot: &Robot, input: &ForwardInput, s: &ForwardSolution) -> f64 {
    let material = CableMaterial {
        weight: robot.cable_weight_per_length(),
        stiffness: robot.spec().cable_stiffness,
    };
    (0..4)
        .map(|i| {
            let c = &s.cables[i];
            let spans = irvine_spans(
                &material,
                c.horizontal_force,
                c.vertical_force_effector,
                input.lengths[i],
            );
            let b = robot.pulley(i);
            let l = (b[0] - s.position[0]).hypot(b[1] - s.position[1]);
            (spans.horizontal - l).hypot(spans.vertical - (b[2] - s.position[2]))
        })
        .fold(0.0, f64::max)
}

/// The contract of one forward call: a typed error naming a field of the input, or
/// an equilibrium that is finite and balances the load to 1e-9.
fn check_forward(robot: &Robot, model: CableModel, input: &ForwardInput) -> Result<(), TestCaseError> {
    match forward_statics(robot, model, input) {
        Err(ForwardError::Input(e)) => {
            prop_assert!(e.field().starts_with("forward."), "{e}");
        }
        Err(ForwardError::NotConverged(why) | ForwardError::NoEquilibrium(why)) => {
            prop_assert!(!why.is_empty());
        }
        Ok(s) => {
            let numbers = s.position.iter().chain(s.cables.iter().flat_map(|c| {
                [
                    &c.horizontal_force,
                    &c.vertical_force_effector,
                    &c.tension_effector,
                    &c.tension_pulley,
                    &c.stretch,
                ]
            }));
            prop_assert!(numbers.into_iter().all(|x| x.is_finite()), "{s:?}");
            if let Some(k) = &s.stiffness {
                prop_assert!(k.eigenvalues.iter().all(|x| x.is_finite()), "{s:?}");
                prop_assert!(k.frequencies.unwrap_or_default().iter().all(|x| x.is_finite()), "{s:?}");
            }
            prop_assert!(s.residual <= 1e-9, "{s:?}");
            let recomputed = recomputed_residual(robot, input, &s);
            prop_assert!(recomputed <= 1e-9 + 1e-14, "recomputed residual {recomputed:e}: {s:?}");
            if model == CableModel::Catenary {
                let gap = largest_span_gap(robot, input, &s);
                prop_assert!(gap <= 1e-9 * robot.size(), "span gap {gap:e} m: {s:?}");
            }
            prop_assert!(s
                .cables
                .iter()
                .all(|c| c.tension_effector >= 0.0 && c.tension_pulley >= 0.0));
        }
    }
    Ok(())
}

/// Lengths near those that reach a point of the workspace (so that many cases have an
/// equilibrium), or numbers at the edges.
fn lengths() -> impl Strategy<Value = [f64; 4]> {
    let near = (
        prop::array::uniform3(0.0..1.0f64),
        prop::array::uniform4(-0.05..0.05f64),
    )
        .prop_map(|(p, stretch)| {
            let robot = Robot::default();
            let point = [100.0 * p[0], 90.0 * p[1], 23.0 * p[2] - 5.0];
            std::array::from_fn(|i| distance(point, robot.pulley(i)) * (1.0 + stretch[i]))
        });
    let mixed = (prop::array::uniform4(1.0..200.0f64), 0..4usize, edge()).prop_map(|(mut l, i, e)| {
        l[i] = e;
        l
    });
    prop_oneof![3 => near, 1 => mixed, 1 => prop::array::uniform4(edge())]
}

fn external_force() -> impl Strategy<Value = [f64; 3]> {
    prop_oneof![
        3 => prop::array::uniform3(-200.0..200.0f64),
        1 => (prop::array::uniform3(-200.0..200.0f64), 0..3usize, edge()).prop_map(|(mut f, i, e)| {
            f[i] = e;
            f
        }),
    ]
}

fn stiffness() -> impl Strategy<Value = Option<f64>> {
    prop_oneof![Just(None), (1e4..1e9f64).prop_map(Some), edge().prop_map(Some),]
}

fn model() -> impl Strategy<Value = CableModel> {
    prop_oneof![Just(CableModel::Straight), Just(CableModel::Catenary)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Forward statics over lengths, loads, guesses, models and EA at their edges.
    #[test]
    fn forward_statics_is_honest_at_its_edges(
        lengths in lengths(), external_force in external_force(), ea in stiffness(), model in model(),
        guess in prop_oneof![3 => Just(None), 1 => prop::array::uniform3(edge()).prop_map(Some)],
    ) {
        let spec = RobotSpec { cable_stiffness: ea, ..RobotSpec::default() };
        let robot = match Robot::new(spec) {
            Ok(robot) => robot,
            Err(e) => {
                prop_assert_eq!(e.field(), "robot.cable_stiffness");
                return Ok(());
            }
        };
        check_forward(&robot, model, &ForwardInput { lengths, external_force, guess })?;
    }

    /// The robot's EA and mass: accepted only within their ranges, refused naming
    /// the field otherwise.
    #[test]
    fn stiffness_and_mass_have_a_range(ea in prop_oneof![edge(), -1e20..1e20f64], mass in prop_oneof![edge(), 0.0..1e3f64]) {
        let cable = Robot::new(RobotSpec { cable_stiffness: Some(ea), ..RobotSpec::default() });
        let in_range = (10_000.0..=1e15).contains(&ea);
        prop_assert_eq!(cable.is_ok(), in_range, "{:?}", cable);
        if let Err(e) = cable {
            prop_assert_eq!(e.field(), "robot.cable_stiffness");
        }
        let heavy = Robot::new(RobotSpec { end_effector_mass: mass, ..RobotSpec::default() });
        let in_range = mass >= 1e-100 && mass * 9.8 <= 1e15;
        prop_assert_eq!(heavy.is_ok(), in_range, "{:?}", heavy);
        if let Err(e) = heavy {
            prop_assert_eq!(e.field(), "robot.end_effector_mass");
        }
    }

    /// Grey relational analysis on data and zeta at their edges: an error, or
    /// degrees in (0, 1].
    #[test]
    fn grey_relational_degrees_lie_in_zero_one(
        reference in prop::collection::vec(prop_oneof![edge(), -10.0..10.0f64], 1..5),
        others in prop::collection::vec(prop::collection::vec(prop_oneof![edge(), -10.0..10.0f64], 1..5), 1..4),
        zeta in prop_oneof![edge(), 0.0..1.0f64],
        normalisation in prop_oneof![Just(Normalisation::MinMax), Just(Normalisation::Initial), Just(Normalisation::Mean)],
        per_sequence in any::<bool>(),
    ) {
        let options = GraOptions {
            zeta,
            normalisation,
            extremes: if per_sequence { Extremes::PerSequence } else { Extremes::Global },
            weights: None,
        };
        let results = [
            gra::sequences(&reference, &others, &options),
            gra::decision_matrix(&others, &vec![Criterion::LargerBetter; others[0].len()], &options),
            gra::decision_matrix(&others, &vec![Criterion::SmallerBetter; others[0].len()], &options),
        ];
        for result in results.into_iter().flatten() {
            prop_assert!(result.degrees.iter().all(|&r| (0.0..=1.0).contains(&r)), "{result:?}");
        }
    }
}

/// Random robots (skewed pulleys, masses, bounds) with elastic or inextensible
/// catenaries: the tight problem, when feasible, stays feasible when one bound is
/// loosened (docs/SPEC.md section 10.3).
fn check_monotone(tight: &RobotSpec, loose: &RobotSpec, pose: &PoseInput) -> Result<(), TestCaseError> {
    let (Ok(narrow_robot), Ok(wide_robot)) = (Robot::new(tight.clone()), Robot::new(loose.clone())) else {
        return Ok(());
    };
    let narrow = tension_distribution(&narrow_robot, CableModel::Catenary, pose, None);
    prop_assert!(!matches!(narrow, Err(SolveError::NotConverged { .. })), "{narrow:?}");
    if narrow.is_err() {
        return Ok(());
    }
    let wide = tension_distribution(&wide_robot, CableModel::Catenary, pose, None);
    prop_assert!(wide.is_ok(), "lost by loosening: {wide:?} (tight {narrow:?})");
    Ok(())
}

/// Uniform in the logarithm over `[lo, hi)`.
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.log10()..hi.log10()).prop_map(|e| 10f64.powf(e))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Robots over orders of magnitude (frame, density, mass, bounds, sag limits from
    /// 1e-3 to 10 loosened up to 1e3), poses in and around the frame with loads, EA
    /// from T_max up or inextensible: loosening any one bound keeps the pose.
    #[test]
    fn loosening_a_bound_never_loses_an_elastic_catenary_pose(
        width in log_uniform(1.0, 1e3), depth in log_uniform(1.0, 1e3), height in log_uniform(1.0, 300.0),
        skew in -0.4..0.4f64, density in log_uniform(1e-3, 10.0), mass in log_uniform(1e-2, 1e4),
        tension_min in log_uniform(1e-3, 1e3), ratio in log_uniform(1.01, 1e6), sag in log_uniform(1e-3, 10.0),
        fx in -0.3..1.3f64, fy in -0.3..1.3f64, fz in -1.0..1.1f64,
        acceleration in prop::array::uniform3(-20.0..20.0f64), fex in -500.0..500.0f64, fez in -500.0..500.0f64,
        factor in log_uniform(1.0000001, 1e3),
        stiffness in prop_oneof![Just(None), log_uniform(1.0, 1e8).prop_map(Some)],
    ) {
        let tension_max = tension_min * ratio;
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
            tension_max,
            sag_ratio_max: sag,
            // EA from T_max (loosened) up: from stretchy to nearly inextensible.
            cable_stiffness: stiffness.map(|s| s * tension_max * factor),
            ..RobotSpec::default()
        };
        let pose = PoseInput {
            position: [fx * width, fy * depth, fz * height],
            acceleration,
            external_force: [fex, 0.0, fez],
            ..PoseInput::default()
        };
        for which in 0..3 {
            let mut loose = tight.clone();
            match which {
                0 => loose.sag_ratio_max = (sag * factor).min(1e3),
                1 => loose.tension_max *= factor,
                _ => loose.tension_min /= factor,
            }
            check_monotone(&tight, &loose, &pose)?;
        }
    }
}

/// Each reproducer of the edges, one by one.
mod regressions {
    use super::*;

    fn forward(
        model: CableModel,
        ea: Option<f64>,
        lengths: [f64; 4],
        fz: f64,
    ) -> Result<ForwardSolution, ForwardError> {
        let input = ForwardInput {
            lengths,
            external_force: [0.0, 0.0, fz],
            guess: None,
        };
        forward_statics(&robot(ea), model, &input)
    }

    fn field(result: Result<ForwardSolution, ForwardError>) -> String {
        match result {
            Err(ForwardError::Input(e)) => e.field().to_string(),
            other => panic!("expected an input error, got {other:?}"),
        }
    }

    #[test]
    fn a_subnormal_length_is_refused_naming_it() {
        let lengths = [148.0, 114.0, 1e-320, 150.0];
        assert_eq!(
            field(forward(CableModel::Straight, None, lengths, 0.0)),
            "forward.lengths[2]"
        );
        // The shortest accepted length (1e-9 of the size) is solved or refused, never a panic.
        let shortest = [148.0, 114.0, 1e-7, 150.0];
        for model in [CableModel::Straight, CableModel::Catenary] {
            for ea in [None, Some(1e6)] {
                let _ = forward(model, ea, shortest, 0.0);
            }
        }
    }

    #[test]
    fn a_load_beyond_1e15_n_is_refused_naming_it() {
        let lengths = [37.169, 75.4789, 101.6113, 76.8421];
        for fz in [-1e308, 1e300, 1.0000001e15] {
            assert_eq!(
                field(forward(CableModel::Straight, None, lengths, fz)),
                "forward.external_force.z"
            );
        }
        let solution = forward(CableModel::Straight, None, lengths, -1e14).unwrap();
        assert!(solution.residual <= 1e-9 && solution.position[2] < 23.0, "{solution:?}");
    }

    #[test]
    fn an_answer_that_is_no_equilibrium_is_not_returned() {
        // Below 1e-9 of the size the length is refused; just above it the cable's
        // stiffness EA / L0 is beyond what Newton can resolve: not converged, or an
        // equilibrium that passes the check.
        for ea in [1e6, 1e15] {
            let lengths = [100.0, 1e-9, 90.0, 134.5];
            assert_eq!(
                field(forward(CableModel::Straight, Some(ea), lengths, 0.0)),
                "forward.lengths[1]"
            );
            let robot = robot(Some(ea));
            for model in [CableModel::Straight, CableModel::Catenary] {
                let input = ForwardInput {
                    lengths: [100.0, 1e-7, 90.0, 134.5],
                    external_force: [0.0; 3],
                    guess: None,
                };
                check_forward(&robot, model, &input).unwrap();
            }
        }
    }

    #[test]
    fn lengths_are_numbered_from_zero() {
        let result = forward(CableModel::Catenary, None, [50.0, 60.0, 70.0, -1.0], 0.0);
        assert_eq!(field(result), "forward.lengths[3]");
    }

    #[test]
    fn a_tiny_or_huge_stiffness_is_refused_naming_it() {
        for ea in [5e-324, 1e-9, 9_999.0, 1.0000001e15, 1e300] {
            let error = Robot::new(RobotSpec {
                cable_stiffness: Some(ea),
                ..RobotSpec::default()
            })
            .unwrap_err();
            assert_eq!(error.field(), "robot.cable_stiffness", "{error}");
            assert!(matches!(error, InputError::Invalid { .. }), "{error}");
        }
    }

    /// A deep sag limit (r_max = 751) on a short, heavy elastic cable: the parabolic
    /// guess of the sag bound's H is where the cable's shape overflows; the pose,
    /// feasible with r_max = 9.6, was lost.
    #[test]
    fn a_deeper_sag_limit_keeps_an_elastic_catenary_pose() {
        let (width, depth) = (1.694292058629878, 9.60244585361365);
        let tight = RobotSpec {
            pulleys: [
                [0.0, 0.0, 1.0],
                [width, 0.0, 1.0],
                [width, depth, 1.0],
                [0.0, depth, 1.0],
            ],
            cable_density: 1.0,
            end_effector_mass: 70.0427892051157,
            tension_min: 331.4248697212989,
            tension_max: 256600.41573408904,
            sag_ratio_max: 9.60835508198092,
            cable_stiffness: Some(20065257.39130218),
            ..RobotSpec::default()
        };
        let pose = PoseInput {
            position: [0.0, 6.175063565649633, 0.0],
            acceleration: [6.144541587984832, 0.0, 0.0],
            ..PoseInput::default()
        };
        for stiffness in [tight.cable_stiffness, None] {
            let tight = RobotSpec {
                cable_stiffness: stiffness,
                ..tight.clone()
            };
            let loose = RobotSpec {
                sag_ratio_max: tight.sag_ratio_max * 78.19651162255127,
                ..tight.clone()
            };
            check_monotone(&tight, &loose, &pose).unwrap();
            let robot = Robot::new(loose).unwrap();
            let d = tension_distribution(&robot, CableModel::Catenary, &pose, None).unwrap();
            assert!(d.residual <= 1e-9, "{d:?}");
        }
    }

    #[test]
    fn a_subnormal_mass_is_refused_naming_it() {
        let error = Robot::new(RobotSpec {
            end_effector_mass: 5e-324,
            ..RobotSpec::default()
        })
        .unwrap_err();
        assert_eq!(error.field(), "robot.end_effector_mass", "{error}");
    }

    #[test]
    fn grey_relational_degrees_stay_finite_for_subnormal_differences() {
        let options = |zeta, normalisation| GraOptions {
            zeta,
            normalisation,
            ..GraOptions::default()
        };
        let reference = [-2.270145196909146, 5e-324];
        let comparison = vec![vec![1.734222857943589, 0.0]];
        let r = gra::sequences(&reference, &comparison, &options(0.5, Normalisation::Mean)).unwrap();
        assert!(r.degrees[0] > 0.0 && r.degrees[0] <= 1.0, "{r:?}");
        let r = gra::sequences(
            &[1.0, 2.0, 4.0],
            &[vec![1.0, 3.0, 2.0]],
            &options(5e-324, Normalisation::MinMax),
        )
        .unwrap();
        assert!(r.degrees[0] > 0.0 && r.degrees[0] <= 1.0, "{r:?}");
        // A normal zeta keeps the textbook formula: Delta = (0, 0.5, 0.5), xi = (1, 1/3, 1/3).
        let r = gra::sequences(
            &[0.0, 1.0, 2.0],
            &[vec![0.0, 2.0, 1.0]],
            &options(0.5, Normalisation::MinMax),
        )
        .unwrap();
        assert!((r.degrees[0] - 5.0 / 9.0).abs() <= 1e-15, "{r:?}");
    }
}
