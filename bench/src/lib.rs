//! The benchmarks of cablestab (`cargo bench -p cablestab-bench`, targets and figures in
//! BENCHMARKS.md), and the poses and warm starts they share.

use std::hint::black_box;

use cablestab::trajectory::Spiral;
use cablestab::{solve_tensions, tension_distribution, CableModel, PoseInput, Robot, SolveOptions};
use criterion::Criterion;

/// `count` poses of the paper's spiral (docs/SPEC.md section 5), `dt` seconds apart
/// from t = 0.
pub fn spiral_poses(count: usize, dt: f64) -> Vec<PoseInput> {
    let spiral = Spiral::default();
    (0..count).map(|k| spiral.pose(k as f64 * dt)).collect()
}

/// The horizontal cable forces of each pose's catenary tension distribution, each solved
/// from a cold start: the warm starts of the samples that follow (docs/SPEC.md
/// section 10.5).
///
/// # Panics
/// When a pose has no distribution (the benchmarks' poses all have one).
pub fn catenary_forces(robot: &Robot, poses: &[PoseInput]) -> Vec<[f64; 4]> {
    poses
        .iter()
        .map(|p| {
            tension_distribution(robot, CableModel::Catenary, p, None)
                .expect("a feasible pose")
                .horizontal_forces()
        })
        .collect()
}

/// The benchmark `name`: the catenary distribution of each pose of `poses` after the
/// first, solved with `options` from the forces `warm[k - 1]` of the sample before
/// (from [`catenary_forces`]), the poses taken in turn.
pub fn bench_warm_catenary(
    c: &mut Criterion,
    name: &str,
    robot: &Robot,
    poses: &[PoseInput],
    warm: &[[f64; 4]],
    options: SolveOptions,
) {
    let mut k = 0;
    c.bench_function(name, |b| {
        b.iter(|| {
            k = (k % (poses.len() - 1)) + 1;
            solve_tensions(
                robot,
                CableModel::Catenary,
                black_box(&poses[k]),
                Some(&warm[k - 1]),
                options,
            )
        })
    });
}
