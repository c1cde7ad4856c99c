//! The solver in three dimensions: a free cloud of water and air conserves linear and angular
//! momentum, and water at rest in a closed box holds the hydrostatic pressure and stays still.

use airwater_core::math::{Real, Vec3};
use airwater_core::particles::{BoundaryParticles, FluidParticles};
use airwater_core::physics::PhysicsParams;
use airwater_core::physics::body_force::BodyForce;
use airwater_core::{Simulation, sample};

/// Σ m v, Σ m r × v and the scale Σ m |v| (1 + |r|) of the fluid particles.
fn momenta(sim: &Simulation<Vec3>) -> (Vec3, Vec3, Real) {
    let fp = &sim.particles;
    let (mut mom, mut ang, mut scale) = (Vec3::ZERO, Vec3::ZERO, 0.0);
    for i in 0..fp.len() {
        mom += fp.mass[i] * fp.vel[i];
        ang += fp.mass[i] * fp.pos[i].cross(fp.vel[i]);
        scale += fp.mass[i] * fp.vel[i].length() * (1.0 + fp.pos[i].length());
    }
    (mom, ang, scale)
}

#[test]
fn a_free_cloud_conserves_linear_and_angular_momentum_in_3d() {
    let dx = 0.01;
    let fluids = vec![
        sample::water(20.0, 0.0, 0.0, 0.0),
        sample::air(101_325.0, 0.0),
    ];
    let mut p = FluidParticles::<Vec3>::default();
    let mut rng = sample::Lcg(11);
    let mut rnd = || rng.next();
    for i in 0..10 {
        for j in 0..10 {
            for k in 0..10 {
                let x = Vec3::new(
                    0.5 + i as Real * dx,
                    0.5 + j as Real * dx,
                    0.5 + k as Real * dx,
                ) + 0.1 * dx * Vec3::new(rnd(), rnd(), rnd());
                let fluid = usize::from(k >= 5);
                let rho = fluids[fluid].rho0 * (1.0 + 0.001 * rnd());
                let m = fluids[fluid].rho0 * dx * dx * dx;
                p.push(x, Vec3::new(rnd(), rnd(), rnd()), rho, m, fluid as u16);
            }
        }
    }
    let params = PhysicsParams {
        epsilon: 0.3,
        body_force: BodyForce {
            gravity: Vec3::ZERO,
            central: None,
        },
        ..sample::params_3d(dx)
    };
    let settings = sample::settings(dx, Vec3::ZERO, Vec3::splat(1.5));
    let mut sim =
        Simulation::new(fluids, p, BoundaryParticles::default(), params, settings).unwrap();
    let (m0, l0, scale) = momenta(&sim);
    for _ in 0..20 {
        sim.step().unwrap();
    }
    let (m1, l1, _) = momenta(&sim);
    // Every pair term is antisymmetric along r_ab: round-off only.
    assert!((m1 - m0).length() < 1e-12 * scale, "{m0} → {m1}");
    assert!((l1 - l0).length() < 1e-12 * scale, "{l0} → {l1}");
}

#[test]
fn water_at_rest_in_a_closed_box_is_hydrostatic_and_still_in_3d() {
    let dx = 0.0125;
    let (width, depth) = (0.1, 0.2);
    let c0 = 20.0;
    let water = sample::water(c0, 0.0, 0.0, 0.0);
    let (rho0, g, b) = (1000.0, 9.81, 1000.0 * c0 * c0 / 7.0);
    let mut p = FluidParticles::<Vec3>::default();
    let n = (width / dx) as i32;
    let layers = (depth / dx) as i32;
    for k in 0..layers {
        for j in 0..n {
            for i in 0..n {
                let x = Vec3::new(i as Real + 0.5, j as Real + 0.5, k as Real + 0.5) * dx;
                // The hydrostatic density of the Tait equation at this depth.
                let rho = rho0 * (1.0 + rho0 * g * (depth - x.z) / b).powf(1.0 / 7.0);
                p.push(x, Vec3::ZERO, rho, rho * dx * dx * dx, 0);
            }
        }
    }
    let lo = Vec3::ZERO;
    let hi = Vec3::new(width, width, depth + 4.0 * dx);
    let walls = sample::box_walls(dx, lo, hi);
    let settings = airwater_core::Settings {
        settle_time: 0.3,
        settle_damping: 20.0,
        ..sample::settings(dx, lo, hi)
    };
    let mut sim = Simulation::new(vec![water], p, walls, sample::params_3d(dx), settings).unwrap();
    let mut v_max: Real = 0.0;
    while sim.time < 0.2 {
        sim.step().unwrap();
        if sim.time > 0.0 {
            let v = sim
                .particles
                .vel
                .iter()
                .map(|v| v.length())
                .fold(0.0, Real::max);
            v_max = v_max.max(v);
        }
    }
    // The pressure of the particles in the lowest quarter against ρ0 g (H − z), H the height of
    // the highest particle plus half a spacing.
    let fp = &sim.particles;
    let top = fp.pos.iter().map(|x| x.z).fold(0.0, Real::max);
    let surface = top + 0.5 * dx;
    let (mut measured, mut theory) = (0.0, 0.0);
    for i in 0..fp.len() {
        if fp.pos[i].z < 0.25 * depth {
            measured += sim.gauge_pressure(i);
            theory += rho0 * g * (surface - fp.pos[i].z);
        }
    }
    let error = measured / theory - 1.0;
    eprintln!(
        "3D still tank: bottom pressure {:+.2} % off ρ0 g (H − z), largest speed {v_max:.4} m/s, \
         {} crossings",
        100.0 * error,
        sim.crossings
    );
    assert!(
        error.abs() < 0.03,
        "bottom pressure off by {:.2} %",
        100.0 * error
    );
    // At rest, as the 2D still tanks: below 2 % of the wave speed √(g H) = 1.4 m/s.
    let limit = 0.02 * (g * depth).sqrt();
    assert!(
        v_max < limit,
        "largest speed {v_max} m/s over 0.2 s, limit {limit}"
    );
    assert_eq!(sim.crossings, 0, "boundary crossings");
}
