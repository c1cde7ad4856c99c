//! The air pocket trapped under a catamaran's wet deck.
//!
//! Once the side hulls reach the water the air beneath cannot escape and is compressed quickly, so
//! adiabatically: `p V^γ = p_0 V_0^γ`, with p the absolute pressure and V the pocket's volume, in 2D its
//! area per metre of span [m²/m]. These functions compare a measured series of `(V, p_abs)` with that
//! adiabat: its prediction `p(V) = p_0 (V_0/V)^γ`, the relative deviation of `p V^γ` from its first value,
//! and the effective polytropic exponent n of a least-squares fit `ln p = c − n ln V` (n = γ when the air
//! neither leaks nor exchanges heat; a leak makes the pressure rise more slowly, n < γ).

use crate::analysis::fit_polynomial;
use airwater_core::math::Real;

/// The adiabatic pressure `p_0 (V_0/V)^γ` [Pa, absolute] at volume `v` [m²/m], from `p0` \[Pa\] at `v0`
/// [m²/m], with the ratio of specific heats `gamma` [-].
pub fn adiabatic_pressure(p0: Real, v0: Real, v: Real, gamma: Real) -> Real {
    p0 * (v0 / v).powf(gamma)
}

/// The adiabatic invariant `p V^γ` [Pa (m²/m)^γ] for absolute pressure `p` \[Pa\] and volume `v` [m²/m].
pub fn adiabatic_invariant(p: Real, v: Real, gamma: Real) -> Real {
    p * v.powf(gamma)
}

/// For each sample `(V [m²/m], p_abs [Pa])` of `series`, the relative deviation [-] of `p V^γ` from the
/// first sample's, `(p V^γ)/(p_0 V_0^γ) − 1`.
pub fn relative_deviations(series: &[(Real, Real)], gamma: Real) -> Vec<Real> {
    let Some(&(v0, p0)) = series.first() else {
        return Vec::new();
    };
    series
        .iter()
        .map(|&(v, p)| (p / p0) * (v / v0).powf(gamma) - 1.0)
        .collect()
}

/// The largest `|(p V^γ)/(p_0 V_0^γ) − 1|` [-] over `series` of `(V [m²/m], p_abs [Pa])`; `None` when it
/// is empty.
pub fn max_relative_deviation(series: &[(Real, Real)], gamma: Real) -> Option<Real> {
    relative_deviations(series, gamma)
        .into_iter()
        .map(Real::abs)
        .reduce(Real::max)
}

/// The exponent n [-] of the least-squares fit `p ∝ V^{−n}` to `series` of `(V [m²/m], p_abs [Pa])`;
/// `None` with fewer than two distinct volumes.
pub fn polytropic_exponent(series: &[(Real, Real)]) -> Option<Real> {
    let (ln_v, ln_p): (Vec<Real>, Vec<Real>) =
        series.iter().map(|&(v, p)| (v.ln(), p.ln())).unzip();
    fit_polynomial(&ln_v, &ln_p, 1).map(|fit| -fit.coeffs[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adiabat_hand_values() {
        // Halving the volume of air at 101 325 Pa: p = 101 325 · 2^1.4 = 101 325 · e^(1.4 ln 2)
        // = 101 325 · 2.639016 = 267 398.4 Pa.
        let p = adiabatic_pressure(101_325.0, 0.02, 0.01, 1.4);
        assert!((p - 267_398.4).abs() < 0.5, "{p}");
        assert!(
            (adiabatic_invariant(p, 0.01, 1.4) / adiabatic_invariant(101_325.0, 0.02, 1.4) - 1.0)
                .abs()
                < 1e-14
        );
    }

    #[test]
    fn deviation_and_exponent_of_synthetic_series() {
        // An exact adiabat deviates by round-off only and has n = 1.4.
        let adiabat: Vec<(Real, Real)> = (0..20)
            .map(|i| {
                let v = 0.02 * (1.0 - 0.03 * i as Real);
                (v, adiabatic_pressure(1e5, 0.02, v, 1.4))
            })
            .collect();
        assert!(max_relative_deviation(&adiabat, 1.4).unwrap() < 1e-13);
        assert!((polytropic_exponent(&adiabat).unwrap() - 1.4).abs() < 1e-12);
        // An isothermal series p V = const: p V^1.4 = p0 V0 · V^0.4, so at V = V0/2 the deviation is
        // 2^−0.4 − 1 = −0.242142; n = 1.
        let isothermal: Vec<(Real, Real)> = [1.0, 0.75, 0.5]
            .iter()
            .map(|&f| (0.02 * f, 1e5 / f))
            .collect();
        let dev = relative_deviations(&isothermal, 1.4);
        assert_eq!(dev[0], 0.0);
        assert!((dev[2] - (0.5f64.powf(0.4) - 1.0)).abs() < 1e-14);
        assert!((max_relative_deviation(&isothermal, 1.4).unwrap() - 0.242_142).abs() < 1e-6);
        assert!((polytropic_exponent(&isothermal).unwrap() - 1.0).abs() < 1e-12);
        assert_eq!(max_relative_deviation(&[], 1.4), None);
    }
}
