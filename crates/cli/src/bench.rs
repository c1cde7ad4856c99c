//! `airwater bench`: times the time loop of a case (setup excluded) and reports particle-steps per
//! second, nanoseconds per particle-step, mean neighbours, the share of each phase of the step and
//! the peak resident memory per particle.
//!
//! A particle-step is one evaluation of all forces on one particle (`Simulation::force_evaluations`):
//! each step of the kick–drift–kick scheme evaluates the momentum equation once per particle, after a
//! continuity-only pass over the same neighbours, so one particle-step costs one continuity and one
//! momentum neighbour sum (plus the sort, the equation of state and the integration). The one extra
//! momentum evaluation at the end of a settling phase counts as a particle-step too.
//!
//! Without a CASE the bench runs `dam-break-air` scaled to about 100,000 fluid particles; `--particles`
//! scales any case by setting `resolution.dx` to `dx (N_now/N)^(1/d)` in d dimensions (once more if
//! the first guess misses by more than 2 %). A 3D case runs in 3D.

use crate::space::Space;
use crate::{EXIT_BAD_INPUT, EXIT_FAILED};
use airwater_core::math::{Vec2, Vec3};
use airwater_core::{Diagnostics, PhaseTimes, Simulation, StepError, Vector};
use airwater_io::driver::{Driver, End, Output, Plan, Schedule, Unmonitored};
use airwater_io::{IoError, RunState};
use std::cell::Cell;
use std::process::ExitCode;
use std::rc::Rc;
use std::time::Instant;

/// The default case and size.
const DEFAULT_CASE: &str = "dam-break-air";
const DEFAULT_PARTICLES: usize = 100_000;
/// Default work: about this many particle-steps (at least [`MIN_STEPS`] steps).
const DEFAULT_WORK: f64 = 1e7;
const MIN_STEPS: u64 = 10;

/// Arguments of `airwater bench`.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// A built-in case name or a TOML case file (default: `dam-break-air` at about 100,000 particles).
    pub case: Option<String>,
    /// Scale the case's `resolution.dx` to about this many fluid particles (default: the case as it
    /// is, or 100,000 for the default case).
    #[arg(long)]
    pub particles: Option<usize>,
    /// Timed steps (default: about 10 million particle-steps, at least 10 steps).
    #[arg(long)]
    pub steps: Option<u64>,
    /// Untimed steps before the timed ones.
    #[arg(long, default_value_t = 2)]
    pub warmup: u64,
    /// Number of threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Compute the diagnostics (what `run` writes per output) every this many steps, timed as the
    /// output phase (default: never; the bench writes no files).
    #[arg(long, value_name = "K")]
    pub output_every: Option<u64>,
    /// The neighbour lists' skin over h (default: the solver's, `neighbours::SKIN_OVER_H`; 0 sorts
    /// and lists every step), to measure it.
    #[arg(long, value_name = "SKIN_OVER_H")]
    pub skin: Option<f64>,
    /// Override a case key by its dotted path (repeatable), before scaling.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Print one JSON object on stdout (the human report goes to stderr).
    #[arg(long)]
    pub json: bool,
}

/// Runs `airwater bench`.
pub fn main(args: BenchArgs) -> ExitCode {
    let threads = match args.threads {
        Some(n) => {
            if let Err(m) = crate::check_threads(n) {
                eprintln!("error: {m}");
                return ExitCode::from(EXIT_BAD_INPUT);
            }
            n
        }
        None => rayon::current_num_threads(),
    };
    if args.particles == Some(0) || args.steps == Some(0) {
        eprintln!("error: --particles and --steps must be at least 1");
        return ExitCode::from(EXIT_BAD_INPUT);
    }
    if let Some(skin) = args.skin
        && !(skin.is_finite() && skin >= 0.0)
    {
        eprintln!("error: --skin must be a number at least 0");
        return ExitCode::from(EXIT_BAD_INPUT);
    }
    let pool = match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: cannot start {threads} threads: {e}");
            return ExitCode::from(EXIT_FAILED);
        }
    };
    match pool.install(|| bench(&args, threads)) {
        Ok(report) => {
            report.print(args.json);
            ExitCode::SUCCESS
        }
        Err(Failure::BadInput(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(EXIT_BAD_INPUT)
        }
        Err(Failure::Run(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(EXIT_FAILED)
        }
    }
}

/// Why a bench did not finish: its input (exit 2), or a step (exit 1).
enum Failure {
    BadInput(anyhow::Error),
    Run(anyhow::Error),
}

struct Report {
    case: String,
    dx: f64,
    particles: usize,
    boundary_particles: usize,
    steps: u64,
    threads: usize,
    seconds: f64,
    cpu_seconds: Option<f64>,
    setup_seconds: f64,
    particle_steps: u64,
    neighbours: (f64, f64),
    phases: PhaseTimes,
    peak_rss: Option<u64>,
    loop_peak_rss: Option<u64>,
    simulated_time: f64,
    /// Cell sorts and neighbour-list builds in the timed loop.
    neighbour_builds: u64,
}

fn bad_input(e: &dyn std::fmt::Display) -> Failure {
    Failure::BadInput(anyhow::anyhow!("{e}"))
}

fn build<V: Space>(source: &str, sets: &[String]) -> Result<Simulation<V>, Failure> {
    let case = airwater_case::load(source, sets).map_err(|e| bad_input(&e))?;
    Ok(V::build(&case).map_err(|e| bad_input(&e))?.simulation)
}

/// Diagnostics every K steps, timed as the output phase (into `seconds`).
struct DiagnosticsEvery {
    k: u64,
    seconds: Rc<Cell<f64>>,
}

impl<V: Vector> Output<V> for DiagnosticsEvery {
    fn name(&self) -> &'static str {
        "diagnostics"
    }

    fn schedule(&self) -> Schedule {
        Schedule::Steps(self.k)
    }

    fn write(&mut self, sim: &Simulation<V>, _: &RunState) -> Result<(), IoError> {
        let t = Instant::now();
        std::hint::black_box(Diagnostics::of(sim));
        self.seconds
            .set(self.seconds.get() + t.elapsed().as_secs_f64());
        Ok(())
    }
}

/// Steps `sim` `steps` times through the run driver with `outputs`.
fn steps<V: Vector>(
    sim: &mut Simulation<V>,
    steps: u64,
    outputs: Vec<Box<dyn Output<V>>>,
) -> Result<(), StepError> {
    let plan = Plan {
        end_time: f64::INFINITY,
        output_interval: f64::INFINITY,
        body_interval: f64::INFINITY,
        checkpoint_interval: f64::INFINITY,
        max_steps: Some(steps),
    };
    match Driver::new(plan, outputs, None)
        .run(sim, &mut Unmonitored)
        .end
    {
        End::Failed(e) => Err(e),
        _ => Ok(()),
    }
}

fn bench(args: &BenchArgs, threads: usize) -> Result<Report, Failure> {
    let source = args.case.as_deref().unwrap_or(DEFAULT_CASE);
    let case = airwater_case::load(source, &args.set).map_err(|e| bad_input(&e))?;
    if case.dimension() == 3 {
        bench_in::<Vec3>(args, threads, source)
    } else {
        bench_in::<Vec2>(args, threads, source)
    }
}

fn bench_in<V: Space>(args: &BenchArgs, threads: usize, source: &str) -> Result<Report, Failure> {
    let target = args
        .particles
        .or(args.case.is_none().then_some(DEFAULT_PARTICLES));
    let setup = Instant::now();
    let mut sets = args.set.clone();
    let mut sim = build::<V>(source, &sets)?;
    if let Some(target) = target {
        // Particle count ~ 1/dx^d: two guesses at most (edges and setbacks make it not quite exact).
        for _ in 0..2 {
            let n = sim.len() as f64;
            if (n / target as f64 - 1.0).abs() <= 0.02 {
                break;
            }
            let dx = sim.settings.dx * (n / target as f64).powf(1.0 / V::DIM as f64);
            sets.retain(|s| !s.starts_with("resolution.dx="));
            sets.push(format!("resolution.dx={dx}"));
            drop(sim);
            sim = build(source, &sets)?;
        }
    }
    if let Some(skin) = args.skin {
        sim = sim
            .with_neighbour_skin(skin)
            .map_err(|e| Failure::BadInput(anyhow::anyhow!("{e}")))?;
    }
    let setup_seconds = setup.elapsed().as_secs_f64();
    let n = sim.len();
    let count = args
        .steps
        .unwrap_or_else(|| ((DEFAULT_WORK / n as f64).round() as u64).max(MIN_STEPS));
    steps(&mut sim, args.warmup, Vec::new())
        .map_err(|e| Failure::Run(anyhow::anyhow!("a warm-up step failed: {e}")))?;
    let setup_peak = peak_rss();
    let reset = reset_peak_rss();
    sim.phase_times = Some(PhaseTimes::default());
    let evaluations = sim.force_evaluations;
    let builds = sim.neighbour_builds;
    let (t0, step0) = (sim.time, sim.step_count);
    let output_seconds = Rc::new(Cell::new(0.0));
    let outputs: Vec<Box<dyn Output<V>>> = match args.output_every {
        Some(k) if k > 0 => vec![Box::new(DiagnosticsEvery {
            k,
            seconds: output_seconds.clone(),
        })],
        _ => Vec::new(),
    };
    let cpu0 = cpu_seconds();
    let start = Instant::now();
    steps(&mut sim, count, outputs).map_err(|e| {
        Failure::Run(anyhow::anyhow!(
            "step {} of the timed loop failed: {e}",
            sim.step_count - step0
        ))
    })?;
    let seconds = start.elapsed().as_secs_f64();
    let cpu = cpu0.zip(cpu_seconds()).map(|(a, b)| b - a);
    let loop_peak = peak_rss();
    let mut phases = sim.phase_times.take().unwrap_or_default();
    phases.output += output_seconds.get();
    Ok(Report {
        case: source.to_owned(),
        dx: sim.settings.dx,
        particles: n,
        boundary_particles: sim.boundary_len(),
        steps: count,
        threads,
        seconds,
        cpu_seconds: cpu,
        setup_seconds,
        particle_steps: sim.force_evaluations - evaluations,
        neighbours: sim.mean_neighbours(),
        phases,
        peak_rss: match (setup_peak, loop_peak) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        },
        loop_peak_rss: if reset { loop_peak } else { None },
        simulated_time: sim.time - t0,
        neighbour_builds: sim.neighbour_builds - builds,
    })
}

/// CPU time of all the threads of this process so far \[s\] (the run time in `/proc/self/task/*/schedstat`,
/// nanoseconds), where /proc is there. On a machine shared with other work the time loop's CPU time
/// moves far less than its wall-clock time.
fn cpu_seconds() -> Option<f64> {
    let mut ns = 0u64;
    for task in std::fs::read_dir("/proc/self/task").ok()? {
        let stat = std::fs::read_to_string(task.ok()?.path().join("schedstat")).ok()?;
        ns += stat.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(ns as f64 * 1e-9)
}

/// `VmHWM` (peak resident set) of this process \[bytes\], where /proc is there.
fn peak_rss() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Resets `VmHWM` to the current resident set (Linux `clear_refs` 5), so the loop's own peak can be
/// read apart from the setup's.
fn reset_peak_rss() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

impl Report {
    fn rate(&self) -> f64 {
        self.particle_steps as f64 / self.seconds
    }

    fn ns(&self) -> f64 {
        1e9 * self.seconds / self.particle_steps as f64
    }

    fn shares(&self) -> Vec<(&'static str, f64)> {
        let mut v: Vec<(&'static str, f64)> = self
            .phases
            .named()
            .iter()
            .map(|&(n, t)| (n, t / self.seconds))
            .collect();
        v.push(("other", 1.0 - self.phases.total() / self.seconds));
        v
    }

    fn per_particle(&self, bytes: Option<u64>) -> Option<f64> {
        bytes.map(|b| b as f64 / self.particles as f64)
    }

    fn print(&self, json: bool) {
        let text = self.text();
        if json {
            eprint!("{text}");
            println!("{}", self.json());
        } else {
            print!("{text}");
        }
    }

    fn text(&self) -> String {
        use std::fmt::Write;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "airwater bench: case `{}`, dx = {:.5} m, {} fluid + {} boundary particles, {} thread{}",
            self.case,
            self.dx,
            self.particles,
            self.boundary_particles,
            self.threads,
            if self.threads == 1 { "" } else { "s" }
        );
        let _ = writeln!(
            s,
            "  {} steps ({:.3e} s simulated) in {:.3} s (setup {:.2} s, not timed)",
            self.steps, self.simulated_time, self.seconds, self.setup_seconds
        );
        let _ = writeln!(
            s,
            "  {:.3} M particle-steps/s, {:.1} ns per particle-step",
            self.rate() / 1e6,
            self.ns()
        );
        if let Some(cpu) = self.cpu_seconds {
            let _ = writeln!(
                s,
                "  CPU time {cpu:.3} s over {} thread{}: {:.3} M particle-steps per CPU-second",
                self.threads,
                if self.threads == 1 { "" } else { "s" },
                self.particle_steps as f64 / cpu / 1e6
            );
        }
        let _ = writeln!(
            s,
            "  neighbours per particle: {:.1} fluid + {:.2} boundary; neighbour lists built {} times in {} steps",
            self.neighbours.0, self.neighbours.1, self.neighbour_builds, self.steps
        );
        let shares: Vec<String> = self
            .shares()
            .iter()
            .map(|(n, f)| format!("{n} {:.1} %", 100.0 * f))
            .collect();
        let _ = writeln!(s, "  time: {}", shares.join(", "));
        match self.per_particle(self.peak_rss) {
            Some(b) => {
                let _ = write!(
                    s,
                    "  peak resident memory: {:.1} MiB, {b:.0} bytes per particle",
                    self.peak_rss.unwrap_or(0) as f64 / (1u64 << 20) as f64
                );
                if let Some(l) = self.per_particle(self.loop_peak_rss) {
                    let _ = write!(s, " ({l:.0} in the time loop)");
                }
                let _ = writeln!(s);
            }
            None => {
                let _ = writeln!(s, "  peak resident memory: not available");
            }
        }
        s
    }

    fn json(&self) -> String {
        let mut phases = serde_json::Map::new();
        for (name, f) in self.shares() {
            phases.insert(name.into(), f.into());
        }
        let mut seconds = serde_json::Map::new();
        for (name, t) in self.phases.named() {
            seconds.insert(name.into(), t.into());
        }
        serde_json::json!({
            "case": self.case,
            "dx": self.dx,
            "particles": self.particles,
            "boundary_particles": self.boundary_particles,
            "steps": self.steps,
            "threads": self.threads,
            "seconds": self.seconds,
            "cpu_seconds": self.cpu_seconds,
            "particle_steps_per_cpu_second": self.cpu_seconds.map(|c| self.particle_steps as f64 / c),
            "setup_seconds": self.setup_seconds,
            "particle_steps": self.particle_steps,
            "particle_steps_per_second": self.rate(),
            "ns_per_particle_step": self.ns(),
            "neighbours_mean": self.neighbours.0 + self.neighbours.1,
            "neighbours_fluid_mean": self.neighbours.0,
            "neighbours_boundary_mean": self.neighbours.1,
            "phase_share": phases,
            "phase_seconds": seconds,
            "peak_rss_bytes": self.peak_rss,
            "peak_rss_bytes_per_particle": self.per_particle(self.peak_rss),
            "loop_peak_rss_bytes_per_particle": self.per_particle(self.loop_peak_rss),
            "simulated_time": self.simulated_time,
            "neighbour_builds": self.neighbour_builds,
        })
        .to_string()
    }
}
