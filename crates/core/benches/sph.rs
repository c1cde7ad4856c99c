//! Criterion benchmarks of the three hot parts of a step, on a block of water of about 21,000
//! particles (the size of `airwater bench dam-break`): the kernel, the neighbour search (sort by cell
//! and neighbour lists) and the two pair loops (continuity and momentum). `cargo bench -p
//! airwater-core`; the whole time loop is `airwater bench`.

use airwater_core::kernel::WendlandC2;
use airwater_core::math::{Real, Vec2};
use airwater_core::neighbours::{CellGrid, NeighbourLists};
use airwater_core::particles::{BoundaryParticles, FluidParticles};
use airwater_core::physics;
use airwater_core::{Simulation, sample};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

const DX: Real = 0.01;
const NX: usize = 150;
const NY: usize = 140;

/// A jittered square lattice of water, `NX × NY`, in a domain with room around it.
fn water_block() -> Simulation {
    let fluids = vec![sample::water(20.0, 0.0, 400.0, 400.0)];
    let mut p = FluidParticles::default();
    let mut rng = sample::Lcg(11);
    let mut rnd = || rng.next();
    for i in 0..NX {
        for j in 0..NY {
            let x = Vec2::new(0.1 + (i as Real + 0.5) * DX, 0.1 + (j as Real + 0.5) * DX)
                + 0.05 * DX * Vec2::new(rnd(), rnd());
            p.push(
                x,
                0.01 * Vec2::new(rnd(), rnd()),
                1000.0 * (1.0 + 0.001 * rnd()),
                1000.0 * DX * DX,
                0,
            );
        }
    }
    let params = sample::params(DX);
    let settings = sample::settings(DX, Vec2::ZERO, Vec2::new(1.8, 1.6));
    Simulation::new(fluids, p, BoundaryParticles::default(), params, settings).unwrap()
}

fn kernel(c: &mut Criterion) {
    let k = WendlandC2::new(1.6 * DX);
    let r: Vec<Real> = (0..1000)
        .map(|i| k.support() * i as Real / 1000.0)
        .collect();
    let mut g = c.benchmark_group("kernel");
    g.throughput(Throughput::Elements(r.len() as u64));
    g.bench_function("w", |b| {
        b.iter(|| r.iter().map(|&r| k.w(black_box(r))).sum::<Real>())
    });
    g.bench_function("grad_shape", |b| {
        b.iter(|| r.iter().map(|&r| k.grad_shape(black_box(r))).sum::<Real>())
    });
    g.finish();
}

fn neighbour_search(c: &mut Criterion) {
    let sim = water_block();
    let pos = sim.particles.pos.clone();
    let support = sim.kernel.support();
    let mut grid = CellGrid::new(Vec2::ZERO, Vec2::new(1.8, 1.6), support);
    let mut lists = NeighbourLists::default();
    grid.sort_fluid(&pos).unwrap();
    let mut g = c.benchmark_group("neighbours");
    g.throughput(Throughput::Elements(pos.len() as u64));
    g.bench_function("sort_by_cell", |b| {
        b.iter(|| grid.sort_fluid(black_box(&pos)).unwrap())
    });
    g.bench_function("lists", |b| {
        b.iter(|| lists.build(&grid, black_box(&pos), support))
    });
    g.finish();
}

fn pair_loops(c: &mut Criterion) {
    let sim = water_block();
    let n = sim.len();
    let speeds = sim.sound_speeds().to_vec();
    let mut drho = vec![0.0; n];
    let mut acc = vec![Vec2::ZERO; n];
    let mut g = c.benchmark_group("pair_loop");
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("continuity", |b| {
        b.iter(|| physics::continuity_pass(&sim.input(), &mut drho, 1e-5, DX))
    });
    g.bench_function("momentum", |b| {
        b.iter(|| physics::momentum_pass(&sim.input(), &speeds, &mut acc))
    });
    g.finish();
}

criterion_group!(benches, kernel, neighbour_search, pair_loops);
criterion_main!(benches);
