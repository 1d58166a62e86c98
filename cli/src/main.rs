//! `cablestab`: the command-line door to the core. Every command prints a readable
//! table, or JSON with `--json`; errors are one line on stderr and a non-zero exit.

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
#[command(name = "cablestab", version, about)]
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
    /// The paper's study (SPEC section 5).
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
        Err(e) if e.use_stderr() => {
            // One line: clap's message without its usage block.
            let message = e.to_string();
            let text: Vec<&str> = message
                .lines()
                .take_while(|line| !line.starts_with("Usage:"))
                .map(str::trim)
                .filter(|line| !line.is_empty() && !line.starts_with("tip:"))
                .collect();
            eprintln!("cablestab: {}", text.join(" ").trim_start_matches("error: "));
            return ExitCode::from(2);
        }
        Err(e) => {
            // --help and --version.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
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
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("cablestab: error: {}", message.replace('\n', " "));
            ExitCode::FAILURE
        }
    }
}
