//! The wall band's terms conserve energy: with no dissipation, gravity or repulsion, the power of
//! the pressure forces plus the rate of the internal energy, `Σ_a m_a v_a·a_a + Σ_a m_a P_a/ρ_a²
//! dρ_a/dt`, vanishes to round-off beside a still wall (the band's mirror images in the
//! continuity are the exact conjugate of its pressure term), and does not with the continued
//! images (`physics.wall_velocity_gradient`), which no pressure force answers.

use airwater_core::math::{Real, Vec2};
use airwater_core::particles::FluidParticles;
use airwater_core::physics::body_force::BodyForce;
use airwater_core::physics::momentum::PressureReference;
use airwater_core::physics::{PhysicsParams, continuity_pass, momentum_pass};
use airwater_core::{Simulation, sample};

const DX: Real = 0.01;

/// Jittered water with random velocities over a floor band, compressed so that every pressure is
/// positive; no viscosity, diffusion, gravity, repulsion or hard core.
fn tank(continued: bool) -> Simulation {
    let fluids = vec![sample::water(20.0, 0.0, 0.0, 0.0)];
    let mut rng = sample::Lcg(5);
    let mut rnd = || rng.next();
    let mut p = FluidParticles::default();
    for i in 0..20 {
        for j in 0..10 {
            let x = Vec2::new((i as Real + 0.5) * DX, (j as Real + 1.0) * DX)
                + 0.3 * DX * Vec2::new(rnd(), rnd());
            let rho = 1000.0 * (1.005 + 0.004 * rnd());
            p.push(x, Vec2::new(rnd(), rnd()), rho, 1000.0 * DX * DX, 0);
        }
    }
    let params = PhysicsParams {
        alpha: 0.0,
        body_force: BodyForce {
            gravity: Vec2::ZERO,
            central: None,
        },
        core_h: 0.0,
        pressure_reference: PressureReference::Background,
        wall_velocity_gradient: continued,
        ..sample::params(DX)
    };
    let settings = sample::settings(DX, Vec2::new(-0.1, -0.1), Vec2::new(0.3, 0.3));
    Simulation::new(fluids, p, sample::floor(DX, -4..24), params, settings).unwrap()
}

/// `(Σ m v·a + Σ m P/ρ² dρ/dt, Σ |m v·a|)`.
fn energy_rate(sim: &Simulation) -> (Real, Real) {
    let input = sim.input();
    let n = sim.len();
    let (mut acc, mut drho) = (vec![Vec2::ZERO; n], vec![0.0; n]);
    momentum_pass(&input, sim.sound_speeds(), &mut acc);
    continuity_pass(&input, &mut drho, 1e-9, DX);
    let fp = &sim.particles;
    let (mut rate, mut scale) = (0.0, 0.0);
    for a in 0..n {
        let work = fp.mass[a] * fp.vel[a].dot(acc[a]);
        assert!(fp.p[a] > 0.0, "pressure {} at {a}", fp.p[a]);
        rate += work + fp.mass[a] * fp.p[a] / (fp.rho[a] * fp.rho[a]) * drho[a];
        scale += work.abs();
    }
    (rate, scale)
}

#[test]
fn the_band_conserves_energy_with_its_mirror_images() {
    let (rate, scale) = energy_rate(&tank(false));
    assert!(
        rate.abs() < 1e-10 * scale,
        "mirror images: {rate} of {scale}"
    );
    let (rate, scale) = energy_rate(&tank(true));
    assert!(
        rate.abs() > 1e-4 * scale,
        "continued images: {rate} of {scale}"
    );
}
