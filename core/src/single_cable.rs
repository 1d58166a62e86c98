//! One cable on its own (docs/SPEC.md section 7): the everyday sag-and-tension calculator.

use serde::{Deserialize, Serialize};

use crate::cable::{CableSpan, CableState};
use crate::error::{finite, positive, InputError};
use crate::robot::{at_most, MAX_COORDINATE, MAX_FORCE, MIN_CABLE_WEIGHT};

/// What is known about the cable besides its span and weight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CableGiven {
    /// The horizontal force H, N.
    HorizontalForce(f64),
    /// The cable length L, m (must exceed the chord).
    Length(f64),
}

/// Solves one catenary from its span `l > 0`, rise `c` (pulley end above the low end
/// when positive), weight per metre `w > 0` and either H or L (docs/SPEC.md
/// section 7).
///
/// Given L, H follows from `sqrt(L^2 - c^2) = l sinh(beta) / beta` with
/// `beta = w l / (2H)`, solved for beta by Newton on its logarithm safeguarded with
/// bisection. A cable whose numbers cannot be represented in double precision
/// (`beta` past [`MAX_BETA`], so slack that `cosh beta` overflows, or an input past
/// the limits of section 10.4) is refused naming the field, never answered with an
/// infinity.
pub fn solve_cable(span: f64, rise: f64, weight: f64, given: CableGiven) -> Result<CableState, InputError> {
    positive("span", span)?;
    finite("rise", rise)?;
    positive("weight", weight)?;
    at_most("span", span, MAX_COORDINATE, "m")?;
    at_most("rise", rise.abs(), MAX_COORDINATE, "m in magnitude")?;
    if weight < MIN_CABLE_WEIGHT {
        return Err(InputError::invalid(
            "weight",
            format!("must be at least {MIN_CABLE_WEIGHT:e} N/m, got {weight:e}"),
        ));
    }
    at_most("weight", weight * span, MAX_FORCE, "N of cable weight over the span")?;
    let cable = CableSpan {
        horizontal: span,
        vertical: rise,
        direction: [1.0, 0.0],
    };
    let (field, horizontal_force) = match given {
        CableGiven::HorizontalForce(h) => {
            positive("horizontal_force", h)?;
            at_most("horizontal_force", h, MAX_FORCE, "N")?;
            ("horizontal_force", h)
        }
        CableGiven::Length(length) => {
            positive("length", length)?;
            let chord = cable.chord_length();
            if length <= chord * (1.0 + 1e-12) {
                return Err(InputError::invalid(
                    "length",
                    format!("must exceed the chord length {chord:.6} m, got {length} m"),
                ));
            }
            at_most("length", length, MAX_COORDINATE, "m")?;
            let ratio = ((length - rise) * (length + rise)).sqrt() / span;
            ("length", weight * span / (2.0 * solve_sinhc(ratio)))
        }
    };
    let beta = weight * span / (2.0 * horizontal_force);
    if beta > MAX_BETA {
        return Err(InputError::invalid(
            field,
            format!(
                "the cable is too slack to represent: w l / (2H) = {beta:.3e} exceeds {MAX_BETA} \
                 (H must be at least {:.6e} N)",
                weight * span / (2.0 * MAX_BETA)
            ),
        ));
    }
    let state = CableState::catenary(&cable, weight, horizontal_force);
    if !state.is_finite() {
        return Err(InputError::invalid(
            field,
            "the cable's length or tensions cannot be represented in double precision",
        ));
    }
    Ok(state)
}

/// Largest `beta = w l / (2H)` answered: `cosh` overflows near 710, and `alpha`
/// adds up to `asinh(beta c/l / sinh beta)` to it.
pub const MAX_BETA: f64 = 350.0;

/// The positive root of `sinh(beta)/beta = ratio` for `ratio > 1`, by Newton on
/// `g(beta) = ln(sinh beta / beta) - ln(ratio)` (nearly linear for deep sags, where
/// Newton on `sinh(beta)/beta` itself crawls), safeguarded by a bracket and bisection.
/// Bisection halves the bracket every step it is used, so the search always ends at
/// the float resolution of beta; the cap is never the stopping rule.
fn solve_sinhc(ratio: f64) -> f64 {
    let target = ratio.ln();
    // ln(sinh b / b) for b > 0, accurate for small b through the series.
    let log_sinhc = |b: f64| {
        if b < 1e-4 {
            b * b / 6.0
        } else if b > 20.0 {
            b - std::f64::consts::LN_2 - b.ln() + (-2.0 * b).exp().ln_1p()
        } else {
            (b.sinh() / b).ln()
        }
    };
    // d/db ln(sinh b / b) = coth b - 1/b
    let slope = |b: f64| {
        if b < 1e-4 {
            b / 3.0
        } else {
            1.0 / b.tanh() - 1.0 / b
        }
    };
    // sinh(b)/b >= 1 + b^2/6 bounds the root above by sqrt(6 (ratio - 1)); and
    // ln(sinh b / b) >= b - ln(2b) bounds it by the root of that.
    let mut lo = 0.0_f64;
    let mut hi = (6.0 * (ratio - 1.0))
        .sqrt()
        .min(2.0 * target + 10.0)
        .max(f64::MIN_POSITIVE);
    while log_sinhc(hi) < target {
        lo = hi;
        hi *= 2.0;
    }
    let mut beta = 0.5 * (lo + hi);
    for _ in 0..2000 {
        let value = log_sinhc(beta) - target;
        if value > 0.0 {
            hi = beta;
        } else {
            lo = beta;
        }
        let mut next = beta - value / slope(beta);
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - beta).abs() <= 4.0 * f64::EPSILON * beta || next == lo || next == hi {
            return next;
        }
        beta = next;
    }
    beta
}
