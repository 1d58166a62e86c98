//! Running commands from xtask, always from the workspace root.

use std::io::{BufRead, BufReader, Read};
use std::os::unix::process::ExitStatusExt;
use std::path::PathBuf;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::thread::JoinHandle;
use std::time::Instant;

/// The workspace root (the parent of `xtask/`).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

/// Runs `command` in the workspace root and fails with its name if it fails; says
/// what it runs before, and after how long it took and the CPU time it and its
/// children used (user + system), the figures BENCHMARKS.md adds up.
pub fn run(command: &mut Command) -> Result<(), String> {
    let shown = format!("{command:?}");
    eprintln!("xtask: running {shown}");
    let start = Instant::now();
    let child = command
        .current_dir(root())
        .spawn()
        .map_err(|e| format!("{shown}: {e}"))?;
    let (status, cpu) = wait_with_cpu(child).map_err(|e| format!("{shown}: {e}"))?;
    let seconds = start.elapsed().as_secs_f64();
    if status.success() {
        eprintln!("xtask: ok in {seconds:.1} s, {cpu:.1} CPU-s: {shown}");
        Ok(())
    } else {
        Err(format!("{shown} failed ({status}) after {seconds:.1} s"))
    }
}

/// The CPU seconds (user + system) this process and every child it has waited for
/// used so far: `getrusage(2)` of itself and of its children.
pub fn cpu_so_far() -> f64 {
    [libc::RUSAGE_SELF, libc::RUSAGE_CHILDREN]
        .into_iter()
        .map(|who| {
            // SAFETY: as in wait_with_cpu; getrusage only writes into `usage`.
            let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
            // SAFETY: `usage` is a live local and `who` one of the two defined values.
            unsafe { libc::getrusage(who, &mut usage) };
            cpu_seconds(&usage)
        })
        .sum()
}

fn cpu_seconds(usage: &libc::rusage) -> f64 {
    let seconds = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    seconds(usage.ru_utime) + seconds(usage.ru_stime)
}

/// Waits for `child` and returns its status with the CPU seconds (user + system) it
/// and the descendants it waited for used: `wait4(2)`, which the standard library's
/// `Child::wait` does not expose.
fn wait_with_cpu(child: Child) -> std::io::Result<(ExitStatus, f64)> {
    let pid = libc::pid_t::try_from(child.id()).map_err(std::io::Error::other)?;
    let mut status = 0;
    // SAFETY: `rusage` is plain data that wait4 fills; a zeroed one is a valid value.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    loop {
        // SAFETY: `pid` is our own child, not yet reaped (we own `child` and never call
        // its wait); both pointers are to live locals.
        let reaped = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
        if reaped == pid {
            break;
        }
        let error = std::io::Error::last_os_error();
        if error.kind() != std::io::ErrorKind::Interrupted {
            return Err(error);
        }
    }
    Ok((ExitStatus::from_raw(status), cpu_seconds(&usage)))
}

/// Runs `command`, returning its standard output; fails with its standard error.
pub fn output(command: &mut Command) -> Result<String, String> {
    let shown = format!("{command:?}");
    eprintln!("xtask: running {shown}");
    let out = command
        .current_dir(root())
        .output()
        .map_err(|e| format!("{shown}: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "{shown} failed ({}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

pub fn cargo(args: &[&str]) -> Result<(), String> {
    cargo_env(args, &[])
}

/// The cargo that runs xtask (`CARGO`, set by `cargo run`), or the one on the PATH.
fn cargo_command() -> Command {
    Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
}

pub fn cargo_env(args: &[&str], env: &[(&str, &str)]) -> Result<(), String> {
    let mut command = cargo_command();
    command.args(args);
    for (key, value) in env {
        command.env(key, value);
    }
    run(&mut command)
}

/// The virtual environment `target/<name>` with exactly `pins` installed; returns its
/// `python`. Created on first use; pip runs again only when the pins change (the
/// marker file `cablestab-pins.txt` in it lists what was installed). Under the lock
/// `target/<name>.lock`: two chains of the suite share an environment, and the second
/// waits for the first's install.
pub fn venv(name: &str, pins: &[&str]) -> Result<PathBuf, String> {
    let lock = root().join("target").join(format!("{name}.lock"));
    std::fs::create_dir_all(root().join("target")).map_err(|e| format!("target: {e}"))?;
    crate::machine::exclusive_at(&lock, || venv_unlocked(name, pins))
}

fn venv_unlocked(name: &str, pins: &[&str]) -> Result<PathBuf, String> {
    let venv = root().join("target").join(name);
    let python = venv.join("bin/python");
    if !python.exists() {
        run(Command::new("python3").args(["-m", "venv"]).arg(&venv)).map_err(|e| {
            format!(
                "{e}: creating a virtual environment needs Python's venv module (Debian: apt-get install python3-venv)"
            )
        })?;
    }
    let marker = venv.join("cablestab-pins.txt");
    let wanted = pins.join("\n");
    if std::fs::read_to_string(&marker).ok().as_deref() != Some(wanted.as_str()) {
        // pip byte-compiles what it installs (about half its CPU): not `--no-compile`,
        // which leaves every later import to compile its modules again where
        // PYTHONDONTWRITEBYTECODE is set (it doubled the CPU of the Python tests).
        run(Command::new(&python)
            .args(["-m", "pip", "install", "--quiet"])
            .args(pins))?;
        std::fs::write(&marker, &wanted).map_err(|e| format!("{}: {e}", marker.display()))?;
    }
    Ok(python)
}

/// The programs the FMU, page and Python tests compare with: the CLI and the plant's
/// spiral feed-forward example, in the dev profile.
pub struct TestPrograms {
    /// `target/debug/cablestab`.
    pub cli: PathBuf,
    /// `target/debug/examples/spiral_lengths`.
    pub spiral_lengths: PathBuf,
}

/// The packages `cargo test` builds and tests in the dev profile: the workspace but
/// xtask's own two, whose features would change the others' (they are tested in the
/// xtask profile), and the benchmarks, whose criterion tree only `cargo bench` needs
/// (clippy checks them).
pub const TESTED_PACKAGES: [&str; 7] = [
    "--workspace",
    "--exclude",
    "xtask",
    "--exclude",
    "xtask-bindgen",
    "--exclude",
    "cablestab-bench",
];

/// Builds [`TestPrograms`] with the workspace's features and its dev-dependencies (an
/// example is among them), as `cargo test` of [`TESTED_PACKAGES`] resolves them:
/// the same artefacts, built once for the Rust checks and these tests, where a release
/// CLI cost its own dependency tree (BENCHMARKS.md, the test suite).
pub fn test_programs() -> Result<TestPrograms, String> {
    let mut args = vec!["build"];
    args.extend(TESTED_PACKAGES);
    args.extend(["--bin", "cablestab", "--example", "spiral_lengths"]);
    cargo(&args)?;
    let debug = root().join("target/debug");
    Ok(TestPrograms {
        cli: debug.join("cablestab"),
        spiral_lengths: debug.join("examples/spiral_lengths"),
    })
}

/// The shared library (cdylib) of the workspace's library `library` (its crate name) as
/// `cargo test` of [`TESTED_PACKAGES`] builds it for the tests that link it: found in
/// cargo's artefact messages of that command with `--no-run`, which after the Rust
/// checks builds nothing. A build of the library on its own would resolve other features
/// and compile the core and its dependencies once more (40 CPU-s).
pub fn tested_cdylib(library: &str) -> Result<PathBuf, String> {
    let messages = output(
        cargo_command()
            .arg("test")
            .args(TESTED_PACKAGES)
            .args(["--no-run", "--message-format=json-render-diagnostics"]),
    )?;
    let suffix = format!(
        "{}{library}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    );
    messages
        .lines()
        .filter_map(|line| serde_json::from_str::<serde_json::Value>(line).ok())
        .filter(|message| message["reason"] == "compiler-artifact" && message["target"]["name"] == library)
        .filter_map(|message| message["filenames"].as_array().cloned())
        .flatten()
        .filter_map(|file| file.as_str().map(PathBuf::from))
        .find(|file| file.file_name().is_some_and(|name| name.to_string_lossy() == suffix))
        .ok_or_else(|| format!("`cargo test --no-run` names no {suffix}"))
}

/// The result of a thread started for `what`, a panic in it as an error.
pub fn joined<T>(handle: JoinHandle<Result<T, String>>, what: &str) -> Result<T, String> {
    handle.join().map_err(|_| format!("{what} panicked"))?
}

/// An xtask task running as a child process beside this one, its output shown line by
/// line behind `[label]` so that two tasks running at once stay readable.
pub struct Step {
    label: &'static str,
    child: Child,
    /// The relays of stdout and stderr; each returns when its stream closes, that is
    /// when the child has ended.
    readers: Vec<JoinHandle<Instant>>,
    start: Instant,
}

impl Step {
    /// Starts `cargo xtask <task>` (this very executable) as a child.
    pub fn start(label: &'static str, task: &str) -> Result<Step, String> {
        let exe = std::env::current_exe().map_err(|e| format!("the xtask executable: {e}"))?;
        eprintln!("xtask: [{label}] starting `cargo xtask {task}` beside the other steps");
        let mut child = Command::new(exe)
            .arg(task)
            .current_dir(root())
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| format!("starting xtask {task}: {e}"))?;
        let stdout = child.stdout.take().map(|s| Box::new(s) as Box<dyn Read + Send>);
        let stderr = child.stderr.take().map(|s| Box::new(s) as Box<dyn Read + Send>);
        let readers = [stdout, stderr]
            .into_iter()
            .flatten()
            .map(|stream| std::thread::spawn(move || relay(label, stream)))
            .collect();
        Ok(Step {
            label,
            child,
            readers,
            start: Instant::now(),
        })
    }

    /// Waits for the step; fails if it failed.
    pub fn finish(mut self) -> Result<(), String> {
        let status = wait_with_cpu(self.child).map_err(|e| format!("[{}]: {e}", self.label));
        let ended = self
            .readers
            .drain(..)
            .filter_map(|reader| reader.join().ok())
            .max()
            .unwrap_or_else(Instant::now);
        // When it ended, not when it was waited for (after the steps beside it).
        let seconds = ended.duration_since(self.start).as_secs_f64();
        match status? {
            (status, cpu) if status.success() => {
                eprintln!("xtask: [{}] passed in {seconds:.0} s, {cpu:.0} CPU-s", self.label);
                Ok(())
            }
            (status, _) => Err(format!("[{}] failed ({status}) after {seconds:.0} s", self.label)),
        }
    }
}

/// Copies `stream` to stderr line by line behind `[label]`; returns when it closes.
fn relay(label: &str, stream: Box<dyn Read + Send>) -> Instant {
    let mut reader = BufReader::new(stream);
    let mut line = Vec::new();
    while matches!(reader.read_until(b'\n', &mut line), Ok(n) if n > 0) {
        let text = String::from_utf8_lossy(&line);
        eprintln!("[{label}] {}", text.trim_end_matches(['\n', '\r']));
        line.clear();
    }
    Instant::now()
}
