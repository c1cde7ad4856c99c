//! The run driver: steps a [`Simulation`] to its end time, a failure, a stop request or a number of
//! steps, and hands it to its [`Output`]s on their clocks ([`Schedule`]). `airwater run`,
//! `validate` and `bench` and the tests all step through it.
//!
//! Each step of the loop, in this order: the outputs due on the output clock (every
//! `output_interval` of simulated time from t = 0; not while settling), those due on the body
//! clock (`body_interval`), the end test, the checkpoint clock (every `checkpoint_interval`; 0: at
//! every output time), the stop request, the step. A failed step gets one last row and snapshot; a
//! run that completes off the output grid gets its row and snapshot at the end time, written after
//! the final checkpoint (a resume cuts them and writes them again, so a longer `end_time` on
//! resume continues exactly).
//!
//! Every output is one [`Output`]: opened fresh or for a resume by an [`Open`] function (the
//! standard ones: [`outputs::standard`]), it writes on its schedule, records its resume bookkeeping
//! in the [`RunState`] of a checkpoint ([`Output::mark`]) and finishes at the end. A new output
//! format is one file with one `Open` function, and one line in [`outputs::standard`].

pub mod out_dir;
pub mod outputs;
mod summary_output;

pub use summary_output::{results, signal_name};

use crate::checkpoint::RunState;
use crate::error::IoError;
use crate::snapshots::SnapshotFormat;
use airwater_core::{Simulation, StepError, Vec2, Vector};
use std::path::Path;
use std::time::Instant;

/// Slack on every clock comparison [s]: `k × interval` may miss the time it means by an ulp.
const SLACK: f64 = 1e-12;

/// When and how long a run goes: the case's `run` and `output` clocks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plan {
    /// Simulated end time \[s\] (`f64::INFINITY`: until `max_steps`).
    pub end_time: f64,
    /// Series rows and snapshots every this much simulated time \[s\].
    pub output_interval: f64,
    /// `bodies.csv` rows every this much simulated time \[s\].
    pub body_interval: f64,
    /// A checkpoint every this much simulated time \[s\]; 0: at every output time.
    pub checkpoint_interval: f64,
    /// Stop (completed) after this many steps of this session.
    pub max_steps: Option<u64>,
}

/// When an [`Output`] is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Schedule {
    /// Every `output_interval` from t = 0, at a failure and at an end time off the grid.
    Output,
    /// Every `body_interval` from t = 0, at a failure and at an end time off the grid.
    Bodies,
    /// Every `checkpoint_interval`, and in [`Output::finish`] at the end (before the others).
    Checkpoint,
    /// Every this many steps of the session (settling included).
    Steps(u64),
    /// Only [`Output::finish`].
    End,
}

/// One output of a run. Every method but [`Output::name`] has a default that does nothing (the
/// schedule's, [`Schedule::End`], calls no [`Output::write`]).
pub trait Output<V: Vector = Vec2> {
    /// A short name for messages ("diagnostics.csv", "checkpoint", "pictures").
    fn name(&self) -> &'static str;

    /// When [`Output::write`] is called (by default only [`Output::finish`] is).
    fn schedule(&self) -> Schedule {
        Schedule::End
    }

    /// Called once all outputs are open, before the first step: a resumed output cuts its files
    /// back to the checkpoint here (so that a resume refused while opening changes nothing), a
    /// fresh one may write its first file.
    fn start(&mut self) -> Result<(), IoError> {
        Ok(())
    }

    /// Writes at one time of its schedule. `state` is the loop's state; its marks (series lengths,
    /// snapshot list, wall time) are filled for [`Schedule::Checkpoint`] only.
    fn write(&mut self, sim: &Simulation<V>, state: &RunState) -> Result<(), IoError> {
        let _ = (sim, state);
        Ok(())
    }

    /// Records what a resume needs to continue this output (series lengths, the snapshot list).
    fn mark(&self, state: &mut RunState) {
        let _ = state;
    }

    /// At the end of the run, whatever the end.
    fn finish(&mut self, sim: &Simulation<V>, ending: &Ending<'_>) -> Result<(), IoError> {
        let _ = (sim, ending);
        Ok(())
    }
}

/// What the outputs of a run are opened with.
#[derive(Clone, Copy, Debug)]
pub struct Setup<'a, V: Vector = Vec2> {
    /// The output directory.
    pub dir: &'a Path,
    /// The simulation as built (or restored).
    pub sim: &'a Simulation<V>,
    /// The case's name.
    pub case_name: &'a str,
    /// The resolved case as TOML (`case.toml`, and the checkpoint's copy).
    pub case_toml: &'a str,
    /// The probes: name and point.
    pub probes: &'a [(String, V)],
    /// The snapshot format.
    pub snapshots: SnapshotFormat,
    /// The checkpoint's loop state, when the run resumes.
    pub resume: Option<&'a RunState>,
}

/// Opens one output for `setup` (fresh, or for a resume); `None` where the run has nothing for it
/// (no probes, no bodies, no snapshots).
pub type Open<V = Vec2> = fn(&Setup<'_, V>) -> Result<Option<Box<dyn Output<V>>>, IoError>;

/// Opens the outputs `opens` in order. Nothing is changed on disk before [`Driver::start`] for a
/// resume; a fresh output may create its file here.
pub fn open<V: Vector>(
    setup: &Setup<'_, V>,
    opens: &[Open<V>],
) -> Result<Vec<Box<dyn Output<V>>>, IoError> {
    let mut v = Vec::with_capacity(opens.len());
    for open in opens {
        if let Some(o) = open(setup)? {
            v.push(o);
        }
    }
    Ok(v)
}

/// How a run ended.
#[derive(Debug)]
pub enum End {
    /// Reached the end time (or `max_steps`).
    Completed,
    /// A step failed.
    Failed(StepError),
    /// A stop was asked for, by this signal.
    Interrupted(i32),
    /// An output could not be written.
    Output(IoError),
}

/// The end of a run as the final outputs see it.
#[derive(Debug)]
pub struct Ending<'a> {
    /// How it ended.
    pub end: &'a End,
    /// The loop's state with every mark: what the final checkpoint holds.
    pub state: &'a RunState,
    /// Wall-clock seconds over all sessions so far.
    pub wall_seconds: f64,
    /// Particle-steps (force evaluations) per second from t = 0 of this session [1/s].
    pub particle_steps_per_second: f64,
}

/// Asked by the driver between steps.
pub trait Monitor<V: Vector = Vec2> {
    /// A signal number when the run should stop now.
    fn stop(&mut self) -> Option<i32> {
        None
    }

    /// After each step, `steps` of them in this session.
    fn progress(&mut self, sim: &Simulation<V>, steps: u64) {
        let _ = (sim, steps);
    }
}

/// A monitor that never stops a run and shows nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct Unmonitored;

impl<V: Vector> Monitor<V> for Unmonitored {}

/// What a run did.
#[derive(Debug)]
pub struct Report {
    /// How it ended.
    pub end: End,
    /// Outputs that failed at the end: (name, error). An output error in the loop is the end
    /// instead ([`End::Output`]).
    pub errors: Vec<(&'static str, IoError)>,
    /// Outputs that failed to write the last row at a failure (the failure stays the end).
    pub warnings: Vec<IoError>,
    /// Wall-clock seconds over all sessions.
    pub wall_seconds: f64,
    /// Particle-steps per second from t = 0 of this session [1/s].
    pub particle_steps_per_second: f64,
    /// Steps of this session.
    pub steps: u64,
}

impl Report {
    /// Whether output `name` failed at the end.
    pub fn failed(&self, name: &str) -> bool {
        self.errors.iter().any(|(n, _)| *n == name)
    }
}

/// The time loop with its clocks and its outputs.
pub struct Driver<V: Vector = Vec2> {
    plan: Plan,
    outputs: Vec<Box<dyn Output<V>>>,
    /// The loop's indices and last output times (marks filled on demand).
    state: RunState,
    wall_before: f64,
    session: Instant,
}

impl<V: Vector> Driver<V> {
    /// A driver for `outputs` from the checkpoint's state `resume`, or from the start.
    pub fn new(plan: Plan, outputs: Vec<Box<dyn Output<V>>>, resume: Option<&RunState>) -> Self {
        let mut state = resume.cloned().unwrap_or_default();
        state.resumes += u32::from(resume.is_some());
        // The marks are the outputs' own, gathered at each checkpoint.
        state.snapshots.clear();
        state.series.clear();
        Self {
            plan,
            outputs,
            wall_before: state.wall_seconds,
            state,
            session: Instant::now(),
        }
    }

    /// Starts every output ([`Output::start`]), in order.
    pub fn start(&mut self) -> Result<(), IoError> {
        self.outputs.iter_mut().try_for_each(|o| o.start())
    }

    /// The loop's state with every output's marks, as a checkpoint holds it.
    pub fn run_state(&self) -> RunState {
        let mut s = self.state.clone();
        for o in &self.outputs {
            o.mark(&mut s);
        }
        s.wall_seconds = self.wall_before + self.session.elapsed().as_secs_f64();
        s
    }

    /// Writes the outputs on `schedule`.
    fn write(&mut self, sim: &Simulation<V>, schedule: Schedule) -> Result<(), IoError> {
        let full = (schedule == Schedule::Checkpoint).then(|| self.run_state());
        let Self { outputs, state, .. } = self;
        let given = full.as_ref().unwrap_or(state);
        for o in outputs.iter_mut().filter(|o| o.schedule() == schedule) {
            o.write(sim, given)?;
        }
        match schedule {
            Schedule::Output => state.last_output = Some(sim.time),
            Schedule::Bodies => state.last_body = Some(sim.time),
            _ => {}
        }
        Ok(())
    }

    /// Writes the outputs on [`Schedule::Steps`] due after `steps` steps.
    fn write_steps(&mut self, sim: &Simulation<V>, steps: u64) -> Result<(), IoError> {
        let Self { outputs, state, .. } = self;
        for o in outputs.iter_mut() {
            if let Schedule::Steps(k) = o.schedule()
                && k > 0
                && steps.is_multiple_of(k)
            {
                o.write(sim, state)?;
            }
        }
        Ok(())
    }

    fn has(&self, schedule: Schedule) -> bool {
        self.outputs.iter().any(|o| o.schedule() == schedule)
    }

    /// The output and body clocks at the current time.
    fn clocks(&mut self, sim: &Simulation<V>) -> Result<(), IoError> {
        if sim.settling() {
            return Ok(());
        }
        let (interval, bodies) = (self.plan.output_interval, self.plan.body_interval);
        if interval.is_finite() && sim.time >= self.state.output_index as f64 * interval - SLACK {
            self.write(sim, Schedule::Output)?;
            self.state.output_index += 1;
            if self.plan.checkpoint_interval == 0.0 {
                self.state.next_checkpoint = sim.time;
            }
        }
        if bodies.is_finite() && sim.time >= self.state.body_index as f64 * bodies - SLACK {
            self.write(sim, Schedule::Bodies)?;
            self.state.body_index += 1;
        }
        Ok(())
    }

    /// The checkpoint clock at the current time.
    fn checkpoint_clock(&mut self, sim: &Simulation<V>) -> Result<(), IoError> {
        if sim.settling() || sim.time < self.state.next_checkpoint - SLACK {
            return Ok(());
        }
        let every = self.plan.checkpoint_interval;
        self.state.next_checkpoint = if every > 0.0 {
            ((sim.time / every).floor() + 1.0) * every
        } else {
            f64::INFINITY
        };
        self.write(sim, Schedule::Checkpoint)
    }

    /// Runs from the current state of `sim` to the end and finishes every output.
    pub fn run(mut self, sim: &mut Simulation<V>, monitor: &mut dyn Monitor<V>) -> Report {
        let steps_at_start = sim.step_count;
        let mut evaluations_at_start = sim.force_evaluations;
        let mut timed_from = Instant::now();
        let by_steps = self
            .outputs
            .iter()
            .any(|o| matches!(o.schedule(), Schedule::Steps(_)));
        let mut warnings = Vec::new();
        let end = loop {
            if !sim.settling() && self.state.output_index == 0 {
                // Speed is measured from t = 0 (the settling phase is reported apart).
                evaluations_at_start = sim.force_evaluations;
                timed_from = Instant::now();
            }
            if let Err(e) = self.clocks(sim) {
                break End::Output(e);
            }
            let steps = sim.step_count - steps_at_start;
            if sim.time >= self.plan.end_time - SLACK
                || self.plan.max_steps.is_some_and(|m| steps >= m)
            {
                break End::Completed;
            }
            if let Err(e) = self.checkpoint_clock(sim) {
                break End::Output(e);
            }
            if let Some(sig) = monitor.stop() {
                break End::Interrupted(sig);
            }
            if let Err(e) = sim.step() {
                // Keep what the run reached: one last row and snapshot at the failure.
                for s in [Schedule::Output, Schedule::Bodies] {
                    if let Err(io) = self.write(sim, s) {
                        warnings.push(io);
                    }
                }
                break End::Failed(e);
            }
            let steps = sim.step_count - steps_at_start;
            if by_steps && let Err(e) = self.write_steps(sim, steps) {
                break End::Output(e);
            }
            monitor.progress(sim, steps);
        };
        let seconds = timed_from.elapsed().as_secs_f64();
        let evaluations = sim.force_evaluations - evaluations_at_start;
        let rate = if seconds > 0.0 {
            evaluations as f64 / seconds
        } else {
            0.0
        };
        let mut report = self.finish(sim, end, rate);
        report.warnings = warnings;
        report.steps = sim.step_count - steps_at_start;
        report
    }

    /// The final checkpoint, the row and snapshot at an end time off the grid, then every other
    /// output's [`Output::finish`].
    fn finish(&mut self, sim: &Simulation<V>, end: End, rate: f64) -> Report {
        let mut errors = Vec::new();
        let state = self.run_state();
        let ending = |wall: f64| Ending {
            end: &end,
            state: &state,
            wall_seconds: wall,
            particle_steps_per_second: rate,
        };
        for o in &mut self.outputs {
            if o.schedule() == Schedule::Checkpoint
                && let Err(e) = o.finish(sim, &ending(state.wall_seconds))
            {
                errors.push((o.name(), e));
            }
        }
        if matches!(end, End::Completed) && !sim.settling() {
            let pending = [
                (Schedule::Output, self.state.last_output),
                (Schedule::Bodies, self.state.last_body),
            ];
            for (schedule, last) in pending {
                if last != Some(sim.time)
                    && self.has(schedule)
                    && let Err(e) = self.write(sim, schedule)
                {
                    errors.push(("the outputs at the end time", e));
                }
            }
        }
        let wall = self.wall_before + self.session.elapsed().as_secs_f64();
        for o in &mut self.outputs {
            if o.schedule() != Schedule::Checkpoint
                && let Err(e) = o.finish(sim, &ending(wall))
            {
                errors.push((o.name(), e));
            }
        }
        Report {
            end,
            errors,
            warnings: Vec::new(),
            wall_seconds: wall,
            particle_steps_per_second: rate,
            steps: 0,
        }
    }
}
