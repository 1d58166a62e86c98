//! Warm-started catenary solves along the spiral without the lambda interval, for
//! profilers: the inner loop of trajectories.
use cablestab::trajectory::Spiral;
use cablestab::{solve_tensions, tension_distribution, CableModel, Robot, SolveOptions};

fn main() {
    let robot = Robot::default();
    let spiral = Spiral::default();
    let poses: Vec<_> = (0..1001).map(|k| spiral.pose(k as f64 * 0.01)).collect();
    let warm: Vec<[f64; 4]> = poses
        .iter()
        .map(|p| {
            tension_distribution(&robot, CableModel::Catenary, p, None)
                .unwrap()
                .horizontal_forces()
        })
        .collect();
    let repeats: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1);
    let options = SolveOptions { lambda_interval: false };
    let mut iterations = 0;
    for _ in 0..repeats {
        for k in 1..poses.len() {
            let d = solve_tensions(&robot, CableModel::Catenary, &poses[k], Some(&warm[k - 1]), options).unwrap();
            iterations += d.iterations;
        }
    }
    println!("{iterations} Newton iterations");
}
