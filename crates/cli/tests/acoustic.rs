//! The integrator on an acoustic standing wave: a closed square box
//! of water, no gravity, atmospheric background, settled first, then given the fundamental mode
//! `v_x = U sin(π x/L)`. Over 50 periods its amplitude must not grow and its period must be within
//! 2 % of `λ/c = 2L/c`, with `c` the settled water's own sound speed and `L` the box (the fluid fills
//! it up to the wall line).
//!
//! Measured (dx = 0.01, L = 40 dx, h = 1.6 dx): +1.98 % on the default walls, +0.615 % with
//! `physics.wall_interpolation` on `pressure_reference = "minimum"` (see airwater-core's
//! `physics::boundary_force`, "Interpolated mirror images").

use airwater_case::sample;
use airwater_core::{Real, Simulation};
use std::f64::consts::PI;

const L: Real = 0.4;

fn settled_box(sets: &[String]) -> Simulation {
    let toml = "description = \"standing acoustic wave in a closed box\"\n".to_owned()
        + &sample::head("acoustic-box", [L, L], 0.01, 1.0, 0.1)
        + "settle_time = 0.1\nsettle_damping = 100.0\n"
        + "[physics]\ngravity = [0.0, 0.0]\nbackground_pressure = 101325.0\n"
        + &sample::water(20.0)
        + &sample::region("water", [0.0, 0.0], [L, L])
        + &sample::walls([L, L]);
    let case = airwater_case::parse(&toml, "acoustic test", sets).unwrap();
    let mut sim = case.build().unwrap().simulation;
    while sim.settling() {
        sim.step().unwrap();
    }
    sim
}

/// Projection of the velocity field on the mode: `Σ m v_x sin(π x/L) / Σ m`.
fn amplitude(sim: &Simulation) -> Real {
    let fp = &sim.particles;
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..fp.len() {
        num += fp.mass[i] * fp.vel[i].x * (PI * fp.pos[i].x / L).sin();
        den += fp.mass[i];
    }
    num / den
}

/// Runs the fundamental mode for 50 periods: (period error against 2L/c, amplitude of the last 5
/// periods over that of the first 5, boundary crossings).
fn standing_wave(sets: &[String]) -> (Real, Real, u64) {
    let mut sim = settled_box(sets);
    let c = sim.sound_speeds();
    let c_mean = c.iter().sum::<Real>() / c.len() as Real;
    let u = 0.002 * c_mean;
    for (x, v) in sim.particles.pos.iter().zip(sim.particles.vel.iter_mut()) {
        v.x = u * (PI * x.x / L).sin();
        v.y = 0.0;
    }
    let period = 2.0 * L / c_mean;
    let periods = 50.0;
    let (mut crossings, mut peaks) = (Vec::new(), Vec::new());
    let (mut last, mut peak) = (amplitude(&sim), 0.0 as Real);
    let t0 = sim.time;
    while sim.time < t0 + periods * period {
        sim.step().unwrap();
        let a = amplitude(&sim);
        peak = peak.max(a.abs());
        if (a > 0.0) != (last > 0.0) {
            crossings.push(sim.time - sim.dt * a / (a - last));
            peaks.push(peak);
            peak = 0.0;
        }
        last = a;
    }
    let n = crossings.len();
    assert!(n > 80, "only {n} zero crossings in {periods} periods");
    let measured = 2.0 * (crossings[n - 1] - crossings[0]) / (n - 1) as Real;
    let err = measured / period - 1.0;
    eprintln!(
        "sound speed {c_mean:.4} m/s; period {measured:.6} s vs 2L/c = {period:.6} s ({:+.2} %)",
        100.0 * err
    );
    let first: Real = peaks[1..11].iter().cloned().fold(0.0, Real::max);
    let final_: Real = peaks[n - 10..].iter().cloned().fold(0.0, Real::max);
    eprintln!(
        "amplitude: first 5 periods {first:.4e}, last 5 {final_:.4e} (ratio {:.4})",
        final_ / first
    );
    (err, final_ / first, sim.crossings)
}

#[test]
fn standing_wave_neither_grows_nor_drifts_in_period() {
    let (err, ratio, crossings) = standing_wave(&[]);
    assert!(err.abs() < 0.02, "period error {err}");
    assert!(ratio <= 1.01, "amplitude grew by {ratio}");
    assert_eq!(crossings, 0);
}

/// With the band's mirror images interpolated, the walls' share of the period error (1.7 % of
/// the 1.98 %) goes: measured +0.615 % on `"minimum"`.
#[test]
fn standing_wave_with_interpolated_wall_images_keeps_its_period_within_1_percent() {
    let sets = [
        "physics.wall_interpolation=true",
        "physics.pressure_reference=minimum",
    ]
    .map(String::from);
    let (err, ratio, crossings) = standing_wave(&sets);
    assert!(err.abs() < 0.01, "period error {err}");
    assert!(ratio <= 1.01, "amplitude grew by {ratio}");
    assert_eq!(crossings, 0);
}
