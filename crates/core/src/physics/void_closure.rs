//! Void closure (ours): the push of the subtracted reference pressure, given back where a support
//! beside the air is not full.
//!
//! The pressure term takes `P − P_ref` ([`super::momentum`]), so that the air's lattice is stable at
//! the atmosphere. On a complete support a uniform pressure exerts no force, and nothing is lost;
//! on a support with a hole in it (a void of no particle a dx or two wide between the air and a
//! thin jet of water) the absolute pressure `P_ref` would push the particles into the hole, and the
//! offset takes that push away, so a void, once open, stays. This term gives it back in proportion
//! to how empty the support is:
//!
//! `dv_a/dt += −C s_a (2 P_ref/ρ_a) Σ_b V_b ∇_a W_ab`,  `s_a = clamp((S_full − S_a)/(S_full − S_empty), 0, 1)`
//!
//! with the kernel sum `S_a = Σ_b V_b W_ab` (the particle itself included; fluid neighbours at
//! `V_b = m_b/ρ_b`, the wall band's particles at their boundary volume) and the sum over the same
//! neighbours. `−Σ_b V_b ∇_a W_ab` points from the full side of the support to the empty one, and
//! `2 P_ref V_b/ρ_a` is what the pair term `m_b (P_a + P_b)/(ρ_a ρ_b)` loses to the offset for a
//! pair at `P_ref`: at `C s_a = 1` the particle feels the absolute pressure's push. Only for a particle
//! with a gas particle in its support (a water surface without air is free, and its support is
//! empty by right), and only with a positive reference. On the square lattice at h = 1.6 dx the
//! sum is 1.004 in the bulk, 0.764 beside a gap of one row and 0.735 beside a wider one (a flat
//! free surface), lower at a void's corners and on a particle left in it: the closure sets in
//! below `S_full = 0.90` (room for the bulk's disorder) and is whole from `S_empty = 0.72` (a
//! free surface facing a void). It leaves the bulk and every interface as they are. Like shifting
//! it is not a pair term, and it does not conserve momentum: the push on the particles around a
//! closed void sums to zero only as far as the kernel's gradient sum does (a hole of 16 particles
//! beside water gained a net momentum of 5.8 % of its particles' `Σ m |v|` while it closed).
//! Nothing of it points into a wall: its component towards the band's own gradient sum
//! `Σ_k V_k ∇_a W_ak` is taken out, and so is its component into the wall of every boundary
//! particle within [`AT_WALL`] `h` ([`off_the_wall`]). A support the band does not fill (a band
//! too thin, a corner) is empty on the wall's side, and that is not a void to be closed: air over
//! a band of one row, pushed there, went through it. `physics.void_closure` is `C`, default 1
//! (0 for none), bounded 0 to 4.
//! The measurements behind the thresholds and `C` are in docs/method.md.

use crate::math::{Real, Vector};

/// A support at least this full feels no closure.
pub const FULL: Real = 0.90;
/// A support at most this full feels the whole closure.
pub const EMPTY: Real = 0.72;
/// A particle within this many `h` of a boundary particle is at the wall (1.2 dx at h = 1.6 dx;
/// one resting beside a wall is 1 dx from the band's first row): no push into it.
pub const AT_WALL: Real = 0.75;

/// `s_a`: how empty the support of kernel sum `kernel_sum` is, from 0 (full) to 1.
#[inline]
pub fn emptiness(kernel_sum: Real) -> Real {
    ((FULL - kernel_sum) / (FULL - EMPTY)).clamp(0.0, 1.0)
}

/// The factor of `Σ_b V_b ∇_a W_ab` in `dv_a/dt`: `−C s_a 2 P_ref/ρ_a` (0 where nothing acts).
#[inline]
pub fn factor(coefficient: Real, kernel_sum: Real, p_ref: Real, rho_a: Real) -> Real {
    -coefficient * emptiness(kernel_sum) * 2.0 * p_ref / rho_a
}

/// The push `push` less its component into a boundary of normal `normal` (pointing into the
/// fluid), where it has one: a support that the wall band does not fill (a corner, a box that is
/// not a whole number of spacings, a band too thin for the kernel) is empty on the wall's side,
/// and that is not a void to be closed.
#[inline]
pub fn off_the_wall<V: Vector>(push: V, normal: V) -> V {
    let into = push.dot(normal);
    if into < 0.0 {
        push - normal * (into / normal.length_squared())
    } else {
        push
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_support_feels_nothing_an_empty_one_all() {
        assert_eq!(emptiness(1.004), 0.0);
        assert_eq!(emptiness(FULL), 0.0);
        assert_eq!(emptiness(EMPTY), 1.0);
        assert_eq!(emptiness(0.5), 1.0);
        assert!((emptiness(0.5 * (FULL + EMPTY)) - 0.5).abs() < 1e-12);
        assert_eq!(factor(1.0, 0.5, 1e5, 1.0), -2e5);
        assert_eq!(factor(0.0, 0.5, 1e5, 1.0), 0.0);
    }

    #[test]
    fn the_push_keeps_only_what_does_not_point_into_a_wall() {
        use crate::math::Vec2;
        let floor = Vec2::Y;
        assert_eq!(
            off_the_wall(Vec2::new(3.0, -5.0), floor),
            Vec2::new(3.0, 0.0)
        );
        assert_eq!(
            off_the_wall(Vec2::new(3.0, 5.0), floor),
            Vec2::new(3.0, 5.0)
        );
        // A corner: the floor, then the wall at the right.
        let push = off_the_wall(Vec2::new(3.0, -5.0), floor);
        assert_eq!(off_the_wall(push, -Vec2::X), Vec2::ZERO);
    }
}
