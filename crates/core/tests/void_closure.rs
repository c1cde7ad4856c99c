//! The void closure: a hole of 16 particles in air at the atmosphere, beside water, closes within
//! 2 ms with it (the absolute pressure pushes the air in, as it would without the
//! reference) and stays open without it, gaining a net momentum of under a tenth of its particles'
//! `Σ m |v|`; on a full lattice the accelerations are bit for bit those without it; air on a wall
//! band too thin to fill its support is not pushed into the wall.

use airwater_core::math::{Real, Vec2};
use airwater_core::particles::{BoundaryParticles, FluidParticles};
use airwater_core::physics::PhysicsParams;
use airwater_core::physics::body_force::BodyForce;
use airwater_core::{Simulation, sample};

const DX: Real = 0.01;
const N: usize = 24;
const P_ATM: Real = 101_325.0;

/// The 16 particles of the hole: air in the first four rows above the water, columns 10 to 13.
fn in_hole(i: usize, j: usize) -> bool {
    (10..14).contains(&i) && (12..16).contains(&j)
}

/// The sample's parameters without gravity, with the closure's coefficient `closure`.
fn without_gravity(closure: Real) -> PhysicsParams {
    PhysicsParams {
        body_force: BodyForce {
            gravity: Vec2::ZERO,
            central: None,
        },
        void_closure: closure,
        ..sample::params(DX)
    }
}

/// An `N × N` lattice periodic along x and y, at rest, without gravity: water in the rows below
/// `N/2`, air above; the hole's particles left out if `hole`.
fn block(closure: Real, hole: bool) -> Simulation {
    let fluids = vec![
        sample::water(20.0, P_ATM, 0.0, 4000.0),
        sample::air(P_ATM, P_ATM),
    ];
    let mut p = FluidParticles::default();
    for j in 0..N {
        for i in 0..N {
            if hole && in_hole(i, j) {
                continue;
            }
            let f = usize::from(j >= N / 2);
            let x = Vec2::new((i as Real + 0.5) * DX, (j as Real + 0.5) * DX);
            let m = fluids[f].rho0 * DX * DX;
            p.push(x, Vec2::ZERO, fluids[f].rho0, m, f as u16);
        }
    }
    let params = without_gravity(closure);
    let mut settings = sample::settings(DX, Vec2::ZERO, Vec2::splat(N as Real * DX));
    settings.periodic = [true, true, false];
    Simulation::new(fluids, p, BoundaryParticles::default(), params, settings).unwrap()
}

/// Grid points at dx/2 over the hole and a dx around it with no particle within dx.
fn void_points(sim: &Simulation) -> usize {
    let lo = Vec2::new(9.0, 11.0) * DX;
    let mut count = 0;
    for gy in 0..=12 {
        for gx in 0..=12 {
            let g = lo + Vec2::new(gx as Real, gy as Real) * (0.5 * DX);
            let near = sim.particles.pos[..sim.len()]
                .iter()
                .any(|x| (*x - g).length() < DX);
            count += usize::from(!near);
        }
    }
    count
}

fn run_for(mut sim: Simulation, t: Real) -> Simulation {
    while sim.time < t {
        sim.step().unwrap();
    }
    sim
}

#[test]
fn a_void_beside_the_air_closes_with_the_closure_and_stays_without() {
    let open = void_points(&block(1.0, true));
    assert!(open >= 5, "the hole starts with {open} void points");
    let closed = run_for(block(1.0, true), 2e-3);
    let with = void_points(&closed);
    let fp = &closed.particles;
    let (mut net, mut moved) = (Vec2::ZERO, 0.0);
    for i in 0..closed.len() {
        net += fp.vel[i] * fp.mass[i];
        moved += fp.mass[i] * fp.vel[i].length();
    }
    eprintln!("net momentum {net:?}, sum of |m v| {moved:e}");
    // Not a pair term, but the push about a closed void sums nearly to zero (∮ n dA = 0): 5.8 %.
    assert!(
        net.length() < 0.1 * moved,
        "net momentum {net:?} of {moved:e}"
    );
    let without = void_points(&run_for(block(0.0, true), 2e-3));
    eprintln!(
        "void points: {open} at the start; after 2 ms {with} with the closure, {without} without"
    );
    assert_eq!(with, 0, "the closure leaves {with} void points");
    assert_eq!(without, open, "without the closure the hole changes");
}

#[test]
fn a_full_lattice_feels_no_closure() {
    let acc = |closure| {
        let mut sim = block(closure, false);
        sim.step().unwrap();
        sim.particles.vel[..sim.len()].to_vec()
    };
    assert_eq!(acc(1.0), acc(0.0));
}

/// Air at rest at the atmosphere, 10 rows deep, between a floor of one row of boundary particles
/// (a support the band does not fill) and a lid of three, periodic along x, without gravity.
fn air_on_a_thin_floor(closure: Real) -> Simulation {
    let fluids = vec![sample::air(P_ATM, P_ATM)];
    let mut p = FluidParticles::default();
    for j in 0..10 {
        for i in 0..N {
            let x = Vec2::new((i as Real + 0.5) * DX, (j as Real + 0.5) * DX);
            p.push(x, Vec2::ZERO, fluids[0].rho0, fluids[0].rho0 * DX * DX, 0);
        }
    }
    let mut floor = BoundaryParticles::default();
    for i in 0..N {
        let k = floor.len();
        floor.push_wall(Vec2::new((i as Real + 0.5) * DX, -0.5 * DX), Vec2::Y, true);
        floor.set_mirror(k, Vec2::new(0.0, DX));
        for row in 0..3 {
            let depth = (row as Real + 0.5) * DX;
            let k = floor.len();
            let x = Vec2::new((i as Real + 0.5) * DX, 10.0 * DX + depth);
            floor.push_wall(x, -Vec2::Y, row == 0);
            floor.set_mirror(k, Vec2::new(0.0, -2.0 * depth));
        }
    }
    let params = without_gravity(closure);
    let mut settings = sample::settings(
        DX,
        Vec2::new(0.0, -3.0 * DX),
        Vec2::new(N as Real * DX, 13.0 * DX),
    );
    settings.periodic = [true, false, false];
    Simulation::new(fluids, p, floor, params, settings).unwrap()
}

#[test]
fn air_on_a_wall_band_that_does_not_fill_its_support_is_not_pushed_into_it() {
    let first_row_speed = |closure| {
        let mut sim = air_on_a_thin_floor(closure);
        for _ in 0..20 {
            sim.step().unwrap();
        }
        let fp = &sim.particles;
        (0..sim.len())
            .filter(|&i| fp.pos[i].y < DX)
            .map(|i| fp.vel[i].y)
            .fold(Real::INFINITY, Real::min)
    };
    let (with, without) = (first_row_speed(1.0), first_row_speed(0.0));
    eprintln!(
        "the first row's most downward speed after 20 steps: {with:e} with the closure, {without:e} without"
    );
    // Pushed along its whole support's gradient, the first row reached 271 m/s into the floor.
    assert!(
        (with - without).abs() < 1e-6,
        "{with:e} against {without:e}"
    );
}
