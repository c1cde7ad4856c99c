//! The rising bubble, in 2D or 3D: the centroid's initial acceleration against the added-mass
//! theory in this tank, and the nose's late rise speed against the cap speed of Davies & Taylor,
//! `½ √(g R_c)` in 2D and `(2/3) √(g R_c)` in 3D ([`crate::theory::bubble`],
//! [`crate::theory::bubble3d`]). Writes `bubble.csv` and, in 2D, pictures of the shape at four
//! times.

use crate::check::Plot;
use crate::run::{Analysis, Run};
use crate::theory::{bubble, bubble3d};
use airwater_core::{Real, Vec2, Vec3, Vector};
use airwater_io::plot::{LinePlot, Series};
use airwater_io::snapshot_read::{Kind, Snapshot, SnapshotReader};
use anyhow::{Context, Result};
use std::fmt::Write as _;

/// The bubble in one snapshot.
#[derive(Clone, Copy, Debug)]
struct BubbleSample {
    t: f64,
    /// Centroid of all air \[m\] (z = 0 in 2D).
    centre: Vec3,
    /// Its height \[m\] (y in 2D, z in 3D).
    centroid: f64,
    /// Rise speeds of the centroid and the nose [m/s] (`crate::analysis::derivative` over the samples).
    centroid_vy: f64,
    nose_vy: f64,
    /// Height of the main body's highest particle \[m\].
    nose: f64,
    /// Radius of the circle (2D) or sphere (3D) fitted to the main body's upper surface within a
    /// radius `R` of its centroid's vertical \[m\] (NaN if no fit).
    nose_radius: f64,
    /// Share of the air in the main body (the largest group of air particles within 1.5 dx of
    /// each other).
    main: f64,
    /// Air particles farther than 2 R from the centroid of all air.
    left_behind: usize,
    /// The depth of the main body's air along its own vertical axis \[m\]: the volume of its
    /// particles within 1.5 dx of the axis over that cylinder's cross-section (near 0 once a jet
    /// of water from below has pierced it: a toroid).
    axis_depth: f64,
}

/// What the bubble's analysis needs of a point in 2D or 3D: height, the lattice column it
/// stands in, and the radius of the cap through a set of points.
trait Space: Vector {
    /// The height (the last axis).
    fn up(self) -> Real {
        self.axis(Self::DIM - 1)
    }
    /// The point with its height dropped, in 3D coordinates.
    fn horizontal(self) -> Vec3;
    /// The point in 3D (z = 0 in 2D).
    fn in_3d(self) -> Vec3;
    /// The radius of the Kåsa circle or sphere through `points` \[m\].
    fn cap_radius(points: &[Self]) -> Option<Real>;
}

impl Space for Vec2 {
    fn horizontal(self) -> Vec3 {
        Vec3::new(self.x, 0.0, 0.0)
    }
    fn in_3d(self) -> Vec3 {
        self.extend(0.0)
    }
    fn cap_radius(points: &[Self]) -> Option<Real> {
        crate::analysis::fit_circle(points).map(|c| c.radius)
    }
}

impl Space for Vec3 {
    fn horizontal(self) -> Vec3 {
        Vec3::new(self.x, self.y, 0.0)
    }
    fn in_3d(self) -> Vec3 {
        self
    }
    /// Least squares on `|q|² = 2 c·q + d` in centred, scaled coordinates; `r² = d + |c|²`.
    fn cap_radius(points: &[Self]) -> Option<Real> {
        if points.len() < 4 {
            return None;
        }
        let n = points.len() as Real;
        let mean = points.iter().copied().sum::<Vec3>() / n;
        let scale = (points
            .iter()
            .map(|p| (*p - mean).length_squared())
            .sum::<Real>()
            / n)
            .sqrt();
        if scale == 0.0 {
            return None;
        }
        let (mut a, mut b) = (Vec::with_capacity(4 * points.len()), Vec::new());
        for p in points {
            let q = (*p - mean) / scale;
            a.extend([2.0 * q.x, 2.0 * q.y, 2.0 * q.z, 1.0]);
            b.push(q.length_squared());
        }
        let x = crate::theory::least_squares(&mut a, &mut b, points.len(), 4);
        let r2 = x[3] + x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
        (r2 > 0.0 && r2.is_finite()).then(|| scale * r2.sqrt())
    }
}

/// The bubble of one snapshot at time `t` from its air particles `pts`.
fn sample<V: Space>(t: f64, pts: &[V], dx: f64, radius: f64) -> BubbleSample {
    let mean = |p: &[V]| p.iter().fold(V::ZERO, |s, q| s + *q) / p.len() as f64;
    let c = mean(pts);
    let labels = crate::analysis::clusters(pts, 1.5 * dx);
    let main: Vec<V> = pts
        .iter()
        .zip(&labels)
        .filter(|&(_, &l)| l == 0)
        .map(|(p, _)| *p)
        .collect();
    let axis = mean(&main).horizontal();
    // The upper surface: the highest main-body particle of each lattice column near the axis.
    let mut tops: std::collections::BTreeMap<(i64, i64), V> = Default::default();
    for p in main
        .iter()
        .filter(|p| (p.horizontal() - axis).length() < radius)
    {
        let h = p.horizontal() / dx;
        let e = tops
            .entry((h.x.round() as i64, h.y.round() as i64))
            .or_insert(*p);
        if p.up() > e.up() {
            *e = *p;
        }
    }
    let tops: Vec<V> = tops.into_values().collect();
    BubbleSample {
        t,
        centre: c.in_3d(),
        centroid: c.up(),
        centroid_vy: 0.0,
        nose_vy: 0.0,
        nose: main.iter().map(|p| p.up()).fold(f64::MIN, f64::max),
        nose_radius: V::cap_radius(&tops).unwrap_or(f64::NAN),
        main: main.len() as f64 / pts.len() as f64,
        left_behind: pts
            .iter()
            .filter(|p| (**p - c).length() > 2.0 * radius)
            .count(),
        axis_depth: {
            let near = main
                .iter()
                .filter(|p| (p.horizontal() - axis).length() < 1.5 * dx)
                .count() as f64;
            // The cylinder's cross-section: π (1.5 dx)² in 3D, 2 · 1.5 dx in 2D.
            let section = if V::DIM == 3 {
                std::f64::consts::PI * (1.5 * dx).powi(2)
            } else {
                3.0 * dx
            };
            near * dx.powi(V::DIM as i32) / section
        },
    }
}

fn bubble_samples(run: &Run, radius: f64) -> Result<Vec<BubbleSample>> {
    let (rd, air) = run.air()?;
    let (mut reader, mut snap) = (SnapshotReader::new(), Snapshot::default());
    let three = run.case.dimension() == 3;
    let mut out = Vec::new();
    for e in &rd.snapshots {
        reader
            .read(&e.path, e.time, &mut snap)
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let is_air = |i: usize| snap.kind[i] == Kind::Fluid && snap.fluid[i] == air;
        let air_ids: Vec<usize> = (0..snap.len()).filter(|&i| is_air(i)).collect();
        if air_ids.is_empty() {
            continue;
        }
        out.push(if three {
            let pts: Vec<Vec3> = air_ids.iter().map(|&i| reader.points()[i]).collect();
            sample(snap.time, &pts, run.dx, radius)
        } else {
            let pts: Vec<Vec2> = air_ids.iter().map(|&i| snap.pos[i]).collect();
            sample(snap.time, &pts, run.dx, radius)
        });
    }
    let t: Vec<f64> = out.iter().map(|b| b.t).collect();
    let vc = crate::analysis::derivative(&t, &out.iter().map(|b| b.centroid).collect::<Vec<_>>());
    let vn = crate::analysis::derivative(&t, &out.iter().map(|b| b.nose).collect::<Vec<_>>());
    for ((b, vc), vn) in out.iter_mut().zip(vc).zip(vn) {
        (b.centroid_vy, b.nose_vy) = (vc, vn);
    }
    let mut csv = String::from(
        "time,centroid_y,nose_y,centroid_vy,nose_vy,nose_radius,main_fraction,left_behind,axis_depth\n",
    );
    for b in &out {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{}",
            b.t,
            b.centroid,
            b.nose,
            b.centroid_vy,
            b.nose_vy,
            b.nose_radius,
            b.main,
            b.left_behind,
            b.axis_depth
        );
    }
    let path = run.dir.join("bubble.csv");
    std::fs::write(&path, csv).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(out)
}

/// The theory a bubble is compared with, in the run's dimension.
struct Theory {
    /// The initial acceleration in this tank and in open water [m/s²].
    a0: Real,
    open: Real,
    /// The end of the `t²` fit \[s\].
    window: Real,
    /// The cap's rise speed for a nose radius [m/s].
    cap: fn(Real, Real) -> Real,
    /// That law, as written on the plot.
    cap_law: &'static str,
}

/// The bubble's radius \[m\] and centre: a circle (2D) or a sphere (3D) of air, the case's second
/// region.
fn bubble_region(run: &Run) -> Result<(Real, Vec3)> {
    let region = &run.case.regions[1];
    if run.case.dimension() == 3 {
        let s = (region.sphere.as_ref())
            .context("the 3D bubble case's second region is not a sphere")?;
        Ok((s.radius, Vec3::from(s.center)))
    } else {
        let c =
            (region.circle.as_ref()).context("the bubble case's second region is not a circle")?;
        Ok((c.radius, Vec2::from(c.center).extend(0.0)))
    }
}

/// The theory for a bubble of radius `r` \[m\] that starts at `centre` \[m\] in the box of the
/// case's walls (the added mass grows near walls), under gravity `g` [m/s²].
fn theory(run: &Run, r: Real, centre: Vec3, g: Real) -> Result<Theory> {
    let tank = run
        .case
        .walls
        .iter()
        .find_map(|w| w.r#box.as_ref())
        .context("the bubble case has no wall box (its tank)")?;
    let (rho_w, rho_a) = (1000.0, 1.2);
    Ok(if run.case.dimension() == 3 {
        let (lo, hi) = (Vec3::from(tank.min.xyz()), Vec3::from(tank.max.xyz()));
        let c = bubble3d::added_mass_coefficient_in_box(lo, hi, centre, r);
        let open = bubble3d::OPEN_WATER_COEFFICIENT;
        Theory {
            a0: bubble3d::initial_acceleration(rho_w, rho_a, g, c),
            open: bubble3d::initial_acceleration(rho_w, rho_a, g, open),
            window: bubble3d::fit_window(r, g),
            cap: bubble3d::cap_rise_speed,
            cap_law: "(2/3) √(g R_c)",
        }
    } else {
        let (lo, hi) = (Vec2::from(tank.min.xy()), Vec2::from(tank.max.xy()));
        let c = centre.truncate();
        Theory {
            a0: bubble::initial_acceleration_in_tank(lo, hi, c, r, rho_w, rho_a, g),
            open: bubble::initial_acceleration(rho_w, rho_a, g),
            window: bubble::fit_window(r, g),
            cap: bubble::cap_rise_speed,
            cap_law: "½ √(g R_c)",
        }
    })
}

/// The rising bubble: the centroid's initial acceleration against the added-mass theory, and the
/// nose's rise speed over the last quarter of the run (of its part before a jet pierces the
/// bubble) against the cap speed of the nose's mean radius of curvature there (a cap bubble rises
/// at its nose's speed; the centroid also follows the skirts), where the run lasts four fit
/// windows or more. Writes `bubble.csv`, and in 2D pictures of the shape at four times.
pub(super) fn bubble_rise(run: &Run) -> Analysis {
    let g = 9.81;
    let (radius, centre) = bubble_region(run)?;
    let b = bubble_samples(run, radius)?;
    // Where the bubble starts at t = 0 (it drifts up during a settling before).
    let th = theory(run, radius, b.first().map_or(centre, |b| b.centre), g)?;
    let t: Vec<f64> = b.iter().map(|b| b.t).collect();
    let yc: Vec<f64> = b.iter().map(|b| b.centroid).collect();
    let fit = crate::analysis::fit_polynomial_in_window(&t, &yc, 0.0, th.window, 2);
    let (ta, tol_a) = run.tol(0.1);
    let (tu, tol_u) = run.tol(0.2);
    let (a0, open) = (th.a0, th.open);
    let mut checks = vec![
        run.check(
            "initial centroid acceleration",
            fit.as_ref()
                .map_or("—".into(), |f| format!("{:.2} m/s²", f.acceleration())),
            format!("{a0:.2} m/s² in this tank ({open:.2} in open water)"),
            &tol_a,
            fit.as_ref()
                .is_some_and(|f| (f.acceleration() / a0 - 1.0).abs() < ta),
        ),
    ];
    let mut cap = None;
    // A 3D bubble released from rest is pierced from below by a jet of water and becomes a toroid
    // (Walters & Davidson 1963), once the air left on its axis is thinner than a kernel's support
    // 2h: the cap is compared before that. A run shorter than four fit windows checks the start
    // only.
    let support = 2.0 * run.case.resolution.h_over_dx * run.dx;
    let pierced = b.iter().position(|b| b.axis_depth < support);
    let whole = &b[..pierced.unwrap_or(b.len())];
    let n = whole.len();
    let long = t.last().is_some_and(|&t| t >= 4.0 * th.window);
    if n >= 8 && long {
        let late = &whole[3 * n / 4..];
        let (tl, yl): (Vec<f64>, Vec<f64>) = late.iter().map(|b| (b.t, b.nose)).unzip();
        let v = crate::analysis::fit_polynomial(&tl, &yl, 1).map_or(f64::NAN, |f| f.coeffs[1]);
        let rc: Vec<f64> = late
            .iter()
            .map(|b| b.nose_radius)
            .filter(|r| r.is_finite())
            .collect();
        let rc = rc.iter().sum::<f64>() / rc.len().max(1) as f64;
        let u = (th.cap)(rc, g);
        cap = Some((late[0].t, u));
        let main = late.iter().map(|b| b.main).fold(1.0, f64::min);
        let span = if pierced.is_some() {
            "last quarter before the jet pierces it"
        } else {
            "last quarter"
        };
        checks.push(run.check(
            &format!("late rise speed of the nose ({span})"),
            format!(
                "{v:.3} m/s (nose radius {rc:.3} m; main body ≥ {:.0} % of the air)",
                100.0 * main
            ),
            format!("{u:.3} m/s"),
            &tol_u,
            (v / u - 1.0).abs() < tu,
        ));
    }
    if let Some(i) = pierced {
        checks.push(run.check(
            "a jet of water from below pierces the bubble (a toroid)",
            format!(
                "at {:.3} s (t √(g/R) = {:.2})",
                b[i].t,
                b[i].t * (g / radius).sqrt()
            ),
            "—".into(),
            "reported",
            true,
        ));
    }
    let last = b.last().map_or(0, |b| b.left_behind);
    checks.push(run.check(
        "air particles left behind (> 2 R from the centroid) at the end",
        format!("{last}"),
        "—".into(),
        "reported",
        true,
    ));
    let mut plots = plots(run, &b, &th, cap)?;
    if run.case.dimension() == 2 {
        plots.extend(shapes(run, 4)?);
    }
    Ok((checks, plots))
}

/// The centroid's height against `y0 + a0 t²/2` (`a0` in this tank and in open water), and the
/// rise speeds against `a0 t` over twice the fit window and the cap speed `(t0, u)` of the last
/// quarter.
fn plots(run: &Run, b: &[BubbleSample], th: &Theory, cap: Option<(f64, f64)>) -> Result<Vec<Plot>> {
    let (a0, open, window) = (th.a0, th.open, th.window);
    let t: Vec<f64> = b.iter().map(|b| b.t).collect();
    let yc: Vec<f64> = b.iter().map(|b| b.centroid).collect();
    let y0 = yc.first().copied().unwrap_or(0.0);
    let p = LinePlot::new("bubble: centroid height", "time [s]", "centroid height [m]")
        .with(Series::line(
            "airwater",
            t.iter().zip(&yc).map(|(&t, &y)| (t, y)).collect(),
        ))
        .with(Series::dashed(
            "y0 + a0 t²/2 (added mass, this tank)",
            t.iter()
                .map(|&t| (t, bubble::early_height(y0, a0, t)))
                .collect(),
        ))
        .with(Series::dashed(
            "the same in open water",
            t.iter()
                .map(|&t| (t, bubble::early_height(y0, open, t)))
                .collect(),
        ));
    let mut plots = vec![run.plot("centroid.png", p)?];
    let mut p = LinePlot::new("bubble: rise speed", "time [s]", "rise speed [m/s]")
        .with(Series::line(
            "centroid",
            b.iter().map(|b| (b.t, b.centroid_vy)).collect(),
        ))
        .with(Series::line(
            "nose",
            b.iter().map(|b| (b.t, b.nose_vy)).collect(),
        ))
        .with(Series::dashed(
            "a0 t (added mass, this tank)",
            t.iter()
                .map(|&t| (t, a0 * t))
                .filter(|p| p.0 <= 2.0 * window)
                .collect(),
        ));
    if let (Some((t0, u)), Some(&t1)) = (cap, t.last()) {
        p = p.with(Series::dashed(
            format!("{} (cap, last quarter)", th.cap_law),
            vec![(t0, u), (t1, u)],
        ));
    }
    plots.push(run.plot("rise.png", p)?);
    Ok(plots)
}

/// Pictures of the fluids at `count` snapshots spread over the run, into `shapes/`.
fn shapes(run: &Run, count: usize) -> Result<Vec<Plot>> {
    use airwater_io::render::{PictureOptions, Size, select_frames, write_pictures};
    let rd = airwater_io::run_dir::RunDir::open(&run.dir).map_err(|e| anyhow::anyhow!("{e}"))?;
    let options = PictureOptions {
        size: Size::Width(600),
        ..Default::default()
    };
    let frames = select_frames(&rd.snapshots, &[], count).map_err(anyhow::Error::msg)?;
    let written = write_pictures(&rd, &options, &frames, &run.dir.join("shapes"))
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(written
        .iter()
        .filter_map(|p| p.file_name())
        .map(|f| Plot {
            case: run.name.clone(),
            file: format!("{}/shapes/{}", run.name, f.to_string_lossy()),
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cap's radius comes back from points on a sphere's upper cap (and a circle's in 2D),
    /// wherever the centre; the sample of a sphere of air finds its top and one main body.
    #[test]
    fn cap_radius_and_sample_of_a_sphere() {
        let c = Vec3::new(0.3, -0.2, 1.5);
        let cap: Vec<Vec3> = (0..40)
            .map(|i| {
                let (t, a) = (0.02 * i as Real, 2.4 * i as Real);
                c + 0.1 * Vec3::new(t.sin() * a.cos(), t.sin() * a.sin(), t.cos())
            })
            .collect();
        let r = Vec3::cap_radius(&cap).unwrap();
        assert!((r - 0.1).abs() < 1e-12, "{r}");
        let arc: Vec<Vec2> = cap.iter().map(|p| Vec2::new(p.x, p.z)).take(3).collect();
        assert!(Vec2::cap_radius(&arc).is_some());
        assert!(Vec3::cap_radius(&cap[..3]).is_none());
        // A lattice ball of radius 5 dx: its nose one layer below the top of the sphere.
        let dx = 0.02;
        let mut ball = vec![];
        for i in -5i32..5 {
            for j in -5i32..5 {
                for k in -5i32..5 {
                    let p = (Vec3::new(i as Real, j as Real, k as Real) + 0.5) * dx;
                    if p.length() < 0.1 {
                        ball.push(c + p);
                    }
                }
            }
        }
        let b = sample(0.0, &ball, dx, 0.1);
        assert_eq!((b.main, b.left_behind), (1.0, 0));
        // 10 dx deep along the axis: the 4 lattice columns within 1.5 dx of it.
        let depth = 4.0 * 10.0 * dx.powi(3) / (std::f64::consts::PI * (1.5 * dx).powi(2));
        assert!((b.axis_depth - depth).abs() < 1e-12, "{}", b.axis_depth);
        assert!((b.centre - c).length() < 1e-12 && (b.centroid - c.z).abs() < 1e-12);
        assert!((b.nose - (c.z + 0.09)).abs() < 1e-12, "{}", b.nose);
        assert!((b.nose_radius - 0.1).abs() < 0.02, "{}", b.nose_radius);
    }
}
