//! Continuity equation weighted by volumes (Monaghan & Rafiee 2013; Yan et al. 2015, eq. 2.1):
//!
//! `dρ_a/dt = ρ_a Σ_b (m_b/ρ_b) (v_a − v_b)·∇_a W_ab`
//!
//! The sum runs over all neighbours, boundary particles included (volume `dx²/β`, their own velocity),
//! so a moving wall or body feeds its velocity into the divergence. Weighting by the neighbour's volume
//! rather than its mass lets a water neighbour of an air particle count as the space it fills, which
//! keeps the 1000:1 density jump sharp (summation density would smear it).
//!
//! With the wall pressure model (see [`super::boundary_force`]) a boundary particle counts twice: it
//! stands for the mirror image of the fluid particle, moving at `2 v_k − v_a`, so `v_a − v_mirror =
//! 2 (v_a − v_k)`; this makes the continuity and the wall pressure term an energy-conserving pair.
//!
//! **Density diffusion** (optional, `physics.density_diffusion` = δ; Molteni & Colagrossi 2009, with
//! the hydrostatic correction of Fourtakas et al. 2019):
//!
//! `D_a = 2 δ h c0 Σ_b V_b (ρ_b − ρ_a − ρ0 g·(r_b − r_a)/c0²) (−(1/r) dW/dr)`
//!
//! over the fluid neighbours `b` of the same fluid (across the interface the density jumps 1000:1 by
//! design; boundary particles carry no density). It damps the density noise the pressure term is blind
//! to (a pressure alternating from particle to particle exerts no force on a full support) and
//! acoustic noise; the correction leaves the hydrostatic density gradient `ρ0 g/c0²` (the linearised
//! equation of state) untouched, so a still column does not diffuse towards uniform density (which
//! would pull a free surface down).
//!
//! Measured (ours): the still tank with air (dx = 0.025, 0.6 s of settling, 1 s): the alternating
//! pressure of the water's first rows under the interface (−170 Pa, +825 Pa against 122 and 368
//! hydrostatic) is gone, max speed 0.128 → 0.056 m/s; the acoustic standing wave keeps its period
//! (+1.98 → +2.00 % of `2L/c`) and loses 85 % of its amplitude over 50 periods (18 % without); the
//! free piston (`"minimum"`, dx = 0.01): period 121.7 → 122.1 ms, amplitude 99.9 → 99.7 % over the
//! run. The sum does not conserve the particles' volume `Σ m/ρ` (it loses
//! `∝ Σ V_a V_b (ρ_b − ρ_a)²/(ρ_a ρ_b)`, second order in the noise): in the still tank the air's
//! volume shrinks 0.15 % (its pressure +215 Pa against +117 without diffusion). With
//! `pressure_reference = "minimum"` nothing resists that drift (a uniform compression changes
//! `P − P_min` by nothing) and the still tank's air compressed by 3 % (+4.4 kPa) in 1.6 s: there
//! turn the diffusion off (`physics.density_diffusion = 0`).

use crate::kernel::WendlandC2;
use crate::math::{Real, Vector};

/// One neighbour's contribution to `dρ_a/dt / ρ_a`: `V_b (v_a − v_b)·∇_a W_ab` [1/s].
#[inline(always)]
pub fn divergence_term(volume_b: Real, v_ab: Vector, grad_w: Vector) -> Real {
    volume_b * v_ab.dot(grad_w)
}

/// `Σ_b V_b (ρ_b − ρ_a − G·(r_b − r_a)) grad_shape(r_ab)` over the neighbours `list` of particle `a`
/// that belong to its fluid, with `G = ρ0 g/c0²` its hydrostatic density gradient; times
/// `−2 δ h c0 · grad_scale` it is the density diffusion `D_a` (module doc). Fields as
/// `(pos, rho, vol, fluid)`. The scalar statement of the formula; the continuity pass evaluates it
/// in the same two-lane loop as the divergence, held to this by a unit test.
pub fn fluid_diffusion(
    kernel: WendlandC2,
    a: usize,
    list: &[u32],
    hydrostatic_gradient: Vector,
    (pos, rho, vol, fluid): (&[Vector], &[Real], &[Real], &[u16]),
) -> Real {
    let (x_a, rho_a, f_a) = (pos[a], rho[a], fluid[a]);
    let mut sum = 0.0;
    for &b in list {
        let b = b as usize;
        if fluid[b] != f_a {
            continue;
        }
        let r_ba = pos[b] - x_a;
        let jump = rho[b] - rho_a - hydrostatic_gradient.dot(r_ba);
        sum += vol[b] * jump * kernel.grad_shape(r_ba.length());
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 9 × 9 lattice (spacing `dx`, h = 1.6 dx) with density `rho(x)`, all of fluid 0 except where
    /// `fluid(x)` says otherwise; returns the diffusion sum of particle `a` (40 the centre, 76 the
    /// middle of the top row, whose support the lattice cuts in half like a free surface).
    fn diffusion_sum(
        a: usize,
        rho: impl Fn(Vector) -> Real,
        fluid: impl Fn(Vector) -> u16,
        gradient: Vector,
    ) -> Real {
        let dx = 0.01;
        let kernel = WendlandC2::new(1.6 * dx);
        let pos: Vec<Vector> = (0..81)
            .map(|i| Vector::new((i % 9) as Real - 4.0, (i / 9) as Real - 4.0) * dx)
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
        let g = Vector::new(0.0, -1000.0 * 9.81 / 900.0);
        let hydrostatic = |x: Vector| 1003.0 + g.dot(x);
        // Without the correction the top row of the column diffuses towards the denser rows below
        // (sum > 0, so D > 0: the column would expand and lift its surface) ...
        let uncorrected = diffusion_sum(76, hydrostatic, |_| 0, Vector::ZERO);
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
        let checker = |x: Vector| {
            let (i, j) = ((x.x / 0.01).round() as i64, (x.y / 0.01).round() as i64);
            1000.0 + if (i + j) % 2 == 0 { 1.0 } else { -1.0 }
        };
        assert!(diffusion_sum(40, checker, |_| 0, Vector::ZERO) < 0.0);
    }

    #[test]
    fn diffusion_ignores_other_fluids() {
        // Air above y > 0.005 m: the 1000:1 jump must not diffuse.
        let rho = |x: Vector| if x.y > 0.005 { 1.2 } else { 1000.0 };
        let fluid = |x: Vector| u16::from(x.y > 0.005);
        let s = diffusion_sum(40, rho, fluid, Vector::ZERO);
        assert!(s.abs() < 1e-12, "{s}");
    }
}
