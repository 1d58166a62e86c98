//! Dormand-Prince 5(4) with error control, its continuous extension and event location
//! for a hybrid system (docs/SPEC.md section 13.5): each cable has a mode (pulling or
//! slack) held between events, so that the right-hand side is smooth inside a substep;
//! a switching function per cable says, where positive, that its mode must change.
//! Written here rather than taken from a crate: the right-hand side is stateful (warm
//! starts, modes) and fallible (a failed cable solve rejects the substep), and the modes
//! switch at events located on the continuous extension.
//!
//! Sources: `C`, `A` and the error weights `E` are the RK5(4)7M pair of J. R. Dormand
//! and P. J. Prince, "A family of embedded Runge-Kutta formulae", J. Comput. Appl.
//! Math. 6 (1980) 19-26, used as a fifth-order method with the fourth-order error
//! estimate; the continuous extension `D` of order 4 is L. F. Shampine's, "Some
//! practical Runge-Kutta formulas", Math. Comp. 46 (1986) 135-150, in the form of
//! E. Hairer's DOPRI5; the step-size control `h 0.9 err^(-1/5)`, the factor held in
//! `[0.2, 5]`, follows E. Hairer, S. P. Norsett and G. Wanner, "Solving Ordinary
//! Differential Equations I", 2nd ed., Springer 1993, sections II.4 (step-size
//! control), II.5 (the Dormand-Prince pair) and II.6 (dense output).

use super::PlantError;

/// The plant's state `(P, v)` as one vector.
pub(super) type Vector = [f64; 6];

/// The right-hand side at one state in the current modes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Sample {
    pub derivative: Vector,
    /// Positive: cable i must switch mode.
    pub switching: [f64; 4],
}

/// A system whose cables switch modes.
pub(super) trait Hybrid {
    /// The derivative and switching functions at time `t` (from the start) and `y`.
    fn sample(&mut self, t: f64, y: &Vector) -> Result<Sample, PlantError>;
    /// Cable `cable` changes mode.
    fn switch(&mut self, cable: usize);
}

/// What one call to [`integrate`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Outcome {
    pub state: Vector,
    /// Accepted substeps.
    pub substeps: u32,
    /// Mode switches.
    pub events: u32,
    /// The step size the controller proposes next, s.
    pub next_step: f64,
    /// When the last event was located, s from the start.
    pub last_event: Option<f64>,
}

/// Substeps allowed in one call before it says it did not converge.
pub const MAX_SUBSTEPS: u32 = 200_000;
/// Event location stops when the bracket is this fraction of the substep.
const EVENT_TOLERANCE: f64 = 1e-12;
const MAX_LOCATION_ITERATIONS: u32 = 200;

const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fifth-order weights minus the embedded fourth-order ones.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
/// The continuous extension of order 4 (Shampine 1986, as in Hairer's DOPRI5).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// One Dormand-Prince substep from `y` at time `t` (where the derivative is `k[0]`): the stages,
/// the new state, the error norm and the sample at the new state (FSAL).
struct Trial {
    stages: [Vector; 7],
    state: Vector,
    error: f64,
    end: Sample,
}

fn axpy(y: &Vector, h: f64, stages: &[Vector], weights: &[f64]) -> Vector {
    std::array::from_fn(|j| y[j] + h * stages.iter().zip(weights).map(|(k, w)| w * k[j]).sum::<f64>())
}

fn trial<M: Hybrid>(
    model: &mut M,
    t: f64,
    y: &Vector,
    k1: &Vector,
    h: f64,
    scales: &Vector,
) -> Result<Trial, PlantError> {
    let mut stages = [*k1; 7];
    let mut end = None;
    for s in 1..7 {
        let at = axpy(y, h, &stages[..s], &A[s][..s]);
        let sample = model.sample(t + C[s] * h, &at)?;
        stages[s] = sample.derivative;
        end = Some((at, sample));
    }
    let (state, end) = end.expect("six stages ran");
    let error = (0..6)
        .map(|j| (h * (0..7).map(|s| E[s] * stages[s][j]).sum::<f64>()).abs() / scales[j])
        .fold(0.0, f64::max);
    Ok(Trial {
        stages,
        state,
        error,
        end,
    })
}

/// The state at `theta` in [0, 1] of an accepted substep of size `h` from `y`.
fn dense(y: &Vector, h: f64, trial: &Trial, theta: f64) -> Vector {
    let k = &trial.stages;
    std::array::from_fn(|j| {
        let difference = trial.state[j] - y[j];
        let first = h * k[0][j] - difference;
        let second = difference - h * k[6][j] - first;
        let fourth = h * (0..7).map(|s| D[s] * k[s][j]).sum::<f64>();
        y[j] + theta * (difference + (1.0 - theta) * (first + theta * (second + (1.0 - theta) * fourth)))
    })
}

/// A positive switching function: the mode must change.
fn due(s: f64) -> bool {
    s > 0.0
}

/// Integrates over `[0, duration]` from `y`, where the model's sample is `start`, the error of each component against
/// `scales`, starting with substep `first_step`, no substep longer than `max_step`.
/// When an accepted substep ends with a switching function positive, the first crossing
/// is located on the continuous extension and the substep redone up to it; the mode
/// switches there and the integration restarts. The modes must start consistent (every
/// switching function <= 0).
pub(super) fn integrate<M: Hybrid>(
    model: &mut M,
    mut y: Vector,
    start: Sample,
    duration: f64,
    scales: &Vector,
    first_step: f64,
    max_step: f64,
) -> Result<Outcome, PlantError> {
    let (mut t, mut current) = (0.0, start);
    let mut h = first_step.min(duration).min(max_step);
    let (mut substeps, mut events, mut last_event) = (0_u32, 0_u32, None);
    // A substep cut back to the first crossing: that cable, and the size to resume with.
    let mut pending: Option<(usize, f64)> = None;
    // A mode switched where the integration stands: a second one there (a function
    // grazing zero) waits for the end of the next substep, so modes cannot ping-pong.
    let mut switched_here = false;
    let mut last_failure: Option<PlantError> = None;
    while t < duration {
        let remaining = duration - t;
        // A last substep a sliver short of the end is stretched to it.
        let h_try = if h >= remaining * (1.0 - 1e-9) { remaining } else { h };
        let smallest = 16.0 * f64::EPSILON * duration.max(t);
        if h_try.is_nan() || h_try <= smallest {
            let why = last_failure.map_or(String::new(), |e| format!(" (last failure: {e})"));
            return Err(PlantError::NotConverged(format!(
                "the step size underflowed to {h_try:e} s at {t:e} s into the step{why}"
            )));
        }
        if substeps >= MAX_SUBSTEPS {
            return Err(PlantError::NotConverged(format!(
                "more than {MAX_SUBSTEPS} substeps; at {t:e} s of {duration:e} s"
            )));
        }
        let result = match trial(model, t, &y, &current.derivative, h_try, scales) {
            Err(e) => {
                last_failure = Some(e);
                (h, pending) = (0.25 * h_try, None);
                continue;
            }
            Ok(result) if result.error.is_nan() || result.error > 1.0 => {
                let shrink = if result.error.is_finite() {
                    (0.9 * result.error.powf(-0.2)).max(0.2)
                } else {
                    0.25
                };
                (h, pending) = (h_try * shrink, None);
                continue;
            }
            Ok(result) => result,
        };
        let switching: Vec<usize> = (0..4).filter(|&i| due(result.end.switching[i])).collect();
        if pending.is_none() && !switching.is_empty() && !switched_here {
            let (mut first, mut cable) = (1.0_f64, switching[0]);
            for &i in &switching {
                let theta = locate(model, t, &y, h_try, &result, i, current.switching[i])?;
                if theta < first {
                    (first, cable) = (theta, i);
                }
            }
            if first * h_try <= 4.0 * smallest {
                // The crossing is at the start: switch there and try again.
                model.switch(cable);
                (events, last_event, switched_here) = (events + 1, Some(t), true);
                current = model.sample(t, &y)?;
                continue;
            }
            if first < 1.0 {
                // Redo the substep up to just past the first crossing.
                (h, pending) = (first * h_try, Some((cable, h_try)));
                continue;
            }
        }
        substeps += 1;
        switched_here = false;
        t = if h_try == remaining { duration } else { t + h_try };
        y = result.state;
        let growth = if result.error > 0.0 {
            0.9 * result.error.powf(-0.2)
        } else {
            5.0
        };
        h = (h_try * growth.clamp(0.2, 5.0)).min(max_step);
        // The located cable switches even if round-off left its function a hair short.
        let mut switched = switching;
        if let Some((cable, resume)) = pending.take() {
            if !switched.contains(&cable) {
                switched.push(cable);
            }
            h = resume.min(max_step);
        }
        if switched.is_empty() {
            current = result.end;
            continue;
        }
        for &cable in &switched {
            model.switch(cable);
        }
        (events, last_event) = (events + switched.len() as u32, Some(t));
        current = model.sample(t, &y)?;
    }
    Ok(Outcome {
        state: y,
        substeps,
        events,
        next_step: h,
        last_event,
    })
}

/// The fraction of the substep at which switching function `i` (`s_start <= 0` at the
/// start, positive at the end) first turns positive: the upper end of a bracket of
/// relative width [`EVENT_TOLERANCE`], by Illinois regula falsi on the continuous
/// extension (bisection when the secant leaves the bracket's middle).
fn locate<M: Hybrid>(
    model: &mut M,
    t: f64,
    y: &Vector,
    h: f64,
    trial: &Trial,
    i: usize,
    s_start: f64,
) -> Result<f64, PlantError> {
    if due(s_start) {
        return Ok(0.0); // Already due at the start (left a hair past zero by round-off).
    }
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    let (mut s_lo, mut s_hi) = (s_start, trial.end.switching[i]);
    let mut last_moved = 0_i8;
    for _ in 0..MAX_LOCATION_ITERATIONS {
        let width = hi - lo;
        if width <= EVENT_TOLERANCE {
            return Ok(hi);
        }
        let secant = lo + width * s_lo / (s_lo - s_hi);
        let theta = if secant.is_finite() && secant > lo + 0.01 * width && secant < hi - 0.01 * width {
            secant
        } else {
            0.5 * (lo + hi)
        };
        let s = model.sample(t + theta * h, &dense(y, h, trial, theta))?.switching[i];
        if due(s) {
            (hi, s_hi) = (theta, s);
            if last_moved == 1 {
                s_lo *= 0.5; // Illinois: the end that stays still loses weight.
            }
            last_moved = 1;
        } else {
            (lo, s_lo) = (theta, s);
            if last_moved == -1 {
                s_hi *= 0.5;
            }
            last_moved = -1;
        }
    }
    Err(PlantError::NotConverged(format!(
        "event location for cable {} did not converge in {MAX_LOCATION_ITERATIONS} iterations",
        i + 1
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `x'' = -x` from (1, 0), or `x' = cos t` from 0; cable 1 switches when
    /// `x - 0.5` reaches the side opposite to its mode (`above`), the modes counted.
    struct Oscillator {
        forced: bool,
        above: bool,
        switches: u32,
    }

    impl Hybrid for Oscillator {
        fn sample(&mut self, t: f64, y: &Vector) -> Result<Sample, PlantError> {
            let mut derivative = [0.0; 6];
            if self.forced {
                derivative[0] = t.cos();
            } else {
                derivative[0] = y[3];
                derivative[3] = -y[0];
            }
            let g = y[0] - 0.5;
            Ok(Sample {
                derivative,
                switching: [if self.above { -g } else { g }, -1.0, -1.0, -1.0],
            })
        }
        fn switch(&mut self, cable: usize) {
            assert_eq!(cable, 0);
            self.above = !self.above;
            self.switches += 1;
        }
    }

    fn oscillator() -> Oscillator {
        Oscillator {
            forced: false,
            above: true,
            switches: 0,
        }
    }

    const START: Vector = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];

    #[test]
    fn fifth_order_and_tolerance_met() {
        let out = integrate(
            &mut oscillator(),
            START,
            oscillator().sample(0.0, &START).unwrap(),
            3.0,
            &[1e-10; 6],
            0.1,
            1.0,
        )
        .unwrap();
        assert!((out.state[0] - 3.0_f64.cos()).abs() < 1e-8, "{}", out.state[0]);
        assert!((out.state[3] + 3.0_f64.sin()).abs() < 1e-8);
        // Fixed steps (error never checked): halving h divides the error by about 2^5.
        let fixed = |h: f64| {
            let mut model = oscillator();
            let (mut y, mut k) = (START, model.sample(0.0, &START).unwrap().derivative);
            for _ in 0..(1.0 / h).round() as usize {
                let t = trial(&mut model, 0.0, &y, &k, h, &[1.0; 6]).unwrap();
                y = t.state;
                k = t.end.derivative;
            }
            (y[0] - 1.0_f64.cos()).abs()
        };
        let ratio = fixed(0.1) / fixed(0.05);
        assert!(ratio > 25.0 && ratio < 45.0, "order ratio {ratio}");
    }

    #[test]
    fn dense_output_is_fourth_order_accurate() {
        let mut model = oscillator();
        let h = 0.2;
        let k = model.sample(0.0, &START).unwrap().derivative;
        let t = trial(&mut model, 0.0, &START, &k, h, &[1.0; 6]).unwrap();
        for theta in [0.25, 0.5, 0.9] {
            let d = dense(&START, h, &t, theta);
            let tt = theta * h;
            assert!((d[0] - tt.cos()).abs() < 1e-6, "theta {theta}");
            assert!((d[3] + tt.sin()).abs() < 1e-6, "theta {theta}");
        }
        assert_eq!(dense(&START, h, &t, 1.0), t.state);
    }

    #[test]
    fn events_are_located_and_switch_the_mode() {
        // cos t = 0.5 at t = pi/3, inside the first substep tried.
        let mut model = oscillator();
        let first = model.sample(0.0, &START).unwrap();
        let out = integrate(&mut model, START, first, 1.2, &[1e-10; 6], 1.2, 2.0).unwrap();
        assert_eq!((out.events, model.switches, model.above), (1, 1, false));
        let located = out.last_event.unwrap();
        assert!((located - std::f64::consts::FRAC_PI_3).abs() < 1e-9, "{located}");
        assert!((out.state[0] - 1.2_f64.cos()).abs() < 1e-8);
        // Going on past the event: no second one until x comes back up.
        let next = model.sample(0.0, &out.state).unwrap();
        let again = integrate(&mut model, out.state, next, 0.5, &[1e-10; 6], 0.1, 1.0).unwrap();
        assert_eq!(again.events, 0);
    }

    #[test]
    fn a_time_dependent_right_hand_side_sees_the_stage_times() {
        // x' = cos t, x(0) = 0: x = sin t, crossing 0.5 at t = pi/6.
        let mut model = Oscillator {
            forced: true,
            above: false,
            switches: 0,
        };
        let first = model.sample(0.0, &[0.0; 6]).unwrap();
        let out = integrate(&mut model, [0.0; 6], first, 1.0, &[1e-11; 6], 1.0, 1.0).unwrap();
        assert!((out.state[0] - 1.0_f64.sin()).abs() < 1e-10, "{}", out.state[0]);
        assert!((out.last_event.unwrap() - std::f64::consts::FRAC_PI_6).abs() < 1e-9);
    }

    struct Failing;

    impl Hybrid for Failing {
        fn sample(&mut self, t: f64, _: &Vector) -> Result<Sample, PlantError> {
            if t == 0.0 {
                return Ok(Sample {
                    derivative: [0.0; 6],
                    switching: [-1.0; 4],
                });
            }
            Err(PlantError::Cable {
                cable: 2,
                message: "boom".into(),
            })
        }
        fn switch(&mut self, _: usize) {}
    }

    #[test]
    fn a_failing_right_hand_side_underflows_with_its_reason() {
        let first = Failing.sample(0.0, &START).unwrap();
        let error = integrate(&mut Failing, START, first, 1.0, &[1e-9; 6], 0.1, 1.0).unwrap_err();
        let text = error.to_string();
        assert!(matches!(error, PlantError::NotConverged(_)), "{text}");
        assert!(text.contains("underflowed") && text.contains("cable 2: boom"), "{text}");
    }
}
