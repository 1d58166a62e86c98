//! Speed of the core, measured with criterion (targets in BENCHMARKS.md).
//!
//! "catenary floor" is the unit: the four catenaries of one pose evaluated once
//! (slope at P, both end tensions, length; `cable::catenary_ends`) over the same
//! spiral samples, the transcendental work of one Newton step. Absolute times on a
//! shared machine vary from run to run; ratios to the floor from one run hold.

use std::hint::black_box;

use cablestab::cable::catenary_ends;
use cablestab::pose::cable_spans;
use cablestab::study::{paper_study, StudyParameters};
use cablestab::trajectory::TrajectoryWarmStart;
use cablestab::workspace::{workspace_map, WorkspaceGrid};
use cablestab::{tension_distribution, CableModel, PoseEvaluator, Robot, SolveOptions};
use cablestab_bench::{bench_warm_catenary, catenary_forces, spiral_poses};
use criterion::{criterion_group, criterion_main, Criterion};

fn single_pose(c: &mut Criterion) {
    let robot = Robot::default();
    let poses = spiral_poses(1001, 0.01);
    let mut k = 0;
    c.bench_function("straight pose", |b| {
        b.iter(|| {
            k = (k + 1) % poses.len();
            tension_distribution(&robot, CableModel::Straight, black_box(&poses[k]), None)
        })
    });
    c.bench_function("catenary pose, cold", |b| {
        b.iter(|| {
            k = (k + 1) % poses.len();
            tension_distribution(&robot, CableModel::Catenary, black_box(&poses[k]), None)
        })
    });
    // Warm: each pose starts from the solution of the previous sample (10 ms earlier).
    let solutions: Vec<[f64; 4]> = catenary_forces(&robot, &poses);
    bench_warm_catenary(
        c,
        "catenary pose, warm along the spiral, with lambda interval",
        &robot,
        &poses,
        &solutions,
        SolveOptions::default(),
    );
    let fast = SolveOptions { lambda_interval: false };
    bench_warm_catenary(
        c,
        "catenary pose, warm along the spiral",
        &robot,
        &poses,
        &solutions,
        fast,
    );
}

/// The floor: the four catenaries of each spiral pose at its solved H, in a tight loop.
fn floor(c: &mut Criterion) {
    let robot = Robot::default();
    let weight = robot.cable_weight_per_length();
    let samples: Vec<_> = spiral_poses(1001, 0.01)
        .iter()
        .map(|p| {
            let spans = cable_spans(&robot, p.position).unwrap();
            let h = tension_distribution(&robot, CableModel::Catenary, p, None)
                .unwrap()
                .horizontal_forces();
            (spans, h)
        })
        .collect();
    let mut k = 0;
    c.bench_function("catenary floor (four catenaries of a pose)", |b| {
        b.iter(|| {
            k = (k + 1) % samples.len();
            let (spans, h) = black_box(&samples[k]);
            let mut total = 0.0;
            for i in 0..4 {
                let ends = catenary_ends(&spans[i], weight, h[i]);
                total += ends.slope_effector + ends.tension_effector + ends.tension_pulley + ends.length;
            }
            total
        })
    });
}

fn stability_sample(c: &mut Criterion) {
    let poses = spiral_poses(1001, 0.01);
    let context = PoseEvaluator::new(Robot::default(), CableModel::Catenary).unwrap();
    let mut warm = TrajectoryWarmStart::default();
    let mut k = 0;
    c.bench_function("catenary trajectory sample with stability (P, Q, M)", |b| {
        b.iter(|| {
            k += 1;
            if k == poses.len() {
                k = 0;
                warm = TrajectoryWarmStart::default();
            }
            context.evaluate_along(black_box(&poses[k]), &mut warm)
        })
    });
}

fn study(c: &mut Criterion) {
    let robot = Robot::default();
    let parameters = StudyParameters::default();
    let mut group = c.benchmark_group("paper study");
    group.sample_size(20);
    group.bench_function("4 cases x 1001 samples + GRA", |b| {
        b.iter(|| paper_study(&robot, black_box(&parameters)))
    });
    group.finish();
}

/// The browser's default map: 201 x 181 cells at z = 10 m, catenary, all cores.
fn map(c: &mut Criterion) {
    let robot = Robot::default();
    let context = PoseEvaluator::new(robot.clone(), CableModel::Catenary).unwrap();
    let grid = WorkspaceGrid::over_frame(&robot, 10.0, 201, 181);
    let mut group = c.benchmark_group("workspace map");
    group.sample_size(10);
    group.bench_function("201 x 181, catenary, all cores", |b| {
        b.iter(|| workspace_map(&context, black_box(&grid)))
    });
    group.finish();
}

criterion_group!(benches, floor, single_pose, stability_sample, study, map);
criterion_main!(benches);
