//! Water under air at rest in a closed tank (`still-tank`, `still-tank-3d`): each water probe's gauge pressure
//! below the air probe's against the hydrostatic difference `ρ_w g (H − z) + ρ_a g (z_air − H)`
//! (H the still surface), within 3 %, each averaged over the second half of the run; and the
//! largest speed of any particle at any step after the settling (`diagnostics.csv`'s
//! `peak_speed`) below 2 % of `√(g D)` (D the water's depth).
//! The air's own pressure is not an input in a closed box (it settles a little above `P_atm` as
//! the particles stand off the walls), so the air probe is the reference.

use crate::run::{Analysis, Run};
use airwater_io::series_read::SeriesTable;
use anyhow::{Context, Result, bail};

/// The fraction of the hydrostatic difference a probe may miss it by.
const HYDROSTATIC: f64 = 0.03;
/// The largest speed allowed after the settling, over `√(g D)`.
const AT_REST: f64 = 0.02;

/// The checks of a still tank: the hydrostatic pressure at each water probe and the largest speed.
pub(super) fn still_tank(run: &Run) -> Analysis {
    let up = run.up();
    let case = &run.case;
    let density = |name: &str| {
        case.fluids
            .iter()
            .find(|f| f.name == name)
            .map(|f| f.rho0)
            .with_context(|| format!("no fluid `{name}` in {}", run.name))
    };
    let (rho_w, rho_a) = (density("water")?, density("air")?);
    let water = case
        .regions
        .iter()
        .find(|r| r.fluid == "water")
        .and_then(|r| r.rectangle.as_ref().or(r.r#box.as_ref()))
        .context("no box of water")?;
    let (bottom, surface) = (water.min[up], water.max[up]);
    let g = case.physics.gravity[up].abs();
    let (air, probes): (Vec<_>, Vec<_>) =
        case.probes.iter().partition(|p| p.position[up] > surface);
    let Some(air) = air.first() else {
        bail!("{}: no probe in the air above the water", run.name);
    };
    let names: Vec<&str> = std::iter::once("time")
        .chain(std::iter::once(air.name.as_str()))
        .chain(probes.iter().map(|p| p.name.as_str()))
        .collect();
    let probed = columns(&read_table(run, "probes.csv")?, &names)?;
    let mean = |i: usize| late_mean(&probed[0], &probed[i]);
    let p_air = mean(1)?;
    let mut checks = Vec::new();
    let (tol, tol_text) = run.tol(HYDROSTATIC);
    for (i, p) in probes.iter().enumerate() {
        let z = p.position[up];
        let theory = rho_w * g * (surface - z) + rho_a * g * (air.position[up] - surface);
        let measured = mean(i + 2)? - p_air;
        checks.push(run.check(
            &format!(
                "probe `{}` ({:.3} m deep) below the air's, mean over the second half",
                p.name,
                surface - z
            ),
            format!(
                "{measured:.1} Pa ({:+.2} %)",
                100.0 * (measured / theory - 1.0)
            ),
            format!("{theory:.1} Pa (hydrostatic)"),
            &tol_text,
            (measured / theory - 1.0).abs() < tol,
        ));
    }
    // The largest speed at any step (`peak_speed`, from the release on), where the run wrote it;
    // else the speed at the output times, which can miss a peak between them.
    let diagnostics = read_table(run, "diagnostics.csv")?;
    let (column, at) = match diagnostics.column(airwater_io::PEAK_SPEED_COLUMN) {
        Some(_) => (airwater_io::PEAK_SPEED_COLUMN, "reached by"),
        None => ("max_speed", "at the output times; at"),
    };
    let [time, speed] = columns(&diagnostics, &["time", column])?
        .try_into()
        .expect("two columns");
    let (largest, when) = time.iter().zip(&speed).filter(|(t, _)| **t >= 0.0).fold(
        (0.0_f64, 0.0),
        |(v, tv), (&t, &s)| {
            if s > v { (s, t) } else { (v, tv) }
        },
    );
    let limit = AT_REST * (g * (surface - bottom)).sqrt();
    checks.push(run.check(
        "largest speed after the settling",
        format!("{largest:.4} m/s ({at} {when:.3} s)"),
        "0 (at rest)".into(),
        &format!("< {limit:.4} m/s (2 % of √(g D))"),
        largest < limit,
    ));
    Ok((checks, Vec::new()))
}

/// The run's `file`.
fn read_table(run: &Run, file: &str) -> Result<SeriesTable> {
    SeriesTable::require_file(&run.dir.join(file)).map_err(|e| anyhow::anyhow!("{e}"))
}

/// The columns `names` of `table`.
fn columns(table: &SeriesTable, names: &[&str]) -> Result<Vec<Vec<f64>>> {
    let e = |e: airwater_io::PictureError| anyhow::anyhow!("{e}");
    names
        .iter()
        .map(|name| table.numbers(table.require(name).map_err(e)?).map_err(e))
        .collect()
}

/// The time mean of `v` over the second half of the times `t` (trapezoidal).
fn late_mean(t: &[f64], v: &[f64]) -> Result<f64> {
    let half = 0.5 * t.last().copied().unwrap_or(0.0);
    let from = t.partition_point(|&t| t < half);
    crate::analysis::time_mean(&t[from..], &v[from..]).context("no rows in the second half")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tank whose probes read the hydrostatic differences over an air pressure of 269 Pa passes;
    /// one whose lower probe reads 5 % high fails on that probe alone; a speed of 0.05 m/s after
    /// the settling, at an output time or only in `peak_speed` between them, fails the rest check
    /// (its limit 0.02 √(9.81 × 0.24) = 0.0307 m/s).
    #[test]
    fn hydrostatic_probes_pass_and_a_high_probe_or_a_fast_particle_fails() {
        let case = airwater_case::load("still-tank-3d", &[]).unwrap();
        let dir = std::env::temp_dir().join(format!("still-tank-check-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (g, air) = (9.81, 269.0);
        let hydro = |z: f64| 1000.0 * g * (0.24 - z) + 1.2 * g * (0.3 - 0.24);
        // `peak`: the run's `peak_speed` column, the largest speed at any step since t = 0.
        let write = |lower_factor: f64, speed: f64, peak: Option<f64>| {
            let mut probes = "time,upper,lower,air\n".to_string();
            let mut diag = "time,step,max_speed".to_string();
            diag += if peak.is_some() {
                ",peak_speed\n"
            } else {
                "\n"
            };
            for i in 0..=10 {
                let t = 0.05 * i as f64;
                let (up, low) = (hydro(0.12), lower_factor * hydro(0.06));
                probes += &format!("{t},{},{},{air}\n", air + up, air + low);
                diag += &format!("{t},{i},{}", if i == 3 { speed } else { 0.001 });
                diag += &peak.map_or("\n".into(), |p| {
                    format!(",{}\n", if i >= 3 { p } else { 0.001 })
                });
            }
            std::fs::write(dir.join("probes.csv"), probes).unwrap();
            std::fs::write(dir.join("diagnostics.csv"), diag).unwrap();
            let run = Run::new("still-tank-3d", dir.clone(), case.clone(), 1.0);
            let (checks, _) = still_tank(&run).unwrap();
            checks.iter().map(|c| c.pass).collect::<Vec<_>>()
        };
        assert_eq!(write(1.0, 0.02, None), [true, true, true]);
        assert_eq!(write(1.05, 0.02, None), [true, false, true]);
        assert_eq!(write(1.0, 0.05, None), [true, true, false]);
        // A peak between the output times that the rows' speeds miss fails; one within the limit passes.
        assert_eq!(write(1.0, 0.02, Some(0.05)), [true, true, false]);
        assert_eq!(write(1.0, 0.02, Some(0.025)), [true, true, true]);
        std::fs::remove_dir_all(&dir).ok();
    }
}
