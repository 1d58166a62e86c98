//! Installs onto the machine (Debian packages, Rust targets), one at a time.
//!
//! The chains of `cargo xtask test` are processes of their own that install beside
//! each other. Two `apt-get` runs at once fail on apt's locks: `DPkg::Lock::Timeout`
//! waits for dpkg's lock, but `apt-get update` takes `/var/lib/apt/lists/lock`
//! without waiting and exits with 100. Two `rustup target add` at once race on the
//! same toolchain folder. So every install here runs under one machine-wide file
//! lock per installer ([`exclusive`]), checks again under the lock what is still
//! missing (the other chain may have installed it meanwhile), and retries a bounded
//! number of times when a process outside xtask (unattended-upgrades, a user's
//! apt-get) holds apt's locks.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use crate::shell::run;

/// Runs `task` while holding the machine-wide lock `name` (a file in the temporary
/// folder, locked with `flock`; the lock goes with the file handle, also when the
/// process dies). Blocks until every other holder, in any process, has finished.
pub fn exclusive<T>(name: &str, task: impl FnOnce() -> Result<T, String>) -> Result<T, String> {
    exclusive_at(&lock_file(name), task)
}

/// Runs `task` while holding the lock of the file `path` (created if missing), as
/// [`exclusive`] does.
pub fn exclusive_at<T>(path: &Path, task: impl FnOnce() -> Result<T, String>) -> Result<T, String> {
    let file = File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    file.lock().map_err(|e| format!("locking {}: {e}", path.display()))?;
    let result = task();
    drop(file);
    result
}

fn lock_file(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("cablestab-xtask-{name}.lock"))
}

/// A Debian package and a file it installs, by which xtask sees that it is there.
pub type Wanted<'a> = (&'a str, &'a str);

/// Installs the packages of `wanted` whose file is missing, with apt-get, without the
/// packages they only recommend (Chromium's recommendations came to 96 packages and
/// 433 MB: printing, Samba, Perl, avahi; none needed headless). See [`install_with`].
pub fn apt_install(wanted: &[Wanted]) -> Result<(), String> {
    install_with(Path::new("apt-get"), wanted)
}

/// Installs the missing packages of `wanted` with `apt_get` (a program taking apt-get's
/// arguments), under the lock `apt`: one `update` then one `install` of the packages
/// still missing once the lock is held (none: no apt-get at all). A run that exits with
/// 100, apt's code for a lock held by another process, is tried again, a few times.
pub fn install_with(apt_get: &Path, wanted: &[Wanted]) -> Result<(), String> {
    if missing(wanted).is_empty() {
        return Ok(());
    }
    exclusive("apt", || {
        let packages = missing(wanted);
        if packages.is_empty() {
            eprintln!("xtask: Debian packages already installed by another step");
            return Ok(());
        }
        eprintln!("xtask: installing Debian's {}", packages.join(" "));
        let wait_for_lock = ["-o", "DPkg::Lock::Timeout=600"];
        retry_on_lock(|| run(Command::new(apt_get).args(wait_for_lock).arg("update")))?;
        retry_on_lock(|| {
            let mut install = Command::new(apt_get);
            install
                .args(wait_for_lock)
                .args(["install", "-y", "--no-install-recommends"]);
            run(install.args(&packages).env("DEBIAN_FRONTEND", "noninteractive"))
        })
    })
}

/// The packages of `wanted` whose file is missing.
pub fn missing<'a>(wanted: &[Wanted<'a>]) -> Vec<&'a str> {
    let mut packages: Vec<&str> = wanted
        .iter()
        .filter(|(file, _)| !Path::new(file).exists())
        .map(|&(_, package)| package)
        .collect();
    packages.dedup();
    packages
}

/// How often an apt-get run that found apt's lock held is tried, and the pause between.
const LOCK_TRIES: u32 = 20;
const LOCK_PAUSE: Duration = Duration::from_secs(15);

/// `attempt` until it succeeds, fails for another reason than apt's lock (exit status
/// 100), or has found the lock held [`LOCK_TRIES`] times.
fn retry_on_lock(mut attempt: impl FnMut() -> Result<(), String>) -> Result<(), String> {
    let mut tries = 1;
    loop {
        match attempt() {
            Err(e) if e.contains("exit status: 100") && tries < LOCK_TRIES => {
                eprintln!("xtask: apt-get found a lock held ({e}); trying again in {LOCK_PAUSE:?}");
                std::thread::sleep(LOCK_PAUSE);
                tries += 1;
            }
            other => return other,
        }
    }
}

/// Adds the Rust `targets` that are not installed, in one `rustup target add`, under the
/// lock `rustup`; returns the error of that run, if any.
pub fn rustup_add(targets: &[&str]) -> Result<(), String> {
    if rustup_missing(targets).is_empty() {
        return Ok(());
    }
    exclusive("rustup", || {
        let missing = rustup_missing(targets);
        if missing.is_empty() {
            return Ok(());
        }
        run(Command::new("rustup").args(["target", "add"]).args(&missing))
    })
}

/// The `targets` that rustup does not list as installed.
pub fn rustup_missing<'a>(targets: &[&'a str]) -> Vec<&'a str> {
    let listed = Command::new("rustup").args(["target", "list", "--installed"]).output();
    let text = listed
        .map(|o| String::from_utf8_lossy(&o.stdout).into_owned())
        .unwrap_or_default();
    targets
        .iter()
        .filter(|t| !text.lines().any(|l| l.trim() == **t))
        .copied()
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::fs::PermissionsExt;

    /// A stand-in for apt-get that behaves as apt's lists lock does: it takes the lock
    /// with `mkdir` (atomic) and exits with 100 at once when another run holds it; an
    /// `install` creates the files the test waits for and counts itself.
    fn fake_apt_get(dir: &Path) -> PathBuf {
        let script = dir.join("apt-get");
        let text = format!(
            "#!/bin/sh\n\
             mkdir {d}/lists.lock 2>/dev/null || exit 100\n\
             case \" $* \" in *' install '*) for p in \"$@\"; do touch {d}/installed-$p; done; echo x >> {d}/installs;; esac\n\
             sleep 0.3\n\
             rmdir {d}/lists.lock\n",
            d = dir.display()
        );
        std::fs::write(&script, text).unwrap();
        std::fs::set_permissions(&script, std::fs::Permissions::from_mode(0o755)).unwrap();
        script
    }

    #[test]
    fn two_chains_installing_at_once_both_succeed_and_install_once() {
        let dir = std::env::temp_dir().join(format!("cablestab-apt-test-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let apt_get = fake_apt_get(&dir);
        let file = dir.join("installed-tool").display().to_string();
        let chains: Vec<_> = (0..2)
            .map(|_| {
                let (apt_get, file) = (apt_get.clone(), file.clone());
                std::thread::spawn(move || install_with(&apt_get, &[(file.as_str(), "tool")]))
            })
            .collect();
        for chain in chains {
            assert_eq!(chain.join().unwrap(), Ok(()));
        }
        assert!(Path::new(&file).exists());
        let installs = std::fs::read_to_string(dir.join("installs")).unwrap();
        assert_eq!(
            installs.lines().count(),
            1,
            "the second chain found the package installed"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn nothing_missing_runs_no_apt_get() {
        let wanted = [("/", "root-folder")];
        assert!(missing(&wanted).is_empty());
        assert_eq!(install_with(Path::new("/nonexistent/apt-get"), &wanted), Ok(()));
    }

    #[test]
    fn a_failure_other_than_the_lock_is_not_retried() {
        let mut calls = 0;
        let result = retry_on_lock(|| {
            calls += 1;
            Err("apt-get failed (exit status: 1)".into())
        });
        assert!(result.is_err());
        assert_eq!(calls, 1);
    }
}
