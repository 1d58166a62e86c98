//! The benchmarks of cablestab (`cargo bench -p cablestab-bench`, targets and figures in
//! BENCHMARKS.md), and the poses and warm starts they share.

use cablestab::trajectory::Spiral;
use cablestab::{tension_distribution, CableModel, PoseInput, Robot};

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
