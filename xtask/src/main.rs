//! `cargo xtask <task>`: every build and test task of the project (the rust-analyzer
//! pattern). The tasks and their help are declared in [`cli`], each task's work in a
//! module of its own. `cargo xtask test` is the one command CI runs.

mod bench;
mod cli;
mod docs;
mod fmu;
mod machine;
mod python;
mod shell;
mod study;
mod suite;
mod www;

use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;

/// Runs the task named on the command line and says how long it took and the CPU time
/// it used, its children's included. Without a task,
/// or with an unknown one, prints the usage and exits with 2.
fn main() -> ExitCode {
    let task = cli::Cli::parse().task;
    let name = task.name();
    let start = Instant::now();
    let result = task.run();
    let seconds = start.elapsed().as_secs_f64();
    let cpu = shell::cpu_so_far();
    match result {
        Ok(()) => {
            eprintln!("xtask: {name} done in {seconds:.0} s, {cpu:.0} CPU-s");
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("xtask: {name} failed after {seconds:.0} s: {message}");
            ExitCode::FAILURE
        }
    }
}
