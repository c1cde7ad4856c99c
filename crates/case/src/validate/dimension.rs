//! The case's dimension: `domain.min` holds 2 numbers (2D) or 3 (3D), and every coordinate of the
//! case the same number; keys of the other dimension are refused, each by name. The regions,
//! walls and lattice of a 3D case are checked here too (a 2D case's in `geometry.rs`).

use super::check::{Check, fmt_point, inside};
use crate::body::BodyShape;
use crate::error::CaseError;
use crate::schema::{Case, Cone, Cylinder, Rect, Region, Sphere};
use crate::solids::Solid;
use airwater_core::Real;
use glam::DVec3;

impl Case {
    /// 2 or 3: the number of coordinates of `domain.min`.
    pub fn dimension(&self) -> usize {
        self.domain.min.len()
    }

    /// Every coordinate has the case's dimension, and no key belongs to the other one.
    pub(super) fn validate_dimension(&self, c: &Check) -> Result<(), CaseError> {
        let d = self.dimension();
        let which = if d == 3 { "3D" } else { "2D" };
        let length = |key: String, n: usize| -> Result<(), CaseError> {
            if n == d {
                Ok(())
            } else {
                Err(c.err(
                    key,
                    format!(
                        "has {n} numbers, but the case is {which} (`domain.min` has {d}): give {d}"
                    ),
                ))
            }
        };
        length("domain.max".into(), self.domain.max.len())?;
        length("physics.gravity".into(), self.physics.gravity.len())?;
        for (i, p) in self.probes.iter().enumerate() {
            length(format!("probe[{i}].position"), p.position.len())?;
        }
        for (i, r) in self.regions.iter().enumerate() {
            length(format!("region[{i}].velocity"), r.velocity.len())?;
            for (key, rect) in [("rectangle", &r.rectangle), ("box", &r.r#box)] {
                if let Some(b) = rect {
                    length(format!("region[{i}].{key}.min"), b.min.len())?;
                    length(format!("region[{i}].{key}.max"), b.max.len())?;
                }
            }
        }
        for (i, b) in self.bodies.iter().enumerate() {
            length(format!("body[{i}].position"), b.position.len())?;
            length(format!("body[{i}].velocity"), b.velocity.len())?;
            if let BodyShape::Box(r) = &b.shape {
                length(format!("body[{i}].box.min"), r.min.len())?;
                length(format!("body[{i}].box.max"), r.max.len())?;
            }
        }
        for (i, w) in self.walls.iter().enumerate() {
            if let Some(b) = &w.r#box {
                length(format!("wall[{i}].box.min"), b.min.len())?;
                length(format!("wall[{i}].box.max"), b.max.len())?;
            }
        }
        let refuse = |key: String, what: &str| {
            Err(c.err(
                key,
                format!("{what}; this case is {which} (`domain.min` has {d} numbers)"),
            ))
        };
        if d == 2 {
            for (i, r) in self.regions.iter().enumerate() {
                let solid = [
                    ("box", r.r#box.is_some()),
                    ("sphere", r.sphere.is_some()),
                    ("cylinder", r.cylinder.is_some()),
                    ("cone", r.cone.is_some()),
                ];
                if let Some((key, _)) = solid.iter().find(|(_, set)| *set) {
                    return refuse(
                        format!("region[{i}].{key}"),
                        "a solid is a 3D shape (in 2D: rectangle, circle or polygon)",
                    );
                }
            }
            for (i, b) in self.bodies.iter().enumerate() {
                if body_solid(&b.shape).is_some() {
                    let key = b.shape.key();
                    return refuse(
                        format!("body[{i}].{key}"),
                        "a solid is a 3D shape (in 2D: polygon, circle, rectangle, wedge or catamaran)",
                    );
                }
                if b.motion.z.is_some() {
                    return refuse(format!("body[{i}].motion.z"), "z is a 3D motion");
                }
            }
            return Ok(());
        }
        self.refuse_2d_keys(&refuse)
    }

    /// The 2D-only keys of a 3D case, each refused by name.
    fn refuse_2d_keys(
        &self,
        refuse: &dyn Fn(String, &str) -> Result<(), CaseError>,
    ) -> Result<(), CaseError> {
        if self.physics.central_force.is_some() {
            refuse(
                "physics.central_force".into(),
                "the central force is 2D only",
            )?;
        }
        for (i, r) in self.regions.iter().enumerate() {
            let flat = [
                ("rectangle", r.rectangle.is_some()),
                ("circle", r.circle.is_some()),
                ("polygon", r.polygon.is_some()),
                ("velocity_gradient", r.velocity_gradient.is_some()),
                ("pressure_paraboloid", r.pressure_paraboloid.is_some()),
            ];
            if let Some((key, _)) = flat.iter().find(|(_, set)| *set) {
                refuse(
                    format!("region[{i}].{key}"),
                    "a 2D key (in 3D a region is a box, sphere, cylinder or cone)",
                )?;
            }
        }
        for (i, w) in self.walls.iter().enumerate() {
            if w.points.is_some() {
                refuse(
                    format!("wall[{i}].points"),
                    "a polyline is a 2D wall (in 3D a wall is a closed box)",
                )?;
            }
        }
        if !self.physics.wall_pressure {
            refuse(
                "physics.wall_pressure".into(),
                "a 3D wall is the band of boundary particles only (wall_pressure = true)",
            )?;
        }
        for (i, b) in self.bodies.iter().enumerate() {
            if body_solid(&b.shape).is_none() {
                let key = b.shape.key();
                refuse(
                    format!("body[{i}].{key}"),
                    "a 2D shape (in 3D a body is a box, sphere, cylinder, cone, mesh, or a 2D shape in `extrude`)",
                )?;
            }
        }
        Ok(())
    }

    /// A 3D case's regions (one solid each, inside the domain) and walls (boxes).
    pub(super) fn validate_solids(&self, c: &Check) -> Result<(), CaseError> {
        let (lo, hi) = (self.domain.min, self.domain.max);
        self.validate_grid(c)?;
        for (i, r) in self.regions.iter().enumerate() {
            let key = format!("region[{i}]");
            if !self.fluids.iter().any(|f| f.name == r.fluid) {
                return Err(c.err(
                    format!("{key}.fluid"),
                    format!("no fluid named `{}`", r.fluid),
                ));
            }
            c.point(&format!("{key}.velocity"), r.velocity)?;
            let solid = region_solid(r).map_err(|m| c.err(key.clone(), m))?;
            if !(solid.volume() > 0.0 && solid.volume().is_finite()) {
                return Err(c.err(key, "must have a positive, finite volume"));
            }
            let (a, b) = solid.bounds();
            if !(inside(a.to_array(), lo, hi) && inside(b.to_array(), lo, hi)) {
                return Err(c.err(
                    key,
                    format!(
                        "reaches {}–{}, outside the domain {}–{}",
                        fmt_point(a.to_array()),
                        fmt_point(b.to_array()),
                        fmt_point(lo),
                        fmt_point(hi)
                    ),
                ));
            }
        }
        for (i, w) in self.walls.iter().enumerate() {
            let key = format!("wall[{i}].box");
            let (lo, hi) = self.domain.outer();
            let Some(b) = &w.r#box else {
                return Err(c.err(format!("wall[{i}]"), "needs a `box`"));
            };
            c.point(&format!("{key}.min"), b.min)?;
            c.point(&format!("{key}.max"), b.max)?;
            if !(0..3).all(|k| b.min[k] < b.max[k])
                || !inside(b.min, lo, hi)
                || !inside(b.max, lo, hi)
            {
                return Err(c.err(
                    key,
                    format!(
                        "must have min below max on every axis and lie in the domain, got {}–{}",
                        fmt_point(b.min),
                        fmt_point(b.max)
                    ),
                ));
            }
        }
        // The lattice is sampled over the regions' bounding boxes; a box wall's band is the shell of
        // lattice points outside it within the band's depth.
        let dx = self.resolution.dx;
        let boxes: Real = self
            .regions
            .iter()
            .filter_map(|r| region_solid(r).ok())
            .map(|s| {
                let (a, b) = s.bounds();
                ((b - a) / dx + 1.0).element_product()
            })
            .sum();
        let bands: Real = self
            .walls
            .iter()
            .filter_map(|w| w.r#box.as_ref())
            .map(|b| {
                let inner = (DVec3::from_array(b.max.xyz()) - DVec3::from_array(b.min.xyz())) / dx;
                let outer = inner + 2.0 * crate::limits::WALL_DEPTH + 1.0;
                outer.element_product() - (inner - 1.0).max(DVec3::ZERO).element_product()
            })
            .sum();
        let max = crate::limits::MAX_PARTICLES as Real;
        for (what, count) in [
            ("the regions' bounding boxes", boxes),
            ("the walls' bands", bands),
        ] {
            if count.is_nan() || count > max {
                return Err(c.err(
                    "resolution.dx",
                    format!(
                        "{what} hold about {count:.3e} lattice points at dx = {dx} m; at most {max:.0}"
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The solid of a 3D region: exactly one of `box`, `sphere`, `cylinder`, `cone`.
pub(crate) fn region_solid(r: &Region) -> Result<Solid, String> {
    solid_of(
        r.r#box.as_ref(),
        r.sphere.as_ref(),
        r.cylinder.as_ref(),
        r.cone.as_ref(),
    )
}

/// The solid of a 3D body's shape, in its body frame (`None` for a 2D shape).
pub(crate) fn body_solid(shape: &BodyShape) -> Option<Result<Solid, String>> {
    Some(match shape {
        BodyShape::Box(b) => solid_of(Some(b), None, None, None),
        BodyShape::Sphere(b) => solid_of(None, Some(b), None, None),
        BodyShape::Cylinder(b) => solid_of(None, None, Some(b), None),
        BodyShape::Cone(b) => solid_of(None, None, None, Some(b)),
        BodyShape::Mesh(m) => m.solid().map(Solid::Mesh),
        BodyShape::Extrude(e) => e.solid(),
        _ => return None,
    })
}

/// The one solid of the keys given.
fn solid_of(
    r#box: Option<&Rect>,
    sphere: Option<&Sphere>,
    cylinder: Option<&Cylinder>,
    cone: Option<&Cone>,
) -> Result<Solid, String> {
    let v = DVec3::from_array;
    let unit = |a: [Real; 3]| {
        let a = v(a);
        (a.length() > 0.0 && a.is_finite())
            .then(|| a.normalize())
            .ok_or_else(|| "its axis must be a finite, non-zero vector".to_string())
    };
    let mut solids = Vec::new();
    if let Some(b) = r#box {
        solids.push(Solid::Box {
            min: v(b.min.xyz()),
            max: v(b.max.xyz()),
        });
    }
    if let Some(s) = sphere {
        solids.push(Solid::Sphere {
            center: v(s.center),
            radius: s.radius,
        });
    }
    if let Some(s) = cylinder {
        solids.push(Solid::Cylinder {
            base: v(s.base),
            axis: unit(s.axis)?,
            length: s.length,
            radius: s.radius,
        });
    }
    if let Some(s) = cone {
        solids.push(Solid::Cone {
            apex: v(s.apex),
            axis: unit(s.axis)?,
            height: s.height,
            base_radius: s.base_radius,
        });
    }
    let solid = match solids.len() {
        1 => solids.remove(0),
        0 => return Err("needs one shape: `box`, `sphere`, `cylinder` or `cone`".into()),
        _ => {
            return Err(
                "has more than one shape; give one (a later region overrides an earlier one)"
                    .into(),
            );
        }
    };
    // Each size positive (a product of two negative ones would pass as a positive volume).
    let sizes: Vec<Real> = match solid {
        Solid::Box { min, max } => (max - min).to_array().to_vec(),
        Solid::Sphere { radius, .. } => vec![radius],
        Solid::Cylinder { length, radius, .. } => vec![length, radius],
        Solid::Cone {
            height,
            base_radius,
            ..
        } => vec![height, base_radius],
        // Not made here: a mesh is read with its case (`MeshSpec`), its volume positive.
        Solid::Mesh(_) => Vec::new(),
    };
    if sizes.iter().all(|&d| d > 0.0 && d.is_finite()) {
        Ok(solid)
    } else {
        Err("its sizes (a box's max − min on every axis, radii, lengths, heights) must be positive and finite".into())
    }
}
