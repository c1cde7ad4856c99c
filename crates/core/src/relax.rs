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
//! wedge tank's open top let the air out of the domain), and so does one the caller holds (the
//! build holds those whose support reaches a periodic face, which the descent does not see
//! across). Other fluids and boundary particles do not move; no move brings a particle within
//! `WALL_GAP dx` of a boundary particle, nor farther than `MAX_SHIFT dx` from its lattice point
//! (guards).
//!
//! The step `κ h²` is set by a single particle displaced in a complete lattice, whose restoring
//! sum is `Σ_b V ∇∇W_ab δ ≈ −V ∇∇W(0) δ = 1.09 δ/h²` at h = 1.6 dx: κ = 0.3 takes a third of
//! the displacement per iteration, safely below the limit of collective modes. In 3D the sum is
//! `0.51 δ/h²` (it scales as `V W(0)`), and the step is longer by the ratio. The descent stalls
//! in a glass: on a 30 × 30 block in a band (the unit test) the rms of `h |Σ_b V_b ∇W_ab|` falls
//! from 0.052 after the jitter to 3.7e-4 in 200 iterations, 8.9e-5 in 1,000, 6.7e-5 in 2,000 while
//! the particles keep drifting (mean shift 0.23, 0.34, 0.39 dx).
//!
//! The sums run over neighbour lists kept in the order of a scan of the support's bins, so they
//! are that scan's bit for bit over a fifth of its candidates in 3D. Setting up
//! the built-in `cone-entry-air` at dx = 10 mm (17,408 air particles relaxed) took 35 s of CPU on one
//! thread of a loaded 2-core AMD EPYC VM against 79 s with the scan (medians of 3).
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
/// The neighbour lists' reach beyond the support \[dx\]: they are built again once a particle
/// has moved 0.45 of it (69 times in 1,000 iterations of the cone case's air at dx = 15 mm; 0.1
/// and 0.3 dx took as long within the noise, 0.5 dx a third longer).
const SKIN: Real = 0.2;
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

/// Relaxes the particles of the fluids with `moves[f]` (see the module doc), but none with
/// `held[a]` (a shorter `held` holds none), over `iterations`
/// iterations: `pos`, `fluid` and `volume` are the fluid particles' positions, fluids and volumes,
/// `fixed` the boundary particles (volume `fixed_volume` each), `dx` the lattice spacing, `h` the
/// smoothing length.
#[allow(clippy::too_many_arguments)]
pub fn relax<V: Vector>(
    pos: &mut [V],
    fluid: &[u16],
    moves: &[bool],
    held: &[bool],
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
        held,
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
        fixed: pos.len(),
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

/// The particles that move: those of a moving fluid, not held, with no other fluid in their
/// support and a full support (fluid and fixed particles together).
#[allow(clippy::too_many_arguments)]
fn interior<V: Vector>(
    pos: &[V],
    fluid: &[u16],
    moves: &[bool],
    held: &[bool],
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
                && !held.get(a).copied().unwrap_or(false)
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
    /// The first boundary point of the points.
    fixed: usize,
    dx: Real,
    h: Real,
}

impl<V: Vector> Descent<'_, V> {
    /// The gradient sum on every moving particle, over its list.
    fn sum(&self, lists: &mut Lists<V>, points: &[V], force: &mut [V]) {
        let (cell, coords) = (&lists.cell, &lists.coords);
        (force, &mut lists.lists, &mut lists.dirty)
            .into_par_iter()
            .enumerate()
            .for_each(|(k, (f, list, dirty))| {
                let (a, k) = (self.ids[k], self.kernel);
                *f = gradient_sum(a, list, *dirty, points, self.vols, k, cell, coords);
                *dirty = false;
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
        let gap = WALL_GAP * dx;
        let mut lists = Lists::new(&mut grid, ids, points, self.fixed, SKIN * dx, gap);
        let mut u = vec![V::ZERO; ids.len()];
        let mut force = vec![V::ZERO; ids.len()];
        self.sum(&mut lists, points, &mut force);
        let residual_start = self.residual(&force);
        // The restoring sum scales as `V W(0)`: 1.09/h² in 2D, 0.51/h² in 3D at h = 1.6 dx, so
        // the 3D step is longer by their ratio and takes the same third per iteration.
        let restoring = |k: &WendlandC2, d: i32| k.w(0.0) * dx.powi(d);
        let ratio = restoring(&WendlandC2::new(h), 2) / restoring(self.kernel, V::DIM as i32);
        let step = KAPPA * h * h * ratio;
        let cap = STEP_CAP * dx;
        for it in 0..iterations {
            if it > 0 {
                lists.update(&mut grid, ids, points);
                self.sum(&mut lists, points, &mut force);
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
                if lists.near_wall(k, p, points, &near_wall) {
                    p = points[a];
                }
                u[k] = p - points[a];
                points[a] = p;
            }
        }
        lists.update(&mut grid, ids, points);
        self.sum(&mut lists, points, &mut force);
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

    fn index(&self, [i, j, l]: [usize; 3]) -> usize {
        (l * self.n[1] + j) * self.n[0] + i
    }

    fn cell_of(&self, p: V) -> usize {
        self.index(self.coords(p))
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

    /// The points in the cells within `radius` (under two cells) of `p`, as rows of contiguous
    /// cells along x, in the order of the cells (an edge cell reaches to infinity beyond the grid,
    /// as the points binned into it may).
    fn rows_within(&self, p: V, radius: Real) -> impl Iterator<Item = &[u32]> + '_ {
        let [_, j, l] = self.coords(p);
        let [nx, ny, nz] = self.n;
        let at = p - self.lo;
        // The distance from `p` to the slab of cells `c` along the axis `a`.
        let gap = move |a: usize, c: usize| {
            if a >= V::DIM {
                return 0.0;
            }
            let (x, lo) = (at.axis(a), c as Real * self.cell);
            if c > 0 && x < lo {
                lo - x
            } else if c + 1 < self.n[a] && x > lo + self.cell {
                x - lo - self.cell
            } else {
                0.0
            }
        };
        let cell_x = move |x: Real| ((x / self.cell).max(0.0) as usize).min(nx - 1);
        let around = |c: usize, n: usize| c.saturating_sub(2)..=(c + 2).min(n - 1);
        around(l, nz).flat_map(move |ll| {
            let left = radius * radius - gap(2, ll).powi(2);
            around(j, ny).filter_map(move |jj| {
                let left = left - gap(1, jj).powi(2);
                (left >= 0.0).then(|| {
                    let (x, rx) = (at.axis(0), left.sqrt());
                    let row = (ll * ny + jj) * nx;
                    let (c0, c1) = (row + cell_x(x - rx), row + cell_x(x + rx));
                    &self.items[self.start[c0] as usize..self.start[c1 + 1] as usize]
                })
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
}

/// The neighbour lists of the moving particles `ids`, which stand for a scan of the support's
/// bins. A list holds every point within the support and `skin` of its particle when built, and
/// so every point within the support until a moving particle has gone half the skin (the lists
/// are then built again). Each list is kept in the order in which the scan meets the points (by
/// cell, then by index; sorted again where a point has changed cell), and a term is taken where
/// the scan takes it (within the support, in the 3 × 3 (× 3) cells around): the sums are those
/// of the scan, bit for bit, over a fifth of its candidates in 3D (165 of 885 at h = 1.6 dx) and
/// two fifths in 2D.
struct Lists<V: Vector> {
    lists: Vec<Vec<u32>>,
    /// The boundary points (those from `fixed`) within `WALL_GAP dx` and the skin of each moving
    /// particle when built.
    walls: Vec<Vec<u32>>,
    /// The moving particles' positions when the lists were built.
    built: Vec<V>,
    /// Every point's cell of the support's bins: its index and its coordinates.
    cell: Vec<usize>,
    coords: Vec<[u32; 3]>,
    /// Each point's place in `ids` (`u32::MAX` where it does not move).
    slot: Vec<u32>,
    /// The lists to sort again: a point in them has changed cell.
    dirty: Vec<bool>,
    /// The first boundary point.
    fixed: usize,
    support: Real,
    skin: Real,
    gap: Real,
}

impl<V: Vector> Lists<V> {
    fn new(
        grid: &mut Bins<V>,
        ids: &[usize],
        points: &[V],
        fixed: usize,
        skin: Real,
        gap: Real,
    ) -> Self {
        let coords: Vec<[u32; 3]> = points
            .iter()
            .map(|&p| grid.coords(p).map(|c| c as u32))
            .collect();
        let cell = coords
            .iter()
            .map(|c| grid.index(c.map(|c| c as usize)))
            .collect();
        let mut slot = vec![u32::MAX; points.len()];
        for (k, &a) in ids.iter().enumerate() {
            slot[a] = k as u32;
        }
        let mut lists = Self {
            lists: vec![Vec::new(); ids.len()],
            walls: vec![Vec::new(); ids.len()],
            built: Vec::new(),
            cell,
            coords,
            slot,
            dirty: vec![false; ids.len()],
            fixed,
            support: grid.cell,
            skin,
            gap,
        };
        lists.build(grid, ids, points);
        lists
    }

    /// The lists at `points`, from their cells in the support's bins, which scanned in order give
    /// each list in its order.
    fn build(&mut self, grid: &mut Bins<V>, ids: &[usize], points: &[V]) {
        grid.rebin(points);
        let grid = &*grid;
        let reach = self.support + self.skin;
        let (r2, w2) = (reach * reach, (self.gap + self.skin).powi(2));
        let fixed = self.fixed;
        (&mut self.lists, &mut self.walls)
            .into_par_iter()
            .zip(ids.par_iter())
            .for_each(|((list, walls), &a)| {
                let p = points[a];
                let near = |b: u32| (p - points[b as usize]).length_squared();
                list.clear();
                // The cells are chosen a little wider than the reach, so that rounding leaves out
                // none within it: the lists are symmetric (see `update`).
                list.extend(
                    grid.rows_within(p, 1.001 * reach)
                        .flatten()
                        .copied()
                        .filter(|&b| b as usize != a && near(b) < r2),
                );
                walls.clear();
                walls.extend(
                    list.iter()
                        .copied()
                        .filter(|&b| b as usize >= fixed && near(b) < w2),
                );
            });
        self.built = ids.iter().map(|&a| points[a]).collect();
        self.dirty.fill(false);
    }

    /// After a move: the moving particles' cells, the lists with a point that changed cell, and
    /// the lists built again once a particle has gone `0.45 skin` (two particles then come nearer
    /// by less than the skin).
    fn update(&mut self, grid: &mut Bins<V>, ids: &[usize], points: &[V]) {
        let gone = ids
            .iter()
            .zip(&self.built)
            .map(|(&a, &q)| (points[a] - q).length_squared())
            .fold(0.0, Real::max);
        let rebuild = gone >= (0.45 * self.skin).powi(2);
        for (k, &a) in ids.iter().enumerate() {
            let c = grid.coords(points[a]);
            let cell = grid.index(c);
            if cell != self.cell[a] && !rebuild {
                // The moving particles whose lists hold `a` are those in its list.
                for &b in &self.lists[k] {
                    if let Some(d) = self.dirty.get_mut(self.slot[b as usize] as usize) {
                        *d = true;
                    }
                }
            }
            self.coords[a] = c.map(|c| c as u32);
            self.cell[a] = cell;
        }
        if rebuild {
            self.build(grid, ids, points);
        }
    }

    /// Whether `p`, a move of the moving particle `k`, lies within `WALL_GAP dx` of a boundary
    /// point (`far` answers beyond the skin).
    fn near_wall(&self, k: usize, p: V, points: &[V], far: impl Fn(V) -> bool) -> bool {
        if (p - self.built[k]).length_squared() >= (0.9 * self.skin).powi(2) {
            return far(p);
        }
        let g2 = self.gap * self.gap;
        self.walls[k]
            .iter()
            .any(|&b| (p - points[b as usize]).length_squared() < g2)
    }
}

/// `Σ_b V_b ∇_a W_ab` over the points `b` of `a`'s list (see [`Lists`]), sorted first if `dirty`.
#[allow(clippy::too_many_arguments)]
fn gradient_sum<V: Vector>(
    a: usize,
    list: &mut [u32],
    dirty: bool,
    points: &[V],
    vols: &[Real],
    k: &WendlandC2,
    cell: &[usize],
    coords: &[[u32; 3]],
) -> V {
    if dirty {
        // Insertion: a point that changed cell moves a cell's worth of places at most.
        for i in 1..list.len() {
            let b = list[i];
            let key = (cell[b as usize], b);
            let mut j = i;
            while j > 0 && (cell[list[j - 1] as usize], list[j - 1]) > key {
                list[j] = list[j - 1];
                j -= 1;
            }
            list[j] = b;
        }
    }
    let p = points[a];
    let s2 = k.support() * k.support();
    let inner2 = 0.99 * 0.99 * s2;
    let ca = coords[a];
    let mut f = V::ZERO;
    for &b in list.iter() {
        let b = b as usize;
        let r = p - points[b];
        let r2 = r.length_squared();
        let taken = r2 < s2
            && (r2 < inner2 || {
                let cb = coords[b];
                (0..3).all(|c| ca[c].abs_diff(cb[c]) <= 1)
            });
        if taken {
            f += r * (vols[b] * k.dw_dr_over_r(r2.sqrt()));
        }
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec2;

    /// The scan of the bins that the lists stand for: `Σ_b V_b ∇_a W_ab` over the 3 × 3 (× 3)
    /// cells around `a`, `b ≠ a` within the support.
    fn scan<V: Vector>(grid: &Bins<V>, a: usize, points: &[V], vols: &[Real], k: &WendlandC2) -> V {
        let (p, s2) = (points[a], k.support() * k.support());
        let mut f = V::ZERO;
        for &b in grid.rows(p).flatten() {
            let r = p - points[b as usize];
            let r2 = r.length_squared();
            if b as usize != a && r2 < s2 {
                f += r * (vols[b as usize] * k.dw_dr_over_r(r2.sqrt()));
            }
        }
        f
    }

    /// The lists' sums are the scan's bit for bit, while the particles move (cells change, lists
    /// are sorted again and built again).
    fn lists_match_the_scan<V: Vector>(lattice: Vec<V>, moving: impl Fn(V) -> bool, dx: Real) {
        let k = WendlandC2::of::<V>(1.6 * dx);
        let ids: Vec<usize> = (0..lattice.len()).filter(|&a| moving(lattice[a])).collect();
        let mut points = lattice.clone();
        for (k, &a) in ids.iter().enumerate() {
            points[a] += jitter::<V>(k as u64) * (JITTER * dx);
        }
        let vols = vec![dx.powi(V::DIM as i32); points.len()];
        let mut grid = Bins::new(&points, k.support());
        let mut lists = Lists::new(&mut grid, &ids, &points, points.len(), SKIN * dx, dx);
        for it in 0..40 {
            if it > 0 {
                for (j, &a) in ids.iter().enumerate() {
                    points[a] += jitter::<V>((it * ids.len() + j) as u64) * (0.05 * dx);
                }
                lists.update(&mut grid, &ids, &points);
            }
            grid.rebin(&points);
            for (j, &a) in ids.iter().enumerate() {
                let (list, dirty) = (&mut lists.lists[j], lists.dirty[j]);
                let (cell, coords) = (&lists.cell, &lists.coords);
                let f = gradient_sum(a, list, dirty, &points, &vols, &k, cell, coords);
                let want = scan(&grid, a, &points, &vols, &k);
                assert!(
                    f == want,
                    "iteration {it}, particle {a}: {f:?} against {want:?}"
                );
            }
            lists.dirty.fill(false);
        }
    }

    #[test]
    fn the_lists_sum_as_the_bins_scan() {
        let dx = 0.01;
        let (inner, band) = boxed(16, dx);
        let all: Vec<Vec2> = inner.into_iter().chain(band).collect();
        lists_match_the_scan(all, |p| p.x > 2.0 * dx && p.y > 2.0 * dx, dx);
        let cube: Vec<crate::math::Vec3> = (0..9 * 9 * 9)
            .map(|i| {
                crate::math::Vec3::new((i % 9) as Real, (i / 9 % 9) as Real, (i / 81) as Real) * dx
            })
            .collect();
        lists_match_the_scan(cube, |p| p.x > 1.5 * dx && p.z < 7.5 * dx, dx);
    }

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
            &[],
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
            &[],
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
