//! Options shared by several commands: the robot file and the cable model.

use std::path::{Path, PathBuf};

use cablestab::{CableModel, Robot};
use clap::Args;

/// `--config` and `--model`.
#[derive(Args, Debug, Clone)]
pub struct RobotArgs {
    /// Robot description, TOML or JSON by extension (default: the paper's camera robot).
    #[arg(long, value_name = "robot.toml|json")]
    pub config: Option<PathBuf>,
    /// Cable model.
    #[arg(long, default_value = "catenary", value_parser = parse_model)]
    pub model: CableModel,
}

fn parse_model(text: &str) -> Result<CableModel, String> {
    text.parse().map_err(|e: cablestab::InputError| e.to_string())
}

impl RobotArgs {
    pub fn robot(&self) -> Result<Robot, String> {
        match &self.config {
            None => Ok(Robot::default()),
            Some(path) => load_robot(path),
        }
    }
}

/// Reads a robot from TOML or JSON; the message names the file and the line or field.
pub fn load_robot(path: &Path) -> Result<Robot, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let is_json = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
    if is_json {
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
    } else {
        toml::from_str(&text).map_err(|e| format!("{}: {}", path.display(), e.to_string().trim().replace('\n', " ")))
    }
}

/// The spiral's free parameters on the command line (the rest are the paper's).
#[derive(Args, Debug, Clone)]
pub struct SpiralArgs {
    /// Vertical acceleration a of the spiral, m/s^2.
    #[arg(long, default_value_t = -0.2, allow_negative_numbers = true)]
    pub accel: f64,
    /// Duration, s.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub duration: f64,
    /// Samples including both ends.
    #[arg(long, default_value_t = 1001)]
    pub samples: usize,
}

impl SpiralArgs {
    /// The paper's spiral with this acceleration.
    pub fn spiral(&self) -> cablestab::trajectory::Spiral {
        cablestab::trajectory::Spiral {
            acceleration: self.accel,
            ..Default::default()
        }
    }
}

/// Writes `text` to `dir/name`, creating `dir`.
pub fn write_file(dir: &Path, name: &str, text: &str) -> Result<PathBuf, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let path = dir.join(name);
    std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(path)
}

/// Serialises for `--json`.
pub fn to_json<T: serde::Serialize>(value: &T) -> Result<String, String> {
    serde_json::to_string_pretty(value).map_err(|e| format!("JSON output: {e}"))
}
