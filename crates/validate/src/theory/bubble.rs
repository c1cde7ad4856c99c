//! The rising bubble: a circular air bubble of radius R released from rest in water, no
//! surface tension, density ratio about 1000.
//!
//! - **Start**: the buoyancy `(ρ_w − ρ_a) g πR²` accelerates the bubble's own mass `ρ_a πR²` and the added
//!   mass of a circular cylinder in 2D, which equals the displaced mass `ρ_w πR²` (potential flow), so
//!   the centroid starts with `a0 = g (ρ_w − ρ_a)/(ρ_w + ρ_a)`, just under g, and rises as
//!   `y_c ≈ y_0 + a0 t²/2`. This holds only while the bubble is still nearly round and slow: we fit over
//!   `t ≤ 0.5 √(R/g)` (the bubble has then risen `a0 t²/2 ≈ R/8`). That is open water: in a tank the
//!   walls add mass ([`added_mass_coefficient_in_tank`], potential flow): 8.9 % for the bubble case
//!   as placed (R = 0.1 m, 0.3 m above the bottom of a 1 m square tank: 8.99 m/s², not 9.79).
//!   (Weakly compressible water feels the walls only after sound has crossed to them and back: with
//!   c = 30 m/s, 13 ms for the bottom, 27 ms for the sides, against the 50 ms fit.)
//! - **Later**: the bubble becomes a cap that rises steadily at the 2D Davies–Taylor speed
//!   `U = ½ √(g R_c)`, `R_c` the radius of curvature of its nose. Davies & Taylor's (1950) argument in
//!   2D: near the nose the water flows as past a circular cylinder, surface speed `q = 2 U sin θ`, and
//!   the cap's surface is at constant pressure, so `½ q² = g R_c (1 − cos θ)`; for small θ,
//!   `2 U² θ² = g R_c θ²/2`, hence `U = ½ √(g R_c)` (the same steps with a sphere, `q = (3/2) U sin θ`,
//!   give their 3D `(2/3) √(g R_c)`).

use airwater_core::math::{Real, Vec2};

/// Initial centroid acceleration `g (ρ_w − ρ_a)/(ρ_w + ρ_a)` [m/s²] of a 2D bubble of density `rho_air`
/// [kg/m³] in water of density `rho_water` [kg/m³] under gravity `g` [m/s²], upward.
pub fn initial_acceleration(rho_water: Real, rho_air: Real, g: Real) -> Real {
    g * (rho_water - rho_air) / (rho_water + rho_air)
}

/// Early centroid height `y_0 + a0 t²/2` \[m\] at time `t` \[s\], from `y0` \[m\] with acceleration `a0`
/// [m/s²].
pub fn early_height(y0: Real, a0: Real, t: Real) -> Real {
    y0 + 0.5 * a0 * t * t
}

/// End of the window over which the `t²` law is fitted, `0.5 √(R/g)` \[s\], for a bubble of radius `radius`
/// \[m\] under gravity `g` [m/s²].
pub fn fit_window(radius: Real, g: Real) -> Real {
    0.5 * (radius / g).sqrt()
}

/// The 2D Davies–Taylor rise speed of a cap bubble `½ √(g R_c)` [m/s], for a nose of radius of curvature
/// `nose_radius` \[m\] under gravity `g` [m/s²].
pub fn cap_rise_speed(nose_radius: Real, g: Real) -> Real {
    0.5 * (g * nose_radius).sqrt()
}

/// The added-mass coefficient `C` of a circular bubble of radius `radius` centred at `centre` in a
/// closed rectangular tank `[lo, hi]` full of water: its centroid starts with `g/C` where the air's
/// own inertia is neglected (`C = 1` in unbounded water), so walls near the bubble slow its start.
///
/// At `t = 0` the water is at rest, so its acceleration is `∇ψ`, `ψ = ∂φ/∂t` harmonic; on the bubble
/// the pressure is uniform, so Bernoulli gives `ψ = −g y + const` there; on the walls `∂ψ/∂n = 0`.
/// The bubble's boundary moves with the water, so its centroid accelerates as
/// `(1/πR²) ∮ (y − y_c) ∂ψ/∂n ds` (`n` out of the bubble). In unbounded water `ψ = −g R² (y − y_c)/r²`
/// and that is `g`. In a tank the walls act as image bubbles; to leading order in `R²` the images
/// add a uniform `∂ψ/∂y = −ε D` to the bubble's own dipole `D`, so `D (1 + ε) = g` and the centroid
/// starts at `g (1 − ε)/(1 + ε)` (the unit test checks the full solution against that).
///
/// Solved by the method of fundamental solutions: `ψ = c₀ + Σ q_j ln|x − s_j|` with sources on a
/// circle of radius `R/2` inside the bubble and on a rectangle around the tank; the boundary
/// conditions are met in least squares at three points per source. Checked against the image
/// lattice (to 10⁻⁶ for a bubble at the centre of a square tank, R up to a tenth of its side) and
/// the open-water limit; a bubble nearer a wall than about its radius is not checked.
pub fn added_mass_coefficient_in_tank(lo: Vec2, hi: Vec2, centre: Vec2, radius: Real) -> Real {
    use std::f64::consts::TAU;
    let size = hi - lo;
    let (n_in, n_side) = (48usize, 64usize);
    let margin = 0.3 * size.min_element();
    // Sources: inside the bubble, then around the tank (a rectangle `margin` outside it).
    let mut sources: Vec<Vec2> = (0..n_in)
        .map(|j| {
            let a = TAU * j as Real / n_in as Real;
            centre + 0.5 * radius * Vec2::new(a.cos(), a.sin())
        })
        .collect();
    let ring = |n: usize, off: Real| -> Vec<(Vec2, Vec2, Real)> {
        // `n` points per side on the rectangle `off` outside the tank: (point, outward normal, length).
        let (a, b) = (lo - Vec2::splat(off), hi + Vec2::splat(off));
        let corners = [a, Vec2::new(b.x, a.y), b, Vec2::new(a.x, b.y)];
        (0..4)
            .flat_map(|s| {
                let (p, q) = (corners[s], corners[(s + 1) % 4]);
                let normal = -airwater_core::math::perp((q - p).normalize());
                let len = (q - p).length() / n as Real;
                (0..n).map(move |k| (p + (q - p) * ((k as Real + 0.5) / n as Real), normal, len))
            })
            .collect()
    };
    sources.extend(ring(n_side, margin).into_iter().map(|(p, _, _)| p));
    // Collocation: the bubble (ψ = −(y − y_c), in units of g) and the walls (∂ψ/∂n = 0), each row
    // weighted by the square root of its share of the boundary.
    let n_c = 3 * n_in;
    let w = (TAU * radius / n_c as Real).sqrt();
    let bubble: Vec<(Vec2, Real, Real)> = (0..n_c)
        .map(|i| {
            let t = TAU * (i as Real + 0.5) / n_c as Real;
            let x = centre + radius * Vec2::new(t.cos(), t.sin());
            (x, w, -(x.y - centre.y))
        })
        .collect();
    let walls: Vec<(Vec2, Vec2, Real)> = ring(3 * n_side, 0.0)
        .into_iter()
        .map(|(x, normal, len)| (x, normal, len.sqrt()))
        .collect();
    let flux = |d: Vec2, n: Vec2| d.dot(n) / d.length_squared();
    let q = super::fundamental_solutions(&sources, &bubble, &walls, |d| d.length().ln(), flux);
    // The centroid's acceleration (per unit g), by the trapezoidal rule (spectral on a circle).
    let m = 512;
    let mut acc = 0.0;
    for i in 0..m {
        let t = TAU * i as Real / m as Real;
        let e = Vec2::new(t.cos(), t.sin());
        let x = centre + radius * e;
        let dpsi_dr: Real = sources
            .iter()
            .zip(&q)
            .map(|(s, q)| q * flux(x - *s, e))
            .sum();
        acc += radius * e.y * dpsi_dr * radius * TAU / m as Real;
    }
    let area = std::f64::consts::PI * radius * radius;
    area / acc
}

/// Initial centroid acceleration [m/s²] of the bubble of [`added_mass_coefficient_in_tank`], upward,
/// with the air's own mass: `(ρ_a + C ρ_w) a0 = (ρ_w − ρ_a) g` (which is [`initial_acceleration`]
/// for `C = 1`).
pub fn initial_acceleration_in_tank(
    lo: Vec2,
    hi: Vec2,
    centre: Vec2,
    radius: Real,
    rho_water: Real,
    rho_air: Real,
    g: Real,
) -> Real {
    let c = added_mass_coefficient_in_tank(lo, hi, centre, radius);
    g * (rho_water - rho_air) / (rho_air + c * rho_water)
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

    #[test]
    fn tank_walls_add_mass_as_their_images_say() {
        // A bubble of radius a at the centre of a unit square tank: the walls' images form the unit
        // lattice, flipped in sign on odd rows (a horizontal wall mirrors the dipole), and to leading
        // order C = (1 + ε)/(1 − ε) with ε = a² Σ (−1)ⁿ (m² − n²)/(m² + n²)²; summing over m first,
        // Σ_m (m² − n²)/(m² + n²)² = −π² csch²(πn) for n ≠ 0 and π²/3 for n = 0, so
        // ε/a² = π²/3 + 2π² Σ_{n≥1} (−1)ⁿ⁺¹ csch²(πn) = 3.437593.
        let s = std::f64::consts::PI.powi(2) / 3.0
            + 2.0
                * std::f64::consts::PI.powi(2)
                * (1..20)
                    .map(|n| {
                        let sh = (std::f64::consts::PI * n as Real).sinh();
                        (if n % 2 == 1 { 1.0 } else { -1.0 }) / (sh * sh)
                    })
                    .sum::<Real>();
        assert!((s - 3.437_593).abs() < 1e-6);
        let (lo, hi, c) = (Vec2::ZERO, Vec2::ONE, Vec2::splat(0.5));
        for (a, tol) in [(0.05, 1e-4), (0.1, 1e-3)] {
            let e = s * a * a;
            let images = (1.0 + e) / (1.0 - e);
            let full = added_mass_coefficient_in_tank(lo, hi, c, a);
            assert!(
                (full - images).abs() < tol * (images - 1.0),
                "a {a}: {full} vs {images}"
            );
        }
        // Far from every wall the unbounded value C = 1 comes back; the tank's size and place do
        // not matter, only the proportions.
        let far = added_mass_coefficient_in_tank(lo, hi, c, 0.01);
        let images = (1.0 + s * 1e-4) / (1.0 - s * 1e-4); // 1 + 6.9·10⁻⁴
        assert!(
            (far - images).abs() < 1e-2 * (images - 1.0),
            "{far} vs {images}"
        );
        let moved = added_mass_coefficient_in_tank(
            Vec2::new(-3.0, 2.0),
            Vec2::new(-1.0, 4.0),
            Vec2::new(-2.0, 3.0),
            0.2,
        );
        assert!((moved - added_mass_coefficient_in_tank(lo, hi, c, 0.1)).abs() < 1e-9);
        // Nearer the bottom the start is slower still; the air's mass enters as in open water.
        let low = added_mass_coefficient_in_tank(lo, hi, Vec2::new(0.5, 0.3), 0.1);
        assert!(low > added_mass_coefficient_in_tank(lo, hi, c, 0.1));
        let a0 = initial_acceleration_in_tank(lo, hi, c, 0.01, 2.0, 1.0, 9.0);
        assert!((a0 / (9.0 / (1.0 + 2.0 * far)) - 1.0).abs() < 1e-12);
    }
}
