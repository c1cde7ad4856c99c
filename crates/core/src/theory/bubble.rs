//! The rising bubble (physics.md §9.1): a circular air bubble of radius R released from rest in water, no
//! surface tension, density ratio about 1000.
//!
//! - **Start**: the buoyancy `(ρ_w − ρ_a) g πR²` accelerates the bubble's own mass `ρ_a πR²` and the added
//!   mass of a circular cylinder in 2D, which equals the displaced mass `ρ_w πR²` (potential flow), so
//!   the centroid starts with `a0 = g (ρ_w − ρ_a)/(ρ_w + ρ_a)`, just under g, and rises as
//!   `y_c ≈ y_0 + a0 t²/2`. This holds only while the bubble is still nearly round and slow: we fit over
//!   `t ≤ 0.5 √(R/g)` (the bubble has then risen `a0 t²/2 ≈ R/8`).
//! - **Later**: the bubble becomes a cap that rises steadily at the 2D Davies–Taylor speed
//!   `U = ½ √(g R_c)`, `R_c` the radius of curvature of its nose. Davies & Taylor's (1950) argument in
//!   2D: near the nose the water flows as past a circular cylinder, surface speed `q = 2 U sin θ`, and
//!   the cap's surface is at constant pressure, so `½ q² = g R_c (1 − cos θ)`; for small θ,
//!   `2 U² θ² = g R_c θ²/2`, hence `U = ½ √(g R_c)` (the same steps with a sphere, `q = (3/2) U sin θ`,
//!   give their 3D `(2/3) √(g R_c)`).

use crate::math::Real;

/// Initial centroid acceleration `g (ρ_w − ρ_a)/(ρ_w + ρ_a)` [m/s²] of a 2D bubble of density `rho_air`
/// [kg/m³] in water of density `rho_water` [kg/m³] under gravity `g` [m/s²], upward.
pub fn initial_acceleration(rho_water: Real, rho_air: Real, g: Real) -> Real {
    g * (rho_water - rho_air) / (rho_water + rho_air)
}

/// Early centroid height `y_0 + a0 t²/2` [m] at time `t` [s], from `y0` [m] with acceleration `a0`
/// [m/s²].
pub fn early_height(y0: Real, a0: Real, t: Real) -> Real {
    y0 + 0.5 * a0 * t * t
}

/// End of the window over which the `t²` law is fitted, `0.5 √(R/g)` [s], for a bubble of radius `radius`
/// [m] under gravity `g` [m/s²].
pub fn fit_window(radius: Real, g: Real) -> Real {
    0.5 * (radius / g).sqrt()
}

/// The 2D Davies–Taylor rise speed of a cap bubble `½ √(g R_c)` [m/s], for a nose of radius of curvature
/// `nose_radius` [m] under gravity `g` [m/s²].
pub fn cap_rise_speed(nose_radius: Real, g: Real) -> Real {
    0.5 * (g * nose_radius).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_values() {
        // a0 = 9.81 · 998.8/1001.2 = 9.78648 m/s² for ρ_a = 1.2; exactly g/3 for a ratio of 2.
        assert!((initial_acceleration(1000.0, 1.2, 9.81) - 9.786_484).abs() < 1e-6);
        assert!((initial_acceleration(2.0, 1.0, 9.0) - 3.0).abs() < 1e-15);
        // y = 0.3 + 0.5 · 9.8 · 0.1² = 0.349.
        assert!((early_height(0.3, 9.8, 0.1) - 0.349).abs() < 1e-15);
        // R = 0.1 m: 0.5 √(0.1/9.81) = 0.5 √0.0101937 = 0.5 · 0.1009638 = 0.0504819 s.
        assert!((fit_window(0.1, 9.81) - 0.050_481_9).abs() < 1e-7);
        // R_c = 0.1 m: ½ √0.981 = 0.495227 m/s.
        assert!((cap_rise_speed(0.1, 9.81) - 0.495_227).abs() < 1e-6);
        // Over the window the bubble rises a0 t²/2 = a0 R/(8 g) ≈ R/8.
        let t = fit_window(0.1, 9.81);
        let rise = early_height(0.0, initial_acceleration(1000.0, 1.2, 9.81), t);
        assert!((rise - 0.1 / 8.0).abs() < 1e-4);
    }
}
