//! Progress of a run: a bar on a terminal (simulated time of end time, steps/s, particle-steps/s,
//! ETA); when stderr is not a terminal, a plain line every few seconds instead.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Reports the progress of a run.
pub struct Progress {
    bar: Option<ProgressBar>,
    quiet: bool,
    start: Instant,
    last_line: Instant,
    end_time: f64,
    particles: u64,
}

impl Progress {
    /// A reporter for a run to `end_time` [s] of `particles` particles.
    pub fn new(end_time: f64, particles: usize, quiet: bool) -> Self {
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
            start: Instant::now(),
            last_line: Instant::now(),
            end_time,
            particles: particles as u64,
        }
    }

    /// Updates the display at simulated time `t` after `steps` steps.
    pub fn update(&mut self, t: f64, steps: u64, settling: bool) {
        if self.quiet {
            return;
        }
        let now = Instant::now();
        let elapsed = now.duration_since(self.start).as_secs_f64().max(1e-9);
        let sps = steps as f64 / elapsed;
        let frac = if settling {
            0.0
        } else {
            (t / self.end_time).clamp(0.0, 1.0)
        };
        let eta = if frac > 0.0 {
            elapsed * (1.0 - frac) / frac
        } else {
            f64::NAN
        };
        let phase = if settling { "settling, " } else { "" };
        let msg = format!(
            "{phase}t = {t:.4} of {:.4} s | {sps:.0} steps/s | {:.2} M particle-steps/s | ETA {}",
            self.end_time,
            sps * self.particles as f64 / 1e6,
            format_eta(eta)
        );
        match &self.bar {
            Some(bar) => {
                bar.set_position((frac * 1000.0) as u64);
                bar.set_message(msg);
            }
            None => {
                if now.duration_since(self.last_line) >= Duration::from_secs(5) {
                    self.last_line = now;
                    eprintln!("{msg}");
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

fn format_eta(s: f64) -> String {
    if !s.is_finite() {
        return "--".into();
    }
    let s = s.round() as u64;
    format!("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
}
