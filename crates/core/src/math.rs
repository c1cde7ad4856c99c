//! Scalars and 2D vectors: `Real = f64`, `Vector = glam::DVec2`, and the few helpers the physics needs.

/// The floating-point type of all solver state.
pub type Real = f64;
/// A 2D vector (positions in m, velocities in m/s, ...).
pub type Vector = glam::DVec2;

/// Standard gravity [m/s²].
pub const G: Real = 9.81;
/// Standard atmospheric pressure \[Pa\].
pub const P_ATM: Real = 101_325.0;

/// The z component of the 2D cross product `a × b`.
#[inline]
pub fn cross(a: Vector, b: Vector) -> Real {
    a.x * b.y - a.y * b.x
}

/// `ẑ × a`: `a` turned by +90°.
#[inline]
pub fn perp(a: Vector) -> Vector {
    Vector::new(-a.y, a.x)
}

/// Distance from point `p` to the segment `[a, b]` \[m\].
pub fn distance_to_segment(p: Vector, a: Vector, b: Vector) -> Real {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + t * ab)).length()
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
        let a = Vector::new(1.0, 2.0);
        let b = Vector::new(-3.0, 0.5);
        assert_eq!(cross(a, b), perp(a).dot(b));
        assert_eq!(
            distance_to_segment(Vector::new(0.5, 1.0), Vector::ZERO, Vector::X),
            1.0
        );
        assert_eq!(
            distance_to_segment(Vector::new(2.0, 0.0), Vector::ZERO, Vector::X),
            1.0
        );
    }
}
