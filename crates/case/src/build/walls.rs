//! The walls' boundary particles. With the wall pressure model a band of boundary particles on the
//! fluid lattice behind each wall line, [`WALL_DEPTH`] dx deep — for a wall along the lattice,
//! exactly the mirror image of the fluid, so a particle beside the wall sees a complete, symmetric
//! support; otherwise (or where a segment has fluid on both sides or none) one row of particles on
//! the line at spacing dx/β.

use crate::limits::WALL_DEPTH;
use crate::schema::Case;
use crate::shapes::{Shape, merge_particles, wall_particles};
use airwater_core::math::{cross, distance_to_segment, perp};
use airwater_core::particles::BoundaryParticles;
use airwater_core::{Real, Vec2};
use std::collections::{HashMap, HashSet};

fn v(p: impl AsRef<[Real]>) -> Vec2 {
    let p = p.as_ref();
    Vec2::new(p[0], p[1])
}

/// A particle `(position, normal, watch)` before it joins the boundary.
type Particle = (Vec2, Vec2, bool);

/// The walls' particles so far: the particles, the lattice cells the bands took, and the mirror
/// vector of each band particle by its position's bits.
#[derive(Default)]
struct Walls {
    particles: Vec<Particle>,
    taken: HashSet<(i64, i64)>,
    mirrors: HashMap<(u64, u64), Vec2>,
}

fn bits(p: Vec2) -> (u64, u64) {
    (p.x.to_bits(), p.y.to_bits())
}

/// The walls' boundary particles (with their mirror vectors) and every wall segment, for the
/// setback.
pub(super) fn wall_boundary(
    case: &Case,
    shapes: &[Shape],
) -> (BoundaryParticles, Vec<(Vec2, Vec2)>) {
    let dx = case.resolution.dx;
    let step = dx / case.resolution.boundary_ratio;
    let mut walls = Walls::default();
    let mut segments = Vec::new();
    let wet = |p: Vec2| shapes.iter().any(|s| s.contains(p));
    for w in &case.walls {
        let mut line: Vec<Vec2> = Vec::new();
        for p in w.polyline() {
            if line.last() != Some(&v(p)) {
                line.push(v(p));
            }
        }
        let segs: Vec<(Vec2, Vec2)> = line.windows(2).map(|s| (s[0], s[1])).collect();
        segments.extend(segs.iter().copied());
        let solid = solid_sides(&line, &segs, &wet, dx);
        if !case.physics.wall_pressure {
            merge_particles(
                &mut walls.particles,
                wall_particles(&w.polyline(), step),
                1e-6 * step,
            );
            continue;
        }
        for (k, &(a, b)) in segs.iter().enumerate() {
            if solid[k] == 0.0 {
                merge_particles(
                    &mut walls.particles,
                    wall_particles(&[[a.x, a.y], [b.x, b.y]], step),
                    1e-6 * step,
                );
            }
        }
        walls.band(&segs, &solid, v(case.domain.min), dx);
    }
    let mut boundary = BoundaryParticles::default();
    for &(p, n, watch) in &walls.particles {
        boundary.push_wall(p, n, watch);
        if let Some(&d) = walls.mirrors.get(&bits(p)) {
            boundary.set_mirror(boundary.len() - 1, d);
        }
    }
    (boundary, segments)
}

/// The solid side of each segment relative to its normal perp(b − a): +1, −1, or 0 (none).
fn solid_sides(
    line: &[Vec2],
    segs: &[(Vec2, Vec2)],
    wet: &impl Fn(Vec2) -> bool,
    dx: Real,
) -> Vec<Real> {
    let mut solid: Vec<Real> = segs
        .iter()
        .map(|&(a, b)| {
            let m = 0.5 * (a + b);
            let n = perp((b - a).normalize_or_zero()) * (0.5 * dx);
            match (wet(m + n), wet(m - n)) {
                (true, false) => -1.0,
                (false, true) => 1.0,
                _ => 0.0,
            }
        })
        .collect();
    let closed = line.len() >= 4 && line[0] == line[line.len() - 1];
    if closed {
        // A closed wall is solid on one side all round: the side its wetted segments say.
        let area: Real = segs.iter().map(|&(a, b)| cross(a, b)).sum();
        let inward = area.signum();
        if let Some(&s0) = solid.iter().find(|&&s| s != 0.0) {
            let solid_inside = s0 == inward;
            let sign = if solid_inside { inward } else { -inward };
            solid.iter_mut().for_each(|s| *s = sign);
        }
    }
    solid
}

impl Walls {
    /// The band behind the wetted segments of one wall: the lattice cells of each segment's band,
    /// visited by sampling its strip at half a dx.
    fn band(&mut self, segs: &[(Vec2, Vec2)], solid: &[Real], domain_min: Vec2, dx: Real) {
        let index = |p: Vec2| {
            let q = (p - domain_min) / dx - Vec2::splat(0.5);
            (q.x.round() as i64, q.y.round() as i64)
        };
        for (k, &(a, b)) in segs.iter().enumerate() {
            if solid[k] == 0.0 {
                continue;
            }
            let len = (b - a).length();
            let d = (b - a) / len;
            let n = perp(d);
            let (ns, no) = (
                (len / (0.5 * dx)).ceil() as i64,
                (WALL_DEPTH / 0.5).ceil() as i64,
            );
            for is in -no..=ns + no {
                for io in 0..=no {
                    let probe =
                        a + d * (is as Real * 0.5 * dx) + n * (solid[k] * io as Real * 0.5 * dx);
                    let (i, j) = index(probe);
                    if self.taken.contains(&(i, j)) {
                        continue;
                    }
                    let p = domain_min + Vec2::new(i as Real + 0.5, j as Real + 0.5) * dx;
                    self.band_point(segs, solid, (i, j), p, dx);
                }
            }
        }
    }

    /// Lattice point `p` (cell `ij`) joins the band when it lies within the band's depth on the
    /// solid side of its nearest wetted segment.
    fn band_point(
        &mut self,
        segs: &[(Vec2, Vec2)],
        solid: &[Real],
        ij: (i64, i64),
        p: Vec2,
        dx: Real,
    ) {
        let nearest = segs
            .iter()
            .enumerate()
            .filter(|&(k, _)| solid[k] != 0.0)
            .map(|(k, &(a, b))| (distance_to_segment(p, a, b), k))
            .min_by(|x, y| x.0.total_cmp(&y.0));
        let Some((dist, m)) = nearest else { return };
        let (a, b) = segs[m];
        let n = perp((b - a).normalize_or_zero());
        if dist < WALL_DEPTH * dx && solid[m] * (p - a).dot(n) > 0.0 {
            self.taken.insert(ij);
            self.particles.push((p, n, dist < dx));
            // The mirror image across the nearest point of the line (a point mirror at a convex
            // corner).
            let ab = b - a;
            let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
            self.mirrors.insert(bits(p), 2.0 * (a + ab * t - p));
        }
    }
}
