//! The simulation: fluids, particles, boundary particles, the grid and the clock; [`Simulation::step`]
//! advances it by one time step of the scheme in [`crate::integrator`].
//!
//! **Quiet start** (ours, physics.md §8): a case may ask for a settling phase. The clock then starts at
//! `−settle_time`; while it is negative every velocity is damped by `exp(−γ dt)` each step, the last
//! settling step lands on `t = 0` exactly, and there all velocities are set to zero. Outputs start at
//! `t = 0`.

use crate::fluid::Fluid;
use crate::integrator;
use crate::kernel::WendlandC2;
use crate::math::{Real, Vector};
use crate::neighbours::{CellGrid, NeighbourLists, permute};
use crate::particles::{BoundaryParticles, FluidParticles};
use crate::physics::{self, FluidConstants, PassInput, PhysicsParams};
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
    /// Last time step [s].
    pub dt: Real,
    /// Boundary-line crossings since the start.
    pub crossings: u64,
    /// Time-step floor [s].
    pub dt_floor: Real,
    /// Wall-clock time per phase of [`Simulation::step`], accumulated when `Some` (off by default).
    pub phase_times: Option<PhaseTimes>,
    grid: CellGrid,
    neighbours: NeighbourLists,
    consts: Vec<FluidConstants>,
    /// Density of zero absolute pressure of each fluid [kg/m³].
    rho_floor: Vec<Real>,
    /// Sound speed of each particle at the last force evaluation [m/s].
    c: Vec<Real>,
    /// Volume `m/ρ` of each particle at its current density [m²].
    volume: Vec<Real>,
    scratch_vec: Vec<Vector>,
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
        if particles.is_empty() {
            return Err(SetupError::NoParticles);
        }
        if !(settings.dx > 0.0 && settings.h_over_dx > 0.0 && settings.cfl > 0.0) {
            return Err(SetupError::Invalid(
                "dx, h_over_dx and cfl must be positive".into(),
            ));
        }
        let kernel = WendlandC2::new(settings.h_over_dx * settings.dx);
        // A fluid particle may run half a dx past the domain's edge: a wall there has its first row of
        // particles that far behind the line, and a fast jet reaches the line itself.
        let skin = Vector::splat(0.5 * settings.dx);
        let grid = CellGrid::new(
            settings.domain_min - skin,
            settings.domain_max + skin,
            kernel.support(),
        );
        let consts = fluids
            .iter()
            .map(|f| FluidConstants {
                eos: f.eos_constants(),
                p_bg: f.p_bg,
                k_over_beta: f.k_wall / params.beta,
                k_core_over_beta: f.k_core / params.beta,
            })
            .collect();
        let rho_floor = fluids.iter().map(|f| f.density_at_gauge(-f.p_bg)).collect();
        let n = particles.len();
        let mut sim = Self {
            fluids,
            particles,
            boundary,
            params,
            time: -settings.settle_time.max(0.0),
            settings,
            kernel,
            step_count: 0,
            force_evaluations: 0,
            dt: 0.0,
            crossings: 0,
            dt_floor: 0.0,
            phase_times: None,
            grid,
            neighbours: NeighbourLists::default(),
            consts,
            rho_floor,
            c: vec![0.0; n],
            volume: vec![0.0; n],
            scratch_vec: Vec::with_capacity(n),
            scratch_real: Vec::with_capacity(n),
            scratch_u16: Vec::with_capacity(n),
            scratch_u32: Vec::with_capacity(n),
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
        // Boundary particles may sit up to a kernel support outside the domain: a wall on the domain's
        // edge has its band of particles behind it.
        let margin = sim.kernel.support();
        if let Some(k) = sim.boundary.pos.iter().position(|&p| !inside(p, margin)) {
            return Err(SetupError::Outside(format!(
                "boundary particle {k} at {:?}",
                sim.boundary.pos[k]
            )));
        }
        sim.sort()
            .map_err(|e| SetupError::Outside(format!("{e}")))?;
        sim.evaluate_forces();
        sim.dt = sim.stable_dt();
        sim.dt_floor = sim.dt * sim.settings.dt_floor_fraction;
        Ok(sim)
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

    fn stable_dt(&self) -> Real {
        integrator::stable_dt(
            self.kernel.h,
            self.settings.cfl,
            &self.c,
            &self.particles.vel,
            &self.particles.acc,
        )
    }

    fn input(&self) -> PassInput<'_> {
        PassInput {
            kernel: self.kernel,
            params: &self.params,
            fluids: &self.consts,
            grid: &self.grid,
            particles: &self.particles,
            volume: &self.volume,
            neighbours: &self.neighbours,
            boundary: &self.boundary,
        }
    }

    /// Sorts the fluid particles by cell (reordering every field) and bins the boundary particles.
    fn sort(&mut self) -> Result<(), StepError> {
        if let Err(e) = self.grid.sort_fluid(&self.particles.pos) {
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
        let perm = &self.grid.perm;
        let fp = &mut self.particles;
        permute(&mut fp.pos, perm, &mut self.scratch_vec);
        permute(&mut fp.vel, perm, &mut self.scratch_vec);
        permute(&mut fp.rho, perm, &mut self.scratch_real);
        permute(&mut fp.mass, perm, &mut self.scratch_real);
        permute(&mut fp.fluid, perm, &mut self.scratch_u16);
        permute(&mut fp.id, perm, &mut self.scratch_u32);
        let (mass, rho) = (&fp.mass, &fp.rho);
        self.volume
            .par_iter_mut()
            .enumerate()
            .for_each(|(i, v)| *v = mass[i] / rho[i]);
        self.neighbours
            .build(&self.grid, &self.particles.pos, self.kernel.support());
        if let Err(e) = self.grid.bin_boundary(&self.boundary.pos) {
            return Err(StepError::LeftDomain {
                time: self.time,
                step: self.step_count,
                what: format!("boundary particle {}", e.index),
                x: e.pos.x,
                y: e.pos.y,
            });
        }
        Ok(())
    }

    /// Pressure, sound speed and acceleration at the current state.
    fn evaluate_forces(&mut self) {
        physics::equation_of_state(
            &self.consts,
            &mut self.particles,
            &mut self.c,
            &mut self.volume,
        );
        let mut acc = std::mem::take(&mut self.particles.acc);
        physics::momentum_pass(&self.input(), &self.c, &mut acc);
        self.particles.acc = acc;
        self.force_evaluations += self.len() as u64;
    }

    /// Advances by one time step.
    pub fn step(&mut self) -> Result<(), StepError> {
        let mut lap = Lap::new(self.phase_times.is_some());
        let mut dt = self.stable_dt();
        if self.time < 0.0 {
            dt = dt.min(-self.time);
        }
        if dt.is_nan() || dt < self.dt_floor {
            return Err(StepError::TimeStepTooSmall {
                time: self.time,
                step: self.step_count,
                dt,
                floor: self.dt_floor,
                why: self.describe_fastest(),
            });
        }
        self.dt = dt;
        let fp = &mut self.particles;
        if !integrator::kick(&mut fp.vel, &fp.acc, 0.5 * dt) {
            return Err(self.non_finite("a velocity became non-finite in the first half kick"));
        }
        integrator::drift(&mut fp.pos, &fp.vel, dt);
        let t_integration = lap.lap();
        self.sort()?;
        let t_neighbours = lap.lap();
        let mut drho = std::mem::take(&mut self.particles.drho);
        self.crossings +=
            physics::continuity_pass(&self.input(), &mut drho, dt, self.boundary_spacing());
        self.particles.drho = drho;
        let t_continuity = lap.lap();
        let fp = &mut self.particles;
        if !integrator::advance_density(&mut fp.rho, &fp.drho, &fp.fluid, &self.rho_floor, dt) {
            return Err(self.non_finite("a density became non-finite or non-positive"));
        }
        let mut t_integration = t_integration + lap.lap();
        self.evaluate_forces();
        let mut t_momentum = lap.lap();
        let fp = &mut self.particles;
        if !integrator::kick(&mut fp.vel, &fp.acc, 0.5 * dt) {
            return Err(self.non_finite("a velocity became non-finite in the second half kick"));
        }
        let was_settling = self.time < 0.0;
        self.time += dt;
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
                t_integration += lap.lap();
                self.evaluate_forces();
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
        Ok(())
    }

    /// Boundary-particle spacing `dx/β` [m].
    pub fn boundary_spacing(&self) -> Real {
        self.settings.dx / self.params.beta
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
