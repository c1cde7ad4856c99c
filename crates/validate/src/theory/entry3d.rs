//! An axisymmetric body (a cone or a sphere) entering calm water, in three dimensions: the
//! von Kármán and Wagner models at constant speed and the momentum model of a free fall.
//!
//! Velocities and the penetration ζ are positive downward; the force is the vertical force of the
//! water on the body, positive upward. **Added mass**: a disc of radius c with water on one side,
//! `m_a = (4/3) ρ c³`, half that of a disc in unbounded water, `(8/3) ρ c³` (Lamb). **Wetted
//! radius**:
//! - a cone of deadrise β: von Kármán `c = ζ cot β`, Wagner `c = (4/π) ζ cot β`;
//! - a sphere of radius R (while `c ≪ R`): von Kármán `c² = 2 R ζ`, Wagner `c² = 3 R ζ`.
//!
//! Both give `m_a = a ζ^p`: the cone `a = (4/3) ρ k³`, p = 3 (`k` the factor of `c = k ζ`); the sphere
//! `a = (4/3) ρ (n R)^{3/2}`, p = 3/2 (`n` = 2 or 3).
//!
//! **Constant speed V** (`ζ = V t`): `F = d(m_a V)/dt = a p ζ^{p−1} V²`; for the cone
//! `F = 4 ρ k³ V⁴ t²` (`F/(ρ V⁴ t²)` = 20.78 von Kármán, 42.89 Wagner at β = 30°), for the sphere
//! `F = 2 n^{3/2} ρ R^{3/2} V^{5/2} t^{1/2}`.
//!
//! **Free fall** of a body of mass M from the entry speed V0, gravity on the body:
//! `d/dt[(M + a ζ^p) V] = M g`, so `(M + a ζ^p) V = M (V0 + g t)`, which integrates once more to
//! `M ζ + a ζ^{p+1}/(p + 1) = M (V0 t + g t²/2)`, one real root (the left side increases with ζ;
//! Newton from above). The force `F = d(m_a V)/dt = M (g − dV/dt)`, with
//! `dV/dt = (M g − a p ζ^{p−1} V²)/(M + a ζ^p)`.

use airwater_core::math::Real;
use std::f64::consts::PI;

/// The two classical spreading laws of the wetted radius.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// von Kármán (1929): the geometric intersection with the undisturbed surface.
    VonKarman,
    /// Wagner (1932): the water's pile-up included.
    Wagner,
}

/// The entering body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Body {
    /// A cone of deadrise β \[rad\] (the angle of its surface to the water), apex down.
    Cone {
        /// Deadrise β \[rad\].
        deadrise: Real,
    },
    /// A sphere of radius R \[m\].
    Sphere {
        /// Radius \[m\].
        radius: Real,
    },
}

impl Body {
    /// The penetration ζ at which `model`'s wetted radius is `c` \[m\]: the inverse of
    /// `c = k ζ` (cone) and `c² = n R ζ` (sphere).
    pub fn penetration_at(self, model: Model, c: Real) -> Real {
        match (self, model) {
            (Body::Cone { deadrise }, Model::VonKarman) => c * deadrise.tan(),
            (Body::Cone { deadrise }, Model::Wagner) => c * deadrise.tan() * PI / 4.0,
            (Body::Sphere { radius }, Model::VonKarman) => c * c / (2.0 * radius),
            (Body::Sphere { radius }, Model::Wagner) => c * c / (3.0 * radius),
        }
    }
}

/// The added mass `m_a = a ζ^p` of a body under a model in water of density ρ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AddedMass {
    /// `a` [kg/m^p].
    pub a: Real,
    /// `p`.
    pub p: Real,
}

impl AddedMass {
    /// The added mass law of `body` under `model` in water of density `rho`.
    pub fn of(body: Body, model: Model, rho: Real) -> Self {
        match body {
            Body::Cone { deadrise } => {
                let k = match model {
                    Model::VonKarman => 1.0,
                    Model::Wagner => 4.0 / PI,
                } / deadrise.tan();
                Self {
                    a: 4.0 / 3.0 * rho * k * k * k,
                    p: 3.0,
                }
            }
            Body::Sphere { radius } => {
                let n = match model {
                    Model::VonKarman => 2.0,
                    Model::Wagner => 3.0,
                };
                Self {
                    a: 4.0 / 3.0 * rho * (n * radius).powf(1.5),
                    p: 1.5,
                }
            }
        }
    }

    /// `m_a(ζ)` \[kg\].
    pub fn at(&self, zeta: Real) -> Real {
        self.a * zeta.powf(self.p)
    }

    /// The force at constant speed `v` at time `t` after contact \[N\]: `a p (v t)^{p−1} v²`.
    pub fn constant_speed_force(&self, v: Real, t: Real) -> Real {
        self.a * self.p * (v * t).powf(self.p - 1.0) * v * v
    }
}

/// The free fall of a body of mass `mass` \[kg\] from the entry speed `v0` \[m/s\] with gravity `g`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeFall {
    /// The added mass law.
    pub added: AddedMass,
    /// Body mass \[kg\].
    pub mass: Real,
    /// Entry speed \[m/s\], downward.
    pub v0: Real,
    /// Gravity [m/s²] (9.81; 0 for none).
    pub g: Real,
}

/// The state of a free fall at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FallState {
    /// Time after contact \[s\].
    pub t: Real,
    /// Penetration \[m\].
    pub zeta: Real,
    /// Velocity, downward \[m/s\].
    pub v: Real,
    /// The water's force on the body, upward \[N\].
    pub force: Real,
}

impl FreeFall {
    /// The penetration at `t`: the root of `M ζ + a ζ^{p+1}/(p+1) = M (V0 t + g t²/2)`.
    pub fn penetration(&self, t: Real) -> Real {
        let (m, a, p) = (self.mass, self.added.a, self.added.p);
        let rhs = m * (self.v0 * t + 0.5 * self.g * t * t);
        // From above: ζ = rhs/M is past the root, and the left side is convex for ζ > 0.
        let mut zeta = (rhs / m).max(0.0);
        for _ in 0..100 {
            let f = m * zeta + a * zeta.powf(p + 1.0) / (p + 1.0) - rhs;
            let df = m + a * zeta.powf(p);
            let step = f / df;
            zeta -= step;
            if step.abs() <= 1e-15 * zeta.abs().max(1e-300) {
                break;
            }
        }
        zeta
    }

    /// The state at `t` after contact.
    pub fn state(&self, t: Real) -> FallState {
        let (m, ad) = (self.mass, self.added);
        let zeta = self.penetration(t);
        let v = m * (self.v0 + self.g * t) / (m + ad.at(zeta));
        let dv = (m * self.g - ad.a * ad.p * zeta.powf(ad.p - 1.0) * v * v) / (m + ad.at(zeta));
        FallState {
            t,
            zeta,
            v,
            force: m * (self.g - dv),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RHO: Real = 1000.0;

    /// At constant speed the cone's force is `4 ρ k³ V⁴ t²` (k = cot β, and (4/π) cot β for Wagner)
    /// and the sphere's `2 n^{3/2} ρ R^{3/2} V^{5/2} √t`; each is `d(m_a V)/dt` by a central
    /// difference.
    #[test]
    fn constant_speed_forces_are_the_rate_of_the_added_momentum() {
        let beta = 30f64.to_radians();
        let (v, t): (Real, Real) = (6.0, 0.01);
        for (model, k) in [
            (Model::VonKarman, 1.0 / beta.tan()),
            (Model::Wagner, 4.0 / PI / beta.tan()),
        ] {
            let cone = AddedMass::of(Body::Cone { deadrise: beta }, model, RHO);
            let want = 4.0 * RHO * k.powi(3) * v.powi(4) * t * t;
            assert!((cone.constant_speed_force(v, t) / want - 1.0).abs() < 1e-12);
            let n: Real = if model == Model::VonKarman { 2.0 } else { 3.0 };
            let r: Real = 0.25;
            let sphere = AddedMass::of(Body::Sphere { radius: r }, model, RHO);
            let want = 2.0 * n.powf(1.5) * RHO * r.powf(1.5) * v.powf(2.5) * t.sqrt();
            assert!((sphere.constant_speed_force(v, t) / want - 1.0).abs() < 1e-12);
            for law in [cone, sphere] {
                let e = 1e-7;
                let rate = (law.at(v * (t + e)) * v - law.at(v * (t - e)) * v) / (2.0 * e);
                assert!((law.constant_speed_force(v, t) / rate - 1.0).abs() < 1e-6);
            }
        }
        // The wetted radius of the sphere under von Kármán: c² = 2Rζ, so m_a = (4/3) ρ c³.
        let s = AddedMass::of(Body::Sphere { radius: 0.5 }, Model::VonKarman, RHO);
        let c = (2.0f64 * 0.5 * 0.01).sqrt();
        assert!((s.at(0.01) / (4.0 / 3.0 * RHO * c.powi(3)) - 1.0).abs() < 1e-12);
    }

    /// The penetration at which a model's wetted radius is c gives the added mass of the wetted
    /// disc, `(4/3) ρ c³`, for both bodies and both models.
    #[test]
    fn the_penetration_of_a_wetted_radius_gives_the_disc_added_mass() {
        let c = 0.07;
        for body in [
            Body::Cone {
                deadrise: 30f64.to_radians(),
            },
            Body::Sphere { radius: 0.2 },
        ] {
            for model in [Model::VonKarman, Model::Wagner] {
                let zeta = body.penetration_at(model, c);
                let m = AddedMass::of(body, model, RHO).at(zeta);
                let disc = 4.0 / 3.0 * RHO * c * c * c;
                assert!(
                    (m / disc - 1.0).abs() < 1e-12,
                    "{body:?} {model:?}: {m} vs {disc}"
                );
            }
        }
    }

    /// The free fall's penetration (the root of the integrated momentum balance) changes at its
    /// velocity, and its force is `d(m_a V)/dt`, by central differences, for both bodies, with and
    /// without gravity; the water slows the body.
    #[test]
    fn a_free_fall_keeps_the_momentum_of_body_and_added_mass() {
        let bodies = [
            Body::Cone {
                deadrise: 20f64.to_radians(),
            },
            Body::Sphere { radius: 0.3 },
        ];
        for body in bodies {
            for g in [9.81, 0.0] {
                let fall = FreeFall {
                    added: AddedMass::of(body, Model::Wagner, RHO),
                    mass: 50.0,
                    v0: 5.0,
                    g,
                };
                for t in [0.002, 0.01, 0.03] {
                    let s = fall.state(t);
                    let e = 1e-6;
                    let (a, b) = (fall.state(t - e), fall.state(t + e));
                    assert!(((b.zeta - a.zeta) / (2.0 * e) / s.v - 1.0).abs() < 1e-6);
                    let rate =
                        (fall.added.at(b.zeta) * b.v - fall.added.at(a.zeta) * a.v) / (2.0 * e);
                    assert!(
                        (rate / s.force - 1.0).abs() < 1e-5,
                        "{body:?}: {rate} vs {}",
                        s.force
                    );
                    assert!(s.v < fall.v0 + g * t && s.force > 0.0);
                }
            }
        }
    }
}
