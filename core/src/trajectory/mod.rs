//! Trajectories: the paper's spiral (docs/SPEC.md section 5) and evaluation of a pose
//! sequence with warm starts (`warm_start.rs`: the start of each sample predicted from
//! the last three, section 10.5).

use serde::{Deserialize, Serialize};

use crate::error::{finite, positive, InputError};
use crate::evaluation::{PoseEvaluator, PoseReport};
use crate::pose::PoseInput;
use crate::robot::{at_most, MAX_COORDINATE};

mod warm_start;

pub use warm_start::{predicted_start, TrajectoryWarmStart};

/// Most samples of a trajectory or study (docs/SPEC.md section 10.5): ten million
/// poses of the study hold about 2 GB of results.
pub const MAX_SAMPLES: usize = 10_000_000;
/// Largest accepted duration, s, and magnitude of every spiral parameter: with
/// these bounds every pose of the spiral is finite (section 10.5).
pub const MAX_TRAJECTORY_PARAMETER: f64 = MAX_COORDINATE;

/// The paper's spatial spiral, Eq. 26:
/// `x = R cos(w t) + x_0`, `y = R sin(w t) + y_0`, `z = v_0 t + a t^2 / 2 + z_0`,
/// with velocity and acceleration the analytic derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Spiral {
    /// Radius R, m.
    pub radius: f64,
    /// Angular speed w, rad/s.
    pub angular_speed: f64,
    /// Centre (x_0, y_0), m.
    pub centre: [f64; 2],
    /// Start height z_0, m.
    pub start_height: f64,
    /// Initial vertical speed v_0, m/s.
    pub start_speed: f64,
    /// Vertical acceleration a, m/s^2 (the paper gives none; default -0.2).
    pub acceleration: f64,
}

impl Default for Spiral {
    fn default() -> Self {
        Spiral {
            radius: 10.0,
            angular_speed: 0.2 * std::f64::consts::PI,
            centre: [18.5, 20.0],
            start_height: 10.0,
            start_speed: 0.0,
            acceleration: -0.2,
        }
    }
}

impl Spiral {
    /// Checks that every parameter is finite and at most
    /// [`MAX_TRAJECTORY_PARAMETER`] in magnitude, so that no pose overflows.
    pub fn validate(&self) -> Result<(), InputError> {
        for (field, value) in [
            ("spiral.radius", self.radius),
            ("spiral.angular_speed", self.angular_speed),
            ("spiral.centre.x", self.centre[0]),
            ("spiral.centre.y", self.centre[1]),
            ("spiral.start_height", self.start_height),
            ("spiral.start_speed", self.start_speed),
            ("spiral.acceleration", self.acceleration),
        ] {
            finite(field, value)?;
            at_most(field, value.abs(), MAX_TRAJECTORY_PARAMETER, "in magnitude")?;
        }
        Ok(())
    }

    /// The pose at time `t`.
    pub fn pose(&self, t: f64) -> PoseInput {
        let (sin, cos) = (self.angular_speed * t).sin_cos();
        let (r, w) = (self.radius, self.angular_speed);
        PoseInput {
            position: [
                r * cos + self.centre[0],
                r * sin + self.centre[1],
                self.start_height + self.start_speed * t + 0.5 * self.acceleration * t * t,
            ],
            velocity: [-r * w * sin, r * w * cos, self.start_speed + self.acceleration * t],
            acceleration: [-r * w * w * cos, -r * w * w * sin, self.acceleration],
            external_force: [0.0; 3],
        }
    }
}

/// `samples` equally spaced times from 0 to `duration` inclusive; `2 <= samples <=`
/// [`MAX_SAMPLES`], `0 < duration <=` [`MAX_TRAJECTORY_PARAMETER`].
pub fn sample_times(duration: f64, samples: usize) -> Result<Vec<f64>, InputError> {
    positive("duration", duration)?;
    at_most("duration", duration, MAX_TRAJECTORY_PARAMETER, "s")?;
    if !(2..=MAX_SAMPLES).contains(&samples) {
        return Err(InputError::invalid(
            "samples",
            format!("must be between 2 and {MAX_SAMPLES}, got {samples} (docs/SPEC.md section 10.5)"),
        ));
    }
    Ok((0..samples)
        .map(|k| duration * k as f64 / (samples - 1) as f64)
        .collect())
}

/// Evaluates a pose sequence in order, each sample warm-started from the previous.
pub fn evaluate_trajectory(context: &PoseEvaluator, poses: &[PoseInput]) -> Result<Vec<PoseReport>, InputError> {
    let mut warm = TrajectoryWarmStart::default();
    poses
        .iter()
        .map(|pose| context.evaluate_along(pose, &mut warm))
        .collect()
}
