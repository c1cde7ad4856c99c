//! The elliptical drop (Monaghan & Rafiee 2013, appendix), a check of the core that needs
//! no second fluid.
//!
//! A drop of radius R, no gravity, a central force `−Ω² r` per unit mass, started with
//! `v = σ0 (x, −y)` and pressure `Q (1 − r²/R²)`, `Q = ρ R² (σ0² + Ω²)/2`, stays an ellipse whose
//! semi-axes obey `ȧ = σ a`, `ḃ = −σ b`, `σ̇ = (σ² + Ω²)(b² − a²)/(a² + b²)`, with `a = b = R` and
//! `σ = σ0` at t = 0. With R = σ0 = Ω = 1 the first maximum is `a ≈ 1.93` at `t ≈ 1.21`.

use airwater_core::math::Real;

/// The elliptical drop (Monaghan & Rafiee 2013, appendix): a drop of radius R under a
/// central force `−Ω² r` per unit mass, started with `v = σ0 (x, −y)`. Its semi-axes obey
/// `ȧ = σ a`, `ḃ = −σ b`, `σ̇ = (σ² + Ω²)(b² − a²)/(a² + b²)`, `a = b = R`, `σ = σ0` at t = 0.
/// Returns `(t, a, b, σ)` every `dt` up to `t_end`, by fourth-order Runge–Kutta.
pub fn elliptical_drop(
    radius: Real,
    sigma0: Real,
    omega: Real,
    t_end: Real,
    dt: Real,
) -> Vec<(Real, Real, Real, Real)> {
    let w2 = omega * omega;
    let f = |y: [Real; 3]| {
        let [a, b, s] = y;
        [
            s * a,
            -s * b,
            (s * s + w2) * (b * b - a * a) / (a * a + b * b),
        ]
    };
    let mut y = [radius, radius, sigma0];
    let mut t = 0.0;
    let mut out = vec![(t, y[0], y[1], y[2])];
    let n = (t_end / dt).ceil() as usize;
    for _ in 0..n {
        let add = |y: [Real; 3], k: [Real; 3], s: Real| {
            [y[0] + s * k[0], y[1] + s * k[1], y[2] + s * k[2]]
        };
        let k1 = f(y);
        let k2 = f(add(y, k1, dt / 2.0));
        let k3 = f(add(y, k2, dt / 2.0));
        let k4 = f(add(y, k3, dt));
        for i in 0..3 {
            y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        t += dt;
        out.push((t, y[0], y[1], y[2]));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elliptical_drop_first_maximum() {
        // Monaghan & Rafiee (2013): with R = σ0 = Ω = 1 the first maximum is a ≈ 1.93 at t ≈ 1.21.
        let sol = elliptical_drop(1.0, 1.0, 1.0, 2.0, 1e-4);
        let (t, a, b, _) = sol
            .iter()
            .cloned()
            .max_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap();
        assert!((a - 1.93).abs() < 0.01, "a_max = {a}");
        assert!((t - 1.21).abs() < 0.01, "t_max = {t}");
        // Incompressible: the area π a b is conserved.
        assert!((a * b - 1.0).abs() < 1e-9);
    }
}
