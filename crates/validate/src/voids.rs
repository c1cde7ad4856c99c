//! Voids in the air near a body: holes the particles leave where the air expands (in tension below
//! the reference pressure). Grid points at spacing dx/2 cover the body's outline widened by
//! [`NEAR`]; a point is *void* when no particle of any kind (fluid, wall or body) lies within dx of
//! it but an air particle lies within 4 dx ([`AIR_REACH`]). Of the points within [`NEAR`] of the
//! outline and outside it, [`count_voids`] counts the void ones and the air ones (void, or whose
//! nearest particle within 4 dx is air); [`crate::analyse`] reports the largest void / air ratio
//! over a run's snapshots against [`LIMIT`] for every case with air and a body. In 3D the outline
//! is the body's solid, moved by its displacement, and the grid a box of dx/2. Each particle marks
//! the points within 4 dx of it (a stamp on the grid, no search): ~200 points a particle in 2D,
//! ~2,100 in 3D.

use crate::check::{Check, percent};
use crate::run::{BodySeries, Run};
use airwater_case::BodySpec;
use airwater_case::hulls::{BodyFrame, Outline};
use airwater_core::math::{Real, Vec2, Vec3, Vector};
use airwater_io::series_read::SeriesTable;
use airwater_io::snapshot_read::{Kind, Snapshot, SnapshotReader};
use anyhow::{Result, anyhow, bail};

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
/// the centres of its cells; 2D or 3D) among those where `counted` holds, for `particles`
/// (position, whether it is air) of spacing `dx` \[m\].
pub fn count_voids<V: Vector>(
    lo: V,
    hi: V,
    dx: Real,
    particles: &[(V, bool)],
    counted: impl Fn(V) -> bool,
) -> VoidCount {
    let g = 0.5 * dx;
    // Points per axis (1 along an axis the dimension lacks) and the index strides.
    let n: [usize; 3] = std::array::from_fn(|c| {
        if c < V::DIM {
            ((hi.axis(c) - lo.axis(c)) / g).round().max(0.0) as usize
        } else {
            1
        }
    });
    let point = |i: [usize; 3]| V::from_axes(|c| lo.axis(c) + (i[c] as Real + 0.5) * g);
    let index = |i: [usize; 3]| (i[2] * n[1] + i[1]) * n[0] + i[0];
    let reach = AIR_REACH * dx;
    // Per point: the squared distance to the nearest particle within reach, whether it is air, and
    // whether any air particle lies within reach.
    let mut nearest = vec![(Real::INFINITY, false, false); n.iter().product()];
    let range = |p: V, c: usize| {
        if c >= V::DIM {
            return (0, 1);
        }
        let x = p.axis(c) - lo.axis(c);
        let a = ((x - reach) / g - 0.5).ceil().max(0.0) as usize;
        let b = ((x + reach) / g - 0.5).floor();
        (
            a,
            if b < 0.0 {
                0
            } else {
                (b as usize + 1).min(n[c])
            },
        )
    };
    for &(p, air) in particles {
        let r: [(usize, usize); 3] = std::array::from_fn(|c| range(p, c));
        for k in r[2].0..r[2].1 {
            for j in r[1].0..r[1].1 {
                for i in r[0].0..r[0].1 {
                    let d2 = (point([i, j, k]) - p).length_squared();
                    if d2 > reach * reach {
                        continue;
                    }
                    let e = &mut nearest[index([i, j, k])];
                    if d2 < e.0 {
                        (e.0, e.1) = (d2, air);
                    }
                    e.2 |= air;
                }
            }
        }
    }
    let mut count = VoidCount::default();
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                let (d2, nearest_air, air_near) = nearest[index([i, j, k])];
                if !counted(point([i, j, k])) {
                    continue;
                }
                let void = d2 > dx * dx && air_near;
                count.void += void as usize;
                count.air += (void || nearest_air) as usize;
            }
        }
    }
    count
}

/// The check of a run with air and a body: the largest void / air fraction near its first body
/// over the snapshots, with the time of the worst; `None` for a case without air or a body. In 3D
/// the body's solid is moved by its displacement in `bodies.csv` (a rotating 3D body is refused).
pub(crate) fn check(run: &Run) -> Result<Option<Check>> {
    let Some(spec) = run.case.bodies.first() else {
        return Ok(None);
    };
    if !run.case.fluids.iter().any(|f| f.name == "air") {
        return Ok(None);
    }
    let (rd, air) = run.air()?;
    let (mut reader, mut snap) = (SnapshotReader::new(), Snapshot::default());
    let (mut worst, mut at, mut snapshots) = (VoidCount::default(), f64::NAN, 0);
    let mut near = if run.case.dimension() == 3 {
        near_3d(run, spec)?
    } else {
        near_2d(run, spec)?
    };
    for e in &rd.snapshots {
        reader
            .read(&e.path, e.time, &mut snap)
            .map_err(|e| anyhow!("{e}"))?;
        let is_air = |i: usize| snap.kind[i] == Kind::Fluid && snap.fluid[i] == air;
        let count = near(snap.time, reader.points(), &is_air);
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

/// Counts the voids of one snapshot near the body: from its time, its particles' positions and
/// which of them are air.
type Near<'a> = Box<dyn FnMut(f64, &[Vec3], &dyn Fn(usize) -> bool) -> VoidCount + 'a>;

/// The value of the series `y` at `t` (its first or last value outside the series).
fn at_time(t: &[f64], y: &[f64], at: f64) -> f64 {
    let end = if at < t[0] { y[0] } else { y[y.len() - 1] };
    crate::analysis::interpolate(t, y, at).unwrap_or(end)
}

/// The box `lo`–`hi` widened by [`NEAR`], within the domain, on the domain's grid of dx/2.
fn grid_box<V: Vector>(run: &Run, lo: V, hi: V) -> (V, V) {
    let g = 0.5 * run.dx;
    let (dmin, dmax) = (run.case.domain.min.xyz(), run.case.domain.max.xyz());
    let snap_to = |v: Real, o: Real, f: fn(Real) -> Real| o + f((v - o) / g) * g;
    (
        V::from_axes(|c| snap_to((lo.axis(c) - NEAR).max(dmin[c]), dmin[c], Real::floor)),
        V::from_axes(|c| snap_to((hi.axis(c) + NEAR).min(dmax[c]), dmin[c], Real::ceil)),
    )
}

/// The 2D count: the points outside the posed outline within [`NEAR`] of it.
fn near_2d<'a>(run: &'a Run, spec: &'a BodySpec) -> Result<Near<'a>> {
    let s = BodySeries::of(run)?;
    let outline = Outline::of(spec);
    let mut particles = Vec::new();
    Ok(Box::new(move |time, points, is_air| {
        let pose = |y: &[f64]| at_time(&s.t, y, time);
        let frame = BodyFrame::new(spec, Vec2::new(pose(&s.x), pose(&s.y)), pose(&s.theta));
        let corners = box_of(&outline, &frame);
        let (lo, hi) = grid_box(run, corners.0, corners.1);
        particles.clear();
        particles.extend((0..points.len()).map(|i| (points[i].truncate(), is_air(i))));
        count_voids(lo, hi, run.dx, &particles, |p| {
            let q = frame.to_body(p);
            !outline.contains(q) && outline.distance(q) <= NEAR
        })
    }))
}

/// The 3D count: the points outside the body's solid, moved by its displacement since the start,
/// within [`NEAR`] of its surface; only the particles within reach of the box count.
fn near_3d<'a>(run: &'a Run, spec: &'a BodySpec) -> Result<Near<'a>> {
    let Some(solid) = spec.solid() else {
        bail!("{}: the first body has no 3D solid", run.name);
    };
    let path = run.dir.join("bodies.csv");
    let e = |e: airwater_io::PictureError| anyhow!("{e}");
    let table = SeriesTable::require_file(&path).map_err(e)?;
    let body = table.require("body").map_err(e)?;
    let rows: Vec<usize> = (0..table.len())
        .filter(|&r| table.text(r, body) == spec.name)
        .collect();
    let col = |name: &str| -> Result<Vec<f64>> {
        let c = table.require(name).map_err(e)?;
        rows.iter()
            .map(|&r| table.number(r, c).map_err(e))
            .collect()
    };
    let (t, x, y, z) = (col("time")?, col("x")?, col("y")?, col("z")?);
    if t.is_empty() {
        bail!("{}: no rows of `{}` in bodies.csv", run.name, spec.name);
    }
    // The orientation (of the principal frame: constant but not the identity for a box whose
    // principal axes are the world's in another order) must not change.
    for q in ["qw", "qx", "qy", "qz"] {
        let c = col(q)?;
        if c.iter().any(|&v| (v - c[0]).abs() > 1e-9) {
            bail!(
                "{}: the void near a rotating 3D body is not measured",
                run.name
            );
        }
    }
    let start = Vec3::new(x[0], y[0], z[0]);
    let solid = solid.translated(Vec3::from_array(spec.position.xyz()));
    let (blo, bhi) = solid.bounds();
    let reach = AIR_REACH * run.dx;
    let mut particles = Vec::new();
    Ok(Box::new(move |time, points, is_air| {
        let moved = Vec3::new(
            at_time(&t, &x, time),
            at_time(&t, &y, time),
            at_time(&t, &z, time),
        ) - start;
        let (lo, hi) = grid_box(run, blo + moved, bhi + moved);
        particles.clear();
        particles.extend(
            (0..points.len())
                .filter(|&i| {
                    let p = points[i];
                    p.cmpge(lo - Vec3::splat(reach)).all() && p.cmple(hi + Vec3::splat(reach)).all()
                })
                .map(|i| (points[i], is_air(i))),
        );
        count_voids(lo, hi, run.dx, &particles, |p| {
            solid.nearest_from_outside(p - moved, NEAR).is_some()
        })
    }))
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

    /// The same in 3D: air on a cubic lattice of dx = 0.01 over a 0.2 m cube with a 4 dx cubic hole
    /// at [0.08, 0.12]³: its points farther than dx from every particle are the hole shrunk by
    /// dx/2 a side, (4 dx − dx) / (dx/2) = 6 a side, 216 points; every one of the 40³ points is air.
    #[test]
    fn a_cubic_hole_in_a_lattice_of_air_is_its_inner_grid_points() {
        let dx = 0.01;
        let mut particles = vec![];
        for k in 0..20 {
            for j in 0..20 {
                for i in 0..20 {
                    let p = Vec3::new(i as Real + 0.5, j as Real + 0.5, k as Real + 0.5) * dx;
                    if !(p.cmpge(Vec3::splat(0.08)).all() && p.cmplt(Vec3::splat(0.12)).all()) {
                        particles.push((p, true));
                    }
                }
            }
        }
        let (lo, hi) = (Vec3::ZERO, Vec3::splat(0.2));
        let all = count_voids(lo, hi, dx, &particles, |_| true);
        assert_eq!(
            all,
            VoidCount {
                void: 216,
                air: 40 * 40 * 40
            }
        );
        // The half below z = 0.1: half the hole.
        let below = count_voids(lo, hi, dx, &particles, |p| p.z < 0.1);
        assert_eq!(below.void, 108);
    }
}
