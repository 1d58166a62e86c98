//! Options shared by several commands: the robot file and the cable model.

use std::path::{Path, PathBuf};

use cablestab::{CableModel, Robot, RobotSpec};
use clap::Args;

/// `--config`, `--model` and `--cable-stiffness`.
#[derive(Args, Debug, Clone)]
pub struct RobotArgs {
    /// Robot description, TOML or JSON by extension (default: the paper's camera robot).
    #[arg(long, value_name = "robot.toml|json")]
    pub config: Option<PathBuf>,
    /// Cable model: straight (massless, no sag) or catenary (heavy cables that sag).
    #[arg(long, default_value = "catenary", value_parser = model_parser())]
    pub model: CableModel,
    /// Axial stiffness EA of the cables, N (overrides the robot file's
    /// `cable_stiffness`; default: the file's, else inextensible).
    #[arg(long, allow_negative_numbers = true, value_name = "EA")]
    pub cable_stiffness: Option<f64>,
    /// The least dynamic index Omega_d accepted, in [0, 1) (overrides the robot file's
    /// `omega_min`; default: the file's, else 0). Omega_d = Omega_s f(v) compares the
    /// weakest cable at P with the midline (Omega_s, about 0.04 to 0.1 for the paper's
    /// robot at z = 10 m; higher is more stable) and falls with speed by
    /// f(v) = 1 - v^2/v_max^2. A pose is within the margin when Omega_d >= omega_min;
    /// choose it as a fraction of the Omega_s where the robot flies (docs/SPEC.md 14.1).
    #[arg(long, allow_negative_numbers = true, value_name = "OMEGA")]
    pub omega_min: Option<f64>,
}

/// The cable models by name; clap lists them in `--help` and in its error.
fn model_parser() -> impl clap::builder::TypedValueParser<Value = CableModel> {
    use clap::builder::TypedValueParser as _;
    clap::builder::PossibleValuesParser::new(["straight", "catenary"]).try_map(|text| text.parse::<CableModel>())
}

impl RobotArgs {
    pub fn robot(&self) -> Result<Robot, String> {
        let robot = match &self.config {
            None => Robot::default(),
            Some(path) => load_robot(path)?,
        };
        let robot = match self.cable_stiffness {
            None => robot,
            Some(ea) => Robot::new(RobotSpec {
                cable_stiffness: Some(ea),
                ..robot.spec().clone()
            })
            .map_err(|e| format!("--cable-stiffness: {e}"))?,
        };
        match self.omega_min {
            None => Ok(robot),
            Some(omega_min) => Robot::new(RobotSpec {
                omega_min,
                ..robot.spec().clone()
            })
            .map_err(|e| format!("--omega-min: {e}")),
        }
    }
}

/// The formats of a robot file, by extension.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Format {
    Toml,
    Json,
}

fn format_of(path: &Path) -> Result<Format, String> {
    let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    match extension.to_ascii_lowercase().as_str() {
        "toml" => Ok(Format::Toml),
        "json" => Ok(Format::Json),
        _ => Err(format!(
            "{}: --config takes a .toml or .json file, got {}",
            path.display(),
            if extension.is_empty() {
                "no extension".to_string()
            } else {
                format!(".{extension}")
            }
        )),
    }
}

/// Reads a robot from TOML or JSON (chosen by extension, a UTF-8 byte-order mark is
/// skipped); the message is one line naming the file, the line and column, and the
/// field in the file's words.
pub fn load_robot(path: &Path) -> Result<Robot, String> {
    let format = format_of(path)?;
    let name = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{name}: {e}"))?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    match format {
        Format::Json => serde_json::from_str(text).map_err(|e| {
            let message = e.to_string();
            let suffix = format!(" at line {} column {}", e.line(), e.column());
            let message = message.strip_suffix(&suffix).unwrap_or(&message);
            // A field check after parsing has no position (serde_json says line 0):
            // its message names the field instead.
            if e.line() == 0 {
                format!("{name}: {message}")
            } else {
                format!("{name}: line {}, column {}: {message}", e.line(), e.column())
            }
        }),
        Format::Toml => toml::from_str(text).map_err(|e| {
            let message = e.message().trim().replace('\n', " ");
            match e.span() {
                Some(span) => {
                    let (line, column) = line_and_column(text, span.start);
                    format!("{name}: line {line}, column {column}: {message}")
                }
                None => format!("{name}: {message}"),
            }
        }),
    }
}

/// The 1-based line and column (in characters) of byte `offset` of `text`.
fn line_and_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (
        before.matches('\n').count() + 1,
        before[line_start..].chars().count() + 1,
    )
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column_count_from_one() {
        assert_eq!(line_and_column("ab\ncd", 0), (1, 1));
        assert_eq!(line_and_column("ab\ncd", 4), (2, 2));
        assert_eq!(line_and_column("é\nx", 4), (2, 2));
    }

    #[test]
    fn only_toml_and_json_are_robot_files() {
        assert_eq!(format_of(Path::new("a/robot.TOML")), Ok(Format::Toml));
        assert_eq!(format_of(Path::new("robot.json")), Ok(Format::Json));
        let yaml = format_of(Path::new("robot.yaml")).unwrap_err();
        assert!(yaml.contains(".toml or .json") && yaml.contains(".yaml"), "{yaml}");
        assert!(format_of(Path::new("robot")).unwrap_err().contains("no extension"));
    }
}
