//! Particle storage as structures of arrays.
//!
//! One [`FluidParticles`] set holds every fluid, each particle tagged by its fluid's index; the set is
//! reordered by cell every step, so `id` keeps each particle's original number for outputs.
//! [`BoundaryParticles`] are the walls' and bodies' force particles: their density is constant, their
//! volume is one fluid layer per length of boundary (`dx²/β`), and a body's particles are placed from
//! the body's pose (`owner`, `offset`), never integrated on their own.

use crate::math::{Real, Vec2, Vec3, Vector};

/// Fluid particles: state, derived fields and rates, one entry per particle.
#[derive(Clone, Debug, Default)]
pub struct FluidParticles<V: Vector = Vec2> {
    /// Position \[m\].
    pub pos: Vec<V>,
    /// Velocity [m/s].
    pub vel: Vec<V>,
    /// Density [kg/m³].
    pub rho: Vec<Real>,
    /// Mass [kg/m].
    pub mass: Vec<Real>,
    /// Index of the particle's fluid in `Simulation::fluids`.
    pub fluid: Vec<u16>,
    /// Original particle number (stable across reordering).
    pub id: Vec<u32>,
    /// Acceleration from the last force evaluation [m/s²].
    pub acc: Vec<V>,
    /// Absolute pressure from the last force evaluation \[Pa\].
    pub p: Vec<Real>,
    /// Density rate from the last continuity pass [kg/m³/s].
    pub drho: Vec<Real>,
}

impl<V: Vector> FluidParticles<V> {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Keeps the first `n` particles.
    pub fn truncate(&mut self, n: usize) {
        self.pos.truncate(n);
        self.vel.truncate(n);
        self.rho.truncate(n);
        self.mass.truncate(n);
        self.fluid.truncate(n);
        self.id.truncate(n);
        self.acc.truncate(n);
        self.p.truncate(n);
        self.drho.truncate(n);
    }

    /// Appends a copy of particle `a` shifted by `shift` (a halo across a periodic boundary).
    pub fn push_copy(&mut self, a: usize, shift: V) {
        self.pos.push(self.pos[a] + shift);
        self.vel.push(self.vel[a]);
        self.rho.push(self.rho[a]);
        self.mass.push(self.mass[a]);
        self.fluid.push(self.fluid[a]);
        self.id.push(self.id[a]);
        self.acc.push(self.acc[a]);
        self.p.push(self.p[a]);
        self.drho.push(self.drho[a]);
    }

    /// Adds a particle at rest-state values; rates start at zero.
    pub fn push(&mut self, pos: V, vel: V, rho: Real, mass: Real, fluid: u16) {
        self.id.push(self.pos.len() as u32);
        self.pos.push(pos);
        self.vel.push(vel);
        self.rho.push(rho);
        self.mass.push(mass);
        self.fluid.push(fluid);
        self.acc.push(V::ZERO);
        self.p.push(0.0);
        self.drho.push(0.0);
    }
}

/// Who a boundary particle belongs to.
pub const WALL: u32 = u32::MAX;

/// Boundary force particles of walls and bodies.
#[derive(Clone, Debug, Default)]
pub struct BoundaryParticles<V: Vector = Vec2> {
    /// Position \[m\].
    pub pos: Vec<V>,
    /// Velocity [m/s] (zero on walls).
    pub vel: Vec<V>,
    /// Unit normal of the boundary line at the particle (the bisector at a corner); its sign is free.
    pub normal: Vec<V>,
    /// Whether crossings of the line through this particle are counted (not at corners, line ends or
    /// the second row of a wall).
    pub watch: Vec<bool>,
    /// [`WALL`] or the index of the owning body.
    pub owner: Vec<u32>,
    /// For each particle, its entry in the body-frame fields below, or [`NO_FRAME`] (a wall, whose
    /// world fields never change: walls carry no body frame, 68 bytes a particle saved).
    pub frame: Vec<u32>,
    /// Position in the owner's body frame, relative to its centre of mass \[m\], per body entry.
    pub offset: Vec<V>,
    /// Normal in the owner's body frame, per body entry.
    pub local_normal: Vec<V>,
    /// From the particle to its mirror image across the boundary line, in the owner's body frame
    /// \[m\], per body entry: twice the vector to the nearest point of the line (zero: no image,
    /// e.g. a row on the line).
    pub local_mirror: Vec<V>,
    /// From the particle to its mirror image in the world frame, turned with the owner when it is
    /// placed \[m\].
    pub mirror: Vec<V>,
}

/// [`BoundaryParticles::frame`] of a wall particle.
pub const NO_FRAME: u32 = u32::MAX;

impl<V: Vector> BoundaryParticles<V> {
    /// Number of boundary particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True when there are no boundary particles.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Adds a wall particle.
    pub fn push_wall(&mut self, pos: V, normal: V, watch: bool) {
        self.pos.push(pos);
        self.vel.push(V::ZERO);
        self.normal.push(normal);
        self.watch.push(watch);
        self.owner.push(WALL);
        self.frame.push(NO_FRAME);
        self.mirror.push(V::ZERO);
    }

    /// Adds a particle of body `owner` at `pos`, body-frame offset `offset` from the centre of mass,
    /// body-frame `normal`; its position and velocity are set again whenever the body is placed.
    pub fn push_body(&mut self, owner: u32, pos: V, offset: V, normal: V, watch: bool) {
        self.pos.push(pos);
        self.vel.push(V::ZERO);
        self.normal.push(normal);
        self.watch.push(watch);
        self.owner.push(owner);
        self.frame.push(self.offset.len() as u32);
        self.offset.push(offset);
        self.local_normal.push(normal);
        self.local_mirror.push(V::ZERO);
        self.mirror.push(V::ZERO);
    }

    /// Appends a copy of particle `k` shifted by `shift` (a halo across a periodic boundary); it
    /// shares the source's body-frame entry and is not placed by its body (its halo is refreshed).
    pub fn push_copy(&mut self, k: usize, shift: V) {
        self.pos.push(self.pos[k] + shift);
        self.vel.push(self.vel[k]);
        self.normal.push(self.normal[k]);
        self.watch.push(self.watch[k]);
        self.owner.push(self.owner[k]);
        self.frame.push(self.frame[k]);
        self.mirror.push(self.mirror[k]);
    }

    /// Keeps the first `n` particles.
    pub fn truncate(&mut self, n: usize) {
        self.pos.truncate(n);
        self.vel.truncate(n);
        self.normal.truncate(n);
        self.watch.truncate(n);
        self.owner.truncate(n);
        self.frame.truncate(n);
        self.mirror.truncate(n);
        // Entries are made in push order and copies share their source's: the kept particles use
        // the entries up to the largest of theirs.
        let entries = self.frame.iter().filter(|&&f| f != NO_FRAME).max();
        let entries = entries.map_or(0, |&f| f as usize + 1);
        self.offset.truncate(entries);
        self.local_normal.truncate(entries);
        self.local_mirror.truncate(entries);
    }

    /// Particle `k`'s entry in the body-frame fields, `None` for a wall.
    #[inline]
    pub fn frame_of(&self, k: usize) -> Option<usize> {
        let f = self.frame[k];
        (f != NO_FRAME).then_some(f as usize)
    }

    /// Particle `k`'s position in its owner's body frame \[m\] (a wall's: its position).
    pub fn body_offset(&self, k: usize) -> V {
        self.frame_of(k).map_or(self.pos[k], |f| self.offset[f])
    }

    /// Sets the vector from particle `k` to its mirror image, in the owner's body frame \[m\] (and
    /// in the world frame, where the owner stands now: a body places it again when it moves).
    pub fn set_mirror(&mut self, k: usize, local: V) {
        if let Some(f) = self.frame_of(k) {
            self.local_mirror[f] = local;
        }
        self.mirror[k] = local;
    }
}

impl BoundaryParticles<Vec3> {
    /// Adds the wall band of the closed box from `a` to `b` on the lattice `origin + (i + ½) dx`:
    /// the lattice points outside the box within `depth` spacings of it on every axis, each with
    /// its mirror image across the nearest point of the box and its normal towards it; the first
    /// layer of a face (not along an edge or at a corner) counts crossings.
    pub fn push_box_band(&mut self, dx: Real, depth: Real, origin: Vec3, (a, b): (Vec3, Vec3)) {
        let reach = depth * dx;
        let first = ((a - origin) / dx - depth - 0.5).floor();
        let last = ((b - origin) / dx + depth).ceil();
        for k in first.z as i64..=last.z as i64 {
            for j in first.y as i64..=last.y as i64 {
                for i in first.x as i64..=last.x as i64 {
                    let p = origin + (Vec3::new(i as Real, j as Real, k as Real) + 0.5) * dx;
                    let d = p.clamp(a, b) - p;
                    if d == Vec3::ZERO || d.abs().max_element() > reach {
                        continue;
                    }
                    let outside = d.to_array().iter().filter(|c| **c != 0.0).count();
                    let n = self.len();
                    self.push_wall(p, d.normalize(), outside == 1 && d.length() < dx);
                    self.set_mirror(n, 2.0 * d);
                }
            }
        }
    }
}
