//! What a case run left for the comparisons ([`Run`]), and the helpers every case's analysis uses:
//! `bodies.csv` as columns ([`BodySeries`]), a centred moving average, the still water level and
//! the keel's contact time, a check and a plot of the run.

use crate::check::{Check, Plot, percent};
use airwater_io::Summary;
use airwater_io::plot::LinePlot;
use anyhow::{Result, bail};
use std::path::PathBuf;

/// What an analysis returns: its checks and the plots it wrote.
pub type Analysis = Result<(Vec<Check>, Vec<Plot>)>;

/// A case's run, finished (or stopped), in its directory.
#[derive(Clone, Debug)]
pub struct Run {
    /// The case's name (one of [`crate::CASES`]).
    pub name: String,
    /// The run's output directory.
    pub dir: PathBuf,
    /// Its resolution \[m\].
    pub dx: f64,
    /// The case as run (with the overrides).
    pub case: airwater_case::Case,
    /// What every relative tolerance is multiplied by: 1, or with `--quick` [`crate::quick_widening`].
    pub widen: f64,
    /// Its `summary.json`, if it wrote one that reads.
    pub summary: Option<Summary>,
}

impl Run {
    /// The run of `case` (called `name`) in `dir`, its tolerances multiplied by `widen`; reads
    /// `dir/summary.json` if there is one.
    pub fn new(name: &str, dir: PathBuf, case: airwater_case::Case, widen: f64) -> Self {
        Run {
            name: name.to_string(),
            summary: airwater_io::read_summary(&dir).ok(),
            dx: case.resolution.dx,
            dir,
            case,
            widen,
        }
    }

    /// How it ended: `completed`, `STATUS: REASON`, or `no summary.json`.
    pub fn status(&self) -> String {
        let Some(s) = &self.summary else {
            return "no summary.json".to_string();
        };
        let status = match s.status {
            airwater_io::Status::Completed => return "completed".to_string(),
            airwater_io::Status::Failed => "failed",
            airwater_io::Status::Interrupted => "interrupted",
        };
        match &s.reason {
            Some(r) => format!("{status}: {r}"),
            None => status.to_string(),
        }
    }

    /// Boundary crossings of the whole run (`summary.json`), if it wrote them.
    pub fn crossings(&self) -> Option<u64> {
        self.summary.as_ref()?.results.get("crossings")?.as_u64()
    }

    /// A relative tolerance `frac` for this run (widened with `--quick`) and its text, `±x %`.
    pub fn tol(&self, frac: f64) -> (f64, String) {
        let f = frac * self.widen;
        (f, format!("±{} %", percent(f)))
    }

    /// The run's directory and the index of its fluid `air`.
    pub(crate) fn air(&self) -> Result<(airwater_io::run_dir::RunDir, i32)> {
        let rd =
            airwater_io::run_dir::RunDir::open(&self.dir).map_err(|e| anyhow::anyhow!("{e}"))?;
        let Some(air) = rd.fluids.iter().position(|f| f.name == "air") else {
            bail!("no air in the {} case", self.name);
        };
        Ok((rd, air as i32))
    }

    /// A check of this run.
    pub(crate) fn check(
        &self,
        quantity: &str,
        measured: String,
        theory: String,
        tolerance: &str,
        pass: bool,
    ) -> Check {
        Check {
            case: self.name.clone(),
            quantity: quantity.into(),
            measured,
            theory,
            tolerance: tolerance.into(),
            pass,
        }
    }

    /// Writes `p` to `DIR/file` (900 × 560 px).
    pub(crate) fn plot(&self, file: &str, p: LinePlot) -> Result<Plot> {
        let path = self.dir.join(file);
        p.write_png(&path, 900, 560)
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        Ok(Plot {
            case: self.name.clone(),
            file: format!("{}/{}", self.name, file),
        })
    }

    /// The index of the vertical axis: y in 2D, z in 3D.
    pub(crate) fn up(&self) -> usize {
        self.case.dimension() - 1
    }

    /// The span of a 3D run extruded along its one periodic horizontal axis (x or y): the
    /// domain's length along it \[m\]; 1 otherwise. A 2D case's loads are per metre; an extruded
    /// case's over its span are too.
    pub(crate) fn span(&self) -> f64 {
        let d = &self.case.domain;
        match d.periodic.as_slice() {
            [a] if self.case.dimension() == 3 && a.index() < 2 => {
                d.max[a.index()] - d.min[a.index()]
            }
            _ => 1.0,
        }
    }

    /// The water's still surface: the top of the first region of a liquid (a rectangle or a box)
    /// \[m\]; a gas's region may come first (air filling the box, the water over it).
    pub(crate) fn still_water_level(&self) -> f64 {
        let liquid = |r: &&airwater_case::Region| {
            self.case
                .fluids
                .iter()
                .any(|f| f.name == r.fluid && f.eos != airwater_case::EosKind::Adiabatic)
        };
        self.case
            .regions
            .iter()
            .find(liquid)
            .and_then(|r| r.rectangle.as_ref().or(r.r#box.as_ref()))
            .map_or(1.0, |r| r.max[self.up()])
    }

    /// When the keel, starting at the body's reference point and falling at `speed` [m/s], reaches
    /// the still surface \[s\].
    pub(crate) fn contact_time(&self, speed: f64) -> f64 {
        (self.case.bodies[0].position[self.up()] - self.still_water_level()) / speed
    }

    /// When the keel of a body falling freely from the body's reference point, as `s` (its series)
    /// records it, has come down to the still surface \[s\]: when it has first moved down by the
    /// start's height over the surface, interpolated linearly between samples; 0 for a body that
    /// starts on it. Exact under gravity, where [`Run::contact_time`] takes the speed as constant.
    pub(crate) fn fall_contact_time(&self, s: &BodySeries) -> f64 {
        let gap = self.case.bodies[0].position[self.up()] - self.still_water_level();
        if gap <= 0.0 {
            return 0.0;
        }
        let down: Vec<f64> = s.y.iter().map(|y| s.y[0] - y).collect();
        let crossings = crate::analysis::upward_crossings(&s.t, &down, gap, 0.0);
        crossings.first().copied().unwrap_or(0.0)
    }
}

/// The ringing a load may hold at dx = 5 mm, as a fraction of its peak; it scales with dx.
pub(crate) const NOISE_AT_5_MM: f64 = 0.02;

impl Run {
    /// The check of the noise of the first body's vertical force about its 2 ms mean, 2–14 ms after
    /// a contact at `t0` \[s\] ([`crate::analysis::force_noise`]), over the peak of that mean: at
    /// most [`NOISE_AT_5_MM`] × dx / 5 mm at the run's dx, not widened by `--quick`.
    pub(crate) fn force_noise_check(&self, s: &BodySeries, t0: f64) -> Check {
        let limit = NOISE_AT_5_MM * self.dx / 0.005;
        let noise = crate::analysis::force_noise(&s.t, &s.fy, t0);
        self.check(
            "vertical-force noise (rms of F − its 2 ms mean, 2–14 ms after contact) / peak of the mean",
            noise.map_or("— (no samples 2–14 ms after contact)".into(), |n| {
                format!(
                    "{:.2} % (rms {:.2} kN/m, peak {:.1} kN/m)",
                    100.0 * n.ratio(),
                    n.rms / 1e3,
                    n.peak / 1e3
                )
            }),
            format!("≤ {} % at dx = 5 mm, ∝ dx", percent(NOISE_AT_5_MM)),
            &format!("≤ {} % (dx = {} mm)", percent(limit), self.dx * 1e3),
            noise.is_some_and(|n| n.ratio() <= limit),
        )
    }
}

/// `bodies.csv` of a run as columns of its first body; `y`, `vy` and `fy` are the vertical ones
/// (z, vz and fz in 3D, where `theta` is 0); `fy` is per metre of span in a 2D run and in an
/// extruded 3D one ([`Run::span`]).
pub(crate) struct BodySeries {
    pub t: Vec<f64>,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub theta: Vec<f64>,
    pub vy: Vec<f64>,
    pub fy: Vec<f64>,
}

impl BodySeries {
    /// The rows of the first body in `bodies.csv` of `run` (at least 3).
    pub fn of(run: &Run) -> Result<BodySeries> {
        let path = run.dir.join("bodies.csv");
        let e = |e: airwater_io::PictureError| anyhow::anyhow!("{e}");
        let t = airwater_io::series_read::SeriesTable::require_file(&path).map_err(e)?;
        let body = t.require("body").map_err(e)?;
        let first = (!t.is_empty()).then(|| t.text(0, body).to_string());
        let rows: Vec<usize> = (0..t.len())
            .filter(|&r| Some(t.text(r, body)) == first.as_deref())
            .collect();
        if rows.len() < 3 {
            bail!("bodies.csv of {} has {} rows", run.name, rows.len());
        }
        let three = t.column("z").is_some();
        let col = |name: &str| -> Result<Vec<f64>> {
            let c = t.require(name).map_err(e)?;
            rows.iter().map(|&r| t.number(r, c).map_err(e)).collect()
        };
        let up = |two: &str, three_d: &str| col(if three { three_d } else { two });
        Ok(BodySeries {
            t: col("time")?,
            x: col("x")?,
            y: up("y", "z")?,
            theta: if three {
                vec![0.0; rows.len()]
            } else {
                col("theta")?
            },
            vy: up("vy", "vz")?,
            fy: up("fy", "fz")?.iter().map(|f| f / run.span()).collect(),
        })
    }
}

/// Centred moving average over `width` \[s\] ([`crate::analysis::running_mean`] over ±`width`/2).
pub(crate) fn smooth(t: &[f64], y: &[f64], width: f64) -> Vec<f64> {
    crate::analysis::running_mean(t, y, 0.5 * width)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The still surface is the top of the first liquid's region, whichever region comes first:
    /// the water's 0.16 m in `cone-entry-air`, whose air fills the box first (0.3 m), as in
    /// `cone-entry` without air; so the cone starting on it touches at t = 0.
    #[test]
    fn the_still_surface_is_the_liquids_whichever_region_comes_first() {
        for name in ["cone-entry-air", "cone-entry", "wedge"] {
            let case = airwater_case::load(name, &[]).unwrap();
            let run = Run {
                name: name.into(),
                dir: PathBuf::new(),
                dx: case.resolution.dx,
                case,
                widen: 1.0,
                summary: None,
            };
            let level = if name == "wedge" { 1.0 } else { 0.16 };
            assert_eq!(run.still_water_level(), level, "{name}");
        }
        let cone = airwater_case::load("cone-entry-air", &[]).unwrap();
        assert_eq!(cone.regions[0].fluid, "air");
    }
}
