//! `airwater validate [--quick] [--out DIR] [CASE...]`: runs the paper's cases (Yan, Monaghan,
//! Valizadeh & Xu 2015), compares each with its theory from
//! `airwater_core::theory`, and writes `DIR/report.md` with a table (quantity, measured, theory,
//! tolerance, pass/fail), the resolution and run time of each case, and PNG plots of measured
//! against theory. Prints the table; exits 1 if any comparison fails.
//!
//! `--quick` runs coarse resolutions (stated in the report) with every relative tolerance widened by
//! `(dx_quick / dx_case)^0.7` ([`quick_widening`]: the slowest convergence measured), so that a
//! quick failure says more than "coarse"; the default resolutions are the case files'.
//!
//! The catamaran's air pocket (`catamaran`): in each snapshot, the air particles between the side
//! hulls' inner faces and below the wet deck in the body's frame (its pose from `bodies.csv`,
//! interpolated; the shape's [`Pocket`]) give the volume `V = Σ m/ρ`, the volume-weighted mean
//! absolute pressure p (gauge + `physics.background_pressure`) and the air mass `Σ m`
//! (`DIR/catamaran/pocket.csv`). The pocket is sealed from the first snapshot with both keels under
//! the still water (the top of the first region) until water comes within a dx of the deck's
//! underside, a keel leaves the water, or the air mass differs by more than 2 % from its value at
//! sealing (air escaping under a keel, or drawn in); `p V^1.4` over the sealed samples is compared with
//! its first value (at least 3 samples).

use crate::EXIT_FAILED;
use crate::run::{Start, execute};
use airwater_case::hulls::{BodyFrame, Pocket};
use airwater_core::theory::{bubble, piston::Piston, pocket, wedge};
use airwater_core::{Vector, analysis};
use airwater_io::plot::{LinePlot, Series};
use airwater_io::snapshot_read::{Kind, Snapshot, SnapshotReader};
use anyhow::{Context, Result, bail};
use clap::Args;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `airwater validate`.
#[derive(Args, Debug)]
pub struct ValidateArgs {
    /// Cases to validate (default: all of the paper's cases).
    pub cases: Vec<String>,
    /// Coarse resolutions: the whole suite in minutes.
    #[arg(long)]
    pub quick: bool,
    /// Output directory (default `out/validate`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a key of every case by its dotted path (repeatable), after `--quick`'s dx: a
    /// resolution study (`--set resolution.dx=0.0025`) or a method option
    /// (`--set physics.pressure_reference=minimum`). The report lists them.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Print only the table.
    #[arg(long)]
    pub quiet: bool,
    /// Compare the runs already in the output directory (left by an earlier `validate` with the
    /// same options) instead of running them again; their run times are those of that run.
    #[arg(long)]
    pub reuse: bool,
}

const ALL: &[&str] = &[
    "wedge-constant-speed-no-air",
    "wedge-constant-speed",
    "wedge-no-air",
    "wedge",
    "piston",
    "bubble",
    "catamaran-no-air",
    "catamaran",
];

/// The `--quick` resolution of a case [m].
fn quick_dx(case: &str) -> f64 {
    match case {
        "piston" => 0.01,
        "bubble" | "catamaran" | "catamaran-no-air" => 0.02,
        _ => 0.01,
    }
}

/// One comparison.
struct Check {
    case: String,
    quantity: String,
    measured: String,
    theory: String,
    tolerance: String,
    pass: bool,
}

/// What a case run left for the comparisons.
struct CaseRun {
    name: String,
    dir: PathBuf,
    dx: f64,
    seconds: f64,
    particles: usize,
    status: String,
    /// Boundary crossings of the whole run (`summary.json`), if it wrote them.
    crossings: Option<u64>,
    case: airwater_case::Case,
    /// What every relative tolerance is multiplied by: 1, or with `--quick` [`quick_widening`].
    widen: f64,
}

impl CaseRun {
    /// A relative tolerance `frac` for this run (widened with `--quick`) and its text, `±x %`.
    fn tol(&self, frac: f64) -> (f64, String) {
        let f = frac * self.widen;
        (f, format!("±{} %", percent(f)))
    }
}

/// `100 f` with the digits it needs (2, 3.2, 26).
fn percent(f: f64) -> String {
    let p = 100.0 * f;
    if (p - p.round()).abs() < 1e-9 || p >= 10.0 {
        format!("{p:.0}")
    } else {
        format!("{p:.1}")
    }
}

/// The order at which `--quick` widens the tolerances: the slowest convergence measured among the
/// paper's cases, the piston's period error (+1.5, +2.4, +4.0 % at dx = 0.0025, 0.005, 0.01: order
/// 0.7; the bubble's start and nose converge at about 0.8 from R/10 to R/20).
const QUICK_ORDER: f64 = 0.7;

/// With `--quick`, every relative tolerance is multiplied by `(dx_quick / dx_case)^0.7`: the error
/// a check allows at the case's own resolution, grown as the slowest measured convergence would
/// grow it at the coarse one (wedges × 1.62, piston, bubble and catamaran × 2.64). Band checks with
/// no tolerance ("within", "< 1", "earlier", counts) are not widened.
fn quick_widening(dx_quick: f64, dx_case: f64) -> f64 {
    (dx_quick / dx_case).powf(QUICK_ORDER).max(1.0)
}

/// Runs `airwater validate`.
pub fn main(args: ValidateArgs) -> ExitCode {
    match validate(&args) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(EXIT_FAILED),
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(crate::EXIT_BAD_INPUT)
        }
    }
}

fn validate(args: &ValidateArgs) -> Result<bool> {
    let names: Vec<String> = if args.cases.is_empty() {
        ALL.iter().map(|s| s.to_string()).collect()
    } else {
        args.cases.clone()
    };
    for n in &names {
        if !ALL.contains(&n.as_str()) {
            bail!(
                "`{n}` is not one of the validated cases: {}",
                ALL.join(", ")
            );
        }
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/validate"));
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut runs: Vec<CaseRun> = Vec::new();
    for name in &names {
        let mut overrides = Vec::new();
        if args.quick {
            overrides.push(format!("resolution.dx={}", quick_dx(name)));
        }
        overrides.extend(args.set.iter().cloned());
        overrides.push("output.snapshots=vtu".to_string());
        let case = airwater_case::load(name, &overrides)?;
        let built = case.build()?;
        let particles = built.simulation.len();
        let widen = if args.quick {
            // The dx the run has (a `--set resolution.dx` after `--quick` wins) over the case's own.
            quick_widening(
                case.resolution.dx,
                airwater_case::load(name, &[])?.resolution.dx,
            )
        } else {
            1.0
        };
        let dir = out.join(name);
        if !args.quiet {
            eprintln!(
                "validate: {name} at dx = {} m ({particles} fluid particles)",
                case.resolution.dx
            );
        }
        let started = Instant::now();
        if !args.reuse {
            let _ = execute(Start::fresh(case.clone(), built, dir.clone()), true);
        }
        let summary: serde_json::Value = std::fs::read_to_string(dir.join("summary.json"))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .unwrap_or_default();
        let status = match (summary["status"].as_str(), summary["reason"].as_str()) {
            (Some("completed"), _) => "completed".to_string(),
            (Some(s), Some(r)) => format!("{s}: {r}"),
            (Some(s), None) => s.to_string(),
            _ => "no summary.json".to_string(),
        };
        runs.push(CaseRun {
            name: name.clone(),
            dx: case.resolution.dx,
            dir,
            seconds: match summary["wall_seconds"].as_f64() {
                Some(s) if args.reuse => s,
                _ => started.elapsed().as_secs_f64(),
            },
            particles,
            status,
            crossings: summary["results"]["crossings"].as_u64(),
            case,
            widen,
        });
    }
    let mut checks = Vec::new();
    let mut plots: Vec<(String, String)> = Vec::new();
    for run in &runs {
        let result = match run.name.as_str() {
            "wedge-constant-speed" | "wedge-constant-speed-no-air" => constant_speed(run),
            "wedge" | "wedge-no-air" => free_fall(run),
            "piston" => piston(run),
            "bubble" => bubble_rise(run),
            _ => catamaran(run),
        };
        match result {
            Ok((c, p)) => {
                checks.extend(c);
                plots.extend(p);
            }
            Err(e) => checks.push(Check {
                case: run.name.clone(),
                quantity: "analysis".into(),
                measured: format!("{e:#}"),
                theory: "—".into(),
                tolerance: "—".into(),
                pass: false,
            }),
        }
    }
    checks.extend(pairs(&runs));
    let report = report(&runs, &checks, &plots, args.quick, &args.set);
    let path = out.join("report.md");
    std::fs::write(&path, &report).with_context(|| format!("cannot write {}", path.display()))?;
    println!("{}", table(&checks));
    println!("report: {}", path.display());
    Ok(checks.iter().all(|c| c.pass))
}

/// `bodies.csv` of a run as columns of its first body.
struct BodySeries {
    t: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    theta: Vec<f64>,
    vy: Vec<f64>,
    fy: Vec<f64>,
}

fn body_series(run: &CaseRun) -> Result<BodySeries> {
    let path = run.dir.join("bodies.csv");
    let mut r =
        csv::Reader::from_path(&path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut s = BodySeries {
        t: vec![],
        x: vec![],
        y: vec![],
        theta: vec![],
        vy: vec![],
        fy: vec![],
    };
    for row in r.records() {
        let row = row?;
        let num = |i: usize| -> Result<f64> {
            Ok(row
                .get(i)
                .context("short row in bodies.csv")?
                .parse::<f64>()?)
        };
        s.t.push(num(0)?);
        s.x.push(num(2)?);
        s.y.push(num(3)?);
        s.theta.push(num(4)?);
        s.vy.push(num(6)?);
        s.fy.push(num(11)?);
    }
    if s.t.len() < 3 {
        bail!("bodies.csv of {} has {} rows", run.name, s.t.len());
    }
    Ok(s)
}

/// Centred moving average over `width` [s].
fn smooth(t: &[f64], y: &[f64], width: f64) -> Vec<f64> {
    (0..t.len())
        .map(|i| {
            let (mut s, mut n) = (0.0, 0.0);
            for j in 0..t.len() {
                if (t[j] - t[i]).abs() <= 0.5 * width {
                    s += y[j];
                    n += 1.0;
                }
            }
            s / n
        })
        .collect()
}

/// The water's still surface: the top of the first region [m].
fn still_water_level(run: &CaseRun) -> f64 {
    run.case.regions[0]
        .rectangle
        .as_ref()
        .map_or(1.0, |r| r.max[1])
}

/// When the keel, starting at the body's reference point and falling at `speed` [m/s], reaches the
/// still surface [s].
fn contact_time(run: &CaseRun, speed: f64) -> f64 {
    (run.case.bodies[0].position[1] - still_water_level(run)) / speed
}

fn plot(run: &CaseRun, file: &str, p: LinePlot) -> Result<(String, String)> {
    let path = run.dir.join(file);
    p.write_png(&path, 900, 560)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok((run.name.clone(), format!("{}/{}", run.name, file)))
}

type Analysis = Result<(Vec<Check>, Vec<(String, String)>)>;

fn check(run: &CaseRun, q: &str, m: String, th: String, tol: &str, pass: bool) -> Check {
    Check {
        case: run.name.clone(),
        quantity: q.into(),
        measured: m,
        theory: th,
        tolerance: tol.into(),
        pass,
    }
}

fn constant_speed(run: &CaseRun) -> Analysis {
    let s = body_series(run)?;
    let (v, rho, beta) = (6.15, 1000.0, 30f64.to_radians());
    let t0 = contact_time(run, v);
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
    let checks = vec![check(
        run,
        "F/(ρV³t), 20–90 % of chine wetting (1 ms mean)",
        format!("{lo:.2} … {hi:.2} (mean {mean:.2})"),
        format!("{vk:.2} (von Kármán) … {wg:.2} (Wagner)"),
        "within",
        lo >= vk && hi <= wg,
    )];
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
    Ok((checks, vec![plot(run, "force_coefficient.png", p)?]))
}

fn free_fall(run: &CaseRun) -> Analysis {
    let s = body_series(run)?;
    let t0 = contact_time(run, 6.15);
    // Speed (downward) at contact: the entry speed plus gravity's gain before it.
    let v_contact = -analysis::interpolate(&s.t, &s.vy, t0).unwrap_or(-6.15);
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
        check(
            run,
            "velocity up to the chine wetting",
            format!("{inside} of {n} samples inside (worst {worst:.3} m/s out)"),
            "Wagner … von Kármán".into(),
            &tol_v,
            n > 0 && inside == n,
        ),
        check(
            run,
            "peak vertical force up to the chine wetting",
            format!("{:.1} kN/m", peak / 1e3),
            format!("{:.1} … {:.1} kN/m", pk_vk / 1e3, pk_wg / 1e3),
            &tol_f,
            peak >= (1.0 - tf) * pk_vk && peak <= (1.0 + tf) * pk_wg,
        ),
    ];
    let pv = LinePlot::new(
        format!("{}: velocity", run.name),
        "time since the keel touched [ms]",
        "downward speed [m/s]",
    )
    .with(Series::line("airwater", meas_v))
    .with(Series::dashed("von Kármán momentum model", th_vk))
    .with(Series::dashed("Wagner momentum model", th_wg));
    let pf = LinePlot::new(
        format!("{}: vertical force", run.name),
        "time since the keel touched [ms]",
        "force [kN/m]",
    )
    .with(Series::line("airwater (0.5 ms mean)", meas_f))
    .with(Series::dashed("von Kármán", f_vk))
    .with(Series::dashed("Wagner", f_wg));
    Ok((
        checks,
        vec![plot(run, "velocity.png", pv)?, plot(run, "force.png", pf)?],
    ))
}

fn piston(run: &CaseRun) -> Analysis {
    let s = body_series(run)?;
    let spec = &run.case.bodies[0];
    let half = match &spec.shape {
        airwater_case::BodyShape::Rectangle(r) => 0.5 * r.height,
        _ => 0.025,
    };
    let x: Vec<f64> = s.y.iter().map(|y| y - half).collect();
    let theory = Piston::new(
        spec.mass.unwrap_or(10.0),
        run.case.domain.max[0] - run.case.domain.min[0],
        x[0],
        spec.velocity[1],
    );
    let period = theory.period();
    let mut checks = Vec::new();
    let osc = analysis::oscillation(
        &s.t,
        &x,
        0.1 * (x[0] - theory.equilibrium()).abs().max(1e-4),
    );
    let (tp, tol_p) = run.tol(0.02);
    let (tm, tol_m) = run.tol(0.01);
    let (ta, _) = run.tol(0.1);
    match &osc {
        Some(o) if o.cycles() >= 1 => {
            checks.push(check(
                run,
                "period",
                format!("{:.2} ms", o.period * 1e3),
                format!("{:.2} ms", period * 1e3),
                &tol_p,
                (o.period / period - 1.0).abs() < tp,
            ));
            let mean = analysis::time_mean(&s.t, &x).unwrap_or(f64::NAN);
            let xe = theory.equilibrium();
            checks.push(check(
                run,
                "mean column length",
                format!("{mean:.4} m"),
                format!("{xe:.4} m (equilibrium)"),
                &tol_m,
                (mean / xe - 1.0).abs() < tm,
            ));
            let decay = o.decay_ratio(o.amplitudes.len().min(3).saturating_sub(1));
            checks.push(check(
                run,
                "amplitude kept over the cycles run (up to 3)",
                decay.map_or("—".into(), |d| format!("{:.1} %", 100.0 * d)),
                "100 %".into(),
                &format!("loss < {} %", percent(ta)),
                decay.is_some_and(|d| d > 1.0 - ta),
            ));
        }
        _ => checks.push(check(
            run,
            "period",
            "no full oscillation".into(),
            format!("{:.2} ms", period * 1e3),
            &tol_p,
            false,
        )),
    }
    let leaked = air_above_piston(run, &s, half)?;
    checks.push(check(
        run,
        "air particles past the piston (most in any snapshot)",
        format!("{leaked}"),
        "0".into(),
        "0",
        leaked == 0,
    ));
    let th = theory.trajectory(&s.t);
    let p = LinePlot::new(
        "piston: air column length",
        "time [s]",
        "column length X [m]",
    )
    .with(Series::line(
        "airwater",
        s.t.iter().zip(&x).map(|(&t, &x)| (t, x)).collect(),
    ))
    .with(Series::dashed(
        "adiabatic energy integral",
        th.iter().map(|p| (p.t, p.x)).collect(),
    ));
    Ok((checks, vec![plot(run, "column.png", p)?]))
}

/// The most air particles above the piston's underside (its centre `s.y` less `half`, at the
/// body sample nearest each snapshot) in any snapshot: air that leaked past the piston.
fn air_above_piston(run: &CaseRun, s: &BodySeries, half: f64) -> Result<usize> {
    let rd = airwater_io::run_dir::RunDir::open(&run.dir).map_err(|e| anyhow::anyhow!("{e}"))?;
    let Some(air) = rd.fluids.iter().position(|f| f.name == "air") else {
        return Ok(0);
    };
    let (mut reader, mut snap) = (SnapshotReader::new(), Snapshot::default());
    let mut most = 0;
    for e in &rd.snapshots {
        reader
            .read(&e.path, e.time, &mut snap)
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let k = s.t.partition_point(|&t| t < snap.time).min(s.t.len() - 1);
        let underside = s.y[k] - half;
        let n = (0..snap.len())
            .filter(|&i| {
                snap.kind[i] == Kind::Fluid
                    && snap.fluid[i] == air as i32
                    && snap.pos[i].y > underside
            })
            .count();
        most = most.max(n);
    }
    Ok(most)
}

/// The bubble in one snapshot.
#[derive(Clone, Copy, Debug)]
struct BubbleSample {
    t: f64,
    /// Centroid of all air [m].
    centroid_x: f64,
    centroid: f64,
    /// Rise speeds of the centroid and the nose [m/s] (`analysis::derivative` over the samples).
    centroid_vy: f64,
    nose_vy: f64,
    /// Height of the main body's highest particle [m].
    nose: f64,
    /// Radius of the circle fitted to the main body's upper surface within a radius `R` of its
    /// centroid's x [m] (NaN if no fit).
    nose_radius: f64,
    /// Share of the air in the main body (the largest group of air particles within 1.5 dx of
    /// each other).
    main: f64,
    /// Air particles farther than 2 R from the centroid of all air.
    left_behind: usize,
}

fn bubble_samples(run: &CaseRun, radius: f64) -> Result<Vec<BubbleSample>> {
    let rd = airwater_io::run_dir::RunDir::open(&run.dir).map_err(|e| anyhow::anyhow!("{e}"))?;
    let air = rd
        .fluids
        .iter()
        .position(|f| f.name == "air")
        .context("no air in the bubble case")? as i32;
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
        let mean = |p: &[Vector]| p.iter().copied().sum::<Vector>() / p.len() as f64;
        let c = mean(&pts);
        let labels = analysis::clusters(&pts, 1.5 * dx);
        let main: Vec<_> = pts
            .iter()
            .zip(&labels)
            .filter(|&(_, &l)| l == 0)
            .map(|(p, _)| *p)
            .collect();
        let mc = mean(&main);
        // The upper surface: the highest main-body particle of each lattice column near the axis.
        let mut tops: std::collections::BTreeMap<i64, Vector> = Default::default();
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
            nose_radius: analysis::fit_circle(&tops).map_or(f64::NAN, |c| c.radius),
            main: main.len() as f64 / pts.len() as f64,
            left_behind: pts
                .iter()
                .filter(|p| (**p - c).length() > 2.0 * radius)
                .count(),
        });
    }
    let t: Vec<f64> = out.iter().map(|b| b.t).collect();
    let vc = analysis::derivative(&t, &out.iter().map(|b| b.centroid).collect::<Vec<_>>());
    let vn = analysis::derivative(&t, &out.iter().map(|b| b.nose).collect::<Vec<_>>());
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
fn bubble_rise(run: &CaseRun) -> Analysis {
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
    let (lo, hi) = (Vector::from(tank.min), Vector::from(tank.max));
    // Where the bubble starts at t = 0 (it drifts up during the settling before).
    let centre = b.first().map_or(Vector::from(circle.center), |b| {
        Vector::new(b.centroid_x, b.centroid)
    });
    let a0 = bubble::initial_acceleration_in_tank(lo, hi, centre, radius, 1000.0, 1.2, g);
    let open = bubble::initial_acceleration(1000.0, 1.2, g);
    let window = bubble::fit_window(radius, g);
    let fit = analysis::fit_polynomial_in_window(&t, &yc, 0.0, window, 2);
    let (ta, tol_a) = run.tol(0.1);
    let (tu, tol_u) = run.tol(0.2);
    let mut checks = vec![check(
        run,
        "initial centroid acceleration",
        fit.as_ref()
            .map_or("—".into(), |f| format!("{:.2} m/s²", f.acceleration())),
        format!("{a0:.2} m/s² in this tank ({open:.2} in open water)"),
        &tol_a,
        fit.as_ref()
            .is_some_and(|f| (f.acceleration() / a0 - 1.0).abs() < ta),
    )];
    let n = b.len();
    let mut cap = None;
    if n >= 8 {
        let late = &b[3 * n / 4..];
        let (tl, yl): (Vec<f64>, Vec<f64>) = late.iter().map(|b| (b.t, b.nose)).unzip();
        let v = analysis::fit_polynomial(&tl, &yl, 1).map_or(f64::NAN, |f| f.coeffs[1]);
        let rc: Vec<f64> = late
            .iter()
            .map(|b| b.nose_radius)
            .filter(|r| r.is_finite())
            .collect();
        let rc = rc.iter().sum::<f64>() / rc.len().max(1) as f64;
        let u = bubble::cap_rise_speed(rc, g);
        cap = Some((late[0].t, u));
        let main = late.iter().map(|b| b.main).fold(1.0, f64::min);
        checks.push(check(
            run,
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
    checks.push(check(
        run,
        "air particles left behind (> 2 R from the centroid) at the end",
        format!("{last}"),
        "—".into(),
        "reported",
        true,
    ));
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
    let mut plots = vec![plot(run, "centroid.png", p)?];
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
    plots.push(plot(run, "rise.png", p)?);
    plots.extend(shapes(run, 4)?);
    Ok((checks, plots))
}

/// Pictures of the fluids at `count` snapshots spread over the run, into `shapes/`.
fn shapes(run: &CaseRun, count: usize) -> Result<Vec<(String, String)>> {
    use airwater_io::render::{PictureOptions, Size, select_frames, write_pictures};
    let rd = airwater_io::run_dir::RunDir::open(&run.dir).map_err(|e| anyhow::anyhow!("{e}"))?;
    let options = PictureOptions {
        size: Size::Width(600),
        ..Default::default()
    };
    let frames = select_frames(&rd.snapshots, &[], count);
    let written = write_pictures(&rd, &options, &frames, &run.dir.join("shapes"))
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(written
        .iter()
        .filter_map(|p| p.file_name())
        .map(|f| {
            (
                run.name.clone(),
                format!("{}/shapes/{}", run.name, f.to_string_lossy()),
            )
        })
        .collect())
}

fn catamaran(run: &CaseRun) -> Analysis {
    let s = body_series(run)?;
    let p = LinePlot::new(
        format!("{}: vertical force", run.name),
        "time [s]",
        "force [kN/m]",
    )
    .with(Series::line(
        "airwater",
        s.t.iter().zip(&s.fy).map(|(&t, &f)| (t, f / 1e3)).collect(),
    ));
    let mut plots = vec![plot(run, "force.png", p)?];
    // Boundary crossings of the whole run (any fluid particle through the hull or a wall).
    let crossings = run.crossings;
    let mut checks = vec![check(
        run,
        "particles across the hull or a wall",
        crossings.map_or("— (no summary.json)".into(), |n| n.to_string()),
        "0".into(),
        "0",
        crossings == Some(0),
    )];
    if run.case.fluids.iter().any(|f| f.name == "air") {
        let (c, p) = air_pocket(run, &s)?;
        checks.extend(c);
        plots.extend(p);
    }
    Ok((checks, plots))
}

/// The air in a catamaran's pocket in one snapshot.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct PocketAir {
    /// Volume `Σ m/ρ` of the air particles in the pocket [m²/m].
    volume: f64,
    /// Their volume-weighted mean absolute pressure `Σ (m/ρ)(p + P_bg) / V` [Pa].
    pressure: f64,
    /// Their mass `Σ m` [kg/m].
    mass: f64,
    /// Their number.
    count: usize,
    /// Whether another fluid's particle lies between the hulls within `reach` below the wet deck.
    deck_wet: bool,
}

/// The particles of fluid `air` of `snap` inside `pocket`, with the body at `frame`: their volume,
/// mean absolute pressure (gauge + `background` [Pa]) and mass; and whether a particle of another
/// fluid is between the hulls less than `reach` [m] below the deck's underside (or up to `reach`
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

/// A snapshot's pocket: its time [s], whether both keels are below the still water, and its air.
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
fn sealed_span(samples: &[PocketSample]) -> Option<(std::ops::Range<usize>, Option<String>)> {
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
    run: &CaseRun,
    samples: &[PocketSample],
    sealed: Option<std::ops::Range<usize>>,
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

/// The catamaran's air pocket from the snapshots (the body's pose from `bodies.csv`, interpolated to
/// each snapshot's time), and `p V^γ` while it is sealed against the adiabat.
fn air_pocket(run: &CaseRun, s: &BodySeries) -> Analysis {
    let gamma = 1.4;
    let spec = &run.case.bodies[0];
    let pocket = Pocket::of(spec).context("the body is not a catamaran")?;
    let rd = airwater_io::run_dir::RunDir::open(&run.dir).map_err(|e| anyhow::anyhow!("{e}"))?;
    let air = rd
        .fluids
        .iter()
        .position(|f| f.name == "air")
        .context("no air in the catamaran case")? as i32;
    let (level, background) = (still_water_level(run), run.case.background_pressure());
    let (mut reader, mut snap) = (SnapshotReader::new(), Snapshot::default());
    let mut samples = Vec::new();
    for e in &rd.snapshots {
        reader
            .read(&e.path, e.time, &mut snap)
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let at = |y: &[f64]| analysis::interpolate(&s.t, y, snap.time);
        let (Some(x), Some(y), Some(theta)) = (at(&s.x), at(&s.y), at(&s.theta)) else {
            continue;
        };
        if snap.mass.iter().any(|m| m.is_nan()) {
            bail!(
                "{} has no particle masses (a snapshot written before the `mass` field)",
                e.path.display()
            );
        }
        let frame = BodyFrame::new(spec, Vector::new(x, y), theta);
        samples.push(PocketSample {
            t: snap.time,
            keels_under: pocket.keels().iter().all(|&k| frame.to_world(k).y < level),
            air: pocket_air(&snap, air, &pocket, &frame, background, run.dx),
        });
    }
    let span = sealed_span(&samples);
    write_pocket_csv(run, &samples, span.as_ref().map(|s| s.0.clone()))?;
    let (tp, tol_p) = run.tol(0.05);
    let Some((span, why)) = span else {
        return Ok((
            vec![check(
                run,
                "pocket p V^1.4 while sealed",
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
        checks.push(check(
            run,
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
        checks.push(check(
            run,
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
    checks.push(check(
        run,
        "pocket while sealed",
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
    // The plot: the sealed samples, the adiabat through the first, and for context the samples
    // before the keels entered and a few after the sealing ended.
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
    Ok((checks, vec![plot(run, "pocket.png", p)?]))
}

/// Comparisons between a case with air and its twin without.
fn pairs(runs: &[CaseRun]) -> Vec<Check> {
    let find = |n: &str| runs.iter().find(|r| r.name == n);
    let mut out = Vec::new();
    if let (Some(a), Some(w)) = (find("wedge"), find("wedge-no-air"))
        && let (Ok(sa), Ok(sw)) = (body_series(a), body_series(w))
    {
        let peak = |s: &BodySeries| smooth(&s.t, &s.fy, 0.5e-3).into_iter().fold(0.0, f64::max);
        let (pa, pw) = (peak(&sa), peak(&sw));
        let (tf, tol_f) = a.tol(0.1);
        out.push(check(
            a,
            "peak force with air / without",
            format!("{:.3}", pa / pw),
            "1".into(),
            &tol_f,
            (pa / pw - 1.0).abs() < tf,
        ));
        let at = 0.025 + contact_time(a, 6.15);
        let (va, vw) = (
            analysis::interpolate(&sa.t, &sa.vy, at),
            analysis::interpolate(&sw.t, &sw.vy, at),
        );
        if let (Some(va), Some(vw)) = (va, vw) {
            let (tv, tol_v) = a.tol(0.02);
            out.push(check(
                a,
                "velocity 25 ms after contact, with air / without",
                format!("{:.4}", va / vw),
                "1".into(),
                &tol_v,
                (va / vw - 1.0).abs() < tv,
            ));
        }
    }
    if let (Some(a), Some(w)) = (find("catamaran"), find("catamaran-no-air"))
        && let (Ok(sa), Ok(sw)) = (body_series(a), body_series(w))
    {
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
        out.push(check(
            a,
            "peak deceleration with air / without",
            format!("{:.3}", pa / pw),
            "< 1 (the air cushions)".into(),
            "< 1",
            pa < pw,
        ));
        let (ta, tw) = (onset(&sa, level), onset(&sw, level));
        out.push(check(
            a,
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
    }
    out
}

fn table(checks: &[Check]) -> String {
    let mut s = String::from(
        "| case | quantity | measured | theory | tolerance | result |\n|---|---|---|---|---|---|\n",
    );
    for c in checks {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            c.case,
            c.quantity,
            c.measured,
            c.theory,
            c.tolerance,
            if c.pass { "pass" } else { "FAIL" }
        );
    }
    s
}

fn report(
    runs: &[CaseRun],
    checks: &[Check],
    plots: &[(String, String)],
    quick: bool,
    sets: &[String],
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# airwater validate{}\n\nThe paper's tests (Yan, Monaghan, Valizadeh & Xu 2015) against their theory.{}\n",
        if quick { " --quick" } else { "" },
        if quick {
            " Quick: coarse resolutions; every relative tolerance widened by (dx / the case's dx)^0.7, the slowest convergence measured (the piston's period); checks without a tolerance are not widened."
        } else {
            ""
        }
    );
    if !sets.is_empty() {
        let _ = writeln!(s, "Overrides of every case: `{}`.\n", sets.join("`, `"));
    }
    s.push_str("## Runs\n\n| case | dx [m] | fluid particles | wall time [s] | status |\n|---|---|---|---|---|\n");
    for r in runs {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.0} | {} |",
            r.name, r.dx, r.particles, r.seconds, r.status
        );
    }
    s.push_str("\n## Comparisons\n\n");
    s.push_str(&table(checks));
    s.push_str("\n## Plots\n\n");
    for (case, file) in plots {
        let _ = writeln!(s, "![{case}]({file})\n");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quick_widens_by_the_slowest_measured_order() {
        // Twice the dx: 2^0.7 = 1.6245; four times: 4^0.7 = 2.6390; never narrower.
        assert!((quick_widening(0.01, 0.005) - 1.624_504_792_7).abs() < 1e-9);
        assert!((quick_widening(0.02, 0.005) - 2.639_015_821_5).abs() < 1e-9);
        assert_eq!(quick_widening(0.005, 0.01), 1.0);
        assert_eq!(percent(0.02), "2");
        assert_eq!(percent(0.02 * 1.6245), "3.2");
        assert_eq!(percent(0.2 * 2.639), "53");
    }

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
            com_body: Vector::new(0.0, 0.12),
            com_world: Vector::new(1.2, 1.12),
            angle: 0.0,
        };
        (pocket, frame)
    }

    fn push(s: &mut Snapshot, at: (f64, f64), fluid: i32, kind: Kind, rho_p_m: (f64, f64, f64)) {
        s.pos.push(Vector::new(at.0, at.1));
        s.vel.push(Vector::ZERO);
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
            com_world: frame.com_world + Vector::new(1.0, 0.0),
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
