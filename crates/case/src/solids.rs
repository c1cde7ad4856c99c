//! Solid primitives in three dimensions — box, sphere, cylinder, cone — for 3D regions, walls and
//! bodies: whether a point is inside, how deep, their closed-form volumes, and the lattice points of
//! a band of boundary particles inside the surface (as [`crate::mesh::Mesh::band_points`] for a
//! mesh).
//!
//! The depth of an inside point is its distance to the surface: for a box the nearest face; a
//! sphere `R − |p − c|`; a cylinder the nearer of the mantle (`R − ρ`, ρ the distance from the axis)
//! and the end caps; a cone (apex `a`, unit axis `e`, height H, base radius `R_b`, half-angle α with
//! `tan α = R_b/H`) the nearer of the base (`H − s`, s the distance along the axis) and the mantle,
//! `(s tan α − ρ) cos α` in the meridian plane.

use glam::{DVec3, IVec3};
use std::f64::consts::PI;

/// A solid primitive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Solid {
    /// An axis-aligned box from `min` to `max` \[m\].
    Box {
        /// The lower corner \[m\].
        min: DVec3,
        /// The upper corner \[m\].
        max: DVec3,
    },
    /// A sphere.
    Sphere {
        /// Centre \[m\].
        center: DVec3,
        /// Radius \[m\].
        radius: f64,
    },
    /// A circular cylinder from `base` along the unit `axis` for `length`.
    Cylinder {
        /// The centre of one end \[m\].
        base: DVec3,
        /// Unit axis from that end to the other.
        axis: DVec3,
        /// Length \[m\].
        length: f64,
        /// Radius \[m\].
        radius: f64,
    },
    /// A circular cone from its `apex` along the unit `axis` to a base of `base_radius` at `height`.
    Cone {
        /// The apex \[m\].
        apex: DVec3,
        /// Unit axis from the apex to the base.
        axis: DVec3,
        /// Height \[m\].
        height: f64,
        /// Radius of the base \[m\].
        base_radius: f64,
    },
}

impl Solid {
    /// The distance from `p` to the surface when `p` is inside (or on it), else `None` \[m\].
    pub fn depth(&self, p: DVec3) -> Option<f64> {
        let d = match *self {
            Solid::Box { min, max } => (p - min).min(max - p).min_element(),
            Solid::Sphere { center, radius } => radius - (p - center).length(),
            Solid::Cylinder {
                base,
                axis,
                length,
                radius,
            } => {
                let (s, rho) = axial(p - base, axis);
                (radius - rho).min(s).min(length - s)
            }
            Solid::Cone {
                apex,
                axis,
                height,
                base_radius,
            } => {
                let (s, rho) = axial(p - apex, axis);
                let alpha = (base_radius / height).atan();
                ((s * alpha.tan() - rho) * alpha.cos()).min(height - s)
            }
        };
        (d >= 0.0).then_some(d)
    }

    /// The volume \[m³\].
    pub fn volume(&self) -> f64 {
        match *self {
            Solid::Box { min, max } => (max - min).element_product(),
            Solid::Sphere { radius, .. } => 4.0 / 3.0 * PI * radius.powi(3),
            Solid::Cylinder { length, radius, .. } => PI * radius * radius * length,
            Solid::Cone {
                height,
                base_radius,
                ..
            } => PI * base_radius * base_radius * height / 3.0,
        }
    }

    /// A box that holds the solid `(min, max)` \[m\].
    pub fn bounds(&self) -> (DVec3, DVec3) {
        match *self {
            Solid::Box { min, max } => (min, max),
            Solid::Sphere { center, radius } => (center - radius, center + radius),
            Solid::Cylinder {
                base,
                axis,
                length,
                radius,
            } => {
                let top = base + length * axis;
                (base.min(top) - radius, base.max(top) + radius)
            }
            Solid::Cone {
                apex,
                axis,
                height,
                base_radius,
            } => {
                let base = apex + height * axis;
                (apex.min(base) - base_radius, apex.max(base) + base_radius)
            }
        }
    }

    /// The points of the lattice `origin + (i, j, k) dx` inside the solid and less than `depth`
    /// from its surface (all points inside for an infinite `depth`).
    pub fn band_points(&self, dx: f64, depth: f64, origin: DVec3) -> Vec<DVec3> {
        let (lo, hi) = self.bounds();
        let (first, last) = lattice_span(lo, hi, dx, origin);
        let mut points = Vec::new();
        for k in first.z..=last.z {
            for j in first.y..=last.y {
                for i in first.x..=last.x {
                    let p = origin + dx * IVec3::new(i, j, k).as_dvec3();
                    if self.depth(p).is_some_and(|d| d < depth) {
                        points.push(p);
                    }
                }
            }
        }
        points
    }
}

/// The distance along the unit `axis` and from it of the offset `r` \[m\].
fn axial(r: DVec3, axis: DVec3) -> (f64, f64) {
    let s = r.dot(axis);
    (s, (r - s * axis).length())
}

/// The index range `first..=last` of the lattice `origin + i dx` that covers the box `lo`–`hi`.
pub(crate) fn lattice_span(lo: DVec3, hi: DVec3, dx: f64, origin: DVec3) -> (IVec3, IVec3) {
    (
        ((lo - origin) / dx).floor().as_ivec3(),
        ((hi - origin) / dx).ceil().as_ivec3(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lattice points inside each solid at dx = 1 cm number its volume over dx³ within 1 %
    /// (the box exactly); every point's depth is its distance to the surface, checked on the axis.
    #[test]
    fn lattice_points_inside_fill_the_closed_form_volume() {
        let axis = DVec3::new(1.0, 2.0, 2.0) / 3.0;
        let solids = [
            Solid::Box {
                min: DVec3::ZERO,
                max: DVec3::new(0.3, 0.2, 0.1),
            },
            Solid::Sphere {
                center: DVec3::splat(0.5),
                radius: 0.2,
            },
            Solid::Cylinder {
                base: DVec3::ZERO,
                axis,
                length: 0.4,
                radius: 0.1,
            },
            Solid::Cone {
                apex: DVec3::new(0.2, 0.1, 0.0),
                axis,
                height: 0.3,
                base_radius: 0.15,
            },
        ];
        let dx = 0.01;
        for solid in solids {
            let n = solid
                .band_points(dx, f64::INFINITY, DVec3::splat(0.5 * dx))
                .len();
            let ratio = n as f64 * dx.powi(3) / solid.volume();
            assert!(
                (ratio - 1.0).abs() < 0.01,
                "{solid:?}: {n} points, ratio {ratio}"
            );
        }
        assert_eq!(
            solids[0]
                .band_points(dx, f64::INFINITY, DVec3::splat(0.005))
                .len(),
            6000
        );
        // On the axis, 5 cm above a cone's apex: 5 sin α from the mantle.
        let cone = solids[3];
        let alpha = (0.15f64 / 0.3).atan();
        let d = cone.depth(DVec3::new(0.2, 0.1, 0.0) + 0.05 * axis).unwrap();
        assert!((d - 0.05 * alpha.sin()).abs() < 1e-12, "{d}");
        assert_eq!(cone.depth(DVec3::new(0.2, 0.1, 0.0) - 0.01 * axis), None);
    }

    /// A sphere's band of three layers holds the lattice points of its shell within 1 %, all of
    /// them inside the surface and less than the band's depth from it.
    #[test]
    fn a_band_is_the_shell_inside_the_surface() {
        let (r, dx, depth) = (0.5, 0.02, 0.06);
        let sphere = Solid::Sphere {
            center: DVec3::ZERO,
            radius: r,
        };
        let band = sphere.band_points(dx, depth, DVec3::splat(0.001));
        let shell = 4.0 / 3.0 * PI * (r.powi(3) - (r - depth).powi(3)) / dx.powi(3);
        assert!(
            (band.len() as f64 / shell - 1.0).abs() < 0.01,
            "{} vs {shell}",
            band.len()
        );
        assert!(
            band.iter()
                .all(|p| p.length() <= r && p.length() > r - depth)
        );
    }
}
