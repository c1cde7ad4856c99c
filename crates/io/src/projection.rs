//! How a snapshot's particles become a flat picture: in 2D the x–y plane as it is; in 3D a
//! **slice** (the particles within a half width — the case's `dx` — of a plane normal to an axis)
//! or an orthographic **view along an axis** (every fluid and body particle, walls left out since
//! a closed box's near face would hide the inside, drawn far to near).
//!
//! The picture's axes are the two the projection keeps, in order (x right and z up for a slice or
//! view along y, y and z for x, x and y for z), seen from the side that makes them right-handed:
//! from −y along y, from +x along x, from +z along z (from above, with z up).

use crate::snapshot_read::{Kind, Snapshot};
use glam::{DVec2, DVec3};
use std::fmt;
use std::str::FromStr;

/// A coordinate axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// x.
    X,
    /// y.
    Y,
    /// z.
    Z,
}

impl Axis {
    /// The index of the axis (x 0, y 1, z 2).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The two axes a picture across this one shows, right then up.
    pub fn picture_axes(self) -> (usize, usize) {
        match self {
            Axis::X => (1, 2),
            Axis::Y => (0, 2),
            Axis::Z => (0, 1),
        }
    }

    /// +1 where a larger coordinate is nearer the viewer, −1 where smaller is (see the module doc).
    fn towards_viewer(self) -> f64 {
        match self {
            Axis::Y => -1.0,
            Axis::X | Axis::Z => 1.0,
        }
    }
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(["x", "y", "z"][self.index()])
    }
}

impl FromStr for Axis {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "x" => Ok(Axis::X),
            "y" => Ok(Axis::Y),
            "z" => Ok(Axis::Z),
            _ => Err(format!("unknown axis {s:?} (expected x, y or z)")),
        }
    }
}

/// What part of a 3D run a picture shows, as asked for (the default: the slice through the
/// middle of the domain normal to y).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Section {
    /// The mid-domain slice normal to y in 3D; the plane itself in 2D.
    #[default]
    Default,
    /// The particles within `dx` of the plane `axis = at` \[m\].
    Slice {
        /// The plane's normal.
        axis: Axis,
        /// Its coordinate \[m\].
        at: f64,
    },
    /// Every fluid and body particle seen along `axis`.
    Along(Axis),
}

/// The projection a snapshot reader applies (see the module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Projection {
    /// x and y as they are (2D, or a 3D snapshot seen from above without depth order).
    #[default]
    Plane,
    /// The particles within `half_width` \[m\] of the plane `axis = at`.
    Slice {
        /// The plane's normal.
        axis: Axis,
        /// Its coordinate \[m\].
        at: f64,
        /// The half width of the slab \[m\].
        half_width: f64,
    },
    /// The fluid and body particles seen along the axis, far to near.
    Along(Axis),
}

impl Projection {
    /// The axis the picture drops, `None` for the plane.
    pub fn dropped(&self) -> Option<Axis> {
        match *self {
            Projection::Plane => None,
            Projection::Slice { axis, .. } | Projection::Along(axis) => Some(axis),
        }
    }

    /// The indices of the two axes the picture shows, right then up.
    pub fn picture_axes(&self) -> (usize, usize) {
        self.dropped().map_or((0, 1), Axis::picture_axes)
    }

    /// The point `p` on the picture's axes.
    pub fn flat(&self, p: DVec3) -> DVec2 {
        let (u, v) = self.picture_axes();
        DVec2::new(p[u], p[v])
    }

    /// What the picture shows, for its title (`None` for the plane).
    pub fn describe(&self) -> Option<String> {
        match *self {
            Projection::Plane => None,
            Projection::Slice { axis, at, .. } => Some(format!("slice {axis} = {at:.3} m")),
            Projection::Along(axis) => Some(format!("view along {axis}")),
        }
    }

    /// Fills `snap.pos`, `snap.vel` and `snap.vel_out` from the file's `points` and `velocities`
    /// (empty: at rest), and keeps, in drawing order, the particles the projection shows: every
    /// other per-particle array of `snap` (already of `points.len()`) is reordered alike. `order`
    /// is scratch.
    pub fn apply(
        &self,
        points: &[DVec3],
        velocities: &[DVec3],
        snap: &mut Snapshot,
        order: &mut Vec<u32>,
    ) {
        let n = points.len();
        order.clear();
        match *self {
            Projection::Plane => order.extend(0..n as u32),
            Projection::Slice {
                axis,
                at,
                half_width,
            } => {
                let w = axis.index();
                order.extend(
                    (0..n as u32).filter(|&i| (points[i as usize][w] - at).abs() <= half_width),
                );
            }
            Projection::Along(axis) => {
                let (w, s) = (axis.index(), axis.towards_viewer());
                order.extend((0..n as u32).filter(|&i| snap.kind[i as usize] != Kind::Wall));
                order.sort_unstable_by(|&a, &b| {
                    (s * points[a as usize][w])
                        .total_cmp(&(s * points[b as usize][w]))
                        .then(a.cmp(&b))
                });
            }
        }
        snap.depth_sorted = matches!(self, Projection::Along(_));
        let (u, v) = self.picture_axes();
        let w = 3 - u - v;
        let vel = |i: usize| velocities.get(i).copied().unwrap_or(DVec3::ZERO);
        snap.pos.clear();
        snap.vel.clear();
        snap.vel_out.clear();
        for &i in order.iter() {
            let (p, q) = (points[i as usize], vel(i as usize));
            snap.pos.push(DVec2::new(p[u], p[v]));
            snap.vel.push(DVec2::new(q[u], q[v]));
            snap.vel_out.push(q[w]);
        }
        if *self != Projection::Plane {
            gather(&mut snap.rho, order);
            gather(&mut snap.p, order);
            gather(&mut snap.mass, order);
            gather(&mut snap.fluid, order);
            gather(&mut snap.kind, order);
            gather(&mut snap.body, order);
        }
    }
}

/// `v` reduced to the entries `order` names, in that order.
fn gather<T: Copy>(v: &mut Vec<T>, order: &[u32]) {
    let picked: Vec<T> = order.iter().map(|&i| v[i as usize]).collect();
    *v = picked;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn snapshot(points: &[DVec3], kinds: &[Kind]) -> Snapshot {
        let n = points.len();
        Snapshot {
            rho: (0..n).map(|i| i as f64).collect(),
            p: vec![0.0; n],
            mass: vec![1.0; n],
            fluid: vec![0; n],
            kind: kinds.to_vec(),
            body: vec![-1; n],
            ..Snapshot::default()
        }
    }

    /// A slice keeps exactly the particles within its half width, on the other two axes; a view
    /// leaves the walls out and orders the rest far to near; the plane keeps all, x and y.
    #[test]
    fn slices_and_views_keep_and_order_the_right_particles() {
        let points = [
            DVec3::new(0.1, 0.20, 0.3),
            DVec3::new(0.2, 0.25, 0.4),
            DVec3::new(0.3, 0.31, 0.5),
            DVec3::new(0.4, 0.10, 0.6),
        ];
        let vels = [DVec3::new(1.0, 2.0, 3.0); 4];
        let kinds = [Kind::Fluid, Kind::Wall, Kind::Fluid, Kind::Body];
        let mut order = Vec::new();

        let mut snap = snapshot(&points, &kinds);
        let slice = Projection::Slice {
            axis: Axis::Y,
            at: 0.25,
            half_width: 0.05,
        };
        slice.apply(&points, &vels, &mut snap, &mut order);
        assert_eq!(snap.rho, vec![0.0, 1.0]);
        assert_eq!(snap.pos[1], DVec2::new(0.2, 0.4));
        assert_eq!((snap.vel[0], snap.vel_out[0]), (DVec2::new(1.0, 3.0), 2.0));
        assert!(!snap.depth_sorted);

        let mut snap = snapshot(&points, &kinds);
        Projection::Along(Axis::Y).apply(&points, &vels, &mut snap, &mut order);
        // Seen from −y: the largest y first.
        assert_eq!(snap.rho, vec![2.0, 0.0, 3.0]);
        assert_eq!(snap.kind, vec![Kind::Fluid, Kind::Fluid, Kind::Body]);
        assert!(snap.depth_sorted);

        let mut snap = snapshot(&points, &kinds);
        Projection::Along(Axis::Z).apply(&points, &vels, &mut snap, &mut order);
        // Seen from above: the lowest first.
        assert_eq!(snap.rho, vec![0.0, 2.0, 3.0]);
        assert_eq!(snap.pos[2], DVec2::new(0.4, 0.10));

        let mut snap = snapshot(&points, &kinds);
        Projection::Plane.apply(&points, &[], &mut snap, &mut order);
        assert_eq!(snap.len(), 4);
        assert_eq!(snap.pos[3], DVec2::new(0.4, 0.10));
        assert_eq!(snap.vel_out, vec![0.0; 4]);
    }
}
