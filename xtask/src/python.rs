//! The Python package: its wheel (`cargo xtask python`) and its tests.
//!
//! `build` makes the manylinux2014 abi3 wheel into `target/wheels` (maturin with
//! `--zig`, so the wheel runs on any glibc >= 2.17 and every Python >= 3.9).
//!
//! `test` installs the pinned tools into a virtual environment under
//! `target/python-venv`, installs the package from `python/` as a user would
//! (`pip install ./python`, but in the dev profile), packs the plant FMU around its
//! dev library ([`fmu::dev_plant`]) and runs the pytest suite of `tests/python` against
//! the dev CLI ([`shell::test_programs`]) and that FMU.

use std::path::PathBuf;
use std::process::Command;

use crate::fmu;
use crate::shell::{self, root, run};

/// Exact versions the Python and FMU tests and the sweep example are written against.
const PINNED: [&str; 12] = [
    "maturin==1.16.0",
    "numpy==2.4.6",
    "pandas==3.1.2",
    "pyarrow==26.0.1",
    "dask[distributed]==2026.11.0",
    // The importer of the FMU tests, and of the plant FMU stepped beside `simulate`.
    "fmpy==0.3.32",
    // The FMU tests' second importer: libcosim (Open Simulation Platform) on the FMI
    // Library, a wheel.
    "libcosimpy==0.0.6",
    "distributed==2026.11.0",
    "matplotlib==3.11.2",
    "pytest==9.2.0",
    // The FMU tests on both cores: they are the last step of the suite's longest chain.
    "pytest-xdist==3.9.0",
    "ziglang==0.17.1",
];

/// The virtual environment `target/python-venv` with [`PINNED`]: one for the Python
/// package's tests and the FMU tests (one download and install of fmpy and pytest).
pub fn venv() -> Result<PathBuf, String> {
    shell::venv("python-venv", &PINNED)
}

/// What maturin sets for the package's build when it builds against the base
/// interpreter (`MATURIN_PEP517_USE_BASE_PYTHON`, here with it): the interpreter, its
/// signature and the extension module. pyo3's build script reruns when any of them
/// changes (a known pyo3 pitfall), so with clippy and cargo test under other values
/// each run rebuilt pyo3 twice, after maturin and after clippy (about 30 CPU-s of every
/// warm run); the suite sets these for all its commands ([`crate::suite`]).
pub fn pyo3_environment() -> Result<Vec<(&'static str, String)>, String> {
    const ASK: &str = "import os, sys\n\
        print(os.path.realpath(sys.executable))\n\
        print(f'{sys.implementation.name}-{sys.version_info[0]}.{sys.version_info[1]}-{64 if sys.maxsize > 2**32 else 32}bit')";
    let answer = shell::output(Command::new("python3").args(["-c", ASK]))?;
    let mut lines = answer.lines();
    let (Some(interpreter), Some(signature)) = (lines.next(), lines.next()) else {
        return Err(format!("python3 did not name its executable and version: {answer:?}"));
    };
    Ok(vec![
        ("MATURIN_PEP517_USE_BASE_PYTHON", "1".into()),
        ("PYO3_PYTHON", interpreter.into()),
        ("PYTHON_SYS_EXECUTABLE", interpreter.into()),
        ("PYO3_ENVIRONMENT_SIGNATURE", signature.into()),
        ("PYO3_BUILD_EXTENSION_MODULE", "1".into()),
    ])
}

/// `PATH` with the environment's `bin` first (maturin finds zig and pip there).
fn path_with(python: &std::path::Path) -> String {
    let bin = python.parent().expect("bin/python").display().to_string();
    match std::env::var("PATH") {
        Ok(path) => format!("{bin}:{path}"),
        Err(_) => bin,
    }
}

/// `cargo xtask python`: the manylinux2014 wheel into `target/wheels`.
pub fn build() -> Result<(), String> {
    let python = venv()?;
    run(Command::new(&python)
        .args(["-m", "maturin", "build", "--release", "--zig"])
        .args(["--compatibility", "manylinux2014"])
        .args(["--manifest-path", "python/Cargo.toml", "--out", "target/wheels"])
        .env("PATH", path_with(&python)))
}

/// Installs `./python` into the environment and runs `tests/python`.
pub fn test() -> Result<(), String> {
    let pyo3 = pyo3_environment()?;
    let python = venv()?;
    // As a user installs it; maturin comes from the pinned environment (no download).
    run(Command::new(&python)
        .args([
            "-m",
            "pip",
            "install",
            "--quiet",
            "--no-build-isolation",
            "--force-reinstall",
            "--no-deps",
        ])
        .arg("./python")
        // The dev profile, after `cargo test` in the same directory: half the CPU of the
        // release wheel's LTO build, for a pytest run about 20 s longer (BENCHMARKS.md,
        // the test suite). `cargo xtask python` and the README's install stay release.
        .env("MATURIN_PEP517_ARGS", "--profile dev")
        .envs(pyo3)
        .env("PATH", path_with(&python)))?;
    let programs = shell::test_programs()?;
    let plants = fmu::dev_plant()?;
    run(Command::new(&python)
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider", "tests/python"])
        .env("CABLESTAB_CLI", programs.cli)
        .env(
            "CABLESTAB_PLANT_FMUS",
            std::env::join_paths(&plants).map_err(|e| e.to_string())?,
        )
        .env("CABLESTAB_ROOT", root()))
}
