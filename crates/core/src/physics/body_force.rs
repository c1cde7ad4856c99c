//! External body forces per unit mass, added to every fluid particle's acceleration:
//!
//! `g_a = g − Ω² (r_a − r_0)`
//!
//! gravity `g` and optionally a central force (the elliptical-drop test of Monaghan & Rafiee 2013,
//! appendix). Defaults: `physics.gravity = [0, −9.81]` m/s², no `physics.central_force`.

use crate::math::{Real, Vec2, Vector};

/// Body force field.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(bound = "")]
pub struct BodyForce<V: Vector = Vec2> {
    /// Gravity [m/s²].
    pub gravity: V,
    /// Optional central force: centre \[m\] and Ω² [1/s²].
    pub central: Option<(V, Real)>,
}

impl<V: Vector> BodyForce<V> {
    /// Acceleration at position `x` [m/s²].
    #[inline(always)]
    pub fn at(&self, x: V) -> V {
        match self.central {
            None => self.gravity,
            Some((c, omega2)) => self.gravity - (x - c) * omega2,
        }
    }

    /// Potential energy per unit mass at `x` [J/kg], zero at the origin.
    pub fn potential(&self, x: V) -> Real {
        let mut u = -self.gravity.dot(x);
        if let Some((c, omega2)) = self.central {
            u += 0.5 * omega2 * (x - c).length_squared();
        }
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The force is minus the gradient of the potential, with and without the central force.
    #[test]
    fn force_is_minus_the_gradient_of_the_potential() {
        let g = Vec2::new(0.3, -9.81);
        for central in [None, Some((Vec2::new(0.5, 0.2), 4.0))] {
            let f = BodyForce {
                gravity: g,
                central,
            };
            let x = Vec2::new(0.7, -0.4);
            let e = 1e-6;
            let grad = Vec2::new(
                f.potential(x + Vec2::X * e) - f.potential(x - Vec2::X * e),
                f.potential(x + Vec2::Y * e) - f.potential(x - Vec2::Y * e),
            ) / (2.0 * e);
            assert!(
                (f.at(x) + grad).length() < 1e-6,
                "{:?} vs {grad:?}",
                f.at(x)
            );
        }
        let plain = BodyForce {
            gravity: g,
            central: None,
        };
        assert_eq!(plain.at(Vec2::new(3.0, 4.0)), g);
    }
}
