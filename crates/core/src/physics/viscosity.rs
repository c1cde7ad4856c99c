//! Artificial viscosity (Monaghan 1992), for approaching pairs only:
//!
//! `Π_ab = −α h c̄_ab (v_ab·r_ab) / (ρ̄_ab (r_ab² + 0.01 h²))` when `v_ab·r_ab < 0`, else 0,
//!
//! with `c̄`, `ρ̄` the arithmetic means of the pair. It enters the momentum bracket beside the pressure
//! term, so it conserves linear and angular momentum. Which pairs it acts on is the case's
//! `physics.viscosity_pairs` ("all", or "same-fluid" so the air is not damped by the water).

use crate::math::Real;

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_approaching_pairs_are_damped() {
        assert_eq!(pi_ab(0.1, 1.0, 1.0, 0.01, 10.0, 1000.0), 0.0);
        let pi = pi_ab(0.1, -1.0, 1.0, 0.01, 10.0, 1000.0);
        assert!((pi - 0.1 * 10.0 / (1000.0 * 1.01)).abs() < 1e-18);
    }
}
