//! The README's FMU first steps, run as written.
//!
//! The shell blocks of README.md that follow a `<!-- xtask-test: NAME -->` comment
//! are run with bash from the workspace root: `fmu-install` (the virtual environment
//! and the pinned pip packages, run by `prepare_fmu_first_steps` beside the builds),
//! then `fmu-run` in that environment (build, validate, simulate to a CSV, plot to a
//! PNG), after which the files it names are checked. The `$ cablestab` examples are
//! checked by trycmd instead (`cli/tests/docs.rs`).

use std::path::Path;
use std::process::Command;

use crate::fmu;
use crate::shell::{root, run};

const README: &str = "README.md";
/// Where the README's install block puts the environment; the run block uses it.
const VENV_ACTIVATE: &str = ".venv/bin/activate";
const RESULT_CSV: &str = "target/spiral.csv";
const PLOT_PNG: &str = "target/spiral.png";

/// The README's install block: the virtual environment with fmpy and matplotlib.
pub fn prepare_fmu_first_steps() -> Result<(), String> {
    run_block("fmu-install", "")
}

/// The README's run block in that environment, then its outputs checked.
pub fn fmu_first_steps() -> Result<(), String> {
    for stale in [RESULT_CSV, PLOT_PNG] {
        let _ = std::fs::remove_file(root().join(stale));
    }
    run_block("fmu-run", &format!(". {VENV_ACTIVATE}\n"))?;
    check_result_csv(&root().join(RESULT_CSV))?;
    check_png(&root().join(PLOT_PNG))
}

/// Runs the README block `name` with bash (stopping at the first failing line).
fn run_block(name: &str, preamble: &str) -> Result<(), String> {
    let readme = std::fs::read_to_string(root().join(README)).map_err(|e| format!("{README}: {e}"))?;
    let block = tested_block(&readme, name)?;
    eprintln!("xtask: running the {README} block `{name}`:\n{block}");
    // `cargo xtask fmu` in the block packs the binaries the FMU suite has just built
    // and tested, instead of building the shipped profile for five platforms again.
    run(Command::new("bash")
        .args(["-euo", "pipefail", "-c"])
        .arg(format!("{preamble}{block}"))
        .env(fmu::PROFILE_VARIABLE, fmu::TESTED))
    .map_err(|e| format!("{README} block `{name}`: {e}"))
}

/// The body of the first fenced code block after `<!-- xtask-test: name -->`.
fn tested_block(markdown: &str, name: &str) -> Result<String, String> {
    let marker = format!("<!-- xtask-test: {name} -->");
    let after = markdown
        .split_once(&marker)
        .map(|(_, rest)| rest)
        .ok_or_else(|| format!("{README} has no {marker}"))?;
    let mut lines = after.lines().skip_while(|l| !l.starts_with("```"));
    lines
        .next()
        .ok_or_else(|| format!("{README}: no code block after {marker}"))?;
    let body: Vec<&str> = lines.take_while(|l| !l.starts_with("```")).collect();
    if body.is_empty() {
        return Err(format!("{README}: the block after {marker} is empty"));
    }
    Ok(body.join("\n") + "\n")
}

/// fmpy's result: a header with time and the four tensions, rows of positive tensions
/// over the whole 10 s of the default spiral.
fn check_result_csv(path: &Path) -> Result<(), String> {
    let shown = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{shown}: {e}"))?;
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap_or("")
        .split(',')
        .map(|h| h.trim().trim_matches('"').to_string())
        .collect();
    if header != ["time", "T1", "T2", "T3", "T4"] {
        return Err(format!("{shown}: header {header:?}, expected time,T1,T2,T3,T4"));
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|line| line.split(',').map(|v| v.trim().parse::<f64>()).collect())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("{shown}: {e}"))?;
    let last_time = rows.last().map_or(0.0, |r| r[0]);
    if rows.len() < 10 || (last_time - 10.0).abs() > 1e-9 {
        return Err(format!(
            "{shown}: {} rows up to t = {last_time}, expected 0..10 s",
            rows.len()
        ));
    }
    if let Some(row) = rows
        .iter()
        .find(|r| r[1..].iter().any(|t| !(t.is_finite() && *t > 0.0)))
    {
        return Err(format!("{shown}: a tension is not positive: {row:?}"));
    }
    Ok(())
}

fn check_png(path: &Path) -> Result<(), String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    if !bytes.starts_with(b"\x89PNG\r\n\x1a\n") || bytes.len() < 10_000 {
        return Err(format!("{}: not a plot ({} bytes)", path.display(), bytes.len()));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_readme_has_both_fmu_blocks() {
        let readme = std::fs::read_to_string(root().join(README)).unwrap();
        let install = tested_block(&readme, "fmu-install").unwrap();
        assert!(install.contains("pip install fmpy=="), "{install}");
        let run = tested_block(&readme, "fmu-run").unwrap();
        assert!(run.contains(RESULT_CSV) && run.contains(PLOT_PNG), "{run}");
    }

    #[test]
    fn a_block_is_found_after_its_marker() {
        let text = "a\n<!-- xtask-test: x -->\n\n```sh\necho 1\necho 2\n```\n```sh\nno\n```\n";
        assert_eq!(tested_block(text, "x").unwrap(), "echo 1\necho 2\n");
        assert!(tested_block(text, "y").is_err());
    }
}
