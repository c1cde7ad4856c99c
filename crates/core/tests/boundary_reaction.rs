//! Action and reaction of the boundary terms: the load the body-reaction pass puts on the boundary
//! particles is minus the boundary part of the fluid's acceleration (from the momentum pass) times
//! the mass, in force and in torque, to round-off — with the repulsion, the hard core and the
//! wall band (own and interpolated images, with and without a background pressure, with its
//! viscous term) all acting.

use airwater_core::math::{Real, Vec2, cross};
use airwater_core::particles::FluidParticles;
use airwater_core::physics::momentum::PressureReference;
use airwater_core::physics::{
    FluidConstants, PassInput, PhysicsParams, Reacting, body_reaction_pass, momentum_pass,
};
use airwater_core::{Fluid, Simulation, sample};

const DX: Real = 0.01;

/// Water (and a layer of air on top) over a wall band three rows deep, jittered so that some
/// particles reach into the hard core; densities off ρ0 so that the band pushes and pulls.
fn tank(p_bg: Real, interpolate: bool) -> Simulation {
    let air = Fluid {
        k_wall: 400.0,
        k_core: 4000.0,
        ..sample::air(p_bg.max(1e4), p_bg)
    };
    let fluids = vec![sample::water(20.0, p_bg, 400.0, 4000.0), air];
    let mut rng = sample::Lcg(3);
    let mut rnd = || rng.next();
    let mut p = FluidParticles::default();
    for i in 0..20 {
        for j in 0..12 {
            let f = usize::from(j >= 9);
            let x = Vec2::new((i as Real + 0.5) * DX, (j as Real + 0.5) * DX)
                + 0.4 * DX * Vec2::new(rnd(), rnd());
            let rho = fluids[f].rho0 * (1.0 + 0.004 * rnd());
            let m = fluids[f].rho0 * DX * DX;
            p.push(x, Vec2::new(rnd(), rnd()), rho, m, f as u16);
        }
    }
    let b = sample::floor(DX, -4..24);
    let params = PhysicsParams {
        alpha: 0.05,
        epsilon: 0.04,
        beta: 1.0,
        boundary_volume: DX * DX,
        boundary_mass: 1000.0 * DX * DX,
        core_h: 0.45 * DX,
        pressure_reference: PressureReference::Background,
        wall_interpolation: interpolate,
        wall_viscosity: 1.0,
        ..sample::params(DX)
    };
    let settings = sample::settings(DX, Vec2::new(-0.1, -0.1), Vec2::new(0.3, 0.3));
    Simulation::new(fluids, p, b, params, settings).unwrap()
}

#[test]
fn body_reaction_is_minus_the_fluids_boundary_acceleration_times_mass() {
    for (p_bg, interpolate) in [(0.0, false), (0.0, true), (1e5, false), (1e5, true)] {
        let sim = tank(p_bg, interpolate);
        let input = sim.input();
        let n = sim.len();
        let mut acc = vec![Vec2::ZERO; n];
        momentum_pass(&input, sim.sound_speeds(), &mut acc);
        // The same pass with the boundary terms' strengths and the band's volume at zero: the fluid
        // pairs and the body force alone.
        let params = PhysicsParams {
            boundary_volume: 0.0,
            ..sim.params.clone()
        };
        let fluids: Vec<FluidConstants> = input
            .fluids
            .iter()
            .map(|f| FluidConstants {
                k_over_beta: 0.0,
                k_core_over_beta: 0.0,
                ..*f
            })
            .collect();
        let without = PassInput {
            params: &params,
            fluids: &fluids,
            ..sim.input()
        };
        let mut acc0 = vec![Vec2::ZERO; n];
        momentum_pass(&without, sim.sound_speeds(), &mut acc0);
        let mut loads = vec![Vec2::ZERO; sim.boundary.len()];
        body_reaction_pass(&input, sim.sound_speeds(), Reacting::Range(0), &mut loads);

        let fp = &sim.particles;
        let (mut action, mut torque_a, mut scale) = (Vec2::ZERO, 0.0, 0.0);
        for a in 0..n {
            let f = fp.mass[a] * (acc[a] - acc0[a]);
            action += f;
            torque_a += cross(fp.pos[a], f);
            scale += fp.mass[a] * (acc[a].length() + acc0[a].length());
        }
        let reaction: Vec2 = loads.iter().sum();
        let torque_r: Real = (0..loads.len())
            .map(|k| cross(sim.boundary.pos[k], loads[k]))
            .sum();
        // Not vacuous: the boundary holds the fluid's weight and more.
        let weight: Real = fp.mass.iter().sum::<Real>() * 9.81;
        assert!(
            action.y > 0.1 * weight,
            "{p_bg} {interpolate}: {action:?} vs {weight}"
        );
        let tol = 1e-12 * scale;
        assert!(
            (action + reaction).length() < tol,
            "{p_bg} {interpolate}: action {action:?}, reaction {reaction:?}, scale {scale}"
        );
        assert!(
            (torque_a + torque_r).abs() < tol,
            "{p_bg} {interpolate}: torques {torque_a} and {torque_r}, scale {scale}"
        );
    }
}
