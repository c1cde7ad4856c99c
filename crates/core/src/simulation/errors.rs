//! Why a step fails: [`StepError`], and the simulation's constructors of its values, which name the
//! particle at fault.

use super::Simulation;
use crate::math::{Real, Vector};

/// Why a step failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StepError {
    /// A particle left the domain.
    #[error("at t = {time:.6} s (step {step}) {what} left the domain at {at} m")]
    LeftDomain {
        /// Time \[s\].
        time: Real,
        /// Step.
        step: u64,
        /// Which particle ("fluid particle 12 (water)").
        what: String,
        /// Where \[m\].
        at: Place,
    },
    /// A velocity or density became NaN, infinite or non-positive.
    #[error("at t = {time:.6} s (step {step}) {what}")]
    NonFinite {
        /// Time \[s\].
        time: Real,
        /// Step.
        step: u64,
        /// What and where.
        what: String,
    },
    /// The time step fell below its floor.
    #[error(
        "at t = {time:.6} s (step {step}) the time step {dt:.3e} s fell below the floor {floor:.3e} s ({why})"
    )]
    TimeStepTooSmall {
        /// Time \[s\].
        time: Real,
        /// Step.
        step: u64,
        /// The step \[s\].
        dt: Real,
        /// The floor \[s\].
        floor: Real,
        /// The particle that limits it.
        why: String,
    },
    /// A fluid particle crossed a boundary line while [`Simulation::stop_on_crossing`] is set (the
    /// step is complete: the state is consistent).
    #[error(
        "at t = {time:.6} s (step {step}) {what} crossed a boundary line at {at} m (the line through {boundary}; {crossings} crossing(s) in this step; set run.stop_on_crossing = false to count them only)"
    )]
    Crossed {
        /// Time \[s\] (after the step).
        time: Real,
        /// Step (after the step).
        step: u64,
        /// Which particle ("fluid particle 12 (water)").
        what: String,
        /// Which boundary particle's line ("boundary particle 345 at (1.2000, 0.5000) m").
        boundary: String,
        /// Where the fluid particle is \[m\].
        at: Place,
        /// Crossings counted in the step.
        crossings: u64,
    },
    /// A body overlaps a wall or another body.
    #[error("at t = {time:.6} s (step {step}) {what} at {at} m")]
    BodyOverlap {
        /// Time \[s\].
        time: Real,
        /// Step.
        step: u64,
        /// Which body and what it hit.
        what: String,
        /// Where \[m\].
        at: Place,
    },
}

/// A point named in an error: its coordinates \[m\], printed `(x, y)` or `(x, y, z)` to 0.1 mm.
#[derive(Clone, Debug, PartialEq)]
pub struct Place(pub Vec<Real>);

impl Place {
    /// The place of `p`.
    pub fn of<V: Vector>(p: V) -> Self {
        Self((0..V::DIM).map(|i| p.axis(i)).collect())
    }
}

impl std::fmt::Display for Place {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let parts: Vec<String> = self.0.iter().map(|x| format!("{x:.4}")).collect();
        write!(f, "({})", parts.join(", "))
    }
}

impl StepError {
    /// A body came too close to a wall or another body.
    pub(super) fn overlap<V: Vector>(time: Real, step: u64, what: String, at: V) -> Self {
        Self::BodyOverlap {
            time,
            step,
            what,
            at: Place::of(at),
        }
    }
}
impl<V: Vector> Simulation<V> {
    pub(super) fn crossed(&self, found: Option<(usize, usize)>, crossings: u64) -> StepError {
        let fp = &self.particles;
        let (what, boundary, x) = match found {
            Some((a, k)) => (
                format!(
                    "fluid particle {} ({})",
                    fp.id[a], self.fluids[fp.fluid[a] as usize].name
                ),
                format!(
                    "boundary particle {k} at {} m",
                    Place::of(self.boundary.pos[k])
                ),
                fp.pos[a],
            ),
            None => (
                "a fluid particle".to_owned(),
                "a boundary particle".to_owned(),
                V::splat(Real::NAN),
            ),
        };
        StepError::Crossed {
            time: self.time,
            step: self.step_count,
            what,
            boundary,
            at: Place::of(x),
            crossings,
        }
    }
    pub(super) fn non_finite(&self, what: &str) -> StepError {
        let fp = &self.particles;
        let bad = (0..self.len())
            .find(|&i| !(fp.vel[i].is_finite() && fp.rho[i].is_finite() && fp.rho[i] > 0.0));
        let whereabouts = match bad {
            Some(i) => format!(
                ": fluid particle {} ({}) at {} m, ρ = {:.4e}, v = ({})",
                fp.id[i],
                self.fluids[fp.fluid[i] as usize].name,
                Place::of(fp.pos[i]),
                fp.rho[i],
                (0..V::DIM)
                    .map(|d| format!("{:.3e}", fp.vel[i].axis(d)))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            None => String::new(),
        };
        StepError::NonFinite {
            time: self.time,
            step: self.step_count,
            what: format!("{what}{whereabouts}"),
        }
    }
    pub(super) fn describe_fastest(&self) -> String {
        let fp = &self.particles;
        if fp.is_empty() {
            return "no fluid particles".into();
        }
        let i = (0..self.len())
            .max_by(|&a, &b| {
                fp.acc[a]
                    .length_squared()
                    .total_cmp(&fp.acc[b].length_squared())
            })
            .unwrap_or(0);
        format!(
            "largest acceleration {:.3e} m/s² on fluid particle {} ({}) at {} m",
            fp.acc[i].length(),
            fp.id[i],
            self.fluids[fp.fluid[i] as usize].name,
            Place::of(fp.pos[i])
        )
    }
}
