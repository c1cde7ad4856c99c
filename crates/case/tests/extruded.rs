//! A 2D case extruded along a periodic axis reproduces the 2D result: the built-in
//! `dam-break-extruded` (the `dam-break` as a slab periodic along y) at dx = 0.05 m keeps the surge
//! front and the column's height at the left wall of the 2D run at the same dx within half a dx
//! up to t = 0.4 s (measured: 0.14 dx at most, up to t = 0.6 s), and its flow stays the same in
//! every y-slice (no velocity along y beyond round-off); and the 30° wedge at a constant 6.15 m/s,
//! extruded along a periodic y as a prism longer than the span, feels the 2D run's mean force
//! per metre from 20 to 90 % of the chine wetting within 3 % at dx = 0.02 m (measured: −1.3 %,
//! +0.5 % at 0.01; the prism's band is the 2D section's band extruded).

use airwater_case::load;
use airwater_core::Real;
use airwater_core::math::Vector;

/// The front (largest x of the water) and the height of the water within 0.1 m of the left wall,
/// at each time of `times`, of the built-in case `name` at dx = 0.05 m, and the largest `|v_y|`
/// (3D).
fn surge<V: Vector>(
    sim: &mut airwater_core::Simulation<V>,
    times: &[Real],
) -> (Vec<(Real, Real)>, Real) {
    let up = V::DIM - 1;
    let mut out = Vec::new();
    let mut across: Real = 0.0;
    for &t in times {
        while sim.time < t {
            sim.step().unwrap();
        }
        let pos = &sim.particles.pos[..sim.len()];
        let front = pos.iter().map(|p| p.axis(0)).fold(0.0, Real::max);
        let height = pos
            .iter()
            .filter(|p| p.axis(0) < 0.1)
            .map(|p| p.axis(up))
            .fold(0.0, Real::max);
        out.push((front, height));
        if V::DIM == 3 {
            let vel = &sim.particles.vel[..sim.len()];
            across = vel.iter().map(|v| v.axis(1).abs()).fold(across, Real::max);
        }
    }
    (out, across)
}

#[test]
fn the_extruded_dam_break_reproduces_the_2d_surge() {
    let dx = 0.05;
    let set = vec![format!("resolution.dx={dx}")];
    let times = [0.1, 0.2, 0.3, 0.4];
    let mut flat = load("dam-break", &set).unwrap().build().unwrap().simulation;
    let (two, _) = surge(&mut flat, &times);
    let mut slab = load("dam-break-extruded", &set)
        .unwrap()
        .build_3d()
        .unwrap()
        .simulation;
    assert!(slab.halo_len() > 0);
    let (three, across) = surge(&mut slab, &times);
    for ((t, a), b) in times.iter().zip(&two).zip(&three) {
        eprintln!(
            "t = {t}: front 2D {:.4} 3D {:.4} m, height 2D {:.4} 3D {:.4} m",
            a.0, b.0, a.1, b.1
        );
        assert!(
            (a.0 - b.0).abs() < 0.5 * dx,
            "front at {t} s: 2D {} m, 3D {} m",
            a.0,
            b.0
        );
        assert!(
            (a.1 - b.1).abs() < 0.5 * dx,
            "height at {t} s: 2D {} m, 3D {} m",
            a.1,
            b.1
        );
    }
    assert!(across < 1e-9, "largest |v_y| {across} m/s");
}

/// The `wedge-constant-speed-no-air` wedge (30°, 0.5 m, 6.15 m/s) in a tank of 1.2 m × 0.6 m of
/// water, in 2D and extruded along a periodic y (span `span`), at dx = 0.02 m.
fn wedge_case(three: bool, span: Real) -> String {
    let (d, p, v) = if three {
        (
            format!("min = [0.0, 0.0, 0.0]\nmax = [1.2, {span}, 1.0]\nperiodic = [\"y\"]"),
            format!("[0.0, 0.0, 0.0], max = [1.2, {span}"),
            format!("[0.0, 0.0, -6.15]\nposition = [0.6, {}, 0.63]", 0.5 * span),
        )
    } else {
        (
            "min = [0.0, 0.0]\nmax = [1.2, 1.0]".to_string(),
            "[0.0, 0.0], max = [1.2".to_string(),
            "[0.0, -6.15]\nposition = [0.6, 0.63]".to_string(),
        )
    };
    let body = if three {
        format!(
            "extrude = {{ wedge = {{ deadrise_deg = 30.0, breadth = 0.5, height = 0.29 }}, length = {} }}\nmass = 20.0\nmotion = {{ x = \"fixed\", y = \"fixed\", z = {{ velocity = -6.15 }}, rotation = \"fixed\" }}",
            span + 0.16
        )
    } else {
        "wedge = { deadrise_deg = 30.0, breadth = 0.5, height = 0.29 }\nmass = 241.0\nmotion = { x = \"fixed\", y = { velocity = -6.15 }, rotation = \"fixed\" }".to_string()
    };
    let (water, tank) = if three {
        ("box", "box")
    } else {
        ("rectangle", "box")
    };
    format!(
        r#"version = 1
name = "wedge-in-a-slab"
[domain]
{d}
[resolution]
dx = 0.02
[run]
settle_time = 0.02
end_time = 0.019
output_interval = 0.01
[[fluid]]
name = "water"
eos = "tait"
rho0 = 1000.0
sound_speed = 100.0
[[region]]
fluid = "water"
{water} = {{ min = {p}, 0.6] }}
[[wall]]
{tank} = {{ min = {p}, 1.0] }}
[[body]]
name = "wedge"
velocity = {v}
{body}
"#
    )
}

/// The wedge's mean vertical force per metre from 20 to 90 % of Wagner's chine wetting (the
/// window of the `validate` check), from its contact at t = 30 mm / 6.15 m/s.
fn mean_force_per_metre<V: Vector>(sim: &mut airwater_core::Simulation<V>, span: Real) -> Real {
    use airwater_core::bodies::RigidBody;
    let (v, beta) = (6.15, 30f64.to_radians());
    let t_chine = 0.25 * beta.tan() * 2.0 / (std::f64::consts::PI * v);
    let t0 = 0.03 / v;
    let (mut sum, mut n) = (0.0, 0);
    while sim.time < t0 + 0.9 * t_chine {
        sim.step().unwrap();
        if sim.time >= t0 + 0.2 * t_chine {
            sum += sim.bodies[0].loads().0.axis(V::DIM - 1) / span;
            n += 1;
        }
    }
    sum / n as Real
}

#[test]
fn the_extruded_wedge_feels_the_2d_force_per_metre() {
    let span = 0.08;
    let two = airwater_case::parse(&wedge_case(false, span), "2d", &[]).unwrap();
    let three = airwater_case::parse(&wedge_case(true, span), "3d", &[]).unwrap();
    let mut flat = two.build().unwrap().simulation;
    let mut slab = three.build_3d().unwrap().simulation;
    while flat.settling() {
        flat.step().unwrap();
    }
    while slab.settling() {
        slab.step().unwrap();
    }
    let (f2, f3) = (
        mean_force_per_metre(&mut flat, 1.0),
        mean_force_per_metre(&mut slab, span),
    );
    eprintln!(
        "mean force per metre: 2D {f2:.0} N/m, 3D {f3:.0} N/m, ratio {:.4}",
        f3 / f2
    );
    assert!(
        (f3 / f2 - 1.0).abs() < 0.03,
        "3D {f3} N/m against 2D {f2} N/m"
    );
}
