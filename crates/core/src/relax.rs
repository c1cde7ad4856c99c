//! A relaxed start (ours; `resolution.relax`): the interior particles of chosen fluids (the gases)
//! moved off the square lattice into a stable arrangement before the run.
//!
//! Why: under a pressure `P` above the reference the pressure term subtracts, the term acts on a
//! particle arrangement as the pair potential `(2P/ρ) V W(r)`, and the square lattice is a saddle
//! of it ([`crate::physics::momentum`]): alternate columns slide along each other at
//! `γ = 0.179 √(P/ρ)/dx`, 30 times faster in air than in water at the same pressure. The rising
//! bubble's air is 7 kPa above the background (γ ≈ 1,400 /s at dx = 0.01): its lattice comes apart
//! within milliseconds of the start and stirs the interface. A relaxed arrangement is a minimum of
//! that potential, so the instability has nothing to release.
//!
//! How (after the particle relaxation of SPHinXsys, Zhu, Zhang & Hu 2021): every moving particle is
//! first displaced by a pseudo-random `ξ dx` (`|ξ| ≤ JITTER`, deterministic by index), which takes
//! it off the saddle; then each iteration descends `E = ½ Σ_ab V_a V_b W_ab` with momentum,
//!
//! `u_a ← μ u_a − κ h² Σ_b V_b ∇_a W_ab`,  `x_a ← x_a + u_a` (each `|u_a| ≤ STEP_CAP dx`),
//!
//! the sum over every fluid particle and every boundary particle (the walls' bands complete each
//! support beside a wall, so a particle there is held off it as inside the fluid). Only the
//! interior moves: a particle with another fluid in its support stays on the lattice, and so does
//! one with an incomplete support (a free surface, which the descent would spread: at h = 1.3 dx a
//! wedge tank's open top let the air out of the domain). Other fluids and boundary particles do not
//! move; no move brings a particle within `WALL_GAP dx` of a boundary particle, nor farther than
//! `MAX_SHIFT dx` from its lattice point (guards).
//!
//! The step `κ h²` is set by a single particle displaced in a complete lattice, whose restoring
//! sum is `Σ_b V ∇∇W_ab δ ≈ −V ∇∇W(0) δ = 1.09 δ/h²` at h = 1.6 dx: κ = 0.3 takes a third of
//! the displacement per iteration, safely below the limit of collective modes. In 3D the sum is
//! `0.51 δ/h²` (it scales as `V W(0)`), and the step is longer by the ratio. The descent stalls
//! in a glass: on a 30 × 30 block in a band (the unit test) the rms of `h |Σ_b V_b ∇W_ab|` falls
//! from 0.052 after the jitter to 3.7e-4 in 200 iterations, 8.9e-5 in 1,000, 6.7e-5 in 2,000 while
//! the particles keep drifting (mean shift 0.23, 0.34, 0.39 dx).
//!
//! Measured (1,000 iterations; the frozen interface is a choice by measurement):
//! - still tank with air, largest speed over 1 s (limit 0.049 m/s): 0.044 at dx = 0.02 (0.042 on
//!   the lattice), 0.052 at dx = 0.025 (0.056). Relaxing the interface too: 0.063 and 0.055; with
//!   200 iterations and every particle within 0.5 dx of its lattice point: 0.168 and 0.119.
//! - rising bubble, dx = R/10: initial acceleration 8.93 m/s² against 9.04 in its tank (9.38 on the
//!   lattice, whose start was sped up by air fingers); relaxing the interface too: 10.76.

use crate::kernel::WendlandC2;
use crate::math::{Real, Vector};
use rayon::prelude::*;

/// Largest initial displacement of a moving particle \[dx\].
pub const JITTER: Real = 0.1;
/// Step of the descent over `h²` (see the module doc).
pub const KAPPA: Real = 0.3;
/// Momentum of the descent.
pub const MU: Real = 0.8;
/// Largest move of one iteration \[dx\].
pub const STEP_CAP: Real = 0.1;
/// Largest distance from the lattice point \[dx\].
pub const MAX_SHIFT: Real = 3.0;
/// A particle whose Shepard sum `Σ_b V_b W_ab` (itself and the boundary particles included) is
/// below this fraction of a complete lattice's has an incomplete support and stays: below a flat
/// free surface the fraction is 0.732, 0.971, 1.000 in the first three layers at h = 1.6 dx,
/// 0.786, 0.995, 1.000 at 1.3 dx, 0.649, 0.873, 0.975, 0.9986 at 2.5 dx.
pub const FULL_SUPPORT: Real = 0.999;
/// No move brings a particle nearer than this to a boundary particle \[dx\]: the walls' hard core
/// reaches 0.9 dx ([`crate::physics::boundary_force`]), and the lattice's first layer stands
/// 1.0 dx from the band.
pub const WALL_GAP: Real = 0.9;

/// What a relaxation did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RelaxReport {
    /// Particles moved.
    pub moved: usize,
    /// Iterations run.
    pub iterations: usize,
    /// `h |Σ_b V_b ∇W_ab|` of the moving particles on the lattice after the jitter: largest and
    /// root-mean-square (a complete square lattice has 0 before the jitter).
    pub residual_start: (Real, Real),
    /// The same after the last iteration.
    pub residual_end: (Real, Real),
    /// Mean and largest distance moved from the lattice point \[dx\].
    pub shift: (Real, Real),
}

/// Relaxes the particles of the fluids with `moves[f]` (see the module doc) over `iterations`
/// iterations: `pos`, `fluid` and `volume` are the fluid particles' positions, fluids and volumes,
/// `fixed` the boundary particles (volume `fixed_volume` each), `dx` the lattice spacing, `h` the
/// smoothing length.
#[allow(clippy::too_many_arguments)]
pub fn relax<V: Vector>(
    pos: &mut [V],
    fluid: &[u16],
    moves: &[bool],
    volume: &[Real],
    fixed: &[V],
    fixed_volume: Real,
    dx: Real,
    h: Real,
    iterations: usize,
) -> RelaxReport {
    let n = pos.len();
    let kernel = WendlandC2::of::<V>(h);
    if n == 0 || iterations == 0 || !moves.contains(&true) {
        return RelaxReport::default();
    }
    let fixed_bins = (!fixed.is_empty()).then(|| Bins::new(fixed, kernel.support()));
    let gap2 = (WALL_GAP * dx).powi(2);
    let near_wall = |p: V| {
        fixed_bins
            .as_ref()
            .is_some_and(|f| f.any_within(p, fixed, gap2, |_| true))
    };
    let ids = interior(
        pos,
        fluid,
        moves,
        volume,
        fixed,
        fixed_volume,
        fixed_bins.as_ref(),
        dx,
        &kernel,
    );
    if ids.is_empty() {
        return RelaxReport::default();
    }
    let origin: Vec<V> = ids.iter().map(|&a| pos[a]).collect();
    for (k, &a) in ids.iter().enumerate() {
        let p = pos[a] + jitter::<V>(k as u64) * (JITTER * dx);
        if !near_wall(p) {
            pos[a] = p;
        }
    }
    // Every point: fluid particles first, then the fixed ones.
    let mut points: Vec<V> = pos.iter().chain(fixed).copied().collect();
    let vols: Vec<Real> = volume
        .iter()
        .copied()
        .chain(std::iter::repeat_n(fixed_volume, fixed.len()))
        .collect();
    let descent = Descent {
        ids: &ids,
        origin: &origin,
        vols: &vols,
        kernel: &kernel,
        dx,
        h,
    };
    let (residual_start, residual_end) = descent.run(&mut points, iterations, near_wall);
    let (mut mean, mut max) = (0.0, 0.0 as Real);
    for (k, &a) in ids.iter().enumerate() {
        pos[a] = points[a];
        let d = (points[a] - origin[k]).length() / dx;
        mean += d;
        max = max.max(d);
    }
    RelaxReport {
        moved: ids.len(),
        iterations,
        residual_start,
        residual_end,
        shift: (mean / ids.len() as Real, max),
    }
}

/// The particles that move: those of a moving fluid with no other fluid in their support and a
/// full support (fluid and fixed particles together).
#[allow(clippy::too_many_arguments)]
fn interior<V: Vector>(
    pos: &[V],
    fluid: &[u16],
    moves: &[bool],
    volume: &[Real],
    fixed: &[V],
    fixed_volume: Real,
    fixed_bins: Option<&Bins<V>>,
    dx: Real,
    kernel: &WendlandC2,
) -> Vec<usize> {
    let s2 = kernel.support() * kernel.support();
    let all = Bins::new(pos, kernel.support());
    // A particle stays where another fluid is in its support (the interface keeps the lattice's
    // alignment with it: relaxed against a uniform pressure, the air beside water is out of
    // balance with the water's hydrostatic pressure) or where its support is not full (a free
    // surface, which the descent would spread).
    let complete = FULL_SUPPORT * lattice_sum::<V>(kernel, dx);
    let full = |a: usize| {
        let p = pos[a];
        let inside = all.kernel_sum(p, pos, |b| volume[b], kernel);
        let beside = fixed_bins.map_or(0.0, |f| f.kernel_sum(p, fixed, |_| fixed_volume, kernel));
        inside + beside >= complete
    };
    (0..pos.len())
        .filter(|&a| {
            moves[fluid[a] as usize]
                && !all.any_within(pos[a], pos, s2, |b| fluid[b] != fluid[a])
                && full(a)
        })
        .collect()
}

/// The descent of the moving particles `ids` (lattice points `origin`) among all the points (of
/// volumes `vols`).
struct Descent<'a, V: Vector> {
    ids: &'a [usize],
    origin: &'a [V],
    vols: &'a [Real],
    kernel: &'a WendlandC2,
    dx: Real,
    h: Real,
}

impl<V: Vector> Descent<'_, V> {
    /// The gradient sum on every moving particle.
    fn sum(&self, grid: &Bins<V>, points: &[V], force: &mut [V]) {
        force.par_iter_mut().enumerate().for_each(|(k, f)| {
            let a = self.ids[k];
            *f = grid.gradient_sum(a, points, self.vols, self.kernel);
        });
    }

    /// The largest and the rms of `h |force|`.
    fn residual(&self, force: &[V]) -> (Real, Real) {
        let (mut max, mut sq) = (0.0 as Real, 0.0);
        for f in force {
            let r = f.length() * self.h;
            max = max.max(r);
            sq += r * r;
        }
        (max, (sq / force.len() as Real).sqrt())
    }

    /// Runs `iterations` iterations on `points`; the residuals before and after.
    fn run(
        &self,
        points: &mut [V],
        iterations: usize,
        near_wall: impl Fn(V) -> bool,
    ) -> ((Real, Real), (Real, Real)) {
        let (ids, origin, dx, h) = (self.ids, self.origin, self.dx, self.h);
        let mut grid = Bins::new(points, self.kernel.support());
        let mut u = vec![V::ZERO; ids.len()];
        let mut force = vec![V::ZERO; ids.len()];
        self.sum(&grid, points, &mut force);
        let residual_start = self.residual(&force);
        // The restoring sum scales as `V W(0)`: 1.09/h² in 2D, 0.51/h² in 3D at h = 1.6 dx, so
        // the 3D step is longer by their ratio and takes the same third per iteration.
        let restoring = |k: &WendlandC2, d: i32| k.w(0.0) * dx.powi(d);
        let ratio = restoring(&WendlandC2::new(h), 2) / restoring(self.kernel, V::DIM as i32);
        let step = KAPPA * h * h * ratio;
        let cap = STEP_CAP * dx;
        for it in 0..iterations {
            if it > 0 {
                grid.rebin(points);
                self.sum(&grid, points, &mut force);
            }
            for (k, &a) in ids.iter().enumerate() {
                let mut du = u[k] * MU - force[k] * step;
                if du.length() > cap {
                    du *= cap / du.length();
                }
                let mut p = points[a] + du;
                let off = p - origin[k];
                if off.length() > MAX_SHIFT * dx {
                    p = origin[k] + off * (MAX_SHIFT * dx / off.length());
                }
                if near_wall(p) {
                    p = points[a];
                }
                u[k] = p - points[a];
                points[a] = p;
            }
        }
        grid.rebin(points);
        self.sum(&grid, points, &mut force);
        (residual_start, self.residual(&force))
    }
}

/// `Σ V W` at a point of a complete square (cubic) lattice of spacing `dx` (itself included).
fn lattice_sum<V: Vector>(k: &WendlandC2, dx: Real) -> Real {
    let n = (k.support() / dx).ceil() as i64;
    let depth = if V::DIM == 3 { n } else { 0 };
    let volume = dx.powi(V::DIM as i32);
    let mut sum = 0.0;
    for i in -n..=n {
        for j in -n..=n {
            for l in -depth..=depth {
                let at = [i, j, l];
                let r = V::from_axes(|c| dx * at[c] as Real).length();
                sum += volume * k.w(r);
            }
        }
    }
    sum
}

/// A deterministic displacement in the unit disc (ball) for particle `k` (splitmix64).
fn jitter<V: Vector>(k: u64) -> V {
    let mut s = k
        .wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add(0x2545_F491_4F6C_DD1D);
    let mut next = || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as Real / (1u64 << 53) as Real
    };
    if V::DIM == 2 {
        let (r, t) = (next().sqrt(), next() * std::f64::consts::TAU);
        let d = [r * t.cos(), r * t.sin()];
        V::from_axes(|c| d[c])
    } else {
        let (r, cos, t) = (
            next().cbrt(),
            2.0 * next() - 1.0,
            next() * std::f64::consts::TAU,
        );
        let sin = (1.0 - cos * cos).sqrt();
        let d = [r * sin * t.cos(), r * sin * t.sin(), r * cos];
        V::from_axes(|c| d[c])
    }
}

/// Points binned by square (cubic) cells of the support's size (a counting sort).
struct Bins<V: Vector> {
    lo: V,
    cell: Real,
    /// Cells along each axis (1 along z in 2D).
    n: [usize; 3],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl<V: Vector> Bins<V> {
    fn new(points: &[V], cell: Real) -> Self {
        let (lo, hi) = points
            .iter()
            .fold((V::splat(Real::MAX), V::splat(Real::MIN)), |(l, h), &p| {
                (l.min(p), h.max(p))
            });
        // A cell of room below; points beyond the grid are binned into its edge cells.
        let lo = lo - V::splat(cell);
        let n = [0, 1, 2].map(|c| {
            if c < V::DIM {
                ((hi.axis(c) - lo.axis(c)) / cell) as usize + 2
            } else {
                1
            }
        });
        let mut b = Self {
            lo,
            cell,
            n,
            start: vec![0; n[0] * n[1] * n[2] + 1],
            items: vec![0; points.len()],
        };
        b.rebin(points);
        b
    }

    fn coords(&self, p: V) -> [usize; 3] {
        let c = (p - self.lo) / self.cell;
        [0, 1, 2].map(|a| {
            if a < V::DIM {
                (c.axis(a).max(0.0) as usize).min(self.n[a] - 1)
            } else {
                0
            }
        })
    }

    fn cell_of(&self, p: V) -> usize {
        let [i, j, l] = self.coords(p);
        (l * self.n[1] + j) * self.n[0] + i
    }

    fn rebin(&mut self, points: &[V]) {
        self.start.fill(0);
        for &p in points {
            let c = self.cell_of(p);
            self.start[c + 1] += 1;
        }
        for c in 1..self.start.len() {
            self.start[c] += self.start[c - 1];
        }
        let mut fill = self.start.clone();
        for (k, &p) in points.iter().enumerate() {
            let c = self.cell_of(p);
            self.items[fill[c] as usize] = k as u32;
            fill[c] += 1;
        }
    }

    /// The points in the 3 × 3 (× 3) cells around `p`, as rows of contiguous cells along x.
    fn rows(&self, p: V) -> impl Iterator<Item = &[u32]> + '_ {
        let [i, j, l] = self.coords(p);
        let [nx, ny, nz] = self.n;
        let around = |c: usize, n: usize| c.saturating_sub(1)..=(c + 1).min(n - 1);
        around(l, nz).flat_map(move |ll| {
            around(j, ny).map(move |jj| {
                let row = (ll * ny + jj) * nx;
                let (c0, c1) = (row + i.saturating_sub(1), row + (i + 1).min(nx - 1));
                &self.items[self.start[c0] as usize..self.start[c1 + 1] as usize]
            })
        })
    }

    /// Whether some point `b` with `pick(b)` lies nearer than `sqrt(r2)` to `p`.
    fn any_within(&self, p: V, points: &[V], r2: Real, pick: impl Fn(usize) -> bool) -> bool {
        self.rows(p).flatten().any(|&b| {
            let b = b as usize;
            pick(b) && (p - points[b]).length_squared() < r2
        })
    }

    /// `Σ_b vol(b) W(|p − x_b|)` over every point `b`.
    fn kernel_sum(&self, p: V, points: &[V], vol: impl Fn(usize) -> Real, k: &WendlandC2) -> Real {
        let mut sum = 0.0;
        for row in self.rows(p) {
            for &b in row {
                let b = b as usize;
                sum += vol(b) * k.w((p - points[b]).length());
            }
        }
        sum
    }

    /// `Σ_b V_b ∇_a W_ab` over every point `b ≠ a`.
    fn gradient_sum(&self, a: usize, points: &[V], vols: &[Real], k: &WendlandC2) -> V {
        let p = points[a];
        let s2 = k.support() * k.support();
        let mut f = V::ZERO;
        for row in self.rows(p) {
            for &b in row {
                let b = b as usize;
                let r = p - points[b];
                let r2 = r.length_squared();
                if b != a && r2 < s2 {
                    f += r * (vols[b] * k.dw_dr_over_r(r2.sqrt()));
                }
            }
        }
        f
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec2;

    /// A block of particles inside a band of fixed ones three layers deep, all on one lattice.
    pub(super) fn boxed(n: usize, dx: Real) -> (Vec<Vec2>, Vec<Vec2>) {
        let (mut inner, mut band) = (Vec::new(), Vec::new());
        for i in -3..(n as i64 + 3) {
            for j in -3..(n as i64 + 3) {
                let p = Vec2::new(i as Real + 0.5, j as Real + 0.5) * dx;
                if (0..n as i64).contains(&i) && (0..n as i64).contains(&j) {
                    inner.push(p);
                } else {
                    band.push(p);
                }
            }
        }
        (inner, band)
    }

    fn block_relax(
        pos: &mut [Vec2],
        fluid: &[u16],
        band: &[Vec2],
        dx: Real,
        it: usize,
    ) -> RelaxReport {
        let vol = vec![dx * dx; pos.len()];
        relax(
            pos,
            fluid,
            &[false, true],
            &vol,
            band,
            dx * dx,
            dx,
            1.6 * dx,
            it,
        )
    }

    #[test]
    fn a_relaxed_block_is_off_the_lattice_and_in_balance() {
        let dx = 0.01;
        let (mut pos, band) = boxed(30, dx);
        let fluid = vec![1; pos.len()];
        let r = block_relax(&mut pos, &fluid, &band, dx, 200);
        assert_eq!(r.moved, 900);
        // The jitter's imbalance is taken away: the rms residual falls a hundredfold.
        assert!(r.residual_end.1 < 0.01 * r.residual_start.1, "{r:?}");
        // Off the lattice by more than the jitter (its mean is 2/3 of its largest).
        assert!(r.shift.0 > JITTER && r.shift.1 <= MAX_SHIFT, "{r:?}");
        // Nothing nearer a fixed particle or another than half a dx.
        for (a, &p) in pos.iter().enumerate() {
            for &q in band.iter().chain(pos[a + 1..].iter()) {
                assert!((p - q).length() > 0.5 * dx, "{p:?} {q:?}");
            }
        }
    }

    #[test]
    fn the_interface_and_a_free_surface_stay_on_the_lattice() {
        let dx = 0.01;
        let (lattice, band) = boxed(30, dx);
        // Fluid 0 (held) in the lowest 10 rows, fluid 1 above; the band's top rows taken away, so
        // that fluid 1 has a free surface at the top.
        let fluid: Vec<u16> = lattice.iter().map(|p| u16::from(p.y > 10.0 * dx)).collect();
        let band: Vec<Vec2> = band.into_iter().filter(|p| p.y < 30.0 * dx).collect();
        let mut pos = lattice.clone();
        let r = block_relax(&mut pos, &fluid, &band, dx, 200);
        let support = 3.2 * dx;
        for (a, (&p, &q)) in pos.iter().zip(&lattice).enumerate() {
            let near_other = q.y > 10.0 * dx && q.y < 10.0 * dx + support;
            let surface_rows = q.y > 28.0 * dx;
            if fluid[a] == 0 || near_other || surface_rows {
                assert_eq!(p, q, "particle {a} at {q:?} moved");
            }
        }
        // Fluid 1's interior (rows 14 to 27 of 30, but not beside the side walls' corners) moved.
        assert!(r.moved >= 30 * 13 && r.shift.0 > JITTER, "{r:?}");
    }

    #[test]
    fn a_relaxed_cube_is_off_the_lattice_and_in_balance_in_3d() {
        use crate::math::Vec3;
        let (dx, n) = (0.01, 12_i64);
        let (mut pos, mut band) = (Vec::new(), Vec::new());
        for i in -3..n + 3 {
            for j in -3..n + 3 {
                for k in -3..n + 3 {
                    let p = (Vec3::new(i as Real, j as Real, k as Real) + 0.5) * dx;
                    let inside = [i, j, k].iter().all(|c| (0..n).contains(c));
                    if inside { pos.push(p) } else { band.push(p) }
                }
            }
        }
        let fluid = vec![1; pos.len()];
        let vol = vec![dx * dx * dx; pos.len()];
        let r = relax(
            &mut pos,
            &fluid,
            &[false, true],
            &vol,
            &band,
            dx.powi(3),
            dx,
            1.6 * dx,
            200,
        );
        // Every particle has a complete support (the band completes it), so all move.
        assert_eq!(r.moved, (n * n * n) as usize);
        // The jitter's imbalance is taken away, as in 2D.
        assert!(r.residual_end.1 < 0.01 * r.residual_start.1, "{r:?}");
        assert!(r.shift.0 > JITTER && r.shift.1 <= MAX_SHIFT, "{r:?}");
        for (a, &p) in pos.iter().enumerate() {
            for &q in band.iter().chain(pos[a + 1..].iter()) {
                assert!((p - q).length() > 0.5 * dx, "{p:?} {q:?}");
            }
        }
    }
}
