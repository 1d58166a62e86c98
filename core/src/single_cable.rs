//! One cable on its own (SPEC section 7): the everyday sag-and-tension calculator.

use serde::{Deserialize, Serialize};

use crate::cable::{CableSpan, CableState};
use crate::error::{finite, positive, InputError};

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
/// when positive), weight per metre `w > 0` and either H or L.
///
/// Given L, H follows from `sqrt(L^2 - c^2) = l sinh(beta) / beta` with
/// `beta = w l / (2H)`, solved for beta by Newton safeguarded with bisection.
pub fn solve_cable(span: f64, rise: f64, weight: f64, given: CableGiven) -> Result<CableState, InputError> {
    positive("span", span)?;
    finite("rise", rise)?;
    positive("weight", weight)?;
    let cable = CableSpan {
        horizontal: span,
        vertical: rise,
        direction: [1.0, 0.0],
    };
    let horizontal_force = match given {
        CableGiven::HorizontalForce(h) => positive("horizontal_force", h)?,
        CableGiven::Length(length) => {
            positive("length", length)?;
            let chord = cable.chord_length();
            if length <= chord * (1.0 + 1e-12) {
                return Err(InputError::invalid(
                    "length",
                    format!("must exceed the chord length {chord:.6} m, got {length} m"),
                ));
            }
            let ratio = (length * length - rise * rise).sqrt() / span;
            let beta = solve_sinhc(ratio);
            weight * span / (2.0 * beta)
        }
    };
    Ok(CableState::catenary(&cable, weight, horizontal_force))
}

/// The positive root of `sinh(beta)/beta = ratio` for `ratio > 1`.
fn solve_sinhc(ratio: f64) -> f64 {
    let f = |b: f64| b.sinh() / b - ratio;
    // sinh(b)/b >= 1 + b^2/6, so the root lies below sqrt(6(ratio-1)): a good start
    // for small sags; for deep ones the bracket is widened by doubling.
    let mut lo = 0.0_f64;
    let mut hi = (6.0 * (ratio - 1.0)).sqrt().max(1e-8);
    while f(hi) < 0.0 {
        lo = hi;
        hi *= 2.0;
    }
    let mut beta = hi.min((6.0 * (ratio - 1.0)).sqrt());
    for _ in 0..200 {
        let value = f(beta);
        if value > 0.0 {
            hi = beta;
        } else {
            lo = beta;
        }
        let derivative = (beta * beta.cosh() - beta.sinh()) / (beta * beta);
        let mut next = beta - value / derivative;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - beta).abs() <= 1e-15 * beta {
            return next;
        }
        beta = next;
    }
    beta
}
