//! The wedge dropped at 6.15 m/s (Zhao, Faltinsen & Aarsnes 1997: β = 30°, B = 0.5 m, 241 kg/m):
//! its downward speed up to the chine wetting within the momentum model's Wagner … von Kármán band,
//! and its peak vertical force between the two models' peaks ([`crate::theory::wedge::FreeFall`]),
//! and the ringing of that force ([`crate::analysis::force_noise`]).

use crate::run::{Analysis, BodySeries, Run, smooth};
use crate::theory::wedge;
use airwater_io::plot::{LinePlot, Series};

/// The checks of the wedge in free fall, with air (`wedge`) or without (`wedge-no-air`).
pub(super) fn free_fall(run: &Run) -> Analysis {
    let s = BodySeries::of(run)?;
    let t0 = run.contact_time(6.15);
    // Speed (downward) at contact: the entry speed plus gravity's gain before it.
    let v_contact = -crate::analysis::interpolate(&s.t, &s.vy, t0).unwrap_or(-6.15);
    let model = |m| wedge::FreeFall {
        v0: v_contact,
        ..wedge::FreeFall::zhao_faltinsen_aarsnes(m)
    };
    let (vk, wg) = (
        model(wedge::EntryModel::VonKarman),
        model(wedge::EntryModel::Wagner),
    );
    let t_chine = wg.chine_wetting_time();
    let (mut inside, mut n, mut worst) = (0, 0, 0.0f64);
    let (mut meas_v, mut th_vk, mut th_wg, mut meas_f, mut f_vk, mut f_wg) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    let f = smooth(&s.t, &s.fy, 0.5e-3);
    let (tv, tol_v) = run.tol(0.02);
    let (tf, tol_f) = run.tol(0.1);
    let mut peak = 0.0f64;
    for i in 0..s.t.len() {
        let t = s.t[i] - t0;
        if t < 0.0 {
            continue;
        }
        let (a, b) = (vk.state(t), wg.state(t));
        let v = -s.vy[i];
        if t <= t_chine {
            n += 1;
            let (lo, hi) = (b.v * (1.0 - tv), a.v * (1.0 + tv));
            if v >= lo && v <= hi {
                inside += 1;
            } else {
                worst = worst.max(((v - lo).min(0.0)).abs().max((v - hi).max(0.0)));
            }
            peak = peak.max(f[i]);
        }
        let tm = t * 1e3;
        meas_v.push((tm, v));
        th_vk.push((tm, a.v));
        th_wg.push((tm, b.v));
        meas_f.push((tm, f[i] / 1e3));
        f_vk.push((tm, a.force / 1e3));
        f_wg.push((tm, b.force / 1e3));
    }
    let pk = |m: &wedge::FreeFall| {
        let times: Vec<f64> = (0..400)
            .map(|i| i as f64 * m.chine_wetting_time() / 399.0)
            .collect();
        m.series(&times).iter().map(|s| s.force).fold(0.0, f64::max)
    };
    let (pk_vk, pk_wg) = (pk(&vk), pk(&wg));
    let checks = vec![
        run.check(
            "velocity up to the chine wetting",
            format!("{inside} of {n} samples inside (worst {worst:.3} m/s out)"),
            "Wagner … von Kármán".into(),
            &tol_v,
            n > 0 && inside == n,
        ),
        run.check(
            "peak vertical force up to the chine wetting",
            format!("{:.1} kN/m", peak / 1e3),
            format!("{:.1} … {:.1} kN/m", pk_vk / 1e3, pk_wg / 1e3),
            &tol_f,
            peak >= (1.0 - tf) * pk_vk && peak <= (1.0 + tf) * pk_wg,
        ),
        run.force_noise_check(&s, t0),
    ];
    // The measured curve against the two models', over the time since the keel touched.
    let keel_plot = |what: &str, y: &str| {
        let x = "time since the keel touched [ms]";
        LinePlot::new(format!("{}: {what}", run.name), x, y)
    };
    let pv = keel_plot("velocity", "downward speed [m/s]")
        .with(Series::line("airwater", meas_v))
        .with(Series::dashed("von Kármán momentum model", th_vk))
        .with(Series::dashed("Wagner momentum model", th_wg));
    let pf = keel_plot("vertical force", "force [kN/m]")
        .with(Series::line("airwater (0.5 ms mean)", meas_f))
        .with(Series::dashed("von Kármán", f_vk))
        .with(Series::dashed("Wagner", f_wg));
    Ok((
        checks,
        vec![run.plot("velocity.png", pv)?, run.plot("force.png", pf)?],
    ))
}
