//! `airwater`: two-phase SPH for bodies hitting water with the air around them.
//!
//! Commands: `run` a case, list the built-in `cases`, `bench` the time loop. Exit codes: 0 completed, 1 the run failed
//! (outputs kept, `summary.json` says why), 2 bad input (case file, `--set`, arguments).

mod bench;
mod progress;
mod run;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "airwater",
    version,
    about = "Two-phase SPH: bodies hitting water, with the air around them"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a case (a built-in name or a TOML file; default: the built-in `dam-break`).
    Run(run::RunArgs),
    /// Time the time loop of a case (default: `dam-break-air` at about 100,000 particles).
    Bench(bench::BenchArgs),
    /// List the built-in cases, or print one to copy and edit.
    Cases {
        /// Print the TOML of this built-in case.
        #[arg(long, value_name = "NAME")]
        show: Option<String>,
    },
}

/// Exit code of a run that failed after it started.
pub const EXIT_FAILED: u8 = 1;
/// Exit code of bad input.
pub const EXIT_BAD_INPUT: u8 = 2;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Run(args) => run::main(args),
        Command::Bench(args) => bench::main(args),
        Command::Cases { show } => cases(show),
    }
}

fn cases(show: Option<String>) -> ExitCode {
    let builtins = airwater_case::builtins();
    match show {
        None => {
            let width = builtins.iter().map(|b| b.name.len()).max().unwrap_or(0);
            for b in builtins {
                println!("{:width$}  {}", b.name, b.description);
            }
            ExitCode::SUCCESS
        }
        Some(name) => match builtins.iter().find(|b| b.name == name) {
            Some(b) => {
                print!("{}", b.toml);
                ExitCode::SUCCESS
            }
            None => {
                let names: Vec<&str> = builtins.iter().map(|b| b.name).collect();
                eprintln!(
                    "error: no built-in case `{name}`; the built-in cases are: {}",
                    names.join(", ")
                );
                ExitCode::from(EXIT_BAD_INPUT)
            }
        },
    }
}
