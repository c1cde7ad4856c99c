//! Analytic and semi-analytic results the simulations are compared with, one file
//! per test:
//!
//! - [`elliptical_drop`](mod@elliptical_drop): the elliptical drop of Monaghan & Rafiee (2013);
//! - [`bubble`]: the rising bubble's added-mass acceleration and Davies–Taylor cap speed;
//! - [`bubble3d`]: the same in 3D (a sphere's added mass in a box tank, the spherical cap's speed);
//! - [`piston`]: the piston on an adiabatic air column, its equilibrium, period and trajectory;
//! - [`wedge`]: von Kármán and Wagner at constant speed, and the momentum model of a free fall;
//! - [`pocket`]: the catamaran's trapped air against the adiabat `p V^γ = const`;
//! - [`entry3d`]: a cone or a sphere entering water in 3D (von Kármán, Wagner, free fall).
//!
//! Everything is per metre of span (2D) but in `entry3d`, in SI units. The tools that process measured series (fits,
//! periods, derivatives) live in [`crate::analysis`].

pub mod bubble;
pub mod bubble3d;
pub mod elliptical_drop;
pub mod entry3d;
pub mod piston;
pub mod pocket;
pub mod wedge;

pub use elliptical_drop::elliptical_drop;

use airwater_core::math::Real;

/// One classical fourth-order Runge–Kutta step of `ẏ = f(t, y)` from `(t, y)` over `dt`.
pub(crate) fn rk4_step<const N: usize>(
    f: &impl Fn(Real, [Real; N]) -> [Real; N],
    t: Real,
    y: [Real; N],
    dt: Real,
) -> [Real; N] {
    let add = |y: [Real; N], k: [Real; N], s: Real| std::array::from_fn(|i| y[i] + s * k[i]);
    let k1 = f(t, y);
    let k2 = f(t + dt / 2.0, add(y, k1, dt / 2.0));
    let k3 = f(t + dt / 2.0, add(y, k2, dt / 2.0));
    let k4 = f(t + dt, add(y, k3, dt));
    std::array::from_fn(|i| y[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Integrates `ẏ = f(t, y)` from `y(times[0]) = y0` by RK4 and returns `y` at each of `times`
/// (ascending), taking steps of at most `max_dt` between successive output times.
pub(crate) fn rk4_on_grid<const N: usize>(
    f: impl Fn(Real, [Real; N]) -> [Real; N],
    y0: [Real; N],
    times: &[Real],
    max_dt: Real,
) -> Vec<[Real; N]> {
    let mut out = Vec::with_capacity(times.len());
    let Some(&t0) = times.first() else {
        return out;
    };
    let mut t = t0;
    let mut y = y0;
    out.push(y);
    for &t_next in &times[1..] {
        let span = t_next - t;
        let n = (span / max_dt).ceil().max(1.0) as usize;
        let dt = span / n as Real;
        for i in 0..n {
            y = rk4_step(&f, t + i as Real * dt, y, dt);
        }
        t = t_next;
        out.push(y);
    }
    out
}

/// The root of `f` in `[lo, hi]`, where `f(lo)` and `f(hi)` differ in sign, by bisection to the last
/// representable bit.
pub(crate) fn bisect(f: impl Fn(Real) -> Real, mut lo: Real, mut hi: Real) -> Real {
    let f_lo = f(lo);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if (f(mid) > 0.0) == (f_lo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The method of fundamental solutions for a bubble's start, in 2D or 3D: the strengths of
/// `ψ = c₀ + Σ q_j G(x − s_j)` (sources `s_j`, `c₀` last) that meet `ψ = value` at each `bubble`
/// point `(x, weight, value)` and `∂ψ/∂n = 0` at each `walls` point `(x, normal, weight)` in least
/// squares, each row multiplied by its weight (the square root of the length or area it stands
/// for). `green` is G, `flux(d, n)` its derivative along `n` at `d`.
pub(crate) fn fundamental_solutions<V: airwater_core::Vector>(
    sources: &[V],
    bubble: &[(V, Real, Real)],
    walls: &[(V, V, Real)],
    green: impl Fn(V) -> Real,
    flux: impl Fn(V, V) -> Real,
) -> Vec<Real> {
    let (cols, rows) = (sources.len() + 1, bubble.len() + walls.len());
    let (mut a, mut b) = (vec![0.0; rows * cols], vec![0.0; rows]);
    for (i, &(x, w, value)) in bubble.iter().enumerate() {
        let row = &mut a[i * cols..(i + 1) * cols];
        for (r, s) in row.iter_mut().zip(sources) {
            *r = w * green(x - *s);
        }
        row[cols - 1] = w;
        b[i] = w * value;
    }
    for (k, &(x, normal, w)) in walls.iter().enumerate() {
        let i = bubble.len() + k;
        for (r, s) in a[i * cols..(i + 1) * cols].iter_mut().zip(sources) {
            *r = w * flux(x - *s, normal);
        }
    }
    least_squares(&mut a, &mut b, rows, cols)
}

/// The least-squares solution `x` of the overdetermined system `A x ≈ b` (`A` with `rows ≥ cols`,
/// stored row by row in `a`), by Householder QR: numerically sound where the normal equations are
/// not (the method of fundamental solutions, [`fundamental_solutions`], is ill-conditioned). Both
/// `a` and `b` are overwritten. A column that is (numerically) zero gives a zero component.
pub(crate) fn least_squares(a: &mut [Real], b: &mut [Real], rows: usize, cols: usize) -> Vec<Real> {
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
    fn rk4_integrates_an_exponential() {
        // ẏ = y from y = 1: y(1) = e; RK4 error with 100 steps ≈ (h⁴/120)·e ≈ 2e-10.
        let times = [0.0, 0.5, 1.0];
        let y = rk4_on_grid(|_, y: [Real; 1]| y, [1.0], &times, 0.01);
        assert!((y[2][0] - std::f64::consts::E).abs() < 1e-9);
        assert!((y[1][0] - 0.5f64.exp()).abs() < 1e-9);
    }

    #[test]
    fn bisection_finds_sqrt2() {
        let r = bisect(|x| x * x - 2.0, 0.0, 2.0);
        assert!((r - std::f64::consts::SQRT_2).abs() < 1e-15);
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
