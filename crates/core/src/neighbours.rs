//! Cell-linked list by counting sort (Green 2010; the layout of DualSPHysics and SPHinXsys).
//!
//! The domain is cut into square (cubic) cells of side `2h / REACH` (a little more, for round-off),
//! so a particle's neighbours lie within `REACH` cells of its own: the `(2 REACH + 1)^d` block around
//! it. Fluid particles are sorted by cell (x fastest, then y, then z) and all their fields reordered,
//! so the `2 REACH + 1` cells of a row along x are one contiguous range in memory: the block is
//! `2 REACH + 1` rows in 2D, `(2 REACH + 1)²` in 3D. Boundary particles keep their order (a body's particles
//! stay together); the grid holds a sorted index list.
//!
//! Cell size (ours, measured with `airwater bench`): with cells of half the support (`REACH = 2`) the
//! 5 × 5 block of side 5h holds 25 h² of candidates for the 4π h² ≈ 12.6 h² of the support, 2.0
//! candidates per neighbour; cells of the whole support (3 × 3, side 6h) hold 2.9.
//!
//! **Neighbour lists** ([`NeighbourLists`], ours): the fluid neighbours of each fluid particle within
//! the support (and the skin, below) are listed after each sort, and both passes of every step
//! (continuity and momentum) read the list instead of scanning the block twice. Building it
//! is branch-free: every candidate's index is written and the write cursor advances only when the
//! candidate is inside the support (a coin toss that a branch predictor loses a third of the time).
//! The lists are kept per chunk of [`CHUNK`] particles, each chunk built by one thread into buffers
//! reused from step to step; the passes run over the same chunks. About 4 bytes per neighbour.
//!
//! **Verlet lists** (Verlet 1967; ours for the choices): the sort and the lists are kept over
//! several steps. The lists hold the fluid pairs closer than `2h + skin` ([`SKIN_OVER_H`]) at the
//! positions of the last sort `x_build`, and the cells are `(2h + skin) / REACH` wide. Every step
//! [`CellGrid::check_fluid`] checks that each fluid particle is still in the domain and takes the
//! exact `max |x − x_build|` over the fluid particles; while it is at most `skin/2` (a millionth
//! less, for round-off) nothing is sorted or listed: a pair now closer than `2h` was closer than
//! `2h + skin` at the sort, so it is listed, and any point's neighbours within `2h` are in the rows
//! of cells around it, so [`CellGrid::fluid_ranges`] of a current position and
//! [`CellGrid::boundary_rows`] of a particle's cell at the sort ([`CellGrid::fluid_cell`]) still
//! hold every neighbour. Boundary particles are binned at their current positions every step, as
//! before (cheap: nothing is rebinned unless one changed cell), so a moving body needs no tracking.
//! The pair loops give a listed pair beyond `2h` exactly zero (the fluid loops clamp `1 − q/2` at
//! zero, the boundary loops test `r² < (2h)²`). The build positions are the sort's scratch buffer
//! for positions and velocities (no memory added) and are saved in checkpoints, so a restored run
//! sorts and lists by them, as the saved run did.
//!
//! Skin (measured on `dam-break`, 1 thread; instruction counts by callgrind, since the wall clock of
//! this shared 2-core machine varies by ±15 % between runs of the same binary): instructions per step
//! (A: lists built every step, before this):
//!
//! | skin | bench window (20,000 particles, t < 0.033 s) | fast surge (1,250 at dx = 0.04, t ≈ 0.46–0.52 s) |
//! |---|---|---|
//! | none (A) | 110.1 M | 6.40 M |
//! | 0 (sorted every step) | 112.9 M (+2.5 %) | – |
//! | 0.05 h | 84.2 M (−24 %), sorted every 11 steps | 5.86 M (−8.5 %), every 2 |
//! | **0.1 h** | 82.9 M (−25 %), every 21 | 5.73 M (−10.4 %), every 3 |
//! | 0.2 h | 82.3 M (−25 %), every 42 | 5.81 M (−9.2 %), every 5.3 |
//! | 0.3 h | 94.6 M (−14 %), every 63 | – |
//!
//! The sort and the lists cost about 23 % of a step's time and 30 % of its instructions (the sort,
//! the permutation of six fields and the branch-free list build), which a skin saves but for one
//! step in the interval; the price is the pairs between `2h` and `2h + skin` in both loops, about
//! `(1 + skin/2h)² − 1` more (+10 % at 0.1 h) once the lattice has melted. In the bench's window
//! (500 steps from rest) the particles are still on their lattice, whose next shell beyond
//! `2h = 3.2 dx` is at `√13 dx = 3.61 dx` (0.26 h further): skins up to 0.2 h list no extra pair
//! there, 0.3 h does (+19 % in the loops). In the fast surge (front at 4–5 m/s, 0.02–0.03 h per
//! step) a small skin means a sort every 2–3 steps, a large one more pairs; 0.1 h is the least of
//! both, also at t ≈ 1 s (the jet up the far wall), where it sorts every 2 steps (0.2 h every 3).
//! The list of 0.1 h takes about 10 % more memory once melted (4 bytes a pair). The check itself
//! (positions, volumes and the boundary binning every step, and the clamp in the loops) is about
//! 3 % of a step's instructions.
//!
//! The sort also keeps each sorted fluid particle's cell ([`CellGrid::fluid_cell`]), so a pass finds
//! the rows around a particle without converting its position again, and can tell from two loads
//! whether any boundary particle is near ([`CellGrid::boundary_near`]). Binning the boundary is
//! cheap when nothing moved: it compares each boundary particle's cell with the last binning's and
//! rebuilds only when one changed (walls never; bodies when they cross a cell edge).

use crate::math::{Real, Vec2, Vector};
use rayon::prelude::*;
use std::ops::Range;

/// The skin of the neighbour lists over the smoothing length h (see the module doc for the
/// measurement behind 0.1).
pub const SKIN_OVER_H: Real = 0.1;

/// Cells per kernel support along each axis.
pub const REACH: usize = 2;
/// Rows (and cells per row) of the block around a particle's cell.
pub const ROWS: usize = 2 * REACH + 1;

/// A uniform grid of cells over the domain, `REACH` guard cells wider on every side, so that the
/// block around any interior cell stays in the grid, and a support wider still, so that boundary
/// particles set just outside the domain are binned too.
#[derive(Clone, Debug)]
pub struct CellGrid<V: Vector = Vec2> {
    /// The domain fluid particles must stay in \[m\].
    domain: (V, V),
    /// Lower corner of the grid, guard cells included \[m\].
    pub min: V,
    /// Cell side \[m\].
    pub cell: Real,
    inv_cell: Real,
    /// Number of cells along x (including `REACH` guard cells on each side).
    pub nx: usize,
    /// Number of cells along y.
    pub ny: usize,
    /// Number of cells along z (1 in 2D).
    pub nz: usize,
    /// Cells per layer of constant z: `nx·ny` in 3D, 0 in 2D (the stride of z in a cell's index).
    layer: usize,
    /// For each cell, the start of its range of sorted fluid particles, then for each cell the
    /// start of its range of halo copies (periodic boundaries: [`CellGrid::halo_rows`]); `2 nx·ny·nz
    /// + 1` entries.
    pub fluid_start: Vec<u32>,
    /// Whether the last fluid sort had halo copies.
    halos: bool,
    /// The cell of each sorted fluid particle.
    pub fluid_cell: Vec<u32>,
    /// For each cell, the start of its range in `boundary_order`.
    pub boundary_start: Vec<u32>,
    /// Boundary particle indices sorted by cell.
    pub boundary_order: Vec<u32>,
    /// The cell of each boundary particle (in storage order) at the last binning.
    boundary_cell: Vec<u32>,
    /// Scratch: cell of each particle.
    cell_of: Vec<u32>,
    /// Scratch: the permutation of the last fluid sort (new position i holds old particle `perm[i]`).
    pub perm: Vec<u32>,
}

/// A position outside the grid: the particle has left the domain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutOfGrid<V: Vector = Vec2> {
    /// Index of the offending particle (in the order before sorting).
    pub index: usize,
    /// Its position \[m\].
    pub pos: V,
}

/// Number of cells along an axis of length `length` \[m\] for a kernel support `support` \[m\]: what
/// [`CellGrid::new`] allocates (case validation uses it to bound the memory).
pub fn cells_along(length: Real, support: Real) -> usize {
    let (cell, _) = cell_side(support);
    ((length + 2.0 * support) / cell).floor() as usize + 1 + 2 * REACH
}

/// The cell side and its inverse: `support / REACH`, a hair wider so that a pair closer than the
/// support is never more than `REACH` cells apart after rounding.
fn cell_side(support: Real) -> (Real, Real) {
    let cell = support / REACH as Real * (1.0 + 1e-12);
    (cell, 1.0 / cell)
}

impl<V: Vector> CellGrid<V> {
    /// A grid covering `[min, max]` for a kernel of support `support` \[m\].
    pub fn new(domain_min: V, domain_max: V, support: Real) -> Self {
        Self::covering(domain_min, domain_max, domain_min, domain_max, support)
    }

    /// A grid whose fluid must stay in `[domain_min, domain_max]` and whose cells cover at least
    /// `[cover_min, cover_max]` too (boundary particles behind the domain's edge).
    pub fn covering(
        domain_min: V,
        domain_max: V,
        cover_min: V,
        cover_max: V,
        support: Real,
    ) -> Self {
        let (min, max) = (
            domain_min.min(cover_min) - V::splat(support),
            domain_max.max(cover_max) + V::splat(support),
        );
        let (cell, inv_cell) = cell_side(support);
        let size = max - min;
        let along = |i: usize| cells_along(size.axis(i) - 2.0 * support, support);
        let (nx, ny) = (along(0), along(1));
        let nz = if V::DIM == 3 { along(2) } else { 1 };
        let layer = if V::DIM == 3 { nx * ny } else { 0 };
        Self {
            domain: (domain_min, domain_max),
            min: min - V::splat(REACH as Real * cell),
            cell,
            inv_cell,
            nx,
            ny,
            nz,
            layer,
            fluid_start: vec![0; 2 * nx * ny * nz + 1],
            halos: false,
            fluid_cell: Vec::new(),
            boundary_start: vec![0; nx * ny * nz + 1],
            boundary_order: Vec::new(),
            boundary_cell: Vec::new(),
            cell_of: Vec::new(),
            perm: Vec::new(),
        }
    }

    /// The index of the cell of a position, or `None` outside the interior cells.
    #[inline]
    pub fn coords(&self, p: V) -> Option<usize> {
        let s = (p - self.min) * self.inv_cell;
        let (lo, hx, hy) = (
            REACH as Real,
            (self.nx - REACH) as Real,
            (self.ny - REACH) as Real,
        );
        // NaN fails both comparisons.
        let (x, y) = (s.axis(0), s.axis(1));
        if !(x >= lo && y >= lo && x < hx && y < hy) {
            return None;
        }
        let plane = y as usize * self.nx + x as usize;
        if V::DIM == 3 {
            let z = s.axis(2);
            if !(z >= lo && z < (self.nz - REACH) as Real) {
                return None;
            }
            return Some(z as usize * self.layer + plane);
        }
        Some(plane)
    }

    /// Cells of `pos` into `cell_of`; the first `owned` (fluid) must also stay in the domain
    /// proper, and the rest (the fluid's halo copies) are keyed after every cell.
    fn bin(&mut self, pos: &[V], owned: usize) -> Result<(), OutOfGrid<V>> {
        self.cell_of.resize(pos.len(), 0);
        let (lo, hi) = self.domain;
        let ncell = (self.nx * self.ny * self.nz) as u32;
        for (i, &p) in pos.iter().enumerate() {
            // NaN fails the comparisons.
            if i < owned && !p.within(lo, hi) {
                return Err(OutOfGrid { index: i, pos: p });
            }
            let c = self.coords(p).ok_or(OutOfGrid { index: i, pos: p })?;
            self.cell_of[i] = c as u32 + if i < owned || owned == 0 { 0 } else { ncell };
            // (The boundary is binned with `owned` = 0: nothing is checked, nothing is a halo.)
        }
        Ok(())
    }

    /// Counting sort of `cell_of` into cells: fills `starts` and `order` (indices sorted by cell,
    /// stable, so equal cells keep their previous order) and, for the fluid, the sorted cells.
    fn counting_sort(&mut self, which: Which) {
        let ncell = self.nx * self.ny * self.nz;
        let (starts, order, keys) = match which {
            Which::Fluid => (&mut self.fluid_start, &mut self.perm, 2 * ncell),
            Which::Boundary => (&mut self.boundary_start, &mut self.boundary_order, ncell),
        };
        starts.iter_mut().for_each(|s| *s = 0);
        for &c in &self.cell_of {
            starts[c as usize + 1] += 1;
        }
        for c in 0..keys {
            starts[c + 1] += starts[c];
        }
        order.resize(self.cell_of.len(), 0);
        // Use `starts[c]` as a running cursor, then shift back.
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut starts[c as usize];
            order[*slot as usize] = i as u32;
            *slot += 1;
        }
        for c in (1..=keys).rev() {
            starts[c] = starts[c - 1];
        }
        starts[0] = 0;
        if let Which::Fluid = which {
            let cell_of = &self.cell_of;
            let ncell = ncell as u32;
            self.fluid_cell.clear();
            self.fluid_cell
                .extend(self.perm.iter().map(|&i| cell_of[i as usize] % ncell));
        }
    }

    /// Sorts fluid positions by cell; afterwards `perm` holds the permutation to apply to every field.
    pub fn sort_fluid(&mut self, pos: &[V]) -> Result<(), OutOfGrid<V>> {
        self.sort_fluid_with_halos(pos, pos.len())
    }

    /// As [`CellGrid::sort_fluid`], the first `owned` particles sorted before the rest (their halo
    /// copies across periodic boundaries), each group in cell order: the owned stay `0..owned`.
    pub fn sort_fluid_with_halos(&mut self, pos: &[V], owned: usize) -> Result<(), OutOfGrid<V>> {
        self.halos = owned < pos.len();
        self.bin(pos, owned)?;
        self.counting_sort(Which::Fluid);
        Ok(())
    }

    /// Checks that every fluid particle of `pos` is inside the domain (as [`CellGrid::sort_fluid`]
    /// does) and returns the largest squared displacement `|pos − build|²` since the positions
    /// `build` of the last sort (infinite when `build` does not hold one per particle). Parallel, and
    /// exact in any order (a maximum; the offending particle is the first in order).
    pub fn check_fluid(&self, pos: &[V], build: &[V]) -> Result<Real, OutOfGrid<V>> {
        const BLOCK: usize = 4096;
        let (lo, hi) = self.domain;
        // NaN fails the comparisons.
        let inside = |p: V| p.within(lo, hi) && self.coords(p).is_some();
        let fresh = build.len() != pos.len();
        let build = if fresh { pos } else { build };
        let (moved2, first_out) = pos
            .par_chunks(BLOCK)
            .zip(build.par_chunks(BLOCK))
            .enumerate()
            .map(|(ci, (pos, build))| {
                let (mut moved2, mut first_out) = (0.0, usize::MAX);
                for (i, (&p, &b)) in pos.iter().zip(build).enumerate() {
                    if !inside(p) {
                        first_out = first_out.min(ci * BLOCK + i);
                    }
                    moved2 = Real::max(moved2, (p - b).length_squared());
                }
                (moved2, first_out)
            })
            .reduce(|| (0.0, usize::MAX), |a, b| (a.0.max(b.0), a.1.min(b.1)));
        if first_out != usize::MAX {
            return Err(OutOfGrid {
                index: first_out,
                pos: pos[first_out],
            });
        }
        Ok(if fresh { Real::INFINITY } else { moved2 })
    }

    /// Bins boundary particles by cell (their storage order is kept). Cheap when no boundary particle
    /// changed cell since the last call: the sort is redone only then.
    pub fn bin_boundary(&mut self, pos: &[V]) -> Result<(), OutOfGrid<V>> {
        self.bin(pos, 0)?;
        if self.cell_of == self.boundary_cell {
            return Ok(());
        }
        self.counting_sort(Which::Boundary);
        std::mem::swap(&mut self.boundary_cell, &mut self.cell_of);
        Ok(())
    }

    /// The contiguous fluid ranges of the rows of cells around `p` (which must be inside).
    #[inline]
    pub fn fluid_ranges(&self, p: V) -> V::Rows {
        self.rows(self.cell_at(p), &self.fluid_start)
    }

    /// The fluid ranges around `p`, then its halo ranges when there are halos: every fluid
    /// particle that may lie within the support of `p`.
    #[inline]
    pub fn all_fluid_ranges(&self, p: V) -> impl Iterator<Item = Range<usize>> + use<V> {
        let c = self.cell_at(p) as u32;
        let halos = self.halos.then(|| self.halo_rows(c));
        self.fluid_rows(c)
            .into_iter()
            .chain(halos.into_iter().flatten())
    }

    /// The ranges into `boundary_order` of the rows of cells around `p`.
    #[inline]
    pub fn boundary_ranges(&self, p: V) -> V::Rows {
        self.rows(self.cell_at(p), &self.boundary_start)
    }

    /// The contiguous ranges of sorted fluid particles in the rows of cells around cell `c`.
    #[inline]
    pub fn fluid_rows(&self, c: u32) -> V::Rows {
        self.rows(c as usize, &self.fluid_start)
    }

    /// The contiguous ranges of halo copies in the rows of cells around cell `c`.
    #[inline]
    pub fn halo_rows(&self, c: u32) -> V::Rows {
        self.rows(c as usize + self.nx * self.ny * self.nz, &self.fluid_start)
    }

    /// Whether the last fluid sort had halo copies.
    pub fn has_halos(&self) -> bool {
        self.halos
    }

    /// The ranges into `boundary_order` of the rows of cells around cell `c`.
    #[inline]
    pub fn boundary_rows(&self, c: u32) -> V::Rows {
        self.rows(c as usize, &self.boundary_start)
    }

    /// False when no boundary particle lies in the block around cell `c` (two loads: the block lies
    /// between its first and its last cell in cell order).
    #[inline]
    pub fn boundary_near(&self, c: u32) -> bool {
        let reach = REACH * self.layer + REACH * self.nx + REACH;
        let (first, last) = (c as usize - reach, c as usize + reach + 1);
        self.boundary_start[first] != self.boundary_start[last]
    }

    #[inline]
    fn cell_at(&self, p: V) -> usize {
        let s = (p - self.min) * self.inv_cell;
        let plane = s.axis(1) as usize * self.nx + s.axis(0) as usize;
        if V::DIM == 3 {
            s.axis(2) as usize * self.layer + plane
        } else {
            plane
        }
    }

    /// The rows of the block around cell `c`: along x, for each y (and each z in 3D), row `k` at
    /// `y − REACH + k % ROWS` and `z − REACH + k / ROWS`.
    #[inline]
    fn rows(&self, c: usize, starts: &[u32]) -> V::Rows {
        let back = REACH * self.layer + REACH * self.nx + REACH;
        V::rows(|k| {
            let first = c + (k / ROWS) * self.layer + (k % ROWS) * self.nx - back;
            starts[first] as usize..starts[first + ROWS] as usize
        })
    }
}

/// Particles per chunk of the neighbour lists, and per task of the passes that read them.
pub const CHUNK: usize = 256;

/// The fluid neighbours within the support of every sorted fluid particle, the particle itself
/// included (its terms in the sums are exactly zero), in cell order.
#[derive(Clone, Debug, Default)]
pub struct NeighbourLists {
    chunks: Vec<ChunkNeighbours>,
    len: usize,
}

/// The neighbour lists of one chunk of [`CHUNK`] particles.
#[derive(Clone, Debug, Default)]
pub struct ChunkNeighbours {
    /// Start of each particle's list in `index`; `CHUNK + 1` entries (fewer in the last chunk).
    start: Vec<u32>,
    /// Neighbour indices; longer than the lists (the tail is scratch for the branch-free build).
    index: Vec<u32>,
}

impl ChunkNeighbours {
    /// The neighbours of the chunk's `k`-th particle.
    #[inline]
    pub fn of(&self, k: usize) -> &[u32] {
        &self.index[self.start[k] as usize..self.start[k + 1] as usize]
    }

    /// Lists the neighbours of particles `range`.
    #[inline(never)]
    fn build<V: Vector>(
        &mut self,
        grid: &CellGrid<V>,
        pos: &[V],
        cells: &[u32],
        range: Range<usize>,
        support2: Real,
    ) {
        self.start.clear();
        self.start.push(0);
        let mut len = 0;
        let halos = grid.has_halos();
        for a in range {
            let x_a = pos[a];
            let rows = grid.fluid_rows(cells[a]);
            let halo_rows = halos.then(|| grid.halo_rows(cells[a]));
            let count = |rows: &V::Rows| rows.as_ref().iter().map(Range::len).sum::<usize>();
            let need = len + count(&rows) + halo_rows.as_ref().map_or(0, count);
            if self.index.len() < need {
                // Rare after the first steps: a little room to grow (the lists take most of the memory
                // a particle needs, so no doubling).
                self.index.resize(need + need / 32 + 64, 0);
            }
            let out = &mut self.index[len..need];
            let mut w = 0;
            for row in rows.into_iter().chain(halo_rows.into_iter().flatten()) {
                let offset = row.start as u32;
                for (k, &x_b) in pos[row].iter().enumerate() {
                    out[w] = offset + k as u32;
                    w += ((x_a - x_b).length_squared() < support2) as usize;
                }
            }
            len += w;
            self.start.push(len as u32);
        }
    }

    /// Number of neighbours listed in the chunk.
    pub fn pairs(&self) -> usize {
        self.start.last().map_or(0, |&s| s as usize)
    }
}

impl NeighbourLists {
    /// Lists the neighbours closer than `support` \[m\] of every particle of `pos`, sorted by `grid`.
    pub fn build<V: Vector>(&mut self, grid: &CellGrid<V>, pos: &[V], support: Real) {
        self.build_for(grid, pos, pos.len(), support);
    }

    /// As [`NeighbourLists::build`], for the first `n` particles of `pos` (the owned; the rest are
    /// halo copies, listed as neighbours but not listed for).
    pub fn build_for<V: Vector>(&mut self, grid: &CellGrid<V>, pos: &[V], n: usize, support: Real) {
        self.len = n;
        self.chunks.resize_with(n.div_ceil(CHUNK), Default::default);
        let support2 = support * support;
        let cells = &grid.fluid_cell[..n];
        self.chunks
            .par_iter_mut()
            .enumerate()
            .for_each(|(ci, chunk)| {
                let (first, last) = (ci * CHUNK, ((ci + 1) * CHUNK).min(n));
                chunk.build(grid, pos, cells, first..last, support2);
            });
    }

    /// The lists by chunk of [`CHUNK`] particles (chunk `i` holds particles `i·CHUNK..`).
    pub fn chunks(&self) -> &[ChunkNeighbours] {
        &self.chunks
    }

    /// The neighbours of particle `a`.
    pub fn of(&self, a: usize) -> &[u32] {
        self.chunks[a / CHUNK].of(a % CHUNK)
    }

    /// Number of particles listed.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when no particle is listed.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Number of (particle, neighbour) entries, each particle's own included.
    pub fn pairs(&self) -> usize {
        self.chunks.iter().map(ChunkNeighbours::pairs).sum()
    }
}

#[derive(Clone, Copy)]
enum Which {
    Fluid,
    Boundary,
}

/// Reorders `v` by `perm` (new `v[i]` = old `v[perm[i]]`), using `scratch` to avoid allocating.
pub fn permute<T: Copy>(v: &mut Vec<T>, perm: &[u32], scratch: &mut Vec<T>) {
    scratch.clear();
    scratch.extend(perm.iter().map(|&j| v[j as usize]));
    std::mem::swap(v, scratch);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::uniform;

    #[test]
    fn sorted_ranges_contain_every_neighbour() {
        let min = Vec2::new(0.0, 0.0);
        let max = Vec2::new(1.0, 0.7);
        let support = 0.09;
        let mut grid = CellGrid::new(min, max, support);
        assert!(grid.cell * REACH as Real >= support);
        // A pseudo-random cloud.
        let mut rnd = uniform(12345);
        let pos: Vec<Vec2> = (0..2000).map(|_| Vec2::new(rnd(), 0.7 * rnd())).collect();
        grid.sort_fluid(&pos).unwrap();
        let sorted: Vec<Vec2> = grid.perm.iter().map(|&j| pos[j as usize]).collect();
        for (a, &pa) in sorted.iter().enumerate() {
            assert_eq!(grid.fluid_rows(grid.fluid_cell[a]), grid.fluid_ranges(pa));
        }
        let mut lists = NeighbourLists::default();
        lists.build(&grid, &sorted, support);
        assert_eq!(lists.len(), sorted.len());
        for (a, &pa) in sorted.iter().enumerate().step_by(37) {
            let mut listed: Vec<usize> = lists.of(a).iter().map(|&b| b as usize).collect();
            listed.sort();
            let mut found: Vec<usize> = grid
                .fluid_ranges(pa)
                .into_iter()
                .flatten()
                .filter(|&b| (sorted[b] - pa).length() < support)
                .collect();
            let mut brute: Vec<usize> = (0..sorted.len())
                .filter(|&b| (sorted[b] - pa).length() < support)
                .collect();
            found.sort();
            brute.sort();
            assert_eq!(found, brute, "particle {a}");
            assert_eq!(listed, brute, "list of particle {a}");
        }
        // Boundary binning: a second call with the same positions keeps the bins; a moved particle
        // is rebinned.
        let wall: Vec<Vec2> = (0..50)
            .map(|i| Vec2::new(0.02 * i as Real, -0.01))
            .collect();
        grid.bin_boundary(&wall).unwrap();
        let near = |grid: &CellGrid, p: Vec2| grid.boundary_near(grid.coords(p).unwrap() as u32);
        assert!(near(&grid, Vec2::new(0.5, 0.05)));
        assert!(!near(&grid, Vec2::new(0.5, 0.5)));
        let count = |grid: &CellGrid, p: Vec2| -> usize {
            grid.boundary_ranges(p)
                .into_iter()
                .flat_map(|r| grid.boundary_order[r].to_vec())
                .filter(|&k| (wall[k as usize] - p).length() < support)
                .count()
        };
        assert_eq!(count(&grid, Vec2::new(0.5, 0.05)), 7);
        grid.bin_boundary(&wall).unwrap();
        assert_eq!(count(&grid, Vec2::new(0.5, 0.05)), 7);
        let mut moved = wall.clone();
        for p in &mut moved {
            p.y += 0.5;
        }
        grid.bin_boundary(&moved).unwrap();
        assert!(near(&grid, Vec2::new(0.5, 0.5)));
        assert!(!near(&grid, Vec2::new(0.5, 0.05)));
        assert!(grid.coords(Vec2::new(-0.2, 0.1)).is_none());
        assert!(grid.coords(Vec2::new(Real::NAN, 0.1)).is_none());
        let err = grid
            .sort_fluid(&[Vec2::new(0.5, 0.5), Vec2::new(5.0, 0.5)])
            .unwrap_err();
        assert_eq!(err.index, 1);
    }

    /// Lists and cells built with a skin stay complete while no particle has moved more than half
    /// the skin: every pair now within the support is listed, every fluid particle within the
    /// support of any point is in the rows around that point, and the boundary rows of a particle's
    /// cell at the sort hold every boundary particle now within its support.
    #[test]
    fn lists_with_a_skin_cover_moves_of_half_the_skin() {
        let (min, max) = (Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.7));
        let (support, skin) = (0.09, 0.1 * 0.045);
        let mut grid = CellGrid::new(min, max, support + skin);
        let mut rnd = uniform(777);
        let pos: Vec<Vec2> = (0..3000)
            .map(|_| Vec2::new(0.05 + 0.9 * rnd(), 0.05 + 0.6 * rnd()))
            .collect();
        grid.sort_fluid(&pos).unwrap();
        let build: Vec<Vec2> = grid.perm.iter().map(|&j| pos[j as usize]).collect();
        let mut lists = NeighbourLists::default();
        lists.build(&grid, &build, support + skin);
        // Every particle moves by just under half the skin, in a random direction.
        let moved: Vec<Vec2> = build
            .iter()
            .map(|&p| p + 0.4999 * skin * Vec2::from_angle(std::f64::consts::TAU * rnd()))
            .collect();
        let d2 = grid.check_fluid(&moved, &build).unwrap();
        assert!(
            d2 <= (0.5 * skin).powi(2) && d2 > (0.49 * skin).powi(2),
            "{d2}"
        );
        assert_eq!(grid.check_fluid(&moved, &[]).unwrap(), Real::INFINITY);
        let wall: Vec<Vec2> = (0..100)
            .map(|i| Vec2::new(0.01 * i as Real, 0.04))
            .collect();
        grid.bin_boundary(&wall).unwrap();
        for (a, &pa) in moved.iter().enumerate() {
            let within = |b: &Vec2| (*b - pa).length_squared() < support * support;
            let listed: Vec<usize> = lists.of(a).iter().map(|&b| b as usize).collect();
            for b in (0..moved.len()).filter(|&b| within(&moved[b])) {
                assert!(listed.contains(&b), "pair ({a}, {b}) not listed");
                assert!(
                    grid.fluid_ranges(pa)
                        .as_ref()
                        .iter()
                        .any(|r| r.contains(&b)),
                    "{b} not in the rows around {a}"
                );
            }
            let rows: Vec<u32> = grid
                .boundary_rows(grid.fluid_cell[a])
                .into_iter()
                .flat_map(|r| grid.boundary_order[r].to_vec())
                .collect();
            for k in (0..wall.len()).filter(|&k| within(&wall[k])) {
                assert!(grid.boundary_near(grid.fluid_cell[a]));
                assert!(rows.contains(&(k as u32)), "wall {k} not near {a}");
            }
        }
        // Leaving the domain is found at once, the first particle out in order.
        let mut out = moved.clone();
        out[7].x = -0.5;
        out[2900].y = Real::NAN;
        assert_eq!(grid.check_fluid(&out, &build).unwrap_err().index, 7);
    }
}
