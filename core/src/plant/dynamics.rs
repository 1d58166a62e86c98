//! The equations of motion at one state (docs/SPEC.md sections 13.1-13.2):
//! `m_p a = sum_i (f_i + d_i) - m_p g e_z + f_e - c v`, each cable's pull with its
//! axial dashpot, its event indicator, and its mode (pulling or slack).

use nalgebra::Vector3;

use crate::cable::CableModel;

use super::cables::{CableAt, Cables, Warm};
use super::{PlantError, PlantInput, PlantSpec};

/// The cables and the acceleration at one state.
pub(super) struct Dynamics {
    pub cables: [CableAt; 4],
    /// Each cable's force on P, dashpot included, N.
    pub forces: [Vector3<f64>; 4],
    pub acceleration: Vector3<f64>,
    /// The public event indicators: positive while cable i pulls (straight) or
    /// `T_P > T_min` (catenary).
    pub indicators: [f64; 4],
    /// Positive where cable i's mode must switch (the integrator's functions).
    pub switching: [f64; 4],
    /// Each cable's mode: pulling (straight) or at least T_min (catenary).
    pub pulling: [bool; 4],
}

/// One cable's contribution.
struct Pull {
    force: Vector3<f64>,
    indicator: f64,
    switching: f64,
    pulling: bool,
}

/// The dynamics at `(position, velocity)` under `input`. With `modes`, each cable keeps
/// its mode whatever its indicator says (the integrator's hybrid semantics, the force
/// continued smoothly past the switch); without, the mode is the indicator's sign.
#[allow(clippy::too_many_arguments)]
pub(super) fn dynamics(
    spec: &PlantSpec,
    cables: &Cables,
    warm: &mut [Warm; 4],
    position: &Vector3<f64>,
    velocity: &Vector3<f64>,
    input: &PlantInput,
    modes: Option<&[bool; 4]>,
) -> Result<Dynamics, PlantError> {
    let robot = spec.robot.spec();
    let mass = robot.end_effector_mass;
    let mut total = Vector3::from(input.external_force) - velocity * spec.damping;
    total[2] -= mass * robot.gravity;
    let mut at = [None; 4];
    let mut result = Dynamics {
        cables: [CableAt::default(); 4],
        forces: [Vector3::zeros(); 4],
        acceleration: Vector3::zeros(),
        indicators: [0.0; 4],
        switching: [0.0; 4],
        pulling: [false; 4],
    };
    for i in 0..4 {
        let l0 = input.unstrained_lengths[i];
        let damped = spec.axial_damping_ratio > 0.0;
        let cable = cables.at(
            i,
            position,
            l0,
            &mut warm[i],
            damped && spec.model == CableModel::Catenary,
        )?;
        let mode = modes.map(|m| m[i]);
        let pull = match spec.model {
            CableModel::Straight => straight(spec, cables.stiffness, &cable, velocity, l0, mode),
            CableModel::Catenary => catenary(spec, &cable, velocity, mode),
        };
        total += pull.force;
        result.forces[i] = pull.force;
        result.indicators[i] = pull.indicator;
        result.switching[i] = pull.switching;
        result.pulling[i] = pull.pulling;
        at[i] = Some(cable);
    }
    result.cables = at.map(|c| c.expect("every cable evaluated"));
    result.acceleration = total / mass;
    if !result.acceleration.iter().all(|a| a.is_finite()) {
        return Err(PlantError::NotConverged(format!(
            "the acceleration is not finite at P = ({}, {}, {}) m",
            position[0], position[1], position[2]
        )));
    }
    Ok(result)
}

/// A straight elastic cable with a Kelvin-Voigt dashpot, `k = EA / L0`,
/// `c = 2 zeta sqrt(k m_p)`, `tau = c / k`, chord rate `dd/dt = -e . v`: it pulls
/// `k (d - L0) + c dd/dt` along e while that is positive and `d > L0`, i.e. while
/// `g = (d - L0) + tau min(0, dd/dt) > 0` (the indicator), and nothing otherwise; the
/// mode switches where g changes sign (in the pulling mode the force is continued past
/// that point until the event is located). The dashpot sees the chord's rate, not the
/// winch's: the length rates are no input of the derivatives.
fn straight(spec: &PlantSpec, ea: f64, cable: &CableAt, velocity: &Vector3<f64>, l0: f64, mode: Option<bool>) -> Pull {
    let stiffness = ea / l0;
    let relaxation = 2.0 * spec.axial_damping_ratio * (spec.robot.spec().end_effector_mass / stiffness).sqrt();
    let rate = -cable.chord.dot(velocity);
    let stretch = cable.distance - l0;
    let indicator = stretch + relaxation * rate.min(0.0);
    let pulling = mode.unwrap_or(indicator > 0.0);
    let pull = stiffness * (stretch + relaxation * rate);
    Pull {
        force: if pulling { cable.chord * pull } else { Vector3::zeros() },
        indicator,
        switching: if pulling { -indicator } else { indicator },
        pulling,
    }
}

/// An elastic catenary, which always pulls, with a dashpot along its chord of
/// `c = 2 zeta sqrt(k m_p)` on `dd/dt = -e . v`, `k = e^T K_i e` its axial stiffness
/// (sag included), capped so that the pull along e stays >= 0:
/// `d = max(c dd/dt, -max(f . e, 0)) e`. Its mode is `T_P >= T_min`, the indicator
/// `T_P - T_min`.
fn catenary(spec: &PlantSpec, cable: &CableAt, velocity: &Vector3<f64>, mode: Option<bool>) -> Pull {
    let mass = spec.robot.spec().end_effector_mass;
    let coefficient = 2.0 * spec.axial_damping_ratio * (cable.axial_stiffness * mass).sqrt();
    let rate = -cable.chord.dot(velocity);
    let along = cable.force.dot(&cable.chord);
    let dashpot = (coefficient * rate).max(-along.max(0.0));
    let indicator = cable.tension_effector - spec.robot.spec().tension_min;
    let pulling = mode.unwrap_or(indicator > 0.0);
    Pull {
        force: cable.force + cable.chord * dashpot,
        indicator,
        switching: if pulling { -indicator } else { indicator },
        pulling,
    }
}
