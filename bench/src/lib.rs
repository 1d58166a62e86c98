//! The benchmarks of cablestab (`cargo bench -p cablestab-bench`, targets and figures in
//! BENCHMARKS.md), and the poses they share.

use cablestab::trajectory::Spiral;
use cablestab::PoseInput;

/// `count` poses of the paper's spiral (docs/SPEC.md section 5), `dt` seconds apart
/// from t = 0.
pub fn spiral_poses(count: usize, dt: f64) -> Vec<PoseInput> {
    let spiral = Spiral::default();
    (0..count).map(|k| spiral.pose(k as f64 * dt)).collect()
}
