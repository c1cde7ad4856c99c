//! A sphere held at mid-depth in still water in 3D feels the buoyancy `ρ g (4/3) π R³` within 3 %:
//! the fluid fills the tank up to its surface (the lattice points just outside it are set back,
//! not left out), so the body displaces its own volume. Measured at dx = R/6: +2.0 % (+1.7 % in a
//! tank of 5 R, no settling, 0.1–0.4 s); at R/4 +5.5 %, and +14.8 % with those points left out.
//! The same sphere as a 5,120-face STL mesh: 9.057 N against the solid's 9.058 N (+2.04 % and
//! +2.05 % of the theory's 8.876 N; the mesh test is ignored by default, as long as this one).

use airwater_case::parse;
use airwater_case::sample::held_3d;
use airwater_core::Real;
use airwater_core::bodies::RigidBody;
use airwater_core::math::Vec3;

/// The held sphere, R = 6 cm.
const SPHERE: &str = "sphere = { center = [0.0, 0.0, 0.0], radius = 0.06 }";

/// The mean force of the fluids on the body over 0–0.1 s after the settling.
fn mean_force(case: &airwater_case::Case) -> Vec3 {
    let mut sim = case.build_3d().unwrap().simulation;
    let (mut sum, mut n) = (Vec3::ZERO, 0.0);
    while sim.time < 0.1 {
        sim.step().unwrap();
        if sim.time > 0.0 {
            sum += sim.bodies[0].loads().0;
            n += 1.0;
        }
    }
    sum / n
}

/// `ρ g (4/3) π R³` for R = 0.06 m \[N\].
fn buoyancy() -> Real {
    let r: Real = 0.06;
    1000.0 * 9.81 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3)
}

#[test]
fn a_sphere_held_in_still_water_feels_its_buoyancy_in_3d() {
    let f = mean_force(&parse(&held_3d(SPHERE), "held-sphere.toml", &[]).unwrap());
    let buoyancy = buoyancy();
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

/// The same sphere as a 5,120-face STL mesh (`mesh = { file }`) feels the same buoyancy within the
/// same 3 %: it builds the solid sphere's band and fluid (`mesh_body.rs`), so the run differs only
/// in the normals and mirror points of the faceted surface (measured: see the module doc). Ignored
/// by default (as long as the solid's run); `cargo test --release -- --ignored` runs it.
#[test]
#[ignore = "a 3D run as long as the solid sphere's; run with --ignored"]
fn a_mesh_sphere_held_in_still_water_feels_the_spheres_buoyancy() {
    let dir = std::env::temp_dir().join(format!("airwater-held-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let stl = dir.join("ball.stl");
    let (v, t) = airwater_case::sample::icosphere(Vec3::ZERO, 0.06, 4);
    airwater_case::mesh::Mesh::new(v, t)
        .unwrap()
        .write_stl(&stl)
        .unwrap();
    let text = held_3d(&format!("mesh = {{ file = \"{}\" }}", stl.display()));
    let f = mean_force(&parse(&text, "held-mesh.toml", &[]).unwrap());
    let buoyancy = buoyancy();
    eprintln!(
        "held mesh sphere at dx = R/6: mean force ({:.3}, {:.3}, {:.3}) N against {buoyancy:.3} N ({:+.2} %)",
        f.x,
        f.y,
        f.z,
        100.0 * (f.z / buoyancy - 1.0)
    );
    std::fs::remove_dir_all(&dir).unwrap();
    assert!((f.z / buoyancy - 1.0).abs() < 0.03);
    assert!(f.x.abs().max(f.y.abs()) < 0.01 * buoyancy);
}
