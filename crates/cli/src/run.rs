//! `airwater run`: load a case, build it, step it to the end time and write the outputs of the
//! output contract (README.md, Outputs): `case.toml`, `diagnostics.csv`, `probes.csv`, snapshots,
//! `summary.json` — and `checkpoint.bin`, from which `airwater run --resume DIR` continues a run
//! that was interrupted, killed or stopped, bit for bit as if it had never stopped.
//!
//! **Checkpoints** go to `DIR/checkpoint.bin` every `run.checkpoint_interval` of simulated time
//! (0, the default: at every output time), at the end, on SIGINT/SIGTERM and on a failure. A
//! checkpoint holds the resolved case, the simulation state and the loop's state (the next output
//! index, the snapshot list and the byte length of every series file). A resume rebuilds the
//! simulation from the stored case, restores the state, cuts every series back to its recorded
//! length (rows written after the checkpoint are dropped and written again, identically) and goes
//! on. Only `run.end_time`, `run.checkpoint_interval` and `run.stop_on_crossing` may be changed on
//! resume: they do not change the state.
//!
//! **Ends** and exit codes ([`crate::EXIT_FAILED`] and the others): completed 0; failed 1 (NaN, a
//! particle left the domain, the time step fell below its floor, a crossing of a boundary line
//! with `run.stop_on_crossing`; the last row and snapshot, a checkpoint and `summary.json` with
//! status `failed` are written); an output that cannot be written 3 (at the start, or mid-run
//! with the same best-effort summary); interrupted `128 + signal` (130 SIGINT, 143 SIGTERM).

use crate::progress::Progress;
use crate::signals;
use crate::{EXIT_BAD_INPUT, EXIT_FAILED, EXIT_OUTPUT};
use airwater_case::Case;
use airwater_core::relax::RelaxReport;
use airwater_core::{Diagnostics, Simulation, StepError, Vector};
use airwater_io::{
    BodiesWriter, Checkpoint, DiagnosticsWriter, Failure, IoError, ProbesWriter, RunState,
    SeriesMark, SnapshotFormat, SnapshotWriter, Status, Summary, read_checkpoint,
    snapshots::TIMES_FILE, write_checkpoint, write_file_atomically,
};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `airwater run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// A built-in case name (see `airwater cases`) or a TOML case file [default: dam-break].
    #[arg(conflicts_with = "resume")]
    pub case: Option<String>,
    /// Output directory (default `out/<case name>`).
    #[arg(long, conflicts_with = "resume")]
    pub out: Option<PathBuf>,
    /// Continue the run in DIR from DIR/checkpoint.bin, appending to its outputs. Only
    /// `--set run.end_time=…`, `run.checkpoint_interval=…` and `run.stop_on_crossing=…` may go with it.
    #[arg(long, value_name = "DIR")]
    pub resume: Option<PathBuf>,
    /// Override a case key by its dotted path, e.g. `--set run.end_time=0.05` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Number of threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print nothing but errors.
    #[arg(long)]
    pub quiet: bool,
    /// Make no picture of the last snapshot and no plots at the end.
    #[arg(long)]
    pub no_pictures: bool,
}

/// The keys `--set` may change on `--resume`: they do not touch the simulation's state.
pub const RESUME_KEYS: [&str; 3] = [
    "run.end_time",
    "run.checkpoint_interval",
    "run.stop_on_crossing",
];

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
    if let Err(e) = signals::install() {
        eprintln!("warning: cannot catch SIGINT/SIGTERM ({e}); an interrupt will not checkpoint");
    }
    let start = match &args.resume {
        None => fresh(&args),
        Some(dir) => resume(dir, &args.set),
    };
    match start {
        Ok(start) => {
            let dir = start.dir.clone();
            let code = execute(start, args.quiet);
            if !args.no_pictures {
                crate::render::after_run(&dir, args.quiet);
            }
            code
        }
        Err((code, message)) => {
            eprintln!("error: {message}");
            ExitCode::from(code)
        }
    }
}

/// Everything a run starts from: a fresh build, or a rebuild restored from a checkpoint.
pub(crate) struct Start {
    case: Case,
    sim: Simulation,
    probes: Vec<(String, Vector)>,
    dir: PathBuf,
    /// The loop's state: default for a fresh run, the checkpoint's for a resume.
    run: RunState,
    resumed: bool,
    /// What the relaxed start did (printed with the run's first line).
    relaxed: RelaxReport,
}

type StartError = (u8, String);

impl Start {
    /// A fresh run of a built case into `dir` (for `validate`).
    pub(crate) fn fresh(case: Case, built: airwater_case::Built, dir: PathBuf) -> Self {
        Start {
            case,
            sim: built.simulation,
            probes: built.probes,
            dir,
            run: RunState::default(),
            resumed: false,
            relaxed: built.relaxed,
        }
    }
}

fn fresh(args: &RunArgs) -> Result<Start, StartError> {
    let source = args.case.as_deref().unwrap_or("dam-break");
    let case =
        airwater_case::load(source, &args.set).map_err(|e| (EXIT_BAD_INPUT, e.to_string()))?;
    let built = case.build().map_err(|e| (EXIT_BAD_INPUT, e.to_string()))?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&case.name));
    Ok(Start {
        case,
        sim: built.simulation,
        probes: built.probes,
        dir,
        run: RunState::default(),
        resumed: false,
        relaxed: built.relaxed,
    })
}

fn resume(dir: &Path, sets: &[String]) -> Result<Start, StartError> {
    let bad = |m: String| {
        (
            EXIT_BAD_INPUT,
            format!("cannot resume from {}: {m}", dir.display()),
        )
    };
    for s in sets {
        let key = s.split_once('=').map_or(s.as_str(), |(k, _)| k.trim());
        if !RESUME_KEYS.contains(&key) {
            return Err(bad(format!(
                "--set {s}: only {} may change on resume (the others change the state)",
                RESUME_KEYS.join(", ")
            )));
        }
    }
    let checkpoint = read_checkpoint(dir).map_err(|e| bad(e.to_string()))?;
    let origin = dir.join(airwater_io::CHECKPOINT_FILE);
    let case = airwater_case::parse(&checkpoint.case_toml, &origin.display().to_string(), sets)
        .map_err(|e| bad(e.to_string()))?;
    let built = case.build().map_err(|e| bad(e.to_string()))?;
    let mut sim = built.simulation;
    sim.restore(checkpoint.sim)
        .map_err(|e| bad(e.to_string()))?;
    Ok(Start {
        case,
        sim,
        probes: built.probes,
        dir: dir.to_path_buf(),
        run: checkpoint.run,
        resumed: true,
        relaxed: RelaxReport::default(),
    })
}

/// The output files of a run.
struct Outputs {
    dir: PathBuf,
    diagnostics: DiagnosticsWriter,
    probes: Option<ProbesWriter>,
    snapshots: SnapshotWriter,
    probe_points: Vec<(String, Vector)>,
    bodies: Option<BodiesWriter>,
}

impl Outputs {
    fn create(start: &Start) -> Result<Self, IoError> {
        let dir = &start.dir;
        let fluid_names: Vec<&str> = start.sim.fluids.iter().map(|f| f.name.as_str()).collect();
        let probe_names: Vec<&str> = start.probes.iter().map(|(n, _)| n.as_str()).collect();
        let format = snapshot_format(start.case.output.snapshots);
        if !start.resumed {
            return Ok(Self {
                dir: dir.clone(),
                diagnostics: DiagnosticsWriter::new(dir, &fluid_names)?,
                probes: if probe_names.is_empty() {
                    None
                } else {
                    Some(ProbesWriter::new(dir, &probe_names)?)
                },
                snapshots: SnapshotWriter::new(dir, format)?,
                probe_points: start.probes.clone(),
                bodies: if start.sim.bodies.is_empty() {
                    None
                } else {
                    Some(BodiesWriter::new(dir)?)
                },
            });
        }
        // A resume: every series back to its length at the checkpoint, and no half-written
        // temporary file of the stopped process left over.
        for d in [dir.clone(), dir.join("particles")] {
            airwater_io::remove_stale_temporaries(&d);
        }
        let run = &start.run;
        let len = |file: &str| {
            run.series_len(file).ok_or_else(|| {
                IoError::new(
                    "resume",
                    &dir.join(file),
                    std::io::Error::new(
                        std::io::ErrorKind::InvalidData,
                        "the checkpoint records no length for it",
                    ),
                )
            })
        };
        let times = format!("particles/{TIMES_FILE}");
        Ok(Self {
            dir: dir.clone(),
            diagnostics: DiagnosticsWriter::resume(
                dir,
                &fluid_names,
                len(DiagnosticsWriter::FILE)?,
            )?,
            probes: if probe_names.is_empty() {
                None
            } else {
                Some(ProbesWriter::resume(
                    dir,
                    &probe_names,
                    len(ProbesWriter::FILE)?,
                )?)
            },
            snapshots: SnapshotWriter::resume(
                dir,
                format,
                run.snapshots.clone(),
                if format == SnapshotFormat::None {
                    0
                } else {
                    len(&times)?
                },
            )?,
            probe_points: start.probes.clone(),
            bodies: if start.sim.bodies.is_empty() {
                None
            } else {
                Some(BodiesWriter::resume(dir, len(BodiesWriter::FILE)?)?)
            },
        })
    }

    /// One row of every series and a snapshot.
    fn write(&mut self, sim: &Simulation) -> Result<(), IoError> {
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

    /// One row of `bodies.csv` per body.
    fn write_bodies(&mut self, sim: &Simulation) -> Result<(), IoError> {
        if let Some(w) = &mut self.bodies {
            for b in &sim.bodies {
                w.row(sim.time, &b.name, &b.row())?;
            }
        }
        Ok(())
    }

    /// The length of every series file now.
    fn marks(&self) -> Vec<SeriesMark> {
        let mut marks = vec![SeriesMark {
            file: DiagnosticsWriter::FILE.into(),
            len: self.diagnostics.len(),
        }];
        if let Some(p) = &self.probes {
            marks.push(SeriesMark {
                file: ProbesWriter::FILE.into(),
                len: p.len(),
            });
        }
        if let Some(b) = &self.bodies {
            marks.push(SeriesMark {
                file: BodiesWriter::FILE.into(),
                len: b.len(),
            });
        }
        if self.snapshots.format() != SnapshotFormat::None {
            marks.push(SeriesMark {
                file: format!("particles/{TIMES_FILE}"),
                len: self.snapshots.times_len(),
            });
        }
        marks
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

/// How a run ended.
enum End {
    /// Reached the end time.
    Completed,
    /// A step failed.
    Failed(StepError),
    /// A signal asked it to stop.
    Interrupted(i32),
    /// An output could not be written.
    Output(IoError),
}

/// The loop's own state, saved in every checkpoint.
struct Clock {
    output_index: u64,
    body_index: u64,
    next_checkpoint: f64,
    wall_before: f64,
    resumes: u32,
    session: Instant,
}

impl Clock {
    fn run_state(&self, out: &Outputs) -> RunState {
        RunState {
            output_index: self.output_index,
            body_index: self.body_index,
            next_checkpoint: self.next_checkpoint,
            snapshots: out.snapshots.entries().to_vec(),
            series: out.marks(),
            wall_seconds: self.wall_before + self.session.elapsed().as_secs_f64(),
            resumes: self.resumes,
        }
    }
}

fn checkpoint(
    case_toml: &str,
    sim: &Simulation,
    clock: &Clock,
    out: &Outputs,
) -> Result<(), IoError> {
    write_checkpoint(
        &out.dir,
        &Checkpoint {
            writer: format!("airwater {}", env!("CARGO_PKG_VERSION")),
            case_toml: case_toml.to_owned(),
            sim: sim.state(),
            run: clock.run_state(out),
        },
    )
}

/// Runs from `start` to the end time, a failure or a signal, and returns the exit code.
pub(crate) fn execute(start: Start, quiet: bool) -> ExitCode {
    let dir = start.dir.clone();
    let output_error = |e: &dyn std::fmt::Display| {
        eprintln!("error: {e}");
        ExitCode::from(EXIT_OUTPUT)
    };
    if let Err(e) = std::fs::create_dir_all(&dir) {
        return output_error(&format!(
            "cannot create the output directory {}: {e}",
            dir.display()
        ));
    }
    let case_toml = start.case.to_toml();
    if let Err(e) = write_file_atomically(&dir.join("case.toml"), case_toml.as_bytes()) {
        return output_error(&e);
    }
    let mut out = match Outputs::create(&start) {
        Ok(o) => o,
        Err(e) if start.resumed => {
            eprintln!("error: cannot resume from {}: {e}", dir.display());
            return ExitCode::from(EXIT_BAD_INPUT);
        }
        Err(e) => return output_error(&e),
    };
    let Start {
        case,
        mut sim,
        run,
        resumed,
        relaxed,
        ..
    } = start;
    let end = case.run.end_time;
    let interval = case.run.output_interval;
    let every = case.run.checkpoint_interval;
    let body_interval = case.output.body_interval.unwrap_or(interval);
    let mut clock = Clock {
        output_index: run.output_index,
        body_index: run.body_index,
        next_checkpoint: run.next_checkpoint,
        wall_before: run.wall_seconds,
        resumes: run.resumes + u32::from(resumed),
        session: Instant::now(),
    };
    let steps_at_start = sim.step_count;
    let mut progress = Progress::new(end, sim.len(), quiet);
    if !quiet {
        eprintln!(
            "airwater: case `{}`: {} fluid and {} boundary particles, dx = {} m, settling {} s, to t = {} s -> {}{}",
            case.name,
            sim.len(),
            sim.boundary.len(),
            sim.settings.dx,
            sim.settings.settle_time,
            end,
            dir.display(),
            if resumed {
                format!(
                    " (resumed at t = {:.6} s, step {})",
                    sim.time, sim.step_count
                )
            } else {
                String::new()
            }
        );
        if relaxed.moved > 0 {
            eprintln!(
                "airwater: {} gas particles relaxed off the lattice ({} iterations; mean shift {:.2} dx, largest {:.2} dx; rms residual h|ΣV∇W| {:.1e} -> {:.1e})",
                relaxed.moved,
                relaxed.iterations,
                relaxed.shift.0,
                relaxed.shift.1,
                relaxed.residual_start.1,
                relaxed.residual_end.1
            );
        }
    }
    let mut evaluations_at_start = sim.force_evaluations;
    let mut timed_from = Instant::now();
    let ended = loop {
        if !sim.settling() && sim.time >= clock.output_index as f64 * interval - 1e-12 {
            if clock.output_index == 0 {
                // Speed is measured from t = 0 (the settling phase is reported apart).
                evaluations_at_start = sim.force_evaluations;
                timed_from = Instant::now();
            }
            if let Err(e) = out.write(&sim) {
                break End::Output(e);
            }
            clock.output_index += 1;
            if every == 0.0 {
                clock.next_checkpoint = sim.time;
            }
        }
        if !sim.settling() && sim.time >= clock.body_index as f64 * body_interval - 1e-12 {
            if let Err(e) = out.write_bodies(&sim) {
                break End::Output(e);
            }
            clock.body_index += 1;
        }
        if sim.time >= end - 1e-12 {
            break End::Completed;
        }
        if !sim.settling() && sim.time >= clock.next_checkpoint - 1e-12 {
            clock.next_checkpoint = if every > 0.0 {
                ((sim.time / every).floor() + 1.0) * every
            } else {
                f64::INFINITY
            };
            if let Err(e) = checkpoint(&case_toml, &sim, &clock, &out) {
                break End::Output(e);
            }
        }
        if let Some(sig) = signals::received() {
            break End::Interrupted(sig);
        }
        if let Err(e) = sim.step() {
            // Keep what the run reached: one last row and snapshot at the failure.
            if let Err(io) = out.write(&sim).and_then(|()| out.write_bodies(&sim)) {
                eprintln!("warning: {io}");
            }
            break End::Failed(e);
        }
        progress.update(sim.time, sim.step_count - steps_at_start, sim.settling());
    };
    progress.finish();

    // The final checkpoint: what a resume (or a post-mortem) starts from. After an output error
    // the series may be a row ahead of the loop: the last good checkpoint stays.
    let saved = match &ended {
        End::Output(_) => false,
        _ => match checkpoint(&case_toml, &sim, &clock, &out) {
            Ok(()) => true,
            Err(e) => {
                eprintln!("error: {e}");
                false
            }
        },
    };
    let (status, reason, failure) = match &ended {
        End::Completed => (Status::Completed, None, None),
        End::Failed(e) => (Status::Failed, Some(e.to_string()), Some(failure_of(e))),
        End::Interrupted(sig) => (
            Status::Interrupted,
            Some(format!(
                "interrupted by {} at t = {:.6} s (step {}); continue with `airwater run --resume {}`",
                signals::name(*sig),
                sim.time,
                sim.step_count,
                dir.display()
            )),
            Some(Failure {
                kind: "signal".into(),
                time: sim.time,
                step: sim.step_count,
                ..Default::default()
            }),
        ),
        End::Output(e) => (
            Status::Failed,
            Some(format!("an output could not be written: {e}")),
            Some(Failure {
                kind: "output".into(),
                time: sim.time,
                step: sim.step_count,
                ..Default::default()
            }),
        ),
    };
    let seconds = timed_from.elapsed().as_secs_f64();
    let evaluations = sim.force_evaluations - evaluations_at_start;
    let summary = Summary {
        case: case.name.clone(),
        status,
        reason: reason.clone(),
        failure,
        particles: sim.len(),
        boundary_particles: sim.boundary.len(),
        steps: sim.step_count,
        simulated_time: sim.time.max(0.0),
        wall_seconds: clock.wall_before + clock.session.elapsed().as_secs_f64(),
        particle_steps_per_second: if seconds > 0.0 {
            evaluations as f64 / seconds
        } else {
            0.0
        },
        results: results(&sim, &out.probe_points),
    };
    let summary_written = summary.write(&out.dir);
    if let Err(e) = &summary_written {
        eprintln!("error: {e}");
    }
    if !quiet {
        eprintln!(
            "airwater: {} after {} steps, t = {:.6} s, {:.1} s wall, {:.2} M particle-steps/s",
            match status {
                Status::Completed => "completed",
                Status::Failed => "failed",
                Status::Interrupted => "interrupted",
            },
            sim.step_count,
            sim.time,
            summary.wall_seconds,
            summary.particle_steps_per_second / 1e6
        );
    }
    match ended {
        End::Completed if saved && summary_written.is_ok() => ExitCode::SUCCESS,
        End::Completed => ExitCode::from(EXIT_OUTPUT),
        End::Failed(_) => {
            eprintln!("error: the run failed: {}", reason.unwrap_or_default());
            eprintln!("outputs so far are in {}", dir.display());
            ExitCode::from(EXIT_FAILED)
        }
        End::Interrupted(sig) => {
            if saved {
                eprintln!(
                    "airwater: interrupted by {}; continue with `airwater run --resume {}`",
                    signals::name(sig),
                    dir.display()
                );
            }
            ExitCode::from((128 + sig) as u8)
        }
        End::Output(e) => {
            eprintln!("error: {e}");
            eprintln!("outputs so far are in {}", dir.display());
            ExitCode::from(EXIT_OUTPUT)
        }
    }
}

/// The structured form of a step error.
fn failure_of(e: &StepError) -> Failure {
    let at = |kind: &str, time: f64, step: u64| Failure {
        kind: kind.into(),
        time,
        step,
        ..Default::default()
    };
    match e {
        StepError::LeftDomain {
            time,
            step,
            what,
            x,
            y,
        } => Failure {
            particle: Some(what.clone()),
            position: Some([*x, *y]),
            ..at("left_domain", *time, *step)
        },
        StepError::NonFinite { time, step, .. } => at("non_finite", *time, *step),
        StepError::TimeStepTooSmall { time, step, .. } => at("time_step", *time, *step),
        StepError::Crossed {
            time,
            step,
            what,
            x,
            y,
            ..
        } => Failure {
            particle: Some(what.clone()),
            position: Some([*x, *y]),
            ..at("crossing", *time, *step)
        },
        StepError::BodyOverlap {
            time,
            step,
            what,
            x,
            y,
        } => Failure {
            particle: Some(what.clone()),
            position: Some([*x, *y]),
            ..at("body_overlap", *time, *step)
        },
    }
}

/// The key results of `summary.json`.
fn results(
    sim: &Simulation,
    probes: &[(String, Vector)],
) -> serde_json::Map<String, serde_json::Value> {
    let diag = Diagnostics::of(sim);
    let mut results = serde_json::Map::new();
    results.insert("max_speed".into(), diag.max_speed.into());
    results.insert("crossings".into(), diag.crossings.into());
    results.insert("kinetic_energy".into(), diag.kinetic_energy.into());
    for (f, d) in sim.fluids.iter().zip(&diag.fluids) {
        let f = &f.name;
        results.insert(format!("mass_{f}"), d.mass.into());
        results.insert(format!("rho_min_{f}"), d.rho_min.into());
        results.insert(format!("rho_max_{f}"), d.rho_max.into());
    }
    for (name, x) in probes {
        if let Some(p) = sim.probe_gauge_pressure(*x) {
            results.insert(format!("probe_{name}"), p.into());
        }
    }
    for b in &sim.bodies {
        let n = &b.name;
        results.insert(format!("body_{n}_x"), b.pos.x.into());
        results.insert(format!("body_{n}_y"), b.pos.y.into());
        results.insert(format!("body_{n}_theta"), b.theta.into());
        results.insert(format!("body_{n}_vy"), b.vel.y.into());
        results.insert(format!("body_{n}_fy"), b.force.y.into());
    }
    results
}
