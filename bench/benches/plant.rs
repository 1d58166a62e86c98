//! Speed targets of the plant (docs/SPEC.md section 13), measured with
//! criterion: one derivative evaluation <= 10 us warm; 10 s of the paper's spiral at
//! 1 ms Co-Simulation steps <= 0.5 s (here the core alone, the FMU's floor).

use std::hint::black_box;

use cablestab::plant::{Plant, PlantInput, PlantSpec, PlantState};
use cablestab::trajectory::Spiral;
use cablestab::{CableModel, PoseEvaluator, PoseInput, Robot, RobotSpec};
use criterion::{criterion_group, criterion_main, Criterion};

const EA: f64 = 1e6;
const STEP: f64 = 1e-3;
const TOLERANCE: f64 = 1e-6;

fn robot() -> Robot {
    Robot::new(RobotSpec {
        cable_stiffness: Some(EA),
        ..RobotSpec::default()
    })
    .unwrap()
}

fn plant(model: CableModel) -> Plant {
    Plant::new(PlantSpec {
        robot: robot(),
        model,
        damping: 5.0,
        axial_damping_ratio: 0.02,
    })
    .unwrap()
}

/// The winch lengths holding `pose` (its velocity and acceleration included).
fn lengths(context: &PoseEvaluator, pose: &PoseInput) -> PlantInput {
    let report = context.evaluate(pose, None).unwrap();
    PlantInput {
        unstrained_lengths: report.real_cables.unwrap().unstrained_lengths,
        external_force: [0.0; 3],
    }
}

/// 2 s of a swing at 1 ms steps, from 0.3 m beside the rest pose at (40, 50, 10) m.
fn swing(model: CableModel) -> (PlantInput, Vec<PlantState>) {
    let context = PoseEvaluator::new(robot(), model).unwrap();
    let input = lengths(&context, &PoseInput::at_rest([40.0, 50.0, 10.0]));
    let mut plant = plant(model);
    let mut states = vec![PlantState {
        position: [40.3, 49.8, 10.1],
        velocity: [0.0, 0.2, -0.1],
    }];
    for _ in 0..2000 {
        let last = *states.last().unwrap();
        states.push(plant.step(&last, &input, STEP, TOLERANCE).unwrap().state);
    }
    (input, states)
}

fn swinging(c: &mut Criterion) {
    for model in CableModel::ALL {
        let (input, states) = swing(model);
        let name = model.name();
        let mut plant = plant(model);
        let mut k = 0;
        c.bench_function(&format!("plant {name}: derivatives, warm along a swing"), |b| {
            b.iter(|| {
                k = (k + 1) % states.len();
                plant.derivatives(black_box(&states[k]), &input).unwrap()
            })
        });
        c.bench_function(&format!("plant {name}: every output (Omega_d, f_min), warm"), |b| {
            b.iter(|| {
                k = (k + 1) % states.len();
                plant.evaluate(black_box(&states[k]), &input).unwrap()
            })
        });
        c.bench_function(&format!("plant {name}: one 1 ms step at 1e-6 m"), |b| {
            b.iter(|| {
                k = (k + 1) % (states.len() - 1);
                plant.step(black_box(&states[k]), &input, STEP, TOLERANCE).unwrap()
            })
        });
    }
}

/// Feed-forward along the spiral: the winch lengths of its poses every 1 ms, paid out
/// linearly inside each step, from the spiral's start state.
fn spiral(c: &mut Criterion) {
    let spiral = Spiral::default();
    let mut group = c.benchmark_group("plant catenary: 10 s of the spiral");
    group.sample_size(10);
    let context = PoseEvaluator::new(robot(), CableModel::Catenary).unwrap();
    let inputs: Vec<PlantInput> = (0..=10_000)
        .map(|k| lengths(&context, &spiral.pose(k as f64 * STEP)))
        .collect();
    let start = spiral.pose(0.0);
    let start = PlantState {
        position: start.position,
        velocity: start.velocity,
    };
    group.bench_function("1 ms Co-Simulation steps at 1e-6 m", |b| {
        b.iter(|| {
            plant(CableModel::Catenary)
                .follow(&start, black_box(&inputs), STEP, TOLERANCE)
                .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, swinging, spiral);
criterion_main!(benches);
