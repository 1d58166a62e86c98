//! Typed errors of the core. Every variant names the field at fault so that the
//! doors (CLI, FMU, page) can show one clear line without knowing the core.

use thiserror::Error;

/// A value given to the core that it cannot work with.
///
/// `field` is a dotted path such as `robot.tension_min` or `pose.position.x`.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum InputError {
    /// NaN or an infinity where a finite number is needed.
    #[error("{field}: must be a finite number, got {value}")]
    NotFinite {
        /// Dotted path of the field.
        field: String,
        /// The value given.
        value: f64,
    },
    /// Zero or negative where only a positive number makes sense.
    #[error("{field}: must be positive, got {value}")]
    NotPositive {
        /// Dotted path of the field.
        field: String,
        /// The value given.
        value: f64,
    },
    /// Any other violated condition, explained in `reason`.
    #[error("{field}: {reason}")]
    Invalid {
        /// Dotted path of the field.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
}

impl InputError {
    /// The dotted path of the offending field.
    pub fn field(&self) -> &str {
        match self {
            InputError::NotFinite { field, .. }
            | InputError::NotPositive { field, .. }
            | InputError::Invalid { field, .. } => field,
        }
    }

    pub(crate) fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        InputError::Invalid {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(field: &str, value: f64) -> Result<f64, InputError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(InputError::NotFinite {
            field: field.to_string(),
            value,
        })
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(field: &str, value: f64) -> Result<f64, InputError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(InputError::NotPositive {
            field: field.to_string(),
            value,
        })
    }
}

/// Checks every component of a 3-vector, naming it `field.x`, `field.y`, `field.z`.
pub(crate) fn finite3(field: &str, value: [f64; 3]) -> Result<[f64; 3], InputError> {
    // The field name is only built for the error: this runs for every pose.
    if value[0].is_finite() && value[1].is_finite() && value[2].is_finite() {
        return Ok(value);
    }
    match ["x", "y", "z"]
        .iter()
        .zip(value)
        .find(|(_, component)| !component.is_finite())
    {
        None => Ok(value),
        Some((axis, component)) => finite(&format!("{field}.{axis}"), component).map(|_| value),
    }
}
