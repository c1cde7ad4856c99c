//! The plots of a run's time series, written to `DIR/plots/` with [`crate::plot`]; a series file
//! that is absent (or holds no rows) is skipped:
//!
//! - from `bodies.csv`, one line per body: `bodies_position.png` (x, y \[m\], θ \[rad\]),
//!   `bodies_velocity.png` (vx, vy [m/s], ω [rad/s]), `bodies_acceleration.png` (ax, ay [m/s²]),
//!   `bodies_force.png` (the fluids' force fx, fy [N/m] and torque [N·m/m]); in 3D the x, y, z of
//!   each, ω and the torque as vectors, forces in N and torques in N·m;
//! - from `probes.csv`: `probes.png`, gauge pressure (Pa, or kPa beyond 10 kPa) of every probe;
//! - from `diagnostics.csv`: `diagnostics.png`, the kinetic energy, the change since the first row
//!   of the potential, internal and total energy [J/m; J in 3D], the largest speed [m/s] and the relative
//!   change of each fluid's mass (each panel when its columns are there).

use crate::error::PictureError;
use crate::plot::{LinePlot, Series, write_panels};
use crate::series_read::SeriesTable as Table;
use std::path::{Path, PathBuf};

/// Width of the plots \[px\].
pub const PLOT_WIDTH: u32 = 1000;
/// Height of one panel \[px\] of a figure of several.
pub const PANEL_HEIGHT: u32 = 300;
/// Height of a figure of one panel \[px\].
pub const SINGLE_HEIGHT: u32 = 500;

/// Writes the plots of the series files in `dir` into `out_dir` (created when there is something
/// to plot). Returns the paths written — empty when `dir` holds no series file with rows.
pub fn write_run_plots(dir: &Path, out_dir: &Path) -> Result<Vec<PathBuf>, PictureError> {
    if !dir.is_dir() {
        return Err(PictureError::missing(
            dir,
            "no such directory (expected the output directory of a run)",
        ));
    }
    let mut figures: Vec<(&str, Vec<LinePlot>)> = Vec::new();
    if let Some(t) = Table::read(&dir.join("bodies.csv"))? {
        figures.extend(body_figures(&t)?);
    }
    if let Some(t) = Table::read(&dir.join("probes.csv"))? {
        figures.extend(probe_figure(&t)?);
    }
    if let Some(t) = Table::read(&dir.join("diagnostics.csv"))? {
        // Energies per metre of depth in 2D.
        let three = crate::run_dir::RunDir::open(dir).is_ok_and(|r| r.dimension == 3);
        let energy = if three { "J" } else { "J/m" };
        figures.extend(diagnostics_figure(&t, energy)?);
    }
    let mut written = Vec::new();
    if figures.is_empty() {
        return Ok(written);
    }
    crate::fsutil::create_dir(out_dir)?;
    crate::fsutil::remove_stale_temporaries(out_dir);
    for (name, panels) in figures {
        let path = out_dir.join(format!("{name}.png"));
        let height = (PANEL_HEIGHT * panels.len() as u32).max(SINGLE_HEIGHT);
        write_panels(&path, &panels, PLOT_WIDTH, height)?;
        written.push(path);
    }
    Ok(written)
}

/// A figure of `bodies.csv`: its file name, title and columns with their axis labels.
type Group = (
    &'static str,
    &'static str,
    &'static [(&'static str, &'static str)],
);

/// The body figures of a 2D run (per metre of depth).
const GROUPS_2D: [Group; 4] = [
    (
        "bodies_position",
        "Bodies: position of the centre of mass and angle",
        &[("x", "x [m]"), ("y", "y [m]"), ("theta", "θ [rad]")],
    ),
    (
        "bodies_velocity",
        "Bodies: velocity",
        &[
            ("vx", "vx [m/s]"),
            ("vy", "vy [m/s]"),
            ("omega", "ω [rad/s]"),
        ],
    ),
    (
        "bodies_acceleration",
        "Bodies: acceleration",
        &[("ax", "ax [m/s²]"), ("ay", "ay [m/s²]")],
    ),
    (
        "bodies_force",
        "Bodies: force and torque of the fluids (without gravity)",
        &[
            ("fx", "fx [N/m]"),
            ("fy", "fy [N/m]"),
            ("torque", "torque [N·m/m]"),
        ],
    ),
];

/// The body figures of a 3D run.
const GROUPS_3D: [Group; 4] = [
    (
        "bodies_position",
        "Bodies: position of the centre of mass",
        &[("x", "x [m]"), ("y", "y [m]"), ("z", "z [m]")],
    ),
    (
        "bodies_velocity",
        "Bodies: velocity and angular velocity",
        &[
            ("vx", "vx [m/s]"),
            ("vy", "vy [m/s]"),
            ("vz", "vz [m/s]"),
            ("omega_x", "ωx [rad/s]"),
            ("omega_y", "ωy [rad/s]"),
            ("omega_z", "ωz [rad/s]"),
        ],
    ),
    (
        "bodies_acceleration",
        "Bodies: acceleration",
        &[
            ("ax", "ax [m/s²]"),
            ("ay", "ay [m/s²]"),
            ("az", "az [m/s²]"),
        ],
    ),
    (
        "bodies_force",
        "Bodies: force and torque of the fluids (without gravity)",
        &[
            ("fx", "fx [N]"),
            ("fy", "fy [N]"),
            ("fz", "fz [N]"),
            ("torque_x", "torque x [N·m]"),
            ("torque_y", "torque y [N·m]"),
            ("torque_z", "torque z [N·m]"),
        ],
    ),
];

fn body_figures(t: &Table) -> Result<Vec<(&'static str, Vec<LinePlot>)>, PictureError> {
    if t.is_empty() {
        return Ok(Vec::new());
    }
    let time = t.require("time")?;
    let body = t.require("body")?;
    let mut names: Vec<String> = Vec::new();
    for r in 0..t.len() {
        let name = t.text(r, body).to_string();
        if !names.contains(&name) {
            names.push(name);
        }
    }
    let groups = if t.column("z").is_some() {
        GROUPS_3D
    } else {
        GROUPS_2D
    };
    let mut out = Vec::new();
    for (file, title, columns) in groups {
        let mut panels = Vec::new();
        for (k, (column, label)) in columns.iter().enumerate() {
            let Some(c) = t.column(column) else { continue };
            let mut plot = LinePlot::new(if k == 0 { title } else { "" }, "time [s]", *label);
            for name in &names {
                let mut points = Vec::new();
                for r in 0..t.len() {
                    if t.text(r, body) == name {
                        points.push((t.number(r, time)?, t.number(r, c)?));
                    }
                }
                plot.push(Series::line(name.clone(), points));
            }
            panels.push(plot);
        }
        if !panels.is_empty() {
            out.push((file, panels));
        }
    }
    Ok(out)
}

fn probe_figure(t: &Table) -> Result<Option<(&'static str, Vec<LinePlot>)>, PictureError> {
    if t.is_empty() || t.headers().len() < 2 {
        return Ok(None);
    }
    let time = t.require("time")?;
    let mut series = Vec::new();
    let mut big = 0.0f64;
    for c in (0..t.headers().len()).filter(|&c| c != time) {
        let points = t.points(time, c)?;
        big = points
            .iter()
            .map(|p| p.1.abs())
            .filter(|v| v.is_finite())
            .fold(big, f64::max);
        series.push((t.headers()[c].clone(), points));
    }
    let (factor, unit) = if big >= 1e4 {
        (1e-3, "kPa")
    } else {
        (1.0, "Pa")
    };
    let mut plot = LinePlot::new(
        "Pressure probes",
        "time [s]",
        format!("gauge pressure [{unit}]"),
    );
    for (name, points) in series {
        let points = points.into_iter().map(|(x, y)| (x, y * factor)).collect();
        plot.push(Series::line(name, points));
    }
    Ok(Some(("probes", vec![plot])))
}

fn diagnostics_figure(
    t: &Table,
    energy: &str,
) -> Result<Option<(&'static str, Vec<LinePlot>)>, PictureError> {
    if t.is_empty() {
        return Ok(None);
    }
    let time = t.require("time")?;
    let col = |name: &str| -> Result<Option<Vec<(f64, f64)>>, PictureError> {
        t.column(name).map(|c| t.points(time, c)).transpose()
    };
    let change = |points: &[(f64, f64)]| -> Vec<(f64, f64)> {
        let first = points
            .iter()
            .map(|p| p.1)
            .find(|v| v.is_finite())
            .unwrap_or(0.0);
        points.iter().map(|&(x, y)| (x, y - first)).collect()
    };
    let mut panels = Vec::new();
    let kinetic = col("kinetic_energy")?;
    if let Some(k) = &kinetic {
        panels.push(
            LinePlot::new(
                "Diagnostics",
                "time [s]",
                format!("kinetic energy [{energy}]"),
            )
            .with(Series::line("kinetic", k.clone())),
        );
    }
    let potential = col("potential_energy")?;
    let internal = col("internal_energy")?;
    if potential.is_some() || internal.is_some() {
        let mut plot = LinePlot::new(
            "",
            "time [s]",
            format!("energy change since start [{energy}]"),
        );
        if let Some(p) = &potential {
            plot.push(Series::line("potential", change(p)));
        }
        if let Some(i) = &internal {
            plot.push(Series::line("internal", change(i)));
        }
        if let (Some(k), Some(p), Some(i)) = (&kinetic, &potential, &internal) {
            let total: Vec<(f64, f64)> = k
                .iter()
                .zip(p)
                .zip(i)
                .map(|((a, b), c)| (a.0, a.1 + b.1 + c.1))
                .collect();
            plot.push(Series::line("total (with kinetic)", change(&total)));
        }
        panels.push(plot);
    }
    if let Some(v) = col("max_speed")? {
        panels.push(
            LinePlot::new("", "time [s]", "largest speed [m/s]").with(Series::line("max speed", v)),
        );
    }
    let masses: Vec<usize> = (0..t.headers().len())
        .filter(|&c| t.headers()[c].starts_with("mass_"))
        .collect();
    if !masses.is_empty() {
        let mut plot = LinePlot::new("", "time [s]", "mass change (m − m₀)/m₀ [–]");
        for c in masses {
            let points = t.points(time, c)?;
            let m0 = points
                .iter()
                .map(|p| p.1)
                .find(|v| v.is_finite())
                .unwrap_or(1.0);
            let m0 = if m0 == 0.0 { 1.0 } else { m0 };
            let rel = points
                .into_iter()
                .map(|(x, m)| (x, (m - m0) / m0))
                .collect();
            plot.push(Series::line(
                t.headers()[c].trim_start_matches("mass_"),
                rel,
            ));
        }
        panels.push(plot);
    }
    if panels.is_empty() {
        return Ok(None);
    }
    if panels[0].title.is_empty() {
        panels[0].title = "Diagnostics".into();
    }
    Ok(Some(("diagnostics", panels)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plots_of_every_series_file() {
        let dir = std::env::temp_dir().join(format!("airwater-run-plots-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let mut bodies = String::from(crate::BODIES_HEADER);
        bodies.push('\n');
        for i in 0..20 {
            let t = i as f64 * 0.01;
            for name in ["wedge", "ball"] {
                bodies.push_str(&format!(
                    "{t},{name},1,{},0,0,{},0,0,-9.81,0,{},0\n",
                    1.0 - t * t,
                    -2.0 * t,
                    100.0 * t
                ));
            }
        }
        std::fs::write(dir.join("bodies.csv"), bodies).unwrap();
        std::fs::write(
            dir.join("probes.csv"),
            "time,quarter,half\n0,1000,2000\n0.01,1010,\n0.02,990,2010\n",
        )
        .unwrap();
        let out = dir.join("plots");
        let written = write_run_plots(&dir, &out).unwrap();
        let names: Vec<String> = written
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            names,
            [
                "bodies_position.png",
                "bodies_velocity.png",
                "bodies_acceleration.png",
                "bodies_force.png",
                "probes.png"
            ]
        );
        std::fs::write(dir.join("probes.csv"), "time,quarter\n0,abc\n").unwrap();
        let e = write_run_plots(&dir, &out).unwrap_err();
        assert!(
            e.to_string().contains("probes.csv") && e.to_string().contains("line 2"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
