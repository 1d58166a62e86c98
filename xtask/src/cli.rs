//! The command line of `cargo xtask`: every task, its name and its help, declared once
//! in [`Task`] (clap derives the parser and the usage from it), and what each runs.

use clap::{Parser, Subcommand, ValueEnum};

use crate::{bench, fmu, python, study, suite, www};

/// Every build and test task of the project. `cargo xtask test` is the one command CI
/// runs.
#[derive(Debug, Parser)]
#[command(
    name = "cargo xtask",
    bin_name = "cargo xtask",
    arg_required_else_help = true,
    disable_help_subcommand = true,
    subcommand_value_name = "TASK",
    subcommand_help_heading = "Tasks"
)]
pub struct Cli {
    #[command(subcommand)]
    pub task: Task,
}

/// The tasks. `Subcommand` parses them; `ValueEnum` lists them and gives each its name
/// (both derive the same kebab-case names from the variants, which a test checks).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Subcommand, ValueEnum)]
pub enum Task {
    /// Formatting, clippy, rustdoc, every test (core, CLI, documented commands, Python,
    /// FMU with fmpy, browser)
    Test,
    /// The FMU suite, then the README's FMU commands as written (the part of `test` that
    /// runs beside the Rust checks)
    TestFmu,
    /// The page's tests in Node and headless Chromium (the part of `test` that runs
    /// beside the Rust checks)
    TestWww,
    /// The Python package's tests: installed from ./python in the dev profile, against
    /// the dev CLI and the plant FMU around its dev library (the part of `test` that runs
    /// after the Rust checks)
    TestPython,
    /// Only build what the page's tests need (the page, the dev CLI, Chromium)
    BuildWww,
    /// Build target/fmu/CableRobot.fmu, CableRobotPlant.fmu (FMI 2.0) and their -fmi3.fmu
    /// (FMI 3.0)
    Fmu,
    /// Build the browser calculator into target/www
    Www,
    /// Build the Python wheel (manylinux2014, abi3) into target/wheels
    Python,
    /// Build the FMUs and the page, serve the page on http://127.0.0.1:8000
    Serve,
    /// Criterion benchmarks of the core and the FMU step, then cablestab batch over
    /// 100 000 poses
    Bench,
    /// Only the cablestab batch harness (median of five runs over 100 000 poses)
    BenchBatch,
    /// Run the paper study through the CLI into target/study
    Study,
}

impl Task {
    /// The name the task is called by on the command line.
    pub fn name(self) -> String {
        self.to_possible_value()
            .expect("no task is skipped")
            .get_name()
            .to_owned()
    }

    /// Runs the task; the error says what failed.
    pub fn run(self) -> Result<(), String> {
        match self {
            Task::Test => suite::test(),
            Task::TestFmu => suite::test_fmu(),
            Task::TestWww => www::test(),
            Task::TestPython => python::test(),
            Task::BuildWww => www::build_for_tests().map(|_| ()),
            Task::Fmu => fmu::build().map(|_| ()),
            Task::Www => www::build(),
            Task::Python => python::build(),
            Task::Serve => fmu::build().and_then(|_| www::serve()),
            Task::Bench => bench::run_all(),
            Task::BenchBatch => bench::batch(),
            Task::Study => study::run(),
        }
    }
}

#[cfg(test)]
mod tests {
    use clap::error::ErrorKind;
    use clap::CommandFactory;

    use super::*;

    fn parse(args: &[&str]) -> Result<Task, clap::Error> {
        Cli::try_parse_from(std::iter::once("cargo xtask").chain(args.iter().copied())).map(|cli| cli.task)
    }

    #[test]
    fn the_command_line_is_well_formed() {
        Cli::command().debug_assert();
    }

    #[test]
    fn every_task_parses_by_its_name() {
        for &task in Task::value_variants() {
            let name = task.name();
            assert_eq!(parse(&[&name]).map_err(|e| e.to_string()), Ok(task), "{name}");
        }
    }

    #[test]
    fn the_parser_and_the_list_name_the_same_tasks() {
        let command = Cli::command();
        let parsed: Vec<&str> = command.get_subcommands().map(|c| c.get_name()).collect();
        let listed: Vec<String> = Task::value_variants().iter().map(|t| t.name()).collect();
        assert_eq!(parsed, listed);
        for subcommand in command.get_subcommands() {
            assert!(
                subcommand.get_about().is_some(),
                "{} has no help",
                subcommand.get_name()
            );
        }
    }

    #[test]
    fn no_task_prints_the_usage_of_every_task_and_exits_2() {
        let error = parse(&[]).expect_err("no task");
        assert_eq!(error.kind(), ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand);
        assert_eq!(error.exit_code(), 2);
        let usage = error.render().to_string();
        for &task in Task::value_variants() {
            let about = Cli::command()
                .find_subcommand(task.name())
                .and_then(|c| c.get_about().map(|a| a.to_string()))
                .expect("every task has help");
            let line = usage
                .lines()
                .find(|l| l.trim_start().starts_with(&format!("{} ", task.name())));
            let line = line.unwrap_or_else(|| panic!("{} is not in the usage:\n{usage}", task.name()));
            let first_words: String = about.split_whitespace().take(3).collect::<Vec<_>>().join(" ");
            assert!(line.contains(&first_words), "{line:?} lacks {first_words:?}");
        }
    }

    #[test]
    fn an_unknown_task_is_refused_with_exit_2() {
        for unknown in ["tset", "help", "TEST", "test_fmu", "", "--test"] {
            let error = parse(&[unknown]).expect_err(unknown);
            assert_eq!(error.exit_code(), 2, "{unknown}: {error}");
            assert!(
                matches!(error.kind(), ErrorKind::InvalidSubcommand | ErrorKind::UnknownArgument),
                "{unknown}: {:?}",
                error.kind()
            );
        }
    }

    #[test]
    fn a_task_takes_no_arguments() {
        let error = parse(&["test", "--release"]).expect_err("an argument after the task");
        assert_eq!(error.exit_code(), 2);
        assert!(parse(&["fmu", "www"]).is_err());
    }

    /// Every `cargo xtask NAME` that the documentation tells a user to run names a task.
    #[test]
    fn every_documented_task_parses() {
        let root = crate::shell::root();
        let mut pages = vec![root.join("README.md"), root.join("ARCHITECTURE.md")];
        let docs = std::fs::read_dir(root.join("docs")).expect("docs/");
        pages.extend(docs.map(|e| e.expect("an entry of docs/").path()));
        let mut seen = 0;
        for page in pages.iter().filter(|p| p.extension().is_some_and(|e| e == "md")) {
            let text = std::fs::read_to_string(page).expect("a page of the docs");
            for after in text.split("cargo xtask ").skip(1) {
                let name: String = after
                    .chars()
                    .take_while(|c| c.is_ascii_lowercase() || *c == '-')
                    .collect();
                if name.is_empty() {
                    continue;
                }
                seen += 1;
                assert!(parse(&[&name]).is_ok(), "{}: `cargo xtask {name}`", page.display());
            }
        }
        assert!(seen >= 10, "only {seen} `cargo xtask` commands found in the docs");
    }
}
