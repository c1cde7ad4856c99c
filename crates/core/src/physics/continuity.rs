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
//! With `physics.wall_velocity_gradient` (ours, default off) the image moves instead with `a`'s
//! velocity continued to its mirror point by `a`'s renormalised velocity gradient and reflected
//! ([`continued_image_velocity`]): first-order consistent beside a wall, but no longer the
//! pressure term's conjugate (docs/method.md gives the figures both ways).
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

/// A 3 × 3 matrix (2D uses its upper-left 2 × 2), `m[i][j]`.
pub type Matrix = [[Real; 3]; 3];

/// The least determinant of the moment matrix `M` ([`renormalised_gradient`]) for which the
/// gradient is taken: 1 on a complete lattice support, 0.36 beside a straight wall (h = 1.6 dx, 2D),
/// 0.27 in 3D; below it (a particle nearly alone, or in a corner of a wall and a free surface) the
/// image velocity falls back to the mirror's.
pub const MIN_MOMENT_DET: Real = 0.05;

/// The first-order consistent velocity gradient `G_ij = ∂v_i/∂x_j = Σ_l A_il (M⁻¹)_lj` from the
/// sums `A = Σ_b V_b (v_b − v_a) ⊗ ∇_a W_ab` and `M = Σ_b V_b (x_b − x_a) ⊗ ∇_a W_ab` over `a`'s
/// own fluid (Bonet & Lok 1999's renormalisation: exact for a linear field on any support, a
/// wall's half support included). `None` where `det M <` [`MIN_MOMENT_DET`].
pub fn renormalised_gradient(a: &Matrix, m: &Matrix, dim: usize) -> Option<Matrix> {
    let inv = invert(m, dim)?;
    let mut g = [[0.0; 3]; 3];
    for (i, row) in g.iter_mut().enumerate().take(dim) {
        for (j, g_ij) in row.iter_mut().enumerate().take(dim) {
            *g_ij = (0..dim).map(|l| a[i][l] * inv[l][j]).sum();
        }
    }
    Some(g)
}

/// Adds one neighbour `b` to the sums `A` and `M` of [`renormalised_gradient`]: `dv = v_b − v_a`,
/// `r_ab = x_a − x_b`, `vol_grad = V_b ∇_a W_ab`.
#[inline]
pub fn add_gradient_pair<V: Vector>(a: &mut Matrix, m: &mut Matrix, dv: V, r_ab: V, vol_grad: V) {
    for i in 0..V::DIM {
        for j in 0..V::DIM {
            a[i][j] += dv.axis(i) * vol_grad.axis(j);
            m[i][j] -= r_ab.axis(i) * vol_grad.axis(j);
        }
    }
}

/// `m⁻¹` by cofactors (`dim` 2 or 3), `None` where `det m <` [`MIN_MOMENT_DET`].
fn invert(m: &Matrix, dim: usize) -> Option<Matrix> {
    let mut r = [[0.0; 3]; 3];
    if dim == 2 {
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        if det.is_nan() || det < MIN_MOMENT_DET {
            return None;
        }
        r[0] = [m[1][1] / det, -m[0][1] / det, 0.0];
        r[1] = [-m[1][0] / det, m[0][0] / det, 0.0];
        return Some(r);
    }
    let cof = |i: usize, j: usize| {
        let (i1, i2, j1, j2) = ((i + 1) % 3, (i + 2) % 3, (j + 1) % 3, (j + 2) % 3);
        m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1]
    };
    let det = m[0][0] * cof(0, 0) + m[0][1] * cof(0, 1) + m[0][2] * cof(0, 2);
    if det.is_nan() || det < MIN_MOMENT_DET {
        return None;
    }
    for (i, row) in r.iter_mut().enumerate() {
        for (j, r_ij) in row.iter_mut().enumerate() {
            *r_ij = cof(j, i) / det;
        }
    }
    Some(r)
}

/// The velocity of boundary particle `k`'s image as fluid particle `a` sees it with
/// `physics.wall_velocity_gradient` (ours): `a`'s velocity continued to the image's mirror point
/// by `a`'s own gradient, `v_m = v_a + G (x_m − x_a)` (`offset = x_m − x_a`), then reflected about
/// the boundary's velocity across its normal `u` (free slip): `v_m − 2 ((v_m − v_k)·u) u`. A linear
/// field is then continued into the band as a linear field with the same divergence, so a particle
/// beside a wall sees its velocity's divergence to first order; the plain mirror (`2 v_k − v_a`)
/// carries no gradient into the band, and in a stagnation flow against a wall (an entering body's)
/// the first layer's continuity counts the normal compression over the whole support but the
/// tangential stretching over the fluid's half only.
#[inline]
pub fn continued_image_velocity<V: Vector>(v_a: V, g: &Matrix, offset: V, u: V, v_k: V) -> V {
    let v_m =
        V::from_axes(|i| v_a.axis(i) + (0..V::DIM).map(|j| g[i][j] * offset.axis(j)).sum::<Real>());
    v_m - u * (2.0 * (v_m - v_k).dot(u))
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
    use crate::kernel::WendlandC2;
    use crate::math::{Vec2, Vec3};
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

    /// The sums `A`, `M` of [`renormalised_gradient`] for particle `x_a` over `points` (volume
    /// `dx^dim`) in the field `v`.
    fn moment_sums<V: Vector>(
        kernel: WendlandC2,
        x_a: V,
        points: &[V],
        vol: Real,
        v: impl Fn(V) -> V,
    ) -> (Matrix, Matrix) {
        let (mut a, mut m) = ([[0.0; 3]; 3], [[0.0; 3]; 3]);
        for &x_b in points {
            let r = x_a - x_b;
            let d = r.length();
            if d == 0.0 || d >= kernel.support() {
                continue;
            }
            add_gradient_pair(
                &mut a,
                &mut m,
                v(x_b) - v(x_a),
                r,
                r * (vol * kernel.dw_dr_over_r(d)),
            );
        }
        (a, m)
    }

    /// The renormalised gradient is exact for a linear field on a wall's half support, in 2D and
    /// 3D, where the plain SPH sum `A` alone is off by the half support's moments (0.50 and 0.73).
    #[test]
    fn renormalised_gradient_is_exact_for_a_linear_field_beside_a_wall() {
        let dx = 0.01;
        let g0 = [[0.3, -1.7, 0.4], [2.1, 0.6, -0.9], [-0.5, 1.1, 0.8]];
        let linear =
            |x: Vec3| Vec3::from_axes(|i| 0.2 + (0..3).map(|j| g0[i][j] * x.axis(j)).sum::<Real>());
        // Rows at (j + ½) dx above a wall at y = 0 (2D) or z = 0 (3D); `a` in the first row.
        let plane: Vec<Vec2> = (-6..=6)
            .flat_map(|i| (0..6).map(move |j| Vec2::new(i as Real, j as Real + 0.5) * dx))
            .collect();
        let k2 = WendlandC2::new(1.6 * dx);
        let v2 = |x: Vec2| {
            let v = linear(Vec3::new(x.x, x.y, 0.0));
            Vec2::new(v.x, v.y)
        };
        let (a, m) = moment_sums(k2, Vec2::new(0.0, 0.5 * dx), &plane, dx * dx, v2);
        assert!(
            (m[1][1] - 0.5).abs() < 0.01 && (m[0][0] - 0.73).abs() < 0.01,
            "{m:?}"
        );
        let g = renormalised_gradient(&a, &m, 2).expect("a half support is not singular");
        for i in 0..2 {
            for j in 0..2 {
                assert!((g[i][j] - g0[i][j]).abs() < 1e-9, "2D {i}{j}: {g:?}");
            }
        }
        let space: Vec<Vec3> = (-5..=5)
            .flat_map(|i| (-5..=5).flat_map(move |k| (0..5).map(move |j| (i, k, j))))
            .map(|(i, k, j)| Vec3::new(i as Real, k as Real, j as Real + 0.5) * dx)
            .collect();
        let k3 = WendlandC2::new_3d(1.6 * dx);
        let (a, m) = moment_sums(
            k3,
            Vec3::new(0.0, 0.0, 0.5 * dx),
            &space,
            dx * dx * dx,
            linear,
        );
        let g = renormalised_gradient(&a, &m, 3).expect("a half support is not singular");
        for i in 0..3 {
            for j in 0..3 {
                assert!((g[i][j] - g0[i][j]).abs() < 1e-9, "3D {i}{j}: {g:?}");
            }
        }
        // Two particles in a row span no area: no gradient.
        let pair = [Vec2::ZERO, Vec2::new(dx, 0.0)];
        let (a, m) = moment_sums(k2, Vec2::ZERO, &pair, dx * dx, v2);
        assert!(renormalised_gradient(&a, &m, 2).is_none());
    }

    /// In a stagnation flow against a wall at rest (`v = G (x, −y)`, no divergence), the first
    /// fluid row's continuity with the band's images continued by its own gradient sees no
    /// divergence; with the plain mirror it sees a compression of 0.17 G, which the density
    /// diffusion alone must carry away (a layer of water over-pressured against an entering body).
    #[test]
    fn continued_images_see_no_divergence_in_a_stagnation_flow() {
        let (dx, g) = (0.01, 50.0);
        let kernel = WendlandC2::new(1.6 * dx);
        let flow = |x: Vec2| Vec2::new(g * x.x, -g * x.y);
        let fluid: Vec<Vec2> = (-6..=6)
            .flat_map(|i| (0..6).map(move |j| Vec2::new(i as Real, j as Real + 0.5) * dx))
            .collect();
        // The band: three rows below the wall line, each mirrored across it.
        let band: Vec<(Vec2, Vec2)> = (-6..=6)
            .flat_map(|i| {
                (0..3).map(move |j| {
                    let depth = (j as Real + 0.5) * dx;
                    (
                        Vec2::new(i as Real * dx, -depth),
                        Vec2::new(0.0, 2.0 * depth),
                    )
                })
            })
            .collect();
        let x_a = Vec2::new(0.0, 0.5 * dx);
        let v_a = flow(x_a);
        let vol = dx * dx;
        let (a, m) = moment_sums(kernel, x_a, &fluid, vol, flow);
        let grad_v = renormalised_gradient(&a, &m, 2).unwrap();
        let mut fluid_div = 0.0;
        for &x_b in &fluid {
            let r = x_a - x_b;
            if r != Vec2::ZERO && r.length() < kernel.support() {
                fluid_div +=
                    divergence_term(vol, v_a - flow(x_b), r * kernel.dw_dr_over_r(r.length()));
            }
        }
        let (mut mirrored, mut continued) = (fluid_div, fluid_div);
        for &(x_k, to_mirror) in &band {
            let r = x_a - x_k;
            if r.length() >= kernel.support() {
                continue;
            }
            let grad = r * kernel.dw_dr_over_r(r.length());
            mirrored += boundary_term(vol, mirror_factor(true), v_a, Vec2::ZERO, None, grad);
            let u = to_mirror.normalize();
            let image = continued_image_velocity(v_a, &grad_v, to_mirror - r, u, Vec2::ZERO);
            continued +=
                boundary_term(vol, mirror_factor(true), v_a, Vec2::ZERO, Some(image), grad);
        }
        // `dρ/dt / ρ` in units of the strain rate G.
        let (mirrored, continued) = (mirrored / g, continued / g);
        assert!(continued.abs() < 0.01, "continued images: {continued}");
        assert!((mirrored - 0.17).abs() < 0.02, "plain mirror: {mirrored}");
    }
}
