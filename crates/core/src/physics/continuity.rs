//! Continuity equation weighted by volumes (Monaghan & Rafiee 2013; Yan et al. 2015, eq. 2.1),
//! with density diffusion:
//!
//! `dρ_a/dt = ρ_a Σ_b V_b (v_a − v_b)·∇_a W_ab + D_a`, `V_b = m_b/ρ_b`,
//!
//! over fluid and boundary neighbours (boundary particles with volume `V_k`
//! ([`super::boundary_force::boundary_volume`]) and their own velocity, so a moving wall feeds its
//! velocity into the divergence). The neighbour's volume, not its mass, keeps the 1000:1 density
//! jump sharp. With the wall band ([`super::boundary_force`], `physics.wall_pressure`, default on)
//! a boundary particle is the mirror image of the fluid particle, moving at `2 v_k − v_a`, so it
//! counts with `v_a − v_mirror = 2 (v_a − v_k)`: the exact conjugate of the band's pressure term.
//!
//! Density diffusion (Molteni & Colagrossi 2009, with the hydrostatic correction of
//! Fourtakas et al. 2019), over fluid neighbours of the same fluid only:
//!
//! `D_a = 2 δ h c0 Σ_b V_b (ρ_b − ρ_a − ρ0 g·(r_b − r_a)/c0²) (−(1/r) dW/dr)`.
//!
//! Default `physics.density_diffusion` δ = 0.2, and 0 on `pressure_reference = "minimum"` (which does
//! not resist the slow compaction the diffusion causes).

use super::lanes::LaneOps;
use crate::kernel::WendlandC2;
use crate::math::{Real, Vector};
use wide::f64x2;

/// One neighbour's contribution to `dρ_a/dt / ρ_a`: `V_b (v_a − v_b)·∇_a W_ab` [1/s].
#[inline(always)]
pub fn divergence_term<V: Vector>(volume_b: Real, v_ab: V, grad_w: V) -> Real {
    volume_b * v_ab.dot(grad_w)
}

/// [`divergence_term`] of two fluid neighbours over `grad_scale`: `V_b grad_shape(r_ab) (v_ab·r_ab)`,
/// with `vb_shape = V_b grad_shape(r_ab)`; held to the scalar form by a unit test.
#[inline(always)]
pub fn divergence_term_x2<L: LaneOps>(vb_shape: f64x2, v_ab: L, r_ab: L) -> f64x2 {
    vb_shape * v_ab.dot(r_ab)
}

/// `2` with the wall band, whose particles stand for the mirror image moving at `2 v_k − v_a`, else 1.
pub fn mirror_factor(wall_pressure: bool) -> Real {
    if wall_pressure { 2.0 } else { 1.0 }
}

/// One boundary particle's contribution to `dρ_a/dt / ρ_a` ([`divergence_term`] with `grad_w` =
/// `∇_a W_ak`): of volume `mirror_factor · V_k` at the particle's velocity `v_k`, or, where the
/// band's image has an interpolated velocity `image_v` ([`super::mirror_pass`]), of volume `V_k` at
/// that velocity.
#[inline(always)]
pub fn boundary_term<V: Vector>(
    volume_k: Real,
    mirror_factor: Real,
    v_a: V,
    v_k: V,
    image_v: Option<V>,
    grad_w: V,
) -> Real {
    match image_v {
        None => divergence_term(mirror_factor * volume_k, v_a - v_k, grad_w),
        Some(v_m) => divergence_term(volume_k, v_a - v_m, grad_w),
    }
}

/// One same-fluid neighbour's term of the diffusion sum: `V_b (ρ_b − ρ_a − G·r_ba) grad_shape`,
/// `G = ρ0 g/c0²`, `r_ba = r_b − r_a`, `shape = grad_shape(r_ba)`.
#[inline(always)]
pub fn diffusion_term<V: Vector>(
    vol_b: Real,
    rho_a: Real,
    rho_b: Real,
    g: V,
    r_ba: V,
    shape: Real,
) -> Real {
    let jump = rho_b - rho_a - g.dot(r_ba);
    vol_b * jump * shape
}

/// [`diffusion_term`] of two neighbours: `vb_shape ((ρ_b − ρ_a) + G·r_ab)` with `vb_shape = V_b
/// grad_shape(r_ab)` (`r_ba = −r_ab`); held to the scalar form by a unit test.
#[inline(always)]
pub fn diffusion_term_x2<L: LaneOps>(
    vb_shape: f64x2,
    rho_a: f64x2,
    rho_b: f64x2,
    g: L,
    r_ab: L,
) -> f64x2 {
    vb_shape * ((rho_b - rho_a) + g.dot(r_ab))
}

/// `Σ_b V_b (ρ_b − ρ_a − G·(r_b − r_a)) grad_shape(r_ab)` over the neighbours `list` of particle `a`
/// that belong to its fluid, with `G = ρ0 g/c0²` its hydrostatic density gradient; times
/// `−2 δ h c0 · grad_scale` it is the density diffusion `D_a` (module doc). Fields as
/// `(pos, rho, vol, fluid)`. The scalar statement of the sum; the continuity pass evaluates it with
/// [`diffusion_term_x2`] in the same two-lane loop as the divergence, held to this by a unit test.
pub fn fluid_diffusion<V: Vector>(
    kernel: WendlandC2,
    a: usize,
    list: &[u32],
    hydrostatic_gradient: V,
    (pos, rho, vol, fluid): (&[V], &[Real], &[Real], &[u16]),
) -> Real {
    let (x_a, rho_a, f_a) = (pos[a], rho[a], fluid[a]);
    let mut sum = 0.0;
    for &b in list {
        let b = b as usize;
        if fluid[b] != f_a {
            continue;
        }
        let r_ba = pos[b] - x_a;
        let shape = kernel.grad_shape(r_ba.length());
        sum += diffusion_term(vol[b], rho_a, rho[b], hydrostatic_gradient, r_ba, shape);
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec2;
    use crate::physics::lanes::{Lanes, VecX2};

    /// A 9 × 9 lattice (spacing `dx`, h = 1.6 dx) with density `rho(x)`, all of fluid 0 except where
    /// `fluid(x)` says otherwise; returns the diffusion sum of particle `a` (40 the centre, 76 the
    /// middle of the top row, whose support the lattice cuts in half like a free surface).
    fn diffusion_sum(
        a: usize,
        rho: impl Fn(Vec2) -> Real,
        fluid: impl Fn(Vec2) -> u16,
        gradient: Vec2,
    ) -> Real {
        let dx = 0.01;
        let kernel = WendlandC2::new(1.6 * dx);
        let pos: Vec<Vec2> = (0..81)
            .map(|i| Vec2::new((i % 9) as Real - 4.0, (i / 9) as Real - 4.0) * dx)
            .collect();
        let rho: Vec<Real> = pos.iter().map(|&x| rho(x)).collect();
        let vol: Vec<Real> = rho.iter().map(|r| 1000.0 * dx * dx / r).collect();
        let fl: Vec<u16> = pos.iter().map(|&x| fluid(x)).collect();
        let list: Vec<u32> = (0..81)
            .filter(|&b| (pos[b as usize] - pos[a]).length() < kernel.support())
            .collect();
        fluid_diffusion(kernel, a, &list, gradient, (&pos, &rho, &vol, &fl))
    }

    #[test]
    fn diffusion_leaves_the_hydrostatic_gradient_and_damps_a_checkerboard() {
        // ρ0 g/c0² for water with c0 = 30 m/s: 1000 · (−9.81)/900 per metre upwards.
        let g = Vec2::new(0.0, -1000.0 * 9.81 / 900.0);
        let hydrostatic = |x: Vec2| 1003.0 + g.dot(x);
        // Without the correction the top row of the column diffuses towards the denser rows below
        // (sum > 0, so D > 0: the column would expand and lift its surface) ...
        let uncorrected = diffusion_sum(76, hydrostatic, |_| 0, Vec2::ZERO);
        assert!(uncorrected > 0.0, "uncorrected: {uncorrected}");
        // ... with it, neither the top row nor the interior (where a linear field has no
        // diffusion anyway) moves, to round-off.
        for a in [40, 76] {
            let s = diffusion_sum(a, hydrostatic, |_| 0, g);
            assert!(
                s.abs() < 1e-8 * uncorrected,
                "hydrostatic column at {a}: {s} (uncorrected {uncorrected})"
            );
        }
        // A checkerboard: the centre (even) particle is denser than its odd neighbours, so D_a < 0
        // (the sum times −2δhc0·grad_scale > 0 has the sign of the sum: negative).
        let checker = |x: Vec2| {
            let (i, j) = ((x.x / 0.01).round() as i64, (x.y / 0.01).round() as i64);
            1000.0 + if (i + j) % 2 == 0 { 1.0 } else { -1.0 }
        };
        assert!(diffusion_sum(40, checker, |_| 0, Vec2::ZERO) < 0.0);
    }

    /// The two-lane divergence and diffusion terms are the scalar ones, lane by lane, to round-off.
    #[test]
    fn two_lane_terms_are_the_scalar_terms() {
        let mut rnd = crate::math::uniform(11);
        let kernel = WendlandC2::new(0.016);
        for _ in 0..200 {
            let r = [0, 1].map(|_| Vec2::new(rnd() - 0.5, rnd() - 0.5) * 0.06);
            let dv = [0, 1].map(|_| Vec2::new(rnd() - 0.5, rnd() - 0.5));
            let vol = [0, 1].map(|_| 1e-4 * (1.0 + rnd()));
            let rho = [0, 1].map(|_| 1000.0 * (1.0 + 0.01 * rnd()));
            let (rho_a, g) = (1000.0 * (1.0 + 0.01 * rnd()), Vec2::new(0.3, -10.9));
            let x2 = |f: &dyn Fn(usize) -> Real| f64x2::new([f(0), f(1)]);
            let vec2 = |v: &[Vec2; 2]| VecX2 {
                x: x2(&|i| v[i].x),
                y: x2(&|i| v[i].y),
            };
            let shape = kernel.grad_shape_x2(x2(&|i| r[i].length()));
            let vb_shape = x2(&|i| vol[i]) * shape;
            let div = divergence_term_x2(vb_shape, vec2(&dv), vec2(&r)).to_array();
            let diff = diffusion_term_x2(
                vb_shape,
                f64x2::splat(rho_a),
                x2(&|i| rho[i]),
                VecX2::splat(g),
                vec2(&r),
            )
            .to_array();
            for i in 0..2 {
                let inside = r[i].length() < kernel.support();
                let grad = if inside {
                    kernel.grad_w(r[i])
                } else {
                    Vec2::ZERO
                };
                let want = divergence_term(vol[i], dv[i], grad) / kernel.grad_scale();
                let s = if inside {
                    kernel.grad_shape(r[i].length())
                } else {
                    0.0
                };
                let want_d = diffusion_term(vol[i], rho_a, rho[i], g, -r[i], s);
                let scale = vol[i] * dv[i].length() * r[i].length();
                assert!(
                    (div[i] - want).abs() <= 1e-13 * scale,
                    "{} vs {want}",
                    div[i]
                );
                let scale_d = vol[i] * (rho[i] + rho_a + g.length() * r[i].length());
                assert!(
                    (diff[i] - want_d).abs() <= 1e-13 * scale_d,
                    "{} vs {want_d}",
                    diff[i]
                );
            }
        }
    }

    #[test]
    fn diffusion_ignores_other_fluids() {
        // Air above y > 0.005 m: the 1000:1 jump must not diffuse.
        let rho = |x: Vec2| if x.y > 0.005 { 1.2 } else { 1000.0 };
        let fluid = |x: Vec2| u16::from(x.y > 0.005);
        let s = diffusion_sum(40, rho, fluid, Vec2::ZERO);
        assert!(s.abs() < 1e-12, "{s}");
    }
}
