//! `airwater run`: load a case, build it, step it to the end time and write the outputs of the
//! output contract (conventions.md): `case.toml`, `diagnostics.csv`, `probes.csv`, snapshots,
//! `summary.json`.

use crate::progress::Progress;
use crate::{EXIT_BAD_INPUT, EXIT_FAILED};
use airwater_core::{Diagnostics, Simulation};
use airwater_io::{
    DiagnosticsWriter, ProbesWriter, SnapshotFormat, SnapshotWriter, Status, Summary,
};
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `airwater run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// A built-in case name (see `airwater cases`) or a TOML case file.
    #[arg(default_value = "dam-break")]
    pub case: String,
    /// Output directory (default `out/<case name>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a case key by its dotted path, e.g. `--set run.end_time=0.05` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Number of threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print nothing but errors.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `airwater run`.
pub fn main(args: RunArgs) -> ExitCode {
    if let Some(n) = args.threads {
        if n == 0 {
            eprintln!("error: --threads must be at least 1");
            return ExitCode::from(EXIT_BAD_INPUT);
        }
        if let Err(e) = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
        {
            eprintln!("error: cannot start {n} threads: {e}");
            return ExitCode::from(EXIT_FAILED);
        }
    }
    let case = match airwater_case::load(&args.case, &args.set) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_BAD_INPUT);
        }
    };
    let built = match case.build() {
        Ok(b) => b,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_BAD_INPUT);
        }
    };
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&case.name));
    match execute(&case, built, &dir, args.quiet) {
        Ok(Outcome::Completed) => ExitCode::SUCCESS,
        Ok(Outcome::Failed(reason)) => {
            eprintln!("error: the run failed: {reason}");
            eprintln!("outputs so far are in {}", dir.display());
            ExitCode::from(EXIT_FAILED)
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(EXIT_FAILED)
        }
    }
}

/// How a run ended.
pub enum Outcome {
    /// Reached the end time.
    Completed,
    /// Stopped by a step error (outputs written).
    Failed(String),
}

struct Outputs {
    dir: PathBuf,
    diagnostics: DiagnosticsWriter,
    probes: Option<ProbesWriter>,
    snapshots: SnapshotWriter,
    probe_points: Vec<(String, airwater_core::Vector)>,
}

impl Outputs {
    fn write(&mut self, sim: &Simulation) -> Result<()> {
        self.diagnostics.row(&Diagnostics::of(sim))?;
        if let Some(p) = &mut self.probes {
            let values: Vec<Option<f64>> = self
                .probe_points
                .iter()
                .map(|(_, x)| sim.probe_gauge_pressure(*x))
                .collect();
            p.row(sim.time, &values)?;
        }
        self.snapshots.write(sim)?;
        Ok(())
    }
}

fn snapshot_format(s: airwater_case::Snapshots) -> SnapshotFormat {
    use airwater_case::Snapshots;
    match s {
        Snapshots::Vtu => SnapshotFormat::Vtu,
        Snapshots::Csv => SnapshotFormat::Csv,
        Snapshots::None => SnapshotFormat::None,
    }
}

/// Runs a built case into `dir`.
pub fn execute(
    case: &airwater_case::Case,
    built: airwater_case::Built,
    dir: &Path,
    quiet: bool,
) -> Result<Outcome> {
    let wall = Instant::now();
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the output directory {}", dir.display()))?;
    let case_path = dir.join("case.toml");
    std::fs::write(&case_path, case.to_toml())
        .with_context(|| format!("cannot write {}", case_path.display()))?;
    let mut sim = built.simulation;
    let fluid_names: Vec<String> = sim.fluids.iter().map(|f| f.name.clone()).collect();
    let probe_names: Vec<String> = built.probes.iter().map(|(n, _)| n.clone()).collect();
    let mut out = Outputs {
        dir: dir.to_path_buf(),
        diagnostics: DiagnosticsWriter::new(dir, &fluid_names)?,
        probes: if probe_names.is_empty() {
            None
        } else {
            Some(ProbesWriter::new(dir, &probe_names)?)
        },
        snapshots: SnapshotWriter::new(dir, snapshot_format(case.output.snapshots))?,
        probe_points: built.probes,
    };
    let end = case.run.end_time;
    let interval = case.run.output_interval;
    let mut progress = Progress::new(end, sim.len(), quiet);
    if !quiet {
        eprintln!(
            "airwater: case `{}`: {} fluid and {} boundary particles, dx = {} m, settling {} s, to t = {} s -> {}",
            case.name,
            sim.len(),
            sim.boundary.len(),
            sim.settings.dx,
            sim.settings.settle_time,
            end,
            dir.display()
        );
    }
    let mut next_output = 0.0;
    let mut output_index: u64 = 0;
    let mut evaluations_at_start = sim.force_evaluations;
    let mut timed_from = Instant::now();
    let mut failure: Option<String> = None;
    loop {
        if !sim.settling() && sim.time >= next_output - 1e-12 {
            if output_index == 0 {
                // Speed is measured from t = 0 (the settling phase is reported apart).
                evaluations_at_start = sim.force_evaluations;
                timed_from = Instant::now();
            }
            out.write(&sim)?;
            output_index += 1;
            next_output = output_index as f64 * interval;
        }
        if sim.time >= end - 1e-12 {
            break;
        }
        if let Err(e) = sim.step() {
            failure = Some(e.to_string());
            // Keep what the run reached: one last row and snapshot at the failure.
            out.write(&sim).ok();
            break;
        }
        progress.update(sim.time, sim.step_count, sim.settling());
    }
    progress.finish();
    let seconds = timed_from.elapsed().as_secs_f64();
    let evaluations = sim.force_evaluations - evaluations_at_start;
    let diag = Diagnostics::of(&sim);
    let mut results = serde_json::Map::new();
    results.insert("max_speed".into(), diag.max_speed.into());
    results.insert("crossings".into(), diag.crossings.into());
    results.insert("kinetic_energy".into(), diag.kinetic_energy.into());
    for (f, d) in fluid_names.iter().zip(&diag.fluids) {
        results.insert(format!("mass_{f}"), d.mass.into());
        results.insert(format!("rho_min_{f}"), d.rho_min.into());
        results.insert(format!("rho_max_{f}"), d.rho_max.into());
    }
    for (name, x) in &out.probe_points {
        if let Some(p) = sim.probe_gauge_pressure(*x) {
            results.insert(format!("probe_{name}"), p.into());
        }
    }
    let summary = Summary {
        case: case.name.clone(),
        status: if failure.is_some() {
            Status::Failed
        } else {
            Status::Completed
        },
        reason: failure.clone(),
        failure: None,
        particles: sim.len(),
        boundary_particles: sim.boundary.len(),
        steps: sim.step_count,
        simulated_time: sim.time.max(0.0),
        wall_seconds: wall.elapsed().as_secs_f64(),
        particle_steps_per_second: if seconds > 0.0 {
            evaluations as f64 / seconds
        } else {
            0.0
        },
        results,
    };
    summary.write(&out.dir)?;
    if !quiet {
        eprintln!(
            "airwater: {} after {} steps, t = {:.6} s, {:.1} s wall, {:.2} M particle-steps/s",
            if failure.is_some() {
                "failed"
            } else {
                "completed"
            },
            sim.step_count,
            sim.time,
            summary.wall_seconds,
            summary.particle_steps_per_second / 1e6
        );
    }
    Ok(match failure {
        None => Outcome::Completed,
        Some(r) => Outcome::Failed(r),
    })
}
