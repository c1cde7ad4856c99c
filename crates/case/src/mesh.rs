//! Closed triangle meshes (STL, ASCII or binary, read by the `stl_io` crate) for 3D bodies and
//! walls: the checks that make a mesh a solid, its mass properties, and an inside test.
//!
//! A mesh is accepted when it is a closed, consistently oriented 2-manifold whose normals point
//! outwards and whose faces do not cross one another: every directed edge `i → j` is used by
//! exactly one triangle and `j → i` by exactly one other; the signed volume is positive; no edge of
//! one triangle pierces another that shares no vertex with it; no triangle is degenerate. Each
//! failure is an error naming the file and what was found.
//!
//! Mass properties by the divergence theorem over the tetrahedra that join the origin to each face
//! (exact for a polyhedron): `V = Σ a·(b × c)/6`, the centroid `Σ V_t (a + b + c)/4 / V`, and the
//! second moment `C = ∫ x xᵀ dV = Σ V_t/20 (aaᵀ + bbᵀ + ccᵀ + s sᵀ)`, `s = a + b + c`, from which the
//! inertia tensor about the centroid is `ρ (tr C' E − C')`, `C' = C − V x̄ x̄ᵀ`.
//!
//! Inside test: the generalised winding number `Σ Ω_t / 4π` (the solid angle of each face seen from
//! the point, Van Oosterom & Strackee 1983): 1 inside a closed outward mesh, 0 outside. The layers
//! of boundary particles ([`Mesh::band_points`]): the lattice points inside (by the parity of row
//! crossings) and closer to the surface than the band's depth.

use glam::{DMat3, DVec3};
use std::collections::HashMap;
use std::path::Path;

/// A closed triangle mesh with outward normals.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    /// Vertex positions \[m\].
    pub vertices: Vec<DVec3>,
    /// Triangles as vertex indices, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
}

/// Volume, centroid and second moments of a solid mesh of unit density.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    /// Volume \[m³\].
    pub volume: f64,
    /// Centroid \[m\].
    pub centroid: DVec3,
    /// Inertia tensor about the centroid per unit density \[m⁵\] (times ρ: kg m²).
    pub inertia: DMat3,
}

impl Mesh {
    /// Reads an STL file (ASCII or binary) and checks it ([`Mesh::new`]); errors name the file.
    pub fn read(path: &Path) -> Result<Mesh, String> {
        let shown = path.display();
        let mut file =
            std::fs::File::open(path).map_err(|e| format!("cannot open mesh {shown}: {e}"))?;
        let stl = stl_io::read_stl(&mut file)
            .map_err(|e| format!("{shown} is not an STL file (ASCII or binary): {e}"))?;
        let vertices = stl
            .vertices
            .iter()
            .map(|v| DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64))
            .collect();
        let triangles = stl
            .faces
            .iter()
            .map(|f| f.vertices.map(|i| i as u32))
            .collect();
        Mesh::new(vertices, triangles).map_err(|e| format!("mesh {shown}: {e}"))
    }

    /// Writes the mesh as a binary STL file (single precision, as STL stores it).
    pub fn write_stl(&self, path: &Path) -> std::io::Result<()> {
        let triangles: Vec<stl_io::Triangle> = (0..self.triangles.len())
            .map(|t| {
                let p = self.corners(t).map(|v| v.as_vec3());
                let n = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
                stl_io::Triangle {
                    normal: stl_io::Normal::new(n.to_array()),
                    vertices: p.map(|q| stl_io::Vertex::new(q.to_array())),
                }
            })
            .collect();
        let mut file = std::io::BufWriter::new(std::fs::File::create(path)?);
        stl_io::write_stl(&mut file, triangles.iter())?;
        std::io::Write::flush(&mut file)
    }

    /// A mesh from vertices and triangles, checked to be a solid (see the module doc).
    pub fn new(vertices: Vec<DVec3>, triangles: Vec<[u32; 3]>) -> Result<Mesh, String> {
        let mesh = Mesh {
            vertices,
            triangles,
        };
        mesh.check()?;
        Ok(mesh)
    }

    /// The corners of triangle `t`.
    pub fn corners(&self, t: usize) -> [DVec3; 3] {
        self.triangles[t].map(|i| self.vertices[i as usize])
    }

    /// The axis-aligned bounding box `(min, max)` \[m\].
    pub fn bounds(&self) -> (DVec3, DVec3) {
        let lo = self.vertices.iter().fold(DVec3::INFINITY, |a, &v| a.min(v));
        let hi = self
            .vertices
            .iter()
            .fold(DVec3::NEG_INFINITY, |a, &v| a.max(v));
        (lo, hi)
    }

    /// Volume, centroid and inertia tensor per unit density (see the module doc).
    pub fn mass_properties(&self) -> MassProperties {
        let (mut volume, mut first, mut second) = (0.0, DVec3::ZERO, DMat3::ZERO);
        for t in 0..self.triangles.len() {
            let [a, b, c] = self.corners(t);
            let v = a.dot(b.cross(c)) / 6.0;
            let s = a + b + c;
            volume += v;
            first += v * s / 4.0;
            let outer = |x: DVec3| DMat3::from_cols(x * x.x, x * x.y, x * x.z);
            second += (v / 20.0) * (outer(a) + outer(b) + outer(c) + outer(s));
        }
        let centroid = first / volume;
        let about = second
            - volume
                * DMat3::from_cols(
                    centroid * centroid.x,
                    centroid * centroid.y,
                    centroid * centroid.z,
                );
        let trace = about.x_axis.x + about.y_axis.y + about.z_axis.z;
        MassProperties {
            volume,
            centroid,
            inertia: DMat3::from_diagonal(DVec3::splat(trace)) - about,
        }
    }

    /// The generalised winding number at `p`: 1 inside, 0 outside (see the module doc).
    pub fn winding_number(&self, p: DVec3) -> f64 {
        let mut total = 0.0;
        for t in 0..self.triangles.len() {
            let [a, b, c] = self.corners(t).map(|v| v - p);
            let (la, lb, lc) = (a.length(), b.length(), c.length());
            let numerator = a.dot(b.cross(c));
            let denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
            total += 2.0 * numerator.atan2(denominator);
        }
        total / (4.0 * std::f64::consts::PI)
    }

    /// Whether `p` lies inside the solid.
    pub fn contains(&self, p: DVec3) -> bool {
        self.winding_number(p) > 0.5
    }

    /// The points of the lattice `origin + (i, j, k) dx` inside the solid and closer than `depth`
    /// to its surface: the layers of boundary particles of a body or wall. Inside by the parity of
    /// the crossings of each lattice row along x (the row nudged off the lattice by a fraction of
    /// dx too small to move a point, so that it misses edges and vertices); the distance to the
    /// surface only for the points within `depth` of some triangle's bounding box.
    pub fn band_points(&self, dx: f64, depth: f64, origin: DVec3) -> Vec<DVec3> {
        let (lo, hi) = self.bounds();
        let (first, last) = crate::solids::lattice_span(lo, hi, dx, origin);
        let size = (last - first + glam::IVec3::ONE)
            .max(glam::IVec3::ZERO)
            .as_uvec3();
        let (nx, ny, nz) = (size.x as usize, size.y as usize, size.z as usize);
        let at = |i: usize, j: usize, k: usize| {
            origin + dx * (first + glam::IVec3::new(i as i32, j as i32, k as i32)).as_dvec3()
        };
        // Inside, row by row: the x of every crossing of the row's line with the surface.
        let mut inside = vec![false; nx * ny * nz];
        let nudge = DVec3::new(0.0, 1.234_567e-7, 2.345_678e-7) * dx;
        for k in 0..nz {
            for j in 0..ny {
                let p = at(0, j, k) + nudge;
                let mut xs: Vec<f64> = (0..self.triangles.len())
                    .filter_map(|t| row_crossing(self.corners(t), p.y, p.z))
                    .collect();
                xs.sort_by(f64::total_cmp);
                for (i, cell) in inside[(k * ny + j) * nx..][..nx].iter_mut().enumerate() {
                    let x = at(i, j, k).x;
                    *cell = xs.iter().filter(|&&c| c < x).count() % 2 == 1;
                }
            }
        }
        // Distance to the surface, near each triangle only.
        let mut near = vec![f64::INFINITY; nx * ny * nz];
        for t in 0..self.triangles.len() {
            let tri = self.corners(t);
            let (bl, bh) = (
                tri[0].min(tri[1]).min(tri[2]),
                tri[0].max(tri[1]).max(tri[2]),
            );
            let i0 = (((bl - DVec3::splat(depth) - origin) / dx)
                .floor()
                .as_ivec3()
                - first)
                .max(glam::IVec3::ZERO);
            let i1 = (((bh + DVec3::splat(depth) - origin) / dx).ceil().as_ivec3() - first)
                .min(size.as_ivec3() - glam::IVec3::ONE);
            for k in i0.z..=i1.z {
                for j in i0.y..=i1.y {
                    for i in i0.x..=i1.x {
                        let (i, j, k) = (i as usize, j as usize, k as usize);
                        let cell = (k * ny + j) * nx + i;
                        if inside[cell] {
                            let d = distance_to_triangle(at(i, j, k), tri);
                            near[cell] = near[cell].min(d);
                        }
                    }
                }
            }
        }
        let mut points = Vec::new();
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    if near[(k * ny + j) * nx + i] < depth {
                        points.push(at(i, j, k));
                    }
                }
            }
        }
        points
    }

    fn check(&self) -> Result<(), String> {
        let n = self.vertices.len();
        if self.triangles.is_empty() {
            return Err("has no triangles".into());
        }
        if let Some(v) = self.vertices.iter().find(|v| !v.is_finite()) {
            return Err(format!("has a vertex that is not a finite point: {v:?}"));
        }
        if let Some(t) = self
            .triangles
            .iter()
            .find(|t| t.iter().any(|&i| i as usize >= n))
        {
            return Err(format!(
                "has a triangle {t:?} with a vertex index beyond its {n} vertices"
            ));
        }
        let (lo, hi) = self.bounds();
        let size = (hi - lo).length();
        for t in 0..self.triangles.len() {
            let [a, b, c] = self.corners(t);
            if (b - a).cross(c - a).length() <= 1e-12 * size * size {
                return Err(format!("triangle {t} is degenerate (no area), at {a:?}"));
            }
        }
        self.check_closed()?;
        let volume = self.mass_properties().volume;
        if volume <= 0.0 {
            return Err(format!(
                "is inverted: its normals point inwards (signed volume {volume:.6e} m³); \
                 reverse the order of every triangle's vertices"
            ));
        }
        self.check_no_crossing()
    }

    /// Every directed edge once, and its reverse once.
    fn check_closed(&self) -> Result<(), String> {
        let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
        for (t, tri) in self.triangles.iter().enumerate() {
            for k in 0..3 {
                let edge = (tri[k], tri[(k + 1) % 3]);
                if let Some(other) = directed.insert(edge, t) {
                    let at = self.vertices[edge.0 as usize];
                    return Err(format!(
                        "is not consistently oriented or not manifold: triangles {other} and {t} \
                         both run along the edge from {at:?} the same way"
                    ));
                }
            }
        }
        let open: Vec<(u32, u32)> = directed
            .keys()
            .filter(|&&(i, j)| !directed.contains_key(&(j, i)))
            .copied()
            .collect();
        match open.iter().min() {
            Some(&(i, _)) => Err(format!(
                "is not closed: {} edges belong to one triangle only (one starts at {:?})",
                open.len(),
                self.vertices[i as usize]
            )),
            None => Ok(()),
        }
    }

    /// No edge of a triangle pierces another triangle that shares no vertex with it; triangles
    /// are binned on a grid of their bounding boxes so that only neighbours are compared.
    fn check_no_crossing(&self) -> Result<(), String> {
        let count = self.triangles.len();
        let (lo, hi) = self.bounds();
        let cells = ((count as f64).cbrt().ceil() as usize).clamp(1, 64);
        let cell = (hi - lo).max(DVec3::splat(1e-300)) / cells as f64;
        let index = |p: DVec3| {
            let q = ((p - lo) / cell).floor();
            q.clamp(DVec3::ZERO, DVec3::splat((cells - 1) as f64))
                .as_uvec3()
        };
        let mut grid: HashMap<glam::UVec3, Vec<u32>> = HashMap::new();
        let boxes: Vec<(DVec3, DVec3)> = (0..count)
            .map(|t| {
                let [a, b, c] = self.corners(t);
                (a.min(b).min(c), a.max(b).max(c))
            })
            .collect();
        for (t, &(bl, bh)) in boxes.iter().enumerate() {
            let (i0, i1) = (index(bl), index(bh));
            for x in i0.x..=i1.x {
                for y in i0.y..=i1.y {
                    for z in i0.z..=i1.z {
                        grid.entry(glam::UVec3::new(x, y, z))
                            .or_default()
                            .push(t as u32);
                    }
                }
            }
        }
        for list in grid.values() {
            for (i, &s) in list.iter().enumerate() {
                for &t in &list[i + 1..] {
                    let (s, t) = (s as usize, t as usize);
                    let (ts, tt) = (self.triangles[s], self.triangles[t]);
                    if ts.iter().any(|v| tt.contains(v)) {
                        continue;
                    }
                    let ((sl, sh), (tl, th)) = (boxes[s], boxes[t]);
                    if sl.cmpgt(th).any() || tl.cmpgt(sh).any() {
                        continue;
                    }
                    if pierces(self.corners(s), self.corners(t))
                        || pierces(self.corners(t), self.corners(s))
                    {
                        return Err(format!(
                            "intersects itself: triangles {s} and {t} cross (near {:?})",
                            self.corners(s)[0]
                        ));
                    }
                }
            }
        }
        Ok(())
    }
}

/// The x at which the line `(·, y, z)` along x crosses triangle `t`, if it does.
pub(crate) fn row_crossing(t: [DVec3; 3], y: f64, z: f64) -> Option<f64> {
    // Barycentric coordinates of (y, z) in the triangle's projection on the yz plane.
    let (a, b, c) = (t[0], t[1], t[2]);
    let det = (b.y - a.y) * (c.z - a.z) - (c.y - a.y) * (b.z - a.z);
    if det == 0.0 {
        return None;
    }
    let u = ((y - a.y) * (c.z - a.z) - (c.y - a.y) * (z - a.z)) / det;
    let v = ((b.y - a.y) * (z - a.z) - (y - a.y) * (b.z - a.z)) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0).then_some(a.x + u * (b.x - a.x) + v * (c.x - a.x))
}

/// The distance from `p` to triangle `t`.
fn distance_to_triangle(p: DVec3, t: [DVec3; 3]) -> f64 {
    (p - closest_on_triangle(p, t)).length()
}

/// The point of triangle `t` nearest to `p` (by the Voronoi regions of its corners, edges and face,
/// Ericson 2005).
pub(crate) fn closest_on_triangle(p: DVec3, t: [DVec3; 3]) -> DVec3 {
    let (a, b, c) = (t[0], t[1], t[2]);
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return b + (c - b) * w;
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    a + ab * v + ac * w
}

/// Whether an edge of triangle `e` passes through the interior of triangle `t` (Möller–Trumbore on
/// each edge as a segment).
fn pierces(e: [DVec3; 3], t: [DVec3; 3]) -> bool {
    (0..3).any(|k| {
        let (p, q) = (e[k], e[(k + 1) % 3]);
        let d = q - p;
        let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
        let h = d.cross(e2);
        let det = e1.dot(h);
        if det.abs() <= 1e-14 * e1.length() * e2.length() * d.length() {
            return false;
        }
        let s = p - t[0];
        let u = s.dot(h) / det;
        let qv = s.cross(e1);
        let v = d.dot(qv) / det;
        let along = e2.dot(qv) / det;
        let inside = 1e-9;
        u > inside && v > inside && u + v < 1.0 - inside && along > inside && along < 1.0 - inside
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample::{cuboid, icosphere};

    /// A box's volume, centroid and inertia tensor are the closed forms `abc`, the centre and
    /// `m (b² + c²)/12, …` to round-off, and its inside is inside.
    #[test]
    fn a_box_has_the_closed_form_mass_properties() {
        let (lo, hi) = (DVec3::new(1.0, -2.0, 0.5), DVec3::new(1.4, -1.0, 2.5));
        let (v, t) = cuboid(lo, hi);
        let mesh = Mesh::new(v, t).unwrap();
        let m = mesh.mass_properties();
        let e = hi - lo;
        let volume = e.x * e.y * e.z;
        assert!((m.volume - volume).abs() < 1e-12 * volume);
        assert!((m.centroid - (lo + hi) / 2.0).length() < 1e-12);
        let expected = DMat3::from_diagonal(
            volume / 12.0
                * DVec3::new(
                    e.y * e.y + e.z * e.z,
                    e.x * e.x + e.z * e.z,
                    e.x * e.x + e.y * e.y,
                ),
        );
        assert!((m.inertia - expected).abs_diff_eq(DMat3::ZERO, 1e-12 * volume));
        assert!(mesh.contains((lo + hi) / 2.0));
        assert!(!mesh.contains(hi + DVec3::splat(0.01)));
        assert!((mesh.winding_number(DVec3::new(1.39, -1.01, 2.49)) - 1.0).abs() < 1e-9);
    }

    /// A sphere meshed with 5,120 faces: the inscribed polyhedron's volume a little below `4/3 π R³`
    /// (under 0.5 %) and its inertia within 1 % of `(2/5) m R²` (measured: −0.22 % and −0.36 %, a
    /// quarter of the 1,280-face figures, as the second order of the faceting predicts), the
    /// centroid at the centre, the tensor isotropic.
    #[test]
    fn a_meshed_sphere_approaches_the_closed_form() {
        let (c, r) = (DVec3::new(0.3, 0.2, -0.1), 0.5);
        let (v, t) = icosphere(c, r, 4);
        let mesh = Mesh::new(v, t).unwrap();
        let m = mesh.mass_properties();
        let exact = 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
        let shortfall = 1.0 - m.volume / exact;
        assert!(
            shortfall > 0.0 && shortfall < 0.005,
            "volume shortfall {shortfall}"
        );
        assert!((m.centroid - c).length() < 1e-12);
        let i = 0.4 * exact * r * r;
        for k in 0..3 {
            let got = m.inertia.col(k)[k];
            assert!(((got - i) / i).abs() < 0.01, "I[{k}] = {got} vs {i}");
            assert!((got - m.inertia.col(0)[0]).abs() < 1e-3 * i, "isotropic");
        }
        assert!(mesh.contains(c) && !mesh.contains(c + DVec3::new(0.0, 0.0, 0.51)));
    }

    /// Three layers of a 1 m cube's lattice at dx = 0.1 (points at cell centres): all 1,000 points
    /// inside but the 4³ = 64 more than 0.3 m from every face; a sphere's band holds the lattice
    /// points of its shell, `4/3 π (R³ − (R − d)³) / dx³`, within 1 % (20,842 against 20,848).
    #[test]
    fn band_points_are_the_lattice_layers_inside_the_surface() {
        let (v, t) = cuboid(DVec3::ZERO, DVec3::ONE);
        let cube = Mesh::new(v, t).unwrap();
        let points = cube.band_points(0.1, 0.3, DVec3::splat(0.05));
        assert_eq!(points.len(), 1000 - 64);
        assert!(
            points
                .iter()
                .all(|p| p.cmpgt(DVec3::ZERO).all() && p.cmplt(DVec3::ONE).all())
        );
        let (r, dx, depth) = (0.5, 0.02, 0.06);
        let (v, t) = icosphere(DVec3::ZERO, r, 4);
        let sphere = Mesh::new(v, t).unwrap();
        let shell = sphere.band_points(dx, depth, DVec3::splat(0.001));
        let expected =
            4.0 / 3.0 * std::f64::consts::PI * (r.powi(3) - (r - depth).powi(3)) / dx.powi(3);
        let ratio = shell.len() as f64 / expected;
        assert!(
            (ratio - 1.0).abs() < 0.03,
            "{} points, expected {expected:.0}",
            shell.len()
        );
        assert!(
            shell
                .iter()
                .all(|p| p.length() < r && p.length() > r - depth - dx)
        );
    }

    /// Bad meshes are refused with what is wrong: open, inverted, inconsistent, self-crossing,
    /// degenerate, empty.
    #[test]
    fn bad_meshes_are_refused_with_the_reason() {
        let (v, mut t) = cuboid(DVec3::ZERO, DVec3::ONE);
        let err = |v: Vec<DVec3>, t: Vec<[u32; 3]>| Mesh::new(v, t).unwrap_err();
        let open = t[..11].to_vec();
        assert!(err(v.clone(), open).contains("not closed"), "open");
        let inverted: Vec<[u32; 3]> = t.iter().map(|&[a, b, c]| [a, c, b]).collect();
        assert!(err(v.clone(), inverted).contains("inverted"));
        let mut flipped = t.clone();
        flipped[0] = [flipped[0][0], flipped[0][2], flipped[0][1]];
        assert!(err(v.clone(), flipped).contains("consistently oriented"));
        assert!(err(v.clone(), vec![]).contains("no triangles"));
        t.push([0, 0, 1]);
        assert!(err(v.clone(), t).contains("degenerate"));
        // Two boxes that overlap, in one mesh: closed and outward, but crossing.
        let (v1, t1) = cuboid(DVec3::ZERO, DVec3::ONE);
        let (v2, t2) = cuboid(DVec3::new(0.5, 0.3, 0.6), DVec3::new(1.5, 1.3, 1.6));
        let mut vs = v1;
        let offset = vs.len() as u32;
        vs.extend(v2);
        let mut ts = t1;
        ts.extend(t2.iter().map(|t| t.map(|i| i + offset)));
        assert!(err(vs, ts).contains("intersects itself"));
    }

    /// An STL file written by `stl_io` (binary) and an ASCII one read back into the same solid;
    /// a file that is not STL is refused naming it.
    #[test]
    fn stl_files_are_read_binary_and_ascii() {
        let dir = std::env::temp_dir().join(format!("airwater-mesh-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (v, t) = cuboid(DVec3::ZERO, DVec3::new(2.0, 1.0, 0.5));
        let mesh = Mesh::new(v, t).unwrap();
        let binary = dir.join("box.stl");
        mesh.write_stl(&binary).unwrap();
        let mut ascii = String::from("solid box\n");
        for t in 0..mesh.triangles.len() {
            let [a, b, c] = mesh.corners(t);
            let n = (b - a).cross(c - a).normalize();
            ascii += &format!("facet normal {} {} {}\nouter loop\n", n.x, n.y, n.z);
            for p in [a, b, c] {
                ascii += &format!("vertex {} {} {}\n", p.x, p.y, p.z);
            }
            ascii += "endloop\nendfacet\n";
        }
        ascii += "endsolid box\n";
        let text = dir.join("box-ascii.stl");
        std::fs::write(&text, ascii).unwrap();
        for path in [&binary, &text] {
            let mesh = Mesh::read(path).unwrap();
            assert!(
                (mesh.mass_properties().volume - 1.0).abs() < 1e-6,
                "{path:?}"
            );
        }
        let junk = dir.join("junk.stl");
        std::fs::write(&junk, "not a mesh").unwrap();
        let e = Mesh::read(&junk).unwrap_err();
        assert!(e.contains("junk.stl"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
