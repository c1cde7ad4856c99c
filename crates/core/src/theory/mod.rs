//! Analytic and semi-analytic results the simulations are compared with (physics.md §9–10), one file
//! per test:
//!
//! - [`elliptical_drop`]: the elliptical drop of Monaghan & Rafiee (2013), physics.md §10;
//! - [`bubble`]: the rising bubble's added-mass acceleration and Davies–Taylor cap speed, §9.1;
//! - [`piston`]: the piston on an adiabatic air column, its equilibrium, period and trajectory, §9.2;
//! - [`wedge`]: von Kármán and Wagner at constant speed, and the momentum model of a free fall, §9.3;
//! - [`pocket`]: the catamaran's trapped air against the adiabat `p V^γ = const`, §9.4.
//!
//! Everything is per metre of span (2D), in SI units. The tools that process measured series (fits,
//! periods, derivatives) live in [`crate::analysis`].

pub mod elliptical_drop;

pub use elliptical_drop::elliptical_drop;
