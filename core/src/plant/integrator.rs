//! Dormand-Prince 5(4) with error control, its continuous extension and event location
//! (docs/SPEC.md section 13.5). Written here rather than taken from a crate: the
//! right-hand side is stateful (warm starts) and fallible (a cable solve can fail, which
//! rejects the substep), and events are located on the dense output between substeps.

use super::PlantError;

/// The plant's state `(P, v)` as one vector.
pub(super) type Vector = [f64; 6];

/// The right-hand side at one state: the derivative and the four event indicators.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Sample {
    pub derivative: Vector,
    pub indicators: [f64; 4],
}

/// What one call to [`integrate`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Outcome {
    pub state: Vector,
    /// Accepted substeps.
    pub substeps: u32,
    /// Indicator sign changes located.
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
/// Hairer's continuous extension of order 4.
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// One Dormand-Prince substep from `y` (where the derivative is `k[0]`): the stages,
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

fn trial<F>(rhs: &mut F, y: &Vector, k1: &Vector, h: f64, scales: &Vector) -> Result<Trial, PlantError>
where
    F: FnMut(&Vector) -> Result<Sample, PlantError>,
{
    let mut stages = [*k1; 7];
    let mut end = None;
    for s in 1..7 {
        let at = axpy(y, h, &stages[..s], &A[s][..s]);
        let sample = rhs(&at)?;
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

/// A cable pulls (or is above T_min) when its indicator is positive.
fn side(g: f64) -> bool {
    g > 0.0
}

/// Integrates over `[0, duration]` from `y` with derivative and indicators `start`,
/// the error of each component against `scales`, starting with substep `first_step`.
/// Each accepted substep whose end has an indicator on the other side is cut back to
/// the first crossing, located on the continuous extension (Illinois regula falsi).
pub(super) fn integrate<F>(
    rhs: &mut F,
    mut y: Vector,
    start: Sample,
    duration: f64,
    scales: &Vector,
    first_step: f64,
) -> Result<Outcome, PlantError>
where
    F: FnMut(&Vector) -> Result<Sample, PlantError>,
{
    let (mut t, mut k1, mut indicators) = (0.0, start.derivative, start.indicators);
    let mut h = first_step.min(duration);
    let (mut substeps, mut events, mut last_event) = (0_u32, 0_u32, None);
    // The accepted size of a substep that was cut back to an event, to resume with.
    let mut uncut: Option<f64> = None;
    let mut last_failure: Option<PlantError> = None;
    while t < duration {
        let remaining = duration - t;
        // A last substep a sliver short of the end is stretched to it.
        let h_try = if h >= remaining * (1.0 - 1e-9) { remaining } else { h };
        if !(h_try > 16.0 * f64::EPSILON * duration.max(t)) {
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
        let result = match trial(rhs, &y, &k1, h_try, scales) {
            Err(e) => {
                last_failure = Some(e);
                (h, uncut) = (0.25 * h_try, None);
                continue;
            }
            Ok(result) if !(result.error <= 1.0) => {
                let shrink = if result.error.is_finite() {
                    (0.9 * result.error.powf(-0.2)).max(0.2)
                } else {
                    0.25
                };
                (h, uncut) = (h_try * shrink, None);
                continue;
            }
            Ok(result) => result,
        };
        let crossed = (0..4)
            .filter(|&i| side(indicators[i]) != side(result.end.indicators[i]))
            .count() as u32;
        if crossed > 0 && uncut.is_none() {
            let mut first = 1.0_f64;
            for i in (0..4).filter(|&i| side(indicators[i]) != side(result.end.indicators[i])) {
                first = first.min(locate(rhs, &y, h_try, &result, i, indicators[i])?);
            }
            if first < 1.0 {
                // Redo the substep up to just past the first crossing.
                (h, uncut) = (first * h_try, Some(h_try));
                continue;
            }
        }
        substeps += 1;
        t = if h_try == remaining { duration } else { t + h_try };
        if crossed > 0 {
            events += crossed;
            last_event = Some(t);
        }
        y = result.state;
        k1 = result.end.derivative;
        indicators = result.end.indicators;
        let growth = if result.error > 0.0 {
            0.9 * result.error.powf(-0.2)
        } else {
            5.0
        };
        h = uncut.take().unwrap_or(h_try * growth.clamp(0.2, 5.0));
    }
    Ok(Outcome {
        state: y,
        substeps,
        events,
        next_step: h,
        last_event,
    })
}

/// The fraction of the substep at which indicator `i` first reaches the side it ends on:
/// the upper end of a bracket of relative width [`EVENT_TOLERANCE`].
fn locate<F>(rhs: &mut F, y: &Vector, h: f64, trial: &Trial, i: usize, g_start: f64) -> Result<f64, PlantError>
where
    F: FnMut(&Vector) -> Result<Sample, PlantError>,
{
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    let (mut g_lo, mut g_hi) = (g_start, trial.end.indicators[i]);
    let start_side = side(g_start);
    let mut last_moved = 0_i8;
    for _ in 0..MAX_LOCATION_ITERATIONS {
        if hi - lo <= EVENT_TOLERANCE {
            return Ok(hi);
        }
        let secant = lo + (hi - lo) * g_lo / (g_lo - g_hi);
        // Regula falsi, kept inside the bracket and off its ends; bisection otherwise.
        let width = hi - lo;
        let theta = if secant.is_finite() && secant > lo + 0.01 * width && secant < hi - 0.01 * width {
            secant
        } else {
            0.5 * (lo + hi)
        };
        let g = rhs(&dense(y, h, trial, theta))?.indicators[i];
        if side(g) == start_side {
            lo = theta;
            g_lo = g;
            if last_moved == -1 {
                g_hi *= 0.5; // Illinois: the end that stays still loses weight.
            }
            last_moved = -1;
        } else {
            hi = theta;
            g_hi = g;
            if last_moved == 1 {
                g_lo *= 0.5;
            }
            last_moved = 1;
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

    /// `x'' = -x` from (1, 0), with the indicator `x - 0.5` (cable 1) and `cos` exact.
    fn oscillator(y: &Vector) -> Result<Sample, PlantError> {
        let mut derivative = [0.0; 6];
        derivative[0] = y[3];
        derivative[3] = -y[0];
        Ok(Sample {
            derivative,
            indicators: [y[0] - 0.5, 1.0, 1.0, 1.0],
        })
    }

    fn start() -> (Vector, Sample) {
        let y = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        (y, oscillator(&y).unwrap())
    }

    #[test]
    fn fifth_order_and_tolerance_met() {
        let (y, s) = start();
        let tight = [1e-10; 6];
        let out = integrate(&mut oscillator, y, s, 3.0, &tight, 0.1).unwrap();
        assert!((out.state[0] - 3.0_f64.cos()).abs() < 1e-8, "{}", out.state[0]);
        assert!((out.state[3] + 3.0_f64.sin()).abs() < 1e-8);
        // Fixed steps (error never checked): halving h divides the error by about 2^5.
        let fixed = |h: f64| {
            let mut y = y;
            let mut k = s.derivative;
            for _ in 0..(1.0 / h).round() as usize {
                let t = trial(&mut oscillator, &y, &k, h, &[1.0; 6]).unwrap();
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
        let (y, s) = start();
        let h = 0.2;
        let t = trial(&mut oscillator, &y, &s.derivative, h, &[1.0; 6]).unwrap();
        for theta in [0.25, 0.5, 0.9] {
            let d = dense(&y, h, &t, theta);
            let tt = theta * h;
            assert!((d[0] - tt.cos()).abs() < 1e-6, "theta {theta}");
            assert!((d[3] + tt.sin()).abs() < 1e-6, "theta {theta}");
        }
        assert_eq!(dense(&y, h, &t, 1.0), t.state);
    }

    #[test]
    fn events_are_located_and_counted() {
        let (y, s) = start();
        // cos t = 0.5 at t = pi/3, inside the first substep tried.
        let out = integrate(&mut oscillator, y, s, 1.2, &[1e-10; 6], 1.2).unwrap();
        assert_eq!(out.events, 1);
        let located = out.last_event.unwrap();
        assert!((located - std::f64::consts::FRAC_PI_3).abs() < 1e-9, "{located}");
        assert!((out.state[0] - 1.2_f64.cos()).abs() < 1e-8);
        // Going on past the event: no second one.
        let again = integrate(
            &mut oscillator,
            out.state,
            oscillator(&out.state).unwrap(),
            0.5,
            &[1e-10; 6],
            0.1,
        );
        assert_eq!(again.unwrap().events, 0);
    }

    #[test]
    fn a_failing_right_hand_side_underflows_with_its_reason() {
        let (y, s) = start();
        let mut failing = |_: &Vector| -> Result<Sample, PlantError> {
            Err(PlantError::Cable {
                cable: 2,
                message: "boom".into(),
            })
        };
        let error = integrate(&mut failing, y, s, 1.0, &[1e-9; 6], 0.1).unwrap_err();
        let text = error.to_string();
        assert!(matches!(error, PlantError::NotConverged(_)), "{text}");
        assert!(text.contains("underflowed") && text.contains("cable 2: boom"), "{text}");
    }
}
