//! Periodic boundaries by halo copies (ours; the layout of the halos of domain-decomposed SPH).
//!
//! Along a periodic axis the domain `[lo, hi)` repeats with the period `L = hi − lo`. At every sort
//! the owned fluid particles are wrapped into `[lo, hi)`, and each one within `R` (the support and
//! the lists' skin) of a periodic face gets a copy, its halo, shifted by `∓L` to the other side
//! (by both shifts near an edge or a corner of two or three periodic axes). Halos are stored
//! after the owned particles, sorted by cell among themselves ([`CellGrid::halo_rows`]): they are
//! neighbours in every sum but never summed for. Each pass computes the owned particles, and the
//! halos take their source's fields after each stage (`sync_fluid_halos`), so a pair
//! across the seam is summed exactly as the same pair inside. The lists' argument holds across
//! the seam: a pair closer than the support now was closer than `R` at the sort, so the source
//! was within `R` of the face and has its halo. Boundary particles within `R` of a face have
//! halos too: the walls' made once, the bodies' made again whenever the bodies are placed (a body
//! may span the seam). Only owned particles are written out, saved or counted.
//!
//! [`CellGrid::halo_rows`]: crate::neighbours::CellGrid::halo_rows

use super::Simulation;
use crate::bodies::RigidBody;
use crate::math::{Real, Vector};
use crate::particles::BoundaryParticles;

/// The periodic faces of a domain.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Seams<V: Vector> {
    /// The period along each axis \[m\]; 0 along an axis that is not periodic.
    period: V,
    /// The domain's lower and upper corners \[m\].
    lo: V,
    hi: V,
    /// Particles within this distance of a periodic face get a halo \[m\].
    pub reach: Real,
}

/// The halo copies of a periodic simulation (none without periodic axes).
#[derive(Clone, Debug, Default)]
pub(crate) struct Halos<V: Vector> {
    /// Where the copies are made.
    pub seams: Seams<V>,
    /// Owned fluid particles: the fluid's halos are `owned..`.
    pub owned: usize,
    /// Source and shift of each fluid halo.
    src: Vec<u32>,
    shift: Vec<V>,
    /// Owned boundary particles, then the walls' halos end at `wall_end`; the bodies' follow.
    pub boundary_owned: usize,
    wall_end: usize,
    boundary_src: Vec<u32>,
    boundary_shift: Vec<V>,
    /// Scratch of the remap after a sort.
    scratch_src: Vec<u32>,
    scratch_shift: Vec<V>,
}

impl<V: Vector> Halos<V> {
    /// Halos for the periodic axes `periodic` of the domain `[lo, hi)`, within `reach` of a face.
    pub(crate) fn new(periodic: [bool; 3], lo: V, hi: V, reach: Real) -> Self {
        let seams = Seams {
            period: V::from_axes(|i| {
                if periodic[i] {
                    hi.axis(i) - lo.axis(i)
                } else {
                    0.0
                }
            }),
            lo,
            hi,
            reach,
        };
        Self {
            seams,
            ..Self::default()
        }
    }

    /// Whether any axis is periodic.
    pub(crate) fn any(&self) -> bool {
        self.seams.period != V::ZERO
    }
}

impl<V: Vector> Halos<V> {
    /// Drops `bp`'s halos and appends those of its walls' particles (the bodies' follow, from
    /// [`Simulation::place_body_halos`]).
    pub(crate) fn copy_walls(&mut self, bp: &mut BoundaryParticles<V>) {
        bp.truncate(self.boundary_owned);
        self.boundary_src.clear();
        self.boundary_shift.clear();
        for k in (0..self.boundary_owned).filter(|&k| bp.owner[k] == crate::particles::WALL) {
            let (src, shift) = (&mut self.boundary_src, &mut self.boundary_shift);
            self.seams.push_shifts(k, bp.pos[k], src, shift);
        }
        self.wall_end = self.boundary_src.len();
        for (&k, &s) in self.boundary_src.iter().zip(&self.boundary_shift) {
            bp.push_copy(k as usize, s);
        }
    }
}

impl<V: Vector> Seams<V> {
    /// The periodic axes.
    fn axes(&self) -> impl Iterator<Item = usize> + '_ {
        (0..V::DIM).filter(|&i| self.period.axis(i) > 0.0)
    }

    /// `p` wrapped into `[lo, hi)` along the periodic axes.
    pub(crate) fn wrap(&self, p: V) -> V {
        V::from_axes(|i| {
            let (x, l) = (p.axis(i), self.period.axis(i));
            if l > 0.0 && x < self.lo.axis(i) {
                x + l
            } else if l > 0.0 && x >= self.hi.axis(i) {
                x - l
            } else {
                x
            }
        })
    }

    /// Pushes the source `k` and every shift that takes `p` (inside `[lo, hi)`, or just beyond)
    /// into the reach of the other side of a periodic face onto `src` and `shift`: one shift per
    /// face near, and their sums near an edge or a corner.
    fn push_shifts(&self, k: usize, p: V, src: &mut Vec<u32>, shift: &mut Vec<V>) {
        // Per axis: no shift, and the shift towards the far side where the face is near.
        let mut options = [[0.0; 3]; 3];
        let mut counts = [1usize; 3];
        for i in self.axes() {
            let (x, l) = (p.axis(i), self.period.axis(i));
            if x < self.lo.axis(i) + self.reach {
                options[i][counts[i]] = l;
                counts[i] += 1;
            }
            if x >= self.hi.axis(i) - self.reach {
                options[i][counts[i]] = -l;
                counts[i] += 1;
            }
        }
        for a in 0..counts[0] {
            for b in 0..counts[1] {
                for c in 0..counts[2] {
                    if a + b + c > 0 {
                        let pick = [options[0][a], options[1][b], options[2][c]];
                        src.push(k as u32);
                        shift.push(V::from_axes(|i| pick[i]));
                    }
                }
            }
        }
    }
}

impl<V: Vector> Simulation<V> {
    /// Drops the fluid's halos, and wraps the owned particles into the domain unless the sort is
    /// by the positions of the last sort (`at_build`, which a restored state brings; they were
    /// wrapped then). Before the owned particles' sort.
    pub(super) fn drop_fluid_halos(&mut self, at_build: bool) {
        let n = self.halos.owned;
        self.particles.truncate(n);
        self.build_pos.truncate(n.min(self.build_pos.len()));
        if !at_build {
            for p in &mut self.particles.pos {
                *p = self.halos.seams.wrap(*p);
            }
        }
    }

    /// Appends the halos of the sorted owned particles, in their order, by the positions the
    /// sort went by (the current ones, or with `at_build` those of the last sort, shifted too).
    pub(super) fn add_fluid_halos(&mut self, at_build: bool) {
        let n = self.halos.owned;
        let h = &mut self.halos;
        h.src.clear();
        h.shift.clear();
        for a in 0..n {
            let key = if at_build {
                self.build_pos[a]
            } else {
                self.particles.pos[a]
            };
            h.seams.push_shifts(a, key, &mut h.src, &mut h.shift);
        }
        for (&a, &s) in h.src.iter().zip(&h.shift) {
            self.particles.push_copy(a as usize, s);
            if at_build {
                let b = self.build_pos[a as usize] + s;
                self.build_pos.push(b);
            }
        }
    }

    /// After the sort that followed [`Simulation::add_fluid_halos`] (`perm`: new position `i`
    /// holds old particle `perm[i]`; the owned stay where they are): each halo's source and
    /// shift in the new order, and the fields the sort does not move sized for the halos too.
    pub(super) fn remap_fluid_halos(&mut self) {
        let n = self.halos.owned;
        let perm = &self.grid.perm;
        debug_assert!(perm[..n].iter().enumerate().all(|(i, &j)| i == j as usize));
        let h = &mut self.halos;
        h.scratch_src.clear();
        h.scratch_shift.clear();
        for &j in &perm[n..] {
            let old = j as usize - n;
            h.scratch_src.push(h.src[old]);
            h.scratch_shift.push(h.shift[old]);
        }
        std::mem::swap(&mut h.src, &mut h.scratch_src);
        std::mem::swap(&mut h.shift, &mut h.scratch_shift);
        let total = self.particles.pos.len();
        let fp = &mut self.particles;
        fp.acc.resize(total, V::ZERO);
        fp.p.resize(total, 0.0);
        fp.drho.resize(total, 0.0);
        self.c.resize(total, 0.0);
        self.volume.resize(total, 0.0);
    }

    /// The fluid's halos take their source's state: position (shifted), velocity, density,
    /// pressure, sound speed and volume.
    pub(crate) fn sync_fluid_halos(&mut self) {
        let n = self.halos.owned;
        let fp = &mut self.particles;
        for (j, (&a, &s)) in self.halos.src.iter().zip(&self.halos.shift).enumerate() {
            let (a, k) = (a as usize, n + j);
            fp.pos[k] = fp.pos[a] + s;
            fp.vel[k] = fp.vel[a];
            fp.rho[k] = fp.rho[a];
            fp.p[k] = fp.p[a];
            self.c[k] = self.c[a];
            self.volume[k] = self.volume[a];
        }
    }

    /// After the owned boundary particles' fields were replaced (a restore): their halos made
    /// again from them (nothing without periodic axes).
    pub(crate) fn remake_boundary_halos(&mut self) {
        if self.halos.any() {
            self.make_boundary_halos();
        }
    }

    /// Makes the walls' halos (once, at the start; walls do not move) and the bodies'.
    pub(super) fn make_boundary_halos(&mut self) {
        self.halos.copy_walls(&mut self.boundary);
        self.place_body_halos();
    }

    /// Makes the bodies' halos again at their placed particles (after the bodies are placed).
    pub(super) fn place_body_halos(&mut self) {
        if !self.halos.any() {
            return;
        }
        let h = &mut self.halos;
        let walls = h.boundary_owned + h.wall_end;
        self.boundary.truncate(walls);
        h.boundary_src.truncate(h.wall_end);
        h.boundary_shift.truncate(h.wall_end);
        let bp = &mut self.boundary;
        for body in &self.bodies {
            for k in body.particles() {
                h.seams
                    .push_shifts(k, bp.pos[k], &mut h.boundary_src, &mut h.boundary_shift);
            }
        }
        for (&k, &s) in h.boundary_src[h.wall_end..]
            .iter()
            .zip(&h.boundary_shift[h.wall_end..])
        {
            bp.push_copy(k as usize, s);
        }
    }

    /// The walls' halos' velocities: their source's (a wall particle adopted by a body moves with it).
    pub(super) fn sync_wall_halo_velocities(&mut self) {
        if !self.halos.any() {
            return;
        }
        let h = &self.halos;
        let bp = &mut self.boundary;
        for (i, &k) in h.boundary_src[..h.wall_end].iter().enumerate() {
            bp.vel[h.boundary_owned + i] = bp.vel[k as usize];
        }
    }

    /// The boundary halos' interpolated fluid at their mirror images: their source's.
    pub(super) fn sync_mirror_halos(&mut self) {
        let n = self.halos.boundary_owned;
        let m = &mut self.mirror;
        for (j, &k) in self.halos.boundary_src.iter().enumerate() {
            let (k, c) = (k as usize, n + j);
            if c < m.p.len() {
                m.p[c] = m.p[k];
                m.v[c] = m.v[k];
                m.r[c] = m.r[k];
            }
        }
    }
}
