//! Air at the atmospheric background stays at rest beside walls (crates/core `physics::momentum`,
//! "Gauge pressures"): the `piston` tube with the piston held, no settling, 0.05 s at dx = 0.01.
//! On absolute pressures the air's square lattice is unstable (alternate columns sliding along the
//! walls, growth 4,520 /s): 88 m/s and 1.08–2.76 ρ0 within 0.05 s. Measured on gauge pressures:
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
