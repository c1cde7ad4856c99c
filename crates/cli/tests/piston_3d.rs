//! The 3D piston (`piston-3d`) compresses its air adiabatically: thrown down at 2 m/s, it stops at
//! the adiabatic energy integral's lower turning point within 1 % of the column (the piston's
//! kinetic energy turned into the air's adiabatic work), and at the integral's time within the
//! period's 2 % of `validate`, widened as `--quick` widens for a coarser dx (`(12.5/10)^0.7`: 2.3 %).
//! At dx = 12.5 mm (8 particles across the duct), no settling. Measured: 0.4601 m against 0.4603 m
//! (−0.04 %), at 30.20 ms against 29.85 ms (+1.2 %). Before the wall particles beside the piston
//! moved with it in the continuity (the duct's four corners): 0.4572 m at 32.5 ms (+8.9 %).

use airwater_core::bodies::RigidBody;
use airwater_validate::theory::piston::Piston;

#[test]
fn the_3d_piston_stops_at_the_adiabatic_turning_point() {
    let case = airwater_case::load(
        "piston-3d",
        &["resolution.dx=0.0125".into(), "run.settle_time=0".into()],
    )
    .unwrap();
    // The piston's mass, half thickness and start, and the duct's cross-section, from the case.
    let spec = &case.bodies[0];
    let airwater_case::BodyShape::Box(b) = &spec.shape else {
        panic!("the 3D piston is a box");
    };
    let half = 0.5 * (b.max[2] - b.min[2]);
    let d = &case.domain;
    let section = (d.max[0] - d.min[0]) * (d.max[1] - d.min[1]);
    let x0 = spec.position[2] - half;
    let theory = Piston::new(spec.mass.unwrap(), section, x0, spec.velocity[2]);
    let mut sim = case.build_3d().unwrap().simulation;
    let (x_min, _) = theory.turning_points();
    // The theory's time of the lowest point: the first minimum of its trajectory.
    let times: Vec<f64> = (0..2000).map(|i| i as f64 * 5e-5).collect();
    let traj = theory.trajectory(&times);
    let lowest = traj.iter().min_by(|a, b| a.x.total_cmp(&b.x)).unwrap();
    // Step until the piston turns (its velocity upward).
    while sim.bodies[0].velocity().z < 0.0 {
        sim.step().unwrap();
        assert!(sim.time < 0.1, "the piston has not turned by 0.1 s");
    }
    let x = sim.bodies[0].position().z - half;
    eprintln!(
        "3D piston at dx = 12.5 mm: lowest column {x:.4} m at {:.2} ms; the adiabatic energy integral {x_min:.4} m at {:.2} ms",
        sim.time * 1e3,
        lowest.t * 1e3
    );
    assert!((x / x_min - 1.0).abs() < 0.01, "column {x} against {x_min}");
    let tol = 0.02 * (0.0125_f64 / 0.01).powf(0.7);
    assert!(
        (sim.time / lowest.t - 1.0).abs() < tol,
        "lowest point at {} s against {} s",
        sim.time,
        lowest.t
    );
}
