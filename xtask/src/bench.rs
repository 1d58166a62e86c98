//! `cargo xtask bench`: the criterion benchmarks of the core (with the floor that
//! BENCHMARKS.md divides by) and of the FMU step, then a harness that times
//! `cablestab batch` over 100 000 poses and prints the median of five runs.

use std::process::Command;
use std::time::Instant;

use crate::shell::{cargo, root, run};

const POSES: usize = 100_000;
const RUNS: usize = 5;

pub fn run_all() -> Result<(), String> {
    cargo(&["bench", "-p", "cablestab-bench"])?;
    batch()
}

/// Median wall time of `cablestab batch` over the paper's spiral sampled 100 000 times.
pub fn batch() -> Result<(), String> {
    cargo(&["build", "--release", "-p", "cablestab-cli"])?;
    let dir = root().join("target/bench");
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let binary = root().join("target/release/cablestab");
    let poses = dir.join("poses-100k.csv");
    let samples = POSES.to_string();
    run(Command::new(&binary)
        .args(["spiral", "--samples", &samples, "--output"])
        .arg(&poses))?;
    for model in ["straight", "catenary"] {
        let mut times = Vec::with_capacity(RUNS);
        for _ in 0..RUNS {
            let start = Instant::now();
            let status = Command::new(&binary)
                .args(["batch", "--model", model, "--input"])
                .arg(&poses)
                .arg("--output")
                .arg(dir.join("results-100k.csv"))
                .stdout(std::process::Stdio::null())
                .status()
                .map_err(|e| e.to_string())?;
            if !status.success() {
                return Err(format!("cablestab batch failed ({status})"));
            }
            times.push(start.elapsed().as_secs_f64());
        }
        times.sort_by(f64::total_cmp);
        println!(
            "cablestab batch, {POSES} poses, {model} cables: median {:.3} s (min {:.3} s, max {:.3} s, {RUNS} runs)",
            times[RUNS / 2],
            times[0],
            times[RUNS - 1]
        );
    }
    Ok(())
}
