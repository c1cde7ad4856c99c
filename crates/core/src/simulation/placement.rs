//! Rigid bodies in a simulation: adding them, placing their boundary particles from their pose,
//! checking their clearance and adopting the wall particles on their outline.

use super::{SetupError, Simulation, StepError};
use crate::bodies::RigidBody;
use crate::math::{Real, Vector};

impl<V: Vector> Simulation<V> {
    /// Finds the wall particles whose wall-line point (half way to their mirror image) lies on a
    /// body's outline: within 0.75 dx of one of the body's first-layer particles (which lie 0.5 dx
    /// inside the outline, at most dx apart, so a point of the outline is within 0.71 dx of one and
    /// a point a lattice row off it 1.1 dx or more away). Where a body meets a wall — a piston
    /// flush in its tube — the wall's band continues beyond the contact, and a fluid particle in
    /// the corner is pushed by the wall's particles there across the body's face, not the wall's:
    /// their reaction is the body's. Without this the piston held over air at +10 kPa felt 93.9 %
    /// of its gauge load at dx = 0.01 (96.5 % at 0.005: about 0.3 dx of width lost per corner).
    ///
    /// An adopted particle also moves with the body in the continuity: it takes the velocity of the
    /// body's nearest first-layer particle, so its image is the body's image of the fluid in the
    /// corner (reflected across the wall, then across the moving face). With the walls' velocity
    /// there, the fluid in the corners was compressed as if the face were 0.3 dx narrower at each
    /// corner: the 2D piston's air, 10 dx across, took 6.5 % less compression than its column.
    pub(super) fn adopt_wall_particles(&mut self) {
        self.adopted.clear();
        self.adopted_body.clear();
        self.adopted_source.clear();
        let dx = self.settings.dx;
        let reach2 = (0.75 * dx) * (0.75 * dx);
        let bp = &self.boundary;
        for (b, body) in self.bodies.iter().enumerate() {
            let first_layer = || body.particles().filter(|&k| bp.watch[k]);
            let (lo, hi) = first_layer().fold(
                (V::splat(Real::INFINITY), V::splat(Real::NEG_INFINITY)),
                |(lo, hi), k| (lo.min(bp.pos[k]), hi.max(bp.pos[k])),
            );
            let (lo, hi) = (lo - V::splat(dx), hi + V::splat(dx));
            // Owned particles only: a halo's reaction is its source's.
            for k in 0..self.halos.boundary_owned {
                if bp.owner[k] != crate::particles::WALL {
                    continue;
                }
                let s = bp.pos[k] + bp.mirror[k] * 0.5;
                if !s.within(lo, hi) {
                    continue;
                }
                let nearest = first_layer()
                    .map(|j| ((bp.pos[j] - s).length_squared(), j))
                    .filter(|&(d2, _)| d2 <= reach2)
                    .min_by(|x, y| x.0.total_cmp(&y.0));
                if let Some((_, j)) = nearest {
                    self.adopted.push(k as u32);
                    self.adopted_body.push(b as u32);
                    self.adopted_source.push(j as u32);
                }
            }
        }
        // Every wall particle at rest but the adopted ones (a restored run too, whatever it adopted).
        let bp = &mut self.boundary;
        if !self.bodies.is_empty() {
            for k in 0..self.halos.boundary_owned {
                if bp.owner[k] == crate::particles::WALL {
                    bp.vel[k] = V::ZERO;
                }
            }
        }
        for (&k, &j) in self.adopted.iter().zip(&self.adopted_source) {
            bp.vel[k as usize] = bp.vel[j as usize];
        }
        self.sync_wall_halo_velocities();
    }

    /// Adds rigid bodies whose boundary particles are already in `boundary` (their `first..last`),
    /// places them at their initial pose and evaluates the initial forces again.
    pub fn with_bodies(mut self, bodies: Vec<V::Body>) -> Result<Self, SetupError> {
        let mut next = bodies.first().map_or(0, |b| b.particles().start);
        for (i, b) in bodies.iter().enumerate() {
            let range = b.particles();
            let owned = range.clone().all(|k| self.boundary.owner[k] == i as u32);
            if range.start != next || range.end > self.halos.boundary_owned || !owned {
                return Err(SetupError::Invalid(format!(
                    "body {} ({}): its boundary particles must follow the previous body's",
                    i,
                    b.name()
                )));
            }
            if let Some(why) = b.invalid() {
                return Err(SetupError::Invalid(format!(
                    "body {} ({}): {why}",
                    i,
                    b.name()
                )));
            }
            next = range.end;
        }
        if !bodies.is_empty() && next != self.halos.boundary_owned {
            return Err(SetupError::Invalid(
                "the bodies' boundary particles must come last".into(),
            ));
        }
        self.bodies = bodies;
        if self.time >= 0.0 {
            self.bodies.iter_mut().for_each(RigidBody::start);
        }
        for i in 0..self.bodies.len() {
            let b = &self.bodies[i];
            let (v, w) = (b.velocity(), b.angular_velocity());
            self.place_body(i, v, w);
        }
        self.place_body_halos();
        self.sort()
            .map_err(|e| SetupError::Outside(format!("{e}")))?;
        self.check_bodies()
            .map_err(|e| SetupError::Outside(format!("{e}")))?;
        self.evaluate_forces(self.time);
        self.dt = self.stable_dt();
        self.dt_floor = self.dt * self.settings.dt_floor_fraction;
        Ok(self)
    }

    /// Places body `i`'s boundary particles from its pose, moving with `vel` and `omega`.
    pub(super) fn place_body(&mut self, i: usize, vel: V, omega: V::Spin) {
        let body = &self.bodies[i];
        let bp = &mut self.boundary;
        for k in body.particles() {
            // A body's particles always have a body-frame entry.
            let f = bp.frame[k] as usize;
            let r = body.place(bp.offset[f]);
            bp.pos[k] = r;
            bp.vel[k] = body.point_velocity(r, vel, omega);
            bp.normal[k] = body.turn(bp.local_normal[f]);
            bp.mirror[k] = body.turn(bp.local_mirror[f]);
        }
    }

    /// A body closer than 0.75 dx to a wall or another body: its band has entered theirs (a body
    /// touching a wall line has its first row 1.0 dx from the wall's).
    pub(super) fn check_bodies(&self) -> Result<(), StepError> {
        let limit2 = (0.75 * self.settings.dx).powi(2);
        let bp = &self.boundary;
        for (i, body) in self.bodies.iter().enumerate() {
            for k in body.particles().filter(|&k| bp.watch[k]) {
                let x = bp.pos[k];
                for range in self.grid.boundary_ranges(x) {
                    for &j in &self.grid.boundary_order[range] {
                        let j = j as usize;
                        let owner = bp.owner[j];
                        if owner != i as u32 && (bp.pos[j] - x).length_squared() < limit2 {
                            let other = match self.bodies.get(owner as usize) {
                                Some(b) => format!("body \"{}\"", b.name()),
                                None => "a wall".to_string(),
                            };
                            return Err(StepError::overlap(
                                self.time,
                                self.step_count,
                                format!("body \"{}\" overlaps {other}", body.name()),
                                x,
                            ));
                        }
                    }
                }
            }
        }
        Ok(())
    }
}
