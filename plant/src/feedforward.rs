//! The feed-forward of the paper's spiral: at every sample the winch lengths that
//! hold the spiral's pose with its acceleration (the inverse solution of the core,
//! docs/SPEC.md sections 5 and 12.2), for the plant's default robot (catenary cables,
//! the table's `cable_stiffness`). Used by the `spiral_lengths` example (an fmpy
//! input table) and the benchmark; the plant driven by these lengths follows the
//! spiral (docs/fmu.md, "Closed-loop co-simulation").

use cablestab::real_cables::real_cables;
use cablestab::trajectory::Spiral;
use cablestab::{solve_tensions, CableModel, Robot, RobotSpec, SolveOptions};

use crate::variables::{vr, VARIABLES};

/// One sample: the time, the lengths L0_1..L0_4 and the spiral's pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub time: f64,
    /// Unstrained lengths, m.
    pub lengths: [f64; 4],
    /// The spiral's position, m.
    pub position: [f64; 3],
    /// The spiral's velocity, m/s.
    pub velocity: [f64; 3],
}

/// The samples every `step` s from 0 to `stop` s (warm-started along the spiral).
pub fn spiral_lengths(step: f64, stop: f64) -> Result<Vec<Sample>, String> {
    if step.is_nan() || step <= 0.0 || !(0.0..f64::INFINITY).contains(&stop) {
        return Err(format!(
            "the step must be positive and the stop time finite, got {step} and {stop}"
        ));
    }
    let robot = Robot::new(RobotSpec {
        cable_stiffness: VARIABLES[vr::CABLE_STIFFNESS as usize].start,
        ..RobotSpec::default()
    })
    .map_err(|e| e.to_string())?;
    let spiral = Spiral::default();
    let options = SolveOptions { lambda_interval: false };
    let mut warm = None;
    (0..=(stop / step).round() as usize)
        .map(|k| {
            let time = k as f64 * step;
            let pose = spiral.pose(time);
            let distribution = solve_tensions(&robot, CableModel::Catenary, &pose, warm.as_ref(), options)
                .map_err(|e| format!("t = {time} s: {e}"))?;
            warm = Some(distribution.cables.map(|c| c.horizontal_force));
            let lengths =
                real_cables(&robot, pose.position, &distribution).map_err(|e| format!("t = {time} s: {e}"))?;
            Ok(Sample {
                time,
                lengths: lengths.unstrained_lengths,
                position: pose.position,
                velocity: pose.velocity,
            })
        })
        .collect()
}
