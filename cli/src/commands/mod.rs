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
