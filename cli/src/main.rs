//! `cablestab`: the command-line door to the core. Every command prints a readable
//! table, or JSON with `--json`. A bad value is one line on stderr and a non-zero exit;
//! a usage mistake (unknown flag, missing argument) gets clap's block with its tip and
//! usage line; `cablestab` alone prints the list of commands.

/// `println!` that ends the program quietly when stdout is closed (`cablestab ... | head`).
macro_rules! out {
    ($($arg:tt)*) => { $crate::emit(&format!("{}\n", format_args!($($arg)*))) };
}

/// `print!` with the same behaviour as [`out!`].
macro_rules! out_raw {
    ($($arg:tt)*) => { $crate::emit(&format!($($arg)*)) };
}

mod commands;
mod config;
mod plots;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Tensions and stability of long-span 4-1 cable robots.
#[derive(Parser)]
#[command(name = "cablestab", version, about, arg_required_else_help = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Tensions and stability of one pose.
    Pose(commands::pose::Args),
    /// Every pose of a CSV file, warm-started row to row.
    Batch(commands::batch::Args),
    /// The paper's study (docs/SPEC.md section 5).
    Study(commands::study::Args),
    /// Grey relational analysis of a CSV file.
    Gra(commands::gra::Args),
    /// One catenary on its own: sag, length and tensions.
    Cable(commands::cable::Args),
    /// Workspace map: feasibility and Omega_s over an x-y grid.
    Map(commands::map::Args),
    /// The paper's spiral as a pose CSV, the input format of `batch`.
    Spiral(commands::spiral::Args),
    /// Forward statics: where the end-effector rests for given winch lengths.
    Forward(commands::forward::Args),
    /// The fastest safe plan along a path: poses, speed profile, winch lengths.
    Plan(commands::plan::Args),
}

/// Errors about a value the user gave (not about how the command is put together).
fn is_bad_value(kind: clap::error::ErrorKind) -> bool {
    use clap::error::ErrorKind::{InvalidUtf8, InvalidValue, ValueValidation};
    matches!(kind, InvalidValue | ValueValidation | InvalidUtf8)
}

/// clap's message on one line, without its usage block and tips.
fn one_line(message: &str) -> String {
    let text: Vec<&str> = message
        .lines()
        .take_while(|line| !line.starts_with("Usage:") && !line.starts_with("For more information"))
        .map(str::trim)
        .filter(|line| !line.is_empty() && !line.starts_with("tip:"))
        .collect();
    format!("error: {}", text.join(" ").trim_start_matches("error: "))
}

/// Writes to stdout; a closed pipe is the reader's choice, not an error.
pub(crate) fn emit(text: &str) {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    if let Err(e) = stdout.write_all(text.as_bytes()).and_then(|_| stdout.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("cablestab: error: writing the output: {e}");
        std::process::exit(1);
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if is_bad_value(e.kind()) => {
            eprintln!("cablestab: {}", one_line(&e.to_string()));
            return ExitCode::from(2);
        }
        // Usage mistakes keep clap's block (tip and usage line); --help, --version and
        // `cablestab` alone print the help, the last on stderr with exit code 2.
        Err(e) => e.exit(),
    };
    let result = match cli.command {
        Command::Pose(args) => commands::pose::run(args),
        Command::Batch(args) => commands::batch::run(args),
        Command::Study(args) => commands::study::run(args),
        Command::Gra(args) => commands::gra::run(args),
        Command::Cable(args) => commands::cable::run(args),
        Command::Map(args) => commands::map::run(args),
        Command::Spiral(args) => commands::spiral::run(args),
        Command::Forward(args) => commands::forward::run(args),
        Command::Plan(args) => commands::plan::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("cablestab: error: {}", message.replace('\n', " "));
            ExitCode::FAILURE
        }
    }
}
