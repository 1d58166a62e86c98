//! The speed limit at a pose (docs/SPEC.md section 14.2), measured with criterion on the
//! paper's robot with catenary cables: along the spiral's own path (its curvature makes
//! the load depend on the speed: the scan and the bisection solve P at each speed tried)
//! and on a straight pass through the same poses (P solved once).

use std::hint::black_box;

use cablestab::speed_limit::{Motion, SpeedLimit};
use cablestab::{CableModel, PoseEvaluator, Robot, RobotSpec};
use cablestab_bench::spiral_poses;
use criterion::{criterion_group, criterion_main, Criterion};

fn speed_limit(c: &mut Criterion) {
    let robot = Robot::new(RobotSpec {
        omega_min: 0.02,
        ..RobotSpec::default()
    })
    .unwrap();
    let context = PoseEvaluator::new(robot, CableModel::Catenary).unwrap();
    let poses = spiral_poses(101, 0.1);
    let curved: Vec<Motion> = poses.iter().map(|p| Motion::of_pose(p).unwrap()).collect();
    let straight: Vec<Motion> = curved.iter().map(|m| Motion::along(m.direction)).collect();
    for (name, motions) in [("along the spiral's path", &curved), ("straight pass", &straight)] {
        let mut k = 0;
        c.bench_function(&format!("speed limit, {name}"), |b| {
            b.iter(|| {
                k = (k + 1) % poses.len();
                SpeedLimit::at(&context, black_box(poses[k].position), &motions[k])
            })
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = speed_limit
}
criterion_main!(benches);
