//! A 2D section extruded into a 3D prism, as a closed triangle mesh (ours): the section's
//! outline, counter-clockwise in its own plane `(u, v)`, stands in the x–z plane of the body frame
//! (`u` along x, `v` along z, which is up in 3D as y is in 2D) and is swept along y from
//! `−length/2` to `length/2`. Each edge of the outline makes a side of two triangles; each end cap
//! is the outline cut into triangles by ear clipping (a simple polygon of n vertices into n − 2
//! triangles, convex or not: a catamaran's section is not). The mesh is then a closed, outward
//! surface ([`Mesh::new`] checks it), whose exact polyhedral volume is the section's area times
//! the length.

use crate::mesh::Mesh;
use glam::{DVec2, DVec3};

/// The closed, outward triangle mesh of `section` (a simple polygon, counter-clockwise, without
/// the repeated first point) extruded along y over `length` \[m\], centred on y = 0.
pub fn prism(section: &[DVec2], length: f64) -> Result<Mesh, String> {
    let n = section.len();
    if n < 3 {
        return Err(format!("a section needs at least 3 points, got {n}"));
    }
    let half = 0.5 * length;
    let mut vertices = Vec::with_capacity(2 * n);
    for y in [-half, half] {
        vertices.extend(section.iter().map(|q| DVec3::new(q.x, y, q.y)));
    }
    let (bottom, top) = (0u32, n as u32);
    let mut triangles = Vec::with_capacity(4 * n);
    for k in 0..n as u32 {
        let next = (k + 1) % n as u32;
        triangles.push([bottom + k, bottom + next, top + next]);
        triangles.push([bottom + k, top + next, top + k]);
    }
    for [a, b, c] in ear_clip(section)? {
        // The caps run against the sides' edges: the end at −y reversed, the end at +y as cut.
        triangles.push([bottom + a, bottom + c, bottom + b]);
        triangles.push([top + a, top + b, top + c]);
    }
    // The sweep of (u, v) into (x, z) along +y turns the orientation: outward is the sign that
    // gives a positive volume.
    let volume: f64 = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| vertices[i as usize]);
            a.dot(b.cross(c))
        })
        .sum();
    if volume < 0.0 {
        triangles.iter_mut().for_each(|t| t.swap(1, 2));
    }
    Mesh::new(vertices, triangles)
}

/// The triangles `[a, b, c]` (counter-clockwise) that cut the simple counter-clockwise polygon
/// `p` into n − 2, by ear clipping: repeatedly cut off a convex vertex whose triangle holds no
/// other vertex.
fn ear_clip(p: &[DVec2]) -> Result<Vec<[u32; 3]>, String> {
    let cross = |o: DVec2, a: DVec2, b: DVec2| (a - o).perp_dot(b - o);
    let mut left: Vec<usize> = (0..p.len()).collect();
    let mut out = Vec::with_capacity(p.len() - 2);
    while left.len() > 3 {
        let m = left.len();
        let ear = (0..m).find(|&i| {
            let (a, b, c) = (left[(i + m - 1) % m], left[i], left[(i + 1) % m]);
            let inside = |q: DVec2| {
                cross(p[a], p[b], q) >= 0.0
                    && cross(p[b], p[c], q) >= 0.0
                    && cross(p[c], p[a], q) >= 0.0
            };
            cross(p[a], p[b], p[c]) > 0.0
                && !left
                    .iter()
                    .filter(|&&j| j != a && j != b && j != c)
                    .any(|&j| inside(p[j]))
        });
        let Some(i) = ear else {
            return Err("the section is not a simple counter-clockwise polygon".into());
        };
        out.push([left[(i + m - 1) % m], left[i], left[(i + 1) % m]].map(|k| k as u32));
        left.remove(i);
    }
    out.push([left[0], left[1], left[2]].map(|k| k as u32));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square and a non-convex section (an L) extruded: closed meshes (the checks of
    /// `Mesh::new`) whose volume is the area times the length and whose centroid is the section's.
    #[test]
    fn a_prism_has_the_sections_area_times_its_length() {
        let square = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.0, 1.0),
        ];
        let l_shape = [
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 2.0),
            DVec2::new(0.0, 2.0),
        ];
        for (section, area, centroid) in [
            (&square[..], 1.0, DVec2::new(0.5, 0.5)),
            (&l_shape[..], 3.0, DVec2::new(5.0 / 6.0, 5.0 / 6.0)),
        ] {
            let mesh = prism(section, 0.5).unwrap();
            let props = mesh.mass_properties();
            assert!(
                (props.volume - 0.5 * area).abs() < 1e-12,
                "{}",
                props.volume
            );
            let c = props.centroid;
            assert!(
                (c - DVec3::new(centroid.x, 0.0, centroid.y)).length() < 1e-12,
                "{c}"
            );
            assert_eq!(
                mesh.triangles.len(),
                2 * section.len() + 2 * (section.len() - 2)
            );
        }
        let clockwise: Vec<DVec2> = square.iter().rev().copied().collect();
        assert!(prism(&clockwise, 1.0).is_err());
    }
}
