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

use crate::math::{Real, Vector};

/// One neighbour's contribution to `dρ_a/dt / ρ_a`: `V_b (v_a − v_b)·∇_a W_ab` [1/s].
#[inline(always)]
pub fn divergence_term(volume_b: Real, v_ab: Vector, grad_w: Vector) -> Real {
    volume_b * v_ab.dot(grad_w)
}
