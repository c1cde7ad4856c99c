//! External body forces per unit mass: gravity `g`, and optionally a central force `−Ω² (r − r_0)`
//! (the elliptical-drop test of Monaghan & Rafiee 2013, appendix).

use crate::math::{Real, Vector};

/// Body force field.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BodyForce {
    /// Gravity [m/s²].
    pub gravity: Vector,
    /// Optional central force: centre [m] and Ω² [1/s²].
    pub central: Option<(Vector, Real)>,
}

impl BodyForce {
    /// Acceleration at position `x` [m/s²].
    #[inline(always)]
    pub fn at(&self, x: Vector) -> Vector {
        match self.central {
            None => self.gravity,
            Some((c, omega2)) => self.gravity - omega2 * (x - c),
        }
    }

    /// Potential energy per unit mass at `x` [J/kg], zero at the origin.
    pub fn potential(&self, x: Vector) -> Real {
        let mut u = -self.gravity.dot(x);
        if let Some((c, omega2)) = self.central {
            u += 0.5 * omega2 * (x - c).length_squared();
        }
        u
    }
}
