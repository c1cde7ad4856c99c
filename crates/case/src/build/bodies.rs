//! The bodies' boundary particles: each body's band ([`crate::hulls`]) after the walls', at its
//! initial pose, and the setback of the fluid lattice from its outline.

use crate::body::{DofMode, DofMotion};
use crate::hulls::Outline;
use crate::schema::Case;
use airwater_core::bodies::{Body, Motion, VelocityLaw};
use airwater_core::particles::{BoundaryParticles, WALL};
use airwater_core::{Real, Vec2};

fn v(p: impl AsRef<[Real]>) -> Vec2 {
    let p = p.as_ref();
    Vec2::new(p[0], p[1])
}

/// A body with its outline placed in the world, for the fluid's setback.
pub(super) struct Placed {
    pub(super) body: Body,
    outline: Outline,
    origin: Vec2,
    angle: Real,
}

impl Placed {
    /// For a fluid lattice point: `true` when it lies inside the body; one outside but nearer than
    /// [`BODY_SETBACK`] dx to the outline is moved out to that distance (along the direction from
    /// the outline's nearest point), keeping its mass. So the fluid fills the geometry up to the
    /// outline whatever the body's angle and offset to the lattice: leaving such points out would
    /// leave a void up to a dx thick that the body carries as extra displaced volume (a block held at
    /// mid-depth, 5 dx high, felt +17 % buoyancy with its faces a quarter of a dx off the lattice).
    pub(super) fn setback(&self, p: &mut Vec2, dx: Real) -> bool {
        let rot = Vec2::from_angle(self.angle);
        let q = Vec2::from_angle(-self.angle).rotate(*p - self.origin);
        if self.outline.contains(q) {
            return true;
        }
        let near = self.outline.closest_point(q);
        let d = (q - near).length();
        let min = BODY_SETBACK * dx;
        if d < min {
            let dir = if d > 1e-12 * dx {
                (q - near) / d
            } else {
                // On the outline: outward from the body's reference point.
                q.normalize_or(Vec2::Y)
            };
            *p = self.origin + rot.rotate(near + dir * min);
        }
        false
    }
}

/// Fluid lattice points outside a body but nearer than this to its outline are moved out to it [dx]:
/// the mirror distance of the body's first band layer, 0.5 dx inside the outline (and outside the
/// 0.9 dx reach of its hard core).
const BODY_SETBACK: Real = 0.5;
/// Appends each body's band to `boundary` (after the walls) and returns the bodies at their
/// initial pose (the band: [`crate::hulls`]).
pub(super) fn place_bodies(case: &Case, boundary: &mut BoundaryParticles) -> Vec<Placed> {
    let dx = case.resolution.dx;
    let mut placed = Vec::new();
    for (i, spec) in case.bodies.iter().enumerate() {
        let outline = Outline::of(spec);
        let (area, centroid, polar) = outline.mass_properties();
        let (mass, density) = match (spec.mass, spec.density) {
            (Some(m), _) => (m, m / area),
            (None, Some(d)) => (d * area, d),
            (None, None) => (0.0, 0.0),
        };
        let com = crate::hulls::center_of_mass(spec);
        let inertia = spec
            .inertia
            .unwrap_or(density * polar + mass * (com - centroid).length_squared());
        let angle = spec.angle_deg.to_radians();
        let origin = v(spec.position);
        let first = boundary.len();
        let rot = Vec2::from_angle(angle);
        for (p, n, watch) in outline.band(dx) {
            let at = origin + rot.rotate(p);
            if !super::in_period(case, at) {
                continue;
            }
            boundary.push_body(i as u32, at, p - com, n, watch);
            // Its mirror image across the nearest point of the outline, in the body frame.
            boundary.set_mirror(boundary.len() - 1, 2.0 * (outline.closest_point(p) - p));
        }
        let body = Body::new(
            spec.name.clone(),
            mass,
            inertia,
            [
                dof(&spec.motion.x),
                dof(&spec.motion.y),
                dof(&spec.motion.rotation),
            ],
            origin + Vec2::from_angle(angle).rotate(com),
            angle,
            v(spec.velocity),
            spec.angular_velocity,
            first,
            boundary.len(),
        );
        placed.push(Placed {
            body,
            outline,
            origin,
            angle,
        });
    }
    placed
}

/// The core's motion of one degree of freedom.
pub(super) fn dof(m: &DofMotion) -> Motion {
    match m {
        DofMotion::Mode(DofMode::Free) => Motion::Free,
        DofMotion::Mode(DofMode::Fixed) => Motion::Fixed,
        DofMotion::Prescribed(p) => Motion::Prescribed(if let Some(v) = p.velocity {
            VelocityLaw::Constant(v)
        } else if let Some(s) = &p.sine {
            VelocityLaw::Sine {
                amplitude: s.amplitude,
                omega: s.omega,
                phase: s.phase,
            }
        } else {
            VelocityLaw::Table(p.table.iter().flatten().map(|r| (r[0], r[1])).collect())
        }),
    }
}

/// Refuses a body whose first layer of boundary particles starts within 0.75 dx of a wall's or
/// another body's, as the core would at its start (its `body_overlap`), naming the keys: validation
/// has refused a body across a wall line or another body, but one flush against a wall with fluid
/// on both sides (whose particles stand on its line), or overlapping a little, gets here.
pub(super) fn check_clearance(
    case: &Case,
    boundary: &BoundaryParticles,
    origin: &str,
) -> Result<(), crate::error::CaseError> {
    let reach = 0.75 * case.resolution.dx;
    let key = |p: Vec2| ((p.x / reach).floor() as i64, (p.y / reach).floor() as i64);
    let mut bins: std::collections::HashMap<(i64, i64), Vec<usize>> = Default::default();
    for (k, &p) in boundary.pos.iter().enumerate() {
        bins.entry(key(p)).or_default().push(k);
    }
    let first_layer =
        (0..boundary.len()).filter(|&k| boundary.watch[k] && boundary.owner[k] != WALL);
    for k in first_layer {
        let (p, owner) = (boundary.pos[k], boundary.owner[k]);
        let (cx, cy) = key(p);
        let near = (-1..=1)
            .flat_map(|i| (-1..=1).map(move |j| (cx + i, cy + j)))
            .filter_map(|c| bins.get(&c))
            .flatten()
            .find(|&&j| {
                boundary.owner[j] != owner && (boundary.pos[j] - p).length_squared() < reach * reach
            });
        let Some(&j) = near else { continue };
        let body = &case.bodies[owner as usize];
        let other = if boundary.owner[j] == WALL {
            nearest_wall(case, boundary.pos[j])
        } else {
            let b = boundary.owner[j] as usize;
            format!("body[{b}] (`{}`)", case.bodies[b].name)
        };
        return Err(crate::error::CaseError::at(
            origin,
            format!("body[{owner}]"),
            format!(
                "the body `{}` starts within 0.75 dx of the boundary particles of {other} at ({:.4}, {:.4}) m, where the run would stop at once (a wall with fluid on both sides has its particles on its line: a body may not lie flush against it)",
                body.name, p.x, p.y
            ),
        ));
    }
    Ok(())
}

/// `wall[M]`, the wall whose line lies nearest to `p`.
fn nearest_wall(case: &Case, p: Vec2) -> String {
    let distance = |w: &crate::schema::Wall| {
        w.polyline()
            .windows(2)
            .map(|s| airwater_core::math::distance_to_segment(p, v(s[0]), v(s[1])))
            .fold(Real::INFINITY, Real::min)
    };
    let m = (0..case.walls.len())
        .min_by(|&a, &b| distance(&case.walls[a]).total_cmp(&distance(&case.walls[b])))
        .unwrap_or(0);
    format!("wall[{m}]")
}
