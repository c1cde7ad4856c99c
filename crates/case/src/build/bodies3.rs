//! The bodies of a 3D case: each body's solid placed at its `position`, its band the lattice points
//! of the fluid's lattice inside the surface within `BAND_DEPTH` spacings (so band and fluid share
//! one lattice, as a box wall's does), each with its mirror image across the nearest point of the
//! surface and the outward normal there; the first layer (within 1 dx of the surface) counts
//! crossings. Mass properties are the solid's at uniform density (closed forms for a primitive, a
//! mesh's exact polyhedral ones); the body frame is
//! the principal frame ([`airwater_core::rigid3::principal_axes`]). Fluid lattice points inside a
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
        for p in solid.band_points(dx, BAND_DEPTH * dx, lattice) {
            if !super::in_period(case, p) {
                continue;
            }
            let (surface, normal) = solid.nearest_surface(p);
            let watch = (surface - p).length() < dx;
            boundary.push_body(i as u32, p, to_body * (p - com), to_body * normal, watch);
            boundary.set_mirror(boundary.len() - 1, to_body * (2.0 * (surface - p)));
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
