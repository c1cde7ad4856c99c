//! The time series of [`crate::series`] read back, every column found by its name in the header
//! the writers write (never by its position):
//!
//! - [`SeriesTable`]: any of them read whole, cells by row and column name;
//! - [`read_bodies`]: `bodies.csv` as [`BodyRow`]s, the columns of [`BODIES_HEADER`];
//! - [`read_diagnostics`]: `diagnostics.csv` as [`DiagnosticsRow`]s, the per-fluid columns
//!   (`mass_NAME`, `rho_min_NAME`, `rho_max_NAME`, `count_NAME`) grouped by fluid;
//! - [`read_probes`]: `probes.csv`, one column of gauge pressure per named probe;
//! - [`read_summary`]: `summary.json` as the [`Summary`] it was written from.
//!
//! A run still writing (or killed while writing) may leave its last line unfinished: that line is
//! dropped.
//!
//! [`BODIES_HEADER`]: crate::BODIES_HEADER

use crate::error::PictureError;
use crate::run_dir::read_to_string;
use crate::series::{BodiesWriter, DiagnosticsWriter, ProbesWriter};
use crate::summary::Summary;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A CSV series read whole: its header and its rows.
#[derive(Clone, Debug)]
pub struct SeriesTable {
    path: PathBuf,
    headers: Vec<String>,
    rows: Vec<csv::StringRecord>,
}

impl SeriesTable {
    /// Reads `path`; `Ok(None)` when it does not exist.
    pub fn read(path: &Path) -> Result<Option<SeriesTable>, PictureError> {
        if !path.is_file() {
            return Ok(None);
        }
        let text = read_to_string(path)?;
        let mut reader = reader(&text);
        let headers = reader
            .headers()
            .map_err(|e| PictureError::format(path, format!("header: {e}")))?
            .iter()
            .map(|h| h.trim().to_string())
            .collect();
        let mut rows = Vec::new();
        for (i, r) in reader.records().enumerate() {
            match r {
                Ok(r) => rows.push(r),
                Err(_) if unfinished(&text, i) => break,
                Err(e) => {
                    return Err(PictureError::format(path, format!("line {}: {e}", i + 2)));
                }
            }
        }
        Ok(Some(SeriesTable {
            path: path.to_path_buf(),
            headers,
            rows,
        }))
    }

    /// Reads `path`, which must exist.
    pub fn require_file(path: &Path) -> Result<SeriesTable, PictureError> {
        Self::read(path)?.ok_or_else(|| PictureError::missing(path, "no such file"))
    }

    /// The file read.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The column names, trimmed.
    pub fn headers(&self) -> &[String] {
        &self.headers
    }

    /// The number of rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether there is no row.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The index of column `name`, if there is one.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.headers.iter().position(|h| h == name)
    }

    /// The index of column `name`; an error naming the file if there is none.
    pub fn require(&self, name: &str) -> Result<usize, PictureError> {
        self.column(name).ok_or_else(|| {
            PictureError::format(&self.path, format!("no column {name:?} in the header"))
        })
    }

    /// The text in column `c` of row `row` ("" when the row is short).
    pub fn text(&self, row: usize, c: usize) -> &str {
        self.rows[row].get(c).unwrap_or("")
    }

    /// The number in column `c` of row `row` (NaN when empty).
    pub fn number(&self, row: usize, c: usize) -> Result<f64, PictureError> {
        let cell = self.text(row, c).trim();
        if cell.is_empty() {
            return Ok(f64::NAN);
        }
        cell.parse().map_err(|_| {
            PictureError::format(
                &self.path,
                format!(
                    "line {}: column {:?} holds {cell:?}, not a number",
                    row + 2,
                    self.headers[c]
                ),
            )
        })
    }

    /// The whole number in column `c` of row `row`.
    pub fn integer(&self, row: usize, c: usize) -> Result<u64, PictureError> {
        let cell = self.text(row, c).trim();
        cell.parse().map_err(|_| {
            PictureError::format(
                &self.path,
                format!(
                    "line {}: column {:?} holds {cell:?}, not a whole number",
                    row + 2,
                    self.headers[c]
                ),
            )
        })
    }

    /// Column `c`, every row (NaN where empty).
    pub fn numbers(&self, c: usize) -> Result<Vec<f64>, PictureError> {
        (0..self.rows.len()).map(|r| self.number(r, c)).collect()
    }

    /// Column `c` against column `t`, every row.
    pub fn points(&self, t: usize, c: usize) -> Result<Vec<(f64, f64)>, PictureError> {
        (0..self.rows.len())
            .map(|r| Ok((self.number(r, t)?, self.number(r, c)?)))
            .collect()
    }
}

fn reader(text: &str) -> csv::Reader<&[u8]> {
    csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(false)
        .from_reader(text.as_bytes())
}

/// Whether record `i` (0 the first after the header) is the file's last line, left unfinished.
fn unfinished(text: &str, i: usize) -> bool {
    i > 0 && text.trim_end().lines().count() == i + 2
}

/// One row of `bodies.csv` (the columns of [`crate::BODIES_HEADER`], by name).
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct BodyRow {
    /// Time \[s\].
    pub time: f64,
    /// The body's name.
    pub body: String,
    /// Centre of mass \[m\].
    pub x: f64,
    /// Centre of mass \[m\].
    pub y: f64,
    /// Angle \[rad\].
    pub theta: f64,
    /// Velocity [m/s].
    pub vx: f64,
    /// Velocity [m/s].
    pub vy: f64,
    /// Angular velocity [rad/s].
    pub omega: f64,
    /// Acceleration [m/s²].
    pub ax: f64,
    /// Acceleration [m/s²].
    pub ay: f64,
    /// The fluids' force [N/m].
    pub fx: f64,
    /// The fluids' force [N/m].
    pub fy: f64,
    /// The fluids' torque \[N\] (per unit depth).
    pub torque: f64,
}

/// `dir/bodies.csv`, every row, in the file's order.
pub fn read_bodies(dir: &Path) -> Result<Vec<BodyRow>, PictureError> {
    let path = dir.join(BodiesWriter::FILE);
    let text = read_to_string(&path)?;
    let mut reader = reader(&text);
    let mut rows = Vec::new();
    for (i, r) in reader.deserialize::<BodyRow>().enumerate() {
        match r {
            Ok(r) => rows.push(r),
            Err(_) if unfinished(&text, i) => break,
            Err(e) => return Err(PictureError::format(&path, format!("line {}: {e}", i + 2))),
        }
    }
    Ok(rows)
}

/// One fluid's columns in a row of `diagnostics.csv`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FluidColumns {
    /// `mass_NAME` [kg/m].
    pub mass: f64,
    /// `rho_min_NAME` [kg/m³].
    pub rho_min: f64,
    /// `rho_max_NAME` [kg/m³].
    pub rho_max: f64,
    /// `count_NAME`.
    pub count: u64,
}

/// One row of `diagnostics.csv` (the units of [`DiagnosticsWriter`]).
#[derive(Clone, Debug, PartialEq)]
pub struct DiagnosticsRow {
    /// `time` \[s\].
    pub time: f64,
    /// `step`.
    pub step: u64,
    /// `dt` \[s\].
    pub dt: f64,
    /// `kinetic_energy` [J/m].
    pub kinetic_energy: f64,
    /// `potential_energy` [J/m].
    pub potential_energy: f64,
    /// `internal_energy` [J/m].
    pub internal_energy: f64,
    /// `max_speed` [m/s].
    pub max_speed: f64,
    /// `momentum_x` [kg/s].
    pub momentum_x: f64,
    /// `momentum_y` [kg/s].
    pub momentum_y: f64,
    /// `angular_momentum` [kg m/s].
    pub angular_momentum: f64,
    /// `crossings`.
    pub crossings: u64,
    /// `peak_speed` [m/s], the largest speed at any step since t = 0; `None` in a file written
    /// before the column was.
    pub peak_speed: Option<f64>,
    /// The per-fluid columns, in the order of [`DiagnosticsSeries::fluids`].
    pub fluids: Vec<FluidColumns>,
}

/// `diagnostics.csv` read back.
#[derive(Clone, Debug, PartialEq)]
pub struct DiagnosticsSeries {
    /// The fluids' names, from the `mass_NAME` columns, in the header's order.
    pub fluids: Vec<String>,
    /// Every row.
    pub rows: Vec<DiagnosticsRow>,
}

/// `dir/diagnostics.csv`, every row.
pub fn read_diagnostics(dir: &Path) -> Result<DiagnosticsSeries, PictureError> {
    let t = SeriesTable::require_file(&dir.join(DiagnosticsWriter::FILE))?;
    let fixed = crate::DIAGNOSTICS_COLUMNS
        .split(',')
        .map(|name| t.require(name))
        .collect::<Result<Vec<_>, _>>()?;
    let fluids: Vec<String> = t
        .headers()
        .iter()
        .filter_map(|h| h.strip_prefix("mass_"))
        .map(str::to_string)
        .collect();
    let per_fluid = fluids
        .iter()
        .map(|f| {
            let c = |what: &str| t.require(&format!("{what}_{f}"));
            Ok([c("mass")?, c("rho_min")?, c("rho_max")?, c("count")?])
        })
        .collect::<Result<Vec<_>, PictureError>>()?;
    let peak = t.column(crate::series::PEAK_SPEED_COLUMN);
    let mut rows = Vec::with_capacity(t.len());
    for r in 0..t.len() {
        let v = fixed
            .iter()
            .map(|&c| t.number(r, c))
            .collect::<Result<Vec<_>, _>>()?;
        let fluids = per_fluid
            .iter()
            .map(|c| {
                Ok(FluidColumns {
                    mass: t.number(r, c[0])?,
                    rho_min: t.number(r, c[1])?,
                    rho_max: t.number(r, c[2])?,
                    count: t.integer(r, c[3])?,
                })
            })
            .collect::<Result<Vec<_>, PictureError>>()?;
        rows.push(DiagnosticsRow {
            time: v[0],
            step: t.integer(r, fixed[1])?,
            dt: v[2],
            kinetic_energy: v[3],
            potential_energy: v[4],
            internal_energy: v[5],
            max_speed: v[6],
            momentum_x: v[7],
            momentum_y: v[8],
            angular_momentum: v[9],
            crossings: t.integer(r, fixed[10])?,
            peak_speed: peak.map(|c| t.number(r, c)).transpose()?,
            fluids,
        });
    }
    Ok(DiagnosticsSeries { fluids, rows })
}

/// `probes.csv` read back.
#[derive(Clone, Debug, PartialEq)]
pub struct ProbesSeries {
    /// The probes' names, in the header's order.
    pub names: Vec<String>,
    /// The `time` column \[s\].
    pub time: Vec<f64>,
    /// Gauge pressure \[Pa\] of each probe (`values[probe][row]`), `None` where the cell is empty
    /// (no fluid around the probe).
    pub values: Vec<Vec<Option<f64>>>,
}

impl ProbesSeries {
    /// The values of the probe called `name`.
    pub fn of(&self, name: &str) -> Option<&[Option<f64>]> {
        let k = self.names.iter().position(|n| n == name)?;
        Some(&self.values[k])
    }
}

/// `dir/probes.csv`, every row.
pub fn read_probes(dir: &Path) -> Result<ProbesSeries, PictureError> {
    let t = SeriesTable::require_file(&dir.join(ProbesWriter::FILE))?;
    let time = t.require("time")?;
    let columns: Vec<usize> = (0..t.headers().len()).filter(|&c| c != time).collect();
    let mut values = Vec::with_capacity(columns.len());
    for &c in &columns {
        let v = t.numbers(c)?;
        values.push(v.into_iter().map(|v| (!v.is_nan()).then_some(v)).collect());
    }
    Ok(ProbesSeries {
        names: columns.iter().map(|&c| t.headers()[c].clone()).collect(),
        time: t.numbers(time)?,
        values,
    })
}

/// `dir/summary.json` as the [`Summary`] it was written from.
pub fn read_summary(dir: &Path) -> Result<Summary, PictureError> {
    let path = dir.join("summary.json");
    let text = read_to_string(&path)?;
    serde_json::from_str(&text).map_err(|e| PictureError::format(&path, e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::BODIES_HEADER;

    fn scratch(name: &str) -> PathBuf {
        crate::fsutil::scratch(&format!("series-{name}"))
    }

    #[test]
    fn bodies_read_back_by_column_name_whatever_the_order() {
        let dir = scratch("bodies");
        let mut w = BodiesWriter::new(&dir).unwrap();
        let v = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.0 / 3.0];
        w.row(0.25, "box", &v).unwrap();
        w.row(0.5, "wedge, left", &v.map(|x| -x)).unwrap();
        let rows = read_bodies(&dir).unwrap();
        assert_eq!(rows.len(), 2);
        let r = &rows[0];
        let back = [
            r.x, r.y, r.theta, r.vx, r.vy, r.omega, r.ax, r.ay, r.fx, r.fy, r.torque,
        ];
        assert_eq!((r.time, r.body.as_str(), back), (0.25, "box", v));
        assert_eq!(
            (rows[1].body.as_str(), rows[1].torque),
            ("wedge, left", -v[10])
        );
        // The header's columns reversed, and an unfinished last line: the same first row.
        let names: Vec<&str> = BODIES_HEADER.split(',').rev().collect();
        let cells = [
            "1", "0.9", "0.8", "0.7", "0.6", "0.5", "0.4", "0.3", "0.2", "0.1",
        ];
        let row = format!("{},{},box,0.25", 1.0 / 3.0, cells.join(","));
        let text = format!("{}\n{row}\n0.5,wed", names.join(","));
        std::fs::write(dir.join("bodies.csv"), text).unwrap();
        assert_eq!(read_bodies(&dir).unwrap(), rows[..1]);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn probes_keep_their_names_and_empty_cells() {
        let dir = scratch("probes");
        // As `ProbesWriter` writes it: a quoted name, empty cells.
        let text = "time,p1,\"wall,left\"\n0.5,12.25,\n1,,-3\n";
        std::fs::write(dir.join(ProbesWriter::FILE), text).unwrap();
        let s = read_probes(&dir).unwrap();
        assert_eq!(s.names, ["p1", "wall,left"]);
        assert_eq!(s.time, [0.5, 1.0]);
        assert_eq!(s.of("wall,left"), Some(&[None, Some(-3.0)][..]));
        assert_eq!(s.of("p1"), Some(&[Some(12.25), None][..]));
        assert!(s.of("p2").is_none());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_missing_column_or_a_bad_cell_names_the_file() {
        let dir = scratch("bad");
        std::fs::write(dir.join("bodies.csv"), "time,body,x\n0,box,1\n").unwrap();
        let e = read_bodies(&dir).unwrap_err().to_string();
        assert!(e.contains("bodies.csv") && e.contains("line 2"), "{e}");
        std::fs::write(dir.join("probes.csv"), "time,quarter\n0,abc\n0.1,2\n").unwrap();
        let e = read_probes(&dir).unwrap_err().to_string();
        assert!(e.contains("probes.csv") && e.contains("\"quarter\""), "{e}");
        let e = read_diagnostics(&dir).unwrap_err().to_string();
        assert!(e.contains("diagnostics.csv"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
