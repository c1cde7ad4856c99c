//! Progress of a run: the settling phase and the run each with their own fraction, speed and ETA.
//! On a terminal a bar; when stderr is not a terminal (a batch log) one line per 10 % of a phase or
//! per minute: time, step, dt, particle-steps/s and ETA.

use airwater_core::Simulation;
use airwater_core::Vector;
use airwater_io::driver::Monitor;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// A plain line at least this often when stderr is not a terminal.
const LINE_EVERY: Duration = Duration::from_secs(60);

/// Reports the progress of a run, and asks it to stop on a signal.
pub struct Progress {
    bar: Option<ProgressBar>,
    quiet: bool,
    end_time: f64,
    settle_time: f64,
    particles: f64,
    /// The phase now (settling or not), its start (wall clock, the phase's clock, steps).
    settling: Option<bool>,
    phase_start: Instant,
    phase_t0: f64,
    phase_steps: u64,
    /// The next tenth of the phase that gets a plain line, and the last line's time.
    next_tenth: u32,
    last_line: Instant,
}

impl Progress {
    /// A reporter for a run to `end_time` \[s\] after `settle_time` \[s\] of settling, of `particles`
    /// particles.
    pub fn new(end_time: f64, settle_time: f64, particles: usize, quiet: bool) -> Self {
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let bar =
                ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::stderr_with_hz(4));
            bar.set_style(
                ProgressStyle::with_template("{bar:30.cyan/blue} {msg}").expect("static template"),
            );
            bar
        });
        Self {
            bar,
            quiet,
            end_time,
            settle_time,
            particles: particles as f64,
            settling: None,
            phase_start: Instant::now(),
            phase_t0: 0.0,
            phase_steps: 0,
            next_tenth: 1,
            last_line: Instant::now(),
        }
    }

    /// Updates the display after `steps` steps of this session.
    pub fn update<V: Vector>(&mut self, sim: &Simulation<V>, steps: u64) {
        if self.quiet {
            return;
        }
        let settling = sim.settling();
        let now = Instant::now();
        // The phase's own clock: settling runs from −settle_time to 0, the run from 0 to the end.
        let (t, of) = if settling {
            (sim.time + self.settle_time, self.settle_time)
        } else {
            (sim.time, self.end_time)
        };
        if self.settling != Some(settling) {
            self.settling = Some(settling);
            self.phase_start = now;
            self.phase_t0 = t;
            self.phase_steps = steps;
            self.next_tenth = 1;
        }
        let done = (t / of).clamp(0.0, 1.0);
        let done = if done.is_finite() { done } else { 0.0 };
        let elapsed = now.duration_since(self.phase_start).as_secs_f64().max(1e-9);
        let eta = elapsed * (of - t).max(0.0) / (t - self.phase_t0);
        let rate = (steps - self.phase_steps) as f64 * self.particles / elapsed;
        let msg = format!(
            "{}{t:.4} of {of:.4} s ({:.0} %) | step {} | dt = {:.2e} s | {:.2} M particle-steps/s | ETA {}",
            if settling { "settling " } else { "t = " },
            100.0 * done,
            sim.step_count,
            sim.dt,
            rate / 1e6,
            format_eta(eta)
        );
        match &self.bar {
            Some(bar) => {
                bar.set_position((done * 1000.0) as u64);
                bar.set_message(msg);
            }
            None => {
                let tenth = (done * 10.0 + 1e-9).floor() as u32;
                if tenth >= self.next_tenth || now.duration_since(self.last_line) >= LINE_EVERY {
                    self.next_tenth = tenth + 1;
                    self.last_line = now;
                    eprintln!("airwater: {msg}");
                }
            }
        }
    }

    /// Clears the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

impl<V: Vector> Monitor<V> for Progress {
    fn stop(&mut self) -> Option<i32> {
        crate::signals::received()
    }

    fn progress(&mut self, sim: &Simulation<V>, steps: u64) {
        self.update(sim, steps);
    }
}

fn format_eta(s: f64) -> String {
    if !s.is_finite() {
        return "--".into();
    }
    let s = s.round() as u64;
    format!("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
}
