//! The warm inverse solve along the spiral with elastic cables (EA = 1e6 N) or without,
//! for profilers (docs/SPEC.md section 12.1; BENCHMARKS.md, "Real cables"):
//! `profile_elastic [repeats] [elastic|inextensible]`. Each sample is solved from the
//! previous sample's horizontal forces, without the lambda interval, as the benchmark
//! `elastic catenary pose, warm along the spiral` does. Run once with 0 repeats and
//! subtract to remove the set-up.
use cablestab::trajectory::Spiral;
use cablestab::{solve_tensions, tension_distribution, CableModel, Robot, RobotSpec, SolveOptions};

fn main() {
    let repeats: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1);
    let elastic = std::env::args().nth(2).is_none_or(|mode| mode == "elastic");
    let robot = Robot::new(RobotSpec {
        cable_stiffness: elastic.then_some(1e6),
        ..RobotSpec::default()
    })
    .unwrap();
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
    let options = SolveOptions { lambda_interval: false };
    let mut total = 0.0;
    for _ in 0..repeats {
        for k in 1..poses.len() {
            let d = solve_tensions(&robot, CableModel::Catenary, &poses[k], Some(&warm[k - 1]), options).unwrap();
            total += d.cables[0].tension_effector;
        }
    }
    println!("{total:e} ({})", if elastic { "elastic" } else { "inextensible" });
}
