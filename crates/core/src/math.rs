//! Scalars and vectors: `Real = f64`; the [`Vector`] trait over `Vec2 = glam::DVec2` and
//! `Vec3 = glam::DVec3`, which the solver is generic over (the dimension is the vector type); and
//! the few helpers the physics needs.

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Range, Sub, SubAssign};

/// The floating-point type of all solver state.
pub type Real = f64;
/// A 2D vector (positions in m, velocities in m/s, ...).
pub type Vec2 = glam::DVec2;
/// A 3D vector.
pub type Vec3 = glam::DVec3;
/// Standard gravity [m/s²].
pub const G: Real = 9.81;
/// Standard atmospheric pressure \[Pa\].
pub const P_ATM: Real = 101_325.0;

/// The z component of the 2D cross product `a × b`.
#[inline]
pub fn cross(a: Vec2, b: Vec2) -> Real {
    a.x * b.y - a.y * b.x
}

/// `ẑ × a`: `a` turned by +90°.
#[inline]
pub fn perp(a: Vec2) -> Vec2 {
    Vec2::new(-a.y, a.x)
}

/// Distance from point `p` to the segment `[a, b]` \[m\].
pub fn distance_to_segment(p: Vec2, a: Vec2, b: Vec2) -> Real {
    (p - closest_on_segment(p, a, b)).length()
}

/// The point of the segment `a`–`b` nearest to `p`.
pub fn closest_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Vec2 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    a + t * ab
}

/// A position or velocity in the solver's space: [`Vec2`] or [`Vec3`]. Everything the solver does
/// to a vector is glam's operation, or written here once per dimension, so the 2D instance runs the
/// same arithmetic in the same order as a solver written for 2D alone.
pub trait Vector:
    Copy
    + Debug
    + Default
    + PartialEq
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Neg<Output = Self>
    + Mul<Real, Output = Self>
    + Div<Real, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign<Real>
    + serde::Serialize
    + serde::de::DeserializeOwned
{
    /// Number of components.
    const DIM: usize;
    /// The zero vector.
    const ZERO: Self;
    /// An angular quantity (angular velocity, torque, `a × b`): the z component in 2D, a vector in 3D.
    type Spin: Copy
        + Debug
        + Default
        + PartialEq
        + Send
        + Sync
        + Add<Output = Self::Spin>
        + Sub<Output = Self::Spin>
        + AddAssign
        + Mul<Real, Output = Self::Spin>;
    /// A rigid body in this space.
    type Body: crate::bodies::RigidBody<Self>;
    /// Two vectors in the lanes of SSE2 registers, for the pair loops.
    type X2: crate::physics::lanes::Lanes<Self>;
    /// The ranges of the rows of cells around a cell: `(2 REACH + 1)^(DIM − 1)` of them.
    type Rows: IntoIterator<Item = Range<usize>> + AsRef<[Range<usize>]> + Debug + PartialEq;
    /// The zero of [`Vector::Spin`].
    const SPIN_ZERO: Self::Spin;
    /// Scalar product.
    fn dot(self, o: Self) -> Real;
    /// Squared length.
    fn length_squared(self) -> Real;
    /// Length.
    fn length(self) -> Real;
    /// Unit vector along `self`.
    fn normalize(self) -> Self;
    /// Component-wise minimum.
    fn min(self, o: Self) -> Self;
    /// Component-wise maximum.
    fn max(self, o: Self) -> Self;
    /// All components `v`.
    fn splat(v: Real) -> Self;
    /// True when every component is finite.
    fn is_finite(self) -> bool;
    /// Component `i`.
    fn axis(self, i: usize) -> Real;
    /// The vector of components `f(0), f(1), ...`.
    fn from_axes(f: impl FnMut(usize) -> Real) -> Self;
    /// `a × b`.
    fn cross(self, o: Self) -> Self::Spin;
    /// Component `i` of an angular quantity (2D: only z, `i = 2`, is not zero).
    fn spin_axis(s: Self::Spin, i: usize) -> Real;
    /// `|a × b|`: `|b|` times the distance of `b` from the line along a unit `a`.
    fn cross_length(self, o: Self) -> Real;
    /// `ω × r`: the velocity of the point `r` of a body turning at `ω` about the origin.
    fn spin_cross(w: Self::Spin, r: Self) -> Self;
    /// The rows of cells around a cell, the `k`-th from `f(k)`.
    fn rows(f: impl FnMut(usize) -> Range<usize>) -> Self::Rows;
    /// True when `lo ≤ self ≤ hi` in every component (false for NaN).
    fn within(self, lo: Self, hi: Self) -> bool;
}

macro_rules! glam_common {
    () => {
        const ZERO: Self = Self::ZERO;
        #[inline(always)]
        fn dot(self, o: Self) -> Real {
            Self::dot(self, o)
        }
        #[inline(always)]
        fn length_squared(self) -> Real {
            Self::length_squared(self)
        }
        #[inline(always)]
        fn length(self) -> Real {
            Self::length(self)
        }
        #[inline(always)]
        fn normalize(self) -> Self {
            Self::normalize(self)
        }
        #[inline(always)]
        fn min(self, o: Self) -> Self {
            Self::min(self, o)
        }
        #[inline(always)]
        fn max(self, o: Self) -> Self {
            Self::max(self, o)
        }
        #[inline(always)]
        fn splat(v: Real) -> Self {
            Self::splat(v)
        }
        #[inline(always)]
        fn is_finite(self) -> bool {
            Self::is_finite(self)
        }
        #[inline(always)]
        fn axis(self, i: usize) -> Real {
            self[i]
        }
    };
}

impl Vector for Vec2 {
    const DIM: usize = 2;
    type Spin = Real;
    type Body = crate::bodies::Body;
    type X2 = crate::physics::lanes::VecX2;
    type Rows = [Range<usize>; crate::neighbours::ROWS];
    const SPIN_ZERO: Real = 0.0;
    glam_common!();
    #[inline(always)]
    fn from_axes(mut f: impl FnMut(usize) -> Real) -> Self {
        let x = f(0);
        Self::new(x, f(1))
    }
    #[inline(always)]
    fn cross(self, o: Self) -> Real {
        cross(self, o)
    }
    #[inline(always)]
    fn cross_length(self, o: Self) -> Real {
        cross(self, o).abs()
    }
    fn spin_axis(s: Real, i: usize) -> Real {
        if i == 2 { s } else { 0.0 }
    }
    #[inline(always)]
    fn spin_cross(w: Real, r: Self) -> Self {
        w * perp(r)
    }
    #[inline(always)]
    fn rows(f: impl FnMut(usize) -> Range<usize>) -> Self::Rows {
        std::array::from_fn(f)
    }
    #[inline(always)]
    fn within(self, lo: Self, hi: Self) -> bool {
        self.x >= lo.x && self.y >= lo.y && self.x <= hi.x && self.y <= hi.y
    }
}

impl Vector for Vec3 {
    const DIM: usize = 3;
    type Spin = Vec3;
    type Body = crate::rigid3::Body3;
    type X2 = crate::physics::lanes::VecX3;
    type Rows = [Range<usize>; crate::neighbours::ROWS * crate::neighbours::ROWS];
    const SPIN_ZERO: Vec3 = Vec3::ZERO;
    glam_common!();
    #[inline(always)]
    fn from_axes(mut f: impl FnMut(usize) -> Real) -> Self {
        let (x, y) = (f(0), f(1));
        Self::new(x, y, f(2))
    }
    #[inline(always)]
    fn cross(self, o: Self) -> Vec3 {
        Vec3::cross(self, o)
    }
    #[inline(always)]
    fn cross_length(self, o: Self) -> Real {
        Vec3::cross(self, o).length()
    }
    fn spin_axis(s: Vec3, i: usize) -> Real {
        s[i]
    }
    #[inline(always)]
    fn spin_cross(w: Vec3, r: Self) -> Self {
        w.cross(r)
    }
    #[inline(always)]
    fn rows(f: impl FnMut(usize) -> Range<usize>) -> Self::Rows {
        std::array::from_fn(f)
    }
    #[inline(always)]
    fn within(self, lo: Self, hi: Self) -> bool {
        self.x >= lo.x
            && self.y >= lo.y
            && self.z >= lo.z
            && self.x <= hi.x
            && self.y <= hi.y
            && self.z <= hi.z
    }
}

/// For tests: a pseudo-random generator of numbers in [0, 1) (a 64-bit LCG) from `seed`.
#[cfg(test)]
pub(crate) fn uniform(seed: u64) -> impl FnMut() -> Real {
    let mut s = seed;
    move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as Real / (1u64 << 53) as Real
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cross_and_perp_agree() {
        let a = Vec2::new(1.0, 2.0);
        let b = Vec2::new(-3.0, 0.5);
        assert_eq!(cross(a, b), perp(a).dot(b));
        assert_eq!(
            distance_to_segment(Vec2::new(0.5, 1.0), Vec2::ZERO, Vec2::X),
            1.0
        );
        assert_eq!(
            distance_to_segment(Vec2::new(2.0, 0.0), Vec2::ZERO, Vec2::X),
            1.0
        );
    }
}
