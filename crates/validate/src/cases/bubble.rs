//! The rising bubble: the centroid's initial acceleration against the added-mass theory in this
//! tank, and the nose's late rise speed against the cap speed `½ √(g R_c)`
//! ([`crate::theory::bubble`]). Writes `bubble.csv` and pictures of the shape at four times.

use crate::check::Plot;
use crate::run::{Analysis, Run};
use crate::theory::bubble;
use airwater_core::Vec2;
use airwater_io::plot::{LinePlot, Series};
use airwater_io::snapshot_read::{Kind, Snapshot, SnapshotReader};
use anyhow::{Context, Result};
use std::fmt::Write as _;

/// The bubble in one snapshot.
#[derive(Clone, Copy, Debug)]
struct BubbleSample {
    t: f64,
    /// Centroid of all air \[m\].
    centroid_x: f64,
    centroid: f64,
    /// Rise speeds of the centroid and the nose [m/s] (`crate::analysis::derivative` over the samples).
    centroid_vy: f64,
    nose_vy: f64,
    /// Height of the main body's highest particle \[m\].
    nose: f64,
    /// Radius of the circle fitted to the main body's upper surface within a radius `R` of its
    /// centroid's x \[m\] (NaN if no fit).
    nose_radius: f64,
    /// Share of the air in the main body (the largest group of air particles within 1.5 dx of
    /// each other).
    main: f64,
    /// Air particles farther than 2 R from the centroid of all air.
    left_behind: usize,
}

fn bubble_samples(run: &Run, radius: f64) -> Result<Vec<BubbleSample>> {
    let (rd, air) = run.air()?;
    let (mut reader, mut snap) = (SnapshotReader::new(), Snapshot::default());
    let dx = run.dx;
    let mut out = Vec::new();
    for e in &rd.snapshots {
        reader
            .read(&e.path, e.time, &mut snap)
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let pts: Vec<_> = (0..snap.len())
            .filter(|&i| snap.kind[i] == Kind::Fluid && snap.fluid[i] == air)
            .map(|i| snap.pos[i])
            .collect();
        if pts.is_empty() {
            continue;
        }
        let mean = |p: &[Vec2]| p.iter().copied().sum::<Vec2>() / p.len() as f64;
        let c = mean(&pts);
        let labels = crate::analysis::clusters(&pts, 1.5 * dx);
        let main: Vec<_> = pts
            .iter()
            .zip(&labels)
            .filter(|&(_, &l)| l == 0)
            .map(|(p, _)| *p)
            .collect();
        let mc = mean(&main);
        // The upper surface: the highest main-body particle of each lattice column near the axis.
        let mut tops: std::collections::BTreeMap<i64, Vec2> = Default::default();
        for p in main.iter().filter(|p| (p.x - mc.x).abs() < radius) {
            let e = tops.entry((p.x / dx).round() as i64).or_insert(*p);
            if p.y > e.y {
                *e = *p;
            }
        }
        let tops: Vec<_> = tops.into_values().collect();
        out.push(BubbleSample {
            t: snap.time,
            centroid_x: c.x,
            centroid: c.y,
            centroid_vy: 0.0,
            nose_vy: 0.0,
            nose: main.iter().map(|p| p.y).fold(f64::MIN, f64::max),
            nose_radius: crate::analysis::fit_circle(&tops).map_or(f64::NAN, |c| c.radius),
            main: main.len() as f64 / pts.len() as f64,
            left_behind: pts
                .iter()
                .filter(|p| (**p - c).length() > 2.0 * radius)
                .count(),
        });
    }
    let t: Vec<f64> = out.iter().map(|b| b.t).collect();
    let vc = crate::analysis::derivative(&t, &out.iter().map(|b| b.centroid).collect::<Vec<_>>());
    let vn = crate::analysis::derivative(&t, &out.iter().map(|b| b.nose).collect::<Vec<_>>());
    for ((b, vc), vn) in out.iter_mut().zip(vc).zip(vn) {
        (b.centroid_vy, b.nose_vy) = (vc, vn);
    }
    let mut csv = String::from(
        "time,centroid_y,nose_y,centroid_vy,nose_vy,nose_radius,main_fraction,left_behind\n",
    );
    for b in &out {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{}",
            b.t, b.centroid, b.nose, b.centroid_vy, b.nose_vy, b.nose_radius, b.main, b.left_behind
        );
    }
    let path = run.dir.join("bubble.csv");
    std::fs::write(&path, csv).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(out)
}

/// The rising bubble: the centroid's initial acceleration against the added-mass theory, and the
/// nose's rise speed over the last quarter of the run against the cap speed `½ √(g R_c)` of the
/// nose's mean radius of curvature there (a cap bubble rises at its nose's speed; the centroid
/// also follows the skirts). Writes `bubble.csv` and pictures of the shape at four times.
pub(super) fn bubble_rise(run: &Run) -> Analysis {
    let circle = run.case.regions[1]
        .circle
        .as_ref()
        .context("the bubble case's second region is not a circle")?;
    let radius = circle.radius;
    // The tank: the walls' box (the added mass of the bubble grows near walls).
    let tank = run
        .case
        .walls
        .iter()
        .find_map(|w| w.r#box.as_ref())
        .context("the bubble case has no wall box (its tank)")?;
    let b = bubble_samples(run, radius)?;
    let t: Vec<f64> = b.iter().map(|b| b.t).collect();
    let yc: Vec<f64> = b.iter().map(|b| b.centroid).collect();
    let g = 9.81;
    let (lo, hi) = (Vec2::from(tank.min.xy()), Vec2::from(tank.max.xy()));
    // Where the bubble starts at t = 0 (it drifts up during the settling before).
    let centre = b.first().map_or(Vec2::from(circle.center), |b| {
        Vec2::new(b.centroid_x, b.centroid)
    });
    let a0 = bubble::initial_acceleration_in_tank(lo, hi, centre, radius, 1000.0, 1.2, g);
    let open = bubble::initial_acceleration(1000.0, 1.2, g);
    let window = bubble::fit_window(radius, g);
    let fit = crate::analysis::fit_polynomial_in_window(&t, &yc, 0.0, window, 2);
    let (ta, tol_a) = run.tol(0.1);
    let (tu, tol_u) = run.tol(0.2);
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
    let n = b.len();
    let mut cap = None;
    if n >= 8 {
        let late = &b[3 * n / 4..];
        let (tl, yl): (Vec<f64>, Vec<f64>) = late.iter().map(|b| (b.t, b.nose)).unzip();
        let v = crate::analysis::fit_polynomial(&tl, &yl, 1).map_or(f64::NAN, |f| f.coeffs[1]);
        let rc: Vec<f64> = late
            .iter()
            .map(|b| b.nose_radius)
            .filter(|r| r.is_finite())
            .collect();
        let rc = rc.iter().sum::<f64>() / rc.len().max(1) as f64;
        let u = bubble::cap_rise_speed(rc, g);
        cap = Some((late[0].t, u));
        let main = late.iter().map(|b| b.main).fold(1.0, f64::min);
        checks.push(run.check(
            "late rise speed of the nose (last quarter)",
            format!(
                "{v:.3} m/s (nose radius {rc:.3} m; main body ≥ {:.0} % of the air)",
                100.0 * main
            ),
            format!("{u:.3} m/s"),
            &tol_u,
            (v / u - 1.0).abs() < tu,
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
    let mut plots = plots(run, &b, (a0, open), window, cap)?;
    plots.extend(shapes(run, 4)?);
    Ok((checks, plots))
}

/// The centroid's height against `y0 + a0 t²/2` (`a0` in this tank and in open water), and the
/// rise speeds against `a0 t` over twice the fit `window` \[s\] and the cap speed `(t0, u)` of the
/// last quarter.
fn plots(
    run: &Run,
    b: &[BubbleSample],
    (a0, open): (f64, f64),
    window: f64,
    cap: Option<(f64, f64)>,
) -> Result<Vec<Plot>> {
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
            "½ √(g R_c) (cap, last quarter)",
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
