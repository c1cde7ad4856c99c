//! Geometry: the region shapes (rectangle, circle, polygon by the even-odd rule) and the boundary
//! particles of a wall polyline.
//!
//! A wall segment of length `L` gets `n = max(1, round(L β/dx))` equal intervals; particles sit at each
//! segment's start and interior points, plus the final point of an open polyline, so a shared vertex
//! holds one particle. Each particle carries its segment's unit normal `perp(direction)`; where the
//! polyline turns by more than [`CORNER_DEG`], and at the two ends of an open polyline, the normal is
//! zero (a corner: the core skips the crossing check there).

use crate::schema::Region;
use airwater_core::math::{distance_to_segment, perp};
use airwater_core::{Real, Vec2};
use std::collections::HashMap;

/// A vertex where the wall turns by more than this many degrees is a corner (zero normal).
pub const CORNER_DEG: Real = 1.0;

/// A region's shape.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Axis-aligned rectangle `[min, max]` (edges included) \[m\].
    Rectangle {
        /// Lower corner \[m\].
        min: Vec2,
        /// Upper corner \[m\].
        max: Vec2,
    },
    /// Disc `|x − center| ≤ radius` \[m\].
    Circle {
        /// Centre \[m\].
        center: Vec2,
        /// Radius \[m\].
        radius: Real,
    },
    /// Polygon by the even-odd rule (self-intersections allowed) \[m\].
    Polygon(Vec<Vec2>),
}

fn v(p: impl AsRef<[Real]>) -> Vec2 {
    let p = p.as_ref();
    Vec2::new(p[0], p[1])
}

impl Shape {
    /// The shape of a region (an empty polygon when it names none).
    pub fn of(region: &Region) -> Self {
        if let Some(r) = &region.rectangle {
            Shape::Rectangle {
                min: v(r.min),
                max: v(r.max),
            }
        } else if let Some(c) = &region.circle {
            Shape::Circle {
                center: v(c.center),
                radius: c.radius,
            }
        } else {
            Shape::Polygon(region.polygon.iter().flatten().map(|&p| v(p)).collect())
        }
    }

    /// True when `p` lies in the shape.
    pub fn contains(&self, p: Vec2) -> bool {
        match self {
            Shape::Rectangle { min, max } => {
                p.x >= min.x && p.y >= min.y && p.x <= max.x && p.y <= max.y
            }
            Shape::Circle { center, radius } => (p - *center).length_squared() <= radius * radius,
            Shape::Polygon(pts) => polygon_contains(pts, p),
        }
    }

    /// Bounding box `(min, max)` \[m\].
    pub fn bbox(&self) -> (Vec2, Vec2) {
        match self {
            Shape::Rectangle { min, max } => (*min, *max),
            Shape::Circle { center, radius } => (
                *center - Vec2::splat(*radius),
                *center + Vec2::splat(*radius),
            ),
            Shape::Polygon(pts) => {
                let lo = pts
                    .iter()
                    .fold(Vec2::splat(Real::INFINITY), |a, &p| a.min(p));
                let hi = pts
                    .iter()
                    .fold(Vec2::splat(Real::NEG_INFINITY), |a, &p| a.max(p));
                (lo, hi)
            }
        }
    }

    /// Area \[m²\] (a polygon's by the shoelace formula, absolute).
    pub fn area(&self) -> Real {
        match self {
            Shape::Rectangle { min, max } => (max.x - min.x) * (max.y - min.y),
            Shape::Circle { radius, .. } => std::f64::consts::PI * radius * radius,
            Shape::Polygon(pts) => {
                let n = pts.len();
                (0..n)
                    .map(|k| airwater_core::math::cross(pts[k], pts[(k + 1) % n]))
                    .sum::<Real>()
                    .abs()
                    * 0.5
            }
        }
    }

    /// An upper bound of the area the lattice may fill \[m²\]: the area of a rectangle or circle, the
    /// bounding box of a polygon (whose even-odd fill a self-intersecting outline's shoelace area
    /// does not bound: a bow tie's is zero).
    pub fn area_bound(&self) -> Real {
        match self {
            Shape::Polygon(_) => {
                let (lo, hi) = self.bbox();
                (hi.x - lo.x) * (hi.y - lo.y)
            }
            _ => self.area(),
        }
    }

    /// Intervals `[y0, y1]` of the vertical line at `x` that may lie in the shape (a superset up to
    /// round-off at the edges; [`Shape::contains`] decides).
    pub fn column_intervals(&self, x: Real, out: &mut Vec<(Real, Real)>) {
        match self {
            Shape::Rectangle { min, max } => {
                if x >= min.x && x <= max.x {
                    out.push((min.y, max.y));
                }
            }
            Shape::Circle { center, radius } => {
                let d = x - center.x;
                let s = radius * radius - d * d;
                if s >= 0.0 {
                    let s = s.sqrt();
                    out.push((center.y - s, center.y + s));
                }
            }
            Shape::Polygon(pts) => {
                let n = pts.len();
                let mut ys: Vec<Real> = Vec::new();
                for k in 0..n {
                    let (a, b) = (pts[k], pts[(k + 1) % n]);
                    if (a.x > x) != (b.x > x) {
                        ys.push(a.y + (x - a.x) / (b.x - a.x) * (b.y - a.y));
                    }
                }
                ys.sort_by(Real::total_cmp);
                for pair in ys.chunks_exact(2) {
                    out.push((pair[0], pair[1]));
                }
            }
        }
    }
}

/// Whether `p` lies in the polygon `pts` by the even-odd rule.
pub(crate) fn polygon_contains(pts: &[Vec2], p: Vec2) -> bool {
    let mut inside = false;
    let n = pts.len();
    for k in 0..n {
        let (a, b) = (pts[k], pts[(k + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Total length of a polyline \[m\].
pub fn polyline_length(points: &[[Real; 2]]) -> Real {
    points
        .windows(2)
        .map(|w| (v(w[1]) - v(w[0])).length())
        .sum()
}

/// Boundary particles `(position, normal, watch)` of one polyline at spacing about `spacing` \[m\] (see the
/// module doc). Repeated consecutive points are dropped; a polyline whose last point equals its
/// first is closed.
pub fn wall_particles(points: &[[Real; 2]], spacing: Real) -> Vec<(Vec2, Vec2, bool)> {
    let mut pts: Vec<Vec2> = Vec::with_capacity(points.len());
    for &p in points {
        let p = v(p);
        if pts.last() != Some(&p) {
            pts.push(p);
        }
    }
    if pts.len() < 2 {
        return Vec::new();
    }
    let closed = pts.len() >= 3 && pts[0] == pts[pts.len() - 1];
    let nseg = pts.len() - 1;
    let dir = |s: usize| (pts[s + 1] - pts[s]).normalize_or_zero();
    let corner = |a: Vec2, b: Vec2| {
        airwater_core::math::cross(a, b).atan2(a.dot(b)).abs() > CORNER_DEG.to_radians()
    };
    let mut out = Vec::new();
    for s in 0..nseg {
        let (a, b) = (pts[s], pts[s + 1]);
        let d = dir(s);
        let normal = perp(d);
        let n = ((b - a).length() / spacing).round().max(1.0) as usize;
        let start = if s == 0 && !closed {
            (normal, false)
        } else {
            let prev = if s == 0 { dir(nseg - 1) } else { dir(s - 1) };
            if corner(prev, d) {
                ((perp(prev) + normal).normalize_or(normal), false)
            } else {
                (normal, true)
            }
        };
        out.push((a, start.0, start.1));
        for k in 1..n {
            out.push((a + (b - a) * (k as Real / n as Real), normal, true));
        }
    }
    if !closed {
        out.push((pts[nseg], perp(dir(nseg - 1)), false));
    }
    out
}

/// The points with repeated consecutive ones dropped.
fn distinct(points: &[[Real; 2]]) -> Vec<Vec2> {
    let mut p: Vec<Vec2> = Vec::with_capacity(points.len());
    for &q in points {
        if p.last() != Some(&v(q)) {
            p.push(v(q));
        }
    }
    p
}

/// Whether segments `ab` and `cd` touch or cross.
fn segments_meet(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> bool {
    let orient = |a: Vec2, b: Vec2, c: Vec2| airwater_core::math::cross(b - a, c - a);
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    let boxes = a.min(b).cmple(c.max(d)).all() && c.min(d).cmple(a.max(b)).all();
    boxes && (d1 * d2 <= 0.0) && (d3 * d4 <= 0.0)
}

/// Whether a closed polygon (last point may repeat the first; repeated consecutive points are one)
/// has two non-adjacent edges that touch or cross.
pub fn polygon_self_intersects(points: &[[Real; 2]]) -> bool {
    let mut p = distinct(points);
    if p.len() > 1 && p[0] == p[p.len() - 1] {
        p.pop();
    }
    let n = p.len();
    for i in 0..n {
        for j in i + 1..n {
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            if !adjacent && segments_meet(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]) {
                return true;
            }
        }
    }
    false
}

/// Whether a wall polyline (closed when its last point equals its first; repeated consecutive
/// points are one) has two non-adjacent segments that touch or cross.
pub fn polyline_self_intersects(points: &[[Real; 2]]) -> bool {
    let p = distinct(points);
    if p.len() >= 4 && p[0] == p[p.len() - 1] {
        return polygon_self_intersects(points);
    }
    let n = p.len().saturating_sub(1);
    (0..n).any(|i| (i + 2..n).any(|j| segments_meet(p[i], p[i + 1], p[j], p[j + 1])))
}

/// Adds particles to `acc`, dropping any within `tol` of one already there; where two coincide with
/// different normals the kept one becomes a corner (normal the bisector, crossings not watched).
pub(crate) fn merge_particles(
    acc: &mut Vec<(Vec2, Vec2, bool)>,
    new: Vec<(Vec2, Vec2, bool)>,
    tol: Real,
) {
    let key = |p: Vec2| ((p.x / tol).floor() as i64, (p.y / tol).floor() as i64);
    let mut bins: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for (i, &(p, _, _)) in acc.iter().enumerate() {
        bins.entry(key(p)).or_default().push(i);
    }
    for (p, n, watch) in new {
        let (kx, ky) = key(p);
        let mut found = None;
        'search: for dx in -1..=1 {
            for dy in -1..=1 {
                if let Some(list) = bins.get(&(kx.saturating_add(dx), ky.saturating_add(dy)))
                    && let Some(&i) = list.iter().find(|&&i| (acc[i].0 - p).length() <= tol)
                {
                    found = Some(i);
                    break 'search;
                }
            }
        }
        match found {
            Some(i) => {
                let m = acc[i].1;
                // Normals are sign-free: the same line from two walls is no corner.
                let n = if n.dot(m) < 0.0 { -n } else { n };
                if (n - m).length() > 1e-9 {
                    acc[i].1 = (m + n).normalize_or(m);
                    acc[i].2 = false;
                } else {
                    acc[i].2 &= watch;
                }
            }
            None => {
                bins.entry((kx, ky)).or_default().push(acc.len());
                acc.push((p, n, watch));
            }
        }
    }
}

/// Wall segments binned on a coarse grid, to find the distance to the nearest segment within `reach`.
pub(crate) struct SegmentIndex {
    segments: Vec<(Vec2, Vec2)>,
    cell: Real,
    bins: HashMap<(i64, i64), Vec<u32>>,
}

impl SegmentIndex {
    /// Bins `segments` for queries of reach `reach` \[m\].
    pub(crate) fn new(segments: Vec<(Vec2, Vec2)>, reach: Real) -> Self {
        let cell = reach;
        let mut bins: HashMap<(i64, i64), Vec<u32>> = HashMap::new();
        for (s, &(a, b)) in segments.iter().enumerate() {
            // Samples at most one cell apart: a point within `reach` of the segment is within 1.5 cells
            // of a sample, so within two cells of the sample's cell on each axis.
            let n = ((b - a).length() / cell).ceil().max(1.0) as usize;
            for k in 0..=n {
                let p = a + (b - a) * (k as Real / n as Real);
                let (cx, cy) = Self::key(p, cell);
                for dx in -2..=2 {
                    for dy in -2..=2 {
                        let list = bins
                            .entry((cx.saturating_add(dx), cy.saturating_add(dy)))
                            .or_default();
                        if list.last() != Some(&(s as u32)) {
                            list.push(s as u32);
                        }
                    }
                }
            }
        }
        for list in bins.values_mut() {
            list.sort_unstable();
            list.dedup();
        }
        Self {
            segments,
            cell,
            bins,
        }
    }

    fn key(p: Vec2, cell: Real) -> (i64, i64) {
        ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64)
    }

    /// Distance to the nearest segment if one lies within the reach \[m\].
    pub(crate) fn nearest(&self, p: Vec2) -> Option<Real> {
        let list = self.bins.get(&Self::key(p, self.cell))?;
        let d = list
            .iter()
            .map(|&s| {
                let (a, b) = self.segments[s as usize];
                distance_to_segment(p, a, b)
            })
            .fold(Real::INFINITY, Real::min);
        (d <= self.cell).then_some(d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_particles_lie_on_the_outline_at_the_spacing() {
        let (dx, beta) = (0.02, 2.0);
        let pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 0.5], [0.0, 0.5], [0.0, 0.0]];
        let parts = wall_particles(&pts, dx / beta);
        // 100 + 50 + 100 + 50 intervals, closed: one particle per interval.
        assert_eq!(parts.len(), 300);
        for (i, &(p, n, watch)) in parts.iter().enumerate() {
            let on_edge = [p.x.abs(), (p.x - 1.0).abs(), p.y.abs(), (p.y - 0.5).abs()];
            assert!(on_edge.iter().any(|&e| e < 1e-12), "{p:?} off the outline");
            let next = parts[(i + 1) % parts.len()].0;
            assert!(
                ((next - p).length() - 0.01).abs() < 1e-12,
                "spacing at {p:?}"
            );
            let corner = [[0.0, 0.0], [1.0, 0.0], [1.0, 0.5], [0.0, 0.5]]
                .iter()
                .any(|&c| (p - v(c)).length() < 1e-12);
            assert_eq!(watch, !corner, "watch at {p:?}");
            assert!((n.length() - 1.0).abs() < 1e-12, "normal {n:?} at {p:?}");
            if corner {
                // The bisector of the two sides.
                assert!((n.x.abs() - n.y.abs()).abs() < 1e-12, "corner normal {n:?}");
            }
        }
        for i in 0..parts.len() {
            for j in 0..i {
                assert!(
                    (parts[i].0 - parts[j].0).length() > 1e-6,
                    "duplicate at {:?}",
                    parts[i].0
                );
            }
        }
    }

    #[test]
    fn open_polyline_is_unwatched_at_its_ends_and_not_at_a_straight_vertex() {
        let parts = wall_particles(&[[0.0, 0.0], [0.5, 0.0], [0.5, 0.0], [1.0, 0.0]], 0.1);
        assert_eq!(parts.len(), 11);
        assert!(!parts[0].2 && !parts[10].2);
        assert!(parts[5].2);
        assert_eq!(parts[5].1, Vec2::Y);
        assert!((parts[10].0 - Vec2::X).length() < 1e-12);
    }

    #[test]
    fn polygon_and_circle_contain_and_cover() {
        let tri = Shape::Polygon(vec![Vec2::ZERO, Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0)]);
        assert!(tri.contains(Vec2::new(0.2, 0.2)));
        assert!(!tri.contains(Vec2::new(0.6, 0.6)));
        assert!((tri.area() - 0.5).abs() < 1e-12);
        let mut iv = Vec::new();
        tri.column_intervals(0.25, &mut iv);
        assert_eq!(iv.len(), 1);
        assert!((iv[0].1 - 0.75).abs() < 1e-12);
        // A bow tie: self-intersecting, no panic.
        let bow = Shape::Polygon(vec![
            Vec2::ZERO,
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.0, 1.0),
        ]);
        assert!(bow.contains(Vec2::new(0.1, 0.5)));
        let c = Shape::Circle {
            center: Vec2::ZERO,
            radius: 1.0,
        };
        assert!(c.contains(Vec2::new(0.6, 0.79)));
        assert!(!c.contains(Vec2::new(0.6, 0.81)));
    }

    #[test]
    fn segment_index_finds_the_nearest_segment() {
        let segs = vec![
            (Vec2::ZERO, Vec2::new(10.0, 10.0)),
            (Vec2::new(0.0, 5.0), Vec2::new(0.0, 6.0)),
        ];
        let idx = SegmentIndex::new(segs, 0.05);
        let p = Vec2::new(3.0, 3.04);
        let d = idx.nearest(p).unwrap();
        assert!((d - 0.04 / 2f64.sqrt()).abs() < 1e-12);
        assert!(idx.nearest(Vec2::new(3.0, 3.2)).is_none());
        assert!((idx.nearest(Vec2::new(0.03, 5.5)).unwrap() - 0.03).abs() < 1e-12);
    }
}
