//! The air trapped under the catamaran's wet deck. In each snapshot, the air particles between the
//! side hulls' inner faces and below the wet deck in the body's frame (its pose from `bodies.csv`,
//! interpolated; the shape's [`Pocket`]) give the volume `V = Σ m/ρ`, the volume-weighted mean
//! absolute pressure p (gauge + `physics.background_pressure`) and the air mass `Σ m`
//! (`DIR/pocket.csv`). The pocket is sealed from the first snapshot with both keels under the still
//! water (the top of the first region) until water comes within a dx of the deck's underside, a keel
//! leaves the water, or the air mass differs by more than 2 % from its value at sealing (air escaping
//! under a keel, or drawn in); `p V^1.4` over the sealed samples is compared with its first value
//! (at least 3 samples, [`crate::theory::pocket`]).

use crate::check::Plot;
use crate::run::{Analysis, BodySeries, Run};
use crate::theory::pocket;
use airwater_case::hulls::{BodyFrame, Pocket};
use airwater_core::Vec2;
use airwater_io::plot::{LinePlot, Series};
use airwater_io::snapshot_read::{Kind, Snapshot, SnapshotReader};
use anyhow::{Context, Result, bail};
use std::ops::Range;

/// The air in a catamaran's pocket in one snapshot.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct PocketAir {
    /// Volume `Σ m/ρ` of the air particles in the pocket [m²/m].
    volume: f64,
    /// Their volume-weighted mean absolute pressure `Σ (m/ρ)(p + P_bg) / V` \[Pa\].
    pressure: f64,
    /// Their mass `Σ m` [kg/m].
    mass: f64,
    /// Their number.
    count: usize,
    /// Whether another fluid's particle lies between the hulls within `reach` below the wet deck.
    deck_wet: bool,
}

/// The particles of fluid `air` of `snap` inside `pocket`, with the body at `frame`: their volume,
/// mean absolute pressure (gauge + `background` \[Pa\]) and mass; and whether a particle of another
/// fluid is between the hulls less than `reach` \[m\] below the deck's underside (or up to `reach`
/// into the deck). Needs the snapshot's `mass`.
fn pocket_air(
    snap: &Snapshot,
    air: i32,
    pocket: &Pocket,
    frame: &BodyFrame,
    background: f64,
    reach: f64,
) -> PocketAir {
    let mut out = PocketAir::default();
    let mut pv = 0.0;
    for i in 0..snap.len() {
        if snap.kind[i] != Kind::Fluid {
            continue;
        }
        let q = frame.to_body(snap.pos[i]);
        if snap.fluid[i] == air {
            if pocket.contains(q) {
                let v = snap.mass[i] / snap.rho[i];
                out.volume += v;
                pv += v * (snap.p[i] + background);
                out.mass += snap.mass[i];
                out.count += 1;
            }
        } else if q.x.abs() < pocket.half_width && (q.y - pocket.deck_at(q.x)).abs() < reach {
            out.deck_wet = true;
        }
    }
    out.pressure = if out.volume > 0.0 {
        pv / out.volume
    } else {
        f64::NAN
    };
    out
}

/// A snapshot's pocket: its time \[s\], whether both keels are below the still water, and its air.
#[derive(Clone, Copy, Debug)]
struct PocketSample {
    t: f64,
    keels_under: bool,
    air: PocketAir,
}

/// The largest change of the pocket's air mass while it counts as sealed, relative to its mass at
/// sealing: more is air escaping under a keel (or drawn in).
const POCKET_MASS_CHANGE: f64 = 0.02;

/// The sealed samples: from the first with both keels under the still water and air in the pocket,
/// up to (not including) the first where the deck is wet, a keel is out of the water, or the air
/// mass differs from the first sample's by more than [`POCKET_MASS_CHANGE`]. Returns the index
/// range and why it ended (`None`: it lasted to the end of the run); `None` if it never sealed.
fn sealed_span(samples: &[PocketSample]) -> Option<(Range<usize>, Option<String>)> {
    let start = samples
        .iter()
        .position(|s| s.keels_under && s.air.count > 0)?;
    let m0 = samples[start].air.mass;
    for (i, s) in samples.iter().enumerate().skip(start + 1) {
        let change = s.air.mass / m0 - 1.0;
        let why = if s.air.deck_wet {
            Some("water reached the wet deck".to_string())
        } else if !s.keels_under {
            Some("a keel rose out of the water".to_string())
        } else if change.abs() > POCKET_MASS_CHANGE {
            Some(format!("the air mass changed by {:+.1} %", 100.0 * change))
        } else {
            None
        };
        if let Some(why) = why {
            return Some((start..i, Some(format!("{why} at {:.1} ms", s.t * 1e3))));
        }
    }
    Some((start..samples.len(), None))
}

/// `DIR/pocket.csv`: `time,volume,pressure,mass,particles,keels_under,deck_wet,sealed` of each
/// snapshot's pocket [s, m²/m, Pa absolute, kg/m, -, 0/1, 0/1, 0/1].
fn write_pocket_csv(
    run: &Run,
    samples: &[PocketSample],
    sealed: Option<Range<usize>>,
) -> Result<()> {
    let path = run.dir.join("pocket.csv");
    let mut w = csv::Writer::from_path(&path)
        .with_context(|| format!("cannot write {}", path.display()))?;
    w.write_record([
        "time",
        "volume",
        "pressure",
        "mass",
        "particles",
        "keels_under",
        "deck_wet",
        "sealed",
    ])?;
    for (i, s) in samples.iter().enumerate() {
        let flag = |b: bool| if b { "1" } else { "0" }.to_string();
        w.write_record([
            s.t.to_string(),
            s.air.volume.to_string(),
            s.air.pressure.to_string(),
            s.air.mass.to_string(),
            s.air.count.to_string(),
            flag(s.keels_under),
            flag(s.air.deck_wet),
            flag(sealed.as_ref().is_some_and(|r| r.contains(&i))),
        ])?;
    }
    w.flush()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// The catamaran's air pocket in each snapshot (the body's pose from `bodies.csv`, interpolated to
/// each snapshot's time).
fn pocket_samples(run: &Run, s: &BodySeries) -> Result<Vec<PocketSample>> {
    let spec = &run.case.bodies[0];
    let pocket = Pocket::of(spec).context("the body is not a catamaran")?;
    let (rd, air) = run.air()?;
    let (level, background) = (run.still_water_level(), run.case.background_pressure());
    let (mut reader, mut snap) = (SnapshotReader::new(), Snapshot::default());
    let mut samples = Vec::new();
    for e in &rd.snapshots {
        reader
            .read(&e.path, e.time, &mut snap)
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let at = |y: &[f64]| crate::analysis::interpolate(&s.t, y, snap.time);
        let (Some(x), Some(y), Some(theta)) = (at(&s.x), at(&s.y), at(&s.theta)) else {
            continue;
        };
        if snap.mass.iter().any(|m| m.is_nan()) {
            bail!(
                "{} has no particle masses (a snapshot written before the `mass` field)",
                e.path.display()
            );
        }
        let frame = BodyFrame::new(spec, Vec2::new(x, y), theta);
        samples.push(PocketSample {
            t: snap.time,
            keels_under: pocket.keels().iter().all(|&k| frame.to_world(k).y < level),
            air: pocket_air(&snap, air, &pocket, &frame, background, run.dx),
        });
    }
    Ok(samples)
}

/// The catamaran's air pocket from the snapshots, and `p V^γ` while it is sealed against the
/// adiabat. Writes `pocket.csv` and `pocket.png`.
pub(super) fn air_pocket(run: &Run, s: &BodySeries) -> Analysis {
    let gamma = 1.4;
    let samples = pocket_samples(run, s)?;
    let span = sealed_span(&samples);
    write_pocket_csv(run, &samples, span.as_ref().map(|s| s.0.clone()))?;
    let (tp, tol_p) = run.tol(0.05);
    let Some((span, why)) = span else {
        return Ok((
            vec![run.check("pocket p V^1.4 while sealed",
                "never sealed (the keels never both under the still water with air between the hulls)"
                    .into(),
                "const".into(),
                &tol_p,
                false,
            )],
            vec![],
        ));
    };
    let sealed = &samples[span.clone()];
    let series: Vec<(f64, f64)> = sealed
        .iter()
        .map(|s| (s.air.volume, s.air.pressure))
        .collect();
    let (t0, t1) = (sealed[0].t, sealed[sealed.len() - 1].t);
    let ended = why.unwrap_or_else(|| "still sealed at the end of the run".into());
    let mut checks = Vec::new();
    let (v0, p0, m0) = (series[0].0, series[0].1, sealed[0].air.mass);
    if series.len() < 3 {
        checks.push(run.check(
            "pocket p V^1.4 while sealed",
            format!(
                "only {} sealed sample(s) from {:.1} ms ({ended}): too few to compare",
                series.len(),
                t0 * 1e3
            ),
            "const".into(),
            &tol_p,
            false,
        ));
    } else {
        let dev = pocket::max_relative_deviation(&series, gamma).unwrap_or(f64::NAN);
        let n = pocket::polytropic_exponent(&series);
        checks.push(run.check(
            "pocket p V^1.4 while sealed: largest deviation from p0 V0^1.4",
            format!(
                "{:.1} % (fitted n = {}; {} samples, {:.1}–{:.1} ms)",
                100.0 * dev,
                n.map_or("—".into(), |n| format!("{n:.2}")),
                series.len(),
                t0 * 1e3,
                t1 * 1e3
            ),
            "0 (n = 1.4)".into(),
            &tol_p,
            dev < tp,
        ));
    }
    let v_min = series.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let p_max = series.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    let (m_min, m_max) = sealed.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), s| {
        (lo.min(s.air.mass), hi.max(s.air.mass))
    });
    let m_end = sealed[sealed.len() - 1].air.mass;
    checks.push(run.check("pocket while sealed",
        format!(
            "V0 = {:.4} m²/m ({} particles), V_min/V0 = {:.3}; p0 = {:.2} kPa, p_max − p0 = {:.2} kPa; air mass {:+.1} % at the end ({:+.1} … {:+.1} %); sealed until: {ended} (series: {}/pocket.csv)",
            v0,
            sealed[0].air.count,
            v_min / v0,
            p0 / 1e3,
            (p_max - p0) / 1e3,
            100.0 * (m_end / m0 - 1.0),
            100.0 * (m_min / m0 - 1.0),
            100.0 * (m_max / m0 - 1.0),
            run.name,
        ),
        "—".into(),
        "reported",
        true,
    ));
    let plot = pocket_plot(run, &samples, &span, &series, (v_min, p0, v0), gamma)?;
    Ok((checks, vec![plot]))
}

/// The plot: the sealed samples (`series`, `(V, p)`), the adiabat through the first, and for
/// context the samples before the keels entered and a few after the sealing ended.
fn pocket_plot(
    run: &Run,
    samples: &[PocketSample],
    span: &Range<usize>,
    series: &[(f64, f64)],
    (v_min, p0, v0): (f64, f64, f64),
    gamma: f64,
) -> Result<Plot> {
    let kpa = |s: &[PocketSample]| -> Vec<(f64, f64)> {
        s.iter()
            .filter(|s| s.air.count > 0)
            .map(|s| (s.air.volume, s.air.pressure / 1e3))
            .collect()
    };
    let before = kpa(&samples[..span.start]);
    let after = kpa(&samples[span.end..(span.end + 5).min(samples.len())]);
    let (v_lo, v_hi) = before
        .iter()
        .chain(&after)
        .fold((v_min, v0), |(lo, hi), p| (lo.min(p.0), hi.max(p.0)));
    let adiabat = (0..=50)
        .map(|i| {
            let v = v_lo + (v_hi - v_lo) * i as f64 / 50.0;
            (v, pocket::adiabatic_pressure(p0, v0, v, gamma) / 1e3)
        })
        .collect();
    let mut p = LinePlot::new(
        format!("{}: air pocket", run.name),
        "pocket volume V [m²/m]",
        "pocket pressure p (absolute) [kPa]",
    )
    .with(Series::dashed("adiabat p0 (V0/V)^1.4", adiabat))
    .with(Series::line(
        "airwater, sealed",
        series.iter().map(|&(v, p)| (v, p / 1e3)).collect(),
    ));
    if !before.is_empty() {
        p.push(Series::markers(
            "airwater, before the keels entered",
            before,
        ));
    }
    if !after.is_empty() {
        p.push(Series::markers(
            "airwater, 5 samples after sealing ended",
            after,
        ));
    }
    run.plot("pocket.png", p)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn catamaran_frame() -> (Pocket, BodyFrame) {
        // The case's hull (beam 0.6, hulls 0.1 wide and 0.1 deep), its keels' midpoint at (1.2, 1.0):
        // the pocket is y < 1.1, |x − 1.2| < 0.2 in the world.
        let pocket = Pocket {
            half_width: 0.2,
            deck: 0.1,
            apex: 0.1,
            keel: 0.25,
        };
        let frame = BodyFrame {
            com_body: Vec2::new(0.0, 0.12),
            com_world: Vec2::new(1.2, 1.12),
            angle: 0.0,
        };
        (pocket, frame)
    }

    fn push(s: &mut Snapshot, at: (f64, f64), fluid: i32, kind: Kind, rho_p_m: (f64, f64, f64)) {
        s.pos.push(Vec2::new(at.0, at.1));
        s.vel.push(Vec2::ZERO);
        s.rho.push(rho_p_m.0);
        s.p.push(rho_p_m.1);
        s.mass.push(rho_p_m.2);
        s.fluid.push(fluid);
        s.kind.push(kind);
        s.body.push(if kind == Kind::Body { 0 } else { -1 });
    }

    #[test]
    fn pocket_air_sums_the_air_between_the_hulls_under_the_deck() {
        let (pocket, frame) = catamaran_frame();
        let (water, air, bg, fluid) = (0, 1, 101_325.0, Kind::Fluid);
        let mut s = Snapshot {
            fluid_names: vec!["water".into(), "air".into()],
            ..Snapshot::default()
        };
        // In the pocket: V = 1.2e-4/1.2 = 1e-4 at 1000 Pa gauge, and 1.2e-4/2.4 = 5e-5 at 2000 Pa
        // (pushed below the keels' line, still between the hulls).
        push(&mut s, (1.2, 1.05), air, fluid, (1.2, 1000.0, 1.2e-4));
        push(&mut s, (1.001, 0.98), air, fluid, (2.4, 2000.0, 1.2e-4));
        // Outside: in a side hull's column (above its keel and under it), above the deck.
        push(&mut s, (1.41, 1.05), air, fluid, (1.2, 9e4, 1.2e-4));
        push(&mut s, (0.99, 0.98), air, fluid, (1.2, 9e4, 1.2e-4));
        push(&mut s, (1.2, 1.12), air, fluid, (1.2, 9e4, 1.2e-4));
        // Water in the pocket but 0.07 m below the deck, and a body particle: not counted.
        push(&mut s, (1.3, 1.03), water, fluid, (1000.0, 9e4, 0.1));
        push(&mut s, (1.2, 1.05), -1, Kind::Body, (1000.0, 0.0, 0.1));
        let got = pocket_air(&s, air, &pocket, &frame, bg, 0.02);
        // p = (1e-4 · 102 325 + 5e-5 · 103 325) / 1.5e-4 = 15.39875 / 1.5e-4 = 102 658.33 Pa.
        assert_eq!(got.count, 2);
        assert!((got.volume - 1.5e-4).abs() < 1e-18, "{got:?}");
        assert!((got.mass - 2.4e-4).abs() < 1e-18, "{got:?}");
        assert!((got.pressure - 102_658.333_333).abs() < 1e-5, "{got:?}");
        assert!(!got.deck_wet);
        // Water 0.01 m under the deck wets it; the same frame moved 1 m aside finds no air.
        push(&mut s, (1.3, 1.09), water, fluid, (1000.0, 0.0, 0.1));
        assert!(pocket_air(&s, air, &pocket, &frame, bg, 0.02).deck_wet);
        let aside = BodyFrame {
            com_world: frame.com_world + Vec2::new(1.0, 0.0),
            ..frame
        };
        let none = pocket_air(&s, air, &pocket, &aside, bg, 0.02);
        assert_eq!((none.count, none.volume, none.deck_wet), (0, 0.0, false));
        assert!(none.pressure.is_nan());
    }

    #[test]
    fn the_pocket_is_sealed_from_the_keels_entry_until_it_leaks_or_the_deck_wets() {
        let sample = |t: f64, keels_under: bool, mass: f64, deck_wet: bool| PocketSample {
            t,
            keels_under,
            air: PocketAir {
                volume: 0.04,
                pressure: 1e5,
                mass,
                count: 100,
                deck_wet,
            },
        };
        let mut s = vec![
            sample(0.001, false, 1.0, false),
            sample(0.002, true, 1.0, false),
            sample(0.003, true, 0.99, false),
            sample(0.004, true, 1.015, false),
            sample(0.005, true, 0.97, false),
            sample(0.006, true, 0.97, true),
        ];
        let (span, why) = sealed_span(&s).unwrap();
        assert_eq!(span, 1..4);
        assert_eq!(
            why.as_deref(),
            Some("the air mass changed by -3.0 % at 5.0 ms")
        );
        s[4].air.mass = 1.0;
        let (span, why) = sealed_span(&s).unwrap();
        assert_eq!(span, 1..5);
        assert_eq!(why.as_deref(), Some("water reached the wet deck at 6.0 ms"));
        s[5].air.deck_wet = false;
        s[5].air.mass = 1.0;
        assert_eq!(sealed_span(&s).unwrap(), (1..6, None));
        s[3].keels_under = false;
        assert_eq!(sealed_span(&s).unwrap().0, 1..3);
        for x in &mut s {
            x.keels_under = false;
        }
        assert!(sealed_span(&s).is_none());
    }
}
