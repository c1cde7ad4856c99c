//! Observations of a simulation off the step: interpolated and particle gauge pressures, the
//! mean neighbour counts, and the gas particle of the emptiest support away from the walls.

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

    /// Of the gas particles with no boundary particle within the kernel's support, the one whose
    /// kernel sum `S_a = Σ_b V_b W_ab` (itself and every fluid neighbour) is the least, with that
    /// sum; `None` if there is none. On the square lattice at h = 1.6 dx, `S` is 1.004 in the bulk
    /// and 0.735 on a flat free surface ([`crate::physics::void_closure`]): a gas well below 1
    /// away from every wall faces empty space, which its pressure (the atmosphere's at least)
    /// pushes it into. (Beside a wall the band fills the support, or a gap that a wall off the
    /// lattice leaves, which the gas closes.)
    pub fn emptiest_gas_support(&self) -> Option<(usize, Real)> {
        let fp = &self.particles;
        let bp = &self.boundary;
        let support2 = self.kernel.support() * self.kernel.support();
        let by_a_wall = |x_a: V| {
            self.grid.boundary_ranges(x_a).into_iter().any(|range| {
                self.grid.boundary_order[range]
                    .iter()
                    .any(|&k| (x_a - bp.pos[k as usize]).length_squared() < support2)
            })
        };
        let sum = |x_a: V| {
            let mut s = 0.0;
            for range in self.grid.all_fluid_ranges(x_a) {
                for b in range {
                    s += fp.mass[b] / fp.rho[b] * self.kernel.w((x_a - fp.pos[b]).length());
                }
            }
            s
        };
        (0..self.len())
            .filter(|&a| self.fluids[fp.fluid[a] as usize].is_gas() && !by_a_wall(fp.pos[a]))
            .map(|a| (a, sum(fp.pos[a])))
            .min_by(|x, y| x.1.total_cmp(&y.1))
    }

    /// Gauge pressure of particle `i` \[Pa\].
    pub fn gauge_pressure(&self, i: usize) -> Real {
        self.particles.p[i] - self.fluids[self.particles.fluid[i] as usize].p_bg
    }
}
