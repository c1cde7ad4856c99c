//! The dynamic state of a [`Simulation`], to stop a run and continue it later bit for bit.
//!
//! A simulation is its case (fluids, geometry, parameters: rebuilt from the case by the case crate)
//! plus the state here: the clock, the counters and every per-particle field the next step reads —
//! including the rates and derived fields of the last force evaluation (`acc`, `p`, `drho`, the
//! sound speed `c`), which the next step uses before it evaluates them again. So
//! `rebuilt.restore(sim.state())` continues exactly as `sim` would: the particles keep their order
//! (the cell sort of a sorted set is the identity, so the neighbour sums add in the same order),
//! the neighbour lists kept over several steps are rebuilt from the positions of the last sort
//! (`build_pos`: the same lists, and the same steps until the next sort) and every `f64` is stored as
//! its bits.
//!
//! The struct is plain data (serde, no enums) so that any serde format stores it; the file format
//! (`checkpoint.bin`: header, case, this state and the run loop's state) lives in airwater-io.
//!
//! **Rigid bodies** (not there yet): add `pub bodies: Vec<BodyState>` to [`SimState`] (pose,
//! velocity, angular velocity, force, torque, … of each body, `#[serde(default)]`), fill it in
//! [`Simulation::state`], and in [`Simulation::restore`] check the count against `self.bodies`, set
//! each body and place its boundary particles (or keep restoring `boundary_pos` / `boundary_vel`,
//! which already hold them). Bump `FORMAT_VERSION` in airwater-io's checkpoint module then.

use crate::bodies::RigidBody;
use crate::math::{Real, Vec2, Vector};
use crate::particles::FluidParticles;
use crate::simulation::Simulation;
use serde::{Deserialize, Serialize};

/// Every field of the fluid particles, in their current (cell-sorted) order.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct ParticleState<V: Vector = Vec2> {
    /// Position \[m\].
    pub pos: Vec<V>,
    /// Velocity [m/s].
    pub vel: Vec<V>,
    /// Density [kg/m³].
    pub rho: Vec<Real>,
    /// Mass [kg/m].
    pub mass: Vec<Real>,
    /// Fluid index.
    pub fluid: Vec<u16>,
    /// Particle id.
    pub id: Vec<u32>,
    /// Acceleration of the last force evaluation [m/s²].
    pub acc: Vec<V>,
    /// Absolute pressure of the last force evaluation \[Pa\].
    pub p: Vec<Real>,
    /// Density rate of the last continuity pass [kg/m³/s].
    pub drho: Vec<Real>,
    /// Sound speed of the last force evaluation [m/s].
    pub c: Vec<Real>,
    /// Position at the last cell sort \[m\]: the neighbour lists are kept over several steps (see
    /// [`crate::neighbours`]), and a restored run sorts and lists by these, as the saved run did.
    pub build_pos: Vec<V>,
}

/// The dynamic state of a simulation (see the module doc).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct SimState<V: Vector = Vec2> {
    /// Simulated time \[s\].
    pub time: Real,
    /// Steps taken.
    pub step_count: u64,
    /// Force evaluations since the start.
    pub force_evaluations: u64,
    /// Last time step \[s\].
    pub dt: Real,
    /// Boundary-line crossings since the start.
    pub crossings: u64,
    /// The largest fluid speed since t = 0 (see `Simulation::peak_speed`) [m/s].
    pub peak_speed: Real,
    /// Time-step floor \[s\] (from the first step of the original start).
    pub dt_floor: Real,
    /// Number of fluids (a check against the rebuilt simulation).
    pub fluids: u32,
    /// The fluid particles.
    pub particles: ParticleState<V>,
    /// Boundary particle positions \[m\].
    pub boundary_pos: Vec<V>,
    /// Boundary particle velocities [m/s].
    pub boundary_vel: Vec<V>,
    /// Boundary particles' normals (bodies turn them).
    pub boundary_normal: Vec<V>,
    /// The rigid bodies: pose, velocities, loads, accelerations.
    pub bodies: Vec<V::Body>,
}

impl<V: Vector> Default for SimState<V> {
    fn default() -> Self {
        Self {
            time: 0.0,
            step_count: 0,
            force_evaluations: 0,
            dt: 0.0,
            crossings: 0,
            peak_speed: 0.0,
            dt_floor: 0.0,
            fluids: 0,
            particles: ParticleState::default(),
            boundary_pos: Vec::new(),
            boundary_vel: Vec::new(),
            boundary_normal: Vec::new(),
            bodies: Vec::new(),
        }
    }
}

/// The fields a restore swaps in before its sort.
type SortedFields<V> = (FluidParticles<V>, Vec<Real>, Vec<V>, Vec<V>, Vec<V>);

/// Why a state does not fit a simulation.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("the checkpoint does not fit the case: {0}")]
pub struct RestoreError(pub String);

impl<V: Vector> Simulation<V> {
    /// The dynamic state, to continue from with [`Simulation::restore`].
    pub fn state(&self) -> SimState<V> {
        let fp = &self.particles;
        // The owned particles: halos are made again from them.
        let (n, nb) = (self.len(), self.boundary_len());
        SimState {
            time: self.time,
            step_count: self.step_count,
            force_evaluations: self.force_evaluations,
            dt: self.dt,
            crossings: self.crossings,
            peak_speed: self.peak_speed,
            dt_floor: self.dt_floor,
            fluids: self.fluids.len() as u32,
            particles: ParticleState {
                pos: fp.pos[..n].to_vec(),
                vel: fp.vel[..n].to_vec(),
                rho: fp.rho[..n].to_vec(),
                mass: fp.mass[..n].to_vec(),
                fluid: fp.fluid[..n].to_vec(),
                id: fp.id[..n].to_vec(),
                acc: fp.acc[..n].to_vec(),
                p: fp.p[..n].to_vec(),
                drho: fp.drho[..n].to_vec(),
                c: self.c[..n].to_vec(),
                build_pos: self.build_pos[..n.min(self.build_pos.len())].to_vec(),
            },
            boundary_pos: self.boundary.pos[..nb].to_vec(),
            boundary_vel: self.boundary.vel[..nb].to_vec(),
            boundary_normal: self.boundary.normal[..nb].to_vec(),
            bodies: self.bodies.clone(),
        }
    }

    /// Replaces the dynamic state by `state`, taken from a simulation built from the same case.
    /// Checks that it fits (counts, lengths, fluid indices, ids a permutation, positions inside the
    /// domain) and leaves `self` unchanged when it does not.
    pub fn restore(&mut self, state: SimState<V>) -> Result<(), RestoreError> {
        self.check_fits(&state)?;
        let err = |m: String| Err(RestoreError(m));
        let ps = state.particles;
        let particles = FluidParticles {
            pos: ps.pos,
            vel: ps.vel,
            rho: ps.rho,
            mass: ps.mass,
            fluid: ps.fluid,
            id: ps.id,
            acc: ps.acc,
            p: ps.p,
            drho: ps.drho,
        };
        let mut other = (
            particles,
            ps.c,
            state.boundary_pos,
            state.boundary_vel,
            ps.build_pos,
        );
        self.swap_sorted_fields(&mut other);
        self.remake_boundary_halos();
        if let Err(e) = self.sort_at_build() {
            // Back to the state before, binned again so that the simulation stays usable.
            self.swap_sorted_fields(&mut other);
            self.remake_boundary_halos();
            let _ = self.sort_at_build();
            return err(format!("{e}"));
        }
        self.follow_sort_permutation();
        self.boundary.normal = state.boundary_normal;
        self.bodies = state.bodies;
        // The mirror vectors turn with their body, as its normals do.
        let bp = &mut self.boundary;
        for body in &self.bodies {
            for k in body.particles() {
                let f = bp.frame[k] as usize;
                bp.mirror[k] = body.turn(bp.local_mirror[f]);
            }
        }
        if self.halos.any() {
            self.remake_boundary_halos();
            self.sync_fluid_halos();
            // The halos are where they were: the binning of the sort stands.
        }
        self.time = state.time;
        self.step_count = state.step_count;
        self.force_evaluations = state.force_evaluations;
        self.dt = state.dt;
        self.crossings = state.crossings;
        self.peak_speed = state.peak_speed;
        self.dt_floor = state.dt_floor;
        Ok(())
    }

    /// Swaps the fields a restore sets before its sort (the fluid particles, their sound speeds,
    /// the boundary positions and velocities, the positions at the last sort) with `other`.
    fn swap_sorted_fields(&mut self, other: &mut SortedFields<V>) {
        std::mem::swap(&mut self.particles, &mut other.0);
        std::mem::swap(&mut self.c, &mut other.1);
        std::mem::swap(&mut self.boundary.pos, &mut other.2);
        std::mem::swap(&mut self.boundary.vel, &mut other.3);
        std::mem::swap(&mut self.build_pos, &mut other.4);
    }

    /// Checks that `state` fits this simulation (see [`Simulation::restore`]).
    fn check_fits(&self, state: &SimState<V>) -> Result<(), RestoreError> {
        let err = |m: String| Err(RestoreError(m));
        let n = self.len();
        let ps = &state.particles;
        if state.fluids as usize != self.fluids.len() {
            return err(format!(
                "{} fluids, the case has {}",
                state.fluids,
                self.fluids.len()
            ));
        }
        if ps.pos.len() != n {
            return err(format!(
                "{} fluid particles, the case has {n}",
                ps.pos.len()
            ));
        }
        let lengths = [
            ("vel", ps.vel.len()),
            ("rho", ps.rho.len()),
            ("mass", ps.mass.len()),
            ("fluid", ps.fluid.len()),
            ("id", ps.id.len()),
            ("acc", ps.acc.len()),
            ("p", ps.p.len()),
            ("drho", ps.drho.len()),
            ("c", ps.c.len()),
            ("build_pos", ps.build_pos.len()),
        ];
        if let Some((name, len)) = lengths.iter().find(|(_, len)| *len != n) {
            return err(format!("{len} values of `{name}` for {n} particles"));
        }
        if let Some(f) = ps.fluid.iter().find(|&&f| f as usize >= self.fluids.len()) {
            return err(format!("fluid index {f} of {} fluids", self.fluids.len()));
        }
        let mut seen = vec![false; n];
        for &id in &ps.id {
            match seen.get_mut(id as usize) {
                Some(s) if !*s => *s = true,
                _ => return err(format!("particle id {id} repeated or out of range")),
            }
        }
        let nb = self.boundary_len();
        if state.bodies.len() != self.bodies.len()
            || state
                .bodies
                .iter()
                .zip(&self.bodies)
                .any(|(a, b)| a.name() != b.name() || a.particles() != b.particles())
        {
            return err(format!(
                "{} bodies that do not match the case's {}",
                state.bodies.len(),
                self.bodies.len()
            ));
        }
        if state.boundary_pos.len() != nb
            || state.boundary_vel.len() != nb
            || state.boundary_normal.len() != nb
        {
            return err(format!(
                "{} boundary particles, the case has {nb}",
                state.boundary_pos.len()
            ));
        }
        Ok(())
    }

    /// After the sort of a restore: the fields the sort does not move follow its permutation.
    fn follow_sort_permutation(&mut self) {
        // The stored order was sorted, so the sort is the identity and moved nothing. Were it not,
        // the fields the sort does not move follow the same permutation.
        // The owned particles; their halos follow them.
        let perm = &self.grid.perm[..self.len()];
        if perm.iter().enumerate().any(|(i, &j)| i != j as usize) {
            let perm = perm.to_vec();
            fn reorder<T: Copy>(v: &mut [T], perm: &[u32]) {
                let moved: Vec<T> = perm.iter().map(|&j| v[j as usize]).collect();
                v[..perm.len()].copy_from_slice(&moved);
            }
            reorder(&mut self.particles.p, &perm);
            reorder(&mut self.particles.drho, &perm);
            reorder(&mut self.c, &perm);
            reorder(&mut self.particles.acc, &perm);
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::particles::{BoundaryParticles, FluidParticles};
    use crate::physics::PhysicsParams;
    use crate::sample;
    use crate::simulation::Settings;

    /// A swirling block of water over a wall (its particles change cells).
    pub(crate) fn sim() -> Simulation {
        let dx = 0.1;
        let water = sample::water(20.0, 0.0, 400.0, 4000.0);
        let mut fp = FluidParticles::default();
        for i in 0..8 {
            for j in 0..6 {
                let x = Vec2::new((i as Real + 0.5) * dx, (j as Real + 0.5) * dx);
                // A swirl, so that particles change cells.
                let v = Vec2::new(-(x.y - 0.3), x.x - 0.4) * 5.0;
                fp.push(x, v, 1000.0, 1000.0 * dx * dx, 0);
            }
        }
        let mut bp = BoundaryParticles::default();
        for i in 0..20 {
            bp.push_wall(Vec2::new(i as Real * 0.05, -0.05), Vec2::Y, true);
        }
        let params = PhysicsParams {
            alpha: 0.05,
            boundary_volume: dx * dx,
            boundary_mass: 1000.0 * dx * dx,
            core_h: 0.45 * dx,
            ..sample::params(dx)
        };
        let settings = Settings {
            dt_floor_fraction: 0.0,
            ..sample::settings(dx, Vec2::new(-1.0, -1.0), Vec2::new(2.0, 2.0))
        };
        Simulation::new(vec![water], fp, bp, params, settings).unwrap()
    }

    #[test]
    fn a_restored_simulation_continues_bit_for_bit() {
        // A skin of h keeps the swirl's lists for a few steps (it moves about 0.1 h per step).
        let mut a = sim().with_neighbour_skin(1.0).unwrap();
        for _ in 0..20 {
            a.step().unwrap();
        }
        let saved = a.state();
        // Saved while the neighbour lists of an earlier step are in use (so that the restore must
        // rebuild those, not lists for the saved positions).
        assert_ne!(saved.particles.build_pos, saved.particles.pos);
        assert!(a.neighbour_builds < a.step_count);
        for _ in 0..30 {
            a.step().unwrap();
        }
        let mut b = sim().with_neighbour_skin(1.0).unwrap();
        b.restore(saved).unwrap();
        for _ in 0..30 {
            b.step().unwrap();
        }
        assert_eq!(a.state(), b.state());
        assert_eq!(a.time.to_bits(), b.time.to_bits());
    }

    #[test]
    fn a_state_that_does_not_fit_is_refused_and_changes_nothing() {
        let mut a = sim();
        let before = a.state();
        let mut s = before.clone();
        s.particles.id[3] = s.particles.id[4];
        assert!(a.restore(s).unwrap_err().0.contains("repeated"));
        let mut s = before.clone();
        s.particles.c.pop();
        assert!(a.restore(s).unwrap_err().0.contains("`c`"));
        let mut s = before.clone();
        s.particles.pos[0] = Vec2::new(5.0, 0.5);
        assert!(a.restore(s).unwrap_err().0.contains("left the domain"));
        let mut s = before.clone();
        s.fluids = 2;
        assert!(a.restore(s).is_err());
        assert_eq!(a.state(), before);
        a.step().unwrap();
    }
}
