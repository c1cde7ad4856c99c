//! The force and density terms, one file per term, and the two neighbour passes that evaluate them.
//!
//! - [`continuity`]: `dρ/dt` (paper eq. 2.1), fluid and boundary neighbours.
//! - [`momentum`]: pressure and interface terms (paper eq. 2.2).
//! - [`viscosity`]: artificial viscosity Π_ab.
//! - [`boundary_force`]: Monaghan & Kajtar (2009) boundary force particles.
//! - [`body_force`]: gravity and the optional central force.
//!
//! The integrator needs `dρ/dt` at the new positions before it can evaluate the pressure there
//!, so there are two passes: [`continuity_pass`] and [`momentum_pass`]. Both are gather
//! loops: each particle sums over its neighbours in the fixed cell order and writes only its own entry,
//! so the result does not depend on the number of threads. Options are resolved by a `match` into
//! const-generic instances before the loop, never per pair.
//!
//! Cost per pair (ours, measured with `airwater bench`): the volume `V_b = m_b/ρ_b` is computed once
//! per particle (`PassInput::volume`), the momentum bracket is summed as `ρ_a m_b ×` itself and divided
//! by `ρ_a` once per particle, and the kernel's constant factor (`WendlandC2::grad_scale`) is applied
//! once per particle to the sum of `grad_shape` terms; so a fluid pair costs one square root and (in
//! the momentum pass) one division. A particle's own entry in the sums is exactly zero (`r_aa = 0`), so
//! the loops do not test `b != a`.

pub mod body_force;
pub mod boundary_force;
pub mod continuity;
pub mod momentum;
pub mod viscosity;

use crate::fluid::EosConstants;
use crate::kernel::WendlandC2;
use crate::math::{Real, Vector};
use crate::neighbours::{CHUNK, CellGrid, NeighbourLists};
use crate::particles::{BoundaryParticles, FluidParticles};
use body_force::BodyForce;
use rayon::prelude::*;
use viscosity::ViscosityPairs;
use wide::f64x2;

/// Parameters of the force terms, resolved from the case.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PhysicsParams {
    /// Artificial viscosity α.
    pub alpha: Real,
    /// The pairs α acts on.
    pub viscosity_pairs: ViscosityPairs,
    /// Interface coefficient ε.
    pub epsilon: Real,
    /// Gravity and other body forces.
    pub body_force: BodyForce,
    /// β: fluid spacing / boundary particle spacing.
    pub beta: Real,
    /// Volume of a boundary particle, `dx²/β` [m²].
    pub boundary_volume: Real,
    /// Mass of a boundary particle, `ρ_max dx²/β` [kg/m].
    pub boundary_mass: Real,
    /// Boundary particles also enter the pressure term (see [`boundary_force`]).
    pub wall_pressure: bool,
    /// Smoothing length of the boundary force's hard core [m] (its range is twice this); 0 for none.
    pub core_h: Real,
    /// The uniform pressure the pressure term (fluid pairs and the wall band) subtracts (see
    /// [`momentum`]); only with `wall_pressure`, which holds fluid in tension beside a wall.
    pub pressure_reference: momentum::PressureReference,
    /// The band's mirror images carry the fluid's pressure and velocity interpolated at their
    /// mirror points ([`mirror_pass`]), not those of the fluid particle that sees them; only with
    /// `wall_pressure`.
    pub wall_interpolation: bool,
    /// Density diffusion δ ([`continuity`]: Molteni & Colagrossi 2009 with the hydrostatic
    /// correction of Fourtakas et al. 2019, same-fluid pairs only); 0 for none.
    pub density_diffusion: Real,
}

/// Per-fluid constants the passes need.
#[derive(Clone, Copy, Debug)]
pub struct FluidConstants {
    /// EOS constants.
    pub eos: EosConstants,
    /// Background pressure [Pa].
    pub p_bg: Real,
    /// K/β [m²/s²].
    pub k_over_beta: Real,
    /// K_core/β [m²/s²].
    pub k_core_over_beta: Real,
    /// `2 δ h c0` of the density diffusion [m²/s] (0 without it).
    pub diffusion: Real,
    /// `ρ0 g / c0²` [kg/m⁴]: the hydrostatic density gradient the diffusion leaves alone.
    pub hydrostatic_gradient: Vector,
    /// An ideal gas (the adiabatic equation of state): the particles whose minimum or mean the
    /// reference pressures `"background-or-gas-minimum"` and `"-mean"` take.
    pub gas: bool,
}

/// Everything a pass reads.
pub struct PassInput<'a> {
    /// The kernel.
    pub kernel: WendlandC2,
    /// Force parameters.
    pub params: &'a PhysicsParams,
    /// Per fluid.
    pub fluids: &'a [FluidConstants],
    /// The cell grid, sorted at positions within half the lists' skin of the current ones (see
    /// [`crate::neighbours`]).
    pub grid: &'a CellGrid,
    /// Fluid particles (sorted by cell).
    pub particles: &'a FluidParticles,
    /// Volume `m/ρ` of every fluid particle at its current density [m²].
    pub volume: &'a [Real],
    /// The fluid neighbours of every fluid particle within the support plus the skin at the last
    /// sort: a superset of the current neighbours (the loops give the pairs beyond the support no
    /// term).
    pub neighbours: &'a NeighbourLists,
    /// Boundary particles.
    pub boundary: &'a BoundaryParticles,
    /// The fluid at each boundary particle's mirror image ([`mirror_pass`]).
    pub mirror: &'a MirrorFields,
}

/// The fluid's pressure and velocity at the mirror image of every boundary particle (see
/// [`mirror_pass`]); `p` is NaN where a particle has none (then the fluid particle's own are used).
#[derive(Clone, Debug, Default)]
pub struct MirrorFields {
    /// Absolute pressure at the mirror point [Pa].
    pub p: Vec<Real>,
    /// The mirror image's velocity: the fluid's at the mirror point, reflected across the line [m/s].
    pub v: Vec<Vector>,
    /// From the mirror point to the boundary particle [m].
    pub r: Vec<Vector>,
}

/// Interpolates the fluid's pressure and velocity at the mirror point `x_k + mirror(k)` of every
/// boundary particle `k` with a mirror (ours, after the fixed ghost particles of Marrone et al. 2011):
/// linear moving least squares, `f(m) = Σ_b V_b W(x_b − m) (c_0 + c·(x_b − m)) f_b` with the
/// coefficients that make it exact for linear fields; Shepard where the moments are singular; none
/// (NaN) where the kernel sum `Σ_b V_b W` is below 0.45, i.e. where the mirror point is not inside
/// the fluid (h = 1.6 dx, lattice: 0.74 at 0.5 dx inside a straight wall, 0.54 at (0.5, 0.5) dx in a
/// corner, 0.50 on the wall line, 0.27 at 0.5 dx outside — the side of a body facing a wall). The image's velocity is the
/// interpolated one with its component along the mirror direction reflected about the boundary's
/// velocity (free slip). Gather over each point's neighbours in fixed order: thread-independent.
pub fn mirror_pass(input: &PassInput, out: &mut MirrorFields) {
    let PassInput {
        kernel,
        grid,
        particles: fp,
        volume,
        boundary: bp,
        params,
        ..
    } = *input;
    let nb = bp.len();
    out.p.resize(nb, Real::NAN);
    out.v.resize(nb, Vector::ZERO);
    out.r.resize(nb, Vector::ZERO);
    if !(params.wall_pressure && params.wall_interpolation) {
        out.p.iter_mut().for_each(|p| *p = Real::NAN);
        return;
    }
    let support2 = kernel.support() * kernel.support();
    let inv_h = 1.0 / kernel.h;
    out.p
        .par_iter_mut()
        .zip(out.v.par_iter_mut())
        .zip(out.r.par_iter_mut())
        .enumerate()
        .for_each(|(k, ((p_k, v_k), r_k))| {
            let d = bp.mirror(k);
            *p_k = Real::NAN;
            *v_k = Vector::ZERO;
            *r_k = Vector::ZERO;
            if d == Vector::ZERO {
                return;
            }
            let m = bp.pos[k] + d;
            if grid.coords(m).is_none() {
                return;
            }
            // Moments in units of h: a[0] = Σ w, a[1] = Σ w ξ, a[2] = Σ w η, a[3] = Σ w ξ², ...
            let (mut a00, mut a01, mut a02, mut a11, mut a12, mut a22) =
                (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
            let mut fp_ = [0.0; 3];
            let mut fvx = [0.0; 3];
            let mut fvy = [0.0; 3];
            for range in grid.fluid_ranges(m) {
                for b in range {
                    let r = fp.pos[b] - m;
                    let r2 = r.length_squared();
                    if r2 >= support2 {
                        continue;
                    }
                    let w = volume[b] * kernel.w(r2.sqrt());
                    let (x, y) = (r.x * inv_h, r.y * inv_h);
                    a00 += w;
                    a01 += w * x;
                    a02 += w * y;
                    a11 += w * x * x;
                    a12 += w * x * y;
                    a22 += w * y * y;
                    let (pb, vb) = (fp.p[b], fp.vel[b]);
                    for (f, val) in [(&mut fp_, pb), (&mut fvx, vb.x), (&mut fvy, vb.y)] {
                        f[0] += w * val;
                        f[1] += w * x * val;
                        f[2] += w * y * val;
                    }
                }
            }
            if a00 < 0.45 {
                return;
            }
            // The first row of the inverse of the symmetric moment matrix (cofactors / det).
            let c0 = a11 * a22 - a12 * a12;
            let c1 = a02 * a12 - a01 * a22;
            let c2 = a01 * a12 - a02 * a11;
            let det = a00 * c0 + a01 * c1 + a02 * c2;
            let row = if det.abs() > 1e-6 * a00 * a00 * a00 {
                [c0 / det, c1 / det, c2 / det]
            } else {
                [1.0 / a00, 0.0, 0.0]
            };
            let dot = |f: &[Real; 3]| row[0] * f[0] + row[1] * f[1] + row[2] * f[2];
            let v = Vector::new(dot(&fvx), dot(&fvy));
            let u = d.normalize();
            *p_k = dot(&fp_);
            *v_k = v - (2.0 * (v - bp.vel[k]).dot(u)) * u;
            *r_k = -d;
        });
}

/// Continuity pass: writes `dρ/dt` of every fluid particle at the current positions and velocities.
/// Also counts boundary-line crossings over the last drift of length `dt` (positions were
/// `x − dt v` before it); `spacing` is the boundary-particle spacing.
pub fn continuity_pass(input: &PassInput, drho: &mut [Real], dt: Real, spacing: Real) -> u64 {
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
    // With the wall pressure model a boundary particle stands for the mirror image of the fluid
    // particle, moving at `2 v_k − v_a`: `v_a − v_mirror = 2 (v_a − v_k)`, the exact conjugate of the
    // wall pressure term (2 P_a) for a static wall.
    let vol_k = params.boundary_volume;
    let mirror_factor = if params.wall_pressure { 2.0 } else { 1.0 };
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
                        fluid_density_rate::<true, true>(kernel, a, list, &fields, consts)
                    }
                    (true, false) => {
                        fluid_density_rate::<true, false>(kernel, a, list, &fields, consts)
                    }
                    (false, _) => {
                        fluid_density_rate::<false, false>(kernel, a, list, &fields, consts)
                    }
                };
                let mut div = grad_scale * fluid_div;
                let mut crossings = 0;
                let x_old = x_a - dt * v_a;
                let near = grid.boundary_near(cell);
                for range in grid.boundary_rows(cell).into_iter().filter(|_| near) {
                    for &k in &grid.boundary_order[range] {
                        let k = k as usize;
                        let r_ak = x_a - bp.pos[k];
                        let r2 = r_ak.length_squared();
                        if r2 < support2 {
                            let grad = r_ak * kernel.dw_dr_over_r(r2.sqrt());
                            // The mirror image moves at `2 v_k − v_a` ([`mirror_pass`]: its own
                            // interpolated velocity).
                            div += if mirror.p[k].is_nan() {
                                continuity::divergence_term(
                                    mirror_factor * vol_k,
                                    v_a - bp.vel[k],
                                    grad,
                                )
                            } else {
                                continuity::divergence_term(vol_k, v_a - mirror.v[k], grad)
                            };
                            if bp.watch[k] && crosses(bp, k, x_old, r_ak, dt, half) {
                                crossings += 1;
                            }
                        }
                    }
                }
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
fn crosses(
    bp: &BoundaryParticles,
    k: usize,
    x_old: Vector,
    r_ak: Vector,
    dt: Real,
    half: Real,
) -> bool {
    let n = bp.normal[k];
    let old = (x_old - (bp.pos[k] - dt * bp.vel[k])).dot(n);
    let new = r_ak.dot(n);
    (old > 0.0) != (new > 0.0) && crate::math::cross(n, r_ak).abs() <= half
}

/// The first (fluid particle, boundary particle) pair, in particle order, that the crossing count of
/// [`continuity_pass`] counted over the last drift of length `dt`: the same test, serially. Only
/// called to explain a failure.
pub fn first_crossing(input: &PassInput, dt: Real, spacing: Real) -> Option<(usize, usize)> {
    let PassInput {
        kernel,
        grid,
        particles: fp,
        boundary: bp,
        ..
    } = *input;
    let support2 = kernel.support() * kernel.support();
    let half = 0.5 * spacing;
    (0..fp.len()).find_map(|a| {
        let x_a = fp.pos[a];
        let x_old = x_a - dt * fp.vel[a];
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

/// `f64x2` of an expression in `b` for the neighbours `b0` and `b1`.
macro_rules! lanes {
    ($b0:expr, $b1:expr, |$b:ident| $e:expr) => {
        f64x2::new([
            {
                let $b = $b0;
                $e
            },
            {
                let $b = $b1;
                $e
            },
        ])
    };
}

/// Runs `body` with `b0, b1` over the neighbours `list` of particle `a` two at a time, for the
/// two-lane loops; an odd last one is paired with `a` itself, whose terms are exactly zero
/// (`r_aa = 0`). A loop over the pairs, then the body once more for the odd one: chained as one
/// iterator the two cost an `Option` test per pair (6 % of all instructions), and as a closure
/// the sums left their registers (+50 %).
macro_rules! for_lane_pairs {
    ($list:expr, $a:expr, |$b0:ident, $b1:ident| $body:block) => {{
        let pairs = $list.chunks_exact(2);
        let last = pairs.remainder();
        for two in pairs {
            let ($b0, $b1) = (two[0] as usize, two[1] as usize);
            $body
        }
        if let [b] = *last {
            let ($b0, $b1) = (b as usize, $a);
            $body
        }
    }};
}

/// The fluid particles' fields the continuity pass reads, all of the same length.
struct DensityView<'a> {
    pos: &'a [Vector],
    vel: &'a [Vector],
    vol: &'a [Real],
    rho: &'a [Real],
    fluid: &'a [u16],
}

/// Over the fluid neighbours `list` of particle `a`, over `grad_scale`: `[Σ_b V_b (v_a − v_b)·r_ab
/// grad_shape(r_ab), the density diffusion sum]` — the first is its `dρ/dt / ρ_a` from the fluid, the
/// second [`continuity::fluid_diffusion`] when `DIFFUSE` (else 0), in the same loop (one square root
/// per pair for both). Not inlined, like [`fluid_momentum`].
#[inline(never)]
fn fluid_density_rate<const DIFFUSE: bool, const MIXED: bool>(
    kernel: WendlandC2,
    a: usize,
    list: &[u32],
    f: &DensityView,
    consts: &FluidConstants,
) -> [Real; 2] {
    let n = f.pos.len();
    let (pos, vel, vol, rho, fluid) = (f.pos, &f.vel[..n], &f.vol[..n], &f.rho[..n], &f.fluid[..n]);
    let (x_a, v_a, rho_a, f_a) = (pos[a], vel[a], rho[a], fluid[a]);
    let g = consts.hydrostatic_gradient;
    // Two neighbours per step in the two lanes of an SSE2 register (`wide::f64x2`), as in
    // [`fluid_momentum`] (`for_lane_pairs!`; `a` itself is its own fluid with no density jump).
    let (xa, ya) = (f64x2::splat(x_a.x), f64x2::splat(x_a.y));
    let (vxa, vya) = (f64x2::splat(v_a.x), f64x2::splat(v_a.y));
    let (gx, gy, rhoa) = (f64x2::splat(g.x), f64x2::splat(g.y), f64x2::splat(rho_a));
    let (zero, one, inv_2h) = (f64x2::ZERO, f64x2::ONE, f64x2::splat(0.5 * kernel.inv_h()));
    let (mut div, mut diff) = (zero, zero);
    for_lane_pairs!(list, a, |b0, b1| {
        let rx = xa - lanes!(b0, b1, |b| pos[b].x);
        let ry = ya - lanes!(b0, b1, |b| pos[b].y);
        let dvx = vxa - lanes!(b0, b1, |b| vel[b].x);
        let dvy = vya - lanes!(b0, b1, |b| vel[b].y);
        // Listed pairs may lie up to the skin beyond the support: none of their terms there.
        let s = (one - inv_2h * (rx * rx + ry * ry).sqrt()).fast_max(zero);
        let w = lanes!(b0, b1, |b| vol[b]) * (s * s * s);
        div += w * (dvx * rx + dvy * ry);
        if DIFFUSE {
            // r_ba = −r_ab: `ρ_b − ρ_a − G·r_ba = ρ_b − ρ_a + G·r_ab`, for the same fluid only.
            let jump = (lanes!(b0, b1, |b| rho[b]) - rhoa) + (gx * rx + gy * ry);
            if MIXED {
                let same = lanes!(b0, b1, |b| (fluid[b] == f_a) as u8 as Real);
                diff += same * (w * jump);
            } else {
                // One fluid: every pair is of the same fluid (`same` = 1 exactly).
                diff += w * jump;
            }
        }
    });
    let (div, diff) = (div.to_array(), diff.to_array());
    [div[0] + div[1], diff[0] + diff[1]]
}

/// The fluid particles' fields a pair loop reads, all of the same length.
struct FluidView<'a> {
    pos: &'a [Vector],
    vel: &'a [Vector],
    rho: &'a [Real],
    p: &'a [Real],
    mass: &'a [Real],
    fluid: &'a [u16],
    vol: &'a [Real],
    c: &'a [Real],
}

impl<'a> FluidView<'a> {
    fn new(fp: &'a FluidParticles, volume: &'a [Real], c: &'a [Real]) -> Self {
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
struct PairConstants<'a> {
    kernel: WendlandC2,
    /// α h [m].
    alpha_h: Real,
    /// 0.01 h² [m²].
    eta2: Real,
    /// Interface coefficient ε.
    eps: Real,
    /// Subtracted from every absolute pressure in the pressure term [Pa] (see [`pressure_offset`]).
    p_offset: Real,
    fluids: &'a [FluidConstants],
}

/// The uniform pressure the pressure term subtracts [Pa] at this evaluation, by
/// `params.pressure_reference` (see [`momentum`]): 0 for `Absolute` or without `wall_pressure`; for
/// `Background` the largest `P_bg` of the fluids (a case gives every fluid the same background); for
/// `Minimum` the least absolute pressure `p` of all fluid particles, clamped at 0; for
/// `BackgroundOrGasMinimum` the background or, if lower, the least pressure of the particles of a
/// gas (`fluid` gives each particle's fluid); for `BackgroundOrGasMean` the background or, if
/// lower, their mean pressure. A minimum is exact in any order and the mean is summed in order, so
/// the result does not depend on the number of threads. A uniform pressure has no net force on a complete support,
/// so one value for all fluids is what keeps the pair term antisymmetric.
pub fn pressure_offset(
    params: &PhysicsParams,
    fluids: &[FluidConstants],
    p: &[Real],
    fluid: &[u16],
) -> Real {
    use momentum::PressureReference as R;
    if !params.wall_pressure {
        return 0.0;
    }
    let background = fluids.iter().map(|f| f.p_bg).fold(0.0, Real::max);
    let least = |gas_only: bool| {
        if gas_only && !fluids.iter().any(|f| f.gas) {
            return background;
        }
        let p_min = p
            .par_iter()
            .zip(fluid.par_iter())
            .filter(|&(_, &f)| !gas_only || fluids[f as usize].gas)
            .map(|(&p, _)| p)
            .reduce(|| Real::INFINITY, Real::min);
        if p_min.is_finite() {
            p_min.max(0.0)
        } else {
            background
        }
    };
    let gas_mean = || {
        // Sequential, so the sum does not depend on the number of threads (a few µs per pass).
        let (mut sum, mut count) = (0.0, 0usize);
        for (&p, &f) in p.iter().zip(fluid) {
            if fluids[f as usize].gas {
                sum += p;
                count += 1;
            }
        }
        if count == 0 {
            background
        } else {
            (sum / count as Real).max(0.0)
        }
    };
    match params.pressure_reference {
        R::Absolute => 0.0,
        R::Background => background,
        R::Minimum => least(false),
        R::BackgroundOrMinimum => background.min(least(false)),
        R::BackgroundOrGasMinimum => background.min(least(true)),
        R::BackgroundOrGasMean => background.min(gas_mean()),
    }
}

/// The fluid–fluid loop of the momentum equation for particle `a` over its neighbours `list`:
/// `(Σ_b ρ_a m_b [(P_a + P_b)/(ρ_a ρ_b) + R_ab] r_ab grad_shape, Σ_b m_b Π_ab r_ab grad_shape)`;
/// times `−grad_scale`, the first over `ρ_a`, they make the fluid part of `dv_a/dt`.
///
/// Not inlined on purpose: inlined into the pass's closure, the loop spilled registers and cost 2,990
/// instructions per particle against 2,096 as a function of its own (dam-break, callgrind).
#[inline(never)]
fn fluid_momentum<const SAME_FLUID_VISC: bool, const INTERFACE: bool>(
    f: &FluidView,
    k: &PairConstants,
    a: usize,
    list: &[u32],
) -> (Vector, Vector) {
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
    let (x_a, v_a, rho_a, p_a, c_a, f_a) = (pos[a], vel[a], rho[a], p[a], c[a], fluid[a]);
    let pg_a = p_a - k.fluids[f_a as usize].p_bg;
    // The pressure the pressure term sees: relative to the reference (see [`pressure_offset`]).
    let pf_a = p_a - k.p_offset;
    // Two neighbours per step in the two lanes of an SSE2 register (`wide::f64x2`): the square root,
    // the viscosity's division and the arithmetic of both at once. Each lane is the scalar formula
    // (`momentum::pressure_term`, `momentum::interface_term`, `viscosity::pi_ab`) operation for
    // operation; only the sums are split in two (the unit test below holds it to them).
    let (xa, ya) = (f64x2::splat(x_a.x), f64x2::splat(x_a.y));
    let (vxa, vya) = (f64x2::splat(v_a.x), f64x2::splat(v_a.y));
    let pfa = f64x2::splat(pf_a);
    let offset = f64x2::splat(k.p_offset);
    let (ca, rhoa) = (f64x2::splat(c_a), f64x2::splat(rho_a));
    let half = f64x2::splat(0.5);
    let zero = f64x2::ZERO;
    let (one, inv_2h) = (f64x2::ONE, f64x2::splat(0.5 * k.kernel.inv_h()));
    let (alpha_h, eta2) = (f64x2::splat(-k.alpha_h), f64x2::splat(k.eta2));
    let (eps, pga) = (f64x2::splat(k.eps), f64x2::splat(pg_a.abs()));
    let (mut spx, mut spy, mut svx, mut svy) = (zero, zero, zero, zero);
    for_lane_pairs!(list, a, |b0, b1| {
        let rx = xa - lanes!(b0, b1, |b| pos[b].x);
        let ry = ya - lanes!(b0, b1, |b| pos[b].y);
        let dvx = vxa - lanes!(b0, b1, |b| vel[b].x);
        let dvy = vya - lanes!(b0, b1, |b| vel[b].y);
        let vb = lanes!(b0, b1, |b| vol[b]);
        let r2 = rx * rx + ry * ry;
        // Listed pairs may lie up to the skin beyond the support: none of their terms there.
        let s = (one - inv_2h * r2.sqrt()).fast_max(zero);
        let w = s * s * s;
        let mut bracket = (pfa + (lanes!(b0, b1, |b| p[b]) - offset)) * vb;
        if INTERFACE {
            let other = lanes!(b0, b1, |b| (f_a != fluid[b]) as u8 as Real);
            let pgb = lanes!(b0, b1, |b| (p[b] - k.fluids[fluid[b] as usize].p_bg).abs());
            bracket += other * (eps * (pga + pgb) * vb);
        }
        let vr = (dvx * rx + dvy * ry).fast_min(zero);
        let pi = alpha_h * (half * (ca + lanes!(b0, b1, |b| c[b]))) * vr
            / ((half * (rhoa + lanes!(b0, b1, |b| rho[b]))) * (r2 + eta2));
        let mut mpi = lanes!(b0, b1, |b| mass[b]) * pi;
        if SAME_FLUID_VISC {
            mpi *= lanes!(b0, b1, |b| (f_a == fluid[b]) as u8 as Real);
        }
        let bw = bracket * w;
        let vw = mpi * w;
        spx += bw * rx;
        spy += bw * ry;
        svx += vw * rx;
        svy += vw * ry;
    });
    (
        Vector::new(spx.reduce_add(), spy.reduce_add()),
        Vector::new(svx.reduce_add(), svy.reduce_add()),
    )
}

/// Updates the absolute pressure `p` and writes the sound speed `c` and the volume `m/ρ` of every
/// particle.
pub fn equation_of_state(
    fluids: &[FluidConstants],
    fp: &mut FluidParticles,
    c: &mut [Real],
    volume: &mut [Real],
) {
    let (rho, mass, fluid) = (&fp.rho, &fp.mass, &fp.fluid);
    fp.p.par_iter_mut()
        .zip(c.par_iter_mut())
        .zip(volume.par_iter_mut())
        .enumerate()
        .for_each(|(a, ((p, c), vol))| {
            (*p, *c, *vol) = state(&fluids[fluid[a] as usize], rho[a], mass[a]);
        });
}

/// One particle's absolute pressure, sound speed and volume `m/ρ` at density `rho`.
#[inline]
fn state(consts: &FluidConstants, rho: Real, mass: Real) -> (Real, Real, Real) {
    let (p, c) = consts.eos.pressure_and_sound_speed(rho);
    (p, c, mass / rho)
}

/// `ρ += dt · Dρ` held at `floor[fluid]` ([`crate::integrator::advanced_density`]), then the
/// [`equation_of_state`], in one pass over the particles (one fork–join and one read of the fields
/// less than two passes). Reports whether every density stays finite and positive.
pub fn advance_density_and_state(
    fluids: &[FluidConstants],
    fp: &mut FluidParticles,
    c: &mut [Real],
    volume: &mut [Real],
    floor: &[Real],
    dt: Real,
) -> bool {
    let (drho, mass, fluid) = (&fp.drho, &fp.mass, &fp.fluid);
    fp.rho
        .par_iter_mut()
        .zip(fp.p.par_iter_mut())
        .zip(c.par_iter_mut())
        .zip(volume.par_iter_mut())
        .enumerate()
        .map(|(a, (((rho, p), c), vol))| {
            let f = fluid[a] as usize;
            *rho = crate::integrator::advanced_density(*rho, drho[a], floor[f], dt);
            (*p, *c, *vol) = state(&fluids[f], *rho, mass[a]);
            rho.is_finite() && *rho > 0.0
        })
        .reduce(|| true, |x, y| x && y)
}

/// Momentum pass: writes `dv/dt` of every fluid particle from the current positions, densities,
/// pressures (`particles.p`), sound speeds `c` and velocities.
pub fn momentum_pass(input: &PassInput, c: &[Real], acc: &mut [Vector]) {
    let same_fluid_visc = input.params.viscosity_pairs == ViscosityPairs::SameFluid;
    // One fluid has no interface: its pairs would all add exactly zero.
    let interface = input.params.epsilon != 0.0 && input.fluids.len() > 1;
    match (same_fluid_visc, interface) {
        (false, false) => momentum_impl::<false, false>(input, c, acc),
        (false, true) => momentum_impl::<false, true>(input, c, acc),
        (true, false) => momentum_impl::<true, false>(input, c, acc),
        (true, true) => momentum_impl::<true, true>(input, c, acc),
    }
}

fn momentum_impl<const SAME_FLUID_VISC: bool, const INTERFACE: bool>(
    input: &PassInput,
    c: &[Real],
    acc: &mut [Vector],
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
    let inv_h = 1.0 / h;
    let support2 = kernel.support() * kernel.support();
    let grad_scale = kernel.grad_scale();
    let alpha_h = params.alpha * h;
    let eta2 = 0.01 * h * h;
    let eps = params.epsilon;
    let m_k = params.boundary_mass;
    let body_force = params.body_force;
    let mirror_volume = if params.wall_pressure {
        params.boundary_volume
    } else {
        0.0
    };
    let (core2, inv_core_h) = if params.core_h > 0.0 {
        (4.0 * params.core_h * params.core_h, 1.0 / params.core_h)
    } else {
        (0.0, 0.0)
    };
    let view = FluidView::new(fp, volume, c);
    let (pos, rho, p, mass, fluid) = (view.pos, view.rho, view.p, view.mass, view.fluid);
    let pair = PairConstants {
        kernel,
        alpha_h,
        eta2,
        eps,
        p_offset: pressure_offset(params, fluids, p, fluid),
        fluids,
    };
    acc.par_chunks_mut(CHUNK)
        .zip(neighbours.chunks().par_iter())
        .enumerate()
        .for_each(|(ci, (acc_chunk, list))| {
            for (i, acc_a) in acc_chunk.iter_mut().enumerate() {
                let a = ci * CHUNK + i;
                let x_a = pos[a];
                let rho_a = rho[a];
                let p_a = p[a];
                let consts_a = &fluids[fluid[a] as usize];
                let cell = grid.fluid_cell[a];
                let (sum_p, sum_v) =
                    fluid_momentum::<SAME_FLUID_VISC, INTERFACE>(&view, &pair, a, list.of(i));
                let sum = -grad_scale * (sum_p / rho_a + sum_v);
                let mass_factor = boundary_force::mass_factor(mass[a], m_k);
                let mut wall_sum = Vector::ZERO;
                let mut core_sum = Vector::ZERO;
                let mut mirror_sum = Vector::ZERO;
                let g_a = body_force.at(x_a);
                // The wall pressure model: each boundary particle is the mirror of particle a, with a's
                // pressure plus the hydrostatic difference, P_k = P_a + ρ_a g·(r_k − r_a). A wall pushes but
                // never pulls in absolute terms: P_a is clamped at zero, or fluid in tension beside
                // a wall (a free surface meeting it, P_bg = 0) would be drawn into it; the term
                // then takes these less the reference pressure (`P − P_bg` by default, ≥ −P_bg).
                // A boundary particle whose continued pressure P_k is not positive lies above the
                // continued free surface: no fluid there, so no term (with P_k clamped at zero
                // instead it still pushed with P_a: a block held across the surface felt +1.32 %
                // of its buoyancy from the dry band above the contact lines, −0.14 % now).
                let p_a_pos = p_a.max(0.0);
                let offset2 = 2.0 * pair.p_offset;
                let near = grid.boundary_near(cell);
                for range in grid.boundary_rows(cell).into_iter().filter(|_| near) {
                    for &k in &grid.boundary_order[range] {
                        let k = k as usize;
                        let r_ak = x_a - bp.pos[k];
                        let r2 = r_ak.length_squared();
                        if r2 < support2 {
                            wall_sum += boundary_force::shape(r_ak, r2, inv_h);
                            let p_k = mirror_pressure(mirror, k, p_a_pos, rho_a, g_a, r_ak);
                            mirror_sum += (band_pressure(p_a_pos, p_k, offset2)
                                * kernel.dw_dr_over_r(r2.sqrt()))
                                * r_ak;
                            if r2 < core2 {
                                core_sum += boundary_force::shape(r_ak, r2, inv_core_h);
                            }
                        }
                    }
                }
                *acc_a = sum
                    + mass_factor
                        * (consts_a.k_over_beta * wall_sum + consts_a.k_core_over_beta * core_sum)
                    - (mirror_volume / rho_a) * mirror_sum
                    + g_a;
            }
        });
}

/// The pressure sum `P_a⁺ + P_k − 2 P_ref` of the wall band's term for a fluid particle at `p_a_pos`
/// ≥ 0 and its image at `p_k` ([`mirror_pressure`]), `offset2 = 2 P_ref`: none where `P_k ≤ 0`, an
/// image beyond the continued free surface, where no fluid continues.
#[inline(always)]
fn band_pressure(p_a_pos: Real, p_k: Real, offset2: Real) -> Real {
    if p_k > 0.0 {
        p_a_pos + p_k - offset2
    } else {
        0.0
    }
}

/// The absolute pressure (not clamped: ≤ 0 beyond the continued free surface, see
/// [`band_pressure`]) of boundary particle `k`'s mirror image as fluid particle `a` (at
/// `x_k + r_ak`, pressure `p_a_pos` ≥ 0, density `rho_a`, body force `g_a`) sees it: the interpolated
/// pressure at the mirror point ([`mirror_pass`]) or, without one, `a`'s own, plus the hydrostatic
/// difference to the particle.
#[inline(always)]
fn mirror_pressure(
    mirror: &MirrorFields,
    k: usize,
    p_a_pos: Real,
    rho_a: Real,
    g_a: Vector,
    r_ak: Vector,
) -> Real {
    let p_m = mirror.p[k];
    if p_m.is_nan() {
        p_a_pos - rho_a * g_a.dot(r_ak)
    } else {
        p_m + rho_a * g_a.dot(mirror.r[k])
    }
}

/// Reaction of the fluid on boundary particles `first..first + out.len()` (body particles) [N/m]:
/// `F_k = −Σ_a m_a f_ak`, `f_ak` the acceleration the boundary terms of [`momentum_pass`] give fluid
/// particle `a` from `k` — the boundary force exactly, and the wall pressure term with gauge
/// pressures `P − P_bg` (with the default `pressure_reference = "background"` exactly the term the
/// fluid feels, so fluid and bodies conserve momentum to round-off at any `P_bg`; otherwise in place
/// of the `P − P_ref` the fluid feels). A uniform background pressure on a closed outline
/// sums to zero in the continuum but not on the discrete band (its residue would be a spurious load
/// of a few 0.1 % of `P_bg`), and a face with no fluid beside it (the top of a piston in the open)
/// must feel the atmosphere's `−P_bg` from outside: gauge pressures do both. With `P_bg = 0` the
/// reaction is exact, so fluid and bodies conserve momentum to round-off.
pub fn body_reaction_pass(input: &PassInput, which: Reacting, out: &mut [Vector]) {
    let PassInput {
        kernel,
        grid,
        particles: fp,
        boundary: bp,
        params,
        fluids,
        mirror,
        ..
    } = *input;
    let inv_h = 1.0 / kernel.h;
    let support2 = kernel.support() * kernel.support();
    let m_k = params.boundary_mass;
    let body_force = params.body_force;
    let mirror_volume = if params.wall_pressure {
        params.boundary_volume
    } else {
        0.0
    };
    let (core2, inv_core_h) = if params.core_h > 0.0 {
        (4.0 * params.core_h * params.core_h, 1.0 / params.core_h)
    } else {
        (0.0, 0.0)
    };
    let reaction = |k: usize| {
        let x_k = bp.pos[k];
        let mut sum = Vector::ZERO;
        for range in grid.fluid_ranges(x_k) {
            for a in range {
                let r_ak = fp.pos[a] - x_k;
                let r2 = r_ak.length_squared();
                if r2 >= support2 {
                    continue;
                }
                let consts_a = &fluids[fp.fluid[a] as usize];
                let (m_a, rho_a) = (fp.mass[a], fp.rho[a]);
                let mut repulsion = consts_a.k_over_beta * boundary_force::shape(r_ak, r2, inv_h);
                if r2 < core2 {
                    repulsion +=
                        consts_a.k_core_over_beta * boundary_force::shape(r_ak, r2, inv_core_h);
                }
                let p_a_pos = fp.p[a].max(0.0);
                let g_a = body_force.at(fp.pos[a]);
                // r_ak here is x_a − x_k, as in the momentum pass; no term above the continued
                // free surface, as there.
                let p_k = mirror_pressure(mirror, k, p_a_pos, rho_a, g_a, r_ak);
                let gauge = band_pressure(p_a_pos, p_k, 2.0 * consts_a.p_bg);
                let mirror = (mirror_volume / rho_a) * gauge * kernel.dw_dr_over_r(r2.sqrt());
                sum -= m_a * (boundary_force::mass_factor(m_a, m_k) * repulsion - mirror * r_ak);
            }
        }
        sum
    };
    match which {
        Reacting::Range(first) => out
            .par_iter_mut()
            .enumerate()
            .for_each(|(i, f_k)| *f_k = reaction(first + i)),
        Reacting::List(list) => out
            .par_iter_mut()
            .zip(list.par_iter())
            .for_each(|(f_k, &k)| *f_k = reaction(k as usize)),
    }
}

/// The boundary particles [`body_reaction_pass`] takes the reaction on.
#[derive(Clone, Copy, Debug)]
pub enum Reacting<'a> {
    /// `first..first + out.len()`.
    Range(usize),
    /// These, one per entry of `out`.
    List(&'a [u32]),
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fluid::{Eos, Fluid};
    use crate::math::uniform;

    /// The pass constants of a fluid of density `rho0` with equation of state `eos` at background
    /// `p_bg`: no boundary force, no diffusion.
    fn constants(rho0: Real, eos: Eos, p_bg: Real) -> FluidConstants {
        let f = Fluid {
            name: String::new(),
            rho0,
            eos,
            p_bg,
            k_wall: 0.0,
            k_core: 0.0,
        };
        FluidConstants {
            eos: f.eos_constants(),
            p_bg,
            k_over_beta: 0.0,
            k_core_over_beta: 0.0,
            diffusion: 0.0,
            hydrostatic_gradient: Vector::ZERO,
            gas: matches!(eos, Eos::Adiabatic { .. }),
        }
    }

    /// `pressure_offset` by reference: the background, the least absolute pressure (clamped at 0),
    /// the lower of the two, and the lower of the background and the least pressure of a gas.
    #[test]
    fn pressure_offset_by_reference() {
        use momentum::PressureReference as R;
        let air = Eos::Adiabatic {
            p_ref: 101_325.0,
            gamma: 1.4,
        };
        let fluid = constants(1.2, air, 101_325.0);
        let mut params = PhysicsParams {
            alpha: 0.0,
            viscosity_pairs: ViscosityPairs::All,
            epsilon: 0.0,
            body_force: BodyForce {
                gravity: Vector::ZERO,
                central: None,
            },
            beta: 2.0,
            boundary_volume: 0.0,
            boundary_mass: 0.0,
            wall_pressure: true,
            core_h: 0.0,
            pressure_reference: R::Background,
            wall_interpolation: false,
            density_diffusion: 0.0,
        };
        let water = Eos::Tait {
            c0: 20.0,
            gamma: 7.0,
        };
        let fluids = [fluid, constants(1000.0, water, 101_325.0)];
        let above = [101_500.0, 102_000.0];
        let below = [101_500.0, 99_000.0];
        let mut offset = |r, p: &[Real], f: &[u16]| {
            params.pressure_reference = r;
            pressure_offset(&params, &fluids, p, f)
        };
        let air = [0, 0];
        assert_eq!(offset(R::Absolute, &below, &air), 0.0);
        assert_eq!(offset(R::Background, &below, &air), 101_325.0);
        assert_eq!(offset(R::Minimum, &above, &air), 101_500.0);
        assert_eq!(offset(R::Minimum, &[-5.0, 3.0], &air), 0.0);
        assert_eq!(offset(R::BackgroundOrMinimum, &above, &air), 101_325.0);
        assert_eq!(offset(R::BackgroundOrMinimum, &below, &air), 99_000.0);
        assert_eq!(offset(R::BackgroundOrGasMinimum, &below, &air), 99_000.0);
        // Water below the background does not lower it; air does.
        assert_eq!(offset(R::BackgroundOrMinimum, &below, &[0, 1]), 99_000.0);
        assert_eq!(
            offset(R::BackgroundOrGasMinimum, &below, &[0, 1]),
            101_325.0
        );
        assert_eq!(offset(R::BackgroundOrGasMinimum, &below, &[1, 0]), 99_000.0);
        // Without gas particles it is the background.
        assert_eq!(
            offset(R::BackgroundOrGasMinimum, &below, &[1, 1]),
            101_325.0
        );
    }

    /// The fused two-lane continuity loop is the scalar divergence and the scalar diffusion sum
    /// ([`continuity::fluid_diffusion`]), for odd and even neighbour counts and two fluids: agreement
    /// to round-off; without diffusion its second sum is exactly 0.
    #[test]
    fn two_lane_continuity_loop_is_the_scalar_formula() {
        let mut rnd = uniform(7);
        let n = 40;
        let kernel = WendlandC2::new(0.016);
        let pos: Vec<Vector> = (0..n).map(|_| Vector::new(rnd(), rnd()) * 0.02).collect();
        let vel: Vec<Vector> = (0..n).map(|_| Vector::new(rnd(), rnd()) - 0.5).collect();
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
            hydrostatic_gradient: Vector::new(0.3, -24.5),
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
                let [d1, f1] = fluid_density_rate::<true, true>(kernel, a, &list, &view, &consts);
                let [d0, f0] = fluid_density_rate::<false, false>(kernel, a, &list, &view, &consts);
                // Over the neighbours of a's own fluid only, the one-fluid loop is the same sum.
                let own: Vec<u32> = list
                    .iter()
                    .copied()
                    .filter(|&b| fluid[b as usize] == fluid[a])
                    .collect();
                let [_, fm] = fluid_density_rate::<true, true>(kernel, a, &own, &view, &consts);
                let [_, f1s] = fluid_density_rate::<true, false>(kernel, a, &own, &view, &consts);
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

    /// The two-lane fluid loop of the momentum equation is the scalar formula of the module docs,
    /// for odd and even neighbour counts, two fluids, with and without the interface term and with
    /// viscosity between all pairs or same-fluid pairs only: agreement to round-off.
    #[test]
    fn two_lane_momentum_loop_is_the_scalar_formula() {
        let fluids: Vec<FluidConstants> = [(1000.0, 0.0), (1.2, 101_325.0)]
            .iter()
            .map(|&(rho0, p_bg)| {
                let tait = Eos::Tait {
                    c0: 20.0,
                    gamma: 7.0,
                };
                constants(rho0, tait, p_bg)
            })
            .collect();
        let mut rnd = uniform(3);
        let n = 40;
        let h = 0.016;
        let pos: Vec<Vector> = (0..n).map(|_| Vector::new(rnd(), rnd()) * 0.02).collect();
        let vel: Vec<Vector> = (0..n).map(|_| Vector::new(rnd(), rnd()) - 0.5).collect();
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
        let pair = PairConstants {
            kernel: WendlandC2::new(h),
            alpha_h: 0.05 * h,
            eta2: 0.01 * h * h,
            eps: 0.3,
            p_offset: 3_000.0,
            fluids: &fluids,
        };
        let a = 0;
        for count in [0, 1, 2, 7, 24, 39] {
            let list: Vec<u32> = (1..=count as u32).collect();
            for (same, interface) in [(false, false), (false, true), (true, false), (true, true)] {
                let got = match (same, interface) {
                    (false, false) => fluid_momentum::<false, false>(&view, &pair, a, &list),
                    (false, true) => fluid_momentum::<false, true>(&view, &pair, a, &list),
                    (true, false) => fluid_momentum::<true, false>(&view, &pair, a, &list),
                    (true, true) => fluid_momentum::<true, true>(&view, &pair, a, &list),
                };
                let (mut sp, mut sv) = (Vector::ZERO, Vector::ZERO);
                let (mut scale_p, mut scale_v) = (0.0, 0.0);
                for &b in &list {
                    let b = b as usize;
                    let r = pos[a] - pos[b];
                    let w = pair.kernel.grad_shape(r.length());
                    let mut bracket = (p[a] - 3_000.0 + p[b] - 3_000.0) * vol[b];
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
