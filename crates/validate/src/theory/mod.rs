//! Analytic and semi-analytic results the simulations are compared with, one file
//! per test:
//!
//! - [`elliptical_drop`]: the elliptical drop of Monaghan & Rafiee (2013);
//! - [`bubble`]: the rising bubble's added-mass acceleration and Davies–Taylor cap speed;
//! - [`piston`]: the piston on an adiabatic air column, its equilibrium, period and trajectory;
//! - [`wedge`]: von Kármán and Wagner at constant speed, and the momentum model of a free fall;
//! - [`pocket`]: the catamaran's trapped air against the adiabat `p V^γ = const`.
//!
//! Everything is per metre of span (2D), in SI units. The tools that process measured series (fits,
//! periods, derivatives) live in [`crate::analysis`].

pub mod bubble;
pub mod elliptical_drop;
pub mod piston;
pub mod pocket;
pub mod wedge;

pub use elliptical_drop::elliptical_drop;

use crate::math::Real;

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
}
