//! Pressure and interface terms of the momentum equation (Monaghan & Rafiee 2013; Yan et al. 2015,
//! eq. 2.2):
//!
//! `dv_a/dt = −Σ_b m_b [ (P_a + P_b)/(ρ_a ρ_b) + R_ab + Π_ab ] ∇_a W_ab + boundary forces + g`
//!
//! The symmetric `(P_a + P_b)/(ρ_a ρ_b)` follows from the Lagrangian with the volume-weighted
//! continuity equation; it keeps the force on a light particle beside a heavy one bounded, and
//! conserves momentum pair by pair. `b` runs over fluid particles of every fluid.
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
