//! Small simulations for tests and benches: the fluids, parameters and settings they share,
//! written once (each caller changes what its own test is about with `..` struct updates).

use crate::fluid::{Eos, Fluid};
use crate::math::{Real, Vec2, Vec3, Vector};
use crate::particles::BoundaryParticles;
use crate::physics::PhysicsParams;
use crate::physics::body_force::BodyForce;
use crate::physics::viscosity::ViscosityPairs;
use crate::simulation::Settings;

/// Tait water, ρ0 = 1000 kg/m³, γ = 7, of sound speed `c0` \[m/s\] over the background `p_bg` \[Pa\],
/// with the wall strengths `k_wall` and `k_core` \[m²/s²\].
pub fn water(c0: Real, p_bg: Real, k_wall: Real, k_core: Real) -> Fluid {
    Fluid {
        name: "water".into(),
        rho0: 1000.0,
        eos: Eos::Tait { c0, gamma: 7.0 },
        p_bg,
        k_wall,
        k_core,
    }
}

/// Adiabatic air, ρ0 = 1.2 kg/m³, γ = 1.4, at `p_ref` over the background `p_bg` \[Pa\], with no
/// wall repulsion.
pub fn air(p_ref: Real, p_bg: Real) -> Fluid {
    Fluid {
        name: "air".into(),
        rho0: 1.2,
        eos: Eos::Adiabatic { p_ref, gamma: 1.4 },
        p_bg,
        k_wall: 0.0,
        k_core: 0.0,
    }
}

/// A linear congruential generator of numbers in \[−0.5, 0.5), from its seed.
pub struct Lcg(pub u64);

impl Lcg {
    /// The next number.
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> Real {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as Real / (1u64 << 53) as Real - 0.5
    }
}

/// The force parameters at the spacing `dx` \[m\]: α = 0.1 on all pairs, no interface term, gravity
/// 9.81 m/s² down, β = 2 with the boundary volume and mass of water, the wall pressure model on the
/// default reference, a hard core of 0.5 dx, no density diffusion.
pub fn params(dx: Real) -> PhysicsParams {
    PhysicsParams {
        alpha: 0.1,
        viscosity_pairs: ViscosityPairs::All,
        epsilon: 0.0,
        body_force: BodyForce {
            gravity: Vec2::new(0.0, -9.81),
            central: None,
        },
        beta: 2.0,
        boundary_volume: dx * dx / 2.0,
        boundary_mass: 1000.0 * dx * dx / 2.0,
        wall_pressure: true,
        core_h: 0.5 * dx,
        pressure_reference: Default::default(),
        tension_margin: 0.1,
        wall_interpolation: false,
        wall_velocity_gradient: false,
        density_diffusion: 0.0,
        shifting: 0.0,
        void_closure: 0.0,
        wall_viscosity: 0.0,
    }
}

/// The settings at the spacing `dx` \[m\] in the domain from `min` to `max`: h = 1.6 dx, CFL 0.25,
/// no settling, a time step floor of 1e-6 of the first step.
pub fn settings<V: Vector>(dx: Real, min: V, max: V) -> Settings<V> {
    Settings {
        dx,
        h_over_dx: 1.6,
        cfl: 0.25,
        domain_min: min,
        domain_max: max,
        settle_time: 0.0,
        settle_damping: 0.0,
        dt_floor_fraction: 1e-6,
        periodic: [false; 3],
    }
}

/// A floor at y = 0: the wall band's three rows of boundary particles below it at spacing `dx`,
/// columns `columns` (the column `i` at x = (i + ½) dx), each with its mirror image above the line.
pub fn floor(dx: Real, columns: std::ops::Range<i32>) -> BoundaryParticles {
    let mut b = BoundaryParticles::default();
    for row in 0..3 {
        let depth = (row as Real + 0.5) * dx;
        for i in columns.clone() {
            let k = b.len();
            b.push_wall(Vec2::new((i as Real + 0.5) * dx, -depth), Vec2::Y, row == 0);
            b.set_mirror(k, Vec2::new(0.0, 2.0 * depth));
        }
    }
    b
}

/// [`params`] in three dimensions: gravity 9.81 m/s² along −z, the band's volume `dx³` and the
/// mass of water in it.
pub fn params_3d(dx: Real) -> PhysicsParams<Vec3> {
    let p = params(dx);
    PhysicsParams {
        alpha: p.alpha,
        viscosity_pairs: p.viscosity_pairs,
        epsilon: p.epsilon,
        body_force: BodyForce {
            gravity: Vec3::new(0.0, 0.0, -9.81),
            central: None,
        },
        beta: p.beta,
        boundary_volume: dx * dx * dx,
        boundary_mass: 1000.0 * dx * dx * dx,
        wall_pressure: true,
        core_h: p.core_h,
        pressure_reference: p.pressure_reference,
        tension_margin: p.tension_margin,
        wall_interpolation: p.wall_interpolation,
        wall_velocity_gradient: p.wall_velocity_gradient,
        density_diffusion: p.density_diffusion,
        shifting: p.shifting,
        void_closure: p.void_closure,
        wall_viscosity: p.wall_viscosity,
    }
}

/// The wall band around the closed box from `lo` to `hi`, three layers deep, on the lattice of
/// origin `lo` ([`BoundaryParticles::push_box_band`]).
pub fn box_walls(dx: Real, lo: Vec3, hi: Vec3) -> BoundaryParticles<Vec3> {
    let mut b = BoundaryParticles::default();
    b.push_box_band(dx, 3.0, lo, (lo, hi));
    b
}
