//! Checks of a resolved case, each naming the key path and what is allowed, so that building never
//! meets a value it cannot use: every number finite and in range, regions and walls inside the
//! domain, fluids named uniquely and known, and the case small enough to allocate (at most
//! [`MAX_PARTICLES`] fluid and boundary particles, estimated from areas and lengths before allocating).

use crate::error::CaseError;
use crate::schema::{Case, DofMotion, EosKind, VERSION};
use crate::shapes::{self, Shape};
use airwater_core::Real;

/// The most fluid particles (and, separately, boundary particles) a case may ask for.
pub const MAX_PARTICLES: usize = 20_000_000;
/// The most neighbour-search cells the domain may span at the case's resolution (8 bytes each; cells
/// of side h since the neighbour search went to half-support cells, four times the 20 million of side 2h
/// allowed before, so the same cases are accepted).
pub const MAX_CELLS: usize = 80_000_000;
/// The most time steps a run may need (estimated from the largest sound speed).
pub const MAX_STEPS: Real = 1e9;
/// The most lattice spacings the domain may span along either axis.
pub const MAX_SPAN: Real = 1e6;

struct Check<'a> {
    origin: &'a str,
}

impl Check<'_> {
    fn err(&self, key: impl Into<String>, message: impl Into<String>) -> CaseError {
        CaseError::at(self.origin, key, message)
    }

    fn finite(&self, key: &str, v: Real) -> Result<(), CaseError> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(self.err(key, format!("must be a finite number, got {}", num(v))))
        }
    }

    fn positive(&self, key: &str, v: Real) -> Result<(), CaseError> {
        if v > 0.0 && v.is_finite() {
            Ok(())
        } else {
            Err(self.err(
                key,
                format!("must be positive (and finite), got {}", num(v)),
            ))
        }
    }

    fn non_negative(&self, key: &str, v: Real) -> Result<(), CaseError> {
        if v >= 0.0 && v.is_finite() {
            Ok(())
        } else {
            Err(self.err(
                key,
                format!("must be zero or positive (and finite), got {}", num(v)),
            ))
        }
    }

    fn range(&self, key: &str, v: Real, lo: Real, hi: Real, what: &str) -> Result<(), CaseError> {
        if v >= lo && v <= hi {
            Ok(())
        } else {
            Err(self.err(key, format!("must be {what}, got {}", num(v))))
        }
    }

    fn point(&self, key: &str, p: [Real; 2]) -> Result<(), CaseError> {
        if p.iter().all(|c| c.is_finite()) {
            Ok(())
        } else {
            Err(self.err(
                key,
                format!("must be a finite point [x, y], got [{}, {}]", p[0], p[1]),
            ))
        }
    }

    fn name(&self, key: &str, name: &str) -> Result<(), CaseError> {
        let ok = !name.is_empty()
            && !name.starts_with('.')
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'));
        if ok {
            Ok(())
        } else {
            Err(self.err(
                key,
                format!(
                    "must be a non-empty name of ASCII letters, digits, `-`, `_` and `.` (not starting with `.`), got {name:?}"
                ),
            ))
        }
    }
}

/// A number as written in a message: Rust's shortest round-trip form, or scientific notation where
/// that would run to more than a dozen characters (`1e-300`, not three hundred zeros).
pub(crate) fn num(v: Real) -> String {
    let plain = format!("{v}");
    if plain.len() > 12 {
        format!("{v:e}")
    } else {
        plain
    }
}

fn fmt_point(p: [Real; 2]) -> String {
    format!("[{}, {}]", num(p[0]), num(p[1]))
}

impl Case {
    /// Checks a resolved case; `origin` names it in the error.
    pub(crate) fn validate(&self, origin: &str) -> Result<(), CaseError> {
        let c = Check { origin };
        if self.version != VERSION {
            return Err(c.err(
                "version",
                format!(
                    "unsupported version {}; this airwater reads version = {VERSION}",
                    self.version
                ),
            ));
        }
        c.name("name", &self.name)?;

        // Domain and resolution.
        let (lo, hi) = (self.domain.min, self.domain.max);
        c.point("domain.min", lo)?;
        c.point("domain.max", hi)?;
        if !(lo[0] < hi[0] && lo[1] < hi[1]) {
            return Err(c.err(
                "domain",
                format!(
                    "`min` must lie below and left of `max`, got min = {} and max = {}",
                    fmt_point(lo),
                    fmt_point(hi)
                ),
            ));
        }
        let r = &self.resolution;
        c.positive("resolution.dx", r.dx)?;
        c.range(
            "resolution.h_over_dx",
            r.h_over_dx,
            Real::MIN_POSITIVE,
            10.0,
            "in (0, 10]",
        )?;
        c.range(
            "resolution.boundary_ratio",
            r.boundary_ratio,
            1.0,
            10.0,
            "between 1 and 10 (β ≥ 1)",
        )?;
        let (lx, ly) = (hi[0] - lo[0], hi[1] - lo[1]);

        // Run and output.
        let run = &self.run;
        c.positive("run.end_time", run.end_time)?;
        c.positive("run.output_interval", run.output_interval)?;
        c.range("run.cfl", run.cfl, Real::MIN_POSITIVE, 1.0, "in (0, 1]")?;
        if let Some(t) = run.settle_time {
            c.non_negative("run.settle_time", t)?;
        }
        if let Some(d) = run.settle_damping {
            c.non_negative("run.settle_damping", d)?;
        }
        if !(run.dt_floor_fraction >= 0.0 && run.dt_floor_fraction < 1.0) {
            return Err(c.err(
                "run.dt_floor_fraction",
                format!("must be in [0, 1), got {}", num(run.dt_floor_fraction)),
            ));
        }
        c.non_negative("run.checkpoint_interval", run.checkpoint_interval)?;
        if let Some(b) = self.output.body_interval {
            c.positive("output.body_interval", b)?;
        }

        // Physics.
        let ph = &self.physics;
        c.point("physics.gravity", ph.gravity)?;
        if let Some(p) = ph.background_pressure {
            c.finite("physics.background_pressure", p)?;
        }
        c.non_negative("physics.viscosity_alpha", ph.viscosity_alpha)?;
        c.non_negative("physics.interface_epsilon", ph.interface_epsilon)?;
        if let Some(d) = ph.density_diffusion {
            c.non_negative("physics.density_diffusion", d)?;
        }
        if let Some(cf) = &ph.central_force {
            c.point("physics.central_force.center", cf.center)?;
            c.finite("physics.central_force.omega", cf.omega)?;
        }

        // Fluids.
        if self.fluids.is_empty() {
            return Err(c.err("fluid", "the case needs at least one [[fluid]]"));
        }
        if self.fluids.len() > u16::MAX as usize {
            return Err(c.err(
                "fluid",
                format!("{} fluids; at most {}", self.fluids.len(), u16::MAX),
            ));
        }
        for (i, f) in self.fluids.iter().enumerate() {
            let key = |k: &str| format!("fluid[{i}].{k}");
            c.name(&key("name"), &f.name)?;
            if let Some(j) = self.fluids[..i].iter().position(|g| g.name == f.name) {
                return Err(c.err(
                    key("name"),
                    format!("duplicate fluid name `{}` (also fluid[{j}])", f.name),
                ));
            }
            c.positive(&key("rho0"), f.rho0)?;
            match f.eos {
                EosKind::Tait => {
                    match f.sound_speed {
                        Some(s) => c.positive(&key("sound_speed"), s)?,
                        None => {
                            return Err(c.err(
                                key("sound_speed"),
                                "missing: a fluid with eos = \"tait\" needs a sound speed [m/s]",
                            ));
                        }
                    }
                    if f.reference_pressure.is_some() {
                        return Err(c.err(
                            key("reference_pressure"),
                            "only for eos = \"adiabatic\"; a Tait fluid's stiffness is ρ0 c0²/γ from `sound_speed`",
                        ));
                    }
                }
                EosKind::Adiabatic => {
                    if f.sound_speed.is_some() {
                        return Err(c.err(
                            key("sound_speed"),
                            "not allowed for eos = \"adiabatic\": the sound speed √(γ p_ref/ρ0) follows from `reference_pressure` and `gamma`",
                        ));
                    }
                    if let Some(p) = f.reference_pressure {
                        c.positive(&key("reference_pressure"), p)?;
                    }
                }
            }
            if let Some(g) = f.gamma {
                c.positive(&key("gamma"), g)?;
            }
            if let Some(k) = f.wall_core_strength {
                c.non_negative(&key("wall_core_strength"), k)?;
            }
            if let Some(k) = f.wall_strength {
                c.non_negative(&key("wall_strength"), k)?;
            }
        }

        // Regions.
        if self.regions.is_empty() && self.bodies.is_empty() {
            return Err(c.err(
                "region",
                "the case needs at least one [[region]] of fluid (or a [[body]] to move in vacuum)",
            ));
        }
        let domain_area = lx * ly;
        let mut area = 0.0;
        for (i, reg) in self.regions.iter().enumerate() {
            let key = |k: &str| format!("region[{i}].{k}");
            c.finite(&key("pressure"), reg.pressure)?;
            if !self.fluids.iter().any(|f| f.name == reg.fluid) {
                let names: Vec<_> = self.fluids.iter().map(|f| f.name.as_str()).collect();
                return Err(c.err(
                    key("fluid"),
                    format!(
                        "unknown fluid `{}`; the fluids are: {}",
                        reg.fluid,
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
        let estimate = area.min(domain_area) / (r.dx * r.dx);
        if estimate.is_nan() || estimate > MAX_PARTICLES as Real {
            return Err(c.err(
                "resolution.dx",
                format!("the regions would hold about {estimate:.3e} particles at dx = {}; at most {MAX_PARTICLES}", num(r.dx)),
            ));
        }

        let span = (lx / r.dx).max(ly / r.dx);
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
        let cells = along(lx) * along(ly);
        if cells.is_nan() || cells > MAX_CELLS as Real {
            return Err(c.err(
                "domain",
                format!(
                    "spans {cells:.3e} neighbour cells of side {cell:.3e} m; at most {MAX_CELLS}: shrink the domain or coarsen `resolution.dx`"
                ),
            ));
        }

        // Walls.
        let inside =
            |p: [Real; 2]| p[0] >= lo[0] && p[1] >= lo[1] && p[0] <= hi[0] && p[1] <= hi[1];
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
                        if !inside(*p) {
                            return Err(c.err(
                                format!("wall[{i}].points[{k}]"),
                                format!(
                                    "{} is outside the domain {}–{}",
                                    fmt_point(*p),
                                    fmt_point(lo),
                                    fmt_point(hi)
                                ),
                            ));
                        }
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
                    if !(inside(b.min) && inside(b.max)) {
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

        self.validate_bodies(&c)?;

        // Probes.
        for (i, p) in self.probes.iter().enumerate() {
            c.name(&format!("probe[{i}].name"), &p.name)?;
            if let Some(j) = self.probes[..i].iter().position(|q| q.name == p.name) {
                return Err(c.err(
                    format!("probe[{i}].name"),
                    format!("duplicate probe name `{}` (also probe[{j}])", p.name),
                ));
            }
            c.point(&format!("probe[{i}].position"), p.position)?;
            if !inside(p.position) {
                return Err(c.err(
                    format!("probe[{i}].position"),
                    format!(
                        "{} is outside the domain {}–{}",
                        fmt_point(p.position),
                        fmt_point(lo),
                        fmt_point(hi)
                    ),
                ));
            }
        }
        // The number of steps, from the sound-speed limit alone (accelerations only add to it): a
        // case that would never finish is refused rather than run for ages.
        let c_max = self
            .fluids
            .iter()
            .map(|f| f.to_fluid(0.0).c0())
            .fold(0.0, Real::max);
        let steps = (run.end_time + run.settle_time.unwrap_or(0.0)) * c_max
            / (run.cfl * r.h_over_dx * r.dx);
        if steps.is_nan() || steps > MAX_STEPS {
            return Err(c.err(
                "run.end_time",
                format!(
                    "the run would take more than {steps:.3e} time steps (sound speed up to {c_max:.3e} m/s at dx = {} m, cfl = {}); at most {MAX_STEPS:e}",
                    num(r.dx),
                    num(run.cfl)
                ),
            ));
        }
        Ok(())
    }
}

impl Case {
    fn validate_bodies(&self, c: &Check) -> Result<(), CaseError> {
        let (lo, hi) = (self.domain.min, self.domain.max);
        let dx = self.resolution.dx;
        for (i, b) in self.bodies.iter().enumerate() {
            let key = |k: &str| format!("body[{i}].{k}");
            c.name(&key("name"), &b.name)?;
            if let Some(j) = self.bodies[..i].iter().position(|o| o.name == b.name) {
                return Err(c.err(
                    key("name"),
                    format!("duplicate body name `{}` (also body[{j}])", b.name),
                ));
            }
            let shapes = [
                b.polygon.is_some(),
                b.circle.is_some(),
                b.rectangle.is_some(),
                b.wedge.is_some(),
                b.catamaran.is_some(),
            ];
            if shapes.iter().filter(|&&s| s).count() != 1 {
                return Err(c.err(
                    format!("body[{i}]"),
                    "give exactly one shape: `polygon`, `circle`, `rectangle`, `wedge` or `catamaran`",
                ));
            }
            if let Some(p) = &b.polygon {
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
            if let Some(r) = &b.circle {
                c.positive(&key("circle.radius"), r.radius)?;
            }
            if let Some(r) = &b.rectangle {
                c.positive(&key("rectangle.width"), r.width)?;
                c.positive(&key("rectangle.height"), r.height)?;
            }
            if let Some(w) = &b.wedge {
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
            if let Some(k) = &b.catamaran {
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
            c.point(&key("position"), b.position)?;
            c.finite(&key("angle_deg"), b.angle_deg)?;
            c.point(&key("velocity"), b.velocity)?;
            c.finite(&key("angular_velocity"), b.angular_velocity)?;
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
            for (name, m) in [
                ("x", &b.motion.x),
                ("y", &b.motion.y),
                ("rotation", &b.motion.rotation),
            ] {
                let k = key(&format!("motion.{name}"));
                if let DofMotion::Prescribed(p) = m {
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
                            return Err(
                                c.err(format!("{k}.table"), "needs at least one [t, v] pair")
                            );
                        }
                        for (j, row) in t.iter().enumerate() {
                            c.point(&format!("{k}.table[{j}]"), *row)?;
                            if j > 0 && row[0] <= t[j - 1][0] {
                                return Err(c.err(
                                    format!("{k}.table[{j}]"),
                                    "times must increase strictly",
                                ));
                            }
                        }
                    }
                }
            }
            // The body must lie inside the domain.
            let outline = crate::hulls::Outline::of(b);
            let (area, _, _) = outline.mass_properties();
            if area.is_nan() || area <= 0.0 {
                return Err(c.err(format!("body[{i}]"), "the shape has zero area"));
            }
            let rot = airwater_core::Vector::from_angle(b.angle_deg.to_radians());
            let origin = airwater_core::Vector::new(b.position[0], b.position[1]);
            for (a, _) in outline.segments(dx) {
                let w = origin + rot.rotate(a);
                if !(w.x >= lo[0] && w.y >= lo[1] && w.x <= hi[0] && w.y <= hi[1]) {
                    return Err(c.err(
                        key("position"),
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
        }
        Ok(())
    }
}
