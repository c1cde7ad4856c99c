//! Bodies at their initial pose in the world, to refuse a case where one lies across a wall line
//! or another body. Touching is allowed (a piston flush in its tube): only a wall line or outline
//! that runs more than a small tolerance inside a body counts.

use crate::body::BodySpec;
use crate::hulls::Outline;
use crate::shapes::polygon_contains;
use airwater_core::math::{cross, distance_to_segment};
use airwater_core::{Real, Vec2};

/// A body's outline placed in the world [m]: a polygon (a circle's given by its centre and radius).
#[derive(Clone, Debug)]
pub(crate) enum WorldOutline {
    /// Vertices, counter-clockwise.
    Polygon(Vec<Vec2>),
    /// Centre and radius.
    Circle(Vec2, Real),
}

impl WorldOutline {
    /// Body `spec` at its initial pose; a circle's `segments` are those of a polygon of sides about
    /// `dx/4` long ([`Outline::segments`]).
    pub(crate) fn of(spec: &BodySpec) -> Self {
        let rot = Vec2::from_angle(spec.angle_deg.to_radians());
        let origin = Vec2::new(spec.position[0], spec.position[1]);
        match Outline::of(spec) {
            Outline::Circle(r) => WorldOutline::Circle(origin, r),
            Outline::Polygon(p) => {
                WorldOutline::Polygon(p.iter().map(|&q| origin + rot.rotate(q)).collect())
            }
        }
    }

    /// Whether `p` lies inside, farther than `tol` from the outline.
    fn deep_inside(&self, p: Vec2, tol: Real) -> bool {
        match self {
            WorldOutline::Circle(c, r) => (p - *c).length() < r - tol,
            WorldOutline::Polygon(pts) => {
                polygon_contains(pts, p)
                    && edges(pts).all(|(a, b)| distance_to_segment(p, a, b) > tol)
            }
        }
    }

    /// A point of segment `ab` inside, farther than `tol` from the outline, if there is one.
    pub(crate) fn segment_inside(&self, a: Vec2, b: Vec2, tol: Real) -> Option<Vec2> {
        let pts = match self {
            WorldOutline::Circle(c, r) => {
                let ab = b - a;
                let t = if ab.length_squared() > 0.0 {
                    ((*c - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let q = a + ab * t;
                return ((q - *c).length() < r - tol).then_some(q);
            }
            WorldOutline::Polygon(pts) => pts,
        };
        let (lo, hi) = bbox(pts);
        if a.max(b).cmplt(lo).any() || a.min(b).cmpgt(hi).any() {
            return None;
        }
        // The segment's crossings with the outline cut it into pieces each wholly inside or
        // outside: the middle of each piece decides.
        let n = pts.len();
        let d = b - a;
        let mut ts = vec![0.0, 1.0];
        for k in 0..n {
            let (p, q) = (pts[k], pts[(k + 1) % n]);
            let e = q - p;
            let denom = cross(d, e);
            if denom == 0.0 {
                continue;
            }
            let t = cross(p - a, e) / denom;
            let s = cross(p - a, d) / denom;
            if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&s) {
                ts.push(t);
            }
        }
        ts.sort_by(Real::total_cmp);
        ts.windows(2)
            .map(|w| a + d * (0.5 * (w[0] + w[1])))
            .find(|&m| self.deep_inside(m, tol))
    }

    /// A point where this body and `other` overlap by more than `tol`, if they do.
    pub(crate) fn overlap(&self, other: &WorldOutline, tol: Real) -> Option<Vec2> {
        match (self, other) {
            (WorldOutline::Circle(c1, r1), WorldOutline::Circle(c2, r2)) => {
                let d = (*c2 - *c1).length();
                (d < r1 + r2 - tol)
                    .then(|| *c1 + (*c2 - *c1).normalize_or_zero() * (0.5 * (d + r1 - r2)))
            }
            (WorldOutline::Circle(c, _), WorldOutline::Polygon(p))
            | (WorldOutline::Polygon(p), WorldOutline::Circle(c, _)) => {
                let circle = if matches!(self, WorldOutline::Circle(..)) {
                    self
                } else {
                    other
                };
                let poly = if matches!(self, WorldOutline::Circle(..)) {
                    other
                } else {
                    self
                };
                edges(p)
                    .find_map(|(a, b)| circle.segment_inside(a, b, tol))
                    .or_else(|| poly.deep_inside(*c, tol).then_some(*c))
            }
            (WorldOutline::Polygon(p), WorldOutline::Polygon(q)) => edges(q)
                .find_map(|(a, b)| self.segment_inside(a, b, tol))
                .or_else(|| edges(p).find_map(|(a, b)| other.segment_inside(a, b, tol)))
                .or_else(|| {
                    // Two equal outlines in the same place: no edge of one inside the other.
                    let c = airwater_core::bodies::polygon_mass_properties(p).1;
                    (self.deep_inside(c, tol) && other.deep_inside(c, tol)).then_some(c)
                }),
        }
    }

    /// The bounding box of the outline `(min, max)` \[m\].
    pub(crate) fn bbox(&self) -> (Vec2, Vec2) {
        match self {
            WorldOutline::Circle(c, r) => (*c - Vec2::splat(*r), *c + Vec2::splat(*r)),
            WorldOutline::Polygon(p) => bbox(p),
        }
    }
}

fn edges(p: &[Vec2]) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
    (0..p.len()).map(move |k| (p[k], p[(k + 1) % p.len()]))
}

fn bbox(p: &[Vec2]) -> (Vec2, Vec2) {
    p.iter().fold(
        (Vec2::splat(Real::INFINITY), Vec2::splat(Real::NEG_INFINITY)),
        |(lo, hi), &q| (lo.min(q), hi.max(q)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x0: Real, y0: Real, s: Real) -> WorldOutline {
        WorldOutline::Polygon(vec![
            Vec2::new(x0, y0),
            Vec2::new(x0 + s, y0),
            Vec2::new(x0 + s, y0 + s),
            Vec2::new(x0, y0 + s),
        ])
    }

    #[test]
    fn a_line_through_the_inside_counts_and_one_along_the_outline_does_not() {
        let sq = square(0.0, 0.0, 1.0);
        let tol = 1e-6;
        let through = sq.segment_inside(Vec2::new(0.5, -1.0), Vec2::new(0.5, 2.0), tol);
        assert!((through.unwrap() - Vec2::new(0.5, 0.5)).length() < 1e-12);
        // Flush along an edge, touching a corner, or outside: no.
        for (a, b) in [
            ((0.0, -1.0), (0.0, 2.0)),
            ((1.0, 1.0), (2.0, 2.0)),
            ((1.5, 0.0), (1.5, 1.0)),
        ] {
            let (a, b) = (Vec2::new(a.0, a.1), Vec2::new(b.0, b.1));
            assert_eq!(sq.segment_inside(a, b, tol), None, "{a:?}–{b:?}");
        }
        // A line ending inside counts; a wall cutting a corner 0.01 deep too.
        assert!(
            sq.segment_inside(Vec2::new(-1.0, 0.5), Vec2::new(0.3, 0.5), tol)
                .is_some()
        );
        assert!(
            sq.segment_inside(Vec2::new(-0.5, 0.48), Vec2::new(0.52, 1.5), tol)
                .is_some()
        );
        let c = WorldOutline::Circle(Vec2::ZERO, 1.0);
        assert!(
            c.segment_inside(Vec2::new(-2.0, 0.9), Vec2::new(2.0, 0.9), tol)
                .is_some()
        );
        assert_eq!(
            c.segment_inside(Vec2::new(-2.0, 1.0), Vec2::new(2.0, 1.0), tol),
            None
        );
    }

    #[test]
    fn overlapping_bodies_are_found_and_touching_ones_are_not() {
        let tol = 1e-6;
        let a = square(0.0, 0.0, 1.0);
        assert!(a.overlap(&square(0.5, 0.5, 1.0), tol).is_some());
        assert!(
            a.overlap(&square(0.25, 0.25, 0.5), tol).is_some(),
            "one inside the other"
        );
        assert!(
            a.overlap(&square(0.0, 0.0, 1.0), tol).is_some(),
            "the same place"
        );
        assert_eq!(a.overlap(&square(1.0, 0.0, 1.0), tol), None, "side by side");
        let c = WorldOutline::Circle(Vec2::new(2.0, 0.5), 1.0);
        assert_eq!(a.overlap(&c, tol), None);
        assert!(
            c.overlap(&WorldOutline::Circle(Vec2::new(3.9, 0.5), 1.0), tol)
                .is_some()
        );
        assert!(
            WorldOutline::Circle(Vec2::new(0.5, 0.5), 0.1)
                .overlap(&a, tol)
                .is_some()
        );
    }
}
