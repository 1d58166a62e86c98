//! `cargo xtask test`, the whole suite, and `cargo xtask test-fmu`, the FMU chain it
//! runs beside the Rust checks.

use crate::cli::Task;
use crate::{docs, fmu, python, shell};

/// The whole suite. After the formatting check (the fastest to fail) three chains run
/// side by side: the Rust checks and the Python package here (dev profile), the FMU
/// suite (the release cross builds) and the browser's (release-wasm, the release CLI,
/// then the page's tests, which record their times but assert none). Cargo locks each
/// profile's directory on its own, so the chains build at the same time, each
/// artefact once; where two chains need the same one (the release CLI) the second
/// waits for the first and finds it built. Each chain's installs and test runs fill
/// the time the others spend compiling.
pub fn test() -> Result<(), String> {
    // Every build of the suite from scratch, as on a new machine: incremental
    // compilation's saved state cost a quarter more CPU for the workspace's crates
    // (`cargo test --no-run`: 112 against 85 CPU-s) and about 1 GB of disk, and a run with
    // nothing changed compiles nothing either way (BENCHMARKS.md, the test suite). The
    // chains inherit it; a developer's own `cargo test` keeps its incremental builds.
    std::env::set_var("CARGO_INCREMENTAL", "0");
    // Set before any thread starts: the chains and every command inherit them.
    for (name, value) in python::pyo3_environment()? {
        std::env::set_var(name, value);
    }
    shell::cargo(&["fmt", "--all", "--", "--check"])?;
    let fmu = shell::Step::start("fmu", &Task::TestFmu.name())?;
    let www = shell::Step::start("www", &Task::TestWww.name())?;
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

/// The dev CLI, clippy, rustdoc and every cargo test. xtask's own tests run in its profile (the
/// alias's), where its dependencies are already built with its features; the rest of
/// the workspace in the dev profile without xtask, whose features would change them.
fn rust_checks() -> Result<(), String> {
    // First the dev CLI the page's and the FMUs' tests compare with (the tests below need
    // it too): with nothing changed those chains then wait a moment for cargo's lock on
    // target/debug, not for clippy (9 s of the page's chain, the longest when warm).
    shell::test_programs()?;
    shell::cargo(&["clippy", "--workspace", "--all-targets", "--", "-D", "warnings"])?;
    shell::cargo_env(&["doc", "--workspace", "--no-deps"], &[("RUSTDOCFLAGS", "-D warnings")])?;
    let mut test = vec!["test"];
    test.extend(shell::TESTED_PACKAGES);
    shell::cargo(&test)?;
    shell::cargo(&["test", "-p", "xtask", "--profile", "xtask"])
}

/// The FMU suite, then the README's FMU commands run as written; the README's pip
/// install runs beside the FMU build.
pub fn test_fmu() -> Result<(), String> {
    let install = std::thread::spawn(docs::prepare_fmu_first_steps);
    let suite = fmu::test();
    let installed = shell::joined(install, "the README's install block");
    suite?;
    installed?;
    docs::fmu_first_steps()
}
