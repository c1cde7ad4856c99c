//! `airwater validate [--quick] [--out DIR] [CASE...]`: runs the paper's cases (Yan, Monaghan,
//! Valizadeh & Xu 2015), compares each with its theory ([`airwater_validate`]: one file per case,
//! the theory and the fits), and writes `DIR/report.md` with a table (quantity, measured, theory,
//! tolerance, pass/fail), the resolution and run time of each case, and PNG plots of measured
//! against theory. Prints the table; exits 1 if any comparison fails.
//!
//! `--quick` runs coarse resolutions (stated in the report) with every relative tolerance widened by
//! `(dx_quick / dx_case)^0.7` ([`quick_widening`]: the slowest convergence measured), so that a
//! quick failure says more than "coarse"; the default resolutions are the case files'.

use crate::EXIT_FAILED;
use crate::run::{Start, execute};
use crate::space::Space;
use airwater_core::math::{Vec2, Vec3};
use airwater_validate::{CASES, Check, Plot, Run, quick_widening};
use anyhow::{Context, Result, bail};
use clap::Args;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `airwater validate`.
#[derive(Args, Debug)]
pub struct ValidateArgs {
    /// Cases to validate (default: all of the paper's cases).
    pub cases: Vec<String>,
    /// Coarse resolutions: the whole suite in minutes.
    #[arg(long)]
    pub quick: bool,
    /// Output directory (default `out/validate`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a key of every case by its dotted path (repeatable), after `--quick`'s dx: a
    /// resolution study (`--set resolution.dx=0.0025`) or a method option
    /// (`--set physics.pressure_reference=minimum`). The report lists them.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Print only the table.
    #[arg(long)]
    pub quiet: bool,
    /// Compare the runs already in the output directory (left by an earlier `validate` with the
    /// same options) instead of running them again; their run times are those of that run.
    #[arg(long)]
    pub reuse: bool,
}

/// Runs `airwater validate`.
pub fn main(args: ValidateArgs) -> ExitCode {
    match validate(&args) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(EXIT_FAILED),
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(crate::EXIT_BAD_INPUT)
        }
    }
}

/// What a case run left for the report: the run, its fluid particles and its wall time \[s\].
struct CaseRun {
    run: Run,
    particles: usize,
    seconds: f64,
}

/// Builds `case` in its dimension, gives its fluid particles to `announce`, and runs it into `dir`
/// unless `reuse` (the outcome is read back from `dir`). Returns the particles and the run's wall
/// time \[s\] (0 when reused).
fn build_and_run(
    case: &airwater_case::Case,
    dir: &Path,
    reuse: bool,
    announce: impl FnOnce(usize),
) -> Result<(usize, f64)> {
    fn run_in<V: Space>(
        case: &airwater_case::Case,
        dir: &Path,
        reuse: bool,
        announce: impl FnOnce(usize),
    ) -> Result<(usize, f64)> {
        let built = V::build(case)?;
        let particles = built.simulation.len();
        announce(particles);
        let started = Instant::now();
        if !reuse {
            let _ = execute(Start::fresh(case.clone(), built, dir.to_path_buf()), true);
        }
        Ok((particles, started.elapsed().as_secs_f64()))
    }
    if case.dimension() == 3 {
        run_in::<Vec3>(case, dir, reuse, announce)
    } else {
        run_in::<Vec2>(case, dir, reuse, announce)
    }
}

fn validate(args: &ValidateArgs) -> Result<bool> {
    let names: Vec<String> = if args.cases.is_empty() {
        CASES.iter().map(|c| c.name().to_string()).collect()
    } else {
        args.cases.clone()
    };
    let mut cases = Vec::new();
    for n in &names {
        let Some(case) = airwater_validate::find(n) else {
            let all: Vec<&str> = CASES.iter().map(|c| c.name()).collect();
            bail!(
                "`{n}` is not one of the validated cases: {}",
                all.join(", ")
            );
        };
        cases.push(case);
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/validate"));
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut runs: Vec<CaseRun> = Vec::new();
    for paper in cases {
        let name = paper.name();
        let mut overrides = Vec::new();
        if args.quick {
            overrides.push(format!("resolution.dx={}", paper.quick_dx()));
        }
        overrides.extend(args.set.iter().cloned());
        overrides.push("output.snapshots=vtu".to_string());
        let case = airwater_case::load(name, &overrides)?;
        let widen = if args.quick {
            // The dx the run has (a `--set resolution.dx` after `--quick` wins) over the case's own.
            quick_widening(
                case.resolution.dx,
                airwater_case::load(name, &[])?.resolution.dx,
            )
        } else {
            1.0
        };
        let dir = out.join(name);
        if args.reuse {
            crate::run::reusable(&dir).map_err(anyhow::Error::msg)?;
        }
        let (particles, ran) = build_and_run(&case, &dir, args.reuse, |particles| {
            if !args.quiet {
                eprintln!(
                    "validate: {name} at dx = {} m ({particles} fluid particles)",
                    case.resolution.dx
                );
            }
        })?;
        let run = Run::new(name, dir, case, widen);
        let seconds = match run.summary.as_ref().map(|s| s.wall_seconds) {
            Some(s) if args.reuse => s,
            _ => ran,
        };
        runs.push(CaseRun {
            run,
            particles,
            seconds,
        });
    }
    let all: Vec<Run> = runs.iter().map(|r| r.run.clone()).collect();
    let (checks, plots) = airwater_validate::analyse(&all);
    let report = report(&runs, &checks, &plots, args.quick, &args.set);
    let path = out.join("report.md");
    std::fs::write(&path, &report).with_context(|| format!("cannot write {}", path.display()))?;
    println!("{}", table(&checks));
    println!("report: {}", path.display());
    Ok(checks.iter().all(|c| c.pass))
}

fn table(checks: &[Check]) -> String {
    let mut s = String::from(
        "| case | quantity | measured | theory | tolerance | result |\n|---|---|---|---|---|---|\n",
    );
    for c in checks {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            c.case,
            c.quantity,
            c.measured,
            c.theory,
            c.tolerance,
            if c.pass { "pass" } else { "FAIL" }
        );
    }
    s
}

fn report(
    runs: &[CaseRun],
    checks: &[Check],
    plots: &[Plot],
    quick: bool,
    sets: &[String],
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# airwater validate{}\n\nThe paper's tests (Yan, Monaghan, Valizadeh & Xu 2015) against their theory.{}\n",
        if quick { " --quick" } else { "" },
        if quick {
            " Quick: coarse resolutions; every relative tolerance widened by (dx / the case's dx)^0.7, the slowest convergence measured (the piston's period); checks without a tolerance are not widened."
        } else {
            ""
        }
    );
    if !sets.is_empty() {
        let _ = writeln!(s, "Overrides of every case: `{}`.\n", sets.join("`, `"));
    }
    s.push_str("## Runs\n\n| case | dx [m] | fluid particles | wall time [s] | status |\n|---|---|---|---|---|\n");
    for r in runs {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.0} | {} |",
            r.run.name,
            r.run.dx,
            r.particles,
            r.seconds,
            r.run.status()
        );
    }
    s.push_str("\n## Comparisons\n\n");
    s.push_str(&table(checks));
    s.push_str("\n## Plots\n\n");
    for p in plots {
        let _ = writeln!(s, "![{}]({})\n", p.case, p.file);
    }
    s
}
