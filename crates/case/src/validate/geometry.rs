//! Validation of the regions (`[[region]]`) and walls (`[[wall]]`): shapes inside the domain, none
//! crossing itself, and the particles they would hold within bounds.

use super::check::{Check, fmt_point, inside, num};
use crate::error::CaseError;
use crate::limits::{MAX_CELLS, MAX_PARTICLES, MAX_SPAN};
use crate::schema::{Case, Region};
use crate::shapes::{self, Shape};
use airwater_core::Real;

impl Case {
    /// `[[region]]`, and the lattice and neighbour grid they need.
    pub(super) fn validate_regions(&self, c: &Check) -> Result<(), CaseError> {
        let (lo, hi) = (self.domain.min, self.domain.max);
        if self.regions.is_empty() && self.bodies.is_empty() {
            return Err(c.err(
                "region",
                "the case needs at least one [[region]] of fluid (or a [[body]] to move in vacuum)",
            ));
        }
        let mut area = 0.0;
        for (i, reg) in self.regions.iter().enumerate() {
            self.validate_region(c, i, reg)?;
            let shape = Shape::of(reg);
            let (bmin, bmax) = shape.bbox();
            if !(bmin.x >= lo[0] && bmin.y >= lo[1] && bmax.x <= hi[0] && bmax.y <= hi[1]) {
                return Err(c.err(
                    format!("region[{i}]"),
                    format!(
                        "its bounding box {}–{} is not inside the domain {}–{}",
                        fmt_point([bmin.x, bmin.y]),
                        fmt_point([bmax.x, bmax.y]),
                        fmt_point(lo),
                        fmt_point(hi)
                    ),
                ));
            }
            area += shape.area_bound();
        }
        self.validate_lattice(c, area)
    }

    /// One region's fluid and shape; where regions overlap, the later one's fluid fills the
    /// overlap (later regions override earlier ones).
    fn validate_region(&self, c: &Check, i: usize, reg: &Region) -> Result<(), CaseError> {
        let key = |k: &str| format!("region[{i}].{k}");
        c.finite(&key("pressure"), reg.pressure)?;
        if !self.fluids.iter().any(|f| f.name == reg.fluid) {
            let names: Vec<_> = self.fluids.iter().map(|f| f.name.as_str()).collect();
            return Err(c.err(
                key("fluid"),
                format!(
                    "unknown fluid `{}`; the fluids are: {}",
                    reg.fluid
                        .chars()
                        .take(crate::limits::MAX_NAME_CHARS)
                        .collect::<String>(),
                    names.join(", ")
                ),
            ));
        }
        let given = [
            reg.rectangle.is_some(),
            reg.circle.is_some(),
            reg.polygon.is_some(),
        ];
        if given.iter().filter(|&&g| g).count() != 1 {
            return Err(c.err(
                format!("region[{i}]"),
                "give exactly one shape: `rectangle = { min, max }`, `circle = { center, radius }` or `polygon = [[x, y], ...]`",
            ));
        }
        if let Some(rect) = &reg.rectangle {
            c.point(&key("rectangle.min"), rect.min)?;
            c.point(&key("rectangle.max"), rect.max)?;
            if !(rect.min[0] < rect.max[0] && rect.min[1] < rect.max[1]) {
                return Err(c.err(
                    key("rectangle"),
                    format!(
                        "`min` must lie below and left of `max`, got min = {} and max = {}",
                        fmt_point(rect.min),
                        fmt_point(rect.max)
                    ),
                ));
            }
        }
        if let Some(circle) = &reg.circle {
            c.point(&key("circle.center"), circle.center)?;
            c.positive(&key("circle.radius"), circle.radius)?;
        }
        if let Some(poly) = &reg.polygon {
            if poly.len() < 3 {
                return Err(c.err(
                    key("polygon"),
                    format!("needs at least 3 vertices, got {}", poly.len()),
                ));
            }
            for (k, p) in poly.iter().enumerate() {
                c.point(&format!("region[{i}].polygon[{k}]"), *p)?;
            }
            if shapes::polygon_self_intersects(poly) {
                return Err(c.err(key("polygon"), "the polygon intersects itself"));
            }
        }
        c.point(&key("velocity"), reg.velocity)?;
        if let Some(g) = reg.velocity_gradient {
            c.point(&key("velocity_gradient[0]"), g[0])?;
            c.point(&key("velocity_gradient[1]"), g[1])?;
        }
        if let Some(pp) = &reg.pressure_paraboloid {
            c.point(&key("pressure_paraboloid.center"), pp.center)?;
            c.positive(&key("pressure_paraboloid.radius"), pp.radius)?;
            c.finite(&key("pressure_paraboloid.peak"), pp.peak)?;
        }
        Ok(())
    }

    /// The fluid particles the regions' `area` would hold, the lattice's span and the neighbour
    /// grid's cells.
    fn validate_lattice(&self, c: &Check, area: Real) -> Result<(), CaseError> {
        let (lo, hi) = (self.domain.min, self.domain.max);
        let r = &self.resolution;
        let (lx, ly) = (hi[0] - lo[0], hi[1] - lo[1]);
        let estimate = area.min(lx * ly) / (r.dx * r.dx);
        if estimate.is_nan() || estimate > MAX_PARTICLES as Real {
            return Err(c.err(
                "resolution.dx",
                format!("the regions would hold about {estimate:.3e} particles at dx = {}; at most {MAX_PARTICLES}", num(r.dx)),
            ));
        }
        self.validate_grid(c)
    }

    /// The lattice's span along each axis of the domain and the neighbour grid's cells (2D or 3D).
    pub(super) fn validate_grid(&self, c: &Check) -> Result<(), CaseError> {
        let (lo, hi) = (self.domain.min, self.domain.max);
        let r = &self.resolution;
        let lengths: Vec<Real> = (0..lo.len()).map(|k| hi[k] - lo[k]).collect();
        let span = lengths.iter().map(|l| l / r.dx).fold(0.0, Real::max);
        if span.is_nan() || span > MAX_SPAN {
            return Err(c.err(
                "domain",
                format!("spans {span:.3e} lattice spacings along one axis at dx = {}; at most {MAX_SPAN:e}", num(r.dx)),
            ));
        }
        // As CellGrid::new lays them out.
        let support = 2.0 * r.h_over_dx * r.dx;
        let cell = support / airwater_core::neighbours::REACH as Real;
        let along = |l: Real| {
            if l / cell < MAX_CELLS as Real {
                airwater_core::neighbours::cells_along(l, support) as Real
            } else {
                Real::INFINITY
            }
        };
        let cells: Real = lengths.iter().map(|&l| along(l)).product();
        if cells.is_nan() || cells > MAX_CELLS as Real {
            return Err(c.err(
                "domain",
                format!(
                    "spans {cells:.3e} neighbour cells of side {cell:.3e} m; at most {MAX_CELLS}: shrink the domain or coarsen `resolution.dx`"
                ),
            ));
        }
        Ok(())
    }

    /// `[[wall]]`: one polyline or box each, inside the domain, not crossing itself, and the
    /// boundary particles they would hold.
    pub(super) fn validate_walls(&self, c: &Check) -> Result<(), CaseError> {
        let (lo, hi) = self.domain.outer();
        let r = &self.resolution;
        let outside = |key: String, p: [Real; 2]| {
            c.err(
                key,
                format!(
                    "{} is outside the domain {}–{}",
                    fmt_point(p),
                    fmt_point(lo),
                    fmt_point(hi)
                ),
            )
        };
        let mut length = 0.0;
        for (i, w) in self.walls.iter().enumerate() {
            match (&w.points, &w.r#box) {
                (Some(_), Some(_)) | (None, None) => {
                    return Err(c.err(
                        format!("wall[{i}]"),
                        "give exactly one of `points = [[x, y], ...]` or `box = { min, max }`",
                    ));
                }
                (Some(points), None) => {
                    if points.len() < 2 {
                        return Err(c.err(
                            format!("wall[{i}].points"),
                            format!("needs at least 2 points, got {}", points.len()),
                        ));
                    }
                    for (k, p) in points.iter().enumerate() {
                        c.point(&format!("wall[{i}].points[{k}]"), *p)?;
                        if !inside(*p, lo, hi) {
                            return Err(outside(format!("wall[{i}].points[{k}]"), *p));
                        }
                    }
                    if shapes::polyline_self_intersects(points) {
                        return Err(c.err(
                            format!("wall[{i}].points"),
                            "the polyline crosses or touches itself (other than a closed one at its first point)",
                        ));
                    }
                }
                (None, Some(b)) => {
                    c.point(&format!("wall[{i}].box.min"), b.min)?;
                    c.point(&format!("wall[{i}].box.max"), b.max)?;
                    if !(b.min[0] < b.max[0] && b.min[1] < b.max[1]) {
                        return Err(c.err(
                            format!("wall[{i}].box"),
                            format!(
                                "`min` must lie below and left of `max`, got min = {} and max = {}",
                                fmt_point(b.min),
                                fmt_point(b.max)
                            ),
                        ));
                    }
                    if !(inside(b.min, lo, hi) && inside(b.max, lo, hi)) {
                        return Err(c.err(
                            format!("wall[{i}].box"),
                            format!(
                                "{}–{} is not inside the domain {}–{}",
                                fmt_point(b.min),
                                fmt_point(b.max),
                                fmt_point(lo),
                                fmt_point(hi)
                            ),
                        ));
                    }
                }
            }
            let l = shapes::polyline_length(&w.polyline());
            if l.is_nan() || l <= 0.0 {
                return Err(c.err(format!("wall[{i}]"), "the polyline has zero length"));
            }
            length += l;
        }
        let boundary_estimate = length * r.boundary_ratio / r.dx;
        if boundary_estimate.is_nan() || boundary_estimate > MAX_PARTICLES as Real {
            return Err(c.err(
                "wall",
                format!("the walls would hold about {boundary_estimate:.3e} boundary particles; at most {MAX_PARTICLES}"),
            ));
        }
        Ok(())
    }
}
