//! The bodies of a 3D case: each body's solid placed at its `position`, its band the lattice points
//! of the fluid's lattice inside the surface within `BAND_DEPTH` spacings (so band and fluid share
//! one lattice, as a box wall's does), each with its mirror image across the nearest point of the
//! surface and the outward normal there; the first layer (within 1 dx of the surface) counts
//! crossings. An extruded section that spans a domain periodic along y takes its 2D band instead,
//! on every lattice row along y: under a sloped face the lattice's staircase made the extruded
//! wedge's force per metre +8.2 % of the 2D run's at dx = 0.01 m, the 2D band +0.5 %. Mass
//! properties are the solid's at uniform density (closed forms for a primitive, a mesh's exact
//! polyhedral ones); the body frame is the principal frame ([`airwater_core::rigid3::principal_axes`]). Fluid lattice points inside a
//! body are left out; those outside within [`SETBACK`] of its surface are moved out to it (as in
//! 2D: the fluid fills the geometry up to the surface, so the body displaces its own volume).

use super::bodies::dof;
use crate::body::{DofMode, DofMotion};
use crate::error::CaseError;
use crate::schema::Case;
use crate::solids::Solid;
use crate::validate::body_solid;
use airwater_core::Real;
use airwater_core::math::Vec3;
use airwater_core::particles::BoundaryParticles;
use airwater_core::physics::boundary_force::BAND_DEPTH;
use airwater_core::rigid3::{Body3, RigidBody3, Rotation, principal_axes};

/// Fluid lattice points outside a body nearer than this to its surface are moved out to it [dx]:
/// the mirror distance of the band's first layer, as in 2D.
pub(super) const SETBACK: Real = 0.5;

/// Each body's solid in the world at the start, in the order of `[[body]]`.
pub(super) fn solids(case: &Case, origin: &str) -> Result<Vec<Solid>, CaseError> {
    case.bodies
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let solid = body_solid(&b.shape)
                .unwrap_or_else(|| Err("is a 2D shape".into()))
                .map_err(|m| CaseError::at(origin, format!("body[{i}]"), m))?;
            Ok(solid.translated(Vec3::from_array(b.position.xyz())))
        })
        .collect()
}

/// Appends each body's band to `boundary` (after the walls') on the lattice `lattice + (i, j, k)
/// dx`; the bodies at their initial pose.
pub(super) fn place_bodies(
    case: &Case,
    solids: &[Solid],
    lattice: Vec3,
    boundary: &mut BoundaryParticles<Vec3>,
) -> Vec<Body3> {
    let dx = case.resolution.dx;
    let mut bodies = Vec::with_capacity(solids.len());
    for (i, (spec, solid)) in case.bodies.iter().zip(solids).enumerate() {
        let props = solid.mass_properties();
        let mass = spec.mass_3d().unwrap_or(0.0);
        let (moments, q) = principal_axes(props.inertia * (mass / props.volume));
        let com = props.centroid;
        let to_body = q.inverse();
        let first = boundary.len();
        let mut push = |p: Vec3, surface: Vec3, normal: Vec3, watch: bool| {
            if super::in_period(case, p) {
                boundary.push_body(i as u32, p, to_body * (p - com), to_body * normal, watch);
                boundary.set_mirror(boundary.len() - 1, to_body * (2.0 * (surface - p)));
            }
        };
        if let Some(section) = section_across_the_span(case, spec) {
            // The 2D band of the section, in its layers, on every lattice row along y.
            let origin = Vec3::from_array(spec.position.xyz());
            let rows = ((case.domain.max[1] - case.domain.min[1]) / dx).round() as i64;
            let y0 = lattice.y + ((case.domain.min[1] - lattice.y) / dx).ceil() * dx;
            for (p2, n2, watch) in section.band(dx) {
                let c2 = section.closest_point(p2);
                for j in 0..rows {
                    let y = y0 + j as Real * dx;
                    let at = |q: glam::DVec2| origin + Vec3::new(q.x, y - origin.y, q.y);
                    push(at(p2), at(c2), Vec3::new(n2.x, 0.0, n2.y), watch);
                }
            }
        } else {
            for p in solid.band_points(dx, BAND_DEPTH * dx, lattice) {
                let (surface, normal) = solid.nearest_surface(p);
                push(p, surface, normal, (surface - p).length() < dx);
            }
        }
        let mut rigid = RigidBody3::new(mass, moments, com, q);
        let m = &spec.motion;
        let z = m.z.clone().unwrap_or(DofMotion::Mode(DofMode::Free));
        rigid.translation = [dof(&m.x), dof(&m.y), dof(&z)];
        rigid.rotation = match m.rotation {
            DofMotion::Mode(DofMode::Fixed) => Rotation::Fixed,
            _ => Rotation::Free,
        };
        let mut body = Body3::new(spec.name.clone(), rigid, first, boundary.len());
        body.vel0 = Vec3::from_array(spec.velocity.xyz());
        bodies.push(body);
    }
    bodies
}

/// The section of an extruded body (`extrude`) that spans a domain periodic along y, so that no
/// end of it lies inside the domain: its band is the section's 2D band, in layers parallel to the
/// outline's edges ([`crate::hulls::Outline::band`]), on every lattice row along y, and the 3D
/// run the 2D one's discretisation extruded. None for any other body.
fn section_across_the_span(
    case: &Case,
    spec: &crate::body::BodySpec,
) -> Option<crate::hulls::Outline> {
    let crate::body::BodyShape::Extrude(e) = &spec.shape else {
        return None;
    };
    let (y, half) = (spec.position.xyz()[1], 0.5 * e.length);
    let across = y - half <= case.domain.min[1] && y + half >= case.domain.max[1];
    (case.domain.periodic_axes()[1] && across)
        .then(|| e.section().ok())
        .flatten()
        .map(|s| crate::hulls::Outline::of_shape(&s))
}
