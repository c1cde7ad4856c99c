//! `airwater`: two-phase SPH for bodies hitting water with the air around them.
//!
//! Commands: `run` a case (or `--resume` one), list the built-in `cases`, `bench` the time loop,
//! `render` pictures and animations of a run, `plot` its time series, `validate` the paper's cases
//! against theory. Exit codes: 0 completed, 1 the run failed (outputs kept, `summary.json` says why)
//! or a validation failed, 2 bad input (case file, `--set`, arguments, a checkpoint that does not
//! fit), 3 an output could not be written (unwritable directory, full disk), 130 / 143 interrupted by
//! SIGINT / SIGTERM (checkpoint written; resume with `airwater run --resume DIR`).

mod bench;
mod plot;
mod progress;
mod render;
mod run;
mod signals;
mod validate;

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
    /// Pictures (PNG) of a run's snapshots, or an animated GIF of the whole run.
    Render(render::RenderArgs),
    /// Plots (PNG) of a run's bodies.csv, probes.csv and diagnostics.csv.
    Plot(plot::PlotArgs),
    /// Run the paper's cases and compare them with theory (report.md, plots).
    Validate(validate::ValidateArgs),
}

/// Exit code of a run that failed after it started.
pub const EXIT_FAILED: u8 = 1;
/// Exit code of bad input.
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit code of an output that could not be written.
pub const EXIT_OUTPUT: u8 = 3;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Run(args) => run::main(args),
        Command::Bench(args) => bench::main(args),
        Command::Cases { show } => cases(show),
        Command::Render(args) => render::main(args),
        Command::Plot(args) => plot::main(args),
        Command::Validate(args) => validate::main(args),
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
