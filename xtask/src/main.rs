//! `cargo xtask <task>`: every build and test task of the project (the rust-analyzer
//! pattern). `cargo xtask test` is the one command CI runs.

mod bench;
mod docs;
mod fmu;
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
The parts of `test` that run beside the Rust checks, on their own: test-fmu, build-www
(test-www builds the page and runs its tests).";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let task = args.first().map(String::as_str).unwrap_or("");
    let start = Instant::now();
    let result = match task {
        "test" => test(),
        "test-fmu" => test_fmu(),
        "test-www" => test_www(),
        "build-www" => www::prepare().and_then(|()| www::build_for_tests()),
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
/// side by side: the Rust checks and the Python package here (dev profile, then the
/// wheel's), the FMU suite (release profile)
/// and the browser build (release-wasm, then the release CLI). Cargo locks each
/// profile's directory on its own, so the chains build at the same time, each
/// artefact once; where two chains need the same one (the release CLI) the second
/// waits for the first and finds it built. Each chain's installs and test runs fill
/// the time the others spend compiling. The browser tests, some of which time the
/// page, run last, when nothing of this suite compiles any more.
fn test() -> Result<(), String> {
    shell::cargo(&["fmt", "--all", "--", "--check"])?;
    let fmu = shell::Step::start("fmu", "test-fmu")?;
    let page = shell::Step::start("www", "build-www")?;
    // The Python package builds the core once more (its own profile and features):
    // it runs after the Rust checks, beside the other chains.
    let rust = rust_checks().and_then(|()| python::test());
    let page = page.finish();
    let fmu = fmu.finish();
    let www = page.and_then(|()| www::run_tests());
    let failures: Vec<String> = [rust, fmu, www].into_iter().filter_map(Result::err).collect();
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures.join("; "))
    }
}

/// clippy, rustdoc and every cargo test.
fn rust_checks() -> Result<(), String> {
    shell::cargo(&["clippy", "--workspace", "--all-targets", "--", "-D", "warnings"])?;
    shell::cargo_env(&["doc", "--workspace", "--no-deps"], &[("RUSTDOCFLAGS", "-D warnings")])?;
    shell::cargo(&["test", "--workspace"])
}

/// The FMU suite, then the README's FMU commands run as written; the README's pip
/// install runs beside the FMU build.
fn test_fmu() -> Result<(), String> {
    let install = std::thread::spawn(docs::prepare_fmu_first_steps);
    let suite = fmu::test();
    let installed = install
        .join()
        .map_err(|_| "the README's install block panicked".to_string())?;
    suite?;
    installed?;
    docs::fmu_first_steps()
}

/// What the page's tests need installed, then the page's tests.
fn test_www() -> Result<(), String> {
    www::prepare()?;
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
