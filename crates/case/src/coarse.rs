//! Warnings for a resolution too coarse for a case's features.
//!
//! A kernel spans 2h = 3.2 dx, so a layer, a body or a bubble a few dx across is made of its
//! boundary alone: its pressure and shape are not resolved, and nothing in the run says so (the
//! still tank at dx = 0.05 m, 8 particles across its air, read its top probe 35 % high). Below
//! [`MIN_PARTICLES_ACROSS`] particles across a region's smallest extent (a circle's radius) or a
//! body's smallest dimension, the run is still made, with a warning naming the feature.

use crate::hulls::Outline;
use crate::schema::Case;
use crate::shapes::Shape;
use crate::solids::Solid;
use airwater_core::Real;

/// The fewest particles across a feature before a warning.
pub const MIN_PARTICLES_ACROSS: Real = 10.0;

/// One line per feature of `case` that fewer than [`MIN_PARTICLES_ACROSS`] particles resolve.
pub fn coarse_features(case: &Case) -> Vec<String> {
    let dx = case.resolution.dx;
    let mut out = Vec::new();
    let mut check = |what: String, size: Real, measure: &str| {
        let n = size / dx;
        if n < MIN_PARTICLES_ACROSS {
            out.push(format!(
                "resolution.dx = {dx} m puts {n:.1} particles across {what} ({measure} {size} m); \
                 below about {MIN_PARTICLES_ACROSS:.0} it is not resolved"
            ));
        }
    };
    // A region that fills a periodic axis repeats along it without end: that axis is no extent.
    let periodic = case.domain.periodic_axes();
    let (dmin, dmax) = (case.domain.min.xyz(), case.domain.max.xyz());
    let extent = |i: usize, lo: Real, hi: Real| {
        if periodic[i] && lo <= dmin[i] && hi >= dmax[i] {
            Real::INFINITY
        } else {
            hi.min(dmax[i]) - lo.max(dmin[i])
        }
    };
    for (i, r) in case.regions.iter().enumerate() {
        let what = format!("region[{i}] ({})", r.fluid);
        if case.dimension() == 3 {
            match crate::validate::region_solid(r) {
                Ok(Solid::Sphere { radius, .. }) => check(what, radius, "radius"),
                Ok(solid) => {
                    let (lo, hi) = solid.bounds();
                    let e = (0..3)
                        .map(|k| extent(k, lo[k], hi[k]))
                        .fold(Real::INFINITY, Real::min);
                    check(what, e, "smallest extent");
                }
                Err(_) => {}
            }
            continue;
        }
        match Shape::of(r) {
            Shape::Circle { radius, .. } => check(what, radius, "radius"),
            shape => {
                let (lo, hi) = shape.bbox();
                let e = extent(0, lo.x, hi.x).min(extent(1, lo.y, hi.y));
                check(what, e, "smallest extent");
            }
        }
    }
    for b in &case.bodies {
        let what = format!("body `{}`", b.name);
        if let Some(Ok(solid)) = crate::validate::body_solid(&b.shape) {
            let (lo, hi) = solid.bounds();
            check(what, (hi - lo).min_element(), "smallest dimension");
            continue;
        }
        match Outline::of(b) {
            Outline::Circle(r) => check(what, 2.0 * r, "diameter"),
            Outline::Polygon(pts) => {
                let lo = pts.iter().fold(pts[0], |a, &p| a.min(p));
                let hi = pts.iter().fold(pts[0], |a, &p| a.max(p));
                let e = hi - lo;
                check(what, e.x.min(e.y), "smallest dimension");
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_cases_are_resolved_and_a_coarse_tank_is_named() {
        for b in crate::builtins() {
            let case = crate::load(b.name, &[]).unwrap();
            assert_eq!(coarse_features(&case), Vec::<String>::new(), "{}", b.name);
        }
        let coarse = crate::load("still-tank", &["resolution.dx=0.05".to_string()]).unwrap();
        let lines = coarse_features(&coarse);
        assert_eq!(lines.len(), 1, "{lines:?}");
        assert!(lines[0].contains("region[1] (air)"), "{}", lines[0]);
        assert!(lines[0].contains("8.0 particles"), "{}", lines[0]);
    }

    #[test]
    fn a_bubble_is_measured_by_its_radius() {
        let case = crate::load("bubble", &["resolution.dx=0.02".to_string()]).unwrap();
        let lines = coarse_features(&case);
        assert!(
            lines
                .iter()
                .any(|l| l.contains("(air)") && l.contains("radius 0.1 m")),
            "{lines:?}"
        );
    }
}
