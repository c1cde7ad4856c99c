//! The boundary terms between fluid particle `a` and boundary particle `k` (`r_ak = x_a − x_k`,
//! `r = |r_ak|`): the repulsive boundary force (Monaghan & Kajtar 2009, eqs. 3.1–3.3), its hard core
//! and the wall band's pressure term (ours):
//!
//! `f_ak = μ_ak (r_ak/r²) [(K/β) Φ(r/h) + (K_core/β) Φ(r/h_c)] − (V_k/ρ_a)(P_a⁺ + P_k − 2 P_ref) ∇_a W_ak`
//!
//! with `μ_ak = 2 m_k/(m_a + m_k)` and `Φ(q) = (1.77/32)(1 + 5q/2 + 2q²)(2 − q)⁵` for `q < 2` (a 1D
//! Wendland C4 profile). A body receives `F_k = −Σ_a m_a f_ak` ([`super::body_reaction_pass`], the
//! band's term there on gauge pressures, `P_ref = P_bg`), along the line of centres: linear and
//! angular momentum are conserved (crates/core/tests/boundary_reaction.rs).
//!
//! **The band** (`physics.wall_pressure`, default on): a wall or body is [`BAND_DEPTH`] lattice
//! layers of boundary particles behind its line, each of volume `V_k = dx²` ([`boundary_volume`]),
//! entering the pressure term as the mirror image of the fluid particle it acts on, with pressure
//! `P_k = P_a⁺ + ρ_a g·(r_k − r_a)` ([`mirror_pressure`]; with `physics.wall_interpolation`,
//! default off, the fluid's pressure interpolated at the mirror point, [`super::mirror_pass`]) and
//! no term where `P_k ≤ 0` (beyond the continued free surface). A particle beside a straight wall
//! then sees a complete support, balanced at any pressure; `P_ref` is the pressure term's reference
//! ([`super::momentum`]). With the band `K = 0` by default ([`default_wall_strength`]) and the hard
//! core keeps fluid out: `h_c = 0.45 dx` ([`core_h`]; range 0.9 dx, zero at rest, where the first
//! fluid layer lies 1.0 dx from the band), `K_core = 10 c0²` ([`default_core_strength`]).
//!
//! **The band's viscosity** (`physics.wall_viscosity` α_w, ours; default 0, off): a liquid's
//! particle and its mirror image form the viscous pair of Monaghan (1992), `ρ_a² Π_ak = α_w h c_a
//! ρ_a max(−v·r_ak, 0)/(r² + 0.01 h²)` with `v = 2 (v_a − v_k)`, added to the band's pressure
//! bracket (so it acts along `r_ak`, and the body takes its reaction); a gas's images carry none.
//! It stills the ringing of an entering body's load but adds a load of its own (docs/method.md
//! gives both), so it is off.

use super::fluid_constants::FluidConstants;
use super::params::{MirrorFields, PhysicsParams};
use crate::kernel::WendlandC2;
use crate::math::{Real, Vec2, Vector};

/// Depth of the band of boundary particles behind a wall line or inside a body outline \[dx\]: three
/// lattice layers, as far as the kernel support (3.2 dx at h = 1.6 dx) reaches from the first fluid
/// layer.
pub const BAND_DEPTH: Real = 3.0;

/// The hard core's smoothing length over the fluid spacing: range `2 h_c = 0.9 dx`, short of the
/// 1.0 dx between the first fluid layer and the band at rest.
pub const CORE_H_OVER_DX: Real = 0.45;

/// The hard core's smoothing length `h_c` \[m\] at fluid spacing `dx`.
pub fn core_h(dx: Real) -> Real {
    CORE_H_OVER_DX * dx
}

/// The volume `V_k` of a boundary particle \[m²\] at fluid spacing `dx`, `beta` boundary particles per
/// fluid spacing: `dx²` with the band (its particles lie on the fluid's lattice), else `dx · dx/β`.
pub fn boundary_volume(dx: Real, beta: Real, wall_pressure: bool) -> Real {
    if wall_pressure {
        dx * dx
    } else {
        dx * (dx / beta)
    }
}

/// The mass `m_k = ρ_max V_k` of a boundary particle [kg/m], `rho_max` the densest fluid's `ρ0`.
pub fn boundary_mass(rho_max: Real, volume: Real) -> Real {
    rho_max * volume
}

/// The default hard-core strength `K_core = 10 c0²` [m²/s²] of a fluid of sound speed `c0` (at `c0²`
/// a 20 m/s splash in the dam break went through a wall).
pub fn default_core_strength(c0: Real) -> Real {
    10.0 * c0 * c0
}

/// What the default boundary-force strength `K` of a fluid depends on ([`default_wall_strength`]).
#[derive(Clone, Copy, Debug)]
pub struct WallSetting {
    /// The band is on (`physics.wall_pressure`).
    pub wall_pressure: bool,
    /// Fluid spacing \[m\].
    pub dx: Real,
    /// `h/dx`.
    pub h_over_dx: Real,
    /// β: boundary particles per fluid spacing.
    pub beta: Real,
    /// The fluid's `ρ0` [kg/m³].
    pub rho0: Real,
    /// The densest fluid's `ρ0` [kg/m³] (the boundary particles' mass).
    pub rho_max: Real,
    /// The fluid's reference pressure `P_bg + ρ0 |g| H` \[Pa\], `H` the height of its regions.
    pub p_ref: Real,
    /// The fluid's sound speed [m/s].
    pub c0: Real,
}

/// The default boundary-force strength `K` of a fluid [m²/s²] (ours, measured): zero with the band,
/// which balances the fluid beside a wall at any pressure by itself. Without it the wall holds the
/// first lattice layer at 1.0 dx from the boundary particles at `p_ref`: `K = ratio(1.0)
/// (p_ref/ρ0) / μ`, `ratio` from [`balance_ratio`], `μ = 2 m_k/(m_a + m_k)` (the usual `K = c0²`
/// holds air at 1.63 dx at h = 1.6 dx, off the lattice, and the still tank blew up). `c0²` where that
/// is not positive and finite (no gravity, no background), or outside `0 < h/dx ≤ 10`,
/// `1 ≤ β ≤ 10`, where the lattice sums would run for ages (validation reports those keys).
pub fn default_wall_strength(s: &WallSetting) -> Real {
    let (beta, dx2) = (s.beta, s.dx * s.dx);
    let mf = mass_factor(s.rho0 * dx2, s.rho_max * dx2 / beta);
    let fallback = s.c0 * s.c0;
    if s.wall_pressure {
        return 0.0;
    }
    let h_over_dx = s.h_over_dx;
    if !(h_over_dx > 0.0 && h_over_dx <= 10.0 && (1.0..=10.0).contains(&beta)) {
        return fallback;
    }
    let ratio = balance_ratio(1.0, h_over_dx, beta, false);
    let k = ratio * (s.p_ref / s.rho0) / mf;
    if k.is_finite() && k > 0.0 {
        k
    } else {
        fallback
    }
}

/// `Φ(q)`, zero for `q ≥ 2`.
#[inline(always)]
pub fn phi(q: Real) -> Real {
    if q >= 2.0 {
        return 0.0;
    }
    let s = 2.0 - q;
    let s2 = s * s;
    (1.77 / 32.0) * (1.0 + 2.5 * q + 2.0 * q * q) * s2 * s2 * s
}

/// `f_ak / (K/β · mass factor)`: `(r_ak/r²) Φ(r/h)` [1/m]; zero outside the support.
#[inline(always)]
pub fn shape<V: Vector>(r_ak: V, r2: Real, inv_h: Real) -> V {
    let r = r2.sqrt();
    r_ak * (phi(r * inv_h) / r2)
}

/// The mass factor `2 m_k/(m_a + m_k)`.
#[inline(always)]
pub fn mass_factor(m_a: Real, m_k: Real) -> Real {
    2.0 * m_k / (m_a + m_k)
}

/// The fluid particle `a` a boundary particle acts on, as the boundary terms see it.
#[derive(Clone, Copy, Debug)]
pub struct FluidSide<V: Vector = Vec2> {
    /// `P_a⁺ = max(P_a, 0)` \[Pa\]: a wall pushes but never pulls in absolute terms.
    pub p_pos: Real,
    /// `ρ_a` [kg/m³].
    pub rho: Real,
    /// The body force at `a` [m/s²] (the image's hydrostatic difference).
    pub g: V,
    /// `2 P_ref` of the band's term \[Pa\].
    pub offset2: Real,
    /// `a` takes the difference form `P_k − P_a⁺` in the band's term, not the sum
    /// ([`crate::physics::momentum::PressureReference::BackgroundGasDifference`]).
    pub difference: bool,
    /// `α_w h c_a ρ_a` of the band's viscous term (0 for none; [`BoundaryTerms::viscosity`]).
    pub visc: Real,
    /// `a`'s velocity [m/s] (the band's viscous term only).
    pub vel: V,
}

/// The pressure sum `P_a⁺ + P_k − 2 P_ref` of the band's term for a fluid particle at `p_a_pos` ≥ 0
/// and its image at `p_k` ([`mirror_pressure`]), `offset2 = 2 P_ref`: none where `P_k ≤ 0`, an image
/// beyond the continued free surface, where no fluid continues.
#[inline(always)]
pub fn band_pressure(p_a_pos: Real, p_k: Real, offset2: Real) -> Real {
    if p_k > 0.0 {
        p_a_pos + p_k - offset2
    } else {
        0.0
    }
}

/// The difference form `P_k − P_a⁺` of [`band_pressure`], for a particle that takes it: none where
/// `P_k ≤ 0`.
#[inline(always)]
pub fn band_difference(p_a_pos: Real, p_k: Real) -> Real {
    if p_k > 0.0 { p_k - p_a_pos } else { 0.0 }
}

/// The absolute pressure (not clamped: ≤ 0 beyond the continued free surface, see
/// [`band_pressure`]) of boundary particle `k`'s mirror image as fluid particle `a` (at
/// `x_k + r_ak`, pressure `p_a_pos` ≥ 0, density `rho_a`, body force `g_a`) sees it: the interpolated
/// pressure at the mirror point ([`super::mirror_pass`]) or, without one, `a`'s own, plus the
/// hydrostatic difference to the particle.
#[inline(always)]
pub fn mirror_pressure<V: Vector>(
    mirror: &MirrorFields<V>,
    k: usize,
    p_a_pos: Real,
    rho_a: Real,
    g_a: V,
    r_ak: V,
) -> Real {
    match mirror.image(k) {
        None => p_a_pos - rho_a * g_a.dot(r_ak),
        Some((p_m, _, r_m)) => p_m + rho_a * g_a.dot(r_m),
    }
}

/// The boundary terms of one pass: the kernel, the ranges, the band's volume and the boundary
/// particles' mass.
#[derive(Clone, Copy, Debug)]
pub struct BoundaryTerms {
    kernel: WendlandC2,
    /// `(2h)²`: pairs at `r² <` this have terms \[m²\].
    pub support2: Real,
    inv_h: Real,
    /// `0.01 h²` of the band's viscous term \[m²\].
    eta2: Real,
    /// `α_w h` of the band's viscous term \[m\].
    visc_h: Real,
    /// `(2 h_c)²`, 0 without a hard core \[m²\].
    core2: Real,
    inv_core_h: Real,
    /// `V_k` of the band's term: the boundary volume with the band, 0 without \[m²\].
    band_volume: Real,
    /// `m_k` [kg/m].
    m_k: Real,
}

impl BoundaryTerms {
    /// The terms with `kernel` and the case's `params`.
    pub fn new<V: Vector>(kernel: WendlandC2, params: &PhysicsParams<V>) -> Self {
        let (core2, inv_core_h) = if params.core_h > 0.0 {
            (4.0 * params.core_h * params.core_h, 1.0 / params.core_h)
        } else {
            (0.0, 0.0)
        };
        Self {
            kernel,
            support2: kernel.support() * kernel.support(),
            inv_h: 1.0 / kernel.h,
            eta2: 0.01 * kernel.h * kernel.h,
            visc_h: params.wall_viscosity * kernel.h,
            core2,
            inv_core_h,
            band_volume: params.boundary_volume_band(),
            m_k: params.boundary_mass,
        }
    }

    /// The terms of boundary particle `k` on fluid particle `a` at `r_ak`, `r2 = |r_ak|²` below
    /// [`Self::support2`], before the strengths ([`BoundaryStrength`]); `mirror` gives the image's
    /// pressure ([`mirror_pressure`]).
    #[inline(always)]
    pub fn pair<V: Vector>(
        &self,
        mirror: &MirrorFields<V>,
        k: usize,
        r_ak: V,
        r2: Real,
        a: &FluidSide<V>,
        v_k: V,
    ) -> BoundaryPair<V> {
        let p_k = mirror_pressure(mirror, k, a.p_pos, a.rho, a.g, r_ak);
        let pressure = if a.difference {
            band_difference(a.p_pos, p_k)
        } else {
            band_pressure(a.p_pos, p_k, a.offset2)
        };
        // The image, the mirror `2 v_k − v_a` as in the continuity, approaches at `2 (v_a − v_k)`.
        let viscous = if a.visc > 0.0 {
            let vr = 2.0 * (a.vel - v_k).dot(r_ak);
            -a.visc * vr.min(0.0) / (r2 + self.eta2)
        } else {
            0.0
        };
        BoundaryPair {
            repulsion: shape(r_ak, r2, self.inv_h),
            core: (r2 < self.core2).then(|| shape(r_ak, r2, self.inv_core_h)),
            band: pressure + viscous,
            grad: self.kernel.dw_dr_over_r(r2.sqrt()),
        }
    }

    /// `α_w h c_a ρ_a`, the band's viscous coefficient on a particle of sound speed `c_a` and
    /// density `rho_a`: 0 for a gas's (its images keep no viscosity).
    #[inline(always)]
    pub fn viscosity(&self, c_a: Real, rho_a: Real, gas: bool) -> Real {
        if gas { 0.0 } else { self.visc_h * c_a * rho_a }
    }

    /// The strengths of the terms on a particle of mass `m_a` and density `rho_a` of fluid `consts`.
    #[inline(always)]
    pub fn strength<V: Vector>(
        &self,
        consts: &FluidConstants<V>,
        m_a: Real,
        rho_a: Real,
    ) -> BoundaryStrength {
        BoundaryStrength {
            mass_factor: mass_factor(m_a, self.m_k),
            k_over_beta: consts.k_over_beta,
            k_core_over_beta: consts.k_core_over_beta,
            band_volume_over_rho: self.band_volume / rho_a,
        }
    }
}

/// The boundary terms of one pair before the strengths ([`BoundaryTerms::pair`]).
#[derive(Clone, Copy, Debug)]
pub struct BoundaryPair<V: Vector = Vec2> {
    /// `(r_ak/r²) Φ(r/h)` [1/m].
    pub repulsion: V,
    /// `(r_ak/r²) Φ(r/h_c)` within the hard core's range `2 h_c` [1/m].
    pub core: Option<V>,
    /// `P_a⁺ + P_k − 2 P_ref` ([`band_pressure`]) \[Pa\].
    pub band: Real,
    /// `(1/r) dW/dr` [1/m⁴].
    pub grad: Real,
}

/// The strengths of the boundary terms on one fluid particle ([`BoundaryTerms::strength`]).
#[derive(Clone, Copy, Debug)]
pub struct BoundaryStrength {
    /// `μ_ak = 2 m_k/(m_a + m_k)`.
    pub mass_factor: Real,
    /// `K/β` [m²/s²].
    pub k_over_beta: Real,
    /// `K_core/β` [m²/s²].
    pub k_core_over_beta: Real,
    /// `V_k/ρ_a` of the band's term [m⁵/kg].
    pub band_volume_over_rho: Real,
}

impl<V: Vector> BoundaryPair<V> {
    /// `f_ak` [m/s²]: the acceleration of the fluid particle from this pair, the strengths applied
    /// per pair (the body-reaction pass; the momentum pass sums the pairs first, [`BoundarySums`]).
    #[inline(always)]
    pub fn acceleration(&self, s: &BoundaryStrength, r_ak: V) -> V {
        let mut repulsion = self.repulsion * s.k_over_beta;
        if let Some(core) = self.core {
            repulsion += core * s.k_core_over_beta;
        }
        let band = s.band_volume_over_rho * self.band * self.grad;
        repulsion * s.mass_factor - r_ak * band
    }
}

/// The sums of the boundary terms of one fluid particle over its boundary neighbours, the strengths
/// factored out (the momentum pass: one multiplication per particle, not per pair).
#[derive(Clone, Copy, Debug, Default)]
pub struct BoundarySums<V: Vector = Vec2> {
    repulsion: V,
    core: V,
    band: V,
}

impl<V: Vector> BoundarySums<V> {
    /// Adds pair `t` at `r_ak`.
    #[inline(always)]
    pub fn add(&mut self, t: &BoundaryPair<V>, r_ak: V) {
        self.repulsion += t.repulsion;
        self.band += r_ak * (t.band * t.grad);
        if let Some(core) = t.core {
            self.core += core;
        }
    }

    /// `acc + Σ_k f_ak` [m/s²] with the strengths `s` (in this order of operations).
    #[inline(always)]
    pub fn add_to(&self, acc: V, s: &BoundaryStrength) -> V {
        acc + (self.repulsion * s.k_over_beta + self.core * s.k_core_over_beta) * s.mass_factor
            - self.band * s.band_volume_over_rho
    }
}

/// `K_eq · 2m_k/(m_a+m_k) / (P/ρ)` that holds the first fluid layer at `gap = d/dx` from a straight
/// wall row in a uniform pressure, for kernel `h/dx` and `β` boundary particles per fluid spacing;
/// with the wall pressure model the band's three lattice rows lie at y = 0, −dx, −2dx (the fluid's
/// exact mirror when `gap = 1`), without it the wall is the one repulsive row. Negative where the
/// pressure alone pushes the layer off the wall.
pub fn balance_ratio(gap: Real, h_over_dx: Real, beta: Real, wall_pressure: bool) -> Real {
    let dx = 1.0;
    let k = WendlandC2::new(h_over_dx * dx);
    let reach = (2.0 * h_over_dx).ceil() as i32 + 1;
    // Average over the particle's lateral offsets against the boundary particles.
    let offsets = 8;
    let mut ratio = 0.0;
    for o in 0..offsets {
        let xa = (o as Real + 0.5) / offsets as Real * dx / beta;
        let a = Vec2::new(xa, gap * dx);
        // Fluid: the half lattice y = gap + j dx, j ≥ 0, x = xa + i dx.
        let mut grad_y = 0.0;
        for j in 0..=reach {
            for i in -reach..=reach {
                let b = Vec2::new(xa + i as Real * dx, (gap + j as Real) * dx);
                let r_ab = a - b;
                if r_ab.length_squared() > 0.0 {
                    grad_y += dx * dx * k.grad_w(r_ab).y;
                }
            }
        }
        // Wall: y = 0, x = n dx/β.
        let mut wall_y = 0.0;
        let nb = (reach as Real * beta).ceil() as i32 + 2;
        for n in -nb..=nb {
            let r_ak = a - Vec2::new(n as Real * dx / beta, 0.0);
            wall_y += shape(r_ak, r_ak.length_squared(), 1.0 / k.h).y / beta;
        }
        if wall_pressure {
            // The band: lattice rows at y = 0, −dx, −2dx under the wall's repulsive row, spacing dx.
            for row in 0..3 {
                for i in -reach..=reach {
                    let r_ak = a - Vec2::new(xa + i as Real * dx, -(row as Real) * dx);
                    grad_y += dx * dx * k.grad_w(r_ak).y;
                }
            }
        }
        ratio += 2.0 * grad_y / wall_y;
    }
    ratio / offsets as Real
}

/// The gap `d/dx` at which a wall of strength `ratio = K · 2m_k/(m_a+m_k) / (P/ρ)` holds the fluid,
/// limited to `[min_gap, max_gap]` (a non-positive pressure gives `max_gap`).
pub fn balance_gap(
    ratio: Real,
    h_over_dx: Real,
    beta: Real,
    wall_pressure: bool,
    min_gap: Real,
    max_gap: Real,
) -> Real {
    if ratio.is_nan() || ratio <= 0.0 || ratio.is_infinite() {
        return max_gap;
    }
    // balance_ratio increases with the gap: bisect.
    let (mut lo, mut hi) = (min_gap, max_gap);
    if balance_ratio(lo, h_over_dx, beta, wall_pressure) >= ratio {
        return min_gap;
    }
    if balance_ratio(hi, h_over_dx, beta, wall_pressure) <= ratio {
        return max_gap;
    }
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if balance_ratio(mid, h_over_dx, beta, wall_pressure) < ratio {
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
    fn phi_is_the_wendland_c4_profile() {
        assert!((phi(0.0) - 1.77).abs() < 1e-12);
        assert_eq!(phi(2.0), 0.0);
        assert!(phi(1.0) > phi(1.5));
    }

    #[test]
    fn balance_matches_the_prototype_table() {
        // The prototype's table (h = 1.5 dx, β = 2): 0.28 (0.5), 0.71 (1.0), 2.66 (1.5), 19.8 (2.0).
        for (gap, expected) in [(0.5, 0.28), (1.0, 0.71), (1.5, 2.66), (2.0, 19.8)] {
            let r = balance_ratio(gap, 1.5, 2.0, false);
            assert!(
                (r / expected - 1.0).abs() < 0.08,
                "gap {gap}: {r} vs {expected}"
            );
        }
        let d = balance_gap(
            balance_ratio(1.3, 1.5, 2.0, false),
            1.5,
            2.0,
            false,
            0.5,
            2.5,
        );
        assert!((d - 1.3).abs() < 1e-6);
        // With the wall pressure model (the mirror band) the pressure alone balances the first layer at
        // 1.0 dx: the repulsion left to supply is under 1 % of what the repulsion alone needs (0.71).
        let r = balance_ratio(1.0, 1.6, 2.0, true);
        let alone = balance_ratio(1.0, 1.6, 2.0, false);
        assert!(r.abs() < 0.01 * alone, "{r} vs {alone}");
    }
}
