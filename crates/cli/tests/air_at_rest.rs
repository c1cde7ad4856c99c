//! Air at the atmospheric background stays at rest beside walls (crates/core `physics::momentum`,
//! "A reference pressure"): the `piston` tube with the piston held, no settling, 0.05 s at dx = 0.01.
//! On absolute pressures the air's square lattice is unstable (alternate columns sliding along the
//! walls, growth 4,520 /s): 88 m/s and 1.08–2.76 ρ0 within 0.05 s. Measured on `P − P_bg`:
//! 2.5e-4 m/s, density within 4.2e-5 of ρ0.

use airwater_core::Diagnostics;

#[test]
fn air_in_a_held_piston_stays_at_rest() {
    let sets: Vec<String> = [
        "resolution.dx=0.01",
        "run.settle_time=0.0",
        "body.piston.motion.y=fixed",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let built = airwater_case::load("piston", &sets)
        .unwrap()
        .build()
        .unwrap();
    let mut sim = built.simulation;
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
/// and 0.5351 m of air column (physics.md §9.2), at dx = 0.01, with `physics.pressure_reference =
/// "minimum"`: measured 0.4578 and 0.5371 (on the loop before the two-lane rewrite). The up-stroke
/// takes the air below the atmosphere: on `P − P_bg` it broke up there and the piston rose past
/// 0.6 m; on absolute pressures the run failed at 52 ms.
#[test]
fn free_piston_turns_at_the_adiabatic_turning_points() {
    let sets = ["resolution.dx=0.01", "physics.pressure_reference=minimum"].map(String::from);
    let built = airwater_case::load("piston", &sets)
        .unwrap()
        .build()
        .unwrap();
    let mut sim = built.simulation;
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
    assert_eq!(sim.crossings, 0);
}
