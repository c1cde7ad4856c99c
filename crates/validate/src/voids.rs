//! Voids in the air near a body: holes the particles leave where the air expands (in tension below
//! the reference pressure). Grid points at spacing dx/2 cover the body's outline widened by
//! [`NEAR`]; a point is *void* when no particle of any kind (fluid, wall or body) lies within dx of
//! it but an air particle lies within 4 dx ([`AIR_REACH`]). Of the points within [`NEAR`] of the
//! outline and outside it, [`count_voids`] counts the void ones and the air ones (void, or whose
//! nearest particle within 4 dx is air); [`crate::analyse`] reports the largest void / air ratio
//! over a run's snapshots against [`LIMIT`] for every case with air and a body. Each particle marks
//! the points within 4 dx of it (a stamp on the grid, no search): ~200 points a particle.

use crate::check::{Check, percent};
use crate::run::{BodySeries, Run};
use airwater_case::hulls::{BodyFrame, Outline};
use airwater_core::math::{Real, Vec2};
use airwater_io::snapshot_read::{Kind, Snapshot, SnapshotReader};
use anyhow::{Result, anyhow};

/// How near the body's outline a point must lie to count \[m\].
pub const NEAR: Real = 0.1;
/// How near an air particle must lie for a point with no particle within dx to be void, in dx.
pub const AIR_REACH: Real = 4.0;
/// The most void a run may hold, as a fraction of the air near the body (any dx).
pub const LIMIT: Real = 0.002;

/// Grid points counted by [`count_voids`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct VoidCount {
    /// Points with no particle within dx but an air particle within 4 dx.
    pub void: usize,
    /// Points that are void or whose nearest particle (within 4 dx) is air.
    pub air: usize,
}

impl VoidCount {
    /// `void / air` (0 with no air).
    pub fn fraction(&self) -> Real {
        if self.air == 0 {
            0.0
        } else {
            self.void as Real / self.air as Real
        }
    }
}

/// The void and air points of the grid at spacing `dx`/2 over the box `lo`–`hi` \[m\] (points at
/// the centres of its cells) among those where `counted` holds, for `particles` (position, whether
/// it is air) of spacing `dx` \[m\].
pub fn count_voids(
    lo: Vec2,
    hi: Vec2,
    dx: Real,
    particles: &[(Vec2, bool)],
    counted: impl Fn(Vec2) -> bool,
) -> VoidCount {
    let g = 0.5 * dx;
    let (nx, ny) = (
        ((hi.x - lo.x) / g).round().max(0.0) as usize,
        ((hi.y - lo.y) / g).round().max(0.0) as usize,
    );
    let point = |i: usize, j: usize| lo + Vec2::new((i as Real + 0.5) * g, (j as Real + 0.5) * g);
    let reach = AIR_REACH * dx;
    // Per point: the squared distance to the nearest particle within reach, whether it is air, and
    // whether any air particle lies within reach.
    let mut nearest = vec![(Real::INFINITY, false, false); nx * ny];
    let range = |c: Real, n: usize| {
        let a = ((c - reach) / g - 0.5).ceil().max(0.0) as usize;
        let b = ((c + reach) / g - 0.5).floor();
        (a, if b < 0.0 { 0 } else { (b as usize + 1).min(n) })
    };
    for &(p, air) in particles {
        let (i0, i1) = range(p.x - lo.x, nx);
        let (j0, j1) = range(p.y - lo.y, ny);
        for j in j0..j1 {
            for i in i0..i1 {
                let d2 = (point(i, j) - p).length_squared();
                if d2 > reach * reach {
                    continue;
                }
                let n = &mut nearest[j * nx + i];
                if d2 < n.0 {
                    (n.0, n.1) = (d2, air);
                }
                n.2 |= air;
            }
        }
    }
    let mut count = VoidCount::default();
    for j in 0..ny {
        for i in 0..nx {
            let (d2, nearest_air, air_near) = nearest[j * nx + i];
            if !counted(point(i, j)) {
                continue;
            }
            let void = d2 > dx * dx && air_near;
            count.void += void as usize;
            count.air += (void || nearest_air) as usize;
        }
    }
    count
}

/// The check of a run with air and a body: the largest void / air fraction near its first body
/// over the snapshots, with the time of the worst; `None` for a case without air or a body, and
/// for a 3D case (the grid and the outline are 2D: on a 3D run's particles, projected onto x–y,
/// no point would ever be void).
pub(crate) fn check(run: &Run) -> Result<Option<Check>> {
    let Some(spec) = run.case.bodies.first() else {
        return Ok(None);
    };
    if run.case.dimension() == 3 {
        return Ok(None);
    }
    if !run.case.fluids.iter().any(|f| f.name == "air") {
        return Ok(None);
    }
    let (rd, air) = run.air()?;
    let s = BodySeries::of(run)?;
    let outline = Outline::of(spec);
    let (dmin, dmax) = (
        Vec2::from(run.case.domain.min.xy()),
        Vec2::from(run.case.domain.max.xy()),
    );
    let (mut reader, mut snap) = (SnapshotReader::new(), Snapshot::default());
    let (mut worst, mut at, mut snapshots) = (VoidCount::default(), f64::NAN, 0);
    let mut particles = Vec::new();
    for e in &rd.snapshots {
        reader
            .read(&e.path, e.time, &mut snap)
            .map_err(|e| anyhow!("{e}"))?;
        let pose = |y: &[f64]| {
            let end = if snap.time < s.t[0] {
                y[0]
            } else {
                y[y.len() - 1]
            };
            crate::analysis::interpolate(&s.t, y, snap.time).unwrap_or(end)
        };
        let frame = BodyFrame::new(spec, Vec2::new(pose(&s.x), pose(&s.y)), pose(&s.theta));
        // The outline's box in the world, widened by NEAR, on the domain's grid of dx/2.
        let corners = box_of(&outline, &frame);
        let g = 0.5 * run.dx;
        let snap_to = |v: Real, o: Real, f: fn(Real) -> Real| o + f((v - o) / g) * g;
        let lo = Vec2::new(
            snap_to((corners.0.x - NEAR).max(dmin.x), dmin.x, Real::floor),
            snap_to((corners.0.y - NEAR).max(dmin.y), dmin.y, Real::floor),
        );
        let hi = Vec2::new(
            snap_to((corners.1.x + NEAR).min(dmax.x), dmin.x, Real::ceil),
            snap_to((corners.1.y + NEAR).min(dmax.y), dmin.y, Real::ceil),
        );
        particles.clear();
        particles.extend((0..snap.len()).map(|i| {
            let is_air = snap.kind[i] == Kind::Fluid && snap.fluid[i] == air;
            (snap.pos[i], is_air)
        }));
        let count = count_voids(lo, hi, run.dx, &particles, |p| {
            let q = frame.to_body(p);
            !outline.contains(q) && outline.distance(q) <= NEAR
        });
        snapshots += 1;
        if snapshots == 1 || count.fraction() > worst.fraction() {
            (worst, at) = (count, snap.time);
        }
    }
    if snapshots == 0 {
        return Err(anyhow!("no snapshots in {}", run.dir.display()));
    }
    let f = worst.fraction();
    let measured = if worst.void == 0 {
        format!("0 % (no void grid point at dx/2 in {snapshots} snapshots)")
    } else {
        format!(
            "{:.2} % at {:.1} ms ({} of {} grid points at dx/2; {snapshots} snapshots)",
            100.0 * f,
            at * 1e3,
            worst.void,
            worst.air
        )
    };
    Ok(Some(run.check(
        "void in the air within 0.1 m of the body (worst snapshot)",
        measured,
        "0".into(),
        &format!("≤ {} %", percent(LIMIT)),
        f <= LIMIT,
    )))
}

/// The world box (lower and upper corner) of `outline` posed by `frame` \[m\].
fn box_of(outline: &Outline, frame: &BodyFrame) -> (Vec2, Vec2) {
    let pts: Vec<Vec2> = match outline {
        Outline::Polygon(p) => p.iter().map(|&q| frame.to_world(q)).collect(),
        Outline::Circle(r) => {
            let c = frame.to_world(Vec2::ZERO);
            vec![c - Vec2::splat(*r), c + Vec2::splat(*r)]
        }
    };
    let lo = pts.iter().copied().fold(Vec2::INFINITY, Vec2::min);
    let hi = pts.iter().copied().fold(Vec2::NEG_INFINITY, Vec2::max);
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Air on a square lattice of dx = 0.01 over the unit square (water below y = 0.3), with the
    /// particles of a 6 dx square hole [0.40, 0.46]² taken out. The points at dx/2 farther than dx
    /// from every particle are those inside the hole shrunk by dx/2 on each side: (6 dx − dx) / (dx/2)
    /// = 10 a side, 100 points, all within 4 dx of air. The air points are the 140 rows above the
    /// water's top layer (nearest particle air) of 200 points.
    #[test]
    fn a_square_hole_in_a_lattice_of_air_is_its_inner_grid_points() {
        let dx = 0.01;
        let mut particles = vec![];
        for j in 0..100 {
            for i in 0..100 {
                let p = Vec2::new(i as Real + 0.5, j as Real + 0.5) * dx;
                let hole = (0.40..0.46).contains(&p.x) && (0.40..0.46).contains(&p.y);
                if !hole {
                    particles.push((p, p.y > 0.3));
                }
            }
        }
        let (lo, hi) = (Vec2::ZERO, Vec2::ONE);
        let all = count_voids(lo, hi, dx, &particles, |_| true);
        assert_eq!(
            all,
            VoidCount {
                void: 100,
                air: 140 * 200
            }
        );
        assert!((all.fraction() - 100.0 / 28_000.0).abs() < 1e-15);
        // Half the hole (x < 0.43: 5 of its 10 columns) and half the air.
        let left = count_voids(lo, hi, dx, &particles, |p| p.x < 0.43);
        assert_eq!(
            left,
            VoidCount {
                void: 50,
                air: 140 * 86
            }
        );
        // A hole of 16 dx: its centre lies beyond 4 dx from any air, not void, and the ring is.
        let big: Vec<_> = particles
            .iter()
            .copied()
            .filter(|(p, _)| !((0.40..0.56).contains(&p.x) && (0.40..0.56).contains(&p.y)))
            .collect();
        let ring = count_voids(lo, hi, dx, &big, |_| true);
        // Void: the hole shrunk by dx/2 (30 points a side) less the points farther than 4 dx from
        // its edge particles, (0.435, 0.525)² (18 a side).
        assert_eq!(ring.void, 30 * 30 - 18 * 18, "{ring:?}");
        assert_eq!(count_voids(lo, hi, dx, &[], |_| true), VoidCount::default());
    }
}
