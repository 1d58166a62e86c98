//! The plant (docs/SPEC.md section 13): rest at the inverse solution, energy, the
//! integrator against a tighter reference, slack events, bad input, a change of scale.

use cablestab::forward::{forward_statics, ForwardInput};
use cablestab::plant::{Plant, PlantError, PlantInput, PlantSpec, PlantState};
use cablestab::real_cables::real_cables;
use cablestab::{
    solve_tensions, CableModel, PoseEvaluator, PoseInput, Robot, RobotSpec, SolveOptions, TensionDistribution,
};

const EA: f64 = 1e6;
const TRAJECTORY: SolveOptions = SolveOptions { lambda_interval: false };

fn robot_with(spec: RobotSpec) -> Robot {
    Robot::new(RobotSpec {
        cable_stiffness: Some(EA),
        ..spec
    })
    .unwrap()
}

fn plant(robot: &Robot, model: CableModel, damping: f64, zeta: f64) -> Plant {
    Plant::new(PlantSpec {
        robot: robot.clone(),
        model,
        damping,
        axial_damping_ratio: zeta,
    })
    .unwrap()
}

/// The inverse solution at rest at `position`: its distribution and winch lengths
/// (docs/SPEC.md 12.2).
fn inverse(robot: &Robot, model: CableModel, position: [f64; 3]) -> (TensionDistribution, PlantInput) {
    let context = PoseEvaluator::new(robot.clone(), model).unwrap();
    let report = context.evaluate(&PoseInput::at_rest(position), None).unwrap();
    let lengths = report.real_cables.expect("a feasible pose");
    let input = PlantInput {
        unstrained_lengths: lengths.unstrained_lengths,
        external_force: [0.0; 3],
    };
    (report.distribution.unwrap(), input)
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()
}

/// `seconds` of motion in steps of `dt`, returning the states after each step.
fn run(
    plant: &mut Plant,
    state: PlantState,
    input: &PlantInput,
    dt: f64,
    seconds: f64,
    tolerance: f64,
) -> Vec<PlantState> {
    let steps = (seconds / dt).round() as usize;
    let mut states = vec![state];
    for _ in 0..steps {
        let last = *states.last().unwrap();
        states.push(plant.step(&last, input, dt, tolerance).unwrap().state);
    }
    states
}

fn displaced(position: [f64; 3]) -> PlantState {
    PlantState {
        position: [position[0] + 0.3, position[1] - 0.2, position[2] + 0.1],
        velocity: [0.0, 0.2, -0.1],
    }
}

#[test]
fn with_damping_the_plant_settles_at_the_inverse_solution() {
    let robot = robot_with(RobotSpec::default());
    for model in CableModel::ALL {
        let pose = [40.0, 50.0, 10.0];
        let (distribution, input) = inverse(&robot, model, pose);
        let mut plant = plant(&robot, model, 100.0, 0.05);
        let end = *run(&mut plant, displaced(pose), &input, 1.0, 30.0, 1e-9)
            .last()
            .unwrap();
        let error = distance(end.position, pose);
        assert!(error < 1e-6, "{model:?}: {error:e} m from the pose");
        let evaluation = plant.evaluate(&end, &input).unwrap();
        for i in 0..4 {
            let (plant_tension, inverse_tension) = (
                evaluation.cables[i].tension_end_effector,
                distribution.cables[i].tension_effector,
            );
            let relative = (plant_tension - inverse_tension).abs() / inverse_tension;
            assert!(
                relative < 1e-6,
                "{model:?} cable {}: {plant_tension} N vs {inverse_tension} N",
                i + 1
            );
            assert!(!evaluation.cables[i].slack);
        }
    }
}

#[test]
fn the_rest_state_is_forward_statics_and_stays_at_rest() {
    let robot = robot_with(RobotSpec::default());
    for model in CableModel::ALL {
        let pose = [60.0, 30.0, 5.0];
        let (_, input) = inverse(&robot, model, pose);
        let mut plant = plant(&robot, model, 0.0, 0.0);
        let rest = plant.rest_state(&input, None).unwrap();
        assert!(distance(rest.position, pose) < 1e-9, "{model:?}: {:?}", rest.position);
        let acceleration = plant.derivatives(&rest, &input).unwrap().acceleration;
        assert!(distance(acceleration, [0.0; 3]) < 1e-9, "{model:?}: {acceleration:?}");
        let later = plant.step(&rest, &input, 1.0, 1e-9).unwrap().state;
        assert!(
            distance(later.position, pose) < 1e-9,
            "{model:?}: drifted to {:?}",
            later.position
        );
    }
}

#[test]
fn without_damping_energy_is_conserved_for_ten_seconds() {
    let robot = robot_with(RobotSpec::default());
    for model in CableModel::ALL {
        let pose = [40.0, 50.0, 10.0];
        let (_, input) = inverse(&robot, model, pose);
        let mut plant = plant(&robot, model, 0.0, 0.0);
        let rest = plant.rest_state(&input, None).unwrap();
        let floor = plant.energy(&rest, &input).unwrap();
        let start = displaced(pose);
        let initial = plant.energy(&start, &input).unwrap();
        let mut worst: f64 = 0.0;
        for state in run(&mut plant, start, &input, 0.1, 10.0, 1e-10) {
            worst = worst.max((plant.energy(&state, &input).unwrap() - initial).abs());
        }
        // Relative to the total energy and to the energy of the motion
        // above the rest state, which does not depend on where z = 0 is.
        assert!(worst < 1e-6 * initial.abs(), "{model:?}: {worst:e} J of {initial} J");
        assert!(
            worst < 1e-6 * (initial - floor),
            "{model:?}: {worst:e} J of {} J",
            initial - floor
        );
    }
}

#[test]
fn energy_falls_with_damping() {
    let robot = robot_with(RobotSpec::default());
    let pose = [40.0, 50.0, 10.0];
    for (model, damping, zeta) in [
        (CableModel::Catenary, 50.0, 0.0),
        (CableModel::Catenary, 0.0, 0.05),
        (CableModel::Straight, 0.0, 0.05),
    ] {
        let (_, input) = inverse(&robot, model, pose);
        let mut plant = plant(&robot, model, damping, zeta);
        let states = run(&mut plant, displaced(pose), &input, 0.1, 2.0, 1e-9);
        let energies: Vec<f64> = states.iter().map(|s| plant.energy(s, &input).unwrap()).collect();
        assert!(
            energies.windows(2).all(|w| w[1] < w[0]),
            "{model:?} c {damping} zeta {zeta}: {energies:?}"
        );
    }
}

/// Co-Simulation at 1 ms steps and tolerance 1e-6 m against a reference whose substeps
/// the error control chooses (0.1 s steps, tolerance 1e-12 m): from a swing in which
/// straight cables go slack and taut again (34 events in 2 s).
#[test]
fn the_integrator_agrees_with_a_reference_a_million_times_tighter() {
    let robot = robot_with(RobotSpec::default());
    for model in CableModel::ALL {
        let pose = [30.0, 60.0, 12.0];
        let (_, input) = inverse(&robot, model, pose);
        let mut coarse = plant(&robot, model, 5.0, 0.01);
        let mut reference = coarse.clone();
        let start = displaced(pose);
        let a = run(&mut coarse, start, &input, 1e-3, 2.0, 1e-6);
        let b = run(&mut reference, start, &input, 0.1, 2.0, 1e-12);
        let worst = b
            .iter()
            .enumerate()
            .map(|(k, y)| distance(a[100 * k].position, y.position))
            .fold(0.0, f64::max);
        assert!(worst < 1e-6, "{model:?}: {worst:e} m");
    }
}

#[test]
fn a_cloned_plant_steps_identically() {
    let robot = robot_with(RobotSpec::default());
    let (_, input) = inverse(&robot, CableModel::Catenary, [40.0, 50.0, 10.0]);
    let mut plant = plant(&robot, CableModel::Catenary, 1.0, 0.02);
    let state = plant
        .step(&displaced([40.0, 50.0, 10.0]), &input, 0.05, 1e-8)
        .unwrap()
        .state;
    let mut snapshot = plant.clone();
    assert_eq!(
        plant.step(&state, &input, 0.05, 1e-8).unwrap(),
        snapshot.step(&state, &input, 0.05, 1e-8).unwrap()
    );
}

/// Lengthens cable 1 at `rate` (m/s) for `seconds` from rest at the inverse solution
/// of `pose`, the winch paying out continuously inside each step, then holds: the event
/// is located inside a step, and the plant settles where forward statics puts the
/// final lengths, with cable 1 slack and the three others taut.
fn lengthening_cable_1_makes_it_slack(robot: &Robot, model: CableModel, pose: [f64; 3], rate: f64, seconds: f64) {
    let (_, mut input) = inverse(robot, model, pose);
    let mut plant = plant(robot, model, 100.0, 0.05);
    let (dt, tolerance) = (0.01, 1e-9);
    let mut state = plant.rest_state(&input, None).unwrap();
    let mut located = None;
    for k in 0..(40.0 / dt) as usize {
        let rates = if (k as f64) * dt < seconds {
            [rate, 0.0, 0.0, 0.0]
        } else {
            [0.0; 4]
        };
        let step = plant.step_with_rates(&state, &input, rates, dt, tolerance).unwrap();
        if step.events > 0 {
            assert!(located.is_none(), "{model:?}: a second event at step {k}");
            located = Some((state, input, rates, step.last_event.unwrap()));
        }
        input.unstrained_lengths[0] += rates[0] * dt;
        state = step.state;
    }
    let (before, held, rates, at) = located.unwrap_or_else(|| panic!("{model:?}: no event"));
    // At the located time the indicator of cable 1 is zero.
    let mut replay = plant.clone();
    let event_state = replay
        .step_with_rates(&before, &held, rates, at, tolerance)
        .unwrap()
        .state;
    let mut event_input = held;
    event_input.unstrained_lengths[0] += rates[0] * at;
    let indicator = replay.derivatives(&event_state, &event_input).unwrap().event_indicators[0];
    let scale = match model {
        CableModel::Straight => 1e-8,                                   // m
        CableModel::Catenary => 1e-8 * EA / held.unstrained_lengths[0], // N
    };
    assert!(
        indicator.abs() < scale,
        "{model:?}: indicator {indicator:e} at the located event"
    );
    let evaluation = plant.evaluate(&state, &input).unwrap();
    let slack: Vec<bool> = evaluation.cables.iter().map(|c| c.slack).collect();
    assert_eq!(slack, [true, false, false, false], "{model:?}");
    let statics = forward_statics(
        robot,
        model,
        &ForwardInput {
            lengths: input.unstrained_lengths,
            external_force: [0.0; 3],
            guess: Some(state.position),
        },
    )
    .unwrap();
    let error = distance(state.position, statics.position);
    assert!(error < 1e-6, "{model:?}: {error:e} m from the three-cable equilibrium");
    for i in 0..4 {
        let t = statics.cables[i].tension_effector;
        let plant_tension = evaluation.cables[i].tension_end_effector;
        assert!(
            (plant_tension - t).abs() <= 1e-5 * t,
            "{model:?} cable {}: {plant_tension} vs {t}",
            i + 1
        );
    }
}

#[test]
fn a_straight_cable_lengthened_goes_slack_and_the_motion_goes_on_on_three() {
    // Over the triangle of pulleys 2, 3, 4, whose cables alone can hold the weight.
    let robot = robot_with(RobotSpec::default());
    lengthening_cable_1_makes_it_slack(&robot, CableModel::Straight, [60.0, 60.0, 10.0], 0.05, 2.0);
    assert_eq!(robot.spec().tension_min, 10.0);
}

#[test]
fn a_catenary_lengthened_below_t_min_counts_as_slack() {
    // A catenary always pulls: its own weight keeps T_P near 100 N here, above the
    // paper's T_min = 10 N, so the bound is raised to where the cable counts as slack.
    let robot = robot_with(RobotSpec {
        tension_min: 150.0,
        ..RobotSpec::default()
    });
    lengthening_cable_1_makes_it_slack(&robot, CableModel::Catenary, [60.0, 60.0, 10.0], 1.0, 6.0);
}

#[test]
fn a_missing_cable_stiffness_is_named() {
    let error = Plant::new(PlantSpec {
        robot: Robot::default(),
        model: CableModel::Catenary,
        damping: 1.0,
        axial_damping_ratio: 0.0,
    })
    .unwrap_err();
    assert_eq!(error.field(), "robot.cable_stiffness");
    assert!(error.to_string().contains("axial stiffness EA"), "{error}");
}

#[test]
fn bad_parameters_inputs_and_states_are_named() {
    let robot = robot_with(RobotSpec::default());
    for (damping, zeta, field) in [
        (-1.0, 0.0, "plant.damping"),
        (f64::NAN, 0.0, "plant.damping"),
        (0.0, f64::INFINITY, "plant.axial_damping_ratio"),
        (0.0, -0.1, "plant.axial_damping_ratio"),
    ] {
        let spec = PlantSpec {
            robot: robot.clone(),
            model: CableModel::Catenary,
            damping,
            axial_damping_ratio: zeta,
        };
        assert_eq!(Plant::new(spec).unwrap_err().field(), field);
    }
    let (_, input) = inverse(&robot, CableModel::Catenary, [40.0, 50.0, 10.0]);
    let state = PlantState {
        position: [40.0, 50.0, 10.0],
        velocity: [0.0; 3],
    };
    let mut plant = plant(&robot, CableModel::Catenary, 1.0, 0.0);
    let field = |result: Result<_, PlantError>| match result {
        Err(PlantError::Input(e)) => e.field().to_string(),
        other => panic!("expected an input error, got {other:?}"),
    };
    let mut bad_state = state;
    bad_state.position[0] = f64::NAN;
    assert_eq!(
        field(plant.evaluate(&bad_state, &input).map(|_| ())),
        "plant.position.x"
    );
    bad_state = state;
    bad_state.velocity[1] = f64::INFINITY;
    assert_eq!(
        field(plant.step(&bad_state, &input, 0.01, 1e-6).map(|_| ())),
        "plant.velocity.y"
    );
    let mut bad_input = input;
    bad_input.unstrained_lengths[2] = f64::NAN;
    assert_eq!(
        field(plant.derivatives(&state, &bad_input).map(|_| ())),
        "plant.unstrained_lengths[2]"
    );
    bad_input.unstrained_lengths[2] = 0.0;
    assert_eq!(
        field(plant.energy(&state, &bad_input).map(|_| ())),
        "plant.unstrained_lengths[2]"
    );
    bad_input = input;
    bad_input.external_force[2] = f64::NEG_INFINITY;
    assert_eq!(
        field(plant.rest_state(&bad_input, None).map(|_| ())),
        "plant.external_force.z"
    );
    assert_eq!(
        field(plant.step(&state, &input, 0.0, 1e-6).map(|_| ())),
        "plant.step_size"
    );
    assert_eq!(
        field(plant.step(&state, &input, 0.01, f64::NAN).map(|_| ())),
        "plant.tolerance"
    );
    let under_pulley = PlantState {
        position: [100.0, 90.0, 10.0],
        velocity: [0.0; 3],
    };
    let long = PlantInput {
        unstrained_lengths: input.unstrained_lengths.map(|l| 3.0 * l),
        ..input
    };
    assert_eq!(
        field(plant.evaluate(&under_pulley, &long).map(|_| ())),
        "plant.position"
    );
}

#[test]
fn a_cable_too_short_to_reach_is_a_clear_error() {
    let robot = robot_with(RobotSpec::default());
    for model in CableModel::ALL {
        let pose = [40.0, 50.0, 10.0];
        let (_, mut input) = inverse(&robot, model, pose);
        input.unstrained_lengths[1] /= 3.0;
        let mut plant = plant(&robot, model, 1.0, 0.0);
        let state = PlantState {
            position: pose,
            velocity: [0.0; 3],
        };
        match plant.evaluate(&state, &input) {
            Err(PlantError::Cable { cable: 2, message }) => {
                assert!(message.contains("too short to reach"), "{model:?}: {message}")
            }
            other => panic!("{model:?}: {other:?}"),
        }
        let error = plant.step(&state, &input, 0.01, 1e-6).unwrap_err();
        assert!(error.to_string().starts_with("cable 2: "), "{model:?}: {error}");
    }
}

/// Lengths x s, time x sqrt(s), masses and forces unchanged (so cable weight per
/// metre / s and damping / sqrt(s)): the motion is the same, scaled.
#[test]
fn a_robot_a_thousand_times_larger_moves_the_same_scaled() {
    let s: f64 = 1000.0;
    let base = RobotSpec::default();
    let small = robot_with(base.clone());
    let large = robot_with(RobotSpec {
        pulleys: base.pulleys.map(|b| b.map(|x| x * s)),
        cable_density: base.cable_density / s,
        ..base
    });
    for model in CableModel::ALL {
        let pose = [40.0, 50.0, 10.0];
        let (_, input) = inverse(&small, model, pose);
        let scaled_input = PlantInput {
            unstrained_lengths: input.unstrained_lengths.map(|l| l * s),
            ..input
        };
        let start = displaced(pose);
        let scaled_start = PlantState {
            position: start.position.map(|x| x * s),
            velocity: start.velocity.map(|v| v * s.sqrt()),
        };
        let mut a = plant(&small, model, 20.0, 0.02);
        let mut b = plant(&large, model, 20.0 / s.sqrt(), 0.02);
        let (ea, eb) = (
            a.evaluate(&start, &input).unwrap(),
            b.evaluate(&scaled_start, &scaled_input).unwrap(),
        );
        for k in 0..3 {
            assert!(
                (ea.acceleration[k] - eb.acceleration[k]).abs() < 1e-9,
                "{model:?} a: {ea:?} {eb:?}"
            );
        }
        for i in 0..4 {
            let (x, y) = (ea.cables[i].tension_end_effector, eb.cables[i].tension_end_effector);
            assert!((x - y).abs() <= 1e-9 * x, "{model:?} T_{}: {x} {y}", i + 1);
            assert!((ea.cables[i].sag * s - eb.cables[i].sag).abs() < 1e-9 * eb.cables[i].sag.max(1.0));
        }
        let (fa, fb) = (ea.lowest_frequency.unwrap(), eb.lowest_frequency.unwrap());
        assert!((fa - fb * s.sqrt()).abs() < 1e-9 * fa, "{model:?} f_min {fa} {fb}");
        let (energy_a, energy_b) = (
            a.energy(&start, &input).unwrap(),
            b.energy(&scaled_start, &scaled_input).unwrap(),
        );
        assert!(
            (energy_a * s - energy_b).abs() < 1e-9 * energy_b.abs(),
            "{model:?} {energy_a} {energy_b}"
        );
        let sa = a.step(&start, &input, 0.5, 1e-8).unwrap();
        let sb = b.step(&scaled_start, &scaled_input, 0.5 * s.sqrt(), 1e-8 * s).unwrap();
        assert_eq!(sa.substeps, sb.substeps, "{model:?}");
        for k in 0..3 {
            let (x, y) = (sa.state.position[k] * s, sb.state.position[k]);
            assert!((x - y).abs() < 1e-9 * y.abs(), "{model:?} position {x} {y}");
        }
    }
}

#[test]
fn the_axial_bound_is_above_the_highest_natural_frequency() {
    let robot = robot_with(RobotSpec::default());
    for model in CableModel::ALL {
        for pose in [[40.0, 50.0, 10.0], [15.0, 20.0, 3.0], [80.0, 70.0, 18.0]] {
            let (_, input) = inverse(&robot, model, pose);
            let plant = plant(&robot, model, 0.0, 0.0);
            let statics = forward_statics(
                &robot,
                model,
                &ForwardInput {
                    lengths: input.unstrained_lengths,
                    external_force: [0.0; 3],
                    guess: None,
                },
            )
            .unwrap();
            let highest = statics.stiffness.unwrap().frequencies.unwrap()[2];
            let bound = plant.axial_frequency_bound(&input) / (2.0 * std::f64::consts::PI);
            assert!(
                highest < bound && bound < 3.0 * highest,
                "{model:?} at {pose:?}: {highest} Hz, bound {bound} Hz"
            );
        }
    }
}

/// Thrown away from pulley 1 at 2 km/s, the end-effector stretches cable 1 past the
/// strain the plant accepts within the step: the substeps shrink to nothing and the
/// step says so, naming the cable.
#[test]
fn a_step_whose_substeps_underflow_says_why() {
    let robot = robot_with(RobotSpec::default());
    let pose = [40.0, 50.0, 10.0];
    let (_, input) = inverse(&robot, CableModel::Straight, pose);
    let mut plant = plant(&robot, CableModel::Straight, 0.0, 0.0);
    let pulley = robot.pulley(0);
    let away: Vec<f64> = (0..3).map(|k| pose[k] - pulley[k]).collect();
    let norm = away.iter().map(|x| x * x).sum::<f64>().sqrt();
    let state = PlantState {
        position: pose,
        velocity: [0, 1, 2].map(|k| 2000.0 * away[k] / norm),
    };
    match plant.step(&state, &input, 0.1, 1e-6) {
        Err(PlantError::NotConverged(why)) => {
            assert!(why.contains("underflowed"), "{why}");
            assert!(why.contains("cable 1: unstrained length"), "{why}");
        }
        other => panic!("{other:?}"),
    }
}

/// Without damping, the winch lengths of the spiral's poses (their accelerations
/// included) make the plant started on the spiral follow it: the plant's dynamics and
/// the calculator's `F = m_p (a + g e_z) - f_e` agree.
#[test]
fn feed_forward_along_the_spiral_follows_it() {
    let robot = robot_with(RobotSpec::default());
    let spiral = cablestab::trajectory::Spiral::default();
    for model in CableModel::ALL {
        let poses: Vec<PoseInput> = (0..=500).map(|k| spiral.pose(k as f64 * 1e-3)).collect();
        let mut warm: Option<[f64; 4]> = None;
        let inputs: Vec<PlantInput> = poses
            .iter()
            .map(|pose| {
                let distribution = solve_tensions(&robot, model, pose, warm.as_ref(), TRAJECTORY).unwrap();
                warm = Some(distribution.horizontal_forces());
                PlantInput {
                    unstrained_lengths: real_cables(&robot, pose.position, &distribution)
                        .unwrap()
                        .unstrained_lengths,
                    external_force: [0.0; 3],
                }
            })
            .collect();
        let start = PlantState {
            position: poses[0].position,
            velocity: poses[0].velocity,
        };
        let states = plant(&robot, model, 0.0, 0.0)
            .follow(&start, &inputs, 1e-3, 1e-9)
            .unwrap();
        let worst = states
            .iter()
            .zip(&poses)
            .map(|(s, p)| distance(s.position, p.position))
            .fold(0.0, f64::max);
        // What is left is the winch lengths' linear interpolation between the samples.
        assert!(worst < 2e-6, "{model:?}: {worst:e} m off the spiral");
    }
}

/// However fast the end-effector runs at the pulleys, no cable pushes: its force along
/// its chord (dashpot included) stays >= 0.
#[test]
fn a_cable_never_pushes() {
    let robot = robot_with(RobotSpec::default());
    let pose = [40.0, 50.0, 10.0];
    for model in CableModel::ALL {
        let (_, input) = inverse(&robot, model, pose);
        let mut plant = plant(&robot, model, 0.0, 1.0);
        for i in 0..4 {
            let pulley = robot.pulley(i);
            let towards: Vec<f64> = (0..3).map(|k| pulley[k] - pose[k]).collect();
            let norm = towards.iter().map(|x| x * x).sum::<f64>().sqrt();
            let state = PlantState {
                position: pose,
                velocity: [0, 1, 2].map(|k| 50.0 * towards[k] / norm),
            };
            let evaluation = plant.evaluate(&state, &input).unwrap();
            for (j, cable) in evaluation.cables.iter().enumerate() {
                let b = robot.pulley(j);
                let chord: Vec<f64> = (0..3).map(|k| b[k] - pose[k]).collect();
                let length = chord.iter().map(|x| x * x).sum::<f64>().sqrt();
                let along: f64 = (0..3).map(|k| cable.force[k] * chord[k]).sum::<f64>() / length;
                // A capped dashpot cancels the pull along e to round-off.
                let round_off = 1e-12 * cable.tension_end_effector;
                assert!(
                    along >= -round_off,
                    "{model:?}, running at pulley {}: cable {} pushes with {along} N",
                    i + 1,
                    j + 1
                );
            }
            let slack = &evaluation.cables[i];
            assert!(
                slack.slack || model == CableModel::Catenary,
                "{model:?}: cable {} pulls",
                i + 1
            );
        }
    }
}
