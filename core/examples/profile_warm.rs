//! The core's benchmarked loops without criterion, for profilers (callgrind counts
//! instructions, which the load of a shared machine does not change):
//! `profile_warm [repeats] [warm|cold|straight|sample|midline|map|study|fine|floor|record]`. Warm: catenary solves along
//! the spiral, each from the previous sample's solution, without the lambda interval
//! (the inner loop of trajectories); cold: with the interval, no warm start;
//! straight: the closed form; sample: one trajectory sample with stability (P, Q);
//! midline: Q alone, warm from the previous Q; map: a 51 x 46 workspace map; study: the paper's study; fine: samples at 1 ms steps (10 000);
//! floor: the four catenaries of each pose (`cable::catenary_ends`); record: the real-cable
//! record of each pose (`real_cables::real_cables`) from its solved distribution.
//! Run once with 0 repeats and subtract to remove the set-up.
use cablestab::cable::catenary_ends;
use cablestab::pose::cable_spans;
use cablestab::real_cables::real_cables;
use cablestab::trajectory::Spiral;
use cablestab::trajectory::TrajectoryWarmStart;
use cablestab::workspace::{workspace_map, WorkspaceGrid};
use cablestab::{solve_tensions, tension_distribution, CableModel, PoseEvaluator, Robot, SolveOptions};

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
    let context = PoseEvaluator::new(robot.clone(), CableModel::Catenary).unwrap();
    let repeats: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1);
    let mode = std::env::args().nth(2).unwrap_or_else(|| "warm".to_string());
    let options = SolveOptions { lambda_interval: false };
    if mode == "floor" {
        // The benchmarks' unit: the four catenaries of each pose at its solved H.
        let weight = robot.cable_weight_per_length();
        let spans: Vec<_> = poses.iter().map(|p| cable_spans(&robot, p.position).unwrap()).collect();
        let mut total = 0.0;
        for _ in 0..repeats {
            for k in 1..poses.len() {
                for i in 0..4 {
                    let ends = catenary_ends(&spans[k][i], weight, warm[k][i]);
                    total += ends.slope_effector + ends.tension_effector + ends.tension_pulley + ends.length;
                }
            }
        }
        println!("{total:e} (floor)");
        return;
    }
    if mode == "record" {
        // What every pose report adds to its solve: winch lengths, stretches and f_min.
        let solved: Vec<_> = poses
            .iter()
            .map(|p| tension_distribution(&robot, CableModel::Catenary, p, None).unwrap())
            .collect();
        let mut total = 0.0;
        for _ in 0..repeats {
            for k in 1..poses.len() {
                let record = real_cables(&robot, poses[k].position, &solved[k]).unwrap();
                total += record.unstrained_lengths[0] + record.lowest_frequency.unwrap_or(0.0);
            }
        }
        println!("{total:e} (record)");
        return;
    }
    if mode == "fine" {
        // Trajectory samples (P, Q) at 1 ms steps over the whole turn (the FMU's step).
        let mut iterations = 0;
        for _ in 0..repeats {
            let mut along = TrajectoryWarmStart::default();
            for k in 0..10_000 {
                let report = context
                    .evaluate_along(&spiral.pose(k as f64 * 1e-3), &mut along)
                    .unwrap();
                iterations += report.distribution.map_or(0, |d| d.iterations);
            }
        }
        println!("{iterations} Newton iterations (fine)");
        return;
    }
    if mode == "study" {
        // The paper's study: 4 cases x 1001 samples and the GRA, z_M searched per model.
        let parameters = cablestab::study::StudyParameters::default();
        for _ in 0..repeats {
            let study = cablestab::study::paper_study(&robot, &parameters).unwrap();
            println!("eps_min {}", study.epsilon_min);
        }
        return;
    }
    if mode == "map" {
        // A 51 x 46 map at z = 10 m (the browser's 201 x 181 grid, a sixteenth of it).
        let grid = WorkspaceGrid::over_frame(&robot, 10.0, 51, 46);
        for _ in 0..repeats {
            let map = workspace_map(&context, &grid).unwrap();
            println!(
                "{} of {} cells stable",
                map.cells.iter().filter(|c| c.feasible).count(),
                map.cells.len()
            );
        }
        return;
    }
    let mut iterations = 0;
    for _ in 0..repeats {
        let mut along = TrajectoryWarmStart::default();
        for k in 1..poses.len() {
            iterations += match mode.as_str() {
                "cold" => {
                    tension_distribution(&robot, CableModel::Catenary, &poses[k], None)
                        .unwrap()
                        .iterations
                }
                "straight" => {
                    tension_distribution(&robot, CableModel::Straight, &poses[k], None)
                        .unwrap()
                        .iterations
                }
                "midline" => {
                    let q = context
                        .midline_at(poses[k].position[2], along.midline.as_ref())
                        .unwrap()
                        .unwrap();
                    along.midline = Some(q.horizontal_forces());
                    q.iterations
                }
                "sample" => context
                    .evaluate_along(&poses[k], &mut along)
                    .unwrap()
                    .distribution
                    .map_or(0, |d| d.iterations),
                _ => {
                    solve_tensions(&robot, CableModel::Catenary, &poses[k], Some(&warm[k - 1]), options)
                        .unwrap()
                        .iterations
                }
            };
        }
    }
    println!("{iterations} Newton iterations ({mode})");
}
