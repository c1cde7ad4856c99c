//! `airwater run`: load a case, build it, step it to the end time through the run driver
//! ([`airwater_io::driver`]) and write the outputs of the output contract (README.md, Outputs):
//! `case.toml`, `diagnostics.csv`, `probes.csv`, snapshots, `summary.json` — and `checkpoint.bin`,
//! from which `airwater run --resume DIR` continues a run that was interrupted, killed or stopped,
//! bit for bit as if it had never stopped.
//!
//! **Before the build** the output directory is checked: one that holds another run's files is
//! refused (exit 2) unless `--force`, which removes those files and only those after the build; one
//! that cannot be created or written, or has no room for the first snapshot, is exit 3.
//!
//! **Checkpoints** go to `DIR/checkpoint.bin` every `run.checkpoint_interval` of simulated time
//! (0, the default: at every output time), at the end, on SIGINT/SIGTERM and on a failure. A
//! checkpoint holds the resolved case, the simulation state and the loop's state (the next output
//! index, the snapshot list and the byte length of every series file). A resume rebuilds the
//! simulation from the stored case, restores the state, checks every series against its recorded
//! length, then cuts them back to it (rows written after the checkpoint are dropped and written
//! again, identically) and goes on; a resume refused changes no file. Only `run.end_time`,
//! `run.checkpoint_interval` and `run.stop_on_crossing` may be changed on resume: they do not
//! change the state.
//!
//! **Ends** and exit codes ([`EXIT_CODES`]): completed 0; failed 1 (NaN, a particle left the
//! domain, the time step fell below its floor, a crossing of a boundary line with
//! `run.stop_on_crossing`; the last row and snapshot, a checkpoint and `summary.json` with status
//! `failed` are written); bad input 2; an output that cannot be written 3 (before the build, or
//! mid-run with the same best-effort summary); interrupted `128 + signal` (130 SIGINT, 143 SIGTERM).

use crate::progress::Progress;
use crate::signals;
use crate::{EXIT_BAD_INPUT, EXIT_FAILED, EXIT_OUTPUT};
use airwater_case::Case;
use airwater_core::math::Vec3;
use airwater_core::relax::RelaxReport;
use airwater_core::{Simulation, Vec2, Vector};
use airwater_io::driver::out_dir::{
    SNAPSHOT_BYTES_PER_PARTICLE, check_writable, clear_previous_run, previous_run,
};
use airwater_io::driver::outputs::standard;
use airwater_io::driver::{self, Driver, End, Plan, Report, Setup};
use airwater_io::summary::Status;
use airwater_io::{RunState, SnapshotFormat, read_checkpoint};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The exit codes of `airwater run`, as `run --help` lists them.
pub const EXIT_CODES: &str = "Exit codes:
  0        completed
  1        the run failed (NaN, left the domain, time step, crossing): outputs kept, summary.json says why
  2        bad input: case file, --set, arguments, an --out holding another run's files (without
           --force), or a checkpoint that cannot be resumed
  3        an output cannot be written (unwritable directory, full disk), before the build or mid-run
  130/143  interrupted by SIGINT/SIGTERM (128 + signal): checkpoint written, resume with --resume DIR
           (during the set-up: nothing written)";

/// Arguments of `airwater run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// A built-in case name (see `airwater cases`) or a TOML case file [default: dam-break].
    #[arg(conflicts_with = "resume")]
    pub case: Option<String>,
    /// Output directory (default `out/<case name>`). One holding another run's files is refused
    /// without --force.
    #[arg(long, conflicts_with = "resume")]
    pub out: Option<PathBuf>,
    /// Replace the files of an earlier run in --out (case.toml, the series, particles/, pictures/,
    /// plots/, summary.json, checkpoint.bin; nothing else).
    #[arg(long, conflicts_with = "resume")]
    pub force: bool,
    /// Continue the run in DIR from DIR/checkpoint.bin, appending to its outputs. Only
    /// `--set run.end_time=…`, `run.checkpoint_interval=…` and `run.stop_on_crossing=…` may go with it.
    #[arg(long, value_name = "DIR")]
    pub resume: Option<PathBuf>,
    /// Override a case key by its dotted path, e.g. `--set run.end_time=0.05` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Number of threads (default: all cores; at most 4 × the cores).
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
    // First: a signal during the set-up exits at once.
    if let Err(e) = signals::install() {
        eprintln!("warning: cannot catch SIGINT/SIGTERM ({e}); an interrupt will not checkpoint");
    }
    if let Some(n) = args.threads {
        if let Err(m) = crate::check_threads(n) {
            eprintln!("error: {m}");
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
    let start = match &args.resume {
        None => fresh(&args),
        Some(dir) => resume(dir, &args.set),
    };
    let fail = |(code, message): StartError| {
        eprintln!("error: {message}");
        ExitCode::from(code)
    };
    match start {
        Ok(Started::Two(mut start)) => {
            start.pictures = !args.no_pictures;
            execute(start, args.quiet)
        }
        Ok(Started::Three(mut start)) => {
            start.pictures = !args.no_pictures;
            execute(start, args.quiet)
        }
        Err(e) => fail(e),
    }
}

/// A start in the case's dimension.
enum Started {
    Two(Start<Vec2>),
    Three(Start<Vec3>),
}

/// Everything a run starts from: a fresh build, or a rebuild restored from a checkpoint.
pub(crate) struct Start<V: Vector = Vec2> {
    case: Case,
    sim: Simulation<V>,
    probes: Vec<(String, V)>,
    dir: PathBuf,
    /// The checkpoint's loop state, for a resume.
    resume: Option<RunState>,
    /// What the relaxed start did (printed with the run's first line).
    relaxed: RelaxReport,
    /// Remove an earlier run's files from `dir` first.
    force: bool,
    /// Draw the last snapshot and plot the series at the end.
    pictures: bool,
}

type StartError = (u8, String);

impl<V: Vector> Start<V> {
    /// A fresh run of a built case into `dir`, replacing an earlier run there (for `validate`,
    /// which owns its directories).
    pub(crate) fn fresh(case: Case, built: airwater_case::Built<V>, dir: PathBuf) -> Self {
        Start {
            case,
            sim: built.simulation,
            probes: built.probes,
            dir,
            resume: None,
            relaxed: built.relaxed,
            force: true,
            pictures: false,
        }
    }
}

/// Refuses (exit 2) a `dir` that holds another run's files without `force`, and (exit 3) one that
/// cannot take the run's first snapshot.
fn check_out_dir(dir: &Path, case: &Case, force: bool) -> Result<(), StartError> {
    let earlier = previous_run(dir);
    if !earlier.is_empty() && !force {
        let names: Vec<String> = earlier
            .iter()
            .take(4)
            .map(|p| p.strip_prefix(dir).unwrap_or(p).display().to_string())
            .collect();
        return Err((
            EXIT_BAD_INPUT,
            format!(
                "{} holds the files of another run ({}{}); choose another --out, or add --force \
                 to replace them (only a run's files are removed)",
                dir.display(),
                names.join(", "),
                if earlier.len() > names.len() {
                    ", …"
                } else {
                    ""
                }
            ),
        ));
    }
    let e = case.estimate();
    let particles = e.fluid_particles + e.boundary_particles;
    let bytes = if case.output.snapshots == airwater_case::Snapshots::None || !particles.is_finite()
    {
        0
    } else {
        (particles as u64).saturating_mul(SNAPSHOT_BYTES_PER_PARTICLE)
    };
    check_writable(dir, bytes).map_err(|e| (EXIT_OUTPUT, e.to_string()))
}

fn fresh(args: &RunArgs) -> Result<Started, StartError> {
    let source = args.case.as_deref().unwrap_or("dam-break");
    let case =
        airwater_case::load(source, &args.set).map_err(|e| (EXIT_BAD_INPUT, e.to_string()))?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&case.name));
    check_out_dir(&dir, &case, args.force)?;
    if !args.quiet {
        for line in airwater_case::coarse::coarse_features(&case) {
            eprintln!("warning: {line}");
        }
    }
    // A build's error names the case; the file (or built-in name) goes before it.
    let bad = |e: airwater_case::CaseError| (EXIT_BAD_INPUT, format!("{source}: {e}"));
    if case.dimension() == 3 {
        if !args.quiet {
            eprintln!("airwater: placing the particles (3D) …");
        }
        let built = case.build_3d().map_err(bad)?;
        return Ok(Started::Three(Start {
            force: args.force,
            ..Start::fresh(case, built, dir)
        }));
    }
    let built = case
        .build_observed(&mut |stage| {
            if !args.quiet {
                eprintln!("airwater: {stage} …");
            }
        })
        .map_err(bad)?;
    Ok(Started::Two(Start {
        force: args.force,
        pictures: true,
        ..Start::fresh(case, built, dir)
    }))
}

fn resume(dir: &Path, sets: &[String]) -> Result<Started, StartError> {
    // The checkpoint of a 3D run does not decode as a 2D one (its vectors have three numbers).
    match resume_in::<Vec2>(dir, sets) {
        Ok(start) => Ok(Started::Two(start)),
        Err(two) => match resume_in::<Vec3>(dir, sets) {
            Ok(start) => Ok(Started::Three(start)),
            Err(_) => Err(two),
        },
    }
}

/// A resume from the checkpoint in `dir`, read as a run in the space of `V`.
fn resume_in<V: Vector + Built>(dir: &Path, sets: &[String]) -> Result<Start<V>, StartError> {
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
    let checkpoint = read_checkpoint::<V>(dir).map_err(|e| bad(e.to_string()))?;
    let origin = dir.join(airwater_io::CHECKPOINT_FILE);
    let case = airwater_case::parse(&checkpoint.case_toml, &origin.display().to_string(), sets)
        .map_err(|e| bad(e.to_string()))?;
    let built = V::build(&case).map_err(|e| bad(e.to_string()))?;
    let mut sim = built.simulation;
    sim.restore(checkpoint.sim)
        .map_err(|e| bad(e.to_string()))?;
    // A finished run ends a part of a step past its end time: only a new end time is checked.
    let new_end = sets.iter().any(|s| {
        s.split_once('=')
            .is_some_and(|(k, _)| k.trim() == "run.end_time")
    });
    if new_end && case.run.end_time < sim.time {
        return Err(bad(format!(
            "run.end_time = {} s is before the checkpoint's time {:.6} s; a resume goes on from \
             there (give a later one with --set run.end_time=…)",
            case.run.end_time, sim.time
        )));
    }
    Ok(Start {
        case,
        sim,
        probes: built.probes,
        dir: dir.to_path_buf(),
        resume: Some(checkpoint.run),
        relaxed: RelaxReport::default(),
        force: false,
        pictures: true,
    })
}

fn snapshot_format(s: airwater_case::Snapshots) -> SnapshotFormat {
    use airwater_case::Snapshots;
    match s {
        Snapshots::Vtu => SnapshotFormat::Vtu,
        Snapshots::Csv => SnapshotFormat::Csv,
        Snapshots::None => SnapshotFormat::None,
    }
}

/// The driver's clocks of `case`.
pub(crate) fn plan(case: &Case) -> Plan {
    Plan {
        end_time: case.run.end_time,
        output_interval: case.run.output_interval,
        body_interval: case
            .output
            .body_interval
            .unwrap_or(case.run.output_interval),
        checkpoint_interval: case.run.checkpoint_interval,
        max_steps: None,
    }
}

/// Opens the outputs of `start` into a driver, ready to run. A resume whose outputs do not fit
/// its checkpoint is bad input (2), and has changed nothing; any other failure is exit 3.
fn prepare<V: Vector>(
    start: &Start<V>,
    case_toml: &str,
    quiet: bool,
) -> Result<Driver<V>, StartError> {
    let dir = &start.dir;
    let output = |e: &dyn std::fmt::Display| (EXIT_OUTPUT, e.to_string());
    std::fs::create_dir_all(dir).map_err(|e| {
        output(&format!(
            "cannot create the output directory {}: {e}",
            dir.display()
        ))
    })?;
    if start.resume.is_none() && start.force {
        clear_previous_run(dir).map_err(|e| output(&e))?;
    }
    let setup = Setup {
        dir,
        sim: &start.sim,
        case_name: &start.case.name,
        case_toml,
        probes: &start.probes,
        snapshots: snapshot_format(start.case.output.snapshots),
        resume: start.resume.as_ref(),
    };
    let refused = |e: airwater_io::IoError| match start.resume {
        Some(_) => (
            EXIT_BAD_INPUT,
            format!("cannot resume from {}: {e}", dir.display()),
        ),
        None => output(&e),
    };
    let mut outputs = driver::open(&setup, &standard()).map_err(refused)?;
    if start.pictures {
        outputs.push(Box::new(crate::render::Pictures::new(dir, quiet)));
    }
    let mut driver = Driver::new(plan(&start.case), outputs, start.resume.as_ref());
    driver.start().map_err(refused)?;
    Ok(driver)
}

/// The run's first lines.
fn announce<V: Vector>(start: &Start<V>) {
    let (case, sim, relaxed) = (&start.case, &start.sim, &start.relaxed);
    eprintln!(
        "airwater: case `{}`: {} fluid and {} boundary particles, dx = {} m, settling {} s, to t = {} s -> {}{}",
        case.name,
        sim.len(),
        sim.boundary_len(),
        sim.settings.dx,
        sim.settings.settle_time,
        case.run.end_time,
        start.dir.display(),
        if start.resume.is_some() {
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

/// Runs from `start` to the end time, a failure or a signal, and returns the exit code.
pub(crate) fn execute<V: Vector>(start: Start<V>, quiet: bool) -> ExitCode {
    let case_toml = start.case.to_toml();
    let driver = match prepare(&start, &case_toml, quiet) {
        Ok(d) => d,
        Err((code, message)) => {
            eprintln!("error: {message}");
            return ExitCode::from(code);
        }
    };
    if !quiet {
        announce(&start);
    }
    let Start {
        case, mut sim, dir, ..
    } = start;
    let mut progress = Progress::new(
        case.run.end_time,
        sim.settings.settle_time,
        sim.len(),
        quiet,
    );
    signals::set_up_done();
    let report = driver.run(&mut sim, &mut progress);
    progress.finish();
    conclude(&report, &sim, &dir, quiet)
}

/// The last lines of a run and its exit code.
fn conclude<V: Vector>(report: &Report, sim: &Simulation<V>, dir: &Path, quiet: bool) -> ExitCode {
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    for (_, e) in &report.errors {
        eprintln!("error: {e}");
    }
    let status = report.end.status();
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
            report.wall_seconds,
            report.particle_steps_per_second / 1e6
        );
    }
    match &report.end {
        End::Completed if report.errors.is_empty() => ExitCode::SUCCESS,
        End::Completed => ExitCode::from(EXIT_OUTPUT),
        End::Failed(_) => {
            let reason = report.end.reason(sim, dir).unwrap_or_default();
            eprintln!("error: the run failed: {reason}");
            eprintln!("outputs so far are in {}", dir.display());
            ExitCode::from(EXIT_FAILED)
        }
        End::Interrupted(sig) => {
            if !report.failed("checkpoint") {
                eprintln!(
                    "airwater: interrupted by {}; continue with `airwater run --resume {}`",
                    driver::signal_name(*sig),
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

/// Whether `dir` holds a run `validate --reuse` can compare (its `summary.json`); the error says
/// what to do instead.
pub(crate) fn reusable(dir: &Path) -> Result<(), String> {
    if dir.join("summary.json").is_file() {
        Ok(())
    } else {
        Err(format!(
            "--reuse: {} holds no run to reuse (no summary.json); run `airwater validate` \
             with the same options without --reuse first",
            dir.display()
        ))
    }
}

/// A case built in the space of `V`: [`Case::build`] in 2D, [`Case::build_3d`] in 3D.
trait Built: Vector {
    fn build(case: &Case) -> Result<airwater_case::Built<Self>, airwater_case::CaseError>;
}

impl Built for Vec2 {
    fn build(case: &Case) -> Result<airwater_case::Built<Vec2>, airwater_case::CaseError> {
        case.build()
    }
}

impl Built for Vec3 {
    fn build(case: &Case) -> Result<airwater_case::Built<Vec3>, airwater_case::CaseError> {
        case.build_3d()
    }
}
