//! Co-Simulation steps of the plant (docs/SPEC.md section 13.5): Dormand-Prince 5(4)
//! through [`super::integrator`], the cables' modes held between located events, the
//! error scales, the substep cap and feed-forward.

use nalgebra::Vector3;

use super::dynamics::dynamics;
use super::integrator::{integrate, Hybrid, Sample, Vector, MAX_SUBSTEPS};
use super::{validate_input, validate_rates, validate_state, Plant, PlantError, PlantInput, PlantState, PlantStep};
use crate::error::positive;

/// Largest `h omega` of a substep: inside Dormand-Prince 5(4)'s stability region on the
/// imaginary axis (|h lambda| < 3.3), so that a state at rest cannot take substeps that
/// amplify the fastest axial mode until the error estimate notices (docs/SPEC.md 13.5).
const STABILITY_LIMIT: f64 = 3.0;

impl Plant {
    /// Advances `state` by `dt` (s) with the inputs held (docs/SPEC.md 13.5):
    /// Dormand-Prince 5(4) substeps, each error below `tolerance` (m) in position and
    /// `tolerance sqrt(g / max L0_i)` in velocity (the swing of a pendulum as long as the
    /// longest cable), no substep beyond the stability limit of the fastest axial mode,
    /// slack/taut events located inside the step.
    pub fn step(
        &mut self,
        state: &PlantState,
        input: &PlantInput,
        dt: f64,
        tolerance: f64,
    ) -> Result<PlantStep, PlantError> {
        self.step_with_rates(state, input, [0.0; 4], dt, tolerance)
    }

    /// [`Self::step`] with the winches paying out at constant rates over the step,
    /// `L0_i(t) = L0_i + rate_i t` (t from the start of the step, m/s; FMI's input
    /// derivatives), so that a lengthening cable goes slack inside the step.
    pub fn step_with_rates(
        &mut self,
        state: &PlantState,
        input: &PlantInput,
        length_rates: [f64; 4],
        dt: f64,
        tolerance: f64,
    ) -> Result<PlantStep, PlantError> {
        validate_state(state)?;
        validate_input(input)?;
        positive("plant.step_size", dt)?;
        positive("plant.tolerance", tolerance)?;
        let end = validate_rates(input, &length_rates, dt)?;
        // The fastest axial mode of the step is at its shortest lengths.
        let shortest = PlantInput {
            unstrained_lengths: std::array::from_fn(|i| end.unstrained_lengths[i].min(input.unstrained_lengths[i])),
            ..*input
        };
        let omega = self.axial_frequency_bound(&shortest);
        let swing = self.swing_frequency(&end.unstrained_lengths, &input.unstrained_lengths);
        let scales: Vector = std::array::from_fn(|j| if j < 3 { tolerance } else { tolerance * swing });
        let y: Vector = std::array::from_fn(|j| {
            if j < 3 {
                state.position[j]
            } else {
                state.velocity[j - 3]
            }
        });
        let position = Vector3::from(state.position);
        // The modes start from the indicators' signs; so do the switching functions.
        let d = self.dynamics(&position, &Vector3::from(state.velocity), input)?;
        let a = d.acceleration;
        let start = Sample {
            derivative: [y[3], y[4], y[5], a[0], a[1], a[2]],
            switching: d.switching,
        };
        let first_step = self.substep.unwrap_or(dt).min(dt);
        let max_substep = self.max_substep(omega);
        if dt > f64::from(MAX_SUBSTEPS) * max_substep {
            // Known before the first substep: a shorter step is what cures it.
            return Err(PlantError::NotConverged(format!(
                "a step of {dt:e} s needs more than {MAX_SUBSTEPS} substeps of at most {max_substep:e} s \
                 (the stability limit of the fastest axial mode); take steps of at most {:e} s",
                f64::from(MAX_SUBSTEPS) * max_substep
            )));
        }
        let mut stepping = Stepping {
            plant: self,
            input,
            rates: length_rates,
            modes: d.pulling,
        };
        let outcome = integrate(&mut stepping, y, start, dt, &scales, first_step, max_substep)?;
        self.substep = Some(outcome.next_step);
        let state = PlantState {
            position: [outcome.state[0], outcome.state[1], outcome.state[2]],
            velocity: [outcome.state[3], outcome.state[4], outcome.state[5]],
        };
        validate_state(&state).map_err(|e| PlantError::NotConverged(format!("the step left a bad state: {e}")))?;
        Ok(PlantStep {
            state,
            substeps: outcome.substeps,
            events: outcome.events,
            last_event: outcome.last_event,
        })
    }

    /// Feed-forward: from `start`, one step of `dt` per pair of consecutive `inputs`
    /// (winch lengths sampled every `dt`), the winches paying out linearly from one
    /// sample to the next ([`Self::step_with_rates`]); the state at every sample.
    pub fn follow(
        &mut self,
        start: &PlantState,
        inputs: &[PlantInput],
        dt: f64,
        tolerance: f64,
    ) -> Result<Vec<PlantState>, PlantError> {
        let mut states = Vec::with_capacity(inputs.len());
        states.push(*start);
        for pair in inputs.windows(2) {
            let rates = std::array::from_fn(|i| (pair[1].unstrained_lengths[i] - pair[0].unstrained_lengths[i]) / dt);
            let last = states[states.len() - 1];
            states.push(self.step_with_rates(&last, &pair[0], rates, dt, tolerance)?.state);
        }
        Ok(states)
    }

    /// The longest substep, s: `3 / |lambda|_max` with
    /// `|lambda|_max <= omega (zeta + sqrt(1 + zeta^2)) + c / m_p`, the fastest
    /// eigenvalue of the locked, damped end-effector.
    fn max_substep(&self, omega: f64) -> f64 {
        let zeta = self.spec.axial_damping_ratio;
        let fastest = omega * (zeta + zeta.hypot(1.0)) + self.spec.damping / self.spec.robot.spec().end_effector_mass;
        STABILITY_LIMIT / fastest
    }

    /// `omega_s = sqrt(g / max_i L0_i)`, rad/s, over the lengths of both ends of a step:
    /// a pendulum as long as the longest cable, the scale of the slowest swing. A
    /// velocity error `dv` sets that swing going with amplitude `dv / omega_s`, so
    /// velocity errors are held to `tolerance omega_s` (docs/SPEC.md 13.5).
    fn swing_frequency(&self, start: &[f64; 4], end: &[f64; 4]) -> f64 {
        let longest = start.iter().chain(end).fold(0.0, |a: f64, &b| a.max(b));
        (self.spec.robot.spec().gravity / longest).sqrt()
    }

    /// `omega = sqrt(sum_i EA / (L0_i m_p))`, rad/s: no axial mode of the locked
    /// cables is faster (the trace of K's axial part bounds its largest eigenvalue).
    pub fn axial_frequency_bound(&self, input: &PlantInput) -> f64 {
        let stiffness: f64 = input
            .unstrained_lengths
            .iter()
            .map(|l0| self.cables.stiffness / l0)
            .sum();
        (stiffness / self.spec.robot.spec().end_effector_mass).sqrt()
    }
}

/// One step's integration: the plant with its cables' modes held between events and
/// the winch lengths ramped.
struct Stepping<'a> {
    plant: &'a mut Plant,
    input: &'a PlantInput,
    rates: [f64; 4],
    modes: [bool; 4],
}

impl Hybrid for Stepping<'_> {
    fn sample(&mut self, t: f64, y: &Vector) -> Result<Sample, PlantError> {
        let input = PlantInput {
            unstrained_lengths: std::array::from_fn(|i| self.input.unstrained_lengths[i] + self.rates[i] * t),
            ..*self.input
        };
        let plant = &mut *self.plant;
        let (position, velocity) = (Vector3::new(y[0], y[1], y[2]), Vector3::new(y[3], y[4], y[5]));
        let d = dynamics(
            &plant.spec,
            &plant.cables,
            &mut plant.warm,
            &position,
            &velocity,
            &input,
            Some(&self.modes),
        )?;
        let a = d.acceleration;
        Ok(Sample {
            derivative: [y[3], y[4], y[5], a[0], a[1], a[2]],
            switching: d.switching,
        })
    }

    fn switch(&mut self, cable: usize) {
        self.modes[cable] = !self.modes[cable];
    }
}
