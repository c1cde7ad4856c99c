//! Fluids and their equations of state.
//!
//! - Tait (weakly compressible water): `P = P_bg + B [(ρ/ρ0)^γ − 1]`, `B = ρ0 c0²/γ`,
//!   sound speed `c² = dP/dρ = c0² (ρ/ρ0)^(γ−1)`.
//! - Adiabatic ideal gas with physical stiffness: `P = P_bg + P_atm [(ρ/ρ0)^γ − 1]`,
//!   `c² = γ P_atm/ρ0 · (ρ/ρ0)^(γ−1)` (about 344 m/s for air at ρ0 = 1.2 kg/m³, γ = 1.4).
//!
//! **No tension** (ours, measured): the absolute pressure is clamped at zero — a fluid cavitates rather
//! than pull. Without the clamp the toe of the water-only dam break went into −300 kPa of tension
//! within 10 ms and shot particles out at 18 m/s (0.04 s); with it, 1.2 m/s. Where air is present the
//! absolute pressure stays near P_atm and the clamp never acts.
//!
//! The background pressure `P_bg` is added to every fluid of a case (`P_atm` where air is present, so
//! the air carries its physical absolute pressure; zero for a water-only free surface). Outputs report
//! gauge pressure `P − P_bg`.

use crate::math::Real;
use serde::{Deserialize, Serialize};

/// An equation of state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Eos {
    /// Tait: `B = ρ0 c0²/γ`.
    Tait {
        /// Reference sound speed c0 [m/s].
        c0: Real,
        /// Exponent γ (7 for water).
        gamma: Real,
    },
    /// Adiabatic ideal gas: the stiffness is the reference absolute pressure `p_ref`.
    Adiabatic {
        /// Absolute pressure at ρ0 \[Pa\] (P_atm for air).
        p_ref: Real,
        /// Ratio of specific heats γ (1.4 for air).
        gamma: Real,
    },
}

/// A fluid: reference density and equation of state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fluid {
    /// Name used in outputs ("water", "air").
    pub name: String,
    /// Reference density ρ0 [kg/m³].
    pub rho0: Real,
    /// Equation of state.
    pub eos: Eos,
    /// Background pressure P_bg \[Pa\].
    pub p_bg: Real,
    /// Boundary-force strength K [m²/s²] of this fluid's particles.
    pub k_wall: Real,
    /// Strength of the short-range hard core of the boundary force [m²/s²] (see
    /// [`crate::physics::boundary_force`]).
    pub k_core: Real,
}

impl Fluid {
    /// The EOS stiffness: `B = ρ0 c0²/γ` (Tait) or `p_ref` (gas) \[Pa\].
    #[inline]
    pub fn stiffness(&self) -> Real {
        match self.eos {
            Eos::Tait { c0, gamma } => self.rho0 * c0 * c0 / gamma,
            Eos::Adiabatic { p_ref, .. } => p_ref,
        }
    }

    /// The EOS exponent γ.
    #[inline]
    pub fn gamma(&self) -> Real {
        match self.eos {
            Eos::Tait { gamma, .. } | Eos::Adiabatic { gamma, .. } => gamma,
        }
    }

    /// An ideal gas (the adiabatic equation of state).
    pub fn is_gas(&self) -> bool {
        matches!(self.eos, Eos::Adiabatic { .. })
    }

    /// Reference sound speed `c0 = √(γ B/ρ0)` [m/s].
    pub fn c0(&self) -> Real {
        (self.gamma() * self.stiffness() / self.rho0).sqrt()
    }

    /// Absolute pressure (including P_bg) at density ρ \[Pa\], never below zero.
    #[inline]
    pub fn pressure(&self, rho: Real) -> Real {
        (self.p_bg + self.stiffness() * ((rho / self.rho0).powf(self.gamma()) - 1.0)).max(0.0)
    }

    /// Sound speed at density ρ [m/s].
    #[inline]
    pub fn sound_speed(&self, rho: Real) -> Real {
        let g = self.gamma();
        (g * self.stiffness() / self.rho0 * (rho / self.rho0).powf(g - 1.0)).sqrt()
    }

    /// Density at gauge pressure `p_gauge = P − P_bg` (the inverted EOS) [kg/m³].
    pub fn density_at_gauge(&self, p_gauge: Real) -> Real {
        let base = (p_gauge / self.stiffness() + 1.0).max(1e-6);
        self.rho0 * base.powf(1.0 / self.gamma())
    }

    /// Precomputed EOS constants for the hot loop.
    pub fn eos_constants(&self) -> EosConstants {
        let g = self.gamma();
        let b = self.stiffness();
        EosConstants {
            inv_rho0: 1.0 / self.rho0,
            gamma: g,
            int_power: integer_power(g - 1.0),
            b,
            p_bg: self.p_bg,
            c2_factor: g * b / self.rho0,
        }
    }
}

/// `γ − 1` as a small positive integer, when it is one (Tait water: γ = 7).
fn integer_power(g1: Real) -> Option<u32> {
    ((1.0..=8.0).contains(&g1) && g1.fract() == 0.0).then_some(g1 as u32)
}

/// The numbers the pair loop needs per fluid, resolved once.
#[derive(Clone, Copy, Debug)]
pub struct EosConstants {
    inv_rho0: Real,
    gamma: Real,
    /// `γ − 1` when it is a small integer: `x^(γ−1)` by multiplication instead of `powf` (five times
    /// cheaper; within an ulp or two of it).
    int_power: Option<u32>,
    b: Real,
    p_bg: Real,
    c2_factor: Real,
}

impl EosConstants {
    /// Absolute pressure and sound speed at density ρ.
    #[inline]
    pub fn pressure_and_sound_speed(&self, rho: Real) -> (Real, Real) {
        let x = rho * self.inv_rho0;
        let xg1 = match self.int_power {
            // γ = 7: x⁶ = (x³)².
            Some(6) => {
                let x3 = x * x * x;
                x3 * x3
            }
            Some(n) => x.powi(n as i32),
            None => x.powf(self.gamma - 1.0),
        };
        // No tension: a fluid cavitates rather than hold a negative absolute pressure.
        let p = (self.p_bg + self.b * (xg1 * x - 1.0)).max(0.0);
        (p, (self.c2_factor * xg1).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::P_ATM;

    fn water() -> Fluid {
        crate::sample::water(60.0, P_ATM, 3600.0, 3600.0)
    }

    fn air() -> Fluid {
        crate::sample::air(P_ATM, P_ATM)
    }

    #[test]
    fn inverse_eos_round_trips() {
        for f in [water(), air()] {
            for pg in [-5000.0, 0.0, 1234.5, 50_000.0] {
                let rho = f.density_at_gauge(pg);
                assert!((f.pressure(rho) - f.p_bg - pg).abs() < 1e-6 * (1.0 + pg.abs()));
            }
        }
    }

    #[test]
    fn no_tension() {
        let mut w = water();
        w.p_bg = 0.0;
        assert_eq!(w.pressure(990.0), 0.0);
        assert_eq!(w.eos_constants().pressure_and_sound_speed(990.0).0, 0.0);
        assert!(w.pressure(1010.0) > 0.0);
    }

    #[test]
    fn air_has_physical_sound_speed_and_absolute_pressure() {
        let a = air();
        // c = √(1.4 · 101325 / 1.2) = 343.8 m/s.
        assert!((a.c0() - 343.83).abs() < 0.05, "c_air = {}", a.c0());
        // Absolute pressure of a gas compressed adiabatically by 10 %: P_atm · 1.1^1.4 (gauge P_bg = P_atm).
        let gauge = a.pressure(1.32) - a.p_bg;
        assert!((gauge + P_ATM - P_ATM * 1.1f64.powf(1.4)).abs() < 1e-6);
        let w = water();
        assert!((w.c0() - 60.0).abs() < 1e-12);
        let (p, c) = w.eos_constants().pressure_and_sound_speed(1010.0);
        assert!((p - w.pressure(1010.0)).abs() < 1e-7 * p);
        assert!((c - w.sound_speed(1010.0)).abs() < 1e-9 * c);
        // The integer power (γ = 7) and powf agree to round-off over the range the fluid visits.
        for gamma in [7.0, 5.0, 2.0] {
            let f = Fluid {
                eos: Eos::Tait { c0: 60.0, gamma },
                ..water()
            };
            let e = f.eos_constants();
            for rho in [900.0, 999.0, 1000.0, 1003.7, 1100.0] {
                let (p, c) = e.pressure_and_sound_speed(rho);
                assert!(
                    (p - f.pressure(rho)).abs() <= 1e-12 * p,
                    "γ {gamma}, ρ {rho}"
                );
                assert!(
                    (c - f.sound_speed(rho)).abs() <= 1e-14 * c,
                    "γ {gamma}, ρ {rho}"
                );
            }
        }
    }
}
