//! Speed targets of the real-cables issue (docs/SPEC.md section 12), measured with
//! criterion along the paper's spiral: a warm elastic inverse solve within 1.3x of
//! the inextensible one; forward statics <= 20 us warm, <= 200 us cold; stiffness and
//! frequencies <= 1 us on top of a solved pose.

use std::hint::black_box;

use cablestab::forward::{forward_statics, ForwardInput};
use cablestab::pose::cable_spans;
use cablestab::real_cables::real_cables;
use cablestab::stiffness::{stiffness_matrix, Stiffness};
use cablestab::winch::cable_states;
use cablestab::{tension_distribution, CableModel, Robot, RobotSpec, SolveOptions};
use cablestab_bench::{bench_warm_catenary, catenary_forces, spiral_poses};
use criterion::{criterion_group, criterion_main, Criterion};

const EA: f64 = 1e6;

fn elastic_robot() -> Robot {
    Robot::new(RobotSpec {
        cable_stiffness: Some(EA),
        ..RobotSpec::default()
    })
    .unwrap()
}

fn inverse(c: &mut Criterion) {
    let poses = spiral_poses(1001, 0.01);
    let fast = SolveOptions { lambda_interval: false };
    for (name, robot) in [("inextensible", Robot::default()), ("elastic", elastic_robot())] {
        let solutions: Vec<[f64; 4]> = catenary_forces(&robot, &poses);
        let name_warm = format!("{name} catenary pose, warm along the spiral");
        bench_warm_catenary(c, &name_warm, &robot, &poses, &solutions, fast);
        let mut k = 0;
        c.bench_function(&format!("{name} catenary pose, cold"), |b| {
            b.iter(|| {
                k = (k + 1) % poses.len();
                tension_distribution(&robot, CableModel::Catenary, black_box(&poses[k]), None)
            })
        });
        let distributions: Vec<_> = poses
            .iter()
            .map(|p| tension_distribution(&robot, CableModel::Catenary, p, None).unwrap())
            .collect();
        c.bench_function(&format!("{name} winch lengths of a solved pose"), |b| {
            b.iter(|| {
                k = (k + 1) % poses.len();
                let spans = cable_spans(&robot, poses[k].position).unwrap();
                cable_states(&robot, &spans, black_box(&distributions[k]))
            })
        });
        c.bench_function(
            &format!("{name} real-cable record (L0, stretch, f_min) of a solved pose"),
            |b| {
                b.iter(|| {
                    k = (k + 1) % poses.len();
                    real_cables(&robot, poses[k].position, black_box(&distributions[k]))
                })
            },
        );
    }
}

fn forward(c: &mut Criterion) {
    let poses = spiral_poses(1001, 0.01);
    for (name, robot) in [("inextensible", Robot::default()), ("elastic", elastic_robot())] {
        let inputs: Vec<ForwardInput> = poses
            .iter()
            .map(|p| {
                let d = tension_distribution(&robot, CableModel::Catenary, p, None).unwrap();
                ForwardInput {
                    lengths: real_cables(&robot, p.position, &d).unwrap().unstrained_lengths,
                    external_force: [0.0; 3],
                    guess: None,
                }
            })
            .collect();
        let mut k = 0;
        c.bench_function(&format!("{name} forward statics, cold"), |b| {
            b.iter(|| {
                k = (k + 1) % poses.len();
                forward_statics(&robot, CableModel::Catenary, black_box(&inputs[k]))
            })
        });
        // Warm: the guess is the pose of the previous sample (10 ms earlier).
        c.bench_function(&format!("{name} forward statics, warm along the spiral"), |b| {
            b.iter(|| {
                k = (k % (poses.len() - 1)) + 1;
                let input = ForwardInput {
                    guess: Some(poses[k - 1].position),
                    ..inputs[k]
                };
                forward_statics(&robot, CableModel::Catenary, black_box(&input))
            })
        });
    }
}

fn stiffness(c: &mut Criterion) {
    let poses = spiral_poses(1001, 0.01);
    let robot = elastic_robot();
    let solved: Vec<_> = poses
        .iter()
        .map(|p| {
            let d = tension_distribution(&robot, CableModel::Catenary, p, None).unwrap();
            let spans = cable_spans(&robot, p.position).unwrap();
            let states = cable_states(&robot, &spans, &d).unwrap();
            (spans, states)
        })
        .collect();
    let mass = robot.spec().end_effector_mass;
    let mut k = 0;
    c.bench_function("stiffness and frequencies of a solved elastic pose", |b| {
        b.iter(|| {
            k = (k + 1) % solved.len();
            let (spans, states) = &solved[k];
            let matrix = stiffness_matrix(&robot, CableModel::Catenary, black_box(spans), black_box(states)).unwrap();
            Stiffness::new(matrix, mass)
        })
    });
}

criterion_group!(benches, inverse, forward, stiffness);
criterion_main!(benches);
