//! `cargo xtask <task>`: every build and test task of the project (the rust-analyzer
//! pattern). `cargo xtask test` is the one command CI runs.

mod bench;
mod docs;
mod fmu;
mod shell;
mod www;

use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "usage: cargo xtask <test|fmu|www|serve|bench|study>
  test   formatting, clippy, rustdoc, every test (core, CLI, documented commands, FMU with fmpy, browser)
  fmu    build target/fmu/CableRobot.fmu (FMI 2.0) and CableRobot-fmi3.fmu (FMI 3.0)
  www    build the browser calculator into target/www
  serve  build the FMUs and the page, serve the page on http://127.0.0.1:8000
  bench  criterion benchmarks of the core, then cablestab batch over 100 000 poses
  bench-batch  only the cablestab batch harness
  study  run the paper study through the CLI into target/study
The parts of `test` run on their own: test-prepare, test-fmu, test-www.";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let task = args.first().map(String::as_str).unwrap_or("");
    let start = Instant::now();
    let result = match task {
        "test" => test(),
        "test-prepare" => prepare(),
        "test-fmu" => test_fmu(),
        "test-www" => www::test(),
        "fmu" => fmu::build().map(|_| ()),
        "www" => www::build(),
        "serve" => serve(),
        "bench" => bench::run_all(),
        "bench-batch" => bench::batch(),
        "study" => study(),
        _ => {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    let seconds = start.elapsed().as_secs_f64();
    match result {
        Ok(()) => {
            eprintln!("xtask: {task} done in {seconds:.0} s");
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("xtask: {task} failed after {seconds:.0} s: {message}");
            ExitCode::FAILURE
        }
    }
}

/// The whole suite. The installs that need no compiler (npm packages, Chromium, the
/// Python environment of the documented FMU commands) run beside the Rust checks; the
/// FMU and browser suites then run side by side: their cargo builds take turns on
/// target/'s lock, and each one's Python or browser tests run while the other builds.
fn test() -> Result<(), String> {
    let prepare = shell::Step::start("prepare", "test-prepare")?;
    let rust = rust_checks();
    let prepared = prepare.finish();
    rust?;
    prepared?;
    let fmu = shell::Step::start("fmu", "test-fmu")?;
    let www = shell::Step::start("www", "test-www")?;
    let (fmu, www) = (fmu.finish(), www.finish());
    fmu.and(www)
}

/// fmt, clippy, rustdoc and every cargo test, in the order that fails fastest.
fn rust_checks() -> Result<(), String> {
    shell::cargo(&["fmt", "--all", "--", "--check"])?;
    shell::cargo(&["clippy", "--workspace", "--all-targets", "--", "-D", "warnings"])?;
    shell::cargo_env(&["doc", "--workspace", "--no-deps"], &[("RUSTDOCFLAGS", "-D warnings")])?;
    shell::cargo(&["test", "--workspace"])
}

/// What `test` installs without a compiler, so that it overlaps the builds.
fn prepare() -> Result<(), String> {
    www::prepare()?;
    docs::prepare_fmu_first_steps()
}

/// The FMU suite, then the README's FMU commands run as written.
fn test_fmu() -> Result<(), String> {
    fmu::test()?;
    docs::fmu_first_steps()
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
        "--output",
        "target/study",
    ])
}

fn serve() -> Result<(), String> {
    fmu::build()?;
    www::serve()
}
