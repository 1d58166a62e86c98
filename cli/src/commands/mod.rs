//! One module per command.

pub mod batch;
pub mod cable;
pub mod forward;
pub mod gra;
pub mod map;
pub mod plan;
pub mod pose;
pub mod spiral;
pub mod study;

/// `--fex --fey --fez`: the external force on the end-effector, N (base frame, z up).
#[derive(clap::Args)]
pub struct ExternalForceArgs {
    #[arg(
        long,
        default_value_t = 0.0,
        allow_negative_numbers = true,
        help = "External force x, N"
    )]
    fex: f64,
    #[arg(
        long,
        default_value_t = 0.0,
        allow_negative_numbers = true,
        help = "External force y, N"
    )]
    fey: f64,
    #[arg(
        long,
        default_value_t = 0.0,
        allow_negative_numbers = true,
        help = "External force z, N"
    )]
    fez: f64,
}

impl ExternalForceArgs {
    /// `[fex, fey, fez]`.
    pub fn vector(&self) -> [f64; 3] {
        [self.fex, self.fey, self.fez]
    }
}

/// `--direction`, `--accel-along`, `--curvature`: the path through a pose whose speed
/// limit is asked (docs/SPEC.md section 14.2).
#[derive(clap::Args)]
pub struct PathArgs {
    /// Direction of motion ux,uy,uz (any non-zero vector): print the speed limit v*
    /// along it, the largest speed with every speed up to it feasible, stable,
    /// Omega_d >= omega_min and <= v_max, and what binds above it.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_name = "UX,UY,UZ")]
    direction: Option<Vec<f64>>,
    /// Tangential acceleration along the direction, m/s^2 (with --direction).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, requires = "direction")]
    accel_along: f64,
    /// Curvature vector of the path kx,ky,kz, 1/m, towards the centre of the turn (1/radius
    /// in length): adds the centripetal acceleration v^2 kappa (with --direction).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        requires = "direction",
        value_name = "KX,KY,KZ"
    )]
    curvature: Option<Vec<f64>>,
}

impl PathArgs {
    /// The motion, when a direction was given.
    pub fn motion(&self, external_force: [f64; 3]) -> Result<Option<cablestab::speed_limit::Motion>, String> {
        let Some(direction) = &self.direction else {
            return Ok(None);
        };
        let curvature = match &self.curvature {
            Some(k) => three("--curvature", "kx,ky,kz", k)?,
            None => [0.0; 3],
        };
        Ok(Some(cablestab::speed_limit::Motion {
            direction: three("--direction", "ux,uy,uz", direction)?,
            acceleration: self.accel_along,
            curvature,
            external_force,
        }))
    }
}

/// Three comma-separated numbers.
pub fn three(flag: &str, form: &str, values: &[f64]) -> Result<[f64; 3], String> {
    <[f64; 3]>::try_from(values).map_err(|_| format!("{flag}: expected {form}, got {} numbers", values.len()))
}

/// A speed-limit error in the user's words: the flag of the field at fault.
pub fn speed_limit_message(error: &cablestab::speed_limit::SpeedLimitError) -> String {
    use cablestab::speed_limit::SpeedLimitError;
    let SpeedLimitError::Input(e) = error else {
        return error.to_string();
    };
    let field = e.field();
    let flag = ["direction", "accel_along", "curvature"]
        .into_iter()
        .find(|f| field.starts_with(f))
        .map(|f| f.replace('_', "-"));
    match flag {
        Some(flag) => format!("--{flag}: {e}"),
        None => e.to_string(),
    }
}

/// One line: v* and what binds.
pub fn speed_limit_line(limit: &cablestab::speed_limit::SpeedLimit) -> String {
    if limit.admissible_at_rest {
        format!("speed limit {:.4} m/s (binding: {})", limit.speed, limit.binding)
    } else {
        format!("speed limit 0 m/s: not admissible even at rest ({})", limit.binding)
    }
}
