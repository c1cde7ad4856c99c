//! Observations of a simulation off the step: interpolated and particle gauge pressures, and the
//! mean neighbour counts.

use super::Simulation;
use crate::math::{Real, Vector};

impl<V: Vector> Simulation<V> {
    /// Gauge pressure `P − P_bg` at a point by Shepard-normalised SPH interpolation \[Pa\], or `None`
    /// when no fluid particle is within the kernel support or the point is outside the domain.
    pub fn probe_gauge_pressure(&self, x: V) -> Option<Real> {
        self.grid.coords(x)?;
        let fp = &self.particles;
        let (mut num, mut den) = (0.0, 0.0);
        for range in self.grid.all_fluid_ranges(x) {
            for b in range {
                let w = self.kernel.w((x - fp.pos[b]).length());
                if w > 0.0 {
                    let vol = fp.mass[b] / fp.rho[b];
                    num += vol * w * (fp.p[b] - self.fluids[fp.fluid[b] as usize].p_bg);
                    den += vol * w;
                }
            }
        }
        (den > 0.0).then(|| num / den)
    }

    /// Mean number of fluid and of boundary neighbours per fluid particle within the kernel support
    /// (the particle itself excluded), at the current positions. Counted on demand, off the step.
    pub fn mean_neighbours(&self) -> (Real, Real) {
        let fp = &self.particles;
        let bp = &self.boundary;
        let support2 = self.kernel.support() * self.kernel.support();
        let (mut fluid, mut boundary) = (0usize, 0usize);
        for (a, &x_a) in fp.pos[..self.len()].iter().enumerate() {
            for range in self.grid.all_fluid_ranges(x_a) {
                fluid += range
                    .filter(|&b| b != a && (x_a - fp.pos[b]).length_squared() < support2)
                    .count();
            }
            for range in self.grid.boundary_ranges(x_a) {
                boundary += self.grid.boundary_order[range]
                    .iter()
                    .filter(|&&k| (x_a - bp.pos[k as usize]).length_squared() < support2)
                    .count();
            }
        }
        let n = self.len().max(1) as Real;
        (fluid as Real / n, boundary as Real / n)
    }

    /// Gauge pressure of particle `i` \[Pa\].
    pub fn gauge_pressure(&self, i: usize) -> Real {
        self.particles.p[i] - self.fluids[self.particles.fluid[i] as usize].p_bg
    }
}
