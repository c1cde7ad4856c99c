//! Cell-linked list by counting sort (Green 2010; the layout of DualSPHysics and SPHinXsys).
//!
//! The domain is cut into square cells of side at least the kernel support `2h`, so a particle's
//! neighbours lie in its own cell and the eight around it. Fluid particles are sorted by cell and all
//! their fields reordered, so the three cells of a row are one contiguous range in memory. Boundary
//! particles keep their order (a body's particles stay together); the grid holds a sorted index list.

use crate::math::{Real, Vector};

/// A uniform grid of cells over the domain, one cell wider on every side so that boundary particles
/// set just outside the domain are binned too.
#[derive(Clone, Debug)]
pub struct CellGrid {
    /// The domain fluid particles must stay in [m].
    domain: (Vector, Vector),
    /// Lower corner of the domain [m].
    pub min: Vector,
    /// Cell side [m].
    pub cell: Real,
    inv_cell: Real,
    /// Number of cells along x and y (including one guard cell on each side).
    pub nx: usize,
    /// Number of cells along y.
    pub ny: usize,
    /// For each cell, the start of its range of sorted fluid particles; `nx·ny + 1` entries.
    pub fluid_start: Vec<u32>,
    /// For each cell, the start of its range in `boundary_order`.
    pub boundary_start: Vec<u32>,
    /// Boundary particle indices sorted by cell.
    pub boundary_order: Vec<u32>,
    /// Scratch: cell of each particle.
    cell_of: Vec<u32>,
    /// Scratch: the permutation of the last fluid sort (new position i holds old particle `perm[i]`).
    pub perm: Vec<u32>,
}

/// A position outside the grid: the particle has left the domain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutOfGrid {
    /// Index of the offending particle (in the order before sorting).
    pub index: usize,
    /// Its position [m].
    pub pos: Vector,
}

impl CellGrid {
    /// A grid covering `[min, max]` with cells of side at least `support` [m].
    pub fn new(domain_min: Vector, domain_max: Vector, support: Real) -> Self {
        let (min, max) = (
            domain_min - Vector::splat(support),
            domain_max + Vector::splat(support),
        );
        let size = max - min;
        let cell = support;
        // One guard cell on each side, so the 3×3 stencil never leaves the grid; `floor + 1` interior
        // cells so that a particle exactly on `max` is still inside.
        let nx = (size.x / cell).floor() as usize + 3;
        let ny = (size.y / cell).floor() as usize + 3;
        Self {
            domain: (domain_min, domain_max),
            min: min - Vector::splat(cell),
            cell,
            inv_cell: 1.0 / cell,
            nx,
            ny,
            fluid_start: vec![0; nx * ny + 1],
            boundary_start: vec![0; nx * ny + 1],
            boundary_order: Vec::new(),
            cell_of: Vec::new(),
            perm: Vec::new(),
        }
    }

    /// Cell coordinates of a position, or `None` outside the interior cells.
    #[inline]
    pub fn coords(&self, p: Vector) -> Option<(usize, usize)> {
        let s = (p - self.min) * self.inv_cell;
        // NaN fails both comparisons.
        if s.x >= 1.0 && s.y >= 1.0 && s.x < (self.nx - 1) as Real && s.y < (self.ny - 1) as Real {
            Some((s.x as usize, s.y as usize))
        } else {
            None
        }
    }

    /// Counting sort of positions into cells: fills `starts` and `order` (indices sorted by cell,
    /// stable, so equal cells keep their previous order).
    fn counting_sort(&mut self, pos: &[Vector], which: Which) -> Result<(), OutOfGrid> {
        let ncell = self.nx * self.ny;
        self.cell_of.resize(pos.len(), 0);
        let (lo, hi) = self.domain;
        let fluid = matches!(which, Which::Fluid);
        for (i, &p) in pos.iter().enumerate() {
            // Fluid must stay in the domain proper (NaN fails the comparisons).
            let inside = p.x >= lo.x && p.y >= lo.y && p.x <= hi.x && p.y <= hi.y;
            if fluid && !inside {
                return Err(OutOfGrid { index: i, pos: p });
            }
            let (cx, cy) = self.coords(p).ok_or(OutOfGrid { index: i, pos: p })?;
            self.cell_of[i] = (cy * self.nx + cx) as u32;
        }
        let (starts, order) = match which {
            Which::Fluid => (&mut self.fluid_start, &mut self.perm),
            Which::Boundary => (&mut self.boundary_start, &mut self.boundary_order),
        };
        starts.iter_mut().for_each(|s| *s = 0);
        for &c in &self.cell_of {
            starts[c as usize + 1] += 1;
        }
        for c in 0..ncell {
            starts[c + 1] += starts[c];
        }
        order.resize(pos.len(), 0);
        // Use `starts[c]` as a running cursor, then shift back.
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut starts[c as usize];
            order[*slot as usize] = i as u32;
            *slot += 1;
        }
        for c in (1..=ncell).rev() {
            starts[c] = starts[c - 1];
        }
        starts[0] = 0;
        Ok(())
    }

    /// Sorts fluid positions by cell; afterwards `perm` holds the permutation to apply to every field.
    pub fn sort_fluid(&mut self, pos: &[Vector]) -> Result<(), OutOfGrid> {
        self.counting_sort(pos, Which::Fluid)
    }

    /// Bins boundary particles by cell (their storage order is kept).
    pub fn bin_boundary(&mut self, pos: &[Vector]) -> Result<(), OutOfGrid> {
        self.counting_sort(pos, Which::Boundary)
    }

    /// The contiguous fluid ranges of the three rows of cells around `p` (which must be inside).
    #[inline]
    pub fn fluid_ranges(&self, p: Vector) -> [std::ops::Range<usize>; 3] {
        self.ranges(p, &self.fluid_start)
    }

    /// The ranges into `boundary_order` of the three rows of cells around `p`.
    #[inline]
    pub fn boundary_ranges(&self, p: Vector) -> [std::ops::Range<usize>; 3] {
        self.ranges(p, &self.boundary_start)
    }

    #[inline]
    fn ranges(&self, p: Vector, starts: &[u32]) -> [std::ops::Range<usize>; 3] {
        let s = (p - self.min) * self.inv_cell;
        let (cx, cy) = (s.x as usize, s.y as usize);
        let row = |y: usize| {
            let c = y * self.nx + cx;
            starts[c - 1] as usize..starts[c + 2] as usize
        };
        [row(cy - 1), row(cy), row(cy + 1)]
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

    #[test]
    fn sorted_ranges_contain_every_neighbour() {
        let min = Vector::new(0.0, 0.0);
        let max = Vector::new(1.0, 0.7);
        let support = 0.09;
        let mut grid = CellGrid::new(min, max, support);
        assert!(grid.cell >= support);
        // A pseudo-random cloud.
        let mut s = 12345u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as Real / (1u64 << 53) as Real
        };
        let pos: Vec<Vector> = (0..2000).map(|_| Vector::new(rnd(), 0.7 * rnd())).collect();
        grid.sort_fluid(&pos).unwrap();
        let sorted: Vec<Vector> = grid.perm.iter().map(|&j| pos[j as usize]).collect();
        for (a, &pa) in sorted.iter().enumerate().step_by(37) {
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
        }
        assert!(grid.coords(Vector::new(-0.2, 0.1)).is_none());
        assert!(grid.coords(Vector::new(Real::NAN, 0.1)).is_none());
        let err = grid
            .sort_fluid(&[Vector::new(0.5, 0.5), Vector::new(5.0, 0.5)])
            .unwrap_err();
        assert_eq!(err.index, 1);
    }
}
