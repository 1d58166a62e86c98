//! Runs the catenary spiral with stability, for profilers (callgrind, perf).
use cablestab::stability::TrajectoryWarmStart;
use cablestab::trajectory::Spiral;
use cablestab::{CableModel, Robot, StabilityContext};

fn main() {
    let context = StabilityContext::new(Robot::default(), CableModel::Catenary).unwrap();
    let spiral = Spiral::default();
    let mut warm = TrajectoryWarmStart::default();
    let mut iterations = 0;
    let mut binding = 0;
    let samples: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1001);
    for k in 0..samples {
        let report = context
            .evaluate_along(&spiral.pose(k as f64 * 0.01), &mut warm)
            .unwrap();
        if let Some(d) = &report.distribution {
            iterations += d.iterations;
            binding += usize::from(d.lambda_interval.is_some());
        }
    }
    println!("total Newton iterations {iterations}; samples solved with the interval (a bound active): {binding}");
}
