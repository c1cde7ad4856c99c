//! Pressure and interface terms of the momentum equation (Monaghan & Rafiee 2013; Yan et al. 2015,
//! eq. 2.2):
//!
//! `dv_a/dt = −Σ_b m_b [ (P_a + P_b)/(ρ_a ρ_b) + R_ab + Π_ab ] ∇_a W_ab + boundary forces + g`
//!
//! The symmetric `(P_a + P_b)/(ρ_a ρ_b)` follows from the Lagrangian with the volume-weighted
//! continuity equation; it keeps the force on a light particle beside a heavy one bounded, and
//! conserves momentum pair by pair. `b` runs over fluid particles of every fluid.
//!
//! **Gauge pressures** (ours, `physics.gauge_pressure`, default on, with the wall band of
//! [`super::boundary_force`]): the pressure term takes `P − P_bg` for every fluid pair and
//! `(P_a⁺ + P_k − 2 P_bg)` for the band; the equation of state still gives absolute pressures (clamped
//! at zero, so a gauge pressure is never below `−P_bg`). A uniform background has no net force in the
//! continuum, and none on a complete support — which the band makes of every support beside a wall —
//! but on a lattice it acts as the pair potential `(2 P/ρ) V W(r)`, and a square lattice is a saddle
//! of it: linearised about the lattice, a Bloch wave q has `ω² = (2P/ρ) V λ(q)`,
//! `λ` the least eigenvalue of `D(q) = Σ_b (1 − cos q·r_b) ∇∇W(r_b)` (pressure response included; the
//! continuity term is blind to it). For Wendland C2 at h = 1.6 dx, `λ = −0.0160/dx⁴` at
//! `q = (0, π/dx)`: alternate lattice columns sliding along each other (negative for every h/dx
//! from 1.2 to 2.5 except a window near 2.0), growing at `γ = 0.179 √(P/ρ)/dx`. With water at
//! `P_bg = 0`, `P/ρ` ≤ 6 m²/s²; with air at `P_atm`, 84,000 m²/s²: γ = 5,200 /s at dx = 0.01 m.
//! Measured on absolute pressures, `piston` at dx = 0.01 with the piston held and no settling:
//! the columns beside the tube walls (seeded there) slide in alternation, growing at 4,520 /s
//! (h = 1.6 dx; 2,320 /s at 1.8 dx against 2,880 predicted, 5,370 /s at 1.3 dx against 7,240; none
//! at 2.0 dx), max speed 88 m/s within 0.05 s and the air at 1.08–2.76 ρ0. On gauge pressures:
//! 2.5e-4 m/s, air within 4.2e-5 of ρ0 (also after the default settling). The still tank with air
//! (dx = 0.025, 1 s): kinetic energy 0.24–3.6 J/m → 0.003–0.03 J/m, air 1.178–1.233 → 1.1999–1.2024
//! kg/m³. With `P_bg = 0` nothing changes.
//!
//! Interface term (form ours, physics.md §4), only between particles of different fluids:
//! `R_ab = ε (|P_a − P_bg| + |P_b − P_bg|)/(ρ_a ρ_b)` — on gauge pressures, because on absolute ones it
//! would add a false repulsion of about `ε P_bg`. Default ε = 0 (see the case's `physics.interface_epsilon`).

use crate::math::Real;

/// `(P_a + P_b) · f`: the pressure part of the bracket, `(P_a + P_b)/(ρ_a ρ_b)` for `f = 1/(ρ_a ρ_b)`.
/// The pass uses `f = V_b = m_b/ρ_b` (the bracket times `m_b ρ_a`) and divides the sum by `ρ_a` once,
/// so there is no division per pair.
#[inline(always)]
pub fn pressure_term(p_a: Real, p_b: Real, f: Real) -> Real {
    (p_a + p_b) * f
}

/// `R_ab` for a pair of different fluids, from gauge pressures `pg_a = P_a − P_bg`, `pg_b`, with the
/// same factor `f` as [`pressure_term`] (`R_ab` itself for `f = 1/(ρ_a ρ_b)`).
#[inline(always)]
pub fn interface_term(epsilon: Real, pg_a: Real, pg_b: Real, f: Real) -> Real {
    epsilon * (pg_a.abs() + pg_b.abs()) * f
}
