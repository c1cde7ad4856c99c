//! The integrator on an acoustic standing wave (physics.md §8): a closed channel of water, no gravity,
//! settled first (the walls hold the lattice only after the near-wall layers rearrange), then given the
//! fundamental mode `v_x = U sin(π x'/L)`. Over 50 periods its amplitude must not grow, and its period
//! is compared with `λ/c = 2L/c`.
//!
//! Measured (dx = 0.01, c0 = 20 m/s): the walls are compliant, each acting like about one dx of extra
//! fluid, so the period is longer than `2L/c` by `≈ 2 dx / L` along the channel, plus a Korteweg-like
//! slowing by the side walls `≈ dx/W`: +11.7 % for a 60 × 8 channel, +10.6 % for 120 × 8, +4.75 % for
//! 40 × 40. The 2 % target needs periodic boundaries (no walls), which the solver does not have yet; this
//! test therefore asserts 6 % on the 40 × 40 box and is the figure to tighten when they exist.
//!
//! The viscosity is small (α = 0.02, the default): without any, the unsettled lattice beside the walls
//! self-excites (measured: kinetic energy 0 → 360 J/m in 0.48 s), which no time step cures.

use airwater_core::math::{Real, Vector};
use airwater_core::particles::{BoundaryParticles, FluidParticles};
use airwater_core::physics::PhysicsParams;
use airwater_core::physics::body_force::BodyForce;
use airwater_core::physics::boundary_force::{balance_ratio, mass_factor};
use airwater_core::physics::viscosity::ViscosityPairs;
use airwater_core::{Eos, Fluid, Settings, Simulation};
use std::f64::consts::PI;

struct Channel {
    sim: Simulation,
    x0: Real,
    length: Real,
}

fn channel(n: usize, m: usize) -> Channel {
    let dx = 0.01;
    let (beta, h_over_dx, gap) = (2.0, 1.6, 1.5);
    let c0 = 20.0;
    let rho0 = 1000.0;
    let k_wall = c0 * c0;
    let m_a = rho0 * dx * dx;
    let m_k = rho0 * dx * dx / beta;
    // The background pressure the walls hold at a gap of 1.5 dx (physics.md §6).
    let p_bg = k_wall * mass_factor(m_a, m_k) * rho0 / balance_ratio(gap, h_over_dx, beta);
    let fluids = vec![Fluid {
        name: "water".into(),
        rho0,
        eos: Eos::Tait { c0, gamma: 7.0 },
        p_bg,
        k_wall,
    }];
    let (lx, ly) = (
        (n as Real + 2.0 * gap - 1.0) * dx,
        (m as Real + 2.0 * gap - 1.0) * dx,
    );
    let x0 = (gap - 0.5) * dx;
    let length = n as Real * dx;
    let u = 0.002 * c0;
    let mut p = FluidParticles::default();
    for i in 0..n {
        for j in 0..m {
            let x = Vector::new(gap * dx + i as Real * dx, gap * dx + j as Real * dx);
            p.push(x, Vector::ZERO, rho0, m_a, 0);
        }
    }
    let mut b = BoundaryParticles::default();
    let ds = dx / beta;
    let corners = [
        Vector::ZERO,
        Vector::new(lx, 0.0),
        Vector::new(lx, ly),
        Vector::new(0.0, ly),
    ];
    for s in 0..4 {
        let (a, e) = (corners[s], corners[(s + 1) % 4]);
        let k = ((e - a).length() / ds).round() as usize;
        let dir = (e - a).normalize();
        for q in 0..k {
            let normal = if q == 0 {
                Vector::ZERO
            } else {
                Vector::new(-dir.y, dir.x)
            };
            b.push_wall(a + (e - a) * (q as Real / k as Real), normal);
        }
    }
    let params = PhysicsParams {
        alpha: 0.02,
        viscosity_pairs: ViscosityPairs::All,
        epsilon: 0.0,
        body_force: BodyForce {
            gravity: Vector::ZERO,
            central: None,
        },
        beta,
        boundary_volume: dx * dx / beta,
        boundary_mass: m_k,
    };
    let settings = Settings {
        dx,
        h_over_dx,
        cfl: 0.25,
        domain_min: Vector::splat(-0.01),
        domain_max: Vector::new(lx, ly) + 0.01,
        settle_time: 20.0 * 2.0 * length / c0,
        settle_damping: 4.0 * c0 / (2.0 * length),
        dt_floor_fraction: 1e-3,
    };
    let mut sim = Simulation::new(fluids, p, b, params, settings).unwrap();
    while sim.settling() {
        sim.step().unwrap();
    }
    for (x, v) in sim.particles.pos.iter().zip(sim.particles.vel.iter_mut()) {
        *v = Vector::new(u * (PI * (x.x - x0) / length).sin(), 0.0);
    }
    Channel { sim, x0, length }
}

/// Projection of the velocity field on the mode: `Σ m v_x sin(π x'/L) / Σ m`.
fn amplitude(ch: &Channel) -> Real {
    let fp = &ch.sim.particles;
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..fp.len() {
        num += fp.mass[i] * fp.vel[i].x * (PI * (fp.pos[i].x - ch.x0) / ch.length).sin();
        den += fp.mass[i];
    }
    num / den
}

#[test]
fn standing_wave_neither_grows_nor_drifts_in_period() {
    let mut ch = channel(40, 40);
    // The settled fluid's own sound speed (the bulk expands a little when the wall layers compress).
    let c = ch.sim.sound_speeds();
    let c_mean = c.iter().sum::<Real>() / c.len() as Real;
    let period = 2.0 * ch.length / c_mean;
    let periods = 50.0;
    let mut crossings = Vec::new();
    let mut peaks = Vec::new();
    let (mut last, mut peak) = (amplitude(&ch), 0.0 as Real);
    while ch.sim.time < periods * period {
        ch.sim.step().unwrap();
        let a = amplitude(&ch);
        peak = peak.max(a.abs());
        if (a > 0.0) != (last > 0.0) {
            // Interpolate the zero crossing.
            let t = ch.sim.time - ch.sim.dt * a / (a - last);
            crossings.push(t);
            peaks.push(peak);
            peak = 0.0;
        }
        last = a;
    }
    // Half periods between successive zero crossings.
    let n = crossings.len();
    assert!(n > 80, "only {n} zero crossings in {periods} periods");
    let measured = 2.0 * (crossings[n - 1] - crossings[0]) / (n - 1) as Real;
    let err = measured / period - 1.0;
    eprintln!("mean sound speed {c_mean:.4} m/s (c0 = 20)");
    eprintln!(
        "acoustic period {measured:.6} s vs λ/c = {period:.6} s ({:+.2} %)",
        100.0 * err
    );
    assert!(err.abs() < 0.06, "period {measured} vs {period}");
    let first: Real = peaks[1..11].iter().cloned().fold(0.0, Real::max);
    let final_: Real = peaks[n - 10..].iter().cloned().fold(0.0, Real::max);
    eprintln!(
        "amplitude: first 5 periods {first:.4e}, last 5 periods {final_:.4e} (ratio {:.4})",
        final_ / first
    );
    assert!(
        final_ <= first * 1.01,
        "amplitude grew from {first} to {final_}"
    );
    assert_eq!(ch.sim.crossings, 0);
}
