//! The warm inverse solve along the spiral with elastic cables (EA = 1e6 N) or without,
//! for profilers (docs/SPEC.md section 12.1; BENCHMARKS.md, "Core instructions per call"):
//! `profile_elastic [repeats] [elastic|inextensible]`. Each sample is solved from the
//! previous sample's horizontal forces, without the lambda interval, as the benchmark
//! `elastic catenary pose, warm along the spiral` does; each repeat starts with one
//! cold solve at t = 0 (about 0.1 % of a repeat). Run once with 0 repeats and subtract
//! to remove the set-up.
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
    let options = SolveOptions { lambda_interval: false };
    let mut total = 0.0;
    for _ in 0..repeats {
        // One cold solve at t = 0, then each sample from the previous one's forces.
        let start = tension_distribution(&robot, CableModel::Catenary, &spiral.pose(0.0), None).unwrap();
        let mut previous = start.horizontal_forces();
        for k in 1..1001 {
            let pose = spiral.pose(k as f64 * 0.01);
            let d = solve_tensions(&robot, CableModel::Catenary, &pose, Some(&previous), options).unwrap();
            previous = d.horizontal_forces();
            total += d.cables[0].tension_effector;
        }
    }
    println!("{total:e} ({})", if elastic { "elastic" } else { "inextensible" });
}
