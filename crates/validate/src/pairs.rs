//! Comparisons between a case with air and its twin without: the free-falling wedge's peak force
//! and its velocity 25 ms after contact (the air changes little), and the catamaran's peak
//! deceleration (lower with air, which cushions) and force onset (earlier with air).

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
