//! Air at the atmospheric background stays at rest beside walls (crates/core `physics::momentum`,
//! "A reference pressure"): the `piston` tube with the piston held, no settling, 0.05 s at dx = 0.01.
//! On absolute pressures the air's square lattice is unstable (alternate columns sliding along the
//! walls, growth 4,520 /s): 88 m/s and 1.08–2.76 ρ0 within 0.05 s. Measured on `P − P_bg`:
//! 2.5e-4 m/s, density within 4.2e-5 of ρ0. The test keeps the lattice (`resolution.relax =
//! "none"`), whose stability it is about: the relaxed start (the default) is in balance only to
//! its residual, and without settling the same air reaches 1.9e-3 m/s; after the default 0.1 s of
//! settling 6.8e-4 m/s.

use airwater_case::sample;
use airwater_core::{Diagnostics, Vec2};

mod common;

use common::{build, load};

#[test]
fn air_in_a_held_piston_stays_at_rest() {
    let mut sim = load(
        "piston",
        &[
            "resolution.dx=0.01",
            "run.settle_time=0.0",
            "resolution.relax=none",
            "body.piston.motion.y=fixed",
        ],
    );
    let rho0 = 1.2;
    let (mut max_speed, mut max_drho): (f64, f64) = (0.0, 0.0);
    while sim.time < 0.05 {
        sim.step().unwrap();
        max_speed = max_speed.max(Diagnostics::of(&sim).max_speed);
        for &rho in &sim.particles.rho {
            max_drho = max_drho.max((rho / rho0 - 1.0).abs());
        }
    }
    eprintln!("held piston: max speed {max_speed:.3e} m/s, max |ρ/ρ0 − 1| {max_drho:.3e}");
    assert!(max_speed < 1e-3, "max speed {max_speed} m/s");
    assert!(max_drho < 1e-3, "density off by {max_drho}");
    assert_eq!(sim.crossings, 0);
}

/// The free piston (thrown down at 2 m/s) turns where the adiabatic energy integral says, 0.4603 m
/// and 0.5351 m of air column, and half a period after, 58.5 ms (within 2 %), at dx = 0.01, with
/// `physics.pressure_reference = "minimum"`: measured 0.4594 and 0.5351 m, 58.7 ms. Before the wall
/// particles beyond the piston's corners moved with it in the continuity, the air in the corners
/// was compressed as by a face 0.3 dx narrower at each: 0.4589 and 0.5363 m, 60.9 ms. The up-stroke
/// takes the air below the atmosphere: on `P − P_bg` it broke up there and the piston rose past
/// 0.6 m; on absolute pressures the run failed at 52 ms.
#[test]
fn free_piston_turns_at_the_adiabatic_turning_points() {
    let mut sim = load(
        "piston",
        &["resolution.dx=0.01", "physics.pressure_reference=minimum"],
    );
    while sim.settling() {
        sim.step().unwrap();
    }
    let half = 0.025; // the piston's half height: its centre lies that far above the air column
    let (mut lo, mut hi): (f64, f64) = (f64::INFINITY, 0.0);
    let (mut t_lo, mut t_hi) = (0.0, 0.0);
    while sim.time < 0.1 {
        sim.step().unwrap();
        let x = sim.bodies[0].pos.y - half;
        if x < lo {
            (lo, t_lo) = (x, sim.time);
        }
        if x > hi {
            (hi, t_hi) = (x, sim.time);
        }
    }
    eprintln!(
        "free piston: column between {lo:.4} m (t = {t_lo:.4} s) and {hi:.4} m (t = {t_hi:.4} s); \
         theory 0.4603, 0.5351 m, half period 58.5 ms"
    );
    assert!((lo / 0.4603 - 1.0).abs() < 0.01, "lowest {lo}");
    assert!((hi / 0.5351 - 1.0).abs() < 0.01, "highest {hi}");
    let half_period = t_hi - t_lo;
    assert!(
        (half_period / 0.0585 - 1.0).abs() < 0.02,
        "half period {half_period}"
    );
    assert_eq!(sim.crossings, 0);
}

/// Mean vertical fluid force on the piston [N/m] over `[from, to]`, sampled every step.
fn mean_piston_force(sets: &[&str], from: f64, to: f64) -> f64 {
    let mut sim = load("piston", sets);
    while sim.time < from {
        sim.step().unwrap();
    }
    let (mut sum, mut n) = (0.0, 0.0);
    while sim.time < to {
        sim.step().unwrap();
        sum += sim.bodies[0].force.y;
        n += 1.0;
    }
    assert_eq!(sim.crossings, 0);
    sum / n
}

/// A body with air on one side only feels the air's gauge pressure (an earlier
/// prototype's piston felt 1 kPa of a 10 kPa gauge): the `piston` held over air at +10 kPa
/// (`region.pressure`), its top face dry, dx = 0.01, mean over 10–50 ms: `10 kPa × 0.1 m` within
/// 3 %, the air's own weight (0.6 N/m) aside.
///
/// Measured: 980.4 N/m (−2.0 %; with the wall particles beside it moving with it in the continuity).
/// Before the wall particles beyond the piston's corners were counted as the piston's
/// (`Simulation::adopt_wall_particles`): 932 N/m, 93.9 % (96.5 % at dx = 0.005), about 0.3 dx of
/// the piston's width lost at each corner where it meets the tube's walls.
#[test]
fn a_piston_held_over_compressed_air_feels_its_gauge_pressure() {
    let f = mean_piston_force(
        &[
            "resolution.dx=0.01",
            "body.piston.motion.y=fixed",
            "region.0.pressure=10000",
        ],
        0.01,
        0.05,
    );
    let expected = 10_000.0 * 0.1;
    eprintln!(
        "piston held over air at +10 kPa: {f:.2} N/m against {expected} ({:+.2} %)",
        100.0 * (f / expected - 1.0)
    );
    assert!((f / expected - 1.0).abs() < 0.03, "force {f} N/m");
}

/// A body held in still air feels no net force beyond the air's buoyancy: a 0.2 × 0.1 m
/// block in the middle of a closed 1 × 0.6 m box of air at the atmospheric background, dx = 0.02,
/// mean over 0.1–0.3 s: |F − ρ_air g A| within 0.1 % of `P_atm` times its width (20 N/m).
/// Measured: (0.0000, 0.2443) N/m against the buoyancy 0.2354 N/m.
#[test]
fn a_body_held_in_still_air_feels_only_the_air_buoyancy() {
    let text = sample::head("block-in-air", [1.0, 0.6], 0.02, 0.3, 0.05)
        + sample::AIR
        + &sample::region("air", [0.0, 0.0], [1.0, 0.6])
        + &sample::walls([1.0, 0.6])
        + &sample::held_block([0.5, 0.3]);
    let mut sim = build(&text, &[]);
    while sim.time < 0.1 {
        sim.step().unwrap();
    }
    let (mut f, mut n) = (airwater_core::Vec2::ZERO, 0.0);
    while sim.time < 0.3 {
        sim.step().unwrap();
        f += sim.bodies[0].force;
        n += 1.0;
    }
    let f = f / n;
    let buoyancy = 1.2 * 9.81 * 0.2 * 0.1;
    let limit = 1e-3 * 101_325.0 * 0.2;
    eprintln!(
        "block in still air: force ({:.4}, {:.4}) N/m, air buoyancy {buoyancy:.4}, limit {limit:.1}",
        f.x, f.y
    );
    assert!(f.x.abs() < limit, "fx {}", f.x);
    assert!((f.y - buoyancy).abs() < limit, "fy {}", f.y);
    assert_eq!(sim.crossings, 0);
}

/// A piston run restored from its state mid-stroke continues bit for bit: the wall particles that
/// move with the piston (beside its corners) are set again from the restored pose, whatever the
/// rebuilt run had adopted at its start. And only those beside the piston move: a wall particle
/// the piston has passed is at rest again.
#[test]
fn a_moving_piston_restored_mid_stroke_continues_bit_for_bit() {
    let sets = ["resolution.dx=0.02", "run.settle_time=0.0"];
    let mut run = load("piston", &sets);
    // Past the lowest point (about 30 ms, 0.46 m): the piston rises, leaving wall rows behind.
    while run.time < 0.04 {
        run.step().unwrap();
    }
    let state = run.state();
    let mut again = load("piston", &sets);
    again.restore(state).unwrap();
    while run.time < 0.085 {
        run.step().unwrap();
        again.step().unwrap();
    }
    let bits = |v: &[Vec2]| {
        v.iter()
            .map(|p| (p.x.to_bits(), p.y.to_bits()))
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&run.boundary.vel), bits(&again.boundary.vel));
    assert_eq!(bits(&run.particles.pos), bits(&again.particles.pos));
    assert_eq!(
        run.bodies[0].pos.y.to_bits(),
        again.bodies[0].pos.y.to_bits()
    );
    // Some wall particles move with the piston, none below its face (0.025 m under its centre).
    let bp = &run.boundary;
    let face = run.bodies[0].pos.y - 0.025;
    assert!(
        face > 0.52,
        "the piston has risen past the wall rows it reached: face at {face}"
    );
    let moving: Vec<usize> = (0..bp.len())
        .filter(|&k| bp.owner[k] == airwater_core::particles::WALL && bp.vel[k] != Vec2::ZERO)
        .collect();
    assert!(!moving.is_empty());
    for &k in &moving {
        assert!(
            bp.pos[k].y > face - 0.5 * 0.02,
            "wall particle at {:?} moves",
            bp.pos[k]
        );
    }
}
