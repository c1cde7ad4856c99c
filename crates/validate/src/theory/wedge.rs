//! A 2D wedge entering calm water: von Kármán (1929) and Wagner (1932) at constant
//! speed, and the momentum (added-mass) model of a free fall.
//!
//! Deadrise β is the angle of each face to the undisturbed water \[rad\], B the breadth between the chines
//! \[m\], ρ the water density [kg/m³], and everything is per metre of span. Velocities and the penetration
//! ζ are positive downward; forces are the vertical force the water exerts on the wedge, positive upward
//! (the `fy` of `bodies.csv`), both faces together.
//!
//! **Added mass.** A flat plate of half-width c has the 2D added mass `m_a = (π/2) ρ c²` (half the
//! displaced mass of a circle of radius c, the water being on one side only). The wetted half-width
//! grows with the penetration as `c = k ζ`:
//! - von Kármán: the geometric intersection with the undisturbed surface, `k = cot β`;
//! - Wagner: the water piles up beside the wedge, `k = (π/2) cot β`.
//!
//! **Constant speed V** (`ζ = V t`): `F = d(m_a V)/dt = π ρ k² V³ t`, that is
//! von Kármán `F = π ρ V³ t cot²β` and Wagner `F = (π³/4) ρ V³ t cot²β`. The coefficients
//! `F/(ρ V³ t)` at β = 30° (cot²β = 3) are 3π = 9.425 and 3π³/4 = 23.255. Wagner's wetted half-width is
//! `c = (π/2) V t cot β` and the peak pressure, at the spray root, `½ ρ ċ² = ½ ρ V² (π²/4) cot²β`.
//! For β = 30° the exact similarity solution (Dobrovol'skaya 1969; Zhao & Faltinsen 1993) lies between
//! the two. The models hold until the chines wet, when `c = B/2`: `t = B/(2 k V)`.
//!
//! **Free fall** of a wedge of mass M from the entry speed V0, with gravity on the body: the vertical
//! momentum of the body and its added mass grows by the weight only,
//! `d/dt[(M + m_a(ζ)) V] = M g`, `dζ/dt = V`, `m_a = (π/2) ρ k² ζ² = a ζ²`.
//! This has an exact solution: `(M + a ζ²) V = M (V0 + g t)` integrates once more, since
//! `(M + a ζ²) dζ = M (V0 + g t) dt`, to the cubic
//! `M ζ + a ζ³/3 = M (V0 t + g t²/2)`,
//! whose left side increases with ζ, so it has one real root (found by Newton's method from above).
//! Then `V = M (V0 + g t)/(M + a ζ²)`, `dV/dt = (M g − 2 a ζ V²)/(M + a ζ²)`, and the force on the body
//! `F = d(m_a V)/dt = M (g − dV/dt) = M a ζ (g ζ + 2 V²)/(M + a ζ²)`.
//! Without gravity this is `V = V0 M/(M + m_a)` and `F = 2 M a ζ V²/(M + a ζ²)`, whose peak lies at
//! `a ζ² = M/5`, where `V = 5 V0/6` and `t = (16/15) ζ/V0`. The model holds up to the chine wetting,
//! `ζ = B/(2k)`; the wedge is assumed deep enough that the water does not reach its top.
//! Source: the momentum model (von Kármán 1929; Zhao, Faltinsen & Aarsnes 1997 for the
//! drop test: β = 30°, B = 0.5 m, 241 kg/m, 6.15 m/s).

use airwater_core::math::Real;
use std::f64::consts::PI;

/// The two classical spreading laws of the wetted half-width, `c = k ζ`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EntryModel {
    /// von Kármán (1929): `k = cot β`, the wetted width is the geometric intersection.
    VonKarman,
    /// Wagner (1932): `k = (π/2) cot β`, including the pile-up of the water.
    Wagner,
}

impl EntryModel {
    /// Both models, for tables and plots.
    pub const ALL: [EntryModel; 2] = [EntryModel::VonKarman, EntryModel::Wagner];

    /// The model's name as it appears in reports.
    pub fn name(self) -> &'static str {
        match self {
            EntryModel::VonKarman => "von Kármán",
            EntryModel::Wagner => "Wagner",
        }
    }

    /// The spreading factor `k = c/ζ` [-] for deadrise `deadrise` \[rad\].
    pub fn spread_factor(self, deadrise: Real) -> Real {
        let cot = 1.0 / deadrise.tan();
        match self {
            EntryModel::VonKarman => cot,
            EntryModel::Wagner => 0.5 * PI * cot,
        }
    }

    /// The constant-speed force coefficient `F/(ρ V³ t) = π k²` [-] for deadrise `deadrise` \[rad\]
    /// (9.425 for von Kármán and 23.255 for Wagner at 30°).
    pub fn force_coefficient(self, deadrise: Real) -> Real {
        let k = self.spread_factor(deadrise);
        PI * k * k
    }

    /// The vertical force [N/m] on a wedge of deadrise `deadrise` \[rad\] entering water of density `rho`
    /// [kg/m³] at constant speed `v` [m/s], a time `t` \[s\] after the keel touched: `π ρ k² V³ t`.
    pub fn constant_speed_force(self, rho: Real, v: Real, t: Real, deadrise: Real) -> Real {
        self.force_coefficient(deadrise) * rho * v.powi(3) * t
    }

    /// The wetted half-width `c = k V t` \[m\] at constant speed `v` [m/s] at time `t` \[s\], deadrise
    /// `deadrise` \[rad\].
    pub fn half_width(self, v: Real, t: Real, deadrise: Real) -> Real {
        self.spread_factor(deadrise) * v * t
    }

    /// The time \[s\] at which the chines of a wedge of breadth `breadth` \[m\] wet at constant speed `v`
    /// [m/s] (`c = B/2`), deadrise `deadrise` \[rad\].
    pub fn chine_wetting_time(self, v: Real, breadth: Real, deadrise: Real) -> Real {
        0.5 * breadth / (self.spread_factor(deadrise) * v)
    }
}

/// von Kármán's force [N/m] at constant speed `v` [m/s], time `t` \[s\], density `rho` [kg/m³] and
/// deadrise `deadrise` \[rad\]: `F = π ρ V³ t cot²β`.
pub fn von_karman_force(rho: Real, v: Real, t: Real, deadrise: Real) -> Real {
    EntryModel::VonKarman.constant_speed_force(rho, v, t, deadrise)
}

/// Wagner's force [N/m] at constant speed `v` [m/s], time `t` \[s\], density `rho` [kg/m³] and deadrise
/// `deadrise` \[rad\]: `F = (π³/4) ρ V³ t cot²β`.
pub fn wagner_force(rho: Real, v: Real, t: Real, deadrise: Real) -> Real {
    EntryModel::Wagner.constant_speed_force(rho, v, t, deadrise)
}

/// Wagner's wetted half-width \[m\] at constant speed `v` [m/s], time `t` \[s\], deadrise `deadrise` \[rad\]:
/// `c = (π/2) V t cot β`.
pub fn wagner_half_width(v: Real, t: Real, deadrise: Real) -> Real {
    EntryModel::Wagner.half_width(v, t, deadrise)
}

/// Wagner's peak pressure \[Pa\] (gauge) at constant speed `v` [m/s], density `rho` [kg/m³], deadrise
/// `deadrise` \[rad\]: `½ ρ V² (π²/4) cot²β`; constant in time.
pub fn wagner_peak_pressure(rho: Real, v: Real, deadrise: Real) -> Real {
    let cot = 1.0 / deadrise.tan();
    0.5 * rho * v * v * PI * PI / 4.0 * cot * cot
}

/// A wedge falling freely into water under the momentum model `d/dt[(M + m_a) V] = M g`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeFall {
    /// The spreading law of the wetted width.
    pub model: EntryModel,
    /// Water density [kg/m³].
    pub rho: Real,
    /// Mass of the wedge [kg/m].
    pub mass: Real,
    /// Downward speed when the keel touches the water [m/s].
    pub v0: Real,
    /// Gravitational acceleration, positive downward [m/s²]; 0 for the model without gravity.
    pub g: Real,
    /// Deadrise angle β \[rad\].
    pub deadrise: Real,
    /// Breadth between the chines \[m\].
    pub breadth: Real,
}

/// The free-fall model's state at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeFallState {
    /// Time since the keel touched \[s\].
    pub t: Real,
    /// Penetration of the keel below the undisturbed surface \[m\].
    pub zeta: Real,
    /// Downward velocity [m/s].
    pub v: Real,
    /// Downward acceleration [m/s²].
    pub accel: Real,
    /// Vertical force of the water on the wedge, upward [N/m].
    pub force: Real,
    /// Wetted half-width `c = k ζ` \[m\].
    pub half_width: Real,
    /// Added mass `(π/2) ρ c²` [kg/m].
    pub added_mass: Real,
}

impl FreeFall {
    /// The Zhao, Faltinsen & Aarsnes (1997) drop test: β = 30°, B = 0.5 m, 241 kg/m, 6.15 m/s, fresh water,
    /// g = 9.81 m/s², for the given spreading law.
    pub fn zhao_faltinsen_aarsnes(model: EntryModel) -> Self {
        FreeFall {
            model,
            rho: 1000.0,
            mass: 241.0,
            v0: 6.15,
            g: airwater_core::math::G,
            deadrise: 30.0_f64.to_radians(),
            breadth: 0.5,
        }
    }

    /// `a` in `m_a = a ζ²` [kg/m³]: `(π/2) ρ k²`.
    pub fn added_mass_coefficient(&self) -> Real {
        let k = self.model.spread_factor(self.deadrise);
        0.5 * PI * self.rho * k * k
    }

    /// The added mass `(π/2) ρ (k ζ)²` [kg/m] at penetration `zeta` \[m\].
    pub fn added_mass(&self, zeta: Real) -> Real {
        self.added_mass_coefficient() * zeta * zeta
    }

    /// The penetration \[m\] at which the chines wet: `ζ = B/(2k)`.
    pub fn chine_penetration(&self) -> Real {
        0.5 * self.breadth / self.model.spread_factor(self.deadrise)
    }

    /// The time \[s\] at which the chines wet, from `M ζ + a ζ³/3 = M (V0 t + g t²/2)` at `ζ = B/(2k)`.
    pub fn chine_wetting_time(&self) -> Real {
        let z = self.chine_penetration();
        let s = z + self.added_mass_coefficient() * z.powi(3) / (3.0 * self.mass);
        if self.g == 0.0 {
            s / self.v0
        } else {
            // g t²/2 + V0 t − s = 0, the positive root written without cancellation.
            2.0 * s / (self.v0 + (self.v0 * self.v0 + 2.0 * self.g * s).sqrt())
        }
    }

    /// The penetration ζ(t) \[m\] at time `t` \[s\]: the real root of `M ζ + a ζ³/3 = M (V0 t + g t²/2)`.
    pub fn penetration(&self, t: Real) -> Real {
        let m = self.mass;
        let a = self.added_mass_coefficient();
        let s = m * (self.v0 * t + 0.5 * self.g * t * t);
        if s <= 0.0 {
            return 0.0;
        }
        // f(ζ) = M ζ + a ζ³/3 − s is increasing and convex for ζ > 0, so Newton's method started above
        // the root decreases monotonically onto it. Both terms are positive, so each alone bounds ζ.
        let f = |z: Real| m * z + a * z.powi(3) / 3.0 - s;
        let mut z = (s / m).min((3.0 * s / a).cbrt());
        for _ in 0..100 {
            let step = f(z) / (m + a * z * z);
            let next = z - step;
            if next.is_nan() || next >= z || next <= 0.0 {
                break;
            }
            z = next;
        }
        z
    }

    /// The full state \[SI\] at time `t` \[s\] since the keel touched (the model continues past the chine
    /// wetting as if the faces went on; see [`FreeFall::chine_wetting_time`]).
    pub fn state(&self, t: Real) -> FreeFallState {
        let m = self.mass;
        let a = self.added_mass_coefficient();
        let zeta = self.penetration(t);
        let total = m + a * zeta * zeta;
        let v = m * (self.v0 + self.g * t) / total;
        let accel = (m * self.g - 2.0 * a * zeta * v * v) / total;
        let force = m * a * zeta * (self.g * zeta + 2.0 * v * v) / total;
        FreeFallState {
            t,
            zeta,
            v,
            accel,
            force,
            half_width: self.model.spread_factor(self.deadrise) * zeta,
            added_mass: a * zeta * zeta,
        }
    }

    /// The states at the given times \[s\], keeping only those up to the chine wetting.
    pub fn series(&self, times: &[Real]) -> Vec<FreeFallState> {
        let t_chine = self.chine_wetting_time();
        times
            .iter()
            .filter(|&&t| (0.0..=t_chine).contains(&t))
            .map(|&t| self.state(t))
            .collect()
    }

    /// The states on `n + 1` equally spaced times from 0 to the chine wetting \[SI\].
    pub fn series_to_chine_wetting(&self, n: usize) -> Vec<FreeFallState> {
        let t_chine = self.chine_wetting_time();
        (0..=n)
            .map(|i| self.state(t_chine * i as Real / n.max(1) as Real))
            .collect()
    }

    /// The state at which the force is largest between entry and chine wetting \[SI\] (the chine wetting
    /// itself when the force still grows there).
    pub fn peak_force(&self) -> FreeFallState {
        let t_chine = self.chine_wetting_time();
        let force = |t: Real| self.state(t).force;
        // Bracket the largest sample of a fine grid, then refine by golden-section search.
        let n: usize = 1000;
        let dt = t_chine / n as Real;
        let i_max = (0..=n)
            .max_by(|&i, &j| force(i as Real * dt).total_cmp(&force(j as Real * dt)))
            .unwrap_or(0);
        let mut lo = (i_max.saturating_sub(1)) as Real * dt;
        let mut hi = ((i_max + 1).min(n)) as Real * dt;
        let r = 0.5 * (5.0_f64.sqrt() - 1.0);
        let mut x1 = hi - r * (hi - lo);
        let mut x2 = lo + r * (hi - lo);
        let (mut f1, mut f2) = (force(x1), force(x2));
        for _ in 0..100 {
            if f1 < f2 {
                lo = x1;
                x1 = x2;
                f1 = f2;
                x2 = lo + r * (hi - lo);
                f2 = force(x2);
            } else {
                hi = x2;
                x2 = x1;
                f2 = f1;
                x1 = hi - r * (hi - lo);
                f1 = force(x1);
            }
        }
        let t_best = [0.5 * (lo + hi), i_max as Real * dt]
            .into_iter()
            .max_by(|&a, &b| force(a).total_cmp(&force(b)))
            .unwrap();
        self.state(t_best.min(t_chine))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::theory::rk4_on_grid;

    fn deg30() -> Real {
        30.0_f64.to_radians()
    }

    #[test]
    fn force_coefficients_at_30_degrees() {
        // cot 30° = √3, cot² = 3: von Kármán π·3 = 9.42478, Wagner (π³/4)·3 = 31.00628·0.75 = 23.25471.
        let vk = EntryModel::VonKarman.force_coefficient(deg30());
        let wa = EntryModel::Wagner.force_coefficient(deg30());
        assert!((vk - 9.424_778).abs() < 1e-6, "{vk}");
        assert!((wa - 23.254_71).abs() < 1e-5, "{wa}");
        assert!((vk - 9.43).abs() < 0.01 && (wa - 23.26).abs() < 0.01);
        // F = coefficient · ρ V³ t: 1000 · 2³ · 0.01 = 80 → 753.98 and 1860.38 N/m.
        assert!((von_karman_force(1000.0, 2.0, 0.01, deg30()) - 753.982).abs() < 1e-3);
        assert!((wagner_force(1000.0, 2.0, 0.01, deg30()) - 1860.377).abs() < 1e-3);
    }

    #[test]
    fn wagner_width_pressure_and_chine_wetting() {
        // c = (π/2) V t cotβ = 1.570796 · 0.0615 · 1.732051 = 0.0966040 · 1.732051 = 0.167323 m.
        assert!((wagner_half_width(6.15, 0.01, deg30()) - 0.167_323).abs() < 1e-6);
        // ½ ρ V² (π²/4) cot²β = 0.5 · 1000 · 37.8225 · 2.467401 · 3 = 18 911.25 · 7.402203 = 139 985 Pa.
        let p = wagner_peak_pressure(1000.0, 6.15, deg30());
        assert!((p - 139_985.0).abs() < 1.0, "{p}");
        // c = B/2 = 0.25 m: von Kármán t = 0.25/(6.15 √3) = 0.0234695 s; Wagner 2/π of that = 0.0149412 s.
        let t_vk = EntryModel::VonKarman.chine_wetting_time(6.15, 0.5, deg30());
        let t_wa = EntryModel::Wagner.chine_wetting_time(6.15, 0.5, deg30());
        assert!((t_vk - 0.023_469_5).abs() < 1e-7, "{t_vk}");
        assert!((t_wa - 0.014_941_2).abs() < 1e-7, "{t_wa}");
        assert!(
            (EntryModel::Wagner.half_width(6.15, t_wa, deg30()) - 0.25).abs() < 1e-12,
            "the chine wets at c = B/2"
        );
    }

    #[test]
    fn free_fall_without_gravity_keeps_momentum() {
        // (M + m_a) V = M V0 at every time; and ζ solves M ζ + a ζ³/3 = M V0 t.
        for model in EntryModel::ALL {
            let fall = FreeFall {
                g: 0.0,
                ..FreeFall::zhao_faltinsen_aarsnes(model)
            };
            for s in fall.series_to_chine_wetting(50) {
                let closed = fall.v0 * fall.mass / (fall.mass + fall.added_mass(s.zeta));
                assert!((s.v - closed).abs() < 1e-12 * fall.v0);
                let a = fall.added_mass_coefficient();
                let lhs = fall.mass * s.zeta + a * s.zeta.powi(3) / 3.0;
                assert!((lhs - fall.mass * fall.v0 * s.t).abs() < 1e-12);
                // F = −M dV/dt without gravity.
                assert!((s.force + fall.mass * s.accel).abs() < 1e-9 * s.force.abs().max(1.0));
            }
        }
    }

    #[test]
    fn free_fall_peak_without_gravity_matches_the_closed_form() {
        // Peak of F ∝ ζ/(M + aζ²)³ at aζ² = M/5: ζ* = √(M/(5a)), V* = 5V0/6, t* = (16/15) ζ*/V0,
        // F* = (250/216) a ζ* V0². ZFA, von Kármán: a = (π/2)·1000·3 = 4712.389, ζ* = 0.101135 m,
        // t* = 0.017541 s, F* = 1.157407 · 4712.389 · 0.101135 · 37.8225 = 20 863 N/m.
        // Wagner: a = (π/2)·1000·(π²/4)·3 = 11 627.4, ζ* = 0.0643848 m, t* = 0.0686771/6.15 = 0.0111670 s,
        // F* = 1.157407 · 11 627.4 · 0.0643848 · 37.8225 = 32 772 N/m.
        for (model, t_hand, f_hand) in [
            (EntryModel::VonKarman, 0.017_541, 20_863.2),
            (EntryModel::Wagner, 0.011_167, 32_771.8),
        ] {
            let fall = FreeFall {
                g: 0.0,
                ..FreeFall::zhao_faltinsen_aarsnes(model)
            };
            let a = fall.added_mass_coefficient();
            let z_star = (fall.mass / (5.0 * a)).sqrt();
            let f_star = 250.0 / 216.0 * a * z_star * fall.v0 * fall.v0;
            let t_star = 16.0 / 15.0 * z_star / fall.v0;
            let peak = fall.peak_force();
            assert!((peak.force - f_star).abs() < 1e-9 * f_star, "{peak:?}");
            assert!(
                (peak.t - t_star).abs() < 1e-6 * t_star,
                "{peak:?} vs {t_star}"
            );
            assert!((peak.v - 5.0 / 6.0 * fall.v0).abs() < 1e-5);
            assert!((f_star - f_hand).abs() < 1.0, "{model:?}: {f_star}");
            assert!((t_star - t_hand).abs() < 1e-6, "{model:?}: {t_star}");
        }
    }

    #[test]
    fn free_fall_with_gravity_matches_a_direct_integration() {
        // The exact form against RK4 on (ζ, V): dζ/dt = V, dV/dt = (M g − 2 a ζ V²)/(M + a ζ²).
        for model in EntryModel::ALL {
            let fall = FreeFall::zhao_faltinsen_aarsnes(model);
            let (m, a, g) = (fall.mass, fall.added_mass_coefficient(), fall.g);
            let t_chine = fall.chine_wetting_time();
            let times: Vec<Real> = (0..=40).map(|i| t_chine * i as Real / 40.0).collect();
            let rk = rk4_on_grid(
                |_, [z, v]: [Real; 2]| [v, (m * g - 2.0 * a * z * v * v) / (m + a * z * z)],
                [0.0, fall.v0],
                &times,
                1e-6,
            );
            let exact = fall.series(&times);
            assert_eq!(exact.len(), times.len());
            for (s, [z, v]) in exact.iter().zip(rk) {
                assert!(
                    (s.zeta - z).abs() < 1e-10,
                    "{model:?} t={}: {} vs {z}",
                    s.t,
                    s.zeta
                );
                assert!(
                    (s.v - v).abs() < 1e-9,
                    "{model:?} t={}: {} vs {v}",
                    s.t,
                    s.v
                );
                // F = M (g − dV/dt).
                assert!((s.force - m * (g - s.accel)).abs() < 1e-8 * s.force.max(1.0));
            }
            // The chines wet where c = B/2.
            let last = exact.last().unwrap();
            assert!((last.half_width - 0.5 * fall.breadth).abs() < 1e-10);
            // Gravity adds to the speed and so to the peak.
            let no_g = FreeFall { g: 0.0, ..fall };
            assert!(fall.peak_force().force > no_g.peak_force().force);
            // Past the chine wetting the series stops.
            assert_eq!(fall.series(&[0.0, 2.0 * t_chine]).len(), 1);
        }
    }

    #[test]
    fn free_fall_of_the_zhao_faltinsen_aarsnes_wedge() {
        // With gravity, from a separate Python script (Newton on the cubic, the peak by brute force on
        // 100 001 samples): von Kármán chines wet at 26.113 ms, V = 4.5519 m/s, peak 22 480 N/m at
        // 18.41 ms; Wagner chines wet at 16.746 ms, V = 4.4866 m/s, peak 34 369 N/m at 11.52 ms.
        for (model, t_chine, v_chine, f_peak, t_peak) in [
            (
                EntryModel::VonKarman,
                0.026_112_6,
                4.551_89,
                22_480.1,
                0.018_41,
            ),
            (
                EntryModel::Wagner,
                0.016_746_3,
                4.486_60,
                34_368.7,
                0.011_52,
            ),
        ] {
            let fall = FreeFall::zhao_faltinsen_aarsnes(model);
            assert!(
                (fall.chine_wetting_time() - t_chine).abs() < 1e-7,
                "{model:?}"
            );
            assert!((fall.state(t_chine).v - v_chine).abs() < 1e-4, "{model:?}");
            let peak = fall.peak_force();
            assert!((peak.force - f_peak).abs() < 0.1, "{model:?}: {peak:?}");
            assert!((peak.t - t_peak).abs() < 1e-5, "{model:?}: {peak:?}");
        }
    }

    #[test]
    fn free_fall_of_a_heavy_wedge_is_constant_speed() {
        // M → ∞: V stays V0 and F → π ρ k² V0³ t, the constant-speed result.
        for model in EntryModel::ALL {
            let fall = FreeFall {
                mass: 1e12,
                g: 0.0,
                ..FreeFall::zhao_faltinsen_aarsnes(model)
            };
            let t = 0.01;
            let s = fall.state(t);
            let f = model.constant_speed_force(fall.rho, fall.v0, t, fall.deadrise);
            assert!(
                (s.force / f - 1.0).abs() < 1e-6,
                "{model:?}: {} vs {f}",
                s.force
            );
            assert!((s.half_width - model.half_width(fall.v0, t, fall.deadrise)).abs() < 1e-9);
        }
    }
}
