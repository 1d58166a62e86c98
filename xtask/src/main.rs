//! `cargo xtask <task>`: every build and test task of the project (the rust-analyzer
//! pattern). `cargo xtask test` is the one command CI runs.

mod bench;
mod fmu;
mod python;
mod shell;
mod www;

use std::process::ExitCode;

const USAGE: &str = "usage: cargo xtask <test|fmu|www|serve|bench|study>
  test   formatting, clippy, rustdoc, every test (core, CLI, FMU with fmpy, browser)
  fmu    build target/fmu/CableRobot.fmu (FMI 2.0) and CableRobot-fmi3.fmu (FMI 3.0)
  www    build the browser calculator into target/www
  python build the Python wheel (manylinux2014, abi3) into target/wheels
  serve  build the FMUs and the page, serve the page on http://127.0.0.1:8000
  bench  criterion benchmarks of the core, then cablestab batch over 100 000 poses
  bench-batch  only the cablestab batch harness
  study  run the paper study through the CLI into target/study";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("test") => test(),
        Some("fmu") => fmu::build().map(|_| ()),
        Some("www") => www::build(),
        Some("python") => python::build(),
        Some("serve") => serve(),
        Some("bench") => bench::run_all(),
        Some("bench-batch") => bench::batch(),
        Some("study") => study(),
        _ => {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("xtask: {message}");
            ExitCode::FAILURE
        }
    }
}

/// The whole suite, in the order that fails fastest.
fn test() -> Result<(), String> {
    shell::cargo(&["fmt", "--all", "--", "--check"])?;
    shell::cargo(&["clippy", "--workspace", "--all-targets", "--", "-D", "warnings"])?;
    shell::cargo_env(&["doc", "--workspace", "--no-deps"], &[("RUSTDOCFLAGS", "-D warnings")])?;
    shell::cargo(&["test", "--workspace"])?;
    fmu::test()?;
    www::test()?;
    python::test()?;
    Ok(())
}

/// The paper study through the CLI (what `serve` ran before the page existed).
fn study() -> Result<(), String> {
    shell::cargo(&[
        "run",
        "--release",
        "-p",
        "cablestab-cli",
        "--",
        "study",
        "paper",
        "--out",
        "target/study",
    ])
}

fn serve() -> Result<(), String> {
    fmu::build()?;
    www::serve()
}
