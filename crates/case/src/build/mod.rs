//! From a case to a [`Simulation`].
//!
//! - **Lattice** (`lattice.rs`): candidate points `domain.min + (i + ½, j + ½) dx`; each takes the
//!   fluid of the last region containing it (later regions override earlier ones), points in no
//!   region stay empty.
//! - **Hydrostatic start**: down each lattice column from its top, the first filled point after
//!   an empty gap (or the top) has gauge pressure `ρ0 |g_y| dx/2`, each next one adds
//!   `|g_y| dx (ρ0_upper + ρ0_lower)/2` (gravity pointing up walks the columns upward). A region with a
//!   `pressure_paraboloid` uses `peak (1 − r²/R²)` instead. Density from the inverted EOS, mass
//!   `ρ dx²`, so every particle starts with the lattice volume dx².
//! - **Walls** (`walls.rs`): boundary particles at spacing `dx/β` ([`crate::shapes::wall_particles`]) on the case's
//!   polyline moved half a dx away from the side the fluid is on (ours): the boundary particles then
//!   stand where a lattice layer beyond the fluid's edge would, the fluid fills the geometry up to the
//!   given line, and a lattice aligned with the wall has its first layer at 1.0 dx from the particles —
//!   the gap at which the default wall strength balances it (`Case::default_wall_strength`). A
//!   segment with fluid on both sides (a baffle) or none stays where it is.
//! - **Bodies** (`bodies.rs`): each body's band after the walls', at its initial pose.
//! - **Setback**: lattice points closer than 1.0 dx to a boundary-particle line are left out.

mod bodies;
mod bodies3;
mod lattice;
mod three;
mod walls;

use crate::error::CaseError;
use crate::schema::{Case, EosKind, Region, Relax};
use airwater_core::math::Vec3;
use airwater_core::particles::{BoundaryParticles, FluidParticles};
use airwater_core::physics::PhysicsParams;
use airwater_core::physics::body_force::BodyForce;
use airwater_core::physics::boundary_force;
use airwater_core::relax::RelaxReport;
use airwater_core::simulation::Place;
use airwater_core::{Real, Settings, Simulation, Vec2, Vector};

/// Iterations of the relaxed start ([`airwater_core::relax`]).
const RELAX_ITERATIONS: usize = 1_000;

/// A built case: the simulation and the probes `(name, position [m])`.
#[derive(Debug)]
pub struct Built<V: Vector = Vec2> {
    /// The simulation at its start (initial forces evaluated).
    pub simulation: Simulation<V>,
    /// Pressure probes: name and position \[m\].
    pub probes: Vec<(String, V)>,
    /// What the relaxed start did (`resolution.relax`).
    pub relaxed: RelaxReport,
}

fn v(p: impl AsRef<[Real]>) -> Vec2 {
    let p = p.as_ref();
    Vec2::new(p[0], p[1])
}

impl Case {
    /// Builds the simulation: lattice, hydrostatic start, walls, setback, and the core's initial
    /// force evaluation. Validates first, so any case value is safe here.
    /// Refuses a case that would need more memory than is available
    /// ([`crate::memory::available_memory`]) before allocating anything.
    pub fn build(&self) -> Result<Built, CaseError> {
        self.build_observed(&mut |_| {})
    }

    /// [`Case::build`], calling `stage` with the name of each stage of the set-up as it begins
    /// (see [`Stage`]), so a caller can show what a long set-up is doing.
    pub fn build_observed(&self, stage: &mut dyn FnMut(Stage)) -> Result<Built, CaseError> {
        self.build_within(crate::memory::available_memory(), stage)
    }

    /// [`Case::build_observed`] within `memory` bytes: refuses the case, naming its estimate,
    /// when its [`Case::estimate`] exceeds them.
    pub fn build_within(
        &self,
        memory: u64,
        stage: &mut dyn FnMut(Stage),
    ) -> Result<Built, CaseError> {
        let origin = format!("case \"{}\"", self.name);
        let case = self.resolved();
        case.validate(&origin)?;
        if case.dimension() == 3 {
            return Err(CaseError::whole(
                &origin,
                "a 3D case (`domain.min` has 3 numbers) is built by `Case::build_3d`",
            ));
        }
        case.check_memory(memory, &origin)?;
        build_resolved(&case, &origin, stage)
    }

    /// Builds a 3D case (`domain.min` of 3 numbers): validates it, places its lattice, walls and
    /// hydrostatic start (see `build/three.rs`) and evaluates the first forces.
    pub fn build_3d(&self) -> Result<Built<Vec3>, CaseError> {
        let origin = format!("case \"{}\"", self.name);
        let case = self.resolved();
        case.validate(&origin)?;
        if case.dimension() != 3 {
            return Err(CaseError::whole(
                &origin,
                "a 2D case (`domain.min` has 2 numbers) is built by `Case::build`",
            ));
        }
        three::build_3d(&case, &origin)
    }
}

/// A stage of [`Case::build_observed`], in the order they come.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Walls, bodies and the fluids' lattice.
    Placing,
    /// The gas moved off the lattice (only where a gas is relaxed).
    Relaxing,
    /// The simulation made and its first forces evaluated.
    FirstForces,
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Stage::Placing => "placing the particles",
            Stage::Relaxing => "relaxing the gas",
            Stage::FirstForces => "evaluating the first forces",
        })
    }
}

/// The boundary particles' volume and mass ([`boundary_force::boundary_volume`],
/// [`boundary_force::boundary_mass`]).
fn boundary_volume_and_mass(case: &Case, fluids: &[airwater_core::Fluid]) -> (Real, Real) {
    let dx = case.resolution.dx;
    let max_rho0 = fluids.iter().map(|f| f.rho0).fold(0.0, Real::max);
    let boundary_volume = boundary_force::boundary_volume(
        dx,
        case.resolution.boundary_ratio,
        case.physics.wall_pressure,
    );
    let boundary_mass = boundary_force::boundary_mass(max_rho0, boundary_volume);
    (boundary_volume, boundary_mass)
}

/// Whether `p` lies within the domain's period along each periodic axis, `[min, max)`: boundary
/// particles beyond a periodic face are left out, and the simulation's copies of those inside
/// the other face stand in for them (so a wall or a body may be drawn across the seam).
pub(super) fn in_period<V: Vector>(case: &Case, p: V) -> bool {
    let (lo, hi) = (&case.domain.min, &case.domain.max);
    case.domain
        .periodic
        .iter()
        .map(|a| a.index())
        .all(|i| p.axis(i) >= lo[i] && p.axis(i) < hi[i])
}

/// The walls' particles within the domain's period ([`in_period`]).
pub(super) fn walls_in_period<V: Vector>(
    case: &Case,
    walls: BoundaryParticles<V>,
) -> BoundaryParticles<V> {
    if case.domain.periodic.is_empty() {
        return walls;
    }
    let mut kept = BoundaryParticles::default();
    for k in (0..walls.len()).filter(|&k| in_period(case, walls.pos[k])) {
        kept.push_wall(walls.pos[k], walls.normal[k], walls.watch[k]);
        kept.set_mirror(kept.len() - 1, walls.mirror[k]);
    }
    kept
}

fn build_resolved(
    case: &Case,
    origin: &str,
    stage: &mut dyn FnMut(Stage),
) -> Result<Built, CaseError> {
    stage(Stage::Placing);
    let p_bg = case.background_pressure();
    let fluids: Vec<_> = case.fluids.iter().map(|f| f.to_fluid(p_bg)).collect();
    let regions = lattice::Regions::of(case);
    let (walls, segments) = walls::wall_boundary(case, &regions.shapes);
    let mut boundary = walls_in_period(case, walls);
    let placed = bodies::place_bodies(case, &mut boundary);
    bodies::check_clearance(case, &boundary, origin)?;
    let candidates = lattice::candidates(case, &regions, &fluids, origin)?;
    let (boundary_volume, boundary_mass) = boundary_volume_and_mass(case, &fluids);
    let mut particles = lattice::particles(case, candidates, &fluids, segments, &placed);
    let relaxed = relax(case, &mut particles, &boundary, boundary_volume, stage);
    stage(Stage::FirstForces);
    let params = physics_params(case, boundary_volume, boundary_mass);
    let bodies = placed.into_iter().map(|p| p.body).collect();
    let mut built = finish(case, origin, fluids, particles, boundary, params, bodies)?;
    built.relaxed = relaxed;
    Ok(built)
}

/// The last steps of a build in either dimension: the particles checked finite, the simulation
/// made with its bodies (its first forces evaluated), and the probes.
fn finish<V: Vector>(
    case: &Case,
    origin: &str,
    fluids: Vec<airwater_core::Fluid>,
    particles: FluidParticles<V>,
    boundary: BoundaryParticles<V>,
    params: PhysicsParams<V>,
    bodies: Vec<V::Body>,
) -> Result<Built<V>, CaseError> {
    check_finite(&particles, origin)?;
    let mut simulation = Simulation::new(fluids, particles, boundary, params, settings(case))
        .and_then(|s| s.with_bodies(bodies))
        .map_err(|e| CaseError::whole(origin, format!("cannot build the simulation: {e}")))?;
    simulation.stop_on_crossing = case.run.stop_on_crossing;
    check_gas_enclosed(case, &simulation, origin)?;
    let probes = case
        .probes
        .iter()
        .map(|p| (p.name.clone(), V::from_axes(|c| p.position[c])))
        .collect();
    Ok(Built {
        simulation,
        probes,
        relaxed: RelaxReport::default(),
    })
}

/// A gas support emptier than this, away from every wall, is a free surface of the gas (on the
/// lattice: 1.004 in the bulk, 0.735 on a flat free surface; the built-in cases' least is 0.91).
const GAS_SURFACE: Real = 0.8;

/// Refuses a gas that faces empty space ([`GAS_SURFACE`]): the gas's pressure, the atmosphere's
/// at least, pushes it into that space at once (the still tank with its lid taken off lost its
/// top row of air through the domain's face in 6 steps). A gas is closed in by walls, bodies,
/// another fluid or a periodic axis.
fn check_gas_enclosed<V: Vector>(
    case: &Case,
    simulation: &Simulation<V>,
    origin: &str,
) -> Result<(), CaseError> {
    let Some((a, s)) = simulation.emptiest_gas_support() else {
        return Ok(());
    };
    if s >= GAS_SURFACE {
        return Ok(());
    }
    let fp = &simulation.particles;
    let name = &simulation.fluids[fp.fluid[a] as usize].name;
    let x = fp.pos[a];
    let at: Vec<String> = (0..V::DIM).map(|c| format!("{:.4}", x.axis(c))).collect();
    let region = case
        .regions
        .iter()
        .rposition(|r| r.fluid == *name && region_contains(case, r, x));
    let key = region.map_or("region".to_owned(), |i| format!("region[{i}]"));
    Err(CaseError::at(
        origin,
        key,
        format!(
            "the gas `{name}` at ({}) m faces empty space (its kernel sum {s:.2}, below \
             {GAS_SURFACE} with no wall within reach): a gas has no free surface here, its \
             pressure pushes it out; close it in with a [[wall]], a body or another fluid, or \
             make the axis periodic (`domain.periodic`)",
            at.join(", ")
        ),
    ))
}

/// Whether the region `r` contains `x` (a 2D shape or a 3D solid by the case's dimension).
fn region_contains<V: Vector>(case: &Case, r: &Region, x: V) -> bool {
    if case.dimension() == 3 {
        crate::validate::region_solid(r).is_ok_and(|s| s.contains(Vec3::from_axes(|c| x.axis(c))))
    } else {
        crate::shapes::Shape::of(r).contains(Vec2::new(x.axis(0), x.axis(1)))
    }
}

/// The relaxed start: the chosen fluids' interiors off the lattice, the boundary particles held.
fn relax<V: Vector>(
    case: &Case,
    particles: &mut FluidParticles<V>,
    boundary: &BoundaryParticles<V>,
    boundary_volume: Real,
    stage: &mut dyn FnMut(Stage),
) -> RelaxReport {
    let dx = case.resolution.dx;
    let moves: Vec<bool> = case
        .fluids
        .iter()
        .map(|f| match case.resolution.relax {
            Relax::Nothing => false,
            Relax::Gas => f.eos == EosKind::Adiabatic,
        })
        .collect();
    if !case.physics.wall_pressure || !moves.contains(&true) {
        return RelaxReport::default();
    }
    stage(Stage::Relaxing);
    let volume: Vec<Real> = (0..particles.len())
        .map(|a| particles.mass[a] / particles.rho[a])
        .collect();
    let lattice = particles.pos.clone();
    // The relaxation does not see across a periodic face: a particle whose support reaches one
    // stays on its lattice point (relaxed against a support cut short, one drifted 3 dx).
    let reach = 2.0 * case.resolution.h_over_dx * dx;
    let near_a_seam = |p: &V| {
        case.domain.periodic.iter().any(|a| {
            let (i, d) = (a.index(), &case.domain);
            p.axis(i) - d.min[i] < reach || d.max[i] - p.axis(i) < reach
        })
    };
    let held: Vec<bool> = if case.domain.periodic.is_empty() {
        Vec::new()
    } else {
        particles.pos.iter().map(near_a_seam).collect()
    };
    let report = airwater_core::relax::relax(
        &mut particles.pos,
        &particles.fluid,
        &moves,
        &held,
        &volume,
        &boundary.pos,
        boundary_volume,
        dx,
        case.resolution.h_over_dx * dx,
        RELAX_ITERATIONS,
    );
    // The relaxation keeps 0.9 dx from the boundary particles, so where a wall lies on the domain's
    // edge it may take a particle up to 0.4 dx past it: such a particle goes back to its lattice
    // point, inside the domain (a random case with a body near the top of a closed tank did this).
    let (lo, hi) = (
        V::from_axes(|c| case.domain.min[c]),
        V::from_axes(|c| case.domain.max[c]),
    );
    for (p, &q) in particles.pos.iter_mut().zip(&lattice) {
        if !p.within(lo, hi) {
            *p = q;
        }
    }
    report
}

fn physics_params(case: &Case, boundary_volume: Real, boundary_mass: Real) -> PhysicsParams {
    let body_force = BodyForce {
        gravity: v(case.physics.gravity),
        central: case
            .physics
            .central_force
            .as_ref()
            .map(|cf| (v(cf.center), cf.omega * cf.omega)),
    };
    physics_params_with(case, body_force, boundary_volume, boundary_mass)
}

/// The force parameters of `case` with the body force `body_force` (in the case's dimension).
fn physics_params_with<V: Vector>(
    case: &Case,
    body_force: BodyForce<V>,
    boundary_volume: Real,
    boundary_mass: Real,
) -> PhysicsParams<V> {
    let dx = case.resolution.dx;
    PhysicsParams {
        alpha: case.physics.viscosity_alpha,
        viscosity_pairs: case.physics.viscosity_pairs.into(),
        epsilon: case.physics.interface_epsilon,
        body_force,
        beta: case.resolution.boundary_ratio,
        boundary_volume,
        boundary_mass,
        wall_pressure: case.physics.wall_pressure,
        core_h: boundary_force::core_h(dx),
        pressure_reference: case.physics.pressure_reference,
        tension_margin: case.physics.tension_margin,
        wall_interpolation: case.physics.wall_interpolation,
        wall_velocity_gradient: case.physics.wall_velocity_gradient,
        density_diffusion: case.physics.density_diffusion(),
        shifting: case.physics.shifting,
        void_closure: case.physics.void_closure,
        wall_viscosity: case.physics.wall_viscosity,
    }
}

fn settings<V: Vector>(case: &Case) -> Settings<V> {
    let (settle_time, settle_damping) = crate::balance::default_settling(case);
    Settings {
        dx: case.resolution.dx,
        h_over_dx: case.resolution.h_over_dx,
        cfl: case.run.cfl,
        domain_min: V::from_axes(|c| case.domain.min[c]),
        domain_max: V::from_axes(|c| case.domain.max[c]),
        settle_time: case.run.settle_time.unwrap_or(settle_time),
        settle_damping: case.run.settle_damping.unwrap_or(settle_damping),
        dt_floor_fraction: case.run.dt_floor_fraction,
        periodic: case.domain.periodic_axes(),
    }
}

/// Finite inputs can still overflow: a hydrostatic column under a huge gravity, a paraboloid's
/// peak beyond what the EOS inverts, a velocity gradient over a large domain.
fn check_finite<V: Vector>(particles: &FluidParticles<V>, origin: &str) -> Result<(), CaseError> {
    if let Some(i) = (0..particles.len()).find(|&i| {
        let (rho, m, vel) = (particles.rho[i], particles.mass[i], particles.vel[i]);
        !(rho.is_finite() && rho > 0.0 && m.is_finite() && m > 0.0 && vel.is_finite())
    }) {
        let unit = if V::DIM == 3 { "kg" } else { "kg/m" };
        return Err(CaseError::whole(
            origin,
            format!(
                "the initial state of the fluid particle at {} m is not finite: density {} kg/m³, mass {} {unit}, velocity {} m/s (check the gravity, the pressure paraboloids, the velocities and the EOS)",
                Place::of(particles.pos[i]),
                particles.rho[i],
                particles.mass[i],
                Place::of(particles.vel[i]),
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use crate::{parse, sample};
    use airwater_core::Vec2;

    #[test]
    fn a_box_wall_is_the_mirror_band_of_the_fluid_lattice() {
        let max = [0.2, 0.2];
        let text = sample::head("box", max, 0.02, 0.1, 0.1)
            + "settle_time = 0.0\n"
            + &sample::water(20.0)
            + &sample::region("water", [0.0, 0.0], max)
            + &sample::walls(max);
        let sim = parse(&text, "test", &[])
            .unwrap()
            .build()
            .unwrap()
            .simulation;
        // 10 × 10 fluid particles, all kept (the first layer 0.5 dx from the wall line).
        assert_eq!(sim.len(), 100);
        // Three lattice layers all round, on the lattice, outside the box: 16² − 10² points less the
        // four outermost corner points, 3.5 dx from the wall (and beyond any fluid particle's support).
        let b = &sim.boundary;
        assert_eq!(b.len(), 16 * 16 - 10 * 10 - 4);
        for &p in &b.pos {
            let q = (p / 0.02) - Vec2::splat(0.5);
            assert!((q - q.round()).length() < 1e-9, "{p:?} off the lattice");
            let outside = p.x < 0.0 || p.y < 0.0 || p.x > 0.2 || p.y > 0.2;
            assert!(
                outside && p.x > -0.06 && p.y > -0.06 && p.x < 0.26 && p.y < 0.26,
                "{p:?}"
            );
        }
        // Crossings are watched on the first layer only, away from the corners' diagonal.
        let watched = b.watch.iter().filter(|&&w| w).count();
        assert_eq!(watched, 4 * 10 + 4);
    }
}
