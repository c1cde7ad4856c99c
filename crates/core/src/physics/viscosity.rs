//! Artificial viscosity (Monaghan 1992), for approaching pairs only:
//!
//! `Π_ab = −α h c̄_ab (v_ab·r_ab) / (ρ̄_ab (r_ab² + 0.01 h²))` when `v_ab·r_ab < 0`, else 0,
//!
//! with `c̄`, `ρ̄` the arithmetic means of the pair. It enters the momentum bracket beside the pressure
//! term ([`super::momentum`]), so it conserves linear and angular momentum. Defaults:
//! `physics.viscosity_alpha` α = 0.05, `physics.viscosity_pairs = "all"` (or `"same-fluid"`, so the
//! air is not damped by the water).

use crate::math::Real;
use wide::f64x2;

/// Which particle pairs the artificial viscosity acts on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum ViscosityPairs {
    /// Every fluid pair.
    All,
    /// Only pairs of the same fluid.
    SameFluid,
}

/// `Π_ab` [m²/s²/(kg/m³)]; `vr = v_ab·r_ab`, `r2 = |r_ab|²`, `alpha_h = α h`, `eta2 = 0.01 h²`.
/// Branch-free (`min(vr, 0)`): in a pair loop the sign of `vr` is a coin toss the branch predictor
/// loses half the time, which costs more than the division.
#[inline(always)]
pub fn pi_ab(alpha_h: Real, vr: Real, r2: Real, eta2: Real, c_mean: Real, rho_mean: Real) -> Real {
    -alpha_h * c_mean * vr.min(0.0) / (rho_mean * (r2 + eta2))
}

/// [`pi_ab`] of two neighbours (for the pair loops), the same operations lane by lane; held to it
/// by a unit test.
#[inline(always)]
pub fn pi_ab_x2(
    alpha_h: f64x2,
    vr: f64x2,
    r2: f64x2,
    eta2: f64x2,
    c_mean: f64x2,
    rho_mean: f64x2,
) -> f64x2 {
    -alpha_h * c_mean * vr.fast_min(f64x2::ZERO) / (rho_mean * (r2 + eta2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_approaching_pairs_are_damped() {
        assert_eq!(pi_ab(0.1, 1.0, 1.0, 0.01, 10.0, 1000.0), 0.0);
        let pi = pi_ab(0.1, -1.0, 1.0, 0.01, 10.0, 1000.0);
        assert!((pi - 0.1 * 10.0 / (1000.0 * 1.01)).abs() < 1e-18);
    }

    /// Lane by lane the scalar formula, bit for bit, for approaching and receding pairs.
    #[test]
    fn two_lane_form_is_the_scalar_form() {
        let mut rnd = crate::math::uniform(9);
        for _ in 0..200 {
            let [vr0, vr1] = [0; 2].map(|_| rnd() - 0.5);
            let [r0, r1, c0, c1, rho0, rho1] = [0; 6].map(|_| 0.5 + rnd());
            let (alpha_h, eta2) = (0.05 * rnd(), 0.01 * rnd());
            let x2 = |a, b| f64x2::new([a, b]);
            let got = pi_ab_x2(
                f64x2::splat(alpha_h),
                x2(vr0, vr1),
                x2(r0, r1),
                f64x2::splat(eta2),
                x2(c0, c1),
                x2(rho0, rho1),
            );
            let want = [
                pi_ab(alpha_h, vr0, r0, eta2, c0, rho0),
                pi_ab(alpha_h, vr1, r1, eta2, c1, rho1),
            ];
            assert_eq!(got.to_array(), want);
        }
    }
}
