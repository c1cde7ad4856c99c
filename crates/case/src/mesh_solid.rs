//! A closed triangle mesh as a 3D solid ([`Solid::Mesh`](crate::solids::Solid::Mesh)): whether a
//! point is inside, its depth, the nearest point of the surface and the outward normal there, and
//! the nearest surface point of a point outside — what a body's band and the fluid's setback need
//! of a solid.
//!
//! The triangles are binned twice over a grid of cubic cells (about one triangle a cell, at most 64
//! along the longest side), each triangle in every cell its bounding box overlaps:
//!
//! - **nearest point**: the cells are searched in rings outwards from the point's cell, each
//!   triangle's nearest point by its Voronoi regions, until the nearest found is nearer than any
//!   cell not yet searched can hold (the distance from the point to the searched block's faces);
//!   a search limited to a reach stops once that distance passes the reach.
//! - **inside**: the parity of the crossings, on the side of smaller x, of the line through the
//!   point along x, over the triangles of the point's row of cells (binned by their extent in y and
//!   z). The line is nudged by a fraction of the mesh's size far below any lattice spacing, so that
//!   it misses edges and vertices; a point within [`ON_SURFACE`] of the mesh's size of the surface
//!   counts as inside, as a point on a primitive's surface does, so that no point the setback would
//!   move lies on the surface.
//!
//! The outward normal at the nearest point of an inside point is the face's normal where that point
//! lies inside a face (as it always does for a convex mesh) or the point is on the surface, else
//! the unit vector from the point to it (the gradient of the distance, at an edge or a corner). The mass
//! properties are the mesh's exact polyhedral ones ([`Mesh::mass_properties`]), computed in the
//! body frame and carried along when the solid is moved.

use crate::mesh::{MassProperties, Mesh, closest_on_triangle, row_crossing};
use glam::{DVec3, IVec3};
use std::fmt;

/// A point this fraction of the mesh's size (the diagonal of its bounding box) from the surface
/// counts as inside; the inside test's line is nudged by a tenth of it.
pub const ON_SURFACE: f64 = 1e-9;

/// The most cells along the longest side of the grid.
const MAX_CELLS_ALONG: f64 = 64.0;

/// A closed mesh with its search grid and mass properties.
#[derive(Clone)]
pub struct MeshSolid {
    mesh: Mesh,
    props: MassProperties,
    lo: DVec3,
    hi: DVec3,
    /// The side of a cell \[m\].
    cell: f64,
    /// Cells along each axis.
    n: IVec3,
    /// The triangles overlapping each cell, x fastest.
    cells: Vec<Vec<u32>>,
    /// The triangles overlapping each row of cells along x (by their extent in y and z), y fastest.
    rows: Vec<Vec<u32>>,
    /// [`ON_SURFACE`] times the mesh's size \[m\].
    tol: f64,
}

impl MeshSolid {
    /// The solid of a checked mesh ([`Mesh::new`] or [`Mesh::read`]).
    pub fn new(mesh: Mesh) -> MeshSolid {
        let props = mesh.mass_properties();
        MeshSolid::with_properties(mesh, props)
    }

    fn with_properties(mesh: Mesh, props: MassProperties) -> MeshSolid {
        let (lo, hi) = mesh.bounds();
        let extent = hi - lo;
        let count = mesh.triangles.len() as f64;
        let cell = (extent.element_product() / count)
            .cbrt()
            .max(extent.max_element() / MAX_CELLS_ALONG);
        let n = (extent / cell).ceil().as_ivec3().max(IVec3::ONE);
        let mut solid = MeshSolid {
            mesh,
            props,
            lo,
            hi,
            cell,
            n,
            cells: vec![Vec::new(); (n.x * n.y * n.z) as usize],
            rows: vec![Vec::new(); (n.y * n.z) as usize],
            tol: ON_SURFACE * extent.length(),
        };
        for t in 0..solid.mesh.triangles.len() {
            let [a, b, c] = solid.mesh.corners(t);
            let (i0, i1) = (solid.index(a.min(b).min(c)), solid.index(a.max(b).max(c)));
            for k in i0.z..=i1.z {
                for j in i0.y..=i1.y {
                    solid.rows[(k * n.y + j) as usize].push(t as u32);
                    for i in i0.x..=i1.x {
                        solid.cells[((k * n.y + j) * n.x + i) as usize].push(t as u32);
                    }
                }
            }
        }
        solid
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// Volume, centroid and inertia tensor about the centroid per unit density.
    pub fn mass_properties(&self) -> MassProperties {
        self.props
    }

    /// The axis-aligned bounding box `(min, max)` \[m\].
    pub fn bounds(&self) -> (DVec3, DVec3) {
        (self.lo, self.hi)
    }

    /// The solid moved by `d` \[m\] (its mass properties carried along, not computed again).
    pub fn translated(&self, d: DVec3) -> MeshSolid {
        let mesh = Mesh {
            vertices: self.mesh.vertices.iter().map(|&v| v + d).collect(),
            triangles: self.mesh.triangles.clone(),
        };
        let props = MassProperties {
            centroid: self.props.centroid + d,
            ..self.props
        };
        MeshSolid::with_properties(mesh, props)
    }

    /// Whether `p` lies inside the solid or on its surface (see the module doc).
    pub fn contains(&self, p: DVec3) -> bool {
        if (p - self.hi).max(self.lo - p).max_element() > self.tol {
            return false;
        }
        let q = p + DVec3::new(0.0, 0.123_456_7, 0.234_567_8) * self.tol;
        let row = self.index(q);
        let crossings = self.rows[(row.z * self.n.y + row.y) as usize]
            .iter()
            .filter(|&&t| {
                row_crossing(self.mesh.corners(t as usize), q.y, q.z).is_some_and(|x| x < q.x)
            })
            .count();
        crossings % 2 == 1 || self.nearest(p, self.tol).is_some()
    }

    /// The distance from `p` to the surface when `p` is inside (or on it) and nearer than `reach`
    /// to it, else `None` \[m\].
    pub fn depth_within(&self, p: DVec3, reach: f64) -> Option<f64> {
        if !self.contains(p) {
            return None;
        }
        self.nearest(p, reach).map(|(q, _)| (q - p).length())
    }

    /// For a point inside (or on) the solid: the nearest point of its surface and the outward unit
    /// normal there.
    pub fn nearest_surface(&self, p: DVec3) -> (DVec3, DVec3) {
        let Some((q, t)) = self.nearest(p, f64::INFINITY) else {
            return (p, DVec3::Z);
        };
        let [a, b, c] = self.mesh.corners(t);
        let face = (b - a).cross(c - a).normalize();
        // The face's own normal where the nearest point lies inside it (or `p` on the surface).
        let normal = match (q - p).try_normalize() {
            Some(n) if (q - p).length() > self.tol && n.dot(face) < 1.0 - 1e-9 => n,
            _ => face,
        };
        (q, normal)
    }

    /// The nearest point of the surface to `p` when it is nearer than `reach` \[m\].
    pub fn nearest_point(&self, p: DVec3, reach: f64) -> Option<DVec3> {
        self.nearest(p, reach).map(|(q, _)| q)
    }

    /// The cell holding `p`, clamped to the grid.
    fn index(&self, p: DVec3) -> IVec3 {
        ((p - self.lo) / self.cell)
            .floor()
            .as_ivec3()
            .clamp(IVec3::ZERO, self.n - IVec3::ONE)
    }

    /// The nearest point of the surface to `p` nearer than `reach`, and its triangle (see the
    /// module doc).
    fn nearest(&self, p: DVec3, reach: f64) -> Option<(DVec3, usize)> {
        if (self.lo - p).max(p - self.hi).max(DVec3::ZERO).length() >= reach {
            return None;
        }
        let c = self.index(p);
        let last = c.max(self.n - IVec3::ONE - c).max_element();
        let mut best: Option<(f64, DVec3, usize)> = None;
        for r in 0..=last {
            let (a, b) = ((c - r).max(IVec3::ZERO), (c + r).min(self.n - IVec3::ONE));
            for k in a.z..=b.z {
                for j in a.y..=b.y {
                    for i in a.x..=b.x {
                        if (IVec3::new(i, j, k) - c).abs().max_element() != r {
                            continue;
                        }
                        let cell = ((k * self.n.y + j) * self.n.x + i) as usize;
                        for &t in &self.cells[cell] {
                            let q = closest_on_triangle(p, self.mesh.corners(t as usize));
                            let d = (q - p).length();
                            if d < best.map_or(reach, |b| b.0) {
                                best = Some((d, q, t as usize));
                            }
                        }
                    }
                }
            }
            // Nothing unsearched is nearer than the faces of the block of cells searched.
            let from = self.lo + (c - r).as_dvec3() * self.cell;
            let to = self.lo + (c + r + IVec3::ONE).as_dvec3() * self.cell;
            if (p - from).min(to - p).min_element() >= best.map_or(reach, |b| b.0) {
                break;
            }
        }
        best.map(|(_, q, t)| (q, t))
    }
}

impl PartialEq for MeshSolid {
    fn eq(&self, other: &Self) -> bool {
        self.mesh == other.mesh
    }
}

impl fmt::Debug for MeshSolid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "MeshSolid {{ triangles: {}, bounds: {:?}–{:?} }}",
            self.mesh.triangles.len(),
            self.lo,
            self.hi
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample::{cuboid, icosphere};
    use crate::solids::Solid;

    /// `mesh` answers as `solid` at points scattered through and around it: the same inside test,
    /// depth and nearest points within `facets` (how far the mesh's faces may lie inside the
    /// solid's surface), where the point is farther than that from the surface; the nearest surface
    /// point and normal of points less than a quarter of the solid's smallest extent deep within
    /// `facets + slant × depth` and `slant` (the angle between a face and the surface it stands
    /// for).
    fn compare(mesh: &MeshSolid, solid: &Solid, facets: f64, slant: f64) {
        let (a, b) = solid.bounds();
        let shallow = 0.25 * (b - a).min_element();
        let mut checked = 0;
        for n in 0..4000 {
            // A low-discrepancy scatter over the bounding box grown by a fifth each way.
            let u = DVec3::new(0.618_034, 0.754_878, 0.569_840) * n as f64;
            let p = a - 0.2 * (b - a) + 1.4 * (b - a) * (u - u.floor());
            let depth = solid.depth(p);
            let off = solid.nearest_from_outside(p, f64::INFINITY);
            let margin = depth.or(off.map(|q| (q - p).length())).unwrap();
            if margin <= facets {
                continue;
            }
            assert_eq!(mesh.contains(p), depth.is_some(), "{p}");
            let slack = 2.0 * facets + 1e-12;
            if let Some(d) = depth {
                assert!(mesh.depth_within(p, d + slack).is_some(), "{p}");
                assert_eq!(mesh.depth_within(p, d - slack), None, "{p}");
                if d < shallow {
                    let ((q, normal), (qs, ns)) =
                        (mesh.nearest_surface(p), solid.nearest_surface(p));
                    assert!((q - qs).length() <= slack + slant * d, "{p}: {q} vs {qs}");
                    assert!(
                        (normal - ns).length() <= slant + 1e-12,
                        "{p}: {normal} vs {ns}"
                    );
                    checked += 1;
                }
            }
            if let Some(q) = off {
                let reach = (q - p).length();
                let got = mesh.nearest_point(p, reach + slack);
                assert!(
                    got.is_some_and(|g| (g - q).length() <= slack + slant * reach),
                    "{p}"
                );
                assert_eq!(mesh.nearest_point(p, reach - slack), None, "{p}");
            }
        }
        assert!(checked > 200, "{checked} shallow points inside");
    }

    /// A mesh box answers as the closed-form box to round-off; a 5,120-face mesh sphere as the
    /// sphere within its faceting (its faces at most 0.114 % of R inside the sphere, their normals
    /// within 0.048 rad of the radius at their corners).
    #[test]
    fn a_mesh_answers_as_the_closed_form_solid() {
        let (lo, hi) = (DVec3::new(0.1, -0.2, 0.0), DVec3::new(0.4, 0.0, 0.1));
        let (v, t) = cuboid(lo, hi);
        let mesh = MeshSolid::new(Mesh::new(v, t).unwrap());
        compare(&mesh, &Solid::Box { min: lo, max: hi }, 0.0, 1e-12);
        let (c, r) = (DVec3::new(0.0, 0.1, 0.2), 0.15);
        let (v, t) = icosphere(c, r, 4);
        let mesh = MeshSolid::new(Mesh::new(v, t).unwrap());
        let sphere = Solid::Sphere {
            center: c,
            radius: r,
        };
        compare(&mesh, &sphere, 1.2e-3 * r, 0.1);
    }

    /// A point on a face, an edge or a corner of a mesh box counts as inside (as on a primitive),
    /// with its face's outward normal; the moved box answers as the box at its new place, its
    /// volume and inertia unchanged and its centroid moved.
    #[test]
    fn points_on_the_surface_are_inside_and_a_moved_mesh_moves_its_centroid() {
        let (v, t) = cuboid(DVec3::ZERO, DVec3::ONE);
        let mesh = MeshSolid::new(Mesh::new(v, t).unwrap());
        for p in [
            DVec3::new(0.5, 0.5, 1.0),
            DVec3::new(0.5, 1.0, 1.0),
            DVec3::ONE,
        ] {
            assert!(mesh.contains(p), "{p}");
            assert_eq!(
                Solid::Mesh(mesh.clone().into()).nearest_from_outside(p, 1.0),
                None
            );
        }
        let (q, n) = mesh.nearest_surface(DVec3::new(0.3, 0.4, 1.0));
        assert!((q - DVec3::new(0.3, 0.4, 1.0)).length() < 1e-15 && n == DVec3::Z);
        let d = DVec3::new(2.0, -1.0, 0.5);
        let moved = mesh.translated(d);
        let (m0, m1) = (mesh.mass_properties(), moved.mass_properties());
        assert_eq!((m0.volume, m0.inertia), (m1.volume, m1.inertia));
        assert!((m1.centroid - DVec3::splat(0.5) - d).length() < 1e-15);
        assert!(moved.contains(d + DVec3::splat(0.99)) && !moved.contains(DVec3::splat(0.5)));
    }
}
