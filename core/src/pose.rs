//! The per-pose input (docs/SPEC.md section 1) and the cable geometry it implies.

use serde::{Deserialize, Serialize};

use crate::cable::CableSpan;
use crate::error::{finite3, InputError};
use crate::robot::{at_most_axis, within_coordinates, Robot, MAX_COORDINATE, MAX_FORCE};

/// Largest accepted velocity component, m/s (docs/SPEC.md section 10.4).
pub const MAX_SPEED: f64 = MAX_COORDINATE;

/// Position, velocity, acceleration and external force on the end-effector, SI units,
/// base frame z up. Missing fields in JSON default to zero.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PoseInput {
    /// Position P, m.
    pub position: [f64; 3],
    /// Velocity v, m/s.
    pub velocity: [f64; 3],
    /// Acceleration a, m/s^2.
    pub acceleration: [f64; 3],
    /// External force f_e on the end-effector, N.
    pub external_force: [f64; 3],
}

impl PoseInput {
    /// A pose at rest at `position`: no velocity, acceleration or external force
    /// (how Q, M and workspace cells are solved, docs/SPEC.md section 4).
    pub fn at_rest(position: [f64; 3]) -> Self {
        PoseInput {
            position,
            ..PoseInput::default()
        }
    }

    /// Checks that every number is finite and within the limits of docs/SPEC.md
    /// section 10.4 (position within [`MAX_COORDINATE`], velocity within
    /// [`MAX_SPEED`], external force within [`MAX_FORCE`]), naming the first one
    /// that is not.
    pub fn validate(&self) -> Result<(), InputError> {
        // Every pose of every door passes here: the common case in one test, the
        // checks below only to name the field that fails.
        let within = |v: [f64; 3], limit: f64| v.iter().all(|x| x.abs() <= limit);
        if within(self.position, MAX_COORDINATE)
            && within(self.velocity, MAX_SPEED)
            && within(self.external_force, MAX_FORCE)
            && self.acceleration.iter().all(|a| a.is_finite())
        {
            return Ok(());
        }
        finite3("pose.position", self.position)?;
        finite3("pose.velocity", self.velocity)?;
        finite3("pose.acceleration", self.acceleration)?;
        finite3("pose.external_force", self.external_force)?;
        within_coordinates("pose.position", self.position)?;
        for (axis, (v, f)) in ["x", "y", "z"]
            .iter()
            .zip(self.velocity.iter().zip(self.external_force))
        {
            at_most_axis("pose.velocity", axis, v.abs(), MAX_SPEED, "m/s in magnitude")?;
            at_most_axis("pose.external_force", axis, f.abs(), MAX_FORCE, "N in magnitude")?;
        }
        Ok(())
    }

    /// [`Self::validate`], and the inertial load `m_p |a|` within [`MAX_FORCE`]
    /// for `robot`, so that `F = m_p (a + g e_z) - f_e` cannot overflow.
    pub fn validate_for(&self, robot: &Robot) -> Result<(), InputError> {
        self.validate()?;
        let mass = robot.spec().end_effector_mass;
        for (axis, a) in ["x", "y", "z"].iter().zip(self.acceleration) {
            at_most_axis(
                "pose.acceleration",
                axis,
                mass * a.abs(),
                MAX_FORCE,
                "N of inertial load m_p |a|",
            )?;
        }
        Ok(())
    }

    /// Speed `|v|`, m/s.
    pub fn speed(&self) -> f64 {
        norm3(self.velocity)
    }

    /// The force the cables must supply, `F = m_p (a + g e_z) - f_e` (docs/SPEC.md section 3).
    pub fn required_force(&self, robot: &Robot) -> [f64; 3] {
        let spec = robot.spec();
        let m = spec.end_effector_mass;
        [
            m * self.acceleration[0] - self.external_force[0],
            m * self.acceleration[1] - self.external_force[1],
            m * (self.acceleration[2] + spec.gravity) - self.external_force[2],
        ]
    }
}

/// The four cable spans at `position`; rejects a pose directly under a pulley.
pub fn cable_spans(robot: &Robot, position: [f64; 3]) -> Result<[CableSpan; 4], InputError> {
    let min_horizontal = 1e-9 * robot.size();
    let span = |i: usize| CableSpan::between(position, robot.pulley(i), min_horizontal, i);
    Ok([span(0)?, span(1)?, span(2)?, span(3)?])
}

pub(crate) fn norm3(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}
