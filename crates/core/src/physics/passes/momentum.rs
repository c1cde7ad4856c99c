//! The momentum pass: `dv/dt` of every fluid particle, the fluid pairs' pressure, interface and
//! viscous terms ([`crate::physics::momentum`], [`crate::physics::viscosity`]), the boundary terms
//! ([`crate::physics::boundary_force`]) and the body force ([`crate::physics::body_force`]).

use crate::kernel::WendlandC2;
use crate::math::{Real, Vector};
use crate::neighbours::{CHUNK, CellGrid};
use crate::particles::{BoundaryParticles, FluidParticles};
use crate::physics::boundary_force::{BoundarySums, BoundaryTerms, FluidSide};
use crate::physics::fluid_constants::FluidConstants;
use crate::physics::lanes::{LaneOps, Lanes, for_lane_pairs, lanes};
use crate::physics::momentum;
use crate::physics::params::{MirrorFields, PassInput};
use crate::physics::viscosity::{self, ViscosityPairs};
use crate::physics::void_closure;
use rayon::prelude::*;
use wide::f64x2;

/// The fluid particles' fields a pair loop reads, all of the same length.
struct FluidView<'a, V: Vector> {
    pos: &'a [V],
    vel: &'a [V],
    rho: &'a [Real],
    p: &'a [Real],
    mass: &'a [Real],
    fluid: &'a [u16],
    vol: &'a [Real],
    c: &'a [Real],
}

impl<'a, V: Vector> FluidView<'a, V> {
    fn new(fp: &'a FluidParticles<V>, volume: &'a [Real], c: &'a [Real]) -> Self {
        let n = fp.len();
        Self {
            pos: &fp.pos[..n],
            vel: &fp.vel[..n],
            rho: &fp.rho[..n],
            p: &fp.p[..n],
            mass: &fp.mass[..n],
            fluid: &fp.fluid[..n],
            vol: &volume[..n],
            c: &c[..n],
        }
    }
}

/// The constants of the fluid–fluid momentum terms.
struct PairConstants<'a, V: Vector> {
    kernel: WendlandC2,
    /// α h \[m\].
    alpha_h: Real,
    /// 0.01 h² \[m²\].
    eta2: Real,
    /// Interface coefficient ε.
    eps: Real,
    /// Subtracted from every absolute pressure in the pressure term \[Pa\] ([`momentum::pressure_offset`]).
    p_offset: Real,
    /// A gas particle below `p_offset` takes the difference form ([`momentum::PressureReference`]).
    gas_difference: bool,
    fluids: &'a [FluidConstants<V>],
}

impl<V: Vector> PairConstants<'_, V> {
    /// Whether particle `a` (of `fluid`, absolute pressure `p_a`) takes the difference form
    /// `P_b − P_a` in its own pressure term.
    #[inline(always)]
    fn difference_form(&self, fluid: u16, p_a: Real) -> bool {
        self.gas_difference && p_a < self.p_offset && self.fluids[fluid as usize].gas
    }
}

/// The fluid–fluid loop of the momentum equation for particle `a` over its neighbours `list`:
/// `(Σ_b ρ_a m_b [(P_a + P_b)/(ρ_a ρ_b) + R_ab] r_ab grad_shape, Σ_b m_b Π_ab r_ab grad_shape)`;
/// times `−grad_scale`, the first over `ρ_a`, they make the fluid part of `dv_a/dt`. Two neighbours
/// per step, each term in its two-lane form ([`momentum::pressure_term_x2`],
/// [`momentum::interface_term_x2`], [`viscosity::pi_ab_x2`], [`WendlandC2::grad_shape_x2`]).
///
/// Not inlined on purpose: inlined into the pass's closure, the loop spilled registers and cost 2,990
/// instructions per particle against 2,096 as a function of its own (dam-break, callgrind).
#[inline(never)]
fn fluid_momentum<V: Vector, const SAME_FLUID_VISC: bool, const INTERFACE: bool>(
    f: &FluidView<V>,
    k: &PairConstants<V>,
    a: usize,
    list: &[u32],
) -> (V, V) {
    let n = f.pos.len();
    let (pos, vel, rho, p, mass, fluid, vol, c) = (
        f.pos,
        &f.vel[..n],
        &f.rho[..n],
        &f.p[..n],
        &f.mass[..n],
        &f.fluid[..n],
        &f.vol[..n],
        &f.c[..n],
    );
    let (kernel, f_a) = (k.kernel, fluid[a]);
    let (xa, va) = (V::X2::splat(pos[a]), V::X2::splat(vel[a]));
    // The pressure the pressure term sees: relative to the reference ([`momentum::pressure_offset`]).
    // In the difference form `P_b − P_a`, `a`'s own pressure enters with the other sign.
    let pfa = f64x2::splat(if k.difference_form(f_a, p[a]) {
        k.p_offset - p[a]
    } else {
        p[a] - k.p_offset
    });
    let offset = f64x2::splat(k.p_offset);
    let (ca, rhoa) = (f64x2::splat(c[a]), f64x2::splat(rho[a]));
    let half = f64x2::splat(0.5);
    let (alpha_h, eta2) = (f64x2::splat(k.alpha_h), f64x2::splat(k.eta2));
    let eps = f64x2::splat(k.eps);
    let pga = f64x2::splat(p[a] - k.fluids[f_a as usize].p_bg);
    let (mut sp, mut sv) = (V::X2::ZERO, V::X2::ZERO);
    for_lane_pairs!(list, a, |b0, b1| {
        let r = xa - V::X2::gather(pos, b0, b1);
        let dv = va - V::X2::gather(vel, b0, b1);
        let vb = lanes!(b0, b1, |b| vol[b]);
        let r2 = r.dot(r);
        let w = kernel.grad_shape_x2(r2.sqrt());
        let pfb = lanes!(b0, b1, |b| p[b]) - offset;
        let mut bracket = momentum::pressure_term_x2(pfa, pfb, vb);
        if INTERFACE {
            let other = lanes!(b0, b1, |b| (f_a != fluid[b]) as u8 as Real);
            let pgb = lanes!(b0, b1, |b| p[b] - k.fluids[fluid[b] as usize].p_bg);
            bracket += other * momentum::interface_term_x2(eps, pga, pgb, vb);
        }
        let c_mean = half * (ca + lanes!(b0, b1, |b| c[b]));
        let rho_mean = half * (rhoa + lanes!(b0, b1, |b| rho[b]));
        let pi = viscosity::pi_ab_x2(alpha_h, dv.dot(r), r2, eta2, c_mean, rho_mean);
        let mut mpi = lanes!(b0, b1, |b| mass[b]) * pi;
        if SAME_FLUID_VISC {
            mpi *= lanes!(b0, b1, |b| (f_a == fluid[b]) as u8 as Real);
        }
        let bw = bracket * w;
        let vw = mpi * w;
        sp = sp.add_scaled(bw, r);
        sv = sv.add_scaled(vw, r);
    });
    (sp.reduce(), sv.reduce())
}

/// Momentum pass: writes `dv/dt` of every fluid particle from the current positions, densities,
/// pressures (`particles.p`), sound speeds `c` and velocities.
pub fn momentum_pass<V: Vector>(input: &PassInput<V>, c: &[Real], acc: &mut [V]) {
    let same_fluid_visc = input.params.viscosity_pairs == ViscosityPairs::SameFluid;
    // One fluid has no interface: its pairs would all add exactly zero.
    let interface = input.params.epsilon != 0.0 && input.fluids.len() > 1;
    match (same_fluid_visc, interface) {
        (false, false) => momentum_impl::<V, false, false>(input, c, acc),
        (false, true) => momentum_impl::<V, false, true>(input, c, acc),
        (true, false) => momentum_impl::<V, true, false>(input, c, acc),
        (true, true) => momentum_impl::<V, true, true>(input, c, acc),
    }
}

fn momentum_impl<V: Vector, const SAME_FLUID_VISC: bool, const INTERFACE: bool>(
    input: &PassInput<V>,
    c: &[Real],
    acc: &mut [V],
) {
    let PassInput {
        kernel,
        grid,
        particles: fp,
        volume,
        neighbours,
        boundary: bp,
        params,
        fluids,
        mirror,
    } = *input;
    let h = kernel.h;
    let grad_scale = kernel.grad_scale();
    let body_force = params.body_force;
    let view = FluidView::new(fp, volume, c);
    let (pos, rho, p, mass, fluid) = (view.pos, view.rho, view.p, view.mass, view.fluid);
    let reference = params.pressure_reference;
    let pair = PairConstants {
        kernel,
        alpha_h: params.alpha * h,
        eta2: 0.01 * h * h,
        eps: params.epsilon,
        p_offset: momentum::pressure_offset(
            reference,
            params.tension_margin,
            params.wall_pressure,
            fluids,
            p,
            fluid,
        ),
        gas_difference: reference.gas_difference(),
        fluids,
    };
    let terms = BoundaryTerms::new(kernel, params);
    let closure = VoidClosure {
        coefficient: params.void_closure,
        p_ref: pair.p_offset,
        band_volume: params.boundary_volume_band(),
        at_wall2: (void_closure::AT_WALL * h).powi(2),
    };
    let closing = closure.coefficient > 0.0 && closure.p_ref > 0.0 && fluids.iter().any(|f| f.gas);
    acc.par_chunks_mut(CHUNK)
        .zip(neighbours.chunks().par_iter())
        .enumerate()
        .for_each(|(ci, (acc_chunk, list))| {
            for (i, acc_a) in acc_chunk.iter_mut().enumerate() {
                let a = ci * CHUNK + i;
                let (x_a, rho_a) = (pos[a], rho[a]);
                let (sum_p, sum_v) =
                    fluid_momentum::<V, SAME_FLUID_VISC, INTERFACE>(&view, &pair, a, list.of(i));
                let sum = (sum_p / rho_a + sum_v) * -grad_scale;
                let g_a = body_force.at(x_a);
                // The band's terms take pressures less the reference pressure ([`momentum`]).
                let side = FluidSide {
                    p_pos: p[a].max(0.0),
                    rho: rho_a,
                    g: g_a,
                    offset2: 2.0 * pair.p_offset,
                    difference: pair.difference_form(fluid[a], p[a]),
                    visc: terms.viscosity(view.c[a], rho_a, fluids[fluid[a] as usize].gas),
                    vel: view.vel[a],
                };
                let cell = grid.fluid_cell[a];
                let wall = boundary_sums(&terms, grid, bp, mirror, cell, x_a, &side);
                let strength = terms.strength(&fluids[fluid[a] as usize], mass[a], rho_a);
                *acc_a = wall.add_to(sum, &strength) + g_a;
                if closing {
                    *acc_a += closure.acc(&view, fluids, &kernel, (grid, bp), a, list.of(i));
                }
            }
        });
}

/// The constants of the void closure ([`void_closure`]).
struct VoidClosure {
    coefficient: Real,
    /// The reference pressure \[Pa\].
    p_ref: Real,
    /// The band's volume per boundary particle (0 without the band).
    band_volume: Real,
    /// The squared distance from a boundary particle within which a particle is at the wall.
    at_wall2: Real,
}

impl VoidClosure {
    /// The closure's `dv_a/dt` of particle `a` over its fluid neighbours `list` and the band near
    /// it: zero unless a gas particle is in its support and the support is not full.
    fn acc<V: Vector>(
        &self,
        f: &FluidView<V>,
        fluids: &[FluidConstants<V>],
        kernel: &WendlandC2,
        (grid, bp): (&CellGrid<V>, &BoundaryParticles<V>),
        a: usize,
        list: &[u32],
    ) -> V {
        // Most particles (the water's bulk) list no gas particle at all: a cheap look first.
        if !list
            .iter()
            .any(|&b| fluids[f.fluid[b as usize] as usize].gas)
        {
            return V::ZERO;
        }
        let x_a = f.pos[a];
        let support2 = kernel.support() * kernel.support();
        // The list holds `a` itself (`r = 0`: its `V_a W(0)` in the sum, nothing in the gradient).
        let (mut sum, mut grad, mut gas) = (0.0, V::ZERO, false);
        for &b in list {
            let b = b as usize;
            let r = x_a - f.pos[b];
            let r2 = r.length_squared();
            if r2 < support2 {
                let d = r2.sqrt();
                sum += f.vol[b] * kernel.w(d);
                grad += r * (f.vol[b] * kernel.dw_dr_over_r(d));
                gas |= fluids[f.fluid[b] as usize].gas;
            }
        }
        if !gas || void_closure::emptiness(sum) == 0.0 {
            return V::ZERO;
        }
        if self.band_volume == 0.0 {
            return grad * void_closure::factor(self.coefficient, sum, self.p_ref, f.rho[a]);
        }
        let (cell, mut band) = (grid.fluid_cell[a], V::ZERO);
        super::for_boundary_neighbours(grid, bp, cell, x_a, support2, |_, r, r2| {
            let d = r2.sqrt();
            sum += self.band_volume * kernel.w(d);
            band += r * (self.band_volume * kernel.dw_dr_over_r(d));
        });
        let push =
            (grad + band) * void_closure::factor(self.coefficient, sum, self.p_ref, f.rho[a]);
        // Not towards the band as a whole, and not into a wall the particle is at.
        let mut push = void_closure::off_the_wall(push, -band);
        super::for_boundary_neighbours(grid, bp, cell, x_a, self.at_wall2, |k, _, _| {
            push = void_closure::off_the_wall(push, bp.normal[k]);
        });
        push
    }
}

/// The boundary terms of the fluid particle at `x_a` in cell `cell` over the boundary particles
/// near it, summed ([`BoundarySums`]).
#[inline(always)]
fn boundary_sums<V: Vector>(
    terms: &BoundaryTerms,
    grid: &CellGrid<V>,
    bp: &BoundaryParticles<V>,
    mirror: &MirrorFields<V>,
    cell: u32,
    x_a: V,
    side: &FluidSide<V>,
) -> BoundarySums<V> {
    let mut sums = BoundarySums::default();
    super::for_boundary_neighbours(grid, bp, cell, x_a, terms.support2, |k, r_ak, r2| {
        sums.add(&terms.pair(mirror, k, r_ak, r2, side, bp.vel[k]), r_ak);
    });
    sums
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fluid::Eos;
    use crate::math::Vec2;
    use crate::math::uniform;
    use crate::physics::fluid_constants::test_constants as constants;

    /// The two-lane fluid loop of the momentum equation is the scalar formula of the module docs,
    /// for odd and even neighbour counts, two fluids, with and without the interface term and with
    /// viscosity between all pairs or same-fluid pairs only, with the sum form and with a gas
    /// particle below the reference in the difference form: agreement to round-off.
    #[test]
    fn two_lane_momentum_loop_is_the_scalar_formula() {
        let fluids: Vec<FluidConstants> = [(1000.0, 0.0), (1.2, 101_325.0)]
            .iter()
            .map(|&(rho0, p_bg)| {
                let eos = if p_bg > 0.0 {
                    Eos::Adiabatic {
                        p_ref: p_bg,
                        gamma: 1.4,
                    }
                } else {
                    Eos::Tait {
                        c0: 20.0,
                        gamma: 7.0,
                    }
                };
                constants(rho0, eos, p_bg)
            })
            .collect();
        let mut rnd = uniform(3);
        let n = 40;
        let h = 0.016;
        let pos: Vec<Vec2> = (0..n).map(|_| Vec2::new(rnd(), rnd()) * 0.02).collect();
        let vel: Vec<Vec2> = (0..n).map(|_| Vec2::new(rnd(), rnd()) - 0.5).collect();
        let fluid: Vec<u16> = (0..n).map(|i| (i % 3 == 0) as u16).collect();
        let rho: Vec<Real> = (0..n)
            .map(|i| [1000.0, 1.2][fluid[i] as usize] * (1.0 + 0.01 * rnd()))
            .collect();
        let p: Vec<Real> = (0..n).map(|_| 1e5 * rnd()).collect();
        let mass: Vec<Real> = (0..n).map(|i| rho[i] * 1e-4).collect();
        let vol: Vec<Real> = (0..n).map(|i| mass[i] / rho[i]).collect();
        let c: Vec<Real> = (0..n).map(|_| 20.0 + rnd()).collect();
        let view = FluidView {
            pos: &pos,
            vel: &vel,
            rho: &rho,
            p: &p,
            mass: &mass,
            fluid: &fluid,
            vol: &vol,
            c: &c,
        };
        // Particle 0 is of the gas: in tension against the offset 2e5 Pa, not against 3,000 Pa.
        let a = 0;
        for (gas_difference, offset) in [(false, 3_000.0), (true, 3_000.0), (true, 2e5)] {
            let pair = PairConstants {
                kernel: WendlandC2::new(h),
                alpha_h: 0.05 * h,
                eta2: 0.01 * h * h,
                eps: 0.3,
                p_offset: offset,
                gas_difference,
                fluids: &fluids,
            };
            let p_own = if gas_difference && p[a] < offset {
                offset - p[a]
            } else {
                p[a] - offset
            };
            for count in [0, 1, 2, 7, 24, 39] {
                let list: Vec<u32> = (1..=count as u32).collect();
                for (same, interface) in
                    [(false, false), (false, true), (true, false), (true, true)]
                {
                    let got = match (same, interface) {
                        (false, false) => {
                            fluid_momentum::<Vec2, false, false>(&view, &pair, a, &list)
                        }
                        (false, true) => {
                            fluid_momentum::<Vec2, false, true>(&view, &pair, a, &list)
                        }
                        (true, false) => {
                            fluid_momentum::<Vec2, true, false>(&view, &pair, a, &list)
                        }
                        (true, true) => fluid_momentum::<Vec2, true, true>(&view, &pair, a, &list),
                    };
                    let (mut sp, mut sv) = (Vec2::ZERO, Vec2::ZERO);
                    let (mut scale_p, mut scale_v) = (0.0, 0.0);
                    for &b in &list {
                        let b = b as usize;
                        let r = pos[a] - pos[b];
                        let w = pair.kernel.grad_shape(r.length());
                        let mut bracket = (p_own + p[b] - offset) * vol[b];
                        if interface && fluid[a] != fluid[b] {
                            let pg = |i: usize| (p[i] - fluids[fluid[i] as usize].p_bg).abs();
                            bracket += 0.3 * (pg(a) + pg(b)) * vol[b];
                        }
                        sp += bracket * w * r;
                        scale_p += (bracket * w).abs() * r.length();
                        if !same || fluid[a] == fluid[b] {
                            let vr = (vel[a] - vel[b]).dot(r).min(0.0);
                            let pi = -0.05 * h * 0.5 * (c[a] + c[b]) * vr
                                / (0.5 * (rho[a] + rho[b]) * (r.length_squared() + 0.01 * h * h));
                            sv += mass[b] * pi * w * r;
                            scale_v += (mass[b] * pi * w).abs() * r.length();
                        }
                    }
                    let tol = |scale: Real| 1e-13 * (scale + 1e-300);
                    assert!(
                        (got.0 - sp).length() <= tol(scale_p),
                        "pressure sum, {count} neighbours, {same} {interface}: {:?} vs {sp:?}",
                        got.0
                    );
                    assert!(
                        (got.1 - sv).length() <= tol(scale_v),
                        "viscous sum, {count} neighbours, {same} {interface}: {:?} vs {sv:?}",
                        got.1
                    );
                }
            }
        }
    }
}
