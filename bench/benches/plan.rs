//! Speed of the plan (docs/SPEC.md section 15): 1000 grid points along the paper's
//! spiral on the paper's robot with catenary cables, on one core (the plan is
//! sequential). Target in BENCHMARKS.md: at most 100 ms.

use std::hint::black_box;

use cablestab::plan::{plan, Path, PlanLimits, PlanOptions};
use cablestab::trajectory::Spiral;
use cablestab::{CableModel, PoseEvaluator, Robot};
use criterion::{criterion_group, criterion_main, Criterion};

fn spiral_plan(c: &mut Criterion) {
    let context = PoseEvaluator::new(Robot::default(), CableModel::Catenary).unwrap();
    let path = Path::spiral(Spiral::default(), 10.0).unwrap();
    let limits = PlanLimits {
        v_max: 9.0,
        omega_min: 0.01,
        ..PlanLimits::new(&context, 5.0)
    };
    let options = PlanOptions {
        points: 1000,
        ..PlanOptions::default()
    };
    let once = plan(&context, &path, &limits, &options).unwrap();
    println!(
        "plan: {} s, {} evaluations, {} rounds of shrinking",
        once.duration, once.evaluations, once.repairs
    );
    let mut group = c.benchmark_group("plan");
    group.sample_size(10);
    group.bench_function("spiral, 1000 points, catenary", |b| {
        b.iter(|| plan(&context, black_box(&path), &limits, &options).unwrap())
    });
    group.finish();
}

criterion_group!(benches, spiral_plan);
criterion_main!(benches);
