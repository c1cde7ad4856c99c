//! Solids in three dimensions — box, sphere, cylinder, cone, and a closed triangle mesh — for 3D
//! regions, walls and bodies: whether a point is inside, how deep, their volumes and mass
//! properties, and the lattice points of a band of boundary particles inside the surface. The
//! primitives' answers are closed forms (here); a mesh's are searched over its triangles
//! ([`crate::mesh_solid`]).
//!
//! The depth of an inside point is its distance to the surface: for a box the nearest face; a
//! sphere `R − |p − c|`; a cylinder the nearer of the mantle (`R − ρ`, ρ the distance from the axis)
//! and the end caps; a cone (apex `a`, unit axis `e`, height H, base radius `R_b`, half-angle α with
//! `tan α = R_b/H`) the nearer of the base (`H − s`, s the distance along the axis) and the mantle,
//! `(s tan α − ρ) cos α` in the meridian plane.
//!
//! Mass properties per unit density (about the centroid): a box `V (b² + c²)/12` about x and so on;
//! a sphere `(2/5) V R²`; a cylinder `V R²/2` about its axis and `V (3R² + L²)/12` across it; a
//! cone its centroid `3H/4` from the apex, `(3/10) V R_b²` about its axis and
//! `V (3R_b²/20 + 3H²/80)` across it.

use crate::mesh::MassProperties;
use crate::mesh_solid::MeshSolid;
use airwater_core::math::closest_on_segment;
use glam::{DMat3, DVec2, DVec3, IVec3};
use std::f64::consts::PI;
use std::sync::Arc;

/// A solid: a primitive or a closed mesh.
#[derive(Clone, Debug, PartialEq)]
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
    /// A closed triangle mesh, outward.
    Mesh(Arc<MeshSolid>),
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
            Solid::Mesh(ref m) => return m.depth_within(p, f64::INFINITY),
        };
        (d >= 0.0).then_some(d)
    }

    /// Whether `p` lies inside the solid or on its surface.
    pub fn contains(&self, p: DVec3) -> bool {
        match self {
            Solid::Mesh(m) => m.contains(p),
            _ => self.depth(p).is_some(),
        }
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
            Solid::Mesh(ref m) => m.mass_properties().volume,
        }
    }

    /// The smallest axis-aligned box that holds the solid `(min, max)` \[m\] (a disc of radius R
    /// across the unit axis e reaches `R √(1 − e_i²)` along axis i).
    pub fn bounds(&self) -> (DVec3, DVec3) {
        let disc = |axis: DVec3, r: f64| r * (DVec3::ONE - axis * axis).max(DVec3::ZERO).sqrt();
        match *self {
            Solid::Box { min, max } => (min, max),
            Solid::Sphere { center, radius } => (center - radius, center + radius),
            Solid::Cylinder {
                base,
                axis,
                length,
                radius,
            } => {
                let (top, d) = (base + length * axis, disc(axis, radius));
                (base.min(top) - d, base.max(top) + d)
            }
            Solid::Cone {
                apex,
                axis,
                height,
                base_radius,
            } => {
                let (base, d) = (apex + height * axis, disc(axis, base_radius));
                (apex.min(base - d), apex.max(base + d))
            }
            Solid::Mesh(ref m) => m.bounds(),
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
                    let within = match self {
                        Solid::Mesh(m) => m.depth_within(p, depth).is_some(),
                        _ => self.depth(p).is_some_and(|d| d < depth),
                    };
                    if within {
                        points.push(p);
                    }
                }
            }
        }
        points
    }
}

impl Solid {
    /// Volume, centroid and inertia tensor about the centroid per unit density (see the module
    /// doc).
    pub fn mass_properties(&self) -> MassProperties {
        let volume = self.volume();
        // An axisymmetric tensor: `across` perpendicular to the unit `axis`, `along` about it.
        let axisymmetric = |axis: DVec3, along: f64, across: f64| {
            let outer = DMat3::from_cols(axis * axis.x, axis * axis.y, axis * axis.z);
            DMat3::from_diagonal(DVec3::splat(across)) + (along - across) * outer
        };
        let (centroid, inertia) = match *self {
            Solid::Box { min, max } => {
                let e = (max - min) * (max - min) / 12.0;
                (
                    0.5 * (min + max),
                    DMat3::from_diagonal(volume * DVec3::new(e.y + e.z, e.x + e.z, e.x + e.y)),
                )
            }
            Solid::Sphere { center, radius } => (
                center,
                DMat3::from_diagonal(DVec3::splat(0.4 * volume * radius * radius)),
            ),
            Solid::Cylinder {
                base,
                axis,
                length,
                radius,
            } => (
                base + 0.5 * length * axis,
                axisymmetric(
                    axis,
                    0.5 * volume * radius * radius,
                    volume * (3.0 * radius * radius + length * length) / 12.0,
                ),
            ),
            Solid::Cone {
                apex,
                axis,
                height,
                base_radius,
            } => {
                let r2 = base_radius * base_radius;
                (
                    apex + 0.75 * height * axis,
                    axisymmetric(
                        axis,
                        0.3 * volume * r2,
                        volume * (0.15 * r2 + 0.0375 * height * height),
                    ),
                )
            }
            Solid::Mesh(ref m) => return m.mass_properties(),
        };
        MassProperties {
            volume,
            centroid,
            inertia,
        }
    }

    /// For a point inside (or on) the solid: the nearest point of its surface and the outward unit
    /// normal there.
    pub fn nearest_surface(&self, p: DVec3) -> (DVec3, DVec3) {
        // The nearest of candidate faces `(distance, point, normal)`.
        let nearest = |faces: &[(f64, DVec3, DVec3)]| {
            let f = faces
                .iter()
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .copied()
                .unwrap_or((0.0, p, DVec3::Z));
            (f.1, f.2)
        };
        match *self {
            Solid::Box { min, max } => {
                let mut faces = Vec::with_capacity(6);
                for a in 0..3 {
                    let e = DVec3::AXES[a];
                    let (mut lo, mut hi) = (p, p);
                    lo[a] = min[a];
                    hi[a] = max[a];
                    faces.push((p[a] - min[a], lo, -e));
                    faces.push((max[a] - p[a], hi, e));
                }
                nearest(&faces)
            }
            Solid::Sphere { center, radius } => {
                let u = radial(p - center, DVec3::Z);
                (center + radius * u, u)
            }
            Solid::Cylinder {
                base,
                axis,
                length,
                radius,
            } => {
                let (s, rho, u) = meridian(p - base, axis);
                nearest(&[
                    (radius - rho, base + s * axis + radius * u, u),
                    (s, p - s * axis, -axis),
                    (length - s, p + (length - s) * axis, axis),
                ])
            }
            Solid::Cone {
                apex,
                axis,
                height,
                base_radius,
            } => {
                let (s, rho, u) = meridian(p - apex, axis);
                let alpha = (base_radius / height).atan();
                let (sin, cos) = alpha.sin_cos();
                // In the meridian plane the mantle runs from the apex along (cos α, sin α).
                let t = (s * cos + rho * sin).clamp(0.0, height / cos);
                nearest(&[
                    (
                        (s * alpha.tan() - rho) * cos,
                        apex + t * cos * axis + t * sin * u,
                        cos * u - sin * axis,
                    ),
                    (height - s, p + (height - s) * axis, axis),
                ])
            }
            Solid::Mesh(ref m) => m.nearest_surface(p),
        }
    }

    /// The solid moved by `d` \[m\].
    pub fn translated(self, d: DVec3) -> Solid {
        let mut s = self;
        match &mut s {
            Solid::Mesh(m) => *m = Arc::new(m.translated(d)),
            Solid::Box { min, max } => {
                *min += d;
                *max += d;
            }
            Solid::Sphere { center, .. } => *center += d,
            Solid::Cylinder { base, .. } => *base += d,
            Solid::Cone { apex, .. } => *apex += d,
        }
        s
    }

    /// For a point outside the solid: the nearest point of its surface when it is nearer than
    /// `reach` \[m\] (`None` inside, on the surface, or farther).
    pub fn nearest_from_outside(&self, p: DVec3, reach: f64) -> Option<DVec3> {
        if self.contains(p) {
            return None;
        }
        let q = match *self {
            Solid::Box { min, max } => p.clamp(min, max),
            Solid::Sphere { center, radius } => center + radius * radial(p - center, DVec3::Z),
            Solid::Cylinder {
                base,
                axis,
                length,
                radius,
            } => {
                let (s, rho, u) = meridian(p - base, axis);
                base + s.clamp(0.0, length) * axis + rho.min(radius) * u
            }
            Solid::Cone {
                apex,
                axis,
                height,
                base_radius,
            } => {
                // The meridian section is the triangle apex–(H, R_b)–(H, 0); p is outside it.
                let (s, rho, u) = meridian(p - apex, axis);
                let q = DVec2::new(s, rho);
                let rim = DVec2::new(height, base_radius);
                let mantle = closest_on_segment(q, DVec2::ZERO, rim);
                let top = closest_on_segment(q, DVec2::new(height, 0.0), rim);
                let c = if (q - mantle).length() <= (q - top).length() {
                    mantle
                } else {
                    top
                };
                apex + c.x * axis + c.y * u
            }
            Solid::Mesh(ref m) => return m.nearest_point(p, reach),
        };
        ((p - q).length() < reach).then_some(q)
    }
}

/// `r` in the meridian plane of `axis`: its distance along the axis, from it, and the unit vector
/// from the axis towards it (any normal to the axis on the axis itself).
fn meridian(r: DVec3, axis: DVec3) -> (f64, f64, DVec3) {
    let (s, rho) = axial(r, axis);
    (s, rho, radial(r - s * axis, axis.any_orthonormal_vector()))
}

/// The unit vector along `r`, or `fallback` where `r` is (nearly) zero.
fn radial(r: DVec3, fallback: DVec3) -> DVec3 {
    r.try_normalize().unwrap_or(fallback)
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
        for solid in &solids {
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
        let cone = &solids[3];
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

    /// The closed-form centroid and inertia tensor of each solid match the lattice's sums at
    /// dx = 5 mm: the centroid within 1 % of the solid's size, each tensor entry within 2 % of the
    /// tensor's trace; and the nearest surface point of an inside point lies on the surface.
    #[test]
    fn mass_properties_match_the_lattice_and_the_nearest_point_is_on_the_surface() {
        let axis = DVec3::new(2.0, -1.0, 2.0) / 3.0;
        let solids = [
            Solid::Box {
                min: DVec3::ZERO,
                max: DVec3::new(0.2, 0.1, 0.05),
            },
            Solid::Sphere {
                center: DVec3::splat(0.1),
                radius: 0.08,
            },
            Solid::Cylinder {
                base: DVec3::ZERO,
                axis,
                length: 0.2,
                radius: 0.05,
            },
            Solid::Cone {
                apex: DVec3::new(0.1, 0.0, 0.0),
                axis,
                height: 0.15,
                base_radius: 0.1,
            },
        ];
        let dx = 0.005;
        for solid in solids {
            let points = solid.band_points(dx, f64::INFINITY, DVec3::splat(0.3 * dx));
            let dv = dx.powi(3);
            let volume = points.len() as f64 * dv;
            let centroid = points.iter().sum::<DVec3>() * dv / volume;
            let mut tensor = DMat3::ZERO;
            for p in &points {
                let r = *p - centroid;
                let outer = DMat3::from_cols(r * r.x, r * r.y, r * r.z);
                tensor += dv * (DMat3::from_diagonal(DVec3::splat(r.length_squared())) - outer);
            }
            let m = solid.mass_properties();
            let (lo, hi) = solid.bounds();
            let size = (hi - lo).length();
            assert!(
                (m.centroid - centroid).length() < 0.01 * size,
                "{solid:?}: centroid {} against {centroid}",
                m.centroid
            );
            let trace = m.inertia.x_axis.x + m.inertia.y_axis.y + m.inertia.z_axis.z;
            let worst = (0..3)
                .flat_map(|c| (0..3).map(move |r| (c, r)))
                .map(|(c, r)| (m.inertia.col(c)[r] - tensor.col(c)[r]).abs())
                .fold(0.0, f64::max);
            assert!(worst < 0.02 * trace, "{solid:?}: {worst} of trace {trace}");
            for p in points.iter().step_by(97) {
                let (q, n) = solid.nearest_surface(*p);
                let depth = solid.depth(*p).unwrap();
                assert!(((q - *p).length() - depth).abs() < 1e-9, "{solid:?} at {p}");
                assert!(solid.depth(q - 1e-6 * n).is_some() && solid.depth(q + 1e-6 * n).is_none());
            }
        }
    }
}
