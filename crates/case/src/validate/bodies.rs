//! Validation of the bodies (`[[body]]`): each shape's dimensions, mass and motion, and the body
//! at its initial pose inside the domain, across no wall line and no other body (touching allowed).

use super::check::{Check, fmt_point, inside};
use crate::body::{BodyShape, BodySpec, DofMotion};
use crate::contact::WorldOutline;
use crate::error::CaseError;
use crate::hulls::Outline;
use crate::schema::Case;
use airwater_core::Vec2;

impl Case {
    /// `[[body]]`.
    pub(super) fn validate_bodies(&self, c: &Check) -> Result<(), CaseError> {
        let mut placed: Vec<WorldOutline> = Vec::with_capacity(self.bodies.len());
        for (i, b) in self.bodies.iter().enumerate() {
            let key = |k: &str| format!("body[{i}].{k}");
            let earlier = self.bodies[..i].iter().map(|o| o.name.as_str());
            c.unique_name("body", i, &b.name, earlier)?;
            validate_shape(c, i, &b.shape)?;
            c.point(&key("position"), b.position)?;
            c.finite(&key("angle_deg"), b.angle_deg)?;
            c.point(&key("velocity"), b.velocity)?;
            c.finite(&key("angular_velocity"), b.angular_velocity)?;
            validate_mass(c, i, b)?;
            validate_motion(c, i, b)?;
            placed.push(self.validate_place(c, i, b, &placed)?);
        }
        Ok(())
    }

    /// `[[body]]` of a 3D case: a solid of positive volume, inside the domain at its start (the
    /// clearance from walls and other bodies is the core's check at the start), its mass and
    /// motion as in 2D; the orientation is the solid's own (no `angle_deg`), the mass uniform over
    /// it (no `center_of_mass` or `inertia`), and it starts without spin.
    pub(super) fn validate_bodies_3d(&self, c: &Check) -> Result<(), CaseError> {
        let (lo, hi) = self.domain.outer();
        for (i, b) in self.bodies.iter().enumerate() {
            let key = |k: &str| format!("body[{i}].{k}");
            let earlier = self.bodies[..i].iter().map(|o| o.name.as_str());
            c.unique_name("body", i, &b.name, earlier)?;
            let shape = key(b.shape.key());
            if let BodyShape::Extrude(e) = &b.shape {
                let section = e.section().map_err(|m| c.err(shape.clone(), m))?;
                validate_section(c, &shape, &section)?;
            }
            let solid = super::dimension::body_solid(&b.shape)
                .unwrap_or_else(|| Err("is a 2D shape".into()))
                .map_err(|m| c.err(shape.clone(), m))?;
            let volume = solid.volume();
            if !(volume > 0.0 && volume.is_finite()) {
                return Err(c.err(shape, "must have a positive, finite volume"));
            }
            c.point(&key("position"), b.position)?;
            c.point(&key("velocity"), b.velocity)?;
            let at = glam::DVec3::from_array(b.position.xyz());
            let (a, z) = solid.bounds();
            if !(inside((a + at).to_array(), lo, hi) && inside((z + at).to_array(), lo, hi)) {
                let reach = format!(
                    "reaches {}–{}, outside the domain {}–{}",
                    fmt_point((a + at).to_array()),
                    fmt_point((z + at).to_array()),
                    fmt_point(lo),
                    fmt_point(hi)
                );
                return Err(match &b.shape {
                    BodyShape::Mesh(m) => c.err(
                        key("mesh.file"),
                        format!(
                            "the mesh {} (scale {}) at `position` {reach}: its coordinates times \
                             `scale` are the body frame, the file's origin placed at `position`",
                            m.file, m.scale
                        ),
                    ),
                    _ => c.err(key("position"), format!("the body {reach}")),
                });
            }
            let flat = [
                ("angle_deg", b.angle_deg != 0.0),
                ("angular_velocity", b.angular_velocity != 0.0),
                ("center_of_mass", b.center_of_mass.is_some()),
                ("inertia", b.inertia.is_some()),
            ];
            if let Some((k, _)) = flat.iter().find(|(_, set)| *set) {
                return Err(c.err(
                    key(k),
                    "is a 2D key: a 3D body is turned as its solid is given, of uniform \
                     density, and starts without spin",
                ));
            }
            if matches!(b.motion.rotation, DofMotion::Prescribed(_)) {
                return Err(c.err(
                    key("motion.rotation"),
                    "a 3D body's rotation is \"free\" or \"fixed\"",
                ));
            }
            validate_mass(c, i, b)?;
            validate_motion(c, i, b)?;
        }
        Ok(())
    }

    /// The body at its initial pose: inside the domain, not across a wall line or another body.
    fn validate_place(
        &self,
        c: &Check,
        i: usize,
        b: &BodySpec,
        others: &[WorldOutline],
    ) -> Result<WorldOutline, CaseError> {
        let (lo, hi) = self.domain.outer();
        let dx = self.resolution.dx;
        let outline = Outline::of(b);
        let (area, _, _) = outline.mass_properties();
        if area.is_nan() || area <= 0.0 {
            return Err(c.err(format!("body[{i}]"), "the shape has zero area"));
        }
        let rot = Vec2::from_angle(b.angle_deg.to_radians());
        let origin = Vec2::new(b.position[0], b.position[1]);
        for (a, _) in outline.segments(dx) {
            let w = origin + rot.rotate(a);
            if !(w.x >= lo[0] && w.y >= lo[1] && w.x <= hi[0] && w.y <= hi[1]) {
                return Err(c.err(
                    format!("body[{i}].position"),
                    format!(
                        "the body reaches ({:.4}, {:.4}) m, outside the domain {}–{}",
                        w.x,
                        w.y,
                        fmt_point(lo),
                        fmt_point(hi)
                    ),
                ));
            }
        }
        // Touching is allowed: a wall or body counts where it runs more than this inside.
        let tol = 1e-3 * dx;
        let placed = WorldOutline::of(b);
        for (m, w) in self.walls.iter().enumerate() {
            let line: Vec<Vec2> = w.polyline().iter().map(|p| Vec2::new(p[0], p[1])).collect();
            if let Some(p) = line
                .windows(2)
                .find_map(|s| placed.segment_inside(s[0], s[1], tol))
            {
                return Err(c.err(
                    format!("body[{i}]"),
                    format!(
                        "the body `{}` lies across wall[{m}]: the wall line passes through its inside at ({:.4}, {:.4}) m; a body may touch a wall, not straddle it",
                        b.name, p.x, p.y
                    ),
                ));
            }
        }
        for (j, other) in others.iter().enumerate() {
            let (alo, ahi) = placed.bbox();
            let (blo, bhi) = other.bbox();
            if ahi.cmplt(blo).any() || bhi.cmplt(alo).any() {
                continue;
            }
            if let Some(p) = placed.overlap(other, tol) {
                return Err(c.err(
                    format!("body[{i}]"),
                    format!(
                        "the body `{}` overlaps body[{j}] (`{}`) at ({:.4}, {:.4}) m; bodies may touch, not overlap",
                        b.name, self.bodies[j].name, p.x, p.y
                    ),
                ));
            }
        }
        Ok(placed)
    }
}

/// The shape's dimensions.
fn validate_shape(c: &Check, i: usize, shape: &BodyShape) -> Result<(), CaseError> {
    validate_section(c, &format!("body[{i}]"), shape)
}

/// A 2D body shape, its keys under `at` (`body[i]`, or `body[i].extrude` for a section).
fn validate_section(c: &Check, at: &str, shape: &BodyShape) -> Result<(), CaseError> {
    let key = |k: &str| format!("{at}.{k}");
    match shape {
        BodyShape::Polygon(p) => {
            let mut n = p.len();
            if n > 1 && p[0] == p[n - 1] {
                n -= 1;
            }
            if n < 3 {
                return Err(c.err(
                    key("polygon"),
                    format!("needs at least 3 vertices, got {n}"),
                ));
            }
            for (k, q) in p.iter().enumerate() {
                c.point(&key(&format!("polygon[{k}]")), *q)?;
            }
            if crate::shapes::polygon_self_intersects(p) {
                return Err(c.err(key("polygon"), "the polygon intersects itself"));
            }
        }
        BodyShape::Circle(r) => c.positive(&key("circle.radius"), r.radius)?,
        BodyShape::Rectangle(r) => {
            c.positive(&key("rectangle.width"), r.width)?;
            c.positive(&key("rectangle.height"), r.height)?;
        }
        BodyShape::Wedge(w) => {
            c.range(
                &key("wedge.deadrise_deg"),
                w.deadrise_deg,
                0.5,
                80.0,
                "between 0.5 and 80 degrees",
            )?;
            c.positive(&key("wedge.breadth"), w.breadth)?;
            c.positive(&key("wedge.height"), w.height)?;
            let chine = 0.5 * w.breadth * w.deadrise_deg.to_radians().tan();
            if w.height < chine {
                return Err(c.err(
                    key("wedge.height"),
                    format!(
                        "must reach the chines, at least breadth/2 · tan(deadrise) = {chine:.4} m, got {}",
                        w.height
                    ),
                ));
            }
        }
        BodyShape::Catamaran(k) => {
            c.positive(&key("catamaran.beam"), k.beam)?;
            c.positive(&key("catamaran.hull_depth"), k.hull_depth)?;
            c.positive(&key("catamaran.hull_width"), k.hull_width)?;
            c.positive(&key("catamaran.deck_height"), k.deck_height)?;
            c.range(
                &key("catamaran.hull_deadrise_deg"),
                k.hull_deadrise_deg,
                0.0,
                80.0,
                "between 0 and 80 degrees",
            )?;
            c.range(
                &key("catamaran.deck_deadrise_deg"),
                k.deck_deadrise_deg,
                0.0,
                45.0,
                "between 0 and 45 degrees",
            )?;
            if 2.0 * k.hull_width >= k.beam {
                return Err(c.err(
                    key("catamaran.hull_width"),
                    format!(
                        "two side hulls must fit in the beam {}, got {} each",
                        k.beam, k.hull_width
                    ),
                ));
            }
            let rise = 0.5 * k.hull_width * k.hull_deadrise_deg.to_radians().tan();
            if rise >= k.hull_depth {
                return Err(c.err(
                    key("catamaran.hull_depth"),
                    format!(
                        "must exceed the rise of the side hulls' bottoms, {rise:.4} m, got {}",
                        k.hull_depth
                    ),
                ));
            }
        }
        // 3D: refused in a 2D case by `dimension.rs`, checked in a 3D one by `validate_bodies_3d`.
        BodyShape::Box(_)
        | BodyShape::Sphere(_)
        | BodyShape::Cylinder(_)
        | BodyShape::Cone(_)
        | BodyShape::Mesh(_)
        | BodyShape::Extrude(_) => {}
    }
    Ok(())
}

/// `mass` or `density`, the centre of mass and the inertia.
fn validate_mass(c: &Check, i: usize, b: &BodySpec) -> Result<(), CaseError> {
    let key = |k: &str| format!("body[{i}].{k}");
    match (b.mass, b.density) {
        (Some(m), None) => c.positive(&key("mass"), m)?,
        (None, Some(d)) => c.positive(&key("density"), d)?,
        _ => {
            return Err(c.err(
                format!("body[{i}]"),
                "give exactly one of `mass` [kg/m] or `density` [kg/m³]",
            ));
        }
    }
    if let Some(p) = b.center_of_mass {
        c.point(&key("center_of_mass"), p)?;
    }
    if let Some(inertia) = b.inertia {
        c.positive(&key("inertia"), inertia)?;
    }
    Ok(())
}

/// `motion`: each prescribed degree of freedom gives exactly one law, finite, a table's times
/// increasing.
fn validate_motion(c: &Check, i: usize, b: &BodySpec) -> Result<(), CaseError> {
    let z = b.motion.z.as_ref().map(|z| ("z", z));
    for (name, m) in [
        ("x", &b.motion.x),
        ("y", &b.motion.y),
        ("rotation", &b.motion.rotation),
    ]
    .into_iter()
    .chain(z)
    {
        let k = format!("body[{i}].motion.{name}");
        let DofMotion::Prescribed(p) = m else {
            continue;
        };
        let count = [p.velocity.is_some(), p.sine.is_some(), p.table.is_some()]
            .iter()
            .filter(|&&s| s)
            .count();
        if count != 1 {
            return Err(c.err(
                k,
                "a prescribed motion gives exactly one of `velocity`, `sine` or `table`",
            ));
        }
        if let Some(v) = p.velocity {
            c.finite(&format!("{k}.velocity"), v)?;
        }
        if let Some(s) = &p.sine {
            c.finite(&format!("{k}.sine.amplitude"), s.amplitude)?;
            c.finite(&format!("{k}.sine.omega"), s.omega)?;
            c.finite(&format!("{k}.sine.phase"), s.phase)?;
        }
        if let Some(t) = &p.table {
            if t.is_empty() {
                return Err(c.err(format!("{k}.table"), "needs at least one [t, v] pair"));
            }
            for (j, row) in t.iter().enumerate() {
                c.point(&format!("{k}.table[{j}]"), *row)?;
                if j > 0 && row[0] <= t[j - 1][0] {
                    return Err(c.err(format!("{k}.table[{j}]"), "times must increase strictly"));
                }
            }
        }
    }
    Ok(())
}
