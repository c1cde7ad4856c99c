//! Wall-clock time per phase of [`crate::Simulation::step`], for `airwater bench`.
//!
//! Off by default (`Simulation::phase_times` is `None`); when on, each phase costs one
//! `Instant::now()` (tens of nanoseconds per step, never inside a particle loop).

use std::time::Instant;

/// Seconds spent in each phase of the step since the accumulator was switched on.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhaseTimes {
    /// Neighbour search: binning, counting sort and the reordering of every field \[s\].
    pub neighbours: f64,
    /// The continuity pass (fluid and boundary neighbours, crossings) \[s\].
    pub continuity: f64,
    /// Equation of state and the momentum pass \[s\].
    pub momentum: f64,
    /// Time-step limit, kicks, drift, density update, settling damping \[s\].
    pub integration: f64,
    /// Rigid bodies: poses, boundary-particle placement, reaction forces \[s\].
    pub bodies: f64,
    /// Outputs, added by the caller that writes them \[s\].
    pub output: f64,
}

impl PhaseTimes {
    /// The sum of every phase \[s\].
    pub fn total(&self) -> f64 {
        self.neighbours
            + self.continuity
            + self.momentum
            + self.integration
            + self.bodies
            + self.output
    }

    /// The phases by name, in the order of the step.
    pub fn named(&self) -> [(&'static str, f64); 6] {
        [
            ("neighbours", self.neighbours),
            ("continuity", self.continuity),
            ("momentum", self.momentum),
            ("integration", self.integration),
            ("bodies", self.bodies),
            ("output", self.output),
        ]
    }
}

/// A stopwatch that is free when off: `lap` returns the seconds since the last lap.
pub(crate) struct Lap(Option<Instant>);

impl Lap {
    pub(crate) fn new(on: bool) -> Self {
        Self(on.then(Instant::now))
    }

    #[inline]
    pub(crate) fn lap(&mut self) -> f64 {
        match &mut self.0 {
            None => 0.0,
            Some(t) => {
                let now = Instant::now();
                let s = (now - *t).as_secs_f64();
                *t = now;
                s
            }
        }
    }
}
