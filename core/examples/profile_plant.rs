//! The plant's benchmarked loops without criterion, for profilers (callgrind counts
//! instructions, which the load of a shared machine does not change):
//! `profile_plant [repeats] [derivatives|spiral]`. Derivatives: the catenary plant's
//! derivative evaluations at 200 states 1 ms apart along a swing (damping 5 N s/m,
//! zeta = 0.02), `repeats` times over, each warm from the one before; spiral: `repeats`
//! 1 ms Co-Simulation steps at 1e-6 m along the paper's spiral, the winches paying out
//! the inverse solution's lengths. Run once with 0 repeats and subtract the set-up.
use cablestab::plant::{Plant, PlantInput, PlantSpec, PlantState};
use cablestab::trajectory::Spiral;
use cablestab::{CableModel, PoseEvaluator, PoseInput, Robot, RobotSpec};

const STEP: f64 = 1e-3;
const TOLERANCE: f64 = 1e-6;

fn main() {
    let repeats: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1);
    let mode = std::env::args().nth(2).unwrap_or_else(|| "derivatives".into());
    let robot = Robot::new(RobotSpec {
        cable_stiffness: Some(1e6),
        ..RobotSpec::default()
    })
    .unwrap();
    let mut plant = Plant::new(PlantSpec {
        robot: robot.clone(),
        model: CableModel::Catenary,
        damping: 5.0,
        axial_damping_ratio: 0.02,
    })
    .unwrap();
    let context = PoseEvaluator::new(robot.clone(), CableModel::Catenary).unwrap();
    let lengths = |pose: &PoseInput| PlantInput {
        unstrained_lengths: context
            .evaluate(pose, None)
            .unwrap()
            .real_cables
            .unwrap()
            .unstrained_lengths,
        external_force: [0.0; 3],
    };
    match mode.as_str() {
        "spiral" => {
            let spiral = Spiral::default();
            let inputs: Vec<PlantInput> = (0..=repeats).map(|k| lengths(&spiral.pose(k as f64 * STEP))).collect();
            let start = spiral.pose(0.0);
            let start = PlantState {
                position: start.position,
                velocity: start.velocity,
            };
            let states = plant.follow(&start, &inputs, STEP, TOLERANCE).unwrap();
            let state = states[states.len() - 1];
            println!("{:?}", state.position);
        }
        _ => {
            let input = lengths(&PoseInput::at_rest([40.0, 50.0, 10.0]));
            let mut state = PlantState {
                position: [40.3, 49.8, 10.1],
                velocity: [0.0, 0.2, -0.1],
            };
            let mut states = vec![];
            for _ in 0..200 {
                state = plant.step(&state, &input, STEP, TOLERANCE).unwrap().state;
                states.push(state);
            }
            let mut sum = 0.0;
            for _ in 0..repeats {
                for s in &states {
                    sum += plant.derivatives(s, &input).unwrap().acceleration[2];
                }
            }
            println!("{sum}");
        }
    }
}
