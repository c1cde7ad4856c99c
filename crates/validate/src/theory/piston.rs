//! A piston bouncing on a column of air.
//!
//! A piston of mass M [kg/m] closes a tube of width W \[m\] over an air column of length X \[m\]; the air
//! outside is at `P_atm`, gravity acts on the piston. The air is compressed adiabatically from its initial
//! state (length `X_0`, absolute pressure `p_0`, usually `P_atm`):
//!
//! `M Ẍ = W [P_abs(X) − P_atm] − M g`, `P_abs = p_0 (X_0/X)^γ`.
//!
//! - Equilibrium: `P_e = P_atm + M g/W`, `X_e = X_0 (p_0/P_e)^{1/γ}`.
//! - Small oscillations: `ω² = γ P_e W/(M X_e)`, from `dP/dX = −γ P/X` at `X_e`.
//! - Large oscillations follow the energy integral `½ M Ẋ² + U(X) = E` with
//!   `U(X) = W p_0 X_0^γ X^{1−γ}/(γ − 1) + (W P_atm + M g) X`; indeed
//!   `−dU/dX = W p_0 X_0^γ X^{−γ} − W P_atm − M g`, the force above. The turning points `X_min < X_e <
//!   X_max` solve `U(X) = E`, and the period is `T = 2 ∫ dX/|Ẋ|` between them,
//!   `|Ẋ| = √(2 (E − U(X))/M)`. The integrand has inverse-square-root singularities at both ends; the
//!   substitution `X = m + h sin θ` (m the midpoint, h the half-range) turns it into
//!   `T = ∫₀^{2π} h |cos θ| / |Ẋ(X(θ))| dθ`, an analytic periodic integrand (it equals
//!   `√(M/2)/√q(X)` with `E − U = (X − X_min)(X_max − X) q(X)`), for which the trapezoidal rule on
//!   offset nodes (the Gauss–Chebyshev rule) converges exponentially.
//! - The model holds while the piston is much heavier than the air and the period much longer than the
//!   acoustic time `X/c_a`. Otherwise the column's own inertia matters: the lowest mode of an air column
//!   closed at the bottom and loaded by the piston at the top has `(k X) tan(k X) = m_air/M`,
//!   `ω = c_a k` (a standing wave `cos(k y)`; for `m_air ≪ M` it gives back `ω² = γ P W/(M X)`).

use super::{bisect, rk4_on_grid};
use airwater_core::math::{G, P_ATM, Real};
use std::f64::consts::PI;

/// A piston on an adiabatic air column; `X` is the column length, positive upward.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piston {
    /// Piston mass [kg/m].
    pub mass: Real,
    /// Tube width \[m\].
    pub width: Real,
    /// Initial column length \[m\].
    pub x0: Real,
    /// Initial velocity `dX/dt` [m/s]: negative when the piston is thrown down.
    pub v0: Real,
    /// Initial absolute air pressure \[Pa\].
    pub p0: Real,
    /// Absolute pressure outside, above the piston \[Pa\].
    pub p_atm: Real,
    /// Ratio of specific heats of the air [-].
    pub gamma: Real,
    /// Gravitational acceleration on the piston, downward [m/s²].
    pub g: Real,
}

/// The piston's state at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PistonState {
    /// Time \[s\].
    pub t: Real,
    /// Column length \[m\].
    pub x: Real,
    /// Velocity `dX/dt` [m/s].
    pub v: Real,
}

impl Piston {
    /// A piston of mass `mass` [kg/m] in a tube of width `width` \[m\] over `x0` \[m\] of air at `P_atm`,
    /// started with velocity `v0` [m/s] (`dX/dt`), γ = 1.4, g = 9.81 m/s².
    pub fn new(mass: Real, width: Real, x0: Real, v0: Real) -> Self {
        Piston {
            mass,
            width,
            x0,
            v0,
            p0: P_ATM,
            p_atm: P_ATM,
            gamma: 1.4,
            g: G,
        }
    }

    /// The prototype case: tube 0.1 m wide, 0.5 m of air, 10 kg/m, thrown down at
    /// 2 m/s (period 117.05 ms).
    pub fn prototype() -> Self {
        Piston::new(10.0, 0.1, 0.5, -2.0)
    }

    /// Absolute air pressure `p_0 (X_0/X)^γ` \[Pa\] at column length `x` \[m\].
    pub fn air_pressure(&self, x: Real) -> Real {
        self.p0 * (self.x0 / x).powf(self.gamma)
    }

    /// Net upward force `W (P_abs − P_atm) − M g` on the piston [N/m] at column length `x` \[m\].
    pub fn force(&self, x: Real) -> Real {
        self.width * (self.air_pressure(x) - self.p_atm) - self.mass * self.g
    }

    /// The potential `U(X) = W p_0 X_0^γ X^{1−γ}/(γ−1) + (W P_atm + M g) X` [J/m] at `x` \[m\].
    pub fn potential(&self, x: Real) -> Real {
        let gm1 = self.gamma - 1.0;
        self.width * self.p0 * self.x0.powf(self.gamma) * x.powf(-gm1) / gm1
            + (self.width * self.p_atm + self.mass * self.g) * x
    }

    /// The total energy `E = ½ M V_0² + U(X_0)` [J/m].
    pub fn energy(&self) -> Real {
        0.5 * self.mass * self.v0 * self.v0 + self.potential(self.x0)
    }

    /// The kinetic energy `E − U(X)` [J/m] at `x` \[m\], computed without cancelling `U(X_0)` against
    /// `U(X)` (which are about a thousand times the kinetic energy).
    pub fn kinetic_energy_at(&self, x: Real) -> Real {
        let gm1 = self.gamma - 1.0;
        let d = x - self.x0;
        // U(X) − U(X_0), the first term as W p_0 X_0 [(X/X_0)^{1−γ} − 1]/(γ−1).
        let du = self.width * self.p0 * self.x0 * (-gm1 * (d / self.x0).ln_1p()).exp_m1() / gm1
            + (self.width * self.p_atm + self.mass * self.g) * d;
        0.5 * self.mass * self.v0 * self.v0 - du
    }

    /// The equilibrium absolute air pressure `P_e = P_atm + M g/W` \[Pa\].
    pub fn equilibrium_pressure(&self) -> Real {
        self.p_atm + self.mass * self.g / self.width
    }

    /// The equilibrium column length `X_e = X_0 (p_0/P_e)^{1/γ}` \[m\].
    pub fn equilibrium(&self) -> Real {
        self.x0 * (self.p0 / self.equilibrium_pressure()).powf(1.0 / self.gamma)
    }

    /// The small-oscillation angular frequency `√(γ P_e W/(M X_e))` [rad/s].
    pub fn small_amplitude_omega(&self) -> Real {
        (self.gamma * self.equilibrium_pressure() * self.width / (self.mass * self.equilibrium()))
            .sqrt()
    }

    /// The small-oscillation period `2π/ω` \[s\].
    pub fn small_amplitude_period(&self) -> Real {
        2.0 * PI / self.small_amplitude_omega()
    }

    /// The turning points `(X_min, X_max)` \[m\], where `U(X) = E`.
    pub fn turning_points(&self) -> (Real, Real) {
        let xe = self.equilibrium();
        let k = |x: Real| self.kinetic_energy_at(x);
        if k(xe) <= 0.0 {
            return (xe, xe);
        }
        // E − U is concave with its maximum at X_e, and negative far enough on either side.
        let mut lo = 0.5 * xe;
        while k(lo) >= 0.0 {
            lo *= 0.5;
        }
        let mut hi = 2.0 * xe;
        while k(hi) >= 0.0 {
            hi *= 2.0;
        }
        (bisect(k, lo, xe), bisect(k, xe, hi))
    }

    /// `∮ f(X) dt` [f's unit · s] over one period of the large oscillation.
    fn over_one_period(&self, f: impl Fn(Real) -> Real) -> Real {
        let (a, b) = self.turning_points();
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        let integral = |n: usize| {
            (0..n)
                .map(|j| {
                    let theta = 2.0 * PI * (j as Real + 0.5) / n as Real;
                    let x = mid + half * theta.sin();
                    let speed = (2.0 * self.kinetic_energy_at(x).max(0.0) / self.mass).sqrt();
                    f(x) * half * theta.cos().abs() / speed
                })
                .sum::<Real>()
                * 2.0
                * PI
                / n as Real
        };
        let mut n = 32;
        let mut previous = integral(n);
        while n < 1 << 16 {
            n *= 2;
            let next = integral(n);
            if (next - previous).abs() <= 1e-14 * next.abs() {
                return next;
            }
            previous = next;
        }
        previous
    }

    /// Whether the amplitude is too small for the energy integral (round-off in `E − U`).
    fn is_tiny(&self) -> bool {
        let (a, b) = self.turning_points();
        b - a <= 1e-9 * self.equilibrium()
    }

    /// The period of the large oscillation `2 ∫ dX/|Ẋ|` between the turning points \[s\].
    pub fn period(&self) -> Real {
        if self.is_tiny() {
            return self.small_amplitude_period();
        }
        self.over_one_period(|_| 1.0)
    }

    /// The time-averaged column length over one period, `(1/T) ∮ X dt` \[m\] (above `X_e`: the air
    /// spring is stiffer in compression).
    pub fn mean_position(&self) -> Real {
        if self.is_tiny() {
            return self.equilibrium();
        }
        self.over_one_period(|x| x) / self.over_one_period(|_| 1.0)
    }

    /// The lowest mode with the air's inertia [rad/s], for an initial air density `rho_air0` [kg/m³]
    /// (at `p_0`): [`heavy_air_omega`] for the column at equilibrium, where `ρ_e = ρ_0 X_0/X_e` and
    /// `c_e² = γ P_e/ρ_e`.
    pub fn heavy_air_omega(&self, rho_air0: Real) -> Real {
        let xe = self.equilibrium();
        let rho_e = rho_air0 * self.x0 / xe;
        let c_e = (self.gamma * self.equilibrium_pressure() / rho_e).sqrt();
        heavy_air_omega(self.mass, rho_e * self.width * xe, xe, c_e)
    }

    /// `X(t)`, `Ẋ(t)` [m, m/s] at the given ascending times \[s\] (from `X_0`, `V_0` at `times[0]`), by RK4
    /// with steps of at most 1/2000 of the small-oscillation period.
    pub fn trajectory(&self, times: &[Real]) -> Vec<PistonState> {
        let max_dt = self.small_amplitude_period() / 2000.0;
        let states = rk4_on_grid(
            |_, [x, v]: [Real; 2]| [v, self.force(x) / self.mass],
            [self.x0, self.v0],
            times,
            max_dt,
        );
        times
            .iter()
            .zip(states)
            .map(|(&t, [x, v])| PistonState { t, x, v })
            .collect()
    }
}

/// The root `z = kX` in `(0, π/2)` of `z tan z = μ` [-], for the mass ratio `mass_ratio` = `m_air/M` [-].
pub fn column_mode_root(mass_ratio: Real) -> Real {
    if mass_ratio <= 0.0 {
        return 0.0;
    }
    let hi = 0.5 * PI * (1.0 - Real::EPSILON);
    bisect(|z| z * z.tan() - mass_ratio, 0.0, hi)
}

/// The lowest angular frequency `ω = c_a k` [rad/s] of an air column of length `length` \[m\], mass
/// `air_mass` [kg/m] and sound speed `sound_speed` [m/s] closed at the bottom and loaded by a piston of
/// mass `mass` [kg/m]: `(k X) tan(k X) = m_air/M`.
pub fn heavy_air_omega(mass: Real, air_mass: Real, length: Real, sound_speed: Real) -> Real {
    sound_speed * column_mode_root(air_mass / mass) / length
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equilibrium_and_small_oscillations_of_the_prototype() {
        // P_e = 101325 + 10·9.81/0.1 = 102306 Pa; X_e = 0.5 exp(ln(101325/102306)/1.4)
        // = 0.5 exp(−0.0096351/1.4) = 0.4965707 m; ω² = 1.4 · 102306 · 0.1/(10 · 0.4965707) = 2884.35,
        // ω = 53.706 rad/s, T = 2π/ω = 116.99 ms.
        let p = Piston::prototype();
        assert!((p.equilibrium_pressure() - 102_306.0).abs() < 1e-9);
        assert!(
            (p.equilibrium() - 0.496_570_7).abs() < 1e-7,
            "{}",
            p.equilibrium()
        );
        assert!((p.small_amplitude_omega() - 53.706).abs() < 1e-3);
        assert!((p.small_amplitude_period() - 0.116_99).abs() < 1e-5);
        // The net force vanishes at X_e.
        assert!(p.force(p.equilibrium()).abs() < 1e-9);
    }

    #[test]
    fn the_potential_is_the_force_integral() {
        // −dU/dX = F, by a centred difference; and E − U from the cancellation-free form.
        let p = Piston::prototype();
        for x in [0.3, 0.45, 0.5, 0.6] {
            let h = 1e-5;
            let du = (p.potential(x + h) - p.potential(x - h)) / (2.0 * h);
            assert!(
                (du + p.force(x)).abs() < 1e-4,
                "x = {x}: {du} vs {}",
                p.force(x)
            );
            let k = p.energy() - p.potential(x);
            assert!((k - p.kinetic_energy_at(x)).abs() < 1e-8);
        }
        assert!(
            (p.kinetic_energy_at(p.x0) - 20.0).abs() < 1e-12,
            "½ 10 · 2² = 20 J/m"
        );
    }

    #[test]
    fn period_of_the_prototype() {
        // The adiabatic period of the prototype is 117.05 ms (the small-amplitude value
        // 116.99 ms, slightly longer for the ±37 mm swing). A separate script (Python, bisection for the
        // turning points, 4096-node midpoint rule in θ) gave 117.0516 ms, turning points 0.460288 m and
        // 0.535106 m, mean 0.498260 m.
        let p = Piston::prototype();
        let t = p.period();
        assert!((t - 0.117_051_6).abs() < 1e-7, "T = {t}");
        assert!((p.mean_position() - 0.498_260).abs() < 1e-6);
        let (a, b) = p.turning_points();
        assert!((a - 0.460_288).abs() < 1e-6 && (b - 0.535_106).abs() < 1e-6);
        // Energy: ½ M V0² = 20 J/m ≈ ½ M ω² A² + Mg (X_0 − X_e)-ish, so A ≈ √(2·20/(10·2884)) ≈ 37 mm
        // about X_e (the offset X_0 − X_e = 3.4 mm adds a little).
        assert!(a < p.equilibrium() && p.equilibrium() < b);
        assert!((0.5 * (b - a) - 0.037).abs() < 0.002, "{a} {b}");
        assert!(p.kinetic_energy_at(a).abs() < 1e-9 && p.kinetic_energy_at(b).abs() < 1e-9);
    }

    #[test]
    fn period_and_mean_agree_with_a_direct_integration() {
        // After one period by the energy integral, the ODE is back at (X_0, V_0); its extremes are the
        // turning points and its time average the mean position.
        for p in [
            Piston::prototype(),
            Piston::new(10.0, 0.1, 0.5, -8.0),
            Piston::new(2.0, 0.1, 0.3, 1.0),
        ] {
            let period = p.period();
            let n = 4000;
            let times: Vec<Real> = (0..=n).map(|i| period * i as Real / n as Real).collect();
            let traj = p.trajectory(&times);
            let end = traj.last().unwrap();
            assert!((end.x - p.x0).abs() < 1e-9, "{p:?}: X(T) = {}", end.x);
            assert!((end.v - p.v0).abs() < 1e-7, "{p:?}: V(T) = {}", end.v);
            let (a, b) = p.turning_points();
            let x_min = traj.iter().map(|s| s.x).fold(Real::INFINITY, Real::min);
            let x_max = traj.iter().map(|s| s.x).fold(Real::NEG_INFINITY, Real::max);
            assert!((x_min - a).abs() < 1e-6 * (b - a) && (x_max - b).abs() < 1e-6 * (b - a));
            // Trapezoidal time average over the period (periodic, so spectrally accurate).
            let mean = traj[..n].iter().map(|s| s.x).sum::<Real>() / n as Real;
            assert!((mean - p.mean_position()).abs() < 1e-9, "{mean}");
            assert!(p.mean_position() > p.equilibrium());
        }
    }

    #[test]
    fn small_amplitude_limit() {
        // Started at rest 10 µm from X_e: the period is 2π/ω within O(A²).
        let base = Piston::prototype();
        let xe = base.equilibrium();
        for offset in [1e-5, -1e-5, 1e-4] {
            // Pick X_0 and p_0 so that the equilibrium is X_e + offset away from the start.
            let p = Piston {
                x0: xe + offset,
                p0: base.equilibrium_pressure() * (xe / (xe + offset)).powf(1.4),
                v0: 0.0,
                ..base
            };
            assert!((p.equilibrium() - xe).abs() < 1e-12);
            let rel = p.period() / p.small_amplitude_period() - 1.0;
            assert!(rel.abs() < 1e-6, "offset {offset}: {rel}");
            assert!((p.mean_position() - xe).abs() < 1e-7);
        }
        // Exactly at rest at equilibrium.
        let p = Piston {
            p0: base.equilibrium_pressure(),
            v0: 0.0,
            ..base
        };
        assert_eq!(p.period(), p.small_amplitude_period());
    }

    #[test]
    fn heavy_air_correction() {
        // z tan z = 1 has z = 0.8603336 (the first root, tabulated); z tan z = μ → z ≈ √μ (1 − μ/6).
        assert!((column_mode_root(1.0) - 0.860_333_589).abs() < 1e-9);
        let mu: Real = 1e-3;
        assert!((column_mode_root(mu) - mu.sqrt() * (1.0 - mu / 6.0)).abs() < 1e-8);
        // A light column gives back the adiabatic spring: the prototype's air, 1.2 kg/m³ · 0.1 · 0.5 =
        // 0.06 kg/m, μ = 0.006, lowers ω by μ/6 = 0.1 %.
        let p = Piston::prototype();
        let ratio = p.heavy_air_omega(1.2) / p.small_amplitude_omega();
        assert!((ratio - (1.0 - 0.006 / 6.0)).abs() < 2e-5, "{ratio}");
    }
}
