//! A cone or a sphere driven into calm water at constant speed, in 3D, against the von Kármán and
//! Wagner models of the wetted disc ([`crate::theory::entry3d`]): over a window, the vertical force
//! (1 ms mean) over Wagner's `F_W(t) = a p (V t)^{p−1} V²` lies between von Kármán's ratio and 1,
//! and so does the impulse over the window. The window opens when Wagner's wetted radius spans
//! [`WETTED_SPACINGS`] spacings (a disc fewer particles across is no disc for either model) and
//! closes at the run's end; for the sphere at the latest when Wagner's wetted radius reaches R/2,
//! beyond which the flat-disc models no longer hold. A body falling freely: its speed against the
//! momentum model of either ([`free_fall`]).

use crate::run::{Analysis, BodySeries, Run, smooth};
use crate::theory::entry3d::{AddedMass, Body, FreeFall, Model};
use airwater_case::{BodyShape, DofMotion};
use airwater_io::plot::{LinePlot, Series};
use anyhow::bail;

/// Wagner's wetted radius at the window's start, in spacings.
pub(super) const WETTED_SPACINGS: f64 = 6.0;

/// The entering body of `run`'s first body.
fn shape_of(run: &Run) -> anyhow::Result<Body> {
    Ok(match &run.case.bodies[0].shape {
        BodyShape::Cone(c) => Body::Cone {
            deadrise: (c.height / c.base_radius).atan(),
        },
        BodyShape::Sphere(s) => Body::Sphere { radius: s.radius },
        _ => bail!("{}: not a cone or a sphere", run.name),
    })
}

/// The entering body of `run`'s first body and its constant downward speed.
fn body_of(run: &Run) -> anyhow::Result<(Body, f64)> {
    let spec = &run.case.bodies[0];
    let speed = match &spec.motion.z {
        Some(DofMotion::Prescribed(p))
            if p.sine.is_none() && p.velocity.is_some_and(|v| v < 0.0) =>
        {
            -p.velocity.unwrap_or(0.0)
        }
        _ => bail!(
            "{}: the body is not driven down at a constant speed",
            run.name
        ),
    };
    Ok((shape_of(run)?, speed))
}

/// The checks of a cone or sphere driven into water (`cone-entry`, `sphere-entry`).
pub(super) fn constant_speed(run: &Run) -> Analysis {
    let (body, v) = body_of(run)?;
    let s = BodySeries::of(run)?;
    let rho = 1000.0;
    let t0 = run.contact_time(v);
    let (vk, wg) = (
        AddedMass::of(body, Model::VonKarman, rho),
        AddedMass::of(body, Model::Wagner, rho),
    );
    let zeta_at = |c: f64| body.penetration_at(Model::Wagner, c);
    let from = zeta_at(WETTED_SPACINGS * run.dx) / v;
    let last = s.t.last().copied().unwrap_or(0.0) - t0;
    let to = match body {
        Body::Sphere { radius } => last.min(zeta_at(0.5 * radius) / v),
        Body::Cone { .. } => last,
    };
    if to <= from {
        bail!(
            "{}: the run ends before the window opens at {:.1} ms",
            run.name,
            from * 1e3
        );
    }
    let f = smooth(&s.t, &s.fy, 1e-3);
    let (mut ratios, mut impulse, mut prev) = (Vec::new(), 0.0, None::<(f64, f64)>);
    let mut start = None;
    for i in 0..s.t.len() {
        let t = s.t[i] - t0;
        if t < from || t > to {
            continue;
        }
        ratios.push(f[i] / wg.constant_speed_force(v, t));
        if let Some((t1, f1)) = prev {
            impulse += 0.5 * (f1 + s.fy[i]) * (t - t1);
        }
        prev = Some((t, s.fy[i]));
        start.get_or_insert(t);
    }
    let (Some(start), Some((end, _))) = (start, prev) else {
        bail!("no force samples in the window");
    };
    // `∫ a p (V t)^{p−1} V² dt = a V^{p+1} t^p` over the samples' span.
    let impulse_of = |m: AddedMass| m.a * v.powf(m.p + 1.0) * (end.powf(m.p) - start.powf(m.p));
    let (i_vk, i_wg) = (impulse_of(vk), impulse_of(wg));
    let floor = vk.a / wg.a;
    let lo = ratios.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = ratios.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let span = format!("{:.1}–{:.1} ms after contact", start * 1e3, end * 1e3);
    let checks = vec![
        run.check(
            &format!("F / Wagner's F(t), {span} (1 ms mean)"),
            format!("{lo:.3} … {hi:.3}"),
            format!("{floor:.3} (von Kármán) … 1 (Wagner)"),
            "within",
            lo >= floor && hi <= 1.0,
        ),
        run.check(
            &format!("impulse of the vertical force, {span}"),
            format!("{impulse:.4} N s ({:.3} of Wagner's)", impulse / i_wg),
            format!("{i_vk:.4} (von Kármán) … {i_wg:.4} N s (Wagner)"),
            "within",
            i_vk < impulse && impulse < i_wg,
        ),
    ];
    Ok((
        checks,
        vec![force_plot(run, &s, &f, t0, (vk, wg), (from, end, v))?],
    ))
}

/// The force (1 ms mean `f`) against the two models' `F(t)`, with the window's start marked.
fn force_plot(
    run: &Run,
    s: &BodySeries,
    f: &[f64],
    t0: f64,
    (vk, wg): (AddedMass, AddedMass),
    (from, end, v): (f64, f64, f64),
) -> anyhow::Result<crate::check::Plot> {
    let curve = |m: AddedMass| {
        (1..=50)
            .map(|k| {
                let t = end * k as f64 / 50.0;
                (t * 1e3, m.constant_speed_force(v, t))
            })
            .collect::<Vec<_>>()
    };
    let measured = (0..s.t.len())
        .filter(|&i| s.t[i] >= t0)
        .map(|i| ((s.t[i] - t0) * 1e3, f[i]))
        .collect();
    let p = LinePlot::new(
        format!("{}: vertical force", run.name),
        "time since contact [ms]",
        "force [N]",
    )
    .with(Series::line("airwater (1 ms mean)", measured))
    .with(Series::dashed("von Kármán", curve(vk)))
    .with(Series::dashed("Wagner", curve(wg)))
    .with(Series::dashed(
        "window opens",
        vec![
            (from * 1e3, 0.0),
            (from * 1e3, wg.constant_speed_force(v, end)),
        ],
    ));
    run.plot("force.png", p)
}

/// The checks of a cone or sphere falling freely into water (`cone-drop`, `sphere-drop`), from its
/// contact with the still surface ([`Run::fall_contact_time`]): from when Wagner's wetted radius
/// spans [`WETTED_SPACINGS`] spacings to the run's end (for a cone at most until it reaches 0.9 of
/// the base radius, for a sphere R/2, as at constant speed), its downward speed within the momentum
/// model's band, Wagner's (slower) … von Kármán's ([`crate::theory::entry3d::FreeFall`], gravity
/// on the body), ±2 %; and at the window's last sample alone: the momentum the water has taken.
pub(super) fn free_fall(run: &Run) -> Analysis {
    let body = shape_of(run)?;
    let spec = &run.case.bodies[0];
    let Some(mass) = spec.mass_3d() else {
        bail!("{}: not a 3D body", run.name);
    };
    let s = BodySeries::of(run)?;
    let v_start = -spec.velocity[run.up()];
    let t0 = run.fall_contact_time(&s);
    let v0 = -crate::analysis::interpolate(&s.t, &s.vy, t0).unwrap_or(-v_start);
    let fall = |m| FreeFall {
        added: AddedMass::of(body, m, 1000.0),
        mass,
        v0,
        g: -run.case.physics.gravity[run.up()],
    };
    let (vk, wg) = (fall(Model::VonKarman), fall(Model::Wagner));
    let from = wg_time(&wg, WETTED_SPACINGS * run.dx, body);
    let to = match &spec.shape {
        BodyShape::Cone(c) => wg_time(&wg, 0.9 * c.base_radius, body),
        BodyShape::Sphere(s) => wg_time(&wg, 0.5 * s.radius, body),
        _ => f64::INFINITY,
    };
    let (tv, tol_v) = run.tol(0.02);
    let (mut inside, mut n, mut worst) = (0, 0, 0.0f64);
    let (mut measured, mut th_vk, mut th_wg) = (vec![], vec![], vec![]);
    // The last sample of the window: (t, speed, Wagner's, von Kármán's).
    let mut last = None;
    for i in 0..s.t.len() {
        let t = s.t[i] - t0;
        if t < 0.0 || t > to {
            continue;
        }
        let (a, b, v) = (vk.state(t).v, wg.state(t).v, -s.vy[i]);
        if t >= from {
            n += 1;
            let (lo, hi) = (b * (1.0 - tv), a * (1.0 + tv));
            if (lo..=hi).contains(&v) {
                inside += 1;
            } else {
                worst = worst.max((v - lo).min(0.0).abs().max((v - hi).max(0.0)));
            }
            last = Some((t, v, b, a));
        }
        measured.push((t * 1e3, v));
        th_vk.push((t * 1e3, a));
        th_wg.push((t * 1e3, b));
    }
    let mut checks = vec![run.check(
        &format!(
            "downward speed, {:.1} ms after contact to the end",
            from * 1e3
        ),
        format!("{inside} of {n} samples inside (worst {worst:.3} m/s out)"),
        "Wagner … von Kármán (momentum model)".into(),
        &tol_v,
        n > 0 && inside == n,
    )];
    // The momentum the water has taken by the window's end, as the speed left.
    if let Some((t, v, b, a)) = last {
        checks.push(run.check(
            &format!("downward speed at the window's end, {:.1} ms", t * 1e3),
            format!("{v:.3} m/s"),
            format!("{b:.3} (Wagner) … {a:.3} m/s (von Kármán)"),
            &tol_v,
            b * (1.0 - tv) <= v && v <= a * (1.0 + tv),
        ));
    }
    let p = LinePlot::new(
        format!("{}: downward speed", run.name),
        "time since contact [ms]",
        "speed [m/s]",
    )
    .with(Series::line("airwater", measured))
    .with(Series::dashed("von Kármán", th_vk))
    .with(Series::dashed("Wagner", th_wg));
    Ok((checks, vec![run.plot("velocity.png", p)?]))
}

/// When the free fall `wg` (Wagner's) has wetted `body` to the radius `c` \[s\] (within 10 s).
fn wg_time(wg: &FreeFall, c: f64, body: Body) -> f64 {
    let zeta = body.penetration_at(Model::Wagner, c);
    crate::theory::bisect(|t| wg.penetration(t) - zeta, 0.0, 10.0)
}
