//! Speed targets of the core issue, measured with criterion:
//! straight pose <= 0.2 us; catenary pose <= 10 us cold, <= 2 us warm along a
//! trajectory; one trajectory sample with stability (P, Q, M) <= 5 us; the paper
//! study (4 cases x 1001 samples + GRA) <= 20 ms.

use std::hint::black_box;

use cablestab::stability::TrajectoryWarmStart;
use cablestab::study::{paper_study, StudyParameters};
use cablestab::trajectory::Spiral;
use cablestab::{solve_tensions, tension_distribution, CableModel, Robot, SolveOptions, StabilityContext};
use criterion::{criterion_group, criterion_main, Criterion};

fn poses() -> Vec<cablestab::PoseInput> {
    let spiral = Spiral::default();
    (0..1001).map(|k| spiral.pose(k as f64 * 0.01)).collect()
}

fn single_pose(c: &mut Criterion) {
    let robot = Robot::default();
    let poses = poses();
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
    let solutions: Vec<[f64; 4]> = poses
        .iter()
        .map(|p| {
            tension_distribution(&robot, CableModel::Catenary, p, None)
                .unwrap()
                .horizontal_forces()
        })
        .collect();
    c.bench_function("catenary pose, warm along the spiral, with lambda interval", |b| {
        b.iter(|| {
            k = (k % (poses.len() - 1)) + 1;
            tension_distribution(
                &robot,
                CableModel::Catenary,
                black_box(&poses[k]),
                Some(&solutions[k - 1]),
            )
        })
    });
    let fast = SolveOptions { lambda_interval: false };
    c.bench_function("catenary pose, warm along the spiral", |b| {
        b.iter(|| {
            k = (k % (poses.len() - 1)) + 1;
            solve_tensions(
                &robot,
                CableModel::Catenary,
                black_box(&poses[k]),
                Some(&solutions[k - 1]),
                fast,
            )
        })
    });
}

fn stability_sample(c: &mut Criterion) {
    let poses = poses();
    let context = StabilityContext::new(Robot::default(), CableModel::Catenary).unwrap();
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

criterion_group!(benches, single_pose, stability_sample, study);
criterion_main!(benches);
