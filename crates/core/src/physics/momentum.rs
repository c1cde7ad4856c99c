//! Pressure and interface terms of the momentum equation (Monaghan & Rafiee 2013; Yan et al. 2015,
//! eq. 2.2):
//!
//! `dv_a/dt = −Σ_b m_b [ (P_a + P_b)/(ρ_a ρ_b) + R_ab + Π_ab ] ∇_a W_ab + boundary forces + g`
//!
//! The symmetric `(P_a + P_b)/(ρ_a ρ_b)` follows from the Lagrangian with the volume-weighted
//! continuity equation; it keeps the force on a light particle beside a heavy one bounded, and
//! conserves momentum pair by pair. `b` runs over fluid particles of every fluid.
//!
//! **A reference pressure** (ours, [`PressureReference`], `physics.pressure_reference`, with the wall
//! band of [`super::boundary_force`]): the pressure term takes `P − P_ref` for every fluid pair and
//! `(P_a⁺ + P_k − 2 P_ref)` for the band ([`super::pressure_offset`]): `P_ref = P_bg`
//! (`"background"`, gauge pressures), or `"minimum"`: `P_min ≥ 0`, the least absolute pressure of
//! all fluid particles at this evaluation, or `"absolute"`: 0, or the lower of the background and a
//! minimum (`"background-or-minimum"`, `"background-or-gas-minimum"`: the default, below) or of
//! the gas's mean (`"background-or-gas-mean"`). The equation of state still gives
//! absolute pressures (clamped at zero, so a gauge pressure is never below `−P_bg`). A uniform
//! pressure has no net force in the continuum, and none on a complete support — which the band makes
//! of every support beside a wall — so subtracting one changes only the lattice forces. There, a
//! pressure P acts as the pair potential `(2 P/ρ) V W(r)`, and a square lattice is a saddle
//! of it: linearised about the lattice, a Bloch wave q has `ω² = (2P/ρ) V λ(q)`,
//! `λ` the least eigenvalue of `D(q) = Σ_b (1 − cos q·r_b) ∇∇W(r_b)` (pressure response included; the
//! continuity term is blind to it). For Wendland C2 at h = 1.6 dx, `λ = −0.0160/dx⁴` at
//! `q = (0, π/dx)`: alternate lattice columns sliding along each other (negative for every h/dx
//! from 1.2 to 2.5 except a window near 2.0), growing at `γ = 0.179 √(P/ρ)/dx`. With water at
//! `P_bg = 0`, `P/ρ` ≤ 6 m²/s²; with air at `P_atm`, 84,000 m²/s²: γ = 5,200 /s at dx = 0.01 m.
//! Measured on `"absolute"`, `piston` at dx = 0.01 with the piston held and no settling:
//! the columns beside the tube walls (seeded there) slide in alternation, growing at 4,520 /s
//! (h = 1.6 dx; 2,320 /s at 1.8 dx against 2,880 predicted, 5,370 /s at 1.3 dx against 7,240; none
//! at 2.0 dx), max speed 88 m/s within 0.05 s and the air at 1.08–2.76 ρ0. On `"background"` and on
//! `"minimum"`: 2.5e-4 m/s, air within 4.2e-5 of ρ0 (also after the default settling). The still
//! tank with air on `"background"` (dx = 0.025, 1 s): kinetic energy 0.24–3.6 J/m → 0.003–0.03
//! J/m, air 1.178–1.233 → 1.1999–1.2024 kg/m³. With `P_bg = 0` `"background"` and `"absolute"` are
//! the same.
//!
//! **The default, `"background-or-gas-minimum"`: `min(P_bg, P_min,gas)`**, the background or,
//! where an air particle is below it, the least pressure of the gas particles. Below the subtracted
//! pressure a pair is in tension, and in tension the radial part of the same potential is unstable
//! (SPH's tensile instability). On `P − P_bg` the free piston (dx = 0.01, thrown down at 2 m/s)
//! bounced once, then the expanding air (gauge down to −800 Pa) broke up: it kept ρ0 with voids in
//! it, and the piston rose to X = 0.61 m decelerating at g alone (at dx = 0.005 it left the tube at
//! 0.207 s). With no air particle in tension it bounces: period +4.0 % of the adiabatic theory at
//! dx = 0.01, +2.4 % at 0.005, +1.5 % at 0.0025 (falling as dx^0.7: the air's softness along walls,
//! see [`super::boundary_force`]), amplitude kept. On `"absolute"` pressures the run failed at
//! 52 ms (an air particle out through the top).
//! Why the gas: at the same tension T a lattice's instability grows as `√(T/ρ)`, 30 times slower
//! in water than in air, and the water's surface particles dip below `P_bg` with every ripple: the
//! least pressure of all particles (`"background-or-minimum"`) made the reference jump with them
//! (the still tank with air at dx = 0.02: 0.051 m/s against 0.045 on the background, limit 0.049;
//! the acoustic wave +2.02 %, limit 2 %); on the gas only 0.043 m/s, and water-only cases are on
//! the background. **Open: one air particle in a suction peak sets the reference of the whole
//! domain.** In the quick wedge (dx = 0.01) air under the keel dipped to −8 kPa gauge, every air
//! particle then carried a lattice offset of that size, and the peak force rose from 31.5 to 36.6
//! kN/m (with air against without 1.19, limit 1.1); at the wedge's own dx = 0.005 it is 29.3 against
//! 28.8 kN/m on the background (ratio 1.033). The mean pressure of the gas
//! (`"background-or-gas-mean"`) avoids that (quick wedge 31.5 kN/m) and is enough for the quick
//! piston (period 121.8 ms, amplitude 99.4 %), but at dx = 0.0025 the tension left to single air
//! particles broke the column up: period 124.4 ms (+6.3 %), 79.7 % of the amplitude kept. A
//! reference between the two (a low quantile of the gas's pressure) is the next thing to measure.
//! `"minimum"` alone (`P_min ≥ 0` of all particles): acoustic +2.05 %, and it does not resist a
//! uniform compression, so the density diffusion (which slowly compacts the particles) is off by
//! default on it.
//!
//! Interface term (form ours), only between particles of different fluids:
//! `R_ab = ε (|P_a − P_bg| + |P_b − P_bg|)/(ρ_a ρ_b)` — on gauge pressures, because on absolute ones it
//! would add a false repulsion of about `ε P_bg`. The case's `physics.interface_epsilon`, default 0.04
//! (below).
//!
//! Measured on the rising bubble (dx = R/10, water c = 30 m/s; initial acceleration against the
//! potential-flow 9.04 m/s² of its tank): with ε = 0 its top breaks into air fingers (a
//! particle-scale Rayleigh–Taylor instability: nothing resists it without surface tension) and the
//! bubble into pieces (68 % of the air in the main body), whose fingers run ahead (9.38 m/s²; at
//! α = 0.01–0.02 with c = 100 m/s 10.0–10.2, above even the open-water 9.79) and the nose rises
//! at 0.76 m/s against its cap's 0.46; 9.58, 9.38, 9.53 m/s² at dx = R/5, R/10, R/20 (+4–6 %).
//! ε = 0.01 still breaks it up (40 % in the main body; 9.23 m/s²). With ε = 0.05 or 0.1 it stays
//! one cap with skirts and its nose rises within 10–12 % of `½ √(g R_c)`, but the start is 9 %
//! slow at every resolution (ε = 0.1: 7.93, 8.19, 8.21 m/s² at dx = R/5, R/10, R/20; ε = 0.05
//! 8.22; in a 2 m × 1.6 m tank 8.43 against 9.55). On the still tank with air (dx = 0.02) the
//! values that keep the bubble whole disturb the rest: largest speed 0.056 (ε = 0.05) and
//! 0.069 m/s (0.1) against 0.043 with ε = 0 and 0.047 with 0.01 (limit 0.049), the air's square
//! lattice sliding near the centre line as at dx = 0.025 without ε; the term raises the air's
//! overpressure (162 → 169 → 184 → 204 Pa for ε = 0, 0.01, 0.05, 0.1), which drives that
//! instability. So the bubble needs ε ≥ 0.05 and the tank allows ε ≤ 0.01. The wedge with air barely notices ε = 0.1 (peak 29.0 against 29.3 kN/m; at
//! dx = 0.01 the with/without-air peak ratio goes from 1.188 to 0.993), nor does the catamaran's
//! pocket (2.5 % from p V^1.4 either way). So no ε kept the interface sharper without disturbing
//! the tank (the term's purpose), and the default was 0.
//!
//! The measurements above start from the square lattice. With the relaxed start of the gas
//! ([`crate::relax`], `resolution.relax = "gas"`, the default) the bubble's air no longer sits on
//! a lattice 7 kPa above the background (growth 1,400 /s at dx = 0.01) and its start matches the
//! theory: 8.93 m/s² against 9.04 (dx = R/10, ε = 0) — the lattice's 9.38 was sped up by the
//! fingers. But the top still fingers later (the air within a support of the water stays on the
//! lattice: relaxed against a uniform pressure it is out of balance with the water's, and the start
//! jumps to 10.76 m/s²), and by 0.4 s the bubble is in pieces (43 % of the air in the main body; nose
//! 0.86 against ½√(g R_c) = 0.44 m/s). Relaxed with ε = 0.02 / 0.05: 8.29 / 8.14 m/s², 48 / 100 %
//! in the main body, the nose within 20 % of its cap speed only at 0.05. The still tank with air at
//! dx = 0.02 and ε = 0.05 moves at 0.058 m/s relaxed (0.056 on the lattice): the window stays empty.
//!
//! **The default, ε = 0.04.** The slow start with ε was the quiet start's doing, not the term's: a
//! bubble released from rest is not at rest, and the default settling (0.1 s at 20 /s) let it rise
//! 2.5 cm and flatten before t = 0. Without it (the bubble case sets `run.settle_time = 0`), dx =
//! R/10, relaxed air, against 8.99 m/s² (the tank's theory at the true start height):
//!
//! | ε | start [m/s²] | air in the main body | nose / ½√(g R_c) [m/s] | still tank, dx 0.02 [m/s] |
//! |---|---|---|---|---|
//! | 0 | 8.94 (−0.6 %) | 45 % (in pieces) | 0.699 / 0.436 (+60 %) | 0.044 |
//! | 0.03 | 8.71 (−3.1 %) | 100 % (a dimple at the top) | 0.676 / 0.550 (+23 %) | 0.041 |
//! | 0.04 | 8.72 (−3.0 %) | 100 % (a smooth cap) | 0.695 / 0.558 (+25 %) | 0.047 |
//! | 0.05 | 8.72 (−3.0 %) | 100 % (a smooth cap) | 0.626 / 0.647 (−3 %) | 0.058 |
//!
//! (still tank: largest speed over 1 s from the run's diagnostics, limit 2 % of √(gH) = 0.0485;
//! at dx = 0.025, ε = 0.04: 0.048.) From ε = 0.03 on the bubble stays one cap with skirts; 0.04 is
//! the largest value the still tank allows, and its top stays smooth. The nose check then fails by
//! the fitted nose radius: the nose rises at 0.62–0.72 m/s for every ε ≥ 0.03 over the last
//! quarter, while the circle fitted to its top swings between 0.09 and 0.23 m from sample to
//! sample (mean 0.12 m at ε = 0.04, 0.16 m at 0.05). At dx = R/20 with ε = 0.04 (the bubble
//! case's resolution since): start 8.84 m/s² (−1.7 %), nose 0.684 against ½√(g R_c) = 0.599 m/s
//! (R_c = 0.146 m, +14 %), one cap with rolled skirts — both checks hold.

use crate::math::Real;

/// The uniform pressure the pressure term subtracts from every absolute pressure (see the module doc;
/// only with the wall band, `PhysicsParams::wall_pressure`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PressureReference {
    /// None: absolute pressures.
    Absolute,
    /// The background `P_bg`: gauge pressures.
    Background,
    /// The least absolute pressure of all fluid particles, `P_min ≥ 0`: no pair in tension.
    Minimum,
    /// The background, or the least absolute pressure where some particle is below it:
    /// `min(P_bg, P_min)`. Gauge pressures while nothing is below the background, and no pair in
    /// tension when something is (air expanding below the atmosphere). Measured: the free piston
    /// (dx = 0.01, with density diffusion) bounces with its amplitude kept (100 %, period +4.0 %,
    /// as on `Minimum`), where `Background` breaks its air up on the up-stroke; but as the default
    /// the acoustic standing wave is at +2.02 % (limit 2 %) and the still tank's air reaches
    /// 0.051 m/s (limit 0.049): the reference then jumps whenever one particle dips below `P_bg`.
    BackgroundOrMinimum,
    /// The background, or the least absolute pressure of the gas particles where one is below it:
    /// `min(P_bg, P_min,gas)`. No air particle is ever in tension; a liquid may be, a little (at
    /// the same tension its lattice instability grows `√(ρ_w/ρ_a)` ≈ 30 times slower). Unlike
    /// `BackgroundOrMinimum` it does not jump with the noise of the water's surface particles.
    /// The default (see the module doc). Its weakness: one air particle in a suction peak sets it
    /// for the whole domain (the quick wedge, below).
    #[default]
    BackgroundOrGasMinimum,
    /// The background, or the mean absolute pressure of the gas particles where that is lower:
    /// `min(P_bg, P̄_gas)`: takes away the tension of the air as a whole, not that of single
    /// particles. Not enough for the free piston at dx = 0.0025 (see the module doc).
    BackgroundOrGasMean,
}

/// `(P_a + P_b) · f`: the pressure part of the bracket, `(P_a + P_b)/(ρ_a ρ_b)` for `f = 1/(ρ_a ρ_b)`.
/// The pass uses `f = V_b = m_b/ρ_b` (the bracket times `m_b ρ_a`) and divides the sum by `ρ_a` once,
/// so there is no division per pair.
#[inline(always)]
pub fn pressure_term(p_a: Real, p_b: Real, f: Real) -> Real {
    (p_a + p_b) * f
}

/// `R_ab` for a pair of different fluids, from gauge pressures `pg_a = P_a − P_bg`, `pg_b`, with the
/// same factor `f` as [`pressure_term`] (`R_ab` itself for `f = 1/(ρ_a ρ_b)`).
#[inline(always)]
pub fn interface_term(epsilon: Real, pg_a: Real, pg_b: Real, f: Real) -> Real {
    epsilon * (pg_a.abs() + pg_b.abs()) * f
}
