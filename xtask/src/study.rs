//! `cargo xtask study`: the paper study through the CLI into `target/study`.

use crate::shell;

/// `cablestab study paper --output target/study` with the release CLI.
pub fn run() -> Result<(), String> {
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
