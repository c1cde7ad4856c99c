//! The wedge entering calm water at constant speed V = 6.15 m/s (deadrise 30°, breadth 0.5 m):
//! the force coefficient `F/(ρ V³ t)` from 20 to 90 % of the chine wetting (1 ms mean) lies
//! between von Kármán's `π cot²β` and Wagner's `(π³/4) cot²β` ([`crate::theory::wedge`]), and the
//! ringing of the force ([`crate::analysis::force_noise`]).

use crate::run::{Analysis, BodySeries, Run, smooth};
use crate::theory::wedge;
use airwater_io::plot::{LinePlot, Series};
use anyhow::bail;

/// The checks of the wedge at constant speed, with air (`wedge-constant-speed`) or without.
pub(super) fn constant_speed(run: &Run) -> Analysis {
    let s = BodySeries::of(run)?;
    let (v, rho, beta) = (6.15, 1000.0, 30f64.to_radians());
    let t0 = run.contact_time(v);
    let vk = wedge::EntryModel::VonKarman.force_coefficient(beta);
    let wg = wedge::EntryModel::Wagner.force_coefficient(beta);
    let t_chine = wedge::EntryModel::Wagner.chine_wetting_time(v, 0.5, beta);
    let f = smooth(&s.t, &s.fy, 1e-3);
    let mut coeff = Vec::new();
    for i in 0..s.t.len() {
        let t = s.t[i] - t0;
        if t > 0.0 {
            coeff.push((t * 1e3, f[i] / (rho * v.powi(3) * t)));
        }
    }
    let window: Vec<f64> = coeff
        .iter()
        .filter(|(t, _)| *t >= 0.2e3 * t_chine && *t <= 0.9e3 * t_chine)
        .map(|p| p.1)
        .collect();
    if window.is_empty() {
        bail!("no force samples between 20 % and 90 % of the chine wetting");
    }
    let lo = window.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = window.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mean = window.iter().sum::<f64>() / window.len() as f64;
    let checks = vec![
        run.check(
            "F/(ρV³t), 20–90 % of chine wetting (1 ms mean)",
            format!("{lo:.2} … {hi:.2} (mean {mean:.2})"),
            format!("{vk:.2} (von Kármán) … {wg:.2} (Wagner)"),
            "within",
            lo >= vk && hi <= wg,
        ),
        run.force_noise_check(&s, t0),
    ];
    let tmax = coeff.last().map_or(30.0, |c| c.0);
    let p = LinePlot::new(
        format!("{}: force coefficient", run.name),
        "time since the keel touched [ms]",
        "F/(ρ V³ t)",
    )
    .with(Series::line("airwater (1 ms mean)", coeff))
    .with(Series::dashed("von Kármán", vec![(0.0, vk), (tmax, vk)]))
    .with(Series::dashed("Wagner", vec![(0.0, wg), (tmax, wg)]))
    .with(Series::dashed(
        "Wagner chine wetting",
        vec![(t_chine * 1e3, 0.0), (t_chine * 1e3, 1.5 * wg)],
    ));
    Ok((checks, vec![run.plot("force_coefficient.png", p)?]))
}
