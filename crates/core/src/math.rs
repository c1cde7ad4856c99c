//! Scalars and 2D vectors: `Real = f64`, `Vector = glam::DVec2`, and the few helpers the physics needs.

/// The floating-point type of all solver state.
pub type Real = f64;
/// A 2D vector (positions in m, velocities in m/s, ...).
pub type Vector = glam::DVec2;

/// Standard gravity [m/s²].
pub const G: Real = 9.81;
/// Standard atmospheric pressure [Pa].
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

/// Distance from point `p` to the segment `[a, b]` [m].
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

/// The least-squares solution `x` of the overdetermined system `A x ≈ b` (`A` with `rows ≥ cols`,
/// stored row by row in `a`), by Householder QR: numerically sound where the normal equations are
/// not (the method of fundamental solutions of [`crate::theory::bubble`] is ill-conditioned). Both
/// `a` and `b` are overwritten. A column that is (numerically) zero gives a zero component.
pub fn least_squares(a: &mut [Real], b: &mut [Real], rows: usize, cols: usize) -> Vec<Real> {
    assert!(rows >= cols && a.len() == rows * cols && b.len() == rows);
    let mut diag = vec![0.0; cols];
    for k in 0..cols {
        // The reflector that zeroes column k below the diagonal.
        let norm = (k..rows)
            .map(|i| a[i * cols + k].powi(2))
            .sum::<Real>()
            .sqrt();
        if norm == 0.0 {
            continue;
        }
        let alpha = if a[k * cols + k] > 0.0 { -norm } else { norm };
        a[k * cols + k] -= alpha;
        let vnorm2 = (k..rows).map(|i| a[i * cols + k].powi(2)).sum::<Real>();
        diag[k] = alpha;
        if vnorm2 == 0.0 {
            continue;
        }
        for j in k + 1..cols {
            let s = (k..rows)
                .map(|i| a[i * cols + k] * a[i * cols + j])
                .sum::<Real>()
                / vnorm2;
            for i in k..rows {
                a[i * cols + j] -= 2.0 * s * a[i * cols + k];
            }
        }
        let s = (k..rows).map(|i| a[i * cols + k] * b[i]).sum::<Real>() / vnorm2;
        for i in k..rows {
            b[i] -= 2.0 * s * a[i * cols + k];
        }
    }
    // Back substitution with R (its diagonal in `diag`, above it in `a`).
    let mut x = vec![0.0; cols];
    for k in (0..cols).rev() {
        if diag[k] == 0.0 {
            continue;
        }
        let s = (k + 1..cols).map(|j| a[k * cols + j] * x[j]).sum::<Real>();
        x[k] = (b[k] - s) / diag[k];
    }
    x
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

    #[test]
    fn least_squares_fits_a_line_exactly_and_in_the_mean() {
        // Points on y = 2 + 3 t are fitted exactly.
        let ts = [0.0, 1.0, 2.0, 5.0];
        let mut a: Vec<Real> = ts.iter().flat_map(|&t| [1.0, t]).collect();
        let mut b: Vec<Real> = ts.iter().map(|&t| 2.0 + 3.0 * t).collect();
        let x = least_squares(&mut a, &mut b, 4, 2);
        assert!((x[0] - 2.0).abs() < 1e-13 && (x[1] - 3.0).abs() < 1e-13);
        // The mean of (1, 2, 6) is the least-squares constant: 3.
        let (mut a, mut b) = (vec![1.0; 3], vec![1.0, 2.0, 6.0]);
        assert!((least_squares(&mut a, &mut b, 3, 1)[0] - 3.0).abs() < 1e-14);
    }
}
