//! `cargo xtask <task>`: every build and test task of the project (the rust-analyzer
//! pattern). `cargo xtask test` is the one command CI runs.

mod bench;
mod docs;
mod fmu;
mod machine;
mod python;
mod shell;
mod www;

use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "usage: cargo xtask <test|fmu|www|serve|bench|study>
  test   formatting, clippy, rustdoc, every test (core, CLI, documented commands, FMU with fmpy, browser)
  fmu    build target/fmu/CableRobot.fmu, CableRobotPlant.fmu (FMI 2.0) and their -fmi3.fmu (FMI 3.0)
  www    build the browser calculator into target/www
  python build the Python wheel (manylinux2014, abi3) into target/wheels
  serve  build the FMUs and the page, serve the page on http://127.0.0.1:8000
  bench  criterion benchmarks of the core, then cablestab batch over 100 000 poses
  bench-batch  only the cablestab batch harness
  study  run the paper study through the CLI into target/study
The parts of `test` that run beside the Rust checks, on their own: test-fmu, test-www
(build-www only builds what the page's tests need).";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let task = args.first().map(String::as_str).unwrap_or("");
    let start = Instant::now();
    let result = match task {
        "test" => test(),
        "test-fmu" => test_fmu(),
        "test-www" => test_www(),
        "build-www" => www::build_for_tests().map(|_| ()),
        "fmu" => fmu::build().map(|_| ()),
        "www" => www::build(),
        "python" => python::build(),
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

/// The whole suite. After the formatting check (the fastest to fail) three chains run
/// side by side: the Rust checks and the Python package here (dev profile), the FMU
/// suite (the release cross builds) and the browser's (release-wasm, the release CLI,
/// then the page's tests, which record their times but assert none). Cargo locks each
/// profile's directory on its own, so the chains build at the same time, each
/// artefact once; where two chains need the same one (the release CLI) the second
/// waits for the first and finds it built. Each chain's installs and test runs fill
/// the time the others spend compiling.
fn test() -> Result<(), String> {
    shell::cargo(&["fmt", "--all", "--", "--check"])?;
    let fmu = shell::Step::start("fmu", "test-fmu")?;
    let www = shell::Step::start("www", "test-www")?;
    // The Python package builds the core once more (its own features), in the dev
    // profile after the Rust checks; its environment downloads beside them.
    let python_env = std::thread::spawn(python::venv);
    let rust = rust_checks();
    let python_env = shell::joined(python_env, "the Python environment's install");
    let rust = rust.and(python_env).and_then(|_| python::test());
    let www = www.finish();
    let fmu = fmu.finish();
    let failures: Vec<String> = [rust, fmu, www].into_iter().filter_map(Result::err).collect();
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures.join("; "))
    }
}

/// clippy, rustdoc and every cargo test. xtask's own tests run in its profile (the
/// alias's), where its dependencies are already built with its features; the rest of
/// the workspace in the dev profile without xtask, whose features would change them.
fn rust_checks() -> Result<(), String> {
    shell::cargo(&["clippy", "--workspace", "--all-targets", "--", "-D", "warnings"])?;
    shell::cargo_env(&["doc", "--workspace", "--no-deps"], &[("RUSTDOCFLAGS", "-D warnings")])?;
    shell::cargo(&[
        "test",
        "--workspace",
        "--exclude",
        "xtask",
        "--exclude",
        "xtask-bindgen",
    ])?;
    shell::cargo(&["test", "-p", "xtask", "--profile", "xtask"])
}

/// The FMU suite, then the README's FMU commands run as written; the README's pip
/// install runs beside the FMU build.
fn test_fmu() -> Result<(), String> {
    let install = std::thread::spawn(docs::prepare_fmu_first_steps);
    let suite = fmu::test();
    let installed = shell::joined(install, "the README's install block");
    suite?;
    installed?;
    docs::fmu_first_steps()
}

/// What the page's tests need installed, then the page's tests.
fn test_www() -> Result<(), String> {
    www::test()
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
