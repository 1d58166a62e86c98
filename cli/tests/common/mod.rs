//! Helpers shared by the CLI's integration tests (each test file includes this module).
#![allow(dead_code)] // each test file uses some of the helpers

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the `cablestab` binary built for the tests.
pub fn cablestab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cablestab"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// An empty directory of its own under the target's test scratch space.
pub fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Fails unless the command failed with exactly one stderr line containing `needle`.
pub fn fails_with(args: &[&str], needle: &str) {
    let out = cablestab(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} should fail");
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "{args:?}: stderr not one line:\n{stderr}"
    );
    assert!(stderr.contains(needle), "{args:?}: {stderr:?} lacks {needle:?}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
