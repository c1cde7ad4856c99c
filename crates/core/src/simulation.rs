//! The simulation: fluids, particles, boundary particles, the grid and the clock; [`Simulation::step`]
//! advances it by one time step of the scheme in [`crate::integrator`].
//!
//! **Quiet start** (ours): a case may ask for a settling phase. The clock then starts at
//! `−settle_time`; while it is negative every velocity is damped by `exp(−γ dt)` each step, the last
//! settling step lands on `t = 0` exactly, and there all velocities are set to zero. Outputs start at
//! `t = 0`.

use crate::bodies::Body;
use crate::fluid::Fluid;
use crate::integrator;
use crate::kernel::WendlandC2;
use crate::math::{Real, Vector, cross};
use crate::neighbours::{self, CellGrid, NeighbourLists, permute};
use crate::particles::{BoundaryParticles, FluidParticles};
use crate::physics::{self, FluidConstants, MirrorFields, PassInput, PhysicsParams};
use crate::timing::{Lap, PhaseTimes};
use rayon::prelude::*;

/// Numerical settings of a simulation.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Settings {
    /// Fluid lattice spacing [m].
    pub dx: Real,
    /// Smoothing length over spacing.
    pub h_over_dx: Real,
    /// Courant number.
    pub cfl: Real,
    /// Lower corner of the domain [m].
    pub domain_min: Vector,
    /// Upper corner of the domain [m].
    pub domain_max: Vector,
    /// Duration of the damped settling phase before t = 0 [s].
    pub settle_time: Real,
    /// Damping rate γ during settling [1/s].
    pub settle_damping: Real,
    /// A time step below this fraction of the first one stops the run.
    pub dt_floor_fraction: Real,
}

/// Why a step failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StepError {
    /// A particle left the domain.
    #[error("at t = {time:.6} s (step {step}) {what} left the domain at ({x:.4}, {y:.4}) m")]
    LeftDomain {
        /// Time [s].
        time: Real,
        /// Step.
        step: u64,
        /// Which particle ("fluid particle 12 (water)").
        what: String,
        /// Where [m].
        x: Real,
        /// Where [m].
        y: Real,
    },
    /// A velocity or density became NaN, infinite or non-positive.
    #[error("at t = {time:.6} s (step {step}) {what}")]
    NonFinite {
        /// Time [s].
        time: Real,
        /// Step.
        step: u64,
        /// What and where.
        what: String,
    },
    /// The time step fell below its floor.
    #[error(
        "at t = {time:.6} s (step {step}) the time step {dt:.3e} s fell below the floor {floor:.3e} s ({why})"
    )]
    TimeStepTooSmall {
        /// Time [s].
        time: Real,
        /// Step.
        step: u64,
        /// The step [s].
        dt: Real,
        /// The floor [s].
        floor: Real,
        /// The particle that limits it.
        why: String,
    },
    /// A fluid particle crossed a boundary line while [`Simulation::stop_on_crossing`] is set (the
    /// step is complete: the state is consistent).
    #[error(
        "at t = {time:.6} s (step {step}) {what} crossed a boundary line at ({x:.4}, {y:.4}) m (the line through {boundary}; {crossings} crossing(s) in this step; set run.stop_on_crossing = false to count them only)"
    )]
    Crossed {
        /// Time [s] (after the step).
        time: Real,
        /// Step (after the step).
        step: u64,
        /// Which particle ("fluid particle 12 (water)").
        what: String,
        /// Which boundary particle's line ("boundary particle 345 at (1.2000, 0.5000) m").
        boundary: String,
        /// Where the fluid particle is [m].
        x: Real,
        /// Where [m].
        y: Real,
        /// Crossings counted in the step.
        crossings: u64,
    },
    /// A body overlaps a wall or another body.
    #[error("at t = {time:.6} s (step {step}) {what} at ({x:.4}, {y:.4}) m")]
    BodyOverlap {
        /// Time [s].
        time: Real,
        /// Step.
        step: u64,
        /// Which body and what it hit.
        what: String,
        /// Where [m].
        x: Real,
        /// Where [m].
        y: Real,
    },
}

impl StepError {
    /// A body came too close to a wall or another body.
    fn overlap(time: Real, step: u64, what: String, at: Vector) -> Self {
        Self::BodyOverlap {
            time,
            step,
            what,
            x: at.x,
            y: at.y,
        }
    }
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

/// A two-phase SPH simulation.
#[derive(Clone, Debug)]
pub struct Simulation {
    /// The fluids, indexed by `particles.fluid`.
    pub fluids: Vec<Fluid>,
    /// Fluid particles (sorted by cell).
    pub particles: FluidParticles,
    /// Wall and body particles.
    pub boundary: BoundaryParticles,
    /// Force parameters.
    pub params: PhysicsParams,
    /// Numerical settings.
    pub settings: Settings,
    /// The kernel.
    pub kernel: WendlandC2,
    /// Simulated time [s] (negative while settling).
    pub time: Real,
    /// Steps taken.
    pub step_count: u64,
    /// Force evaluations (one per particle per momentum pass) since the start.
    pub force_evaluations: u64,
    /// Cell sorts and neighbour-list builds since this simulation was built (not restored by a
    /// checkpoint: a count for the benchmark).
    pub neighbour_builds: u64,
    /// Last time step [s].
    pub dt: Real,
    /// Boundary-line crossings since the start.
    pub crossings: u64,
    /// Time-step floor [s].
    pub dt_floor: Real,
    /// Rigid bodies; their boundary particles are `boundary[first..last]`, after the walls'.
    pub bodies: Vec<Body>,
    /// Reaction of the fluid on each boundary particle of a body (indexed from the first body
    /// particle) [N/m].
    body_loads: Vec<Vector>,
    /// Wall particles whose wall-line point lies on a body's outline, with that body
    /// ([`Simulation::adopt_wall_particles`]), and the fluid's reaction on them [N/m].
    adopted: Vec<u32>,
    adopted_body: Vec<u32>,
    adopted_loads: Vec<Vector>,
    /// A step in which a fluid particle crosses a boundary line ends with [`StepError::Crossed`]
    /// (default false; the case's `run.stop_on_crossing` sets it).
    pub stop_on_crossing: bool,
    /// Wall-clock time per phase of [`Simulation::step`], accumulated when `Some` (off by default).
    pub phase_times: Option<PhaseTimes>,
    pub(crate) grid: CellGrid,
    /// The fluid neighbours of every fluid particle, rebuilt by [`Simulation::sort`].
    neighbours: NeighbourLists,
    consts: Vec<FluidConstants>,
    /// Density of zero absolute pressure of each fluid [kg/m³].
    rho_floor: Vec<Real>,
    /// Sound speed of each particle at the last force evaluation [m/s].
    pub(crate) c: Vec<Real>,
    /// Volume `m/ρ` of each particle at its current density [m²] (set by [`Simulation::sort`] and
    /// the equation of state).
    volume: Vec<Real>,
    /// The fluid at the boundary particles' mirror images (see [`physics::mirror_pass`]).
    mirror: MirrorFields,
    /// The fluid positions at the last sort, in the sorted order (the scratch of the sort's
    /// permutation of positions and velocities).
    pub(crate) build_pos: Vec<Vector>,
    /// The skin of the neighbour lists [m] ([`crate::neighbours::SKIN_OVER_H`] times h).
    skin: Real,
    scratch_real: Vec<Real>,
    scratch_u16: Vec<u16>,
    scratch_u32: Vec<u32>,
}

impl Simulation {
    /// Builds a simulation and evaluates the initial forces.
    pub fn new(
        fluids: Vec<Fluid>,
        particles: FluidParticles,
        boundary: BoundaryParticles,
        params: PhysicsParams,
        settings: Settings,
    ) -> Result<Self, SetupError> {
        if particles.is_empty() && boundary.owner.iter().all(|&o| o == crate::particles::WALL) {
            return Err(SetupError::NoParticles);
        }
        if !(settings.dx > 0.0 && settings.h_over_dx > 0.0 && settings.cfl > 0.0) {
            return Err(SetupError::Invalid(
                "dx, h_over_dx and cfl must be positive".into(),
            ));
        }
        let kernel = WendlandC2::new(settings.h_over_dx * settings.dx);
        let list_skin = neighbours::SKIN_OVER_H * kernel.h;
        let grid = Self::grid(&settings, &boundary, kernel.support() + list_skin);
        let consts = fluids
            .iter()
            .map(|f| FluidConstants {
                eos: f.eos_constants(),
                p_bg: f.p_bg,
                k_over_beta: f.k_wall / params.beta,
                k_core_over_beta: f.k_core / params.beta,
                diffusion: 2.0 * params.density_diffusion * kernel.h * f.c0(),
                hydrostatic_gradient: f.rho0 * params.body_force.gravity / (f.c0() * f.c0()),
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
            dt_floor: 0.0,
            bodies: Vec::new(),
            body_loads: Vec::new(),
            adopted: Vec::new(),
            adopted_body: Vec::new(),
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
            scratch_real: Vec::with_capacity(n),
            scratch_u16: Vec::with_capacity(n),
            scratch_u32: Vec::with_capacity(n),
            mirror: MirrorFields::default(),
        };
        let (lo, hi) = (sim.settings.domain_min, sim.settings.domain_max);
        let inside = |p: Vector, m: Real| {
            p.x >= lo.x - m && p.y >= lo.y - m && p.x <= hi.x + m && p.y <= hi.y + m
        };
        if let Some(i) = sim.particles.pos.iter().position(|&p| !inside(p, 0.0)) {
            return Err(SetupError::Outside(format!(
                "fluid particle {i} at {:?}",
                sim.particles.pos[i]
            )));
        }
        // Boundary particles may sit up to a kernel support (at least the 3 dx of a wall's band)
        // outside the domain: a wall on the domain's edge has its band of particles behind it.
        let margin = sim.kernel.support().max(3.0 * sim.settings.dx);
        if let Some(k) = sim.boundary.pos.iter().position(|&p| !inside(p, margin)) {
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

    /// The cell grid for neighbours within `radius` [m] (the support and the lists' skin).
    fn grid(settings: &Settings, boundary: &BoundaryParticles, radius: Real) -> CellGrid {
        // A fluid particle may run half a dx past the domain's edge: a wall there has its first row of
        // particles that far behind the line, and a fast jet reaches the line itself.
        // The grid also covers every boundary particle: a wall's band lies up to 2.5 dx behind the
        // line, beyond that margin (a small h/dx made the wall of `dam-break` fall outside the grid).
        let margin = Vector::splat(0.5 * settings.dx);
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
        self.particles.len()
    }

    /// True without fluid particles (never, for a built simulation).
    pub fn is_empty(&self) -> bool {
        self.particles.is_empty()
    }

    /// Sound speed of each particle at the last force evaluation [m/s].
    pub fn sound_speeds(&self) -> &[Real] {
        &self.c
    }

    /// The particle indices in the order of their ids.
    pub fn id_order(&self) -> Vec<u32> {
        let mut order = vec![0u32; self.len()];
        for (i, &id) in self.particles.id.iter().enumerate() {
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
        let h = self.kernel.h;
        let mut dt = integrator::stable_dt(
            h,
            self.settings.cfl,
            &self.c,
            &self.particles.vel,
            &self.particles.acc,
        );
        for b in &self.bodies {
            let speed = b.vel.length();
            if speed > 0.0 {
                dt = dt.min(self.settings.cfl * h / speed);
            }
            let a = b.acc.length();
            if a > 0.0 {
                dt = dt.min(0.25 * (h / a).sqrt());
            }
        }
        if dt.is_finite() {
            dt
        } else {
            self.settings.cfl * h
        }
    }

    /// What the passes read, at the current state (for benchmarks and tools that call a pass alone).
    pub fn input(&self) -> PassInput<'_> {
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
    }

    /// Keeps the cell sort and the neighbour lists valid for the current positions (see
    /// [`crate::neighbours`], "Verlet lists"): checks that every fluid particle is inside the domain,
    /// sorts the fluid by cell again (reordering every field) and lists the neighbours within the
    /// support plus the skin when a particle has moved more than half the skin since the last sort,
    /// updates the volumes and bins the boundary particles at their current positions.
    pub(crate) fn sort(&mut self) -> Result<(), StepError> {
        self.update_neighbours(false)
    }

    /// As [`Simulation::sort`], but always sorts, by the positions of the last sort
    /// (`build_pos`, which a restored state brings): the grid and the lists are then those the
    /// saved run had.
    pub(crate) fn sort_at_build(&mut self) -> Result<(), StepError> {
        self.update_neighbours(true)
    }

    fn update_neighbours(&mut self, at_build: bool) -> Result<(), StepError> {
        let moved2 = match self.grid.check_fluid(&self.particles.pos, &self.build_pos) {
            Ok(d2) => d2,
            Err(e) => {
                let fp = &self.particles;
                let fluid = &self.fluids[fp.fluid[e.index] as usize].name;
                return Err(StepError::LeftDomain {
                    time: self.time,
                    step: self.step_count,
                    what: format!("fluid particle {} ({fluid})", fp.id[e.index]),
                    x: e.pos.x,
                    y: e.pos.y,
                });
            }
        };
        // Half the skin, a millionth less for the round-off of the distances.
        let half_skin = 0.5 * self.skin * (1.0 - 1e-6);
        // Build positions that do not cover the current ones (none, or a state not saved by a run)
        // are not sorted by: the sort starts afresh.
        let at_build = at_build && moved2 <= half_skin * half_skin;
        if at_build || moved2 > half_skin * half_skin {
            let key = if at_build {
                &self.build_pos
            } else {
                &self.particles.pos
            };
            // Inside the domain, checked above: the sort cannot fail.
            let sorted = self.grid.sort_fluid(key);
            debug_assert!(sorted.is_ok());
            let perm = &self.grid.perm;
            let fp = &mut self.particles;
            if at_build {
                // The only sort outside a step (a restore): it may allocate.
                let mut scratch = Vec::new();
                permute(&mut self.build_pos, perm, &mut scratch);
                permute(&mut fp.pos, perm, &mut scratch);
                permute(&mut fp.vel, perm, &mut scratch);
            } else {
                // The last build's positions are spent: their buffer is the scratch.
                permute(&mut fp.pos, perm, &mut self.build_pos);
                permute(&mut fp.vel, perm, &mut self.build_pos);
                self.build_pos.clear();
                self.build_pos.extend_from_slice(&fp.pos);
            }
            permute(&mut fp.rho, perm, &mut self.scratch_real);
            permute(&mut fp.mass, perm, &mut self.scratch_real);
            permute(&mut fp.fluid, perm, &mut self.scratch_u16);
            permute(&mut fp.id, perm, &mut self.scratch_u32);
            self.neighbours.build(
                &self.grid,
                &self.build_pos,
                self.kernel.support() + self.skin,
            );
            self.neighbour_builds += 1;
        }
        // What the sort set before the lists were kept: the equation of state keeps the volumes too,
        // but a restored state or a quiet start's end must not depend on that.
        let (mass, rho) = (&self.particles.mass, &self.particles.rho);
        self.volume
            .par_iter_mut()
            .enumerate()
            .for_each(|(i, v)| *v = mass[i] / rho[i]);
        if let Err(e) = self.grid.bin_boundary(&self.boundary.pos) {
            return Err(StepError::LeftDomain {
                time: self.time,
                step: self.step_count,
                what: match self.bodies.get(self.boundary.owner[e.index] as usize) {
                    Some(b) => format!("body \"{}\" (its boundary particle {})", b.name, e.index),
                    None => format!("boundary particle {}", e.index),
                },
                x: e.pos.x,
                y: e.pos.y,
            });
        }
        Ok(())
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
        self.forces(t);
    }

    /// [`Simulation::evaluate_forces`] once the pressures, sound speeds and volumes are those of
    /// the current densities.
    fn forces(&mut self, t: Real) {
        self.update_mirror();
        let mut acc = std::mem::take(&mut self.particles.acc);
        physics::momentum_pass(&self.input(), &self.c, &mut acc);
        self.particles.acc = acc;
        self.force_evaluations += self.len() as u64;
        if let (Some(first), Some(last)) = (self.bodies.first(), self.bodies.last()) {
            let (first, last) = (first.first, last.last);
            let mut loads = std::mem::take(&mut self.body_loads);
            loads.resize(last - first, Vector::ZERO);
            physics::body_reaction_pass(&self.input(), physics::Reacting::Range(first), &mut loads);
            self.adopt_wall_particles();
            let mut adopted_loads = std::mem::take(&mut self.adopted_loads);
            adopted_loads.resize(self.adopted.len(), Vector::ZERO);
            physics::body_reaction_pass(
                &self.input(),
                physics::Reacting::List(&self.adopted),
                &mut adopted_loads,
            );
            let gravity = self.params.body_force.gravity;
            let held = t < 0.0;
            for (i, body) in self.bodies.iter_mut().enumerate() {
                body.sum_loads(&self.boundary.pos, &loads, first);
                for (j, &k) in self.adopted.iter().enumerate() {
                    if self.adopted_body[j] == i as u32 {
                        let f = adopted_loads[j];
                        body.force += f;
                        body.torque += cross(self.boundary.pos[k as usize] - body.pos, f);
                    }
                }
                body.update_acceleration(gravity, t, held);
            }
            self.body_loads = loads;
            self.adopted_loads = adopted_loads;
        }
    }

    /// Finds the wall particles whose wall-line point (half way to their mirror image) lies on a
    /// body's outline: within 0.75 dx of one of the body's first-layer particles (which lie 0.5 dx
    /// inside the outline, at most dx apart, so a point of the outline is within 0.71 dx of one and
    /// a point a lattice row off it 1.1 dx or more away). Where a body meets a wall — a piston
    /// flush in its tube — the wall's band continues beyond the contact, and a fluid particle in
    /// the corner is pushed by the wall's particles there across the body's face, not the wall's:
    /// their reaction is the body's. Without this the piston held over air at +10 kPa felt 93.9 %
    /// of its gauge load at dx = 0.01 (96.5 % at 0.005: about 0.3 dx of width lost per corner).
    fn adopt_wall_particles(&mut self) {
        self.adopted.clear();
        self.adopted_body.clear();
        let dx = self.settings.dx;
        let reach2 = (0.75 * dx) * (0.75 * dx);
        let bp = &self.boundary;
        for (b, body) in self.bodies.iter().enumerate() {
            let first_layer = || (body.first..body.last).filter(|&k| bp.watch[k]);
            let (lo, hi) = first_layer().fold(
                (
                    Vector::splat(Real::INFINITY),
                    Vector::splat(Real::NEG_INFINITY),
                ),
                |(lo, hi), k| (lo.min(bp.pos[k]), hi.max(bp.pos[k])),
            );
            let (lo, hi) = (lo - Vector::splat(dx), hi + Vector::splat(dx));
            for k in 0..bp.len() {
                if bp.owner[k] != crate::particles::WALL {
                    continue;
                }
                let s = bp.pos[k] + 0.5 * bp.mirror(k);
                if s.x < lo.x || s.y < lo.y || s.x > hi.x || s.y > hi.y {
                    continue;
                }
                if first_layer().any(|j| (bp.pos[j] - s).length_squared() <= reach2) {
                    self.adopted.push(k as u32);
                    self.adopted_body.push(b as u32);
                }
            }
        }
    }

    /// Adds rigid bodies whose boundary particles are already in `boundary` (their `first..last`),
    /// places them at their initial pose and evaluates the initial forces again.
    pub fn with_bodies(mut self, bodies: Vec<Body>) -> Result<Self, SetupError> {
        let mut next = bodies.first().map_or(0, |b| b.first);
        for (i, b) in bodies.iter().enumerate() {
            let owned = (b.first..b.last).all(|k| self.boundary.owner[k] == i as u32);
            if b.first != next || b.last > self.boundary.len() || !owned {
                return Err(SetupError::Invalid(format!(
                    "body {} ({}): its boundary particles must follow the previous body's",
                    i, b.name
                )));
            }
            if !(b.mass > 0.0 && b.mass.is_finite() && b.inertia >= 0.0) {
                return Err(SetupError::Invalid(format!(
                    "body {} ({}): mass {} and inertia {} must be positive",
                    i, b.name, b.mass, b.inertia
                )));
            }
            next = b.last;
        }
        if !bodies.is_empty() && next != self.boundary.len() {
            return Err(SetupError::Invalid(
                "the bodies' boundary particles must come last".into(),
            ));
        }
        self.bodies = bodies;
        if self.time >= 0.0 {
            self.bodies.iter_mut().for_each(Body::start);
        }
        for i in 0..self.bodies.len() {
            let (v, w) = (self.bodies[i].vel, self.bodies[i].omega);
            self.place_body(i, v, w);
        }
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
    fn place_body(&mut self, i: usize, vel: Vector, omega: Real) {
        let body = &self.bodies[i];
        let bp = &mut self.boundary;
        let rot = Vector::from_angle(body.theta);
        for k in body.first..body.last {
            let r = body.place(bp.offset[k]);
            bp.pos[k] = r;
            bp.vel[k] = body.point_velocity(r, vel, omega);
            bp.normal[k] = rot.rotate(bp.local_normal[k]);
        }
    }

    /// A body closer than 0.75 dx to a wall or another body: its band has entered theirs (a body
    /// touching a wall line has its first row 1.0 dx from the wall's).
    fn check_bodies(&self) -> Result<(), StepError> {
        let limit2 = (0.75 * self.settings.dx).powi(2);
        let bp = &self.boundary;
        for (i, body) in self.bodies.iter().enumerate() {
            for k in (body.first..body.last).filter(|&k| bp.watch[k]) {
                let x = bp.pos[k];
                for range in self.grid.boundary_ranges(x) {
                    for &j in &self.grid.boundary_order[range] {
                        let j = j as usize;
                        let owner = bp.owner[j];
                        if owner != i as u32 && (bp.pos[j] - x).length_squared() < limit2 {
                            let other = match self.bodies.get(owner as usize) {
                                Some(b) => format!("body \"{}\"", b.name),
                                None => "a wall".to_string(),
                            };
                            return Err(StepError::overlap(
                                self.time,
                                self.step_count,
                                format!("body \"{}\" overlaps {other}", body.name),
                                x,
                            ));
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// Advances by one time step.
    pub fn step(&mut self) -> Result<(), StepError> {
        let mut lap = Lap::new(self.phase_times.is_some());
        let mut dt = self.stable_dt();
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
        let fp = &mut self.particles;
        if !integrator::kick_drift(&mut fp.pos, &mut fp.vel, &fp.acc, 0.5 * dt, dt) {
            return Err(self.non_finite("a velocity became non-finite in the first half kick"));
        }
        if moving {
            for i in 0..self.bodies.len() {
                let body = &mut self.bodies[i];
                body.kick(0.5 * dt);
                let (v, w) = body.drift(self.time, dt);
                self.place_body(i, v, w);
            }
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
        let crossed =
            physics::continuity_pass(&self.input(), &mut drho, dt, self.boundary_spacing());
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
                self.particles
                    .vel
                    .iter_mut()
                    .for_each(|v| *v = Vector::ZERO);
                for i in 0..self.bodies.len() {
                    self.bodies[i].start();
                    let (v, w) = (self.bodies[i].vel, self.bodies[i].omega);
                    // The same pose, so the same cells: the boundary binning stays valid.
                    self.place_body(i, v, w);
                }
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

    fn crossed(&self, found: Option<(usize, usize)>, crossings: u64) -> StepError {
        let fp = &self.particles;
        let (what, boundary, x) = match found {
            Some((a, k)) => (
                format!(
                    "fluid particle {} ({})",
                    fp.id[a], self.fluids[fp.fluid[a] as usize].name
                ),
                format!(
                    "boundary particle {k} at ({:.4}, {:.4}) m",
                    self.boundary.pos[k].x, self.boundary.pos[k].y
                ),
                fp.pos[a],
            ),
            None => (
                "a fluid particle".to_owned(),
                "a boundary particle".to_owned(),
                Vector::NAN,
            ),
        };
        StepError::Crossed {
            time: self.time,
            step: self.step_count,
            what,
            boundary,
            x: x.x,
            y: x.y,
            crossings,
        }
    }

    /// Spacing of the boundary particles along a line [m]: `dx` in the wall band of the wall
    /// pressure model, `dx/β` for a row of boundary force particles.
    pub fn boundary_spacing(&self) -> Real {
        if self.params.wall_pressure {
            self.settings.dx
        } else {
            self.settings.dx / self.params.beta
        }
    }

    fn non_finite(&self, what: &str) -> StepError {
        let fp = &self.particles;
        let bad = (0..fp.len())
            .find(|&i| !(fp.vel[i].is_finite() && fp.rho[i].is_finite() && fp.rho[i] > 0.0));
        let whereabouts = match bad {
            Some(i) => format!(
                ": fluid particle {} ({}) at ({:.4}, {:.4}) m, ρ = {:.4e}, v = ({:.3e}, {:.3e})",
                fp.id[i],
                self.fluids[fp.fluid[i] as usize].name,
                fp.pos[i].x,
                fp.pos[i].y,
                fp.rho[i],
                fp.vel[i].x,
                fp.vel[i].y
            ),
            None => String::new(),
        };
        StepError::NonFinite {
            time: self.time,
            step: self.step_count,
            what: format!("{what}{whereabouts}"),
        }
    }

    fn describe_fastest(&self) -> String {
        let fp = &self.particles;
        if fp.is_empty() {
            return "no fluid particles".into();
        }
        let i = (0..fp.len())
            .max_by(|&a, &b| {
                fp.acc[a]
                    .length_squared()
                    .total_cmp(&fp.acc[b].length_squared())
            })
            .unwrap_or(0);
        format!(
            "largest acceleration {:.3e} m/s² on fluid particle {} ({}) at ({:.4}, {:.4}) m",
            fp.acc[i].length(),
            fp.id[i],
            self.fluids[fp.fluid[i] as usize].name,
            fp.pos[i].x,
            fp.pos[i].y
        )
    }

    /// Gauge pressure `P − P_bg` at a point by Shepard-normalised SPH interpolation [Pa], or `None`
    /// when no fluid particle is within the kernel support or the point is outside the domain.
    pub fn probe_gauge_pressure(&self, x: Vector) -> Option<Real> {
        self.grid.coords(x)?;
        let fp = &self.particles;
        let (mut num, mut den) = (0.0, 0.0);
        for range in self.grid.fluid_ranges(x) {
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
        for (a, &x_a) in fp.pos.iter().enumerate() {
            for range in self.grid.fluid_ranges(x_a) {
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
        let n = fp.len().max(1) as Real;
        (fluid as Real / n, boundary as Real / n)
    }

    /// Gauge pressure of particle `i` [Pa].
    pub fn gauge_pressure(&self, i: usize) -> Real {
        self.particles.p[i] - self.fluids[self.particles.fluid[i] as usize].p_bg
    }
}

#[cfg(test)]
mod tests {
    use crate::checkpoint::tests::sim;

    /// Lists kept over several steps with a skin give the run of lists built every step, within
    /// round-off (the pairs come in another order; those beyond the support add exactly zero). The
    /// swirl moves about 0.1 h per step: a skin of h keeps the lists for a few steps.
    #[test]
    fn kept_neighbour_lists_agree_with_lists_built_every_step() {
        let mut kept = sim().with_neighbour_skin(1.0).unwrap();
        let mut every = sim().with_neighbour_skin(0.0).unwrap();
        let (kept0, every0) = (kept.neighbour_builds, every.neighbour_builds);
        for _ in 0..60 {
            kept.step().unwrap();
            every.step().unwrap();
        }
        assert_eq!(every.neighbour_builds - every0, 60);
        let builds = kept.neighbour_builds - kept0;
        assert!(builds > 1 && builds < 30, "{builds} builds");
        assert_eq!(kept.time.to_bits(), every.time.to_bits());
        let (ka, ea) = (kept.id_order(), every.id_order());
        for (&i, &j) in ka.iter().zip(&ea) {
            let (i, j) = (i as usize, j as usize);
            let (pk, pe) = (&kept.particles, &every.particles);
            assert!((pk.pos[i] - pe.pos[j]).length() < 1e-12, "{i}");
            assert!((pk.rho[i] - pe.rho[j]).abs() < 1e-9 * pe.rho[j], "{i}");
            assert!((pk.acc[i] - pe.acc[j]).length() < 1e-9 * (1.0 + pe.acc[j].length()));
        }
    }
}
