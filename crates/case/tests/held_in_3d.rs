//! A sphere held at mid-depth in still water in 3D feels the buoyancy `ρ g (4/3) π R³` within 3 %:
//! the fluid fills the tank up to its surface (the lattice points just outside it are set back,
//! not left out), so the body displaces its own volume. Measured at dx = R/6: +2.0 % (+1.7 % in a
//! tank of 5 R, no settling, 0.1–0.4 s); at R/4 +5.5 %, and +14.8 % with those points left out.

use airwater_case::parse;
use airwater_core::Real;
use airwater_core::bodies::RigidBody;
use airwater_core::math::Vec3;

const CASE: &str = r#"
version = 1
name = "held-sphere"
[domain]
min = [0.0, 0.0, 0.0]
max = [0.24, 0.24, 0.26]
[resolution]
dx = 0.01
[run]
end_time = 0.1
output_interval = 0.1
settle_time = 0.1
[[fluid]]
name = "water"
eos = "tait"
rho0 = 1000.0
sound_speed = 20.0
[[region]]
fluid = "water"
box = { min = [0.0, 0.0, 0.0], max = [0.24, 0.24, 0.2] }
[[wall]]
box = { min = [0.0, 0.0, 0.0], max = [0.24, 0.24, 0.26] }
[[body]]
name = "ball"
sphere = { center = [0.0, 0.0, 0.0], radius = 0.06 }
position = [0.12, 0.12, 0.1]
density = 1000.0
motion = { x = "fixed", y = "fixed", z = "fixed", rotation = "fixed" }
"#;

#[test]
fn a_sphere_held_in_still_water_feels_its_buoyancy_in_3d() {
    let case = parse(CASE, "held-sphere.toml", &[]).unwrap();
    let mut sim = case.build_3d().unwrap().simulation;
    let (mut sum, mut n) = (Vec3::ZERO, 0.0);
    while sim.time < 0.1 {
        sim.step().unwrap();
        if sim.time > 0.0 {
            sum += sim.bodies[0].loads().0;
            n += 1.0;
        }
    }
    let f = sum / n;
    let r: Real = 0.06;
    let buoyancy = 1000.0 * 9.81 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    eprintln!(
        "held sphere at dx = R/6: mean force over 0-0.1 s after 0.1 s of settling ({:.3}, {:.3}, {:.3}) N against {buoyancy:.3} N ({:+.2} %)",
        f.x,
        f.y,
        f.z,
        100.0 * (f.z / buoyancy - 1.0)
    );
    assert!((f.z / buoyancy - 1.0).abs() < 0.03);
    assert!(f.x.abs().max(f.y.abs()) < 0.01 * buoyancy);
}
