//! A 2D case extruded along a periodic axis reproduces the 2D result: the built-in
//! `dam-break-extruded` (the `dam-break` as a slab periodic along y) at dx = 0.05 m keeps the surge
//! front and the column's height at the left wall of the 2D run at the same dx within half a dx
//! up to t = 0.4 s (measured: 0.14 dx at most, up to t = 0.6 s), and its flow stays the same in
//! every y-slice (no velocity along y beyond round-off).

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
