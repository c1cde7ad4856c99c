//! The smoothing kernel: Wendland C2 (Wendland 1995; Dehnen & Aly 2012).
//!
//! `W(r, h) = σ · (1 − q/2)⁴ (1 + 2q)` for `q = r/h ≤ 2`, zero beyond, support radius `2h`, with
//! `σ = 7/(4π h²)` in two dimensions ([`WendlandC2::new`]) and `21/(16π h³)` in three
//! ([`WendlandC2::new_3d`]). `dW/dr = −σ · (5q/h) (1 − q/2)³`.
//! Its gradient with respect to particle a is `∇_a W_ab = (r_ab / r) dW/dr`, `r_ab = r_a − r_b`.

use crate::math::{Real, Vector};
use std::f64::consts::PI;
use wide::f64x2;

/// Wendland C2 kernel of smoothing length `h`, in 2D or 3D (its normalisation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WendlandC2 {
    /// Smoothing length \[m\].
    pub h: Real,
    inv_h: Real,
    /// σ: 7/(4π h²) [1/m²] in 2D, 21/(16π h³) [1/m³] in 3D.
    norm: Real,
}

impl WendlandC2 {
    /// A kernel of smoothing length `h` \[m\].
    pub fn new(h: Real) -> Self {
        Self {
            h,
            inv_h: 1.0 / h,
            norm: 7.0 / (4.0 * PI * h * h),
        }
    }

    /// The three-dimensional kernel of smoothing length `h` \[m\].
    pub fn new_3d(h: Real) -> Self {
        Self {
            h,
            inv_h: 1.0 / h,
            norm: 21.0 / (16.0 * PI * h * h * h),
        }
    }

    /// The kernel of smoothing length `h` \[m\] in the space of `V` (its normalisation).
    pub fn of<V: Vector>(h: Real) -> Self {
        if V::DIM == 3 {
            Self::new_3d(h)
        } else {
            Self::new(h)
        }
    }

    /// Support radius `2h` \[m\].
    #[inline]
    pub fn support(&self) -> Real {
        2.0 * self.h
    }

    /// `q = r/h` and `1 − q/2` within the support, `None` beyond it.
    #[inline]
    fn inside(&self, r: Real) -> Option<(Real, Real)> {
        let q = r * self.inv_h;
        if q >= 2.0 {
            None
        } else {
            Some((q, 1.0 - 0.5 * q))
        }
    }

    /// `W(r)` [1/m²].
    #[inline]
    pub fn w(&self, r: Real) -> Real {
        let Some((q, s)) = self.inside(r) else {
            return 0.0;
        };
        let s2 = s * s;
        self.norm * s2 * s2 * (1.0 + 2.0 * q)
    }

    /// `(1/r) dW/dr` [1/m⁴]: multiply by `r_ab` to get `∇_a W_ab`. Finite at `r = 0`.
    #[inline]
    pub fn dw_dr_over_r(&self, r: Real) -> Real {
        let Some((_, s)) = self.inside(r) else {
            return 0.0;
        };
        -self.norm * 5.0 * self.inv_h * self.inv_h * s * s * s
    }

    /// The constant factor of `(1/r) dW/dr = grad_scale · grad_shape(r)`: `−35/(4π h⁴)` [1/m⁴]. A pair
    /// loop sums `grad_shape` terms and multiplies by this once per particle.
    #[inline]
    pub fn grad_scale(&self) -> Real {
        -self.norm * 5.0 * self.inv_h * self.inv_h
    }

    /// 1/h [1/m].
    #[inline(always)]
    pub fn inv_h(&self) -> Real {
        self.inv_h
    }

    /// The shape of `(1/r) dW/dr`: `(1 − q/2)³`, for `r` inside the support (the caller has checked
    /// `r < 2h`; no second test here).
    #[inline(always)]
    pub fn grad_shape(&self, r: Real) -> Real {
        let s = 1.0 - 0.5 * self.inv_h * r;
        s * s * s
    }

    /// [`grad_shape`](Self::grad_shape) of two distances at once (the two lanes of an SSE2
    /// register, for the pair loops), operation for operation, held at zero beyond the support: the
    /// neighbour lists reach a skin beyond it, and those pairs get no term.
    #[inline(always)]
    pub fn grad_shape_x2(&self, r: f64x2) -> f64x2 {
        let s = (f64x2::ONE - f64x2::splat(0.5 * self.inv_h) * r).fast_max(f64x2::ZERO);
        s * s * s
    }

    /// `dW/dr` [1/m³].
    #[inline]
    pub fn dw_dr(&self, r: Real) -> Real {
        r * self.dw_dr_over_r(r)
    }

    /// `∇_a W_ab` for `r_ab = r_a − r_b` [1/m³ in 2D].
    #[inline]
    pub fn grad_w<V: Vector>(&self, r_ab: V) -> V {
        r_ab * self.dw_dr_over_r(r_ab.length())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec2;

    /// Σ_b V_b W_ab and Σ_b V_b ∇W_ab over a full square lattice around a particle.
    fn lattice_moments(h_over_dx: Real) -> (Real, Vec2) {
        let dx = 0.01;
        let k = WendlandC2::new(h_over_dx * dx);
        let n = (2.0 * h_over_dx).ceil() as i32 + 2;
        let a = Vec2::ZERO;
        let mut sum = 0.0;
        let mut grad = Vec2::ZERO;
        for i in -n..=n {
            for j in -n..=n {
                let b = Vec2::new(i as Real, j as Real) * dx;
                let r_ab = a - b;
                sum += dx * dx * k.w(r_ab.length());
                grad += dx * dx * k.grad_w(r_ab);
            }
        }
        (sum, grad * k.h)
    }

    #[test]
    fn partition_of_unity_and_zero_gradient_on_a_lattice() {
        // h = 1.6 dx is the default (Σ V W = 1.0042): 1.5 dx misses by 0.51 %, 1.3 dx by 1.05 %.
        for h_over_dx in [1.6, 2.0] {
            let (sum, grad_h) = lattice_moments(h_over_dx);
            assert!(
                (sum - 1.0).abs() < 0.005,
                "h/dx = {h_over_dx}: Σ V W = {sum}"
            );
            assert!(
                grad_h.length() < 1e-6,
                "h/dx = {h_over_dx}: |Σ V ∇W| h = {}",
                grad_h.length()
            );
        }
    }

    /// The 3D kernel on a full cubic lattice at h = 1.6 dx (146 neighbours): a partition of
    /// unity within 0.5 % (1.0027) and `Σ V r_ab·∇W = −3`, the dimension, within 0.1 % (−2.9997).
    #[test]
    fn the_3d_kernel_on_a_cubic_lattice() {
        use glam::DVec3;
        let dx = 0.01;
        let k = WendlandC2::new_3d(1.6 * dx);
        let (mut sum, mut div, mut neighbours) = (0.0, 0.0, 0);
        for i in -5..=5 {
            for j in -5..=5 {
                for l in -5..=5 {
                    let r_ab = -DVec3::new(i as Real, j as Real, l as Real) * dx;
                    let v = dx * dx * dx;
                    sum += v * k.w(r_ab.length());
                    div += v * r_ab.dot(k.grad_w(r_ab));
                    neighbours += usize::from(r_ab.length() < k.support() && r_ab != DVec3::ZERO);
                }
            }
        }
        assert!((sum - 1.0).abs() < 0.005, "Σ V W = {sum}");
        assert!((div + 3.0).abs() < 0.003, "Σ V r·∇W = {div}");
        // 146 lattice points within 2h, against the sphere's 4/3 π (3.2)³ = 137.
        let continuum = 4.0 / 3.0 * PI * (k.support() / dx).powi(3);
        assert!(
            (neighbours as Real / continuum - 1.0).abs() < 0.1,
            "{neighbours} neighbours"
        );
    }

    #[test]
    fn normalised_in_the_continuum() {
        // ∫ W dA = 1 by a fine radial quadrature.
        let k = WendlandC2::new(1.0);
        let n = 20_000;
        let dr = 2.0 / n as Real;
        let integral: Real = (0..n)
            .map(|i| {
                let r = (i as Real + 0.5) * dr;
                2.0 * PI * r * k.w(r) * dr
            })
            .sum();
        assert!((integral - 1.0).abs() < 1e-8, "∫W = {integral}");
        let k = WendlandC2::new_3d(1.0);
        let volume: Real = (0..n)
            .map(|i| {
                let r = (i as Real + 0.5) * dr;
                4.0 * PI * r * r * k.w(r) * dr
            })
            .sum();
        assert!((volume - 1.0).abs() < 1e-8, "∫W dV = {volume}");
    }

    #[test]
    fn derivative_matches_finite_difference() {
        let k = WendlandC2::new(0.015);
        for r in [0.001, 0.01, 0.02, 0.029] {
            let e = 1e-8;
            let fd = (k.w(r + e) - k.w(r - e)) / (2.0 * e);
            assert!((fd - k.dw_dr(r)).abs() < 1e-5 * k.dw_dr(r).abs().max(1.0));
        }
        for r in [0.0, 0.001, 0.015, 0.029] {
            let split = k.grad_scale() * k.grad_shape(r);
            assert!((split - k.dw_dr_over_r(r)).abs() <= 1e-14 * k.dw_dr_over_r(r).abs());
        }
        // The two-lane shape is the scalar one bit for bit inside the support, zero beyond it.
        for (r0, r1) in [(0.0, 0.001), (0.015, 0.0299), (0.029, 0.031), (0.05, 0.0)] {
            let got = k.grad_shape_x2(f64x2::new([r0, r1])).to_array();
            let want = [r0, r1].map(|r| {
                if r < k.support() {
                    k.grad_shape(r)
                } else {
                    0.0
                }
            });
            assert_eq!(got, want, "{r0} {r1}");
        }
        assert_eq!(k.w(0.031), 0.0);
        assert_eq!(k.dw_dr(0.031), 0.0);
    }
}
