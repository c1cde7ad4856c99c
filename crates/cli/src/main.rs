//! `airwater`: two-phase SPH for bodies hitting water with the air around them.
//!
//! Commands: `run` a case (or `--resume` one), list the built-in `cases`, `bench` the time loop,
//! `render` pictures and animations of a run, `plot` its time series, `validate` the paper's cases
//! against theory. Exit codes: 0 completed, 1 the run failed (outputs kept, `summary.json` says why)
//! or a validation failed, 2 bad input (case file, `--set`, arguments, a checkpoint that does not
//! fit, an `--out` holding another run's files without `--force`), 3 an output could not be written
//! (unwritable directory, full disk), 130 / 143 interrupted by SIGINT / SIGTERM (checkpoint
//! written; resume with `airwater run --resume DIR`). `run --help` lists them.

mod bench;
mod plot;
mod progress;
mod render;
mod run;
mod signals;
mod space;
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
    #[command(after_help = run::EXIT_CODES)]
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
        Command::Validate(args) => {
            if args.reuse
                && let Err(m) = nothing_to_reuse(&args)
            {
                eprintln!("error: {m}");
                return ExitCode::from(EXIT_BAD_INPUT);
            }
            validate::main(args)
        }
    }
}

/// Most threads `--threads` takes, per core: beyond it only the memory of the thread stacks grows.
pub const THREADS_PER_CORE: usize = 4;

/// Checks a `--threads` count: at least 1, at most [`THREADS_PER_CORE`] × the cores.
pub fn check_threads(n: usize) -> Result<(), String> {
    let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
    let most = THREADS_PER_CORE * cores;
    if n == 0 {
        Err("--threads must be at least 1".into())
    } else if n > most {
        Err(format!(
            "--threads {n}: at most {THREADS_PER_CORE} × the {cores} cores of this machine = {most}"
        ))
    } else {
        Ok(())
    }
}

/// `validate --reuse` with nothing to reuse, found before anything is built: a named case without
/// its run's `summary.json`, or (no case named) an output directory without any.
fn nothing_to_reuse(args: &validate::ValidateArgs) -> Result<(), String> {
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| std::path::PathBuf::from("out/validate"));
    if args.cases.is_empty() {
        let any = std::fs::read_dir(&out)
            .is_ok_and(|l| l.flatten().any(|e| e.path().join("summary.json").is_file()));
        if any {
            return Ok(());
        }
        return Err(format!(
            "--reuse: {} holds no run to reuse (no CASE/summary.json); run `airwater validate` \
             with the same options without --reuse first",
            out.display()
        ));
    }
    args.cases
        .iter()
        .try_for_each(|c| run::reusable(&out.join(c)))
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
