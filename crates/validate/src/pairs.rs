//! Comparisons between a case with air and its twin without: the free-falling wedge's peak force
//! and its velocity 25 ms after contact (the air changes little), and the catamaran's peak
//! deceleration (lower with air, which cushions) and force onset (earlier with air); and the wedge
//! and the catamaran extruded along a periodic axis against their 2D twins at the same dx.

use crate::check::Check;
use crate::run::{BodySeries, Run, smooth};

/// Comparisons between a case with air and its twin without, for each pair among `runs` (none
/// where either run's `bodies.csv` cannot be read: its own analysis says why).
pub fn pairs(runs: &[Run]) -> Vec<Check> {
    let find = |n: &str| runs.iter().find(|r| r.name == n);
    let mut out = Vec::new();
    if let (Some(a), Some(w)) = (find("wedge"), find("wedge-no-air"))
        && let (Ok(sa), Ok(sw)) = (BodySeries::of(a), BodySeries::of(w))
    {
        out.extend(wedge(a, &sa, &sw));
    }
    if let (Some(x), Some(w)) = (find("wedge-extruded"), find("wedge-constant-speed-no-air"))
        && x.dx == w.dx
        && let (Ok(sx), Ok(sw)) = (BodySeries::of(x), BodySeries::of(w))
    {
        out.push(extruded(x, &sx, &sw));
    }
    if let (Some(x), Some(c)) = (find("catamaran-extruded"), find("catamaran"))
        && x.dx == c.dx
        && let (Ok(sx), Ok(sc)) = (BodySeries::of(x), BodySeries::of(c))
    {
        out.extend(extruded_catamaran(x, &sx, &sc));
    }
    if let (Some(a), Some(w)) = (find("catamaran"), find("catamaran-no-air"))
        && let (Ok(sa), Ok(sw)) = (BodySeries::of(a), BodySeries::of(w))
    {
        out.extend(catamaran(a, &sa, &sw));
    }
    out
}

/// The free-falling wedge with air (`a`, its series `sa`) and without (`sw`): the peak force and
/// the velocity 25 ms after contact, each within the relative tolerance of `a`.
fn wedge(a: &Run, sa: &BodySeries, sw: &BodySeries) -> Vec<Check> {
    let mut out = Vec::new();
    let peak = |s: &BodySeries| smooth(&s.t, &s.fy, 0.5e-3).into_iter().fold(0.0, f64::max);
    let (pa, pw) = (peak(sa), peak(sw));
    out.push(near_one(
        a,
        "peak force with air / without",
        pa / pw,
        3,
        0.1,
    ));
    let at = 0.025 + a.contact_time(6.15);
    let (va, vw) = (
        crate::analysis::interpolate(&sa.t, &sa.vy, at),
        crate::analysis::interpolate(&sw.t, &sw.vy, at),
    );
    if let (Some(va), Some(vw)) = (va, vw) {
        out.push(near_one(
            a,
            "velocity 25 ms after contact, with air / without",
            va / vw,
            4,
            0.02,
        ));
    }
    out
}

/// The wedge at constant speed extruded along a periodic axis (`x`, its series `sx`, force per
/// metre of span) against the 2D wedge at the same dx (`sw`): the mean force over 20–90 % of
/// Wagner's chine wetting (the window of the force coefficient's check) within 3 %, not widened.
fn extruded(x: &Run, sx: &BodySeries, sw: &BodySeries) -> Check {
    let (v, beta) = (6.15, 30f64.to_radians());
    let t_chine = crate::theory::wedge::EntryModel::Wagner.chine_wetting_time(v, 0.5, beta);
    let t0 = x.contact_time(v);
    let mean = |s: &BodySeries| {
        let w: Vec<f64> = (0..s.t.len())
            .filter(|&i| s.t[i] - t0 >= 0.2 * t_chine && s.t[i] - t0 <= 0.9 * t_chine)
            .map(|i| s.fy[i])
            .collect();
        w.iter().sum::<f64>() / w.len().max(1) as f64
    };
    within_3_percent(
        x,
        "mean force per metre, 20–90 % of chine wetting, 3D / 2D",
        mean(sx) / mean(sw),
    )
}

/// The check of the extruded run `x` that the 3D / 2D `ratio` is 1 within 3 %, not widened by
/// `--quick` (both runs are at the same dx).
fn within_3_percent(x: &Run, quantity: &str, ratio: f64) -> Check {
    x.check(
        quantity,
        format!("{ratio:.4}"),
        "1 ± 0.03".into(),
        "within",
        (ratio - 1.0).abs() <= 0.03,
    )
}

/// The catamaran extruded along a periodic axis (`x`, its series `sx`, per metre of span) against
/// the 2D catamaran at the same dx (`sc`): the peak vertical force (0.5 ms mean) and the speed lost
/// from the release to the end of the shorter run, each within 3 %, not widened.
fn extruded_catamaran(x: &Run, sx: &BodySeries, sc: &BodySeries) -> Vec<Check> {
    let peak = |s: &BodySeries| smooth(&s.t, &s.fy, 0.5e-3).into_iter().fold(0.0, f64::max);
    let end =
        sx.t.last()
            .copied()
            .unwrap_or(0.0)
            .min(sc.t.last().copied().unwrap_or(0.0));
    let lost = |s: &BodySeries| {
        let at = |t: f64| crate::analysis::interpolate(&s.t, &s.vy, t).unwrap_or(f64::NAN);
        at(end) - at(0.0)
    };
    vec![
        within_3_percent(
            x,
            "peak vertical force per metre (0.5 ms mean), 3D / 2D",
            peak(sx) / peak(sc),
        ),
        within_3_percent(
            x,
            &format!(
                "speed lost from the release to {:.0} ms, 3D / 2D",
                end * 1e3
            ),
            lost(sx) / lost(sc),
        ),
    ]
}

/// The check of `a` that the ratio `ratio` (with air / without) is 1 within the relative
/// tolerance `rel`, written with `digits` decimals.
fn near_one(a: &Run, quantity: &str, ratio: f64, digits: usize, rel: f64) -> Check {
    let (t, tol) = a.tol(rel);
    a.check(
        quantity,
        format!("{ratio:.digits$}"),
        "1".into(),
        &tol,
        (ratio - 1.0).abs() < t,
    )
}

/// The catamaran with air (`a`, its series `sa`) and without (`sw`): the peak deceleration (lower
/// with air) and the force onset (earlier with air).
fn catamaran(a: &Run, sa: &BodySeries, sw: &BodySeries) -> Vec<Check> {
    let mut out = Vec::new();
    let (pa, pw) = (
        sa.fy.iter().copied().fold(0.0, f64::max),
        sw.fy.iter().copied().fold(0.0, f64::max),
    );
    let onset = |s: &BodySeries, level: f64| {
        s.t.iter()
            .zip(&s.fy)
            .find(|(_, f)| **f > level)
            .map(|(t, _)| *t)
    };
    let level = 0.1 * pw;
    out.push(a.check(
        "peak deceleration with air / without",
        format!("{:.3}", pa / pw),
        "< 1 (the air cushions)".into(),
        "< 1",
        pa < pw,
    ));
    let (ta, tw) = (onset(sa, level), onset(sw, level));
    out.push(a.check(
        "force onset (10 % of the no-air peak)",
        format!(
            "{} with air, {} without",
            ta.map_or("—".into(), |t| format!("{:.1} ms", t * 1e3)),
            tw.map_or("—".into(), |t| format!("{:.1} ms", t * 1e3))
        ),
        "earlier with air".into(),
        "earlier",
        matches!((ta, tw), (Some(a), Some(w)) if a < w),
    ));
    out
}
