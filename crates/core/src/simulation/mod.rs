//! The simulation: fluids, particles, boundary particles, the grid and the clock; [`Simulation::step`]
//! advances it by one time step of the scheme in [`crate::integrator`].
//!
//! **Quiet start** (ours): a case may ask for a settling phase. The clock then starts at
//! `−settle_time`; while it is negative every velocity is damped by `exp(−γ dt)` each step, the last
//! settling step lands on `t = 0` exactly, and there all velocities are set to zero. Outputs start at
//! `t = 0`.

mod errors;
pub mod periodic;
mod placement;
mod probes;
mod sort;
#[cfg(test)]
mod tests;

pub use errors::{Place, StepError};

use crate::bodies::RigidBody;
use crate::fluid::Fluid;
use crate::integrator;
use crate::kernel::WendlandC2;
use crate::math::{Real, Vec2, Vector};
use crate::neighbours::{self, CellGrid, NeighbourLists};
use crate::particles::{BoundaryParticles, FluidParticles};
use crate::physics::{self, FluidConstants, MirrorFields, PassInput, PhysicsParams};
use crate::timing::{Lap, PhaseTimes};

/// Numerical settings of a simulation.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(bound = "")]
pub struct Settings<V: Vector = Vec2> {
    /// Fluid lattice spacing \[m\].
    pub dx: Real,
    /// Smoothing length over spacing.
    pub h_over_dx: Real,
    /// Courant number.
    pub cfl: Real,
    /// Lower corner of the domain \[m\].
    pub domain_min: V,
    /// Upper corner of the domain \[m\].
    pub domain_max: V,
    /// Duration of the damped settling phase before t = 0 \[s\].
    pub settle_time: Real,
    /// Damping rate γ during settling [1/s].
    pub settle_damping: Real,
    /// A time step below this fraction of the first one stops the run.
    pub dt_floor_fraction: Real,
    /// The axes (x, y, z) along which the domain is periodic ([`periodic`]; z unused in 2D).
    #[serde(default)]
    pub periodic: [bool; 3],
}

/// Why a simulation could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SetupError {
    /// No fluid particles.
    #[error("the case has no fluid particles")]
    NoParticles,
    /// A particle outside the domain.
    #[error("{0} lies outside the domain")]
    Outside(String),
    /// Bad settings.
    #[error("{0}")]
    Invalid(String),
}

/// A two-phase SPH simulation in the space of `V` ([`Vec2`] or [`crate::math::Vec3`]).
#[derive(Clone, Debug)]
pub struct Simulation<V: Vector = Vec2> {
    /// The fluids, indexed by `particles.fluid`.
    pub fluids: Vec<Fluid>,
    /// Fluid particles (sorted by cell).
    pub particles: FluidParticles<V>,
    /// Wall and body particles.
    pub boundary: BoundaryParticles<V>,
    /// Force parameters.
    pub params: PhysicsParams<V>,
    /// Numerical settings.
    pub settings: Settings<V>,
    /// The kernel.
    pub kernel: WendlandC2,
    /// Simulated time \[s\] (negative while settling).
    pub time: Real,
    /// Steps taken.
    pub step_count: u64,
    /// Force evaluations (one per particle per momentum pass) since the start.
    pub force_evaluations: u64,
    /// Cell sorts and neighbour-list builds since this simulation was built (not restored by a
    /// checkpoint: a count for the benchmark).
    pub neighbour_builds: u64,
    /// Last time step \[s\].
    pub dt: Real,
    /// Boundary-line crossings since the start.
    pub crossings: u64,
    /// The largest fluid speed at the start of any step since t = 0 (while settling: since the
    /// settling began; set back to 0 at the release) [m/s]: what a check of rest reads, where the
    /// speed at the output times can miss a peak between them.
    pub peak_speed: Real,
    /// Time-step floor \[s\].
    pub dt_floor: Real,
    /// Rigid bodies; their boundary particles are `boundary[first..last]`, after the walls'.
    pub bodies: Vec<V::Body>,
    /// Reaction of the fluid on each boundary particle of a body (indexed from the first body
    /// particle) [N/m].
    body_loads: Vec<V>,
    /// Wall particles whose wall-line point lies on a body's outline, with that body
    /// ([`Simulation::adopt_wall_particles`]), and the fluid's reaction on them [N/m].
    adopted: Vec<u32>,
    adopted_body: Vec<u32>,
    /// The body particle whose velocity each adopted wall particle takes.
    adopted_source: Vec<u32>,
    adopted_loads: Vec<V>,
    /// A step in which a fluid particle crosses a boundary line ends with [`StepError::Crossed`]
    /// (default false; the case's `run.stop_on_crossing` sets it).
    pub stop_on_crossing: bool,
    /// Wall-clock time per phase of [`Simulation::step`], accumulated when `Some` (off by default).
    pub phase_times: Option<PhaseTimes>,
    pub(crate) grid: CellGrid<V>,
    /// The fluid neighbours of every fluid particle, rebuilt by [`Simulation::sort`].
    neighbours: NeighbourLists,
    consts: Vec<FluidConstants<V>>,
    /// Density of zero absolute pressure of each fluid [kg/m³].
    rho_floor: Vec<Real>,
    /// Sound speed of each particle at the last force evaluation [m/s].
    pub(crate) c: Vec<Real>,
    /// Volume `m/ρ` of each particle at its current density \[m²\] (set by [`Simulation::sort`] and
    /// the equation of state).
    volume: Vec<Real>,
    /// The fluid at the boundary particles' mirror images (see [`physics::mirror_pass`]).
    mirror: MirrorFields<V>,
    /// The fluid positions at the last sort, in the sorted order (the scratch of the sort's
    /// permutation of positions and velocities).
    pub(crate) build_pos: Vec<V>,
    /// The skin of the neighbour lists \[m\] ([`crate::neighbours::SKIN_OVER_H`] times h).
    skin: Real,
    /// The halo copies across periodic boundaries ([`periodic`]).
    pub(crate) halos: periodic::Halos<V>,
    scratch_real: Vec<Real>,
    scratch_u16: Vec<u16>,
    scratch_u32: Vec<u32>,
    /// The gas's shift of the current step ([`physics::shifting_pass`]) \[m\].
    shift: Vec<V>,
}

impl<V: Vector> Simulation<V> {
    /// Builds a simulation and evaluates the initial forces.
    pub fn new(
        fluids: Vec<Fluid>,
        particles: FluidParticles<V>,
        boundary: BoundaryParticles<V>,
        params: PhysicsParams<V>,
        settings: Settings<V>,
    ) -> Result<Self, SetupError> {
        if particles.is_empty() && boundary.owner.iter().all(|&o| o == crate::particles::WALL) {
            return Err(SetupError::NoParticles);
        }
        if !(settings.dx > 0.0 && settings.h_over_dx > 0.0 && settings.cfl > 0.0) {
            return Err(SetupError::Invalid(
                "dx, h_over_dx and cfl must be positive".into(),
            ));
        }
        let kernel = WendlandC2::of::<V>(settings.h_over_dx * settings.dx);
        let list_skin = neighbours::SKIN_OVER_H * kernel.h;
        let reach = kernel.support() + list_skin;
        let (lo, hi) = (settings.domain_min, settings.domain_max);
        let mut halos = periodic::Halos::new(settings.periodic, lo, hi, reach);
        if let Some(i) =
            (0..V::DIM).find(|&i| settings.periodic[i] && hi.axis(i) - lo.axis(i) < reach)
        {
            return Err(SetupError::Invalid(format!(
                "the period along axis {i} is shorter than the kernel's support and the lists' skin, {reach} m"
            )));
        }
        halos.owned = particles.len();
        halos.boundary_owned = boundary.len();
        let mut boundary = boundary;
        if halos.any() {
            // No body yet: the walls' halos (the bodies' are made when they are placed).
            halos.copy_walls(&mut boundary);
        }
        let grid = Self::grid(&settings, &boundary, reach);
        let consts = fluids
            .iter()
            .map(|f| FluidConstants {
                eos: f.eos_constants(),
                p_bg: f.p_bg,
                k_over_beta: f.k_wall / params.beta,
                k_core_over_beta: f.k_core / params.beta,
                diffusion: 2.0 * params.density_diffusion * kernel.h * f.c0(),
                hydrostatic_gradient: params.body_force.gravity * f.rho0 / (f.c0() * f.c0()),
                gas: f.is_gas(),
            })
            .collect();
        let rho_floor = fluids.iter().map(|f| f.density_at_gauge(-f.p_bg)).collect();
        let n = particles.len();
        let mut sim = Self {
            fluids,
            particles,
            boundary,
            params,
            // `0 − t`, not `−t`: no settling starts the clock at +0, not −0 (printed "-0").
            time: 0.0 - settings.settle_time.max(0.0),
            settings,
            kernel,
            step_count: 0,
            force_evaluations: 0,
            neighbour_builds: 0,
            dt: 0.0,
            crossings: 0,
            peak_speed: 0.0,
            dt_floor: 0.0,
            bodies: Vec::new(),
            body_loads: Vec::new(),
            adopted: Vec::new(),
            adopted_body: Vec::new(),
            adopted_source: Vec::new(),
            adopted_loads: Vec::new(),
            stop_on_crossing: false,
            phase_times: None,
            grid,
            neighbours: NeighbourLists::default(),
            consts,
            rho_floor,
            c: vec![0.0; n],
            volume: vec![0.0; n],
            build_pos: Vec::with_capacity(n),
            skin: list_skin,
            halos,
            scratch_real: Vec::with_capacity(n),
            scratch_u16: Vec::with_capacity(n),
            scratch_u32: Vec::with_capacity(n),
            shift: Vec::new(),
            mirror: MirrorFields::default(),
        };
        let (lo, hi) = (sim.settings.domain_min, sim.settings.domain_max);
        let inside = |p: V, m: Real| p.within(lo - V::splat(m), hi + V::splat(m));
        if let Some(i) = sim.particles.pos.iter().position(|&p| !inside(p, 0.0)) {
            return Err(SetupError::Outside(format!(
                "fluid particle {i} at {:?}",
                sim.particles.pos[i]
            )));
        }
        // Boundary particles may sit up to a kernel support (at least the 3 dx of a wall's band)
        // outside the domain: a wall on the domain's edge has its band of particles behind it.
        let margin = sim.kernel.support().max(3.0 * sim.settings.dx);
        // The case's own (their halos lie beyond the periodic faces on purpose).
        let owned = &sim.boundary.pos[..sim.halos.boundary_owned];
        if let Some(k) = owned.iter().position(|&p| !inside(p, margin)) {
            return Err(SetupError::Outside(format!(
                "boundary particle {k} at {:?}",
                sim.boundary.pos[k]
            )));
        }
        sim.start_from_positions()?;
        Ok(sim)
    }

    /// Sorts and lists the particles at their current positions, evaluates the forces there and
    /// sets the time step from them: the start of a run, or of a run with another grid.
    fn start_from_positions(&mut self) -> Result<(), SetupError> {
        self.sort()
            .map_err(|e| SetupError::Outside(format!("{e}")))?;
        self.evaluate_forces(self.time);
        self.dt = self.stable_dt();
        self.dt_floor = self.dt * self.settings.dt_floor_fraction;
        Ok(())
    }

    /// The cell grid for neighbours within `radius` \[m\] (the support and the lists' skin).
    fn grid(settings: &Settings<V>, boundary: &BoundaryParticles<V>, radius: Real) -> CellGrid<V> {
        // A fluid particle may run half a dx past the domain's edge: a wall there has its first row of
        // particles that far behind the line, and a fast jet reaches the line itself.
        // The grid also covers every boundary particle: a wall's band lies up to 2.5 dx behind the
        // line, beyond that margin (a small h/dx made the wall of `dam-break` fall outside the grid).
        // Along a periodic axis the fluid's halos lie up to `radius` beyond the faces, and an owned
        // particle may run past a face until the next sort wraps it.
        let margin = V::from_axes(|i| {
            if settings.periodic[i] && i < V::DIM {
                2.0 * radius
            } else {
                0.5 * settings.dx
            }
        });
        let (domain_min, domain_max) = (settings.domain_min - margin, settings.domain_max + margin);
        let (cover_min, cover_max) = boundary
            .pos
            .iter()
            .filter(|p| p.is_finite())
            .fold((domain_min, domain_max), |(lo, hi), &p| {
                (lo.min(p), hi.max(p))
            });
        CellGrid::covering(domain_min, domain_max, cover_min, cover_max, radius)
    }

    /// The same simulation with neighbour lists of skin `skin_over_h` times h (default
    /// [`neighbours::SKIN_OVER_H`]; 0 sorts and lists every step), sorted and evaluated again (the
    /// particles' order changes, so the sums change by round-off). For measurements and tests.
    pub fn with_neighbour_skin(mut self, skin_over_h: Real) -> Result<Self, SetupError> {
        if !(skin_over_h >= 0.0 && skin_over_h.is_finite()) {
            return Err(SetupError::Invalid(format!(
                "the neighbour skin {skin_over_h} must be a finite number ≥ 0"
            )));
        }
        self.skin = skin_over_h * self.kernel.h;
        if self.halos.any() {
            self.halos.seams.reach = self.kernel.support() + self.skin;
            self.make_boundary_halos();
        }
        self.grid = Self::grid(
            &self.settings,
            &self.boundary,
            self.kernel.support() + self.skin,
        );
        self.build_pos.clear();
        self.start_from_positions()?;
        Ok(self)
    }

    /// Number of fluid particles.
    pub fn len(&self) -> usize {
        self.halos.owned
    }

    /// Number of fluid halo copies across periodic boundaries, stored after the owned particles.
    pub fn halo_len(&self) -> usize {
        self.particles.len() - self.halos.owned
    }

    /// Number of boundary particles of the case (their halo copies, stored after them, left out).
    pub fn boundary_len(&self) -> usize {
        self.halos.boundary_owned
    }

    /// True without fluid particles (never, for a built simulation).
    pub fn is_empty(&self) -> bool {
        self.particles.is_empty()
    }

    /// Sound speed of each particle at the last force evaluation [m/s].
    pub fn sound_speeds(&self) -> &[Real] {
        &self.c[..self.len()]
    }

    /// The particle indices in the order of their ids.
    pub fn id_order(&self) -> Vec<u32> {
        let mut order = vec![0u32; self.len()];
        for (i, &id) in self.particles.id[..self.len()].iter().enumerate() {
            order[id as usize] = i as u32;
        }
        order
    }

    /// True while the settling phase runs.
    pub fn settling(&self) -> bool {
        self.time < 0.0
    }

    /// The fluid's stable step, also limited by the bodies' speeds and accelerations; with nothing
    /// moving and no force, `cfl · h / (1 m/s)`.
    fn stable_dt(&self) -> Real {
        self.stable_dt_and_speed().0
    }

    /// [`Self::stable_dt`] and the largest fluid speed [m/s], from one pass over the particles.
    fn stable_dt_and_speed(&self) -> (Real, Real) {
        let (h, n) = (self.kernel.h, self.len());
        let (mut dt, speed) = integrator::stable_dt_and_speed(
            h,
            self.settings.cfl,
            &self.c[..n],
            &self.particles.vel[..n],
            &self.particles.acc[..n],
        );
        for b in &self.bodies {
            let speed = b.velocity().length();
            if speed > 0.0 {
                dt = dt.min(self.settings.cfl * h / speed);
            }
            let a = b.acceleration().length();
            if a > 0.0 {
                dt = dt.min(0.25 * (h / a).sqrt());
            }
        }
        if dt.is_finite() {
            (dt, speed)
        } else {
            (self.settings.cfl * h, speed)
        }
    }

    /// What the passes read, at the current state (for benchmarks and tools that call a pass alone).
    pub fn input(&self) -> PassInput<'_, V> {
        PassInput {
            kernel: self.kernel,
            params: &self.params,
            fluids: &self.consts,
            grid: &self.grid,
            particles: &self.particles,
            volume: &self.volume,
            neighbours: &self.neighbours,
            boundary: &self.boundary,
            mirror: &self.mirror,
        }
    }

    /// Interpolates the fluid at the boundary particles' mirror images ([`physics::mirror_pass`]).
    fn update_mirror(&mut self) {
        let mut mirror = std::mem::take(&mut self.mirror);
        physics::mirror_pass(&self.input(), &mut mirror);
        self.mirror = mirror;
        if self.halos.any() {
            self.sync_mirror_halos();
        }
    }

    /// Pressure, sound speed, volume and acceleration at the current state; the loads on the bodies
    /// and their accelerations at time `t`.
    fn evaluate_forces(&mut self, t: Real) {
        physics::equation_of_state(
            &self.consts,
            &mut self.particles,
            &mut self.c,
            &mut self.volume,
        );
        if self.halos.any() {
            self.sync_fluid_halos();
        }
        self.forces(t);
    }

    /// [`Simulation::evaluate_forces`] once the pressures, sound speeds and volumes are those of
    /// the current densities.
    fn forces(&mut self, t: Real) {
        self.update_mirror();
        let mut acc = std::mem::take(&mut self.particles.acc);
        physics::momentum_pass(&self.input(), &self.c, &mut acc[..self.halos.owned]);
        self.particles.acc = acc;
        self.force_evaluations += self.len() as u64;
        if let (Some(first), Some(last)) = (self.bodies.first(), self.bodies.last()) {
            let (first, last) = (first.particles().start, last.particles().end);
            let mut loads = std::mem::take(&mut self.body_loads);
            loads.resize(last - first, V::ZERO);
            physics::body_reaction_pass(
                &self.input(),
                &self.c,
                physics::Reacting::Range(first),
                &mut loads,
            );
            self.adopt_wall_particles();
            let mut adopted_loads = std::mem::take(&mut self.adopted_loads);
            adopted_loads.resize(self.adopted.len(), V::ZERO);
            physics::body_reaction_pass(
                &self.input(),
                &self.c,
                physics::Reacting::List(&self.adopted),
                &mut adopted_loads,
            );
            let gravity = self.params.body_force.gravity;
            let held = t < 0.0;
            for (i, body) in self.bodies.iter_mut().enumerate() {
                body.sum_loads(&self.boundary.pos, &loads, first);
                for (j, &k) in self.adopted.iter().enumerate() {
                    if self.adopted_body[j] == i as u32 {
                        body.add_load(self.boundary.pos[k as usize], adopted_loads[j]);
                    }
                }
                body.update_acceleration(gravity, t, held);
            }
            self.body_loads = loads;
            self.adopted_loads = adopted_loads;
        }
    }
    /// Advances by one time step.
    pub fn step(&mut self) -> Result<(), StepError> {
        let mut lap = Lap::new(self.phase_times.is_some());
        let (mut dt, speed) = self.stable_dt_and_speed();
        self.peak_speed = self.peak_speed.max(speed);
        if self.time < 0.0 {
            dt = dt.min(-self.time);
        }
        // NaN, or a zero step with a zero floor, would never advance the clock.
        if dt.is_nan() || dt <= 0.0 || dt < self.dt_floor {
            return Err(StepError::TimeStepTooSmall {
                time: self.time,
                step: self.step_count,
                dt,
                floor: self.dt_floor,
                why: self.describe_fastest(),
            });
        }
        self.dt = dt;
        let moving = self.time >= 0.0;
        let shifting = self.params.shifting != 0.0;
        if shifting {
            let mut shift = std::mem::take(&mut self.shift);
            shift.resize(self.halos.owned, V::ZERO);
            physics::shifting_pass(&self.input(), dt, self.settings.dx, &mut shift);
            self.shift = shift;
        }
        let fp = &mut self.particles;
        if !integrator::kick_drift(&mut fp.pos, &mut fp.vel, &fp.acc, 0.5 * dt, dt) {
            return Err(self.non_finite("a velocity became non-finite in the first half kick"));
        }
        if shifting {
            fp.pos
                .iter_mut()
                .zip(&self.shift)
                .for_each(|(x, d)| *x += *d);
        }
        if moving {
            for i in 0..self.bodies.len() {
                let body = &mut self.bodies[i];
                body.kick(0.5 * dt);
                let (v, w) = body.drift(self.time, dt);
                self.place_body(i, v, w);
            }
            self.place_body_halos();
        }
        let t_integration = lap.lap();
        // Bins the boundary again when any boundary particle (a body's, just placed) changed cell.
        self.sort()?;
        if moving && !self.bodies.is_empty() {
            self.check_bodies()?;
        }
        let t_neighbours = lap.lap();
        self.update_mirror();
        let mut drho = std::mem::take(&mut self.particles.drho);
        let crossed = physics::continuity_pass(
            &self.input(),
            &mut drho[..self.halos.owned],
            dt,
            self.boundary_spacing(),
        );
        self.crossings += crossed;
        self.particles.drho = drho;
        // Found now, at the positions of the drift; reported once the step is complete.
        let crossing = (crossed > 0 && self.stop_on_crossing)
            .then(|| physics::first_crossing(&self.input(), dt, self.boundary_spacing()));
        let t_continuity = lap.lap();
        if !physics::advance_density_and_state(
            &self.consts,
            &mut self.particles,
            &mut self.c,
            &mut self.volume,
            &self.rho_floor,
            dt,
        ) {
            return Err(self.non_finite("a density became non-finite or non-positive"));
        }
        if self.halos.any() {
            self.sync_fluid_halos();
        }
        let t_new = self.time + dt;
        let mut t_integration = t_integration + lap.lap();
        self.forces(t_new);
        let mut t_momentum = lap.lap();
        let fp = &mut self.particles;
        if !integrator::kick(&mut fp.vel, &fp.acc, 0.5 * dt) {
            return Err(self.non_finite("a velocity became non-finite in the second half kick"));
        }
        if moving {
            for body in &mut self.bodies {
                body.kick(0.5 * dt);
                body.prescribe_velocity(t_new);
            }
        }
        let was_settling = self.time < 0.0;
        self.time = t_new;
        self.step_count += 1;
        if was_settling {
            let damp = (-self.settings.settle_damping * dt).exp();
            self.particles.vel.iter_mut().for_each(|v| *v *= damp);
            // Within round-off of t = 0 the settling is over (a step of 1e-14 s would trip the floor).
            if self.time >= -1e-6 * dt {
                self.time = 0.0;
                self.particles.vel.iter_mut().for_each(|v| *v = V::ZERO);
                self.peak_speed = 0.0;
                for i in 0..self.bodies.len() {
                    self.bodies[i].start();
                    let b = &self.bodies[i];
                    let (v, w) = (b.velocity(), b.angular_velocity());
                    // The same pose, so the same cells: the boundary binning stays valid.
                    self.place_body(i, v, w);
                }
                self.place_body_halos();
                t_integration += lap.lap();
                self.evaluate_forces(0.0);
                t_momentum += lap.lap();
            }
        }
        t_integration += lap.lap();
        if let Some(t) = &mut self.phase_times {
            t.integration += t_integration;
            t.neighbours += t_neighbours;
            t.continuity += t_continuity;
            t.momentum += t_momentum;
        }
        if let Some(found) = crossing {
            return Err(self.crossed(found, crossed));
        }
        Ok(())
    }
    /// Spacing of the boundary particles along a line \[m\]: `dx` in the wall band of the wall
    /// pressure model, `dx/β` for a row of boundary force particles.
    pub fn boundary_spacing(&self) -> Real {
        if self.params.wall_pressure {
            self.settings.dx
        } else {
            self.settings.dx / self.params.beta
        }
    }
}
