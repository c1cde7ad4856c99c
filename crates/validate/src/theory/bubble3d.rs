//! The rising bubble in 3D: a spherical air bubble of radius R released from rest in water, no
//! surface tension, density ratio about 1000.
//!
//! - **Start**: the buoyancy `(ρ_w − ρ_a) g V` accelerates the air's own mass `ρ_a V` and the added
//!   mass of a sphere, half the displaced mass in open water (potential flow), so the centroid
//!   starts with `a0 = g (ρ_w − ρ_a)/(ρ_a + ½ ρ_w)`, just under 2g. In a closed tank the walls raise
//!   the added-mass coefficient above ½ ([`added_mass_coefficient_in_box`]). The `t²` law holds while
//!   the bubble is still nearly round and slow: we fit it while the open-water rise `a0 t²/2` stays
//!   under R/8, `t ≤ √(R/(8g))`, the same share of the radius as in 2D.
//! - **Later**: the bubble becomes a spherical cap rising at Davies & Taylor's (1950)
//!   `U = (2/3) √(g R_c)`, `R_c` the radius of curvature of its nose: near the nose the water flows
//!   as past a sphere, surface speed `q = (3/2) U sin θ`, and the cap is at constant pressure,
//!   `½ q² = g R_c (1 − cos θ)`; for small θ, `(9/8) U² θ² = g R_c θ²/2`. That is open water: a tank
//!   a few bubble diameters wide slows the cap (Collins 1967), which this value does not include.

use airwater_core::math::{Real, Vec3};

/// The added-mass coefficient of a sphere in unbounded water.
pub const OPEN_WATER_COEFFICIENT: Real = 0.5;

/// Initial centroid acceleration [m/s²] of a bubble of density `rho_air` \[kg/m³\] in water of
/// density `rho_water` \[kg/m³\] under gravity `g` [m/s²], upward, for the added-mass coefficient
/// `c`: `(ρ_a + c ρ_w) a0 = (ρ_w − ρ_a) g`.
pub fn initial_acceleration(rho_water: Real, rho_air: Real, g: Real, c: Real) -> Real {
    g * (rho_water - rho_air) / (rho_air + c * rho_water)
}

/// End of the window over which the `t²` law is fitted, `√(R/(8g))` \[s\] (an open-water rise of
/// R/8), for a bubble of radius `radius` \[m\] under gravity `g` [m/s²].
pub fn fit_window(radius: Real, g: Real) -> Real {
    (radius / (8.0 * g)).sqrt()
}

/// Davies & Taylor's rise speed of a spherical cap `(2/3) √(g R_c)` [m/s], for a nose of radius of
/// curvature `nose_radius` \[m\] under gravity `g` [m/s²].
pub fn cap_rise_speed(nose_radius: Real, g: Real) -> Real {
    2.0 / 3.0 * (g * nose_radius).sqrt()
}

/// `n` nearly uniform unit vectors (a Fibonacci lattice on the sphere).
fn sphere_points(n: usize) -> impl Iterator<Item = Vec3> {
    let golden = std::f64::consts::PI * (3.0 - 5.0_f64.sqrt());
    (0..n).map(move |i| {
        let z = 1.0 - (2.0 * i as Real + 1.0) / n as Real;
        let r = (1.0 - z * z).sqrt();
        let a = golden * i as Real;
        Vec3::new(r * a.cos(), r * a.sin(), z)
    })
}

/// Points on the six faces of the box `[lo − off, hi + off]`, `n × n` per face, with the face's
/// outward normal and the area each stands for.
fn box_points(lo: Vec3, hi: Vec3, off: Real, n: usize) -> Vec<(Vec3, Vec3, Real)> {
    let (a, b) = (lo - Vec3::splat(off), hi + Vec3::splat(off));
    let size = b - a;
    let mut out = Vec::with_capacity(6 * n * n);
    for axis in 0..3 {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        let area = size[u] * size[v] / (n * n) as Real;
        for side in [0, 1] {
            let mut normal = Vec3::ZERO;
            normal[axis] = if side == 0 { -1.0 } else { 1.0 };
            for i in 0..n {
                for j in 0..n {
                    let mut p = if side == 0 { a } else { b };
                    p[u] = a[u] + size[u] * (i as Real + 0.5) / n as Real;
                    p[v] = a[v] + size[v] * (j as Real + 0.5) / n as Real;
                    out.push((p, normal, area));
                }
            }
        }
    }
    out
}

/// The added-mass coefficient `C` of a spherical bubble of radius `radius` centred at `centre` in
/// a closed box `[lo, hi]` full of water: its centroid starts with `g/C` where the air's own
/// inertia is neglected (`C = ½` in unbounded water).
///
/// As in 2D ([`crate::theory::bubble::added_mass_coefficient_in_tank`]): the water starts at rest,
/// its acceleration is `∇ψ` with `ψ` harmonic, `ψ = −g z + const` on the bubble (uniform pressure)
/// and `∂ψ/∂n = 0` on the walls, and the centroid accelerates as `(1/V) ∮ (z − z_c) ∂ψ/∂n dS`. In
/// unbounded water `ψ = −g R³ (z − z_c)/r³`, which gives 2g. To leading order the walls' images add
/// a uniform `∂ψ/∂z = −S R³` (per unit of the bubble's own field) and `C = (1 + ε)/(2 − ε)`,
/// `ε = S R³` (the unit test checks the full solution against that in a cube).
///
/// Solved by the method of fundamental solutions: `ψ = c₀ + Σ q_j/|x − s_j|` with sources on a
/// sphere of radius R/2 inside the bubble and on a box around the tank, the boundary conditions met
/// in least squares at about three points per source.
pub fn added_mass_coefficient_in_box(lo: Vec3, hi: Vec3, centre: Vec3, radius: Real) -> Real {
    let (n_in, n_face) = (96usize, 8usize);
    let margin = 0.3 * (hi - lo).min_element();
    let mut sources: Vec<Vec3> = sphere_points(n_in)
        .map(|e| centre + 0.5 * radius * e)
        .collect();
    sources.extend(box_points(lo, hi, margin, n_face).into_iter().map(|p| p.0));
    // Collocation: the bubble (ψ = −(z − z_c), in units of g) and the walls (∂ψ/∂n = 0).
    let n_c = 3 * n_in;
    let w = (4.0 * std::f64::consts::PI * radius * radius / n_c as Real).sqrt();
    let bubble: Vec<(Vec3, Real, Real)> = sphere_points(n_c)
        .map(|e| centre + radius * e)
        .map(|x| (x, w, -(x.z - centre.z)))
        .collect();
    let walls: Vec<(Vec3, Vec3, Real)> = box_points(lo, hi, 0.0, 2 * n_face)
        .into_iter()
        .map(|(x, normal, area)| (x, normal, area.sqrt()))
        .collect();
    let flux = |d: Vec3, n: Vec3| -d.dot(n) / d.length_squared().powf(1.5);
    let q = super::fundamental_solutions(&sources, &bubble, &walls, |d| 1.0 / d.length(), flux);
    // The centroid's acceleration (per unit g), by equal weights on a Fibonacci lattice.
    let m = 4000;
    let mut acc = 0.0;
    for e in sphere_points(m) {
        let x = centre + radius * e;
        let dpsi_dr: Real = sources
            .iter()
            .zip(&q)
            .map(|(s, q)| q * flux(x - *s, e))
            .sum();
        acc += radius * e.z * dpsi_dr;
    }
    acc *= 4.0 * std::f64::consts::PI * radius * radius / m as Real;
    let volume = 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
    volume / acc
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_values() {
        // a0 = 9.81 · 998.8/(1.2 + 500) = 19.5495 m/s² for ρ_a = 1.2 in open water.
        let a0 = initial_acceleration(1000.0, 1.2, 9.81, OPEN_WATER_COEFFICIENT);
        assert!((a0 - 19.549_537).abs() < 1e-5, "{a0}");
        // R = 0.1 m: √(0.1/78.48) = 0.0356961 s; the open-water rise then is R/8 (ρ_a → 0).
        let t = fit_window(0.1, 9.81);
        assert!((t - 0.035_696_1).abs() < 1e-7);
        assert!((0.5 * 2.0 * 9.81 * t * t - 0.1 / 8.0).abs() < 1e-12);
        // R_c = 0.1 m: (2/3) √0.981 = 0.660303 m/s.
        assert!((cap_rise_speed(0.1, 9.81) - 0.660_303).abs() < 1e-6);
    }

    /// `S` of a bubble at the centre of a unit cube: its images sit on the unit lattice, flipped
    /// in sign on odd layers along z (a horizontal wall mirrors a vertical dipole), and
    /// `S = Σ' (−1)ˡ (m² + n² − 2l²)/(m² + n² + l²)^{5/2}`. The layer l = 0 sums to
    /// `Σ' 1/(m² + n²)^{3/2} = 4 ζ(3/2) β(3/2)`; a layer l ≠ 0 is `−∂²/∂l²` of the plane sum of
    /// `1/r`, `−4π² Σ_{k≠0} |k| e^{−2π|k| l}` by Poisson's formula.
    fn cube_lattice_sum() -> Real {
        let pi = std::f64::consts::PI;
        let zeta_beta = 4.0 * 2.612_375_348_685_488 * 0.864_502_653_461_205_4;
        let layer = |l: Real| -> Real {
            let mut s = 0.0;
            for m in -6i32..=6 {
                for n in -6i32..=6 {
                    let k = ((m * m + n * n) as Real).sqrt();
                    if k > 0.0 {
                        s += k * (-2.0 * pi * k * l).exp();
                    }
                }
            }
            -4.0 * pi * pi * s
        };
        zeta_beta
            + 2.0
                * (1..8)
                    .map(|l| if l % 2 == 1 { -1.0 } else { 1.0 } * layer(l as Real))
                    .sum::<Real>()
    }

    #[test]
    fn the_lattice_sum_agrees_with_a_direct_sum() {
        // The direct sum over a large cube of images (absolutely convergent along z thanks to the
        // alternating signs; the cube's faces add an error of order 1/L).
        let s = cube_lattice_sum();
        let big = 60i32;
        let mut direct = 0.0;
        for l in -big..=big {
            for m in -big..=big {
                for n in -big..=big {
                    if (l, m, n) == (0, 0, 0) {
                        continue;
                    }
                    let (l2, rho2) = ((l * l) as Real, (m * m + n * n) as Real);
                    let sign = if l % 2 == 0 { 1.0 } else { -1.0 };
                    direct += sign * (rho2 - 2.0 * l2) / (rho2 + l2).powf(2.5);
                }
            }
        }
        assert!((direct - s).abs() < 0.05, "{direct} vs {s}");
    }

    #[test]
    fn tank_walls_add_mass_as_their_images_say() {
        let s = cube_lattice_sum();
        let (lo, hi, c) = (Vec3::ZERO, Vec3::ONE, Vec3::splat(0.5));
        for a in [0.1, 0.15] {
            let e = s * a * a * a;
            let images = (1.0 + e) / (2.0 - e);
            let full = added_mass_coefficient_in_box(lo, hi, c, a);
            assert!(
                (full - images).abs() < 0.03 * (images - 0.5),
                "a {a}: {full} vs {images}"
            );
        }
        // Far from every wall the open-water ½ comes back, and the images still hold; only the
        // proportions matter.
        let far = added_mass_coefficient_in_box(lo, hi, c, 0.02);
        let e = s * 0.02f64.powi(3);
        let images = (1.0 + e) / (2.0 - e); // ½ + 5.8·10⁻⁵
        assert!(
            (far - images).abs() < 0.05 * (images - 0.5),
            "{far} vs {images}"
        );
        let moved = added_mass_coefficient_in_box(
            Vec3::new(-3.0, 2.0, 1.0),
            Vec3::new(-1.0, 4.0, 3.0),
            Vec3::new(-2.0, 3.0, 2.0),
            0.2,
        );
        // (The least squares are ill-conditioned: rounding moves C by about 10⁻⁵.)
        let centred = added_mass_coefficient_in_box(lo, hi, c, 0.1);
        assert!(
            (moved - centred).abs() < 0.005 * (centred - 0.5),
            "{moved} vs {centred}"
        );
        // Nearer the bottom the start is slower still.
        let low = added_mass_coefficient_in_box(lo, hi, Vec3::new(0.5, 0.5, 0.3), 0.1);
        assert!(low > added_mass_coefficient_in_box(lo, hi, c, 0.1));
    }
}
