//! Body shapes in the body frame (polygon, circle, rectangle, wedge, catamaran), their mass
//! properties, and their boundary particles.
//!
//! **The band** (ours, as for walls; see `airwater_core::physics::boundary_force`): a body is a band
//! of boundary particles `WALL_DEPTH` = 3 dx deep inside its outline, in layers parallel to each
//! edge at depths `(j + ½) dx`, `j = 0, 1, 2`, spaced `L/round(L/dx)` along an edge of length `L`:
//! the mirror image of a fluid lattice lying against the edge, whatever the edge's slope. Points
//! outside the outline or nearer to it than the first layer are left out (the layers of two edges
//! overlap at a convex corner, those of a thin part of a hull from both sides); at a reflex vertex (a concave corner of the fluid side, where a catamaran's side hull meets its
//! wet deck) the gap between the two edges' layers is filled by arcs of radius `(j + ½) dx` around the
//! vertex. A circle has circular layers. The first layer (`j = 0`) is watched for crossings. Made
//! layer by layer, a point closer than 0.4 dx to one made before it is dropped (no doubles where
//! layers overlap; the first layer wins).

use crate::body::{BodyShape, BodySpec, CatamaranSpec};
use crate::limits::WALL_DEPTH;
use airwater_core::math::{cross, distance_to_segment, perp};
use airwater_core::{Real, Vec2};
use std::f64::consts::PI;

/// A body's outline in its body frame (origin at the reference point) \[m\].
#[derive(Clone, Debug, PartialEq)]
pub enum Outline {
    /// A closed polygon, counter-clockwise, without the repeated first point.
    Polygon(Vec<Vec2>),
    /// A circle of this radius about the origin.
    Circle(Real),
}

fn v(p: impl AsRef<[Real]>) -> Vec2 {
    let p = p.as_ref();
    Vec2::new(p[0], p[1])
}

/// A catamaran's vertices' coordinates in its body frame (origin midway between the keels, at keel
/// level) \[m\].
struct CatamaranFrame {
    /// Half the beam: the outer faces at `x = ±half`.
    half: Real,
    /// The side hulls' inner faces at `x = ±inner`.
    inner: Real,
    /// The keels at `x = ±keel`, `y = 0`.
    keel: Real,
    /// Height of the side hulls' V bottoms at their faces.
    rise: Real,
    /// Height of the wet deck at the inner faces.
    deck: Real,
    /// Height of the wet deck at the centre (`deck` when it is flat).
    apex: Real,
    /// Height of the top.
    top: Real,
}

impl CatamaranFrame {
    fn of(c: &CatamaranSpec) -> Self {
        let half = 0.5 * c.beam;
        let inner = half - c.hull_width;
        let deck = c.hull_depth;
        Self {
            half,
            inner,
            keel: half - 0.5 * c.hull_width,
            rise: 0.5 * c.hull_width * c.hull_deadrise_deg.to_radians().tan(),
            deck,
            apex: deck + inner * c.deck_deadrise_deg.to_radians().tan(),
            top: c.hull_depth + c.deck_height,
        }
    }
}

/// A catamaran's outline in its body frame, from the keel of the port hull round \[m\].
fn catamaran_outline(c: &CatamaranSpec) -> Vec<Vec2> {
    let CatamaranFrame {
        half,
        inner,
        keel,
        rise,
        deck,
        apex,
        top,
    } = CatamaranFrame::of(c);
    let mut pts = vec![
        Vec2::new(-keel, 0.0),
        Vec2::new(-inner, rise),
        Vec2::new(-inner, deck),
    ];
    if apex > deck {
        pts.push(Vec2::new(0.0, apex));
    }
    pts.extend([
        Vec2::new(inner, deck),
        Vec2::new(inner, rise),
        Vec2::new(keel, 0.0),
        Vec2::new(half, rise),
        Vec2::new(half, top),
        Vec2::new(-half, top),
        Vec2::new(-half, rise),
    ]);
    pts
}

/// The air pocket of a catamaran in its body frame: between the inner faces of the side hulls
/// (`|x| < half_width`) and below the wet deck, however deep: air pushed down below the keels' line
/// is still enclosed until it passes under a keel, which takes it outside the inner faces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pocket {
    /// Half the clear width between the side hulls' inner faces \[m\].
    pub half_width: Real,
    /// Height of the wet deck above the keels at the inner faces \[m\].
    pub deck: Real,
    /// Height of the wet deck above the keels at the centre (`deck` when it is flat) \[m\].
    pub apex: Real,
    /// The keels lie at `(±keel, 0)` \[m\].
    pub keel: Real,
}

impl Pocket {
    /// The pocket of a catamaran body; `None` for any other shape.
    pub fn of(spec: &BodySpec) -> Option<Self> {
        let BodyShape::Catamaran(c) = &spec.shape else {
            return None;
        };
        let f = CatamaranFrame::of(c);
        Some(Self {
            half_width: f.inner,
            deck: f.deck,
            apex: f.apex,
            keel: f.keel,
        })
    }

    /// Height of the wet deck's underside above the keels at body-frame `x` \[m\] (`|x| ≤ half_width`).
    pub fn deck_at(&self, x: Real) -> Real {
        self.deck + (self.apex - self.deck) * (1.0 - x.abs() / self.half_width).max(0.0)
    }

    /// Whether a body-frame point \[m\] lies in the pocket.
    pub fn contains(&self, q: Vec2) -> bool {
        q.x.abs() < self.half_width && q.y < self.deck_at(q.x)
    }

    /// The two keels in the body frame \[m\].
    pub fn keels(&self) -> [Vec2; 2] {
        [Vec2::new(-self.keel, 0.0), Vec2::new(self.keel, 0.0)]
    }
}

/// A body's centre of mass in its body frame \[m\]: `center_of_mass` if given, else the centroid of
/// its outline.
pub fn center_of_mass(spec: &BodySpec) -> Vec2 {
    spec.center_of_mass
        .map_or_else(|| Outline::of(spec).mass_properties().1, v)
}

/// A body's pose: its centre of mass in the world and its angle (the `x, y, theta` of `bodies.csv`),
/// with the centre of mass in the body frame, to carry points between the world and the body frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyFrame {
    /// Centre of mass in the body frame \[m\].
    pub com_body: Vec2,
    /// Centre of mass in the world \[m\].
    pub com_world: Vec2,
    /// Angle, counter-clockwise \[rad\].
    pub angle: Real,
}

impl BodyFrame {
    /// The frame of body `spec` with its centre of mass at `com_world` \[m\] and angle `angle` \[rad\].
    pub fn new(spec: &BodySpec, com_world: Vec2, angle: Real) -> Self {
        Self {
            com_body: center_of_mass(spec),
            com_world,
            angle,
        }
    }

    /// A world point \[m\] in the body frame \[m\].
    pub fn to_body(&self, p: Vec2) -> Vec2 {
        Vec2::from_angle(-self.angle).rotate(p - self.com_world) + self.com_body
    }

    /// A body-frame point \[m\] in the world \[m\].
    pub fn to_world(&self, q: Vec2) -> Vec2 {
        self.com_world + Vec2::from_angle(self.angle).rotate(q - self.com_body)
    }
}

impl Outline {
    /// The outline of a body (counter-clockwise). Assumes a validated spec.
    pub fn of(spec: &BodySpec) -> Self {
        Self::of_shape(&spec.shape)
    }

    /// The outline of a 2D body shape (counter-clockwise). Assumes a validated shape.
    pub fn of_shape(shape: &BodyShape) -> Self {
        let poly = |pts: Vec<Vec2>| {
            let mut pts = pts;
            if pts.len() > 1 && pts.first() == pts.last() {
                pts.pop();
            }
            if signed_area(&pts) < 0.0 {
                pts.reverse();
            }
            Outline::Polygon(pts)
        };
        match shape {
            BodyShape::Circle(c) => Outline::Circle(c.radius),
            BodyShape::Rectangle(r) => {
                let (w, h) = (0.5 * r.width, 0.5 * r.height);
                poly(vec![
                    Vec2::new(-w, -h),
                    Vec2::new(w, -h),
                    Vec2::new(w, h),
                    Vec2::new(-w, h),
                ])
            }
            BodyShape::Wedge(w) => {
                let half = 0.5 * w.breadth;
                let chine = half * w.deadrise_deg.to_radians().tan();
                let mut pts = vec![Vec2::ZERO, Vec2::new(half, chine)];
                if w.height > chine {
                    pts.push(Vec2::new(half, w.height));
                    pts.push(Vec2::new(-half, w.height));
                }
                pts.push(Vec2::new(-half, chine));
                poly(pts)
            }
            BodyShape::Catamaran(c) => poly(catamaran_outline(c)),
            BodyShape::Polygon(p) => poly(p.iter().map(|&p| v(p)).collect()),
            // A 3D shape has no outline: `validate/dimension.rs` refuses it in a 2D case, and a 3D
            // body is built from its solid (`build/bodies3.rs`).
            BodyShape::Box(_)
            | BodyShape::Sphere(_)
            | BodyShape::Cylinder(_)
            | BodyShape::Cone(_)
            | BodyShape::Mesh(_)
            | BodyShape::Extrude(_) => Outline::Circle(0.0),
        }
    }

    /// Area \[m²\], centroid \[m\] and polar moment of area about the centroid \[m⁴\].
    pub fn mass_properties(&self) -> (Real, Vec2, Real) {
        match self {
            Outline::Circle(r) => {
                let a = PI * r * r;
                (a, Vec2::ZERO, 0.5 * a * r * r)
            }
            Outline::Polygon(p) => airwater_core::bodies::polygon_mass_properties(p),
        }
    }

    /// Whether a body-frame point is inside.
    pub fn contains(&self, p: Vec2) -> bool {
        match self {
            Outline::Circle(r) => p.length_squared() <= r * r,
            Outline::Polygon(pts) => {
                let mut inside = false;
                let n = pts.len();
                for i in 0..n {
                    let (a, b) = (pts[i], pts[(i + 1) % n]);
                    if (a.y > p.y) != (b.y > p.y) {
                        let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
                        if p.x < x {
                            inside = !inside;
                        }
                    }
                }
                inside
            }
        }
    }

    /// Distance from a body-frame point to the outline \[m\].
    pub fn distance(&self, p: Vec2) -> Real {
        match self {
            Outline::Circle(r) => (p.length() - r).abs(),
            Outline::Polygon(pts) => (0..pts.len())
                .map(|i| distance_to_segment(p, pts[i], pts[(i + 1) % pts.len()]))
                .fold(Real::INFINITY, Real::min),
        }
    }

    /// The point of the outline nearest to a body-frame point \[m\].
    pub fn closest_point(&self, p: Vec2) -> Vec2 {
        match self {
            Outline::Circle(r) => p.normalize_or(Vec2::X) * *r,
            Outline::Polygon(pts) => {
                let n = pts.len();
                let mut best = (Real::INFINITY, p);
                for i in 0..n {
                    let (a, b) = (pts[i], pts[(i + 1) % n]);
                    let ab = b - a;
                    let t = if ab.length_squared() > 0.0 {
                        ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                    let q = a + ab * t;
                    let d = (p - q).length_squared();
                    if d < best.0 {
                        best = (d, q);
                    }
                }
                best.1
            }
        }
    }

    /// The outline's segments (a circle as a polygon of segments about `dx/4` long) \[m\].
    pub fn segments(&self, dx: Real) -> Vec<(Vec2, Vec2)> {
        let pts = match self {
            Outline::Polygon(p) => p.clone(),
            Outline::Circle(r) => {
                let n = ((2.0 * PI * r / (0.25 * dx)).ceil() as usize).max(16);
                (0..n)
                    .map(|i| Vec2::from_angle(2.0 * PI * i as Real / n as Real) * *r)
                    .collect()
            }
        };
        (0..pts.len())
            .map(|i| (pts[i], pts[(i + 1) % pts.len()]))
            .collect()
    }

    /// The band of boundary particles `(offset, outward normal, watch)` in the body frame (see the
    /// module doc).
    pub fn band(&self, dx: Real) -> Vec<(Vec2, Vec2, bool)> {
        let layers = WALL_DEPTH.round() as usize;
        let mut out = Vec::new();
        match self {
            Outline::Circle(r) => {
                for j in 0..layers {
                    let rj = r - (j as Real + 0.5) * dx;
                    if rj <= 0.0 {
                        if rj > -0.5 * dx {
                            out.push((Vec2::ZERO, Vec2::X, j == 0));
                        }
                        break;
                    }
                    let n = ((2.0 * PI * rj / dx).round() as usize).max(1);
                    for i in 0..n {
                        let u = Vec2::from_angle(2.0 * PI * (i as Real + 0.5) / n as Real);
                        out.push((u * rj, u, j == 0));
                    }
                }
            }
            Outline::Polygon(pts) => {
                let n = pts.len();
                let edge = |i: usize| (pts[i], pts[(i + 1) % n]);
                // Layer by layer, so that the first layer's particles win over deeper ones.
                for j in 0..layers {
                    let depth = (j as Real + 0.5) * dx;
                    for i in 0..n {
                        let (a, b) = edge(i);
                        let len = (b - a).length();
                        if len == 0.0 {
                            continue;
                        }
                        let d = (b - a) / len;
                        let inward = perp(d);
                        let m = (len / dx).round().max(1.0) as usize;
                        let ds = len / m as Real;
                        for s in 0..m {
                            let p = a + d * ((s as Real + 0.5) * ds) + inward * depth;
                            if self.contains(p) && self.distance(p) > 0.5 * dx * (1.0 - 1e-9) {
                                out.push((p, -inward, j == 0));
                            }
                        }
                    }
                    // Reflex vertices: an arc between the inward normals of the two edges.
                    for i in 0..n {
                        let (prev, next) = (edge((i + n - 1) % n), edge(i));
                        let (d0, d1) = (
                            (prev.1 - prev.0).normalize_or_zero(),
                            (next.1 - next.0).normalize_or_zero(),
                        );
                        if cross(d0, d1) >= 0.0 {
                            continue;
                        }
                        let (n0, n1) = (perp(d0), perp(d1));
                        // From n0 clockwise to n1.
                        let gap = cross(n1, n0).atan2(n0.dot(n1)).abs();
                        // depth/dx = j + ½: depth itself overflows at a huge dx (a hang of usize::MAX
                        // steps, found by the hostile-input test).
                        let k = ((j as Real + 0.5) * gap).round() as usize;
                        for s in 0..k {
                            let angle = -gap * (s as Real + 0.5) / k as Real;
                            let u = Vec2::from_angle(angle).rotate(n0);
                            let p = next.0 + u * depth;
                            if self.contains(p) && (self.distance(p) - depth).abs() < 1e-9 * dx {
                                out.push((p, -u, j == 0));
                            }
                        }
                    }
                }
            }
        }
        drop_crowded(out, 0.4 * dx)
    }
}

/// Keeps the particles in order; one closer than `min` to a particle kept before it is merged with
/// it: the kept one moves to their midpoint (at a convex corner the two layers' last particles then
/// become one on the bisector, not a doubled pair nor a hole).
fn drop_crowded(points: Vec<(Vec2, Vec2, bool)>, min: Real) -> Vec<(Vec2, Vec2, bool)> {
    let key = |p: Vec2| ((p.x / min).floor() as i64, (p.y / min).floor() as i64);
    let mut bins: std::collections::HashMap<(i64, i64), Vec<usize>> = Default::default();
    let mut kept: Vec<(Vec2, Vec2, bool)> = Vec::with_capacity(points.len());
    let mut merged = vec![false; points.len()];
    for q in points {
        let (kx, ky) = key(q.0);
        let mut near = None;
        'search: for i in -2..=2 {
            for j in -2..=2 {
                if let Some(l) = bins.get(&(kx + i, ky + j))
                    && let Some(&k) = l.iter().find(|&&k| (kept[k].0 - q.0).length() < min)
                {
                    near = Some(k);
                    break 'search;
                }
            }
        }
        match near {
            Some(k) if !merged[k] => {
                let p = &mut kept[k];
                p.0 = 0.5 * (p.0 + q.0);
                p.1 = (p.1 + q.1).normalize_or(p.1);
                p.2 &= q.2;
                merged[k] = true;
            }
            Some(_) => {}
            None => {
                bins.entry((kx, ky)).or_default().push(kept.len());
                kept.push(q);
            }
        }
    }
    kept
}

fn signed_area(pts: &[Vec2]) -> Real {
    let n = pts.len();
    (0..n)
        .map(|i| cross(pts[i], pts[(i + 1) % n]))
        .sum::<Real>()
        * 0.5
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::body::{CatamaranSpec, MotionSpec, WedgeSpec};

    /// A catamaran 0.6 m wide, hulls 0.1 m deep and wide at a 30° deadrise, its flat deck at
    /// `deck_height` \[m\].
    fn catamaran(deck_height: f64) -> BodyShape {
        BodyShape::Catamaran(CatamaranSpec {
            beam: 0.6,
            hull_depth: 0.1,
            hull_width: 0.1,
            deck_height,
            hull_deadrise_deg: 30.0,
            deck_deadrise_deg: 0.0,
        })
    }

    pub(super) fn spec() -> BodySpec {
        BodySpec {
            name: "b".into(),
            shape: BodyShape::Circle(crate::body::BodyCircle { radius: 1.0 }),
            position: [0.0, 0.0].into(),
            angle_deg: 0.0,
            mass: Some(1.0),
            density: None,
            center_of_mass: None,
            inertia: None,
            velocity: [0.0, 0.0].into(),
            angular_velocity: 0.0,
            motion: MotionSpec::default(),
        }
    }

    /// No two band particles closer than `min` dx; every point between the first and the last layer
    /// within `max` dx of a particle (on a square lattice the worst point, a cell's centre, is
    /// 0.71 dx from the nearest).
    fn check_band(o: &Outline, dx: Real, min: Real, max: Real) {
        let band = o.band(dx);
        assert!(!band.is_empty());
        for (i, a) in band.iter().enumerate() {
            assert!(o.contains(a.0), "particle {i} at {:?} outside", a.0);
            assert!(o.distance(a.0) < WALL_DEPTH * dx);
            for b in &band[i + 1..] {
                assert!((a.0 - b.0).length() > min * dx, "{:?} and {:?}", a.0, b.0);
            }
        }
        // Sample the band region on a fine grid.
        let (lo, hi) = band.iter().fold(
            (Vec2::splat(Real::INFINITY), Vec2::splat(-Real::INFINITY)),
            |(lo, hi), p| (lo.min(p.0), hi.max(p.0)),
        );
        let step = 0.1 * dx;
        let (nx, ny) = (
            ((hi.x - lo.x) / step) as usize,
            ((hi.y - lo.y) / step) as usize,
        );
        for ix in 0..=nx {
            for iy in 0..=ny {
                let p = lo + Vec2::new(ix as Real, iy as Real) * step;
                if o.contains(p) && (0.5 * dx..(WALL_DEPTH - 0.5) * dx).contains(&o.distance(p)) {
                    let d = band
                        .iter()
                        .map(|b| (b.0 - p).length())
                        .fold(Real::INFINITY, Real::min);
                    assert!(d < max * dx, "hole at {p:?}: nearest particle {d}");
                }
            }
        }
    }

    #[test]
    fn wedge_band_is_layered_without_holes_or_doubles() {
        let mut s = spec();
        s.shape = BodyShape::Wedge(WedgeSpec {
            deadrise_deg: 30.0,
            breadth: 0.5,
            height: 0.29,
        });
        let o = Outline::of(&s);
        let Outline::Polygon(p) = &o else { panic!() };
        assert_eq!(p.len(), 5);
        let (a, _, _) = o.mass_properties();
        // Rectangle 0.5 × (0.29 − 0.1443) plus the triangle 0.5 × 0.1443 / 2.
        let chine = 0.25 * (30.0_f64).to_radians().tan();
        assert!((a - (0.5 * (0.29 - chine) + 0.25 * chine)).abs() < 1e-12);
        check_band(&o, 0.01, 0.39, 0.8);
        // The first layer lies half a dx inside the outline (a merged corner particle a little deeper).
        let band = o.band(0.01);
        let first: Vec<Real> = band
            .iter()
            .filter(|b| b.2)
            .map(|b| o.distance(b.0))
            .collect();
        let exact = first.iter().filter(|&&d| (d - 0.005).abs() < 1e-9).count();
        assert!(exact + 4 >= first.len(), "{exact} of {}", first.len());
        assert!(
            first.iter().all(|&d| (0.005 - 1e-12..0.0065).contains(&d)),
            "{first:?}"
        );
    }

    #[test]
    fn catamaran_band_fills_the_reflex_corners() {
        let mut s = spec();
        s.shape = catamaran(0.08);
        let o = Outline::of(&s);
        check_band(&o, 0.01, 0.39, 0.8);
    }

    #[test]
    fn catamaran_pocket_lies_between_the_hulls_under_the_deck() {
        let mut s = spec();
        s.shape = catamaran(0.1);
        let o = Outline::of(&s);
        let p = Pocket::of(&s).unwrap();
        // 0.6/2 − 0.1 = 0.2 between the inner faces, the keels at 0.25, the deck 0.1 up.
        let got = [p.half_width, p.deck, p.apex, p.keel];
        for (g, want) in got.iter().zip([0.2, 0.1, 0.1, 0.25]) {
            assert!((g - want).abs() < 1e-15, "{p:?}");
        }
        // The keels are vertices of the outline; the pocket's corners touch it, its inside is clear.
        for k in p.keels() {
            assert!(o.distance(k) < 1e-15);
        }
        for q in [(-0.2, 0.1), (0.2, 0.1), (-0.2, 0.05), (0.2, 0.05)] {
            assert!(o.distance(Vec2::new(q.0, q.1)) < 1e-15, "{q:?}");
        }
        for q in [(0.0, 0.05), (0.19, 0.01), (-0.19, 0.099), (0.1, -0.02)] {
            let q = Vec2::new(q.0, q.1);
            assert!(p.contains(q) && !o.contains(q), "{q:?}");
        }
        for q in [
            (0.0, 0.101),
            (0.21, 0.05),
            (-0.21, 0.05),
            (-0.21, -0.02),
            (0.25, 0.0),
        ] {
            assert!(!p.contains(Vec2::new(q.0, q.1)), "{q:?}");
        }
        // A V-shaped deck, 10° each side: its underside at the centre is 0.2 tan 10° higher.
        if let BodyShape::Catamaran(c) = &mut s.shape {
            c.deck_deadrise_deg = 10.0;
        }
        let p = Pocket::of(&s).unwrap();
        let rise = 0.2 * 10f64.to_radians().tan();
        assert!((p.apex - (0.1 + rise)).abs() < 1e-15);
        assert!((p.deck_at(0.1) - (0.1 + 0.5 * rise)).abs() < 1e-15);
        let o = Outline::of(&s);
        assert!(o.distance(Vec2::new(-0.1, p.deck_at(-0.1))) < 1e-15);
        assert!(p.contains(Vec2::new(0.0, 0.1 + 0.9 * rise)));
        s.shape = BodyShape::Circle(crate::body::BodyCircle { radius: 1.0 });
        assert_eq!(Pocket::of(&s), None);
    }

    #[test]
    fn body_frame_maps_the_world_to_the_body_and_back() {
        let mut s = spec();
        s.shape = BodyShape::Rectangle(crate::body::BodyRectangle {
            width: 2.0,
            height: 1.0,
        });
        s.center_of_mass = Some([0.5, 0.0]);
        assert_eq!(center_of_mass(&s), Vec2::new(0.5, 0.0));
        // Reference point at (3, 1), turned 90°: the centre of mass is at (3, 1.5) in the world.
        let f = BodyFrame::new(&s, Vec2::new(3.0, 1.5), 0.5 * PI);
        let near = |a: Vec2, b: Vec2| (a - b).length() < 1e-15;
        assert!(near(f.to_body(Vec2::new(3.0, 1.0)), Vec2::ZERO));
        assert!(near(f.to_world(Vec2::new(1.0, 0.0)), Vec2::new(3.0, 2.0)));
        let w = Vec2::new(-0.3, 0.7);
        assert!(near(f.to_world(f.to_body(w)), w));
        s.center_of_mass = None;
        assert_eq!(center_of_mass(&s), Vec2::ZERO);
    }

    #[test]
    fn circle_band_and_mass_properties() {
        let mut s = spec();
        s.shape = BodyShape::Circle(crate::body::BodyCircle { radius: 0.1 });
        let o = Outline::of(&s);
        check_band(&o, 0.01, 0.5, 0.8);
        let (a, c, j) = o.mass_properties();
        assert!((a - PI * 0.01).abs() < 1e-15 && c == Vec2::ZERO);
        assert!((j - 0.5 * a * 0.01).abs() < 1e-15);
    }
}
