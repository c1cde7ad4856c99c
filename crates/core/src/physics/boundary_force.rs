//! Boundary force particles (Monaghan & Kajtar 2009, eqs. 3.1–3.3).
//!
//! Acceleration of fluid particle a due to boundary particle k, `r = |r_ak|`, `q = r/h`:
//!
//! `f_ak = (K/β) (r_ak/r²) Φ(q) · 2 m_k/(m_a + m_k)`,
//! `Φ(q) = (1.77/32)(1 + 5q/2 + 2q²)(2 − q)⁵` for `q < 2` (a 1D Wendland C4 profile, `Φ(0) = 1.77`).
//!
//! The reaction `−m_a f_ak` acts on k: equal, opposite and along the line of centres, so linear and
//! angular momentum are conserved and a body receives the exact reaction.
//!
//! **Wall pressure** (ours, `physics.wall_pressure`, default on): a wall is a band of boundary
//! particles on the fluid lattice, three layers deep behind the wall line — for a wall along the
//! lattice, the mirror image of the fluid. They enter the pressure term as fluid particles of volume
//! `V_k = dx²` carrying the pressure and density of the fluid particle they act on plus the hydrostatic
//! part of the mirror, `−Σ_k V_k (P_a + P_k)/ρ_a ∇_a W_ak` with `P_k = P_a + ρ_a g·(r_k − r_a)`, both clamped at zero, and the continuity
//! equation with the mirror's relative velocity (see [`super::continuity`]). A particle beside a
//! straight wall then sees a complete, symmetric support and the pressure term balances it at any
//! pressure. With the repulsive force alone the balance holds for one layer at one pressure only: on a
//! half lattice (h = 1.6 dx, β = 2) the next layer keeps 0.18 P/(ρ dx) of push toward the wall, which
//! under a background P_bg = P_atm compressed the air beside the walls of the still tank to 1.6 ρ0.
//!
//! The band's term takes pressures relative to the reference pressure of
//! `physics.pressure_reference` (default `P_bg`), `−Σ_k V_k (P_a⁺ + P_k − 2 P_ref)/ρ_a ∇_a W_ak`, as
//! the fluid pairs do (see [`super::momentum`] for why: on absolute pressures at `P_bg = P_atm` the
//! square lattice of the air is unstable to alternate columns sliding along each other, which walls
//! seed). On `P − P_bg` the band then holds a fluid below the background by pulling it (down to
//! `P = 0` absolute), as the atmosphere behind it would push it.
//! Measured on the held piston (dx = 0.01, 4 ms): gauge pressures in the band term alone (fluid pairs
//! absolute) blew the first column through the wall within 1.1 ms (233 m/s), the band term on
//! absolute pressures projected on the wall normal within 1.2 ms (459 m/s): the instability is in the
//! fluid's own lattice, not in the band.
//!
//! **Interpolated mirror images** (ours, `physics.wall_interpolation`, default off; see
//! [`super::mirror_pass`]). The band gives each boundary particle the pressure and velocity of the
//! fluid particle `a` that sees it, so `a`'s mirror neighbourhood moves rigidly with `a`: for a
//! strain normal to the wall (the fluid compressed against it) the relative velocity of `a` and
//! the mirror of a neighbour `b` is taken as `2 v_a` in place of `v_a + v_b`, and the pressure as
//! `P_a` in place of `P_b`. The layers beside a wall are then too soft, and a closed box acts as if
//! longer by about 0.34 dx per wall. Measured on the acoustic standing wave (crates/cli/tests/
//! acoustic.rs, water, `P_bg = P_atm`, h = 1.6 dx, period error against `2L/c`): L = 40 dx +1.98 %,
//! L = 80 dx +0.94 % (the same at L = 0.8 m, dx = 0.01 and L = 0.4 m, dx = 0.005), second mode at
//! L = 40 dx +2.76 %: a wall part 1.72 % × (40 dx/L) and a lattice part 0.26 % × (k/k₁)² (the
//! infinite lattice predicts 0.42 %); the settled box is exactly at ρ0 (no offset), α = 0.01 does
//! not help (+2.24 %, and the wave decays to 0.08 in 50 periods), nor does a 2.5× smaller time
//! step (+2.005 % over 20 periods). With the option each boundary particle with a mirror point
//! (its reflection across the nearest point of its wall line or body outline, inside the fluid)
//! takes the fluid's pressure and velocity interpolated there by linear moving least squares (after
//! the fixed ghost particles of Marrone et al. 2011; velocity reflected, free slip), plus the
//! hydrostatic difference: period +0.61 % on `"background"`, +0.615 % on `"minimum"`, L = 80 dx
//! +0.45 %, second mode +1.30 %. Interpolating only the pressure gives −9.6 % (and growth), only the
//! velocity −0.88 %: both must go together. Not the default: the pair terms are no longer exact
//! conjugates, and the free piston (`"minimum"`, dx = 0.01, the piston flush with the tube walls)
//! gains energy on it — turning points 0.4580 / 0.5383 m, then 0.4568 / 0.5460 m, half period
//! 63.9 ms, and an air particle escaped past the piston at 0.26 s (on the tube walls alone:
//! 0.4584 / 0.5411, period 131.8 ms against 124.8 without and 117.05 in theory). The still tank
//! with air (dx = 0.025, 1 s, `"minimum"`): probes −2.34 / −1.03 / −0.62 % (−0.70 / −0.07 / −0.06
//! without), max speed 0.32 m/s, 0 crossings.
//!
//! The same rigid neighbourhood misses a strain along a wall: with own values the band adds
//! nothing to `∂v_t/∂t` (t along the wall), so on the lattice the first column beside a wall gets
//! 0.73 of it, the second 0.971 (h = 1.6 dx). The free piston's air column (10 columns at dx =
//! 0.01) should then take 94.0 % of its geometric compression into its density, 97.0 % at
//! dx = 0.005; measured at the turning points (`"minimum"`): 93.4 % / 93.8 % and 96.2 % / 96.8 %.
//! That softens the air by about 6 % (3 %) — half the piston's period excess, +6.6 % at dx = 0.01
//! and +3.4 % at 0.005. The rest was the load the piston received: 93.9 % of `W (P − P_bg)` held
//! over air at +10 kPa (96.5 % at dx = 0.005), lost at the corners where the piston meets the tube
//! walls, whose bands took part of the air's vertical push; with those wall particles counted as
//! the piston's (`Simulation::adopt_wall_particles`) 98.8 %, and the free piston's half period is
//! +3.9 % (60.8 ms) at dx = 0.01.
//!
//! With the term on, the long-range repulsion is not needed (K = 0 by default). A **hard core** keeps
//! fluid out of walls and bodies: the same profile with its own length `h_c = 0.45 dx` (range 0.9 dx,
//! so it is zero at rest, where the first fluid layer lies 1.0 dx from the band's first row) and a
//! stiff `K_core` (10 c0² by default: at c0² a 20 m/s splash in the dam break went through a wall):
//! `f_core = (K_core/β)(r_ak/r²)Φ(r/h_c)·2m_k/(m_a+m_k)`.

use crate::kernel::WendlandC2;
use crate::math::{Real, Vector};

/// `Φ(q)`, zero for `q ≥ 2`.
#[inline(always)]
pub fn phi(q: Real) -> Real {
    if q >= 2.0 {
        return 0.0;
    }
    let s = 2.0 - q;
    let s2 = s * s;
    (1.77 / 32.0) * (1.0 + 2.5 * q + 2.0 * q * q) * s2 * s2 * s
}

/// `f_ak / (K/β · mass factor)`: `(r_ak/r²) Φ(r/h)` [1/m]; zero outside the support.
#[inline(always)]
pub fn shape(r_ak: Vector, r2: Real, inv_h: Real) -> Vector {
    let r = r2.sqrt();
    r_ak * (phi(r * inv_h) / r2)
}

/// The mass factor `2 m_k/(m_a + m_k)`.
#[inline(always)]
pub fn mass_factor(m_a: Real, m_k: Real) -> Real {
    2.0 * m_k / (m_a + m_k)
}

/// `K_eq · 2m_k/(m_a+m_k) / (P/ρ)` that holds the first fluid layer at `gap = d/dx` from a straight
/// wall row in a uniform pressure, for kernel `h/dx` and `β` boundary particles per fluid spacing;
/// with the wall pressure model the band's three lattice rows lie at y = 0, −dx, −2dx (the fluid's
/// exact mirror when `gap = 1`), without it the wall is the one repulsive row. Negative where the
/// pressure alone pushes the layer off the wall.
pub fn balance_ratio(gap: Real, h_over_dx: Real, beta: Real, wall_pressure: bool) -> Real {
    let dx = 1.0;
    let k = WendlandC2::new(h_over_dx * dx);
    let reach = (2.0 * h_over_dx).ceil() as i32 + 1;
    // Average over the particle's lateral offsets against the boundary particles.
    let offsets = 8;
    let mut ratio = 0.0;
    for o in 0..offsets {
        let xa = (o as Real + 0.5) / offsets as Real * dx / beta;
        let a = Vector::new(xa, gap * dx);
        // Fluid: the half lattice y = gap + j dx, j ≥ 0, x = xa + i dx.
        let mut grad_y = 0.0;
        for j in 0..=reach {
            for i in -reach..=reach {
                let b = Vector::new(xa + i as Real * dx, (gap + j as Real) * dx);
                let r_ab = a - b;
                if r_ab.length_squared() > 0.0 {
                    grad_y += dx * dx * k.grad_w(r_ab).y;
                }
            }
        }
        // Wall: y = 0, x = n dx/β.
        let mut wall_y = 0.0;
        let nb = (reach as Real * beta).ceil() as i32 + 2;
        for n in -nb..=nb {
            let r_ak = a - Vector::new(n as Real * dx / beta, 0.0);
            wall_y += shape(r_ak, r_ak.length_squared(), 1.0 / k.h).y / beta;
        }
        if wall_pressure {
            // The band: lattice rows at y = 0, −dx, −2dx under the wall's repulsive row, spacing dx.
            for row in 0..3 {
                for i in -reach..=reach {
                    let r_ak = a - Vector::new(xa + i as Real * dx, -(row as Real) * dx);
                    grad_y += dx * dx * k.grad_w(r_ak).y;
                }
            }
        }
        ratio += 2.0 * grad_y / wall_y;
    }
    ratio / offsets as Real
}

/// The gap `d/dx` at which a wall of strength `ratio = K · 2m_k/(m_a+m_k) / (P/ρ)` holds the fluid,
/// limited to `[min_gap, max_gap]` (a non-positive pressure gives `max_gap`).
pub fn balance_gap(
    ratio: Real,
    h_over_dx: Real,
    beta: Real,
    wall_pressure: bool,
    min_gap: Real,
    max_gap: Real,
) -> Real {
    if ratio.is_nan() || ratio <= 0.0 || ratio.is_infinite() {
        return max_gap;
    }
    // balance_ratio increases with the gap: bisect.
    let (mut lo, mut hi) = (min_gap, max_gap);
    if balance_ratio(lo, h_over_dx, beta, wall_pressure) >= ratio {
        return min_gap;
    }
    if balance_ratio(hi, h_over_dx, beta, wall_pressure) <= ratio {
        return max_gap;
    }
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if balance_ratio(mid, h_over_dx, beta, wall_pressure) < ratio {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phi_is_the_wendland_c4_profile() {
        assert!((phi(0.0) - 1.77).abs() < 1e-12);
        assert_eq!(phi(2.0), 0.0);
        assert!(phi(1.0) > phi(1.5));
    }

    #[test]
    fn balance_matches_the_prototype_table() {
        // The prototype's table (h = 1.5 dx, β = 2): 0.28 (0.5), 0.71 (1.0), 2.66 (1.5), 19.8 (2.0).
        for (gap, expected) in [(0.5, 0.28), (1.0, 0.71), (1.5, 2.66), (2.0, 19.8)] {
            let r = balance_ratio(gap, 1.5, 2.0, false);
            assert!(
                (r / expected - 1.0).abs() < 0.08,
                "gap {gap}: {r} vs {expected}"
            );
        }
        let d = balance_gap(
            balance_ratio(1.3, 1.5, 2.0, false),
            1.5,
            2.0,
            false,
            0.5,
            2.5,
        );
        assert!((d - 1.3).abs() < 1e-6);
        // With the wall pressure model (the mirror band) the pressure alone balances the first layer at
        // 1.0 dx: the repulsion left to supply is under 1 % of what the repulsion alone needs (0.71).
        let r = balance_ratio(1.0, 1.6, 2.0, true);
        let alone = balance_ratio(1.0, 1.6, 2.0, false);
        assert!(r.abs() < 0.01 * alone, "{r} vs {alone}");
    }
}
