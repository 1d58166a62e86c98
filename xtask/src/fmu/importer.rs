//! The second importer of the FMU tests (issue 8): the `fmi` crate (rust-fmi) loads
//! both FMUs in the small program of `tests/rust-fmi`, steps the built-in spiral in
//! Co-Simulation, and its outputs are compared with `cablestab batch` on the same
//! spiral. The `fmi` crate generates its FMI bindings with bindgen, which needs
//! libclang (Debian's libclang-dev, installed when missing).

use std::path::{Path, PathBuf};
use std::process::Command;

use cablestab_fmu::variables::by_name;

use crate::machine;
use crate::shell::{output, root, run};

/// The outputs compared, as the CLI's batch columns name them.
const OUTPUTS: [&str; 10] = ["T1", "T2", "T3", "T4", "H1", "L1", "sag1", "omega_s", "f_v", "omega_d"];
/// Steps of 0.01 s over the default experiment, 0..10 s.
const STEPS: usize = 1000;
const STEP_SIZE: f64 = 0.01;
/// The agreement of the fmpy tests (tests/fmu/conftest.py): warm starts along the
/// trajectory may move the last bits of the catenary solution.
const RELATIVE: f64 = 1e-9;

fn has_libclang() -> bool {
    std::fs::read_dir("/usr/lib")
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with("llvm-"))
        .any(|e| e.path().join("lib/libclang.so").exists())
}

/// Builds the importer program (its own workspace, its own target folder, so it can
/// build beside the FMU builds: when the other chains of `cargo xtask test` end, their
/// last LTO links leave a core free), installing Debian's libclang-dev when missing
/// (the fmi crate's bindgen needs it); returns the program.
pub fn build() -> Result<PathBuf, String> {
    if !has_libclang() {
        machine::apt_install(&[("/nonexistent/libclang", "libclang-dev")], false)?;
    }
    let target = root().join("target/rust-fmi");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    run(Command::new(cargo)
        .args(["build", "--locked", "--manifest-path", "tests/rust-fmi/Cargo.toml"])
        .env("CARGO_TARGET_DIR", &target))?;
    Ok(target.join("debug/rust-fmi-import"))
}

/// Reads numbers separated by `separator`, skipping `header` lines.
fn table(text: &str, separator: char, header: usize) -> Result<Vec<Vec<f64>>, String> {
    text.lines()
        .skip(header)
        .map(|l| {
            l.split(separator)
                .map(|w| w.trim().parse::<f64>().map_err(|e| format!("{w}: {e}")))
                .collect()
        })
        .collect()
}

/// The CLI on the paper's spiral: one row per sample (t = 0, 0.01, .., 10), the
/// columns of [`OUTPUTS`].
fn cli_spiral(cli: &Path) -> Result<Vec<Vec<f64>>, String> {
    let dir = root().join("target/rust-fmi");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let (poses, results) = (dir.join("spiral.csv"), dir.join("spiral-results.csv"));
    run(Command::new(cli).arg("spiral").arg("--output").arg(&poses))?;
    run(Command::new(cli)
        .args(["batch", "--model", "catenary", "--input"])
        .arg(&poses)
        .arg("--output")
        .arg(&results))?;
    let text = std::fs::read_to_string(&results).map_err(|e| format!("{}: {e}", results.display()))?;
    let header: Vec<&str> = text.lines().next().unwrap_or_default().split(',').collect();
    let columns: Vec<usize> = OUTPUTS
        .iter()
        .map(|name| {
            header
                .iter()
                .position(|h| h == name)
                .ok_or_else(|| format!("cablestab batch has no column {name}"))
        })
        .collect::<Result<_, _>>()?;
    // Only the compared columns: others may be text (the reason) or empty.
    text.lines()
        .skip(1)
        .map(|line| {
            let fields: Vec<&str> = line.split(',').collect();
            columns
                .iter()
                .map(|&c| {
                    let field = fields.get(c).copied().unwrap_or_default();
                    field
                        .trim()
                        .parse::<f64>()
                        .map_err(|e| format!("cablestab batch: {field:?}: {e}"))
                })
                .collect()
        })
        .collect()
}

/// Loads each FMU with `importer` ([`build`]), steps the spiral and compares with the CLI.
pub fn test(importer: &Path, fmus: &[PathBuf], cli: &Path) -> Result<(), String> {
    let expected = cli_spiral(cli)?;
    if expected.len() != STEPS + 1 {
        return Err(format!(
            "cablestab spiral gave {} samples, expected {}",
            expected.len(),
            STEPS + 1
        ));
    }
    let vrs: Vec<String> = OUTPUTS
        .iter()
        .map(|n| by_name(n).expect("an output of the table").vr.to_string())
        .collect();
    for fmu in fmus {
        let text = output(
            Command::new(importer)
                .arg(fmu)
                .args([STEPS.to_string(), STEP_SIZE.to_string()])
                .args(&vrs),
        )?;
        let rows = table(&text, ' ', 0)?;
        if rows.len() != STEPS {
            return Err(format!(
                "rust-fmi on {}: {} steps, expected {STEPS}",
                fmu.display(),
                rows.len()
            ));
        }
        let mut largest = 0.0f64;
        for (k, (got, want)) in rows.iter().zip(&expected[1..]).enumerate() {
            for (i, (a, b)) in got[1..].iter().zip(want).enumerate() {
                let difference = (a - b).abs() / a.abs().max(b.abs()).max(1e-12);
                largest = largest.max(difference);
                if difference > RELATIVE {
                    return Err(format!(
                        "rust-fmi on {}: step {k}, {}: FMU {a:e}, CLI {b:e}",
                        fmu.display(),
                        OUTPUTS[i]
                    ));
                }
            }
        }
        eprintln!(
            "xtask: rust-fmi on {}: {STEPS} Co-Simulation steps agree with the CLI (largest relative difference {largest:.1e})",
            fmu.display()
        );
    }
    Ok(())
}
