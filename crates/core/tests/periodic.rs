//! Periodic boundaries: water filling a doubly (triply) periodic box in uniform motion stays
//! exactly uniform while every particle crosses the seams, as it must with complete supports
//! everywhere (Galilean invariance); a layer of water on a floor that spans a periodic axis stays
//! at rest with the hydrostatic pressure, with no end walls, the same at the seam as between.

use airwater_core::math::{Real, Vec2, Vec3, Vector};
use airwater_core::particles::{BoundaryParticles, FluidParticles};
use airwater_core::physics::PhysicsParams;
use airwater_core::physics::body_force::BodyForce;
use airwater_core::{Simulation, sample};

/// Water on the lattice `(i + ½) dx` of `n` points along each axis, each moving at `u`.
fn block<V: Vector>(n: usize, dx: Real, u: V) -> FluidParticles<V> {
    let mut p = FluidParticles::default();
    let dims = V::DIM as u32;
    for k in 0..n.pow(dims) {
        let idx = [k % n, (k / n) % n, k / (n * n)];
        let x = V::from_axes(|i| (idx[i] as Real + 0.5) * dx);
        p.push(x, u, 1000.0, 1000.0 * dx.powi(dims as i32), 0);
    }
    p
}

/// Largest `|v − u|` and `|ρ/ρ0 − 1|` over the particles, and whether each particle's position
/// less `u t` is its lattice point, modulo the period `l`, to `tol` \[m\].
fn uniformity<V: Vector>(
    sim: &Simulation<V>,
    u: V,
    dx: Real,
    l: Real,
    tol: Real,
) -> (Real, Real, bool) {
    let fp = &sim.particles;
    let (mut dv, mut drho, mut on_lattice) = (0.0, 0.0, true);
    for a in 0..sim.len() {
        dv = Real::max(dv, (fp.vel[a] - u).length());
        drho = Real::max(drho, (fp.rho[a] / 1000.0 - 1.0).abs());
        let back = fp.pos[a] - u * sim.time;
        for i in 0..V::DIM {
            let s = (back.axis(i) / dx - 0.5).rem_euclid(l / dx);
            let off = (s - s.round()).abs() * dx;
            on_lattice &= off < tol;
        }
    }
    (dv, drho, on_lattice)
}

fn no_gravity<V: Vector>(params: PhysicsParams<V>) -> PhysicsParams<V> {
    PhysicsParams {
        body_force: BodyForce {
            gravity: V::ZERO,
            central: None,
        },
        ..params
    }
}

/// A block of `n` points along each axis at dx = 0.01 m moving at `u` in a domain periodic along
/// every axis, run to `end` \[s\]: whether it stayed uniform ([`uniformity`]).
fn uniform_block<V: Vector>(n: usize, u: V, params: PhysicsParams<V>, end: Real) {
    let dx = 0.01;
    let l = n as Real * dx;
    let mut settings = sample::settings(dx, V::ZERO, V::splat(l));
    settings.periodic = [true; 3];
    let fluids = vec![sample::water(20.0, 0.0, 0.0, 0.0)];
    let empty = BoundaryParticles::default();
    let mut sim =
        Simulation::new(fluids, block(n, dx, u), empty, no_gravity(params), settings).unwrap();
    assert!(sim.halo_len() > 0);
    while sim.time < end {
        sim.step().unwrap();
    }
    let (dv, drho, on_lattice) = uniformity(&sim, u, dx, l, 1e-9);
    let d = V::DIM;
    eprintln!(
        "{d}D: |dv| {dv:e}, |dρ/ρ0| {drho:e}, builds {}",
        sim.neighbour_builds
    );
    assert!(
        dv < 1e-9 && drho < 1e-12 && on_lattice,
        "{d}D: |dv| {dv:e}, |dρ/ρ0| {drho:e}, on the lattice {on_lattice}"
    );
    assert!(sim.neighbour_builds > 1, "never sorted again");
}

#[test]
fn a_periodic_block_in_uniform_motion_stays_uniform_in_2d_and_3d() {
    // 2D: 20 × 20, every particle crosses the x seam twice and the y seam once in 0.1 s.
    uniform_block(20, Vec2::new(4.0, 2.0), sample::params(0.01), 0.1);
    // 3D: 8³ along a diagonal.
    uniform_block(8, Vec3::new(2.0, -1.0, 1.5), sample::params_3d(0.01), 0.05);
}

/// A layer of `rows` × `columns` water particles at the hydrostatic density on a floor, all moving
/// at `u`, in a domain periodic along x.
fn layer(dx: Real, columns: i32, rows: i32, u: Vec2) -> Simulation {
    let (l, depth) = (columns as Real * dx, rows as Real * dx);
    let mut p = FluidParticles::default();
    let c0 = 20.0;
    for j in 0..rows {
        for i in 0..columns {
            let x = Vec2::new((i as Real + 0.5) * dx, (j as Real + 0.5) * dx);
            // The Tait density of ρ g (depth − y).
            let gauge = 1000.0 * 9.81 * (depth - x.y);
            let rho = 1000.0 * (1.0 + 7.0 * gauge / (1000.0 * c0 * c0)).powf(1.0 / 7.0);
            p.push(x, u, rho, 1000.0 * dx * dx, 0);
        }
    }
    let mut settings = sample::settings(dx, Vec2::ZERO, Vec2::new(l, 2.0 * depth));
    settings.periodic = [true, false, false];
    let fluids = vec![sample::water(c0, 0.0, 0.0, 0.0)];
    Simulation::new(
        fluids,
        p,
        sample::floor(dx, 0..columns),
        sample::params(dx),
        settings,
    )
    .unwrap()
}

#[test]
fn a_periodic_run_restored_from_its_state_continues_bit_for_bit() {
    // Sliding along the floor at 2 m/s, so that particles cross the seam; a skin of h keeps the
    // lists over several steps, so the state is saved between sorts.
    let new = || {
        layer(0.01, 12, 6, Vec2::new(2.0, 0.0))
            .with_neighbour_skin(1.0)
            .unwrap()
    };
    let mut a = new();
    for _ in 0..40 {
        a.step().unwrap();
    }
    let saved = a.state();
    assert_eq!(saved.particles.pos.len(), a.len(), "halos saved");
    for _ in 0..60 {
        a.step().unwrap();
    }
    let mut b = new();
    b.restore(saved).unwrap();
    for _ in 0..60 {
        b.step().unwrap();
    }
    assert!(a.neighbour_builds > 2 && a.halo_len() > 0);
    assert_eq!(a.state(), b.state());
}

#[test]
fn water_on_a_floor_across_a_periodic_seam_stays_hydrostatic() {
    let (dx, columns, rows) = (0.01, 24, 12);
    let (l, depth) = (columns as Real * dx, rows as Real * dx);
    let mut sim = layer(dx, columns, rows, Vec2::ZERO);
    // The column settles onto the floor by about a millimetre in the first 50 ms and rings
    // acoustically after (period 4 d/c0 = 24 ms): the pressure is averaged over 0.2–0.4 s.
    let (mut late_fastest, mut sum, mut count): (Real, [Real; 2], usize) = (0.0, [0.0; 2], 0);
    let probes = [Vec2::new(0.0, 0.5 * depth), Vec2::new(0.5 * l, 0.5 * depth)];
    while sim.time < 0.4 {
        sim.step().unwrap();
        if sim.time >= 0.2 {
            for (s, &x) in sum.iter_mut().zip(&probes) {
                *s += sim.probe_gauge_pressure(x).unwrap();
            }
            count += 1;
            let v = (0..sim.len()).map(|a| sim.particles.vel[a].length());
            late_fastest = v.fold(late_fastest, Real::max);
        }
    }
    let expected = 1000.0 * 9.81 * 0.5 * depth;
    let [seam, middle] = sum.map(|s| s / count as Real);
    eprintln!(
        "mean p: seam {seam} Pa, middle {middle} Pa, ρgd/2 {expected} Pa; speed after 0.2 s {late_fastest} m/s"
    );
    // Every column is alike: the pressure at the seam is the pressure between, to round-off.
    assert!(
        (seam / middle - 1.0).abs() < 1e-9,
        "seam {seam} Pa, middle {middle} Pa"
    );
    assert!(
        (middle / expected - 1.0).abs() < 0.03,
        "mean p {middle} Pa against {expected}"
    );
    // At rest: well below the speed of a column falling a dx, √(2 g dx) = 0.44 m/s.
    assert!(
        late_fastest < 0.02,
        "largest speed after 0.2 s: {late_fastest} m/s"
    );
}
