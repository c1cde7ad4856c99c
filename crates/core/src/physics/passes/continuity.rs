//! The continuity pass: `dρ/dt` of every fluid particle ([`crate::physics::continuity`]) and the count of
//! boundary-line crossings over the last drift.

use crate::kernel::WendlandC2;
use crate::math::{Real, Vector};
use crate::neighbours::CHUNK;
use crate::particles::BoundaryParticles;
use crate::physics::continuity;
use crate::physics::fluid_constants::FluidConstants;
use crate::physics::lanes::{LaneOps, Lanes, for_lane_pairs, lanes};
use crate::physics::params::PassInput;
use rayon::prelude::*;
use wide::f64x2;

/// Continuity pass: writes `dρ/dt` of every fluid particle at the current positions and velocities.
/// Also counts boundary-line crossings over the last drift of length `dt` (positions were
/// `x − dt v` before it); `spacing` is the boundary-particle spacing.
pub fn continuity_pass<V: Vector>(
    input: &PassInput<V>,
    drho: &mut [Real],
    dt: Real,
    spacing: Real,
) -> u64 {
    let PassInput {
        kernel,
        grid,
        particles: fp,
        boundary: bp,
        params,
        mirror,
        ..
    } = *input;
    let support2 = kernel.support() * kernel.support();
    let vol_k = params.boundary_volume;
    let mirror_factor = continuity::mirror_factor(params.wall_pressure);
    let continued = params.wall_pressure && params.wall_velocity_gradient;
    let half = 0.5 * spacing;
    let grad_scale = kernel.grad_scale();
    let n = fp.len();
    let (pos, vel, vol) = (&fp.pos[..n], &fp.vel[..n], &input.volume[..n]);
    let diffusing = params.density_diffusion > 0.0;
    // With one fluid the diffusion needs no fluid test per pair (−4.1 % of the bench's instructions).
    let mixed = input.fluids.len() > 1;
    let (rho, fluid) = (&fp.rho[..n], &fp.fluid[..n]);
    let fields = DensityView {
        pos,
        vel,
        vol,
        rho,
        fluid,
    };
    drho.par_chunks_mut(CHUNK)
        .zip(input.neighbours.chunks().par_iter())
        .enumerate()
        .map(|(ci, (drho_chunk, list))| {
            let mut chunk_crossings = 0;
            for (i, drho_a) in drho_chunk.iter_mut().enumerate() {
                let a = ci * CHUNK + i;
                let x_a = pos[a];
                let v_a = vel[a];
                let cell = grid.fluid_cell[a];
                let consts = &input.fluids[fluid[a] as usize];
                let list = list.of(i);
                let [fluid_div, diffusion] = match (diffusing, mixed) {
                    (true, true) => {
                        fluid_density_rate::<V, true, true>(kernel, a, list, &fields, consts)
                    }
                    (true, false) => {
                        fluid_density_rate::<V, true, false>(kernel, a, list, &fields, consts)
                    }
                    (false, _) => {
                        fluid_density_rate::<V, false, false>(kernel, a, list, &fields, consts)
                    }
                };
                let mut div = grad_scale * fluid_div;
                let mut crossings = 0;
                let x_old = x_a - v_a * dt;
                // `a`'s velocity gradient, to continue its velocity into the band's images (a
                // liquid's only: see `PhysicsParams::wall_velocity_gradient`).
                let gradient = (continued && !consts.gas && grid.boundary_near(cell))
                    .then(|| own_fluid_gradient(kernel, a, list, &fields))
                    .flatten();
                super::for_boundary_neighbours(grid, bp, cell, x_a, support2, |k, r_ak, r2| {
                    let grad = r_ak * kernel.dw_dr_over_r(r2.sqrt());
                    let (v_k, watch, to_mirror) = (bp.vel[k], bp.watch[k], bp.mirror[k]);
                    // The image's interpolated velocity, where it has one, else `a`'s continued.
                    let image_v = if let Some((_, v_m, _)) = mirror.image(k) {
                        Some(v_m)
                    } else {
                        gradient.filter(|_| to_mirror != V::ZERO).map(|g| {
                            let u = to_mirror.normalize();
                            continuity::continued_image_velocity(v_a, &g, to_mirror - r_ak, u, v_k)
                        })
                    };
                    div += continuity::boundary_term(vol_k, mirror_factor, v_a, v_k, image_v, grad);
                    if watch && crosses(bp, k, x_old, r_ak, dt, half) {
                        crossings += 1;
                    }
                });
                // The diffusion sum times `−2 δ h c0 · grad_scale` is `D_a` ([`continuity`]).
                *drho_a = fp.rho[a] * div - consts.diffusion * grad_scale * diffusion;
                chunk_crossings += crossings;
            }
            chunk_crossings
        })
        .sum()
}

/// Whether a fluid particle now at `bp.pos[k] + r_ak`, at `x_old` before the last drift of length
/// `dt`, crossed the line through boundary particle `k` within half a spacing (`half`) of it.
#[inline]
fn crosses<V: Vector>(
    bp: &BoundaryParticles<V>,
    k: usize,
    x_old: V,
    r_ak: V,
    dt: Real,
    half: Real,
) -> bool {
    let n = bp.normal[k];
    let old = (x_old - (bp.pos[k] - bp.vel[k] * dt)).dot(n);
    let new = r_ak.dot(n);
    (old > 0.0) != (new > 0.0) && n.cross_length(r_ak) <= half
}

/// The first (fluid particle, boundary particle) pair, in particle order, that the crossing count of
/// [`continuity_pass`] counted over the last drift of length `dt`: the same test, serially. Only
/// called to explain a failure.
pub fn first_crossing<V: Vector>(
    input: &PassInput<V>,
    dt: Real,
    spacing: Real,
) -> Option<(usize, usize)> {
    let PassInput {
        kernel,
        grid,
        particles: fp,
        boundary: bp,
        ..
    } = *input;
    let support2 = kernel.support() * kernel.support();
    let half = 0.5 * spacing;
    (0..input.neighbours.len()).find_map(|a| {
        let x_a = fp.pos[a];
        let x_old = x_a - fp.vel[a] * dt;
        // The rows of the particle's cell, as the pass takes them.
        let cell = grid.fluid_cell[a];
        grid.boundary_rows(cell).into_iter().find_map(|range| {
            grid.boundary_order[range].iter().find_map(|&k| {
                let k = k as usize;
                let r_ak = x_a - bp.pos[k];
                (r_ak.length_squared() < support2
                    && bp.watch[k]
                    && crosses(bp, k, x_old, r_ak, dt, half))
                .then_some((a, k))
            })
        })
    })
}

/// The renormalised velocity gradient of particle `a` over the neighbours of its own fluid in
/// `list` within the support ([`continuity::renormalised_gradient`]); `None` where their moment
/// matrix is nearly singular. Scalar: only the particles near a boundary take it.
fn own_fluid_gradient<V: Vector>(
    kernel: WendlandC2,
    a: usize,
    list: &[u32],
    f: &DensityView<V>,
) -> Option<continuity::Matrix> {
    let (x_a, v_a, fluid_a) = (f.pos[a], f.vel[a], f.fluid[a]);
    let support2 = kernel.support() * kernel.support();
    let (mut sum_v, mut sum_x) = ([[0.0; 3]; 3], [[0.0; 3]; 3]);
    for &b in list {
        let b = b as usize;
        let r_ab = x_a - f.pos[b];
        let r2 = r_ab.length_squared();
        if b == a || f.fluid[b] != fluid_a || r2 >= support2 {
            continue;
        }
        let vol_grad = r_ab * (f.vol[b] * kernel.dw_dr_over_r(r2.sqrt()));
        continuity::add_gradient_pair(&mut sum_v, &mut sum_x, f.vel[b] - v_a, r_ab, vol_grad);
    }
    continuity::renormalised_gradient(&sum_v, &sum_x, V::DIM)
}

/// The fluid particles' fields the continuity pass reads, all of the same length.
struct DensityView<'a, V: Vector> {
    pos: &'a [V],
    vel: &'a [V],
    vol: &'a [Real],
    rho: &'a [Real],
    fluid: &'a [u16],
}

/// Over the fluid neighbours `list` of particle `a`, over `grad_scale`: `[Σ_b V_b (v_a − v_b)·r_ab
/// grad_shape(r_ab), the density diffusion sum]` — the first is its `dρ/dt / ρ_a` from the fluid
/// ([`continuity::divergence_term_x2`]), the second [`continuity::fluid_diffusion`] when `DIFFUSE`
/// (else 0; [`continuity::diffusion_term_x2`]), in the same loop (one square root per pair for
/// both). Not inlined, like the momentum pass's fluid loop.
#[inline(never)]
fn fluid_density_rate<V: Vector, const DIFFUSE: bool, const MIXED: bool>(
    kernel: WendlandC2,
    a: usize,
    list: &[u32],
    f: &DensityView<V>,
    consts: &FluidConstants<V>,
) -> [Real; 2] {
    let n = f.pos.len();
    let (pos, vel, vol, rho, fluid) = (f.pos, &f.vel[..n], &f.vol[..n], &f.rho[..n], &f.fluid[..n]);
    let (rho_a, f_a) = (rho[a], fluid[a]);
    // Two neighbours per step (`for_lane_pairs!`; `a` itself is its own fluid with no density jump).
    let (xa, va) = (V::X2::splat(pos[a]), V::X2::splat(vel[a]));
    let (g, rhoa) = (
        V::X2::splat(consts.hydrostatic_gradient),
        f64x2::splat(rho_a),
    );
    let (mut div, mut diff) = (f64x2::ZERO, f64x2::ZERO);
    for_lane_pairs!(list, a, |b0, b1| {
        let r = xa - V::X2::gather(pos, b0, b1);
        let dv = va - V::X2::gather(vel, b0, b1);
        let w = lanes!(b0, b1, |b| vol[b]) * kernel.grad_shape_x2(r.dot(r).sqrt());
        div += continuity::divergence_term_x2(w, dv, r);
        if DIFFUSE {
            let jump = continuity::diffusion_term_x2(w, rhoa, lanes!(b0, b1, |b| rho[b]), g, r);
            if MIXED {
                // Same-fluid pairs only.
                diff += lanes!(b0, b1, |b| (fluid[b] == f_a) as u8 as Real) * jump;
            } else {
                // One fluid: every pair is of the same fluid.
                diff += jump;
            }
        }
    });
    let (div, diff) = (div.to_array(), diff.to_array());
    [div[0] + div[1], diff[0] + diff[1]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fluid::Eos;
    use crate::math::Vec2;
    use crate::math::uniform;
    use crate::physics::fluid_constants::test_constants as constants;

    /// The fused two-lane continuity loop is the scalar divergence and the scalar diffusion sum
    /// ([`continuity::fluid_diffusion`]), for odd and even neighbour counts and two fluids: agreement
    /// to round-off; without diffusion its second sum is exactly 0.
    #[test]
    fn two_lane_continuity_loop_is_the_scalar_formula() {
        let mut rnd = uniform(7);
        let n = 40;
        let kernel = WendlandC2::new(0.016);
        let pos: Vec<Vec2> = (0..n).map(|_| Vec2::new(rnd(), rnd()) * 0.02).collect();
        let vel: Vec<Vec2> = (0..n).map(|_| Vec2::new(rnd(), rnd()) - 0.5).collect();
        let fluid: Vec<u16> = (0..n).map(|i| (i % 3 == 0) as u16).collect();
        let rho: Vec<Real> = (0..n)
            .map(|i| [1000.0, 1.2][fluid[i] as usize] * (1.0 + 0.01 * rnd()))
            .collect();
        let vol: Vec<Real> = (0..n).map(|_| 1e-4 * (1.0 + 0.1 * rnd())).collect();
        let view = DensityView {
            pos: &pos,
            vel: &vel,
            vol: &vol,
            rho: &rho,
            fluid: &fluid,
        };
        let water = Eos::Tait {
            c0: 20.0,
            gamma: 7.0,
        };
        let consts = FluidConstants {
            diffusion: 1.0,
            hydrostatic_gradient: Vec2::new(0.3, -24.5),
            ..constants(1000.0, water, 0.0)
        };
        for a in [1, 3] {
            for count in [0, 1, 2, 7, 24, 39] {
                let list: Vec<u32> = (0..count as u32).filter(|&b| b as usize != a).collect();
                let div: Real = list
                    .iter()
                    .map(|&b| {
                        let r = pos[a] - pos[b as usize];
                        continuity::divergence_term(
                            vol[b as usize],
                            vel[a] - vel[b as usize],
                            r * kernel.grad_shape(r.length()),
                        )
                    })
                    .sum();
                let diff = continuity::fluid_diffusion(
                    kernel,
                    a,
                    &list,
                    consts.hydrostatic_gradient,
                    (&pos, &rho, &vol, &fluid),
                );
                let [d1, f1] =
                    fluid_density_rate::<Vec2, true, true>(kernel, a, &list, &view, &consts);
                let [d0, f0] =
                    fluid_density_rate::<Vec2, false, false>(kernel, a, &list, &view, &consts);
                // Over the neighbours of a's own fluid only, the one-fluid loop is the same sum.
                let own: Vec<u32> = list
                    .iter()
                    .copied()
                    .filter(|&b| fluid[b as usize] == fluid[a])
                    .collect();
                let [_, fm] =
                    fluid_density_rate::<Vec2, true, true>(kernel, a, &own, &view, &consts);
                let [_, f1s] =
                    fluid_density_rate::<Vec2, true, false>(kernel, a, &own, &view, &consts);
                assert_eq!(fm, f1s, "{a} {count}");
                let close = |x: Real, y: Real| (x - y).abs() <= 1e-12 * (1.0 + y.abs());
                assert!(
                    close(d1, div) && close(d0, div),
                    "{a} {count}: {d1} {d0} {div}"
                );
                assert!(close(f1, diff), "{a} {count}: {f1} vs {diff}");
                assert_eq!(f0, 0.0);
            }
        }
    }
}
