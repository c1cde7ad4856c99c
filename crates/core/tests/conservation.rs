//! Every pair term conserves linear and angular momentum: a free cloud of water and air particles
//! with random velocities, no gravity, no walls, pressure, interface and viscosity terms all on.

use airwater_core::math::{Real, Vec2, cross};
use airwater_core::particles::{BoundaryParticles, FluidParticles};
use airwater_core::physics::PhysicsParams;
use airwater_core::physics::body_force::BodyForce;
use airwater_core::physics::viscosity::ViscosityPairs;
use airwater_core::{Simulation, sample};

fn cloud(viscosity_pairs: ViscosityPairs) -> Simulation {
    let dx = 0.01;
    let fluids = vec![
        sample::water(20.0, 0.0, 400.0, 400.0),
        sample::air(101_325.0, 0.0),
    ];
    let mut p = FluidParticles::default();
    let mut rng = sample::Lcg(7);
    let mut rnd = || rng.next();
    for i in 0..20 {
        for j in 0..20 {
            let x = Vec2::new(0.5 + i as Real * dx, 0.5 + j as Real * dx)
                + 0.1 * dx * Vec2::new(rnd(), rnd());
            let fluid = if j < 10 { 0 } else { 1 };
            let rho = fluids[fluid].rho0 * (1.0 + 0.001 * rnd());
            let m = fluids[fluid].rho0 * dx * dx;
            p.push(x, Vec2::new(rnd(), rnd()), rho, m, fluid as u16);
        }
    }
    let params = PhysicsParams {
        viscosity_pairs,
        epsilon: 0.3,
        body_force: BodyForce {
            gravity: Vec2::ZERO,
            central: None,
        },
        ..sample::params(dx)
    };
    let settings = sample::settings(dx, Vec2::ZERO, Vec2::splat(1.5));
    Simulation::new(fluids, p, BoundaryParticles::default(), params, settings).unwrap()
}

fn momenta(sim: &Simulation) -> (Vec2, Real, Real) {
    let fp = &sim.particles;
    let mut mom = Vec2::ZERO;
    let mut ang = 0.0;
    let mut scale = 0.0;
    for i in 0..fp.len() {
        mom += fp.mass[i] * fp.vel[i];
        ang += fp.mass[i] * cross(fp.pos[i], fp.vel[i]);
        scale += fp.mass[i] * fp.vel[i].length() * (1.0 + fp.pos[i].length());
    }
    (mom, ang, scale)
}

#[test]
fn pair_terms_conserve_linear_and_angular_momentum() {
    for pairs in [ViscosityPairs::All, ViscosityPairs::SameFluid] {
        let mut sim = cloud(pairs);
        let (m0, l0, scale) = momenta(&sim);
        for _ in 0..200 {
            sim.step().unwrap();
        }
        let (m1, l1, _) = momenta(&sim);
        // Round-off: relative to Σ m |v| (1 + |r|), a few hundred steps of f64 sums.
        assert!(
            (m1 - m0).length() < 1e-12 * scale,
            "{pairs:?}: Δp = {:?}, scale {scale}",
            m1 - m0
        );
        assert!(
            (l1 - l0).abs() < 1e-12 * scale,
            "{pairs:?}: ΔL = {}, scale {scale}",
            l1 - l0
        );
        // The cloud did move: the test is not vacuous.
        assert!(sim.time > 0.0 && sim.particles.acc.iter().any(|a| a.length() > 1.0));
    }
}
