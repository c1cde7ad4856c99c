//! A run's output directory read back, for pictures and plots: what `DIR/case.toml` says about the
//! geometry (`resolution.dx`, `domain.min`/`max`, the fluids with their `rho0`, the body names) and
//! the list of snapshots in `DIR/particles/times.csv` (`index,time,file`, file relative to
//! `particles/`).
//!
//! `case.toml` is read as plain TOML, only for these keys, so a case written by an older or newer
//! version still draws; without it the picture falls back to the particles' extent and spacing.

use crate::error::{IoError, PictureError};
use glam::DVec3;
use std::path::{Path, PathBuf};

/// One snapshot listed in `times.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct SnapshotEntry {
    /// Its index (the `NNNNNN` of the file name).
    pub index: usize,
    /// Simulated time \[s\].
    pub time: f64,
    /// The file (`DIR/particles/particles_NNNNNN.vtu` or `.csv`).
    pub path: PathBuf,
}

/// A fluid of the case: its name and reference density `rho0` [kg/m³].
#[derive(Clone, Debug, PartialEq)]
pub struct FluidInfo {
    /// Name, as in the snapshots.
    pub name: String,
    /// Reference density [kg/m³].
    pub rho0: f64,
}

/// The output directory of a run, as far as pictures need it.
#[derive(Clone, Debug, Default)]
pub struct RunDir {
    /// The directory `DIR`.
    pub dir: PathBuf,
    /// The case's `name`, when `case.toml` is there.
    pub case_name: Option<String>,
    /// Fluid lattice spacing `resolution.dx` \[m\].
    pub dx: Option<f64>,
    /// The case's domain (`domain.min`, `domain.max`) \[m\]; z is 0 in 2D.
    pub domain: Option<(DVec3, DVec3)>,
    /// The case's dimension: 3 when its domain has three numbers a corner, else 2.
    pub dimension: usize,
    /// The fluids in case order (the order of the snapshots' fluid index).
    pub fluids: Vec<FluidInfo>,
    /// The bodies' names in case order (the snapshots' body index).
    pub body_names: Vec<String>,
    /// The snapshots, in the order of `times.csv`.
    pub snapshots: Vec<SnapshotEntry>,
}

impl RunDir {
    /// Reads `dir/case.toml` (when present) and `dir/particles/times.csv` (when present). Fails when
    /// `dir` is not a directory or either file is malformed.
    pub fn open(dir: &Path) -> Result<Self, PictureError> {
        if !dir.is_dir() {
            return Err(PictureError::missing(
                dir,
                "no such directory (expected the output directory of a run)",
            ));
        }
        let mut run = RunDir {
            dir: dir.to_path_buf(),
            dimension: 2,
            ..RunDir::default()
        };
        let case = dir.join("case.toml");
        if case.is_file() {
            run.read_case(&case)?;
        }
        let times = dir.join("particles").join("times.csv");
        if times.is_file() {
            run.snapshots = read_times(&times)?;
        }
        Ok(run)
    }

    fn read_case(&mut self, path: &Path) -> Result<(), PictureError> {
        let text = read_to_string(path)?;
        let table: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| PictureError::format(path, e.to_string().trim_end()))?;
        let bad = |key: &str, what: &str| PictureError::format(path, format!("`{key}`: {what}"));
        self.case_name = table.get("name").and_then(|v| v.as_str()).map(String::from);
        if let Some(dx) = table.get("resolution").and_then(|r| r.get("dx")) {
            let dx = number(dx).ok_or_else(|| bad("resolution.dx", "not a number"))?;
            if !(dx > 0.0 && dx.is_finite()) {
                return Err(bad("resolution.dx", "must be a positive number of metres"));
            }
            self.dx = Some(dx);
        }
        if let Some(domain) = table.get("domain") {
            let corner = |key: &str| -> Result<(DVec3, usize), PictureError> {
                let full = format!("domain.{key}");
                let v = domain
                    .get(key)
                    .and_then(|v| v.as_array())
                    .ok_or_else(|| bad(&full, "missing or not an array [x, y] or [x, y, z]"))?;
                let numbers: Option<Vec<f64>> = v.iter().map(number).collect();
                match numbers.as_deref() {
                    Some(&[x, y]) => Ok((DVec3::new(x, y, 0.0), 2)),
                    Some(&[x, y, z]) => Ok((DVec3::new(x, y, z), 3)),
                    _ => Err(bad(&full, "not an array of two or three numbers")),
                }
            };
            let ((min, d_min), (max, d_max)) = (corner("min")?, corner("max")?);
            if d_min != d_max {
                return Err(bad("domain", "min and max have different lengths"));
            }
            let exceeds = (0..d_min).all(|k| max[k] > min[k]);
            if !exceeds {
                return Err(bad("domain", "max must exceed min on every axis"));
            }
            self.domain = Some((min, max));
            self.dimension = d_min;
        }
        if let Some(fluids) = table.get("fluid").and_then(|v| v.as_array()) {
            for (i, f) in fluids.iter().enumerate() {
                let name = f
                    .get("name")
                    .and_then(|v| v.as_str())
                    .ok_or_else(|| bad(&format!("fluid.{i}.name"), "missing"))?;
                let rho0 = f.get("rho0").and_then(number).unwrap_or(f64::NAN);
                self.fluids.push(FluidInfo {
                    name: name.to_string(),
                    rho0,
                });
            }
        }
        if let Some(bodies) = table.get("body").and_then(|v| v.as_array()) {
            for (i, b) in bodies.iter().enumerate() {
                let name = b.get("name").and_then(|v| v.as_str());
                self.body_names
                    .push(name.map_or_else(|| format!("body {i}"), String::from));
            }
        }
        Ok(())
    }

    /// The typical time between snapshots \[s\] (the median gap), when there are two or more.
    pub fn snapshot_interval(&self) -> Option<f64> {
        let mut gaps: Vec<f64> = self
            .snapshots
            .windows(2)
            .map(|w| w[1].time - w[0].time)
            .filter(|g| *g > 0.0)
            .collect();
        if gaps.is_empty() {
            return None;
        }
        gaps.sort_by(f64::total_cmp);
        Some(gaps[gaps.len() / 2])
    }

    /// The path of `DIR/particles/times.csv`.
    pub fn times_path(&self) -> PathBuf {
        self.dir.join("particles").join("times.csv")
    }
}

/// A TOML integer or float as `f64`.
fn number(v: &toml::Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

/// The whole of `path` as text, the error naming it.
pub(crate) fn read_to_string(path: &Path) -> Result<String, PictureError> {
    std::fs::read_to_string(path).map_err(|e| IoError::new("read", path, e).into())
}

/// Reads `times.csv` (`index,time,file`).
fn read_times(path: &Path) -> Result<Vec<SnapshotEntry>, PictureError> {
    let text = read_to_string(path)?;
    let parent = path.parent().unwrap_or(Path::new("."));
    match text.lines().next().map(str::trim) {
        Some("index,time,file") => {}
        other => {
            return Err(PictureError::format(
                path,
                format!(
                    "header {:?}, expected \"index,time,file\"",
                    other.unwrap_or("")
                ),
            ));
        }
    }
    let mut out = Vec::new();
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(text.as_bytes());
    // The columns by name (the header was checked above).
    let headers = reader
        .headers()
        .map_err(|e| PictureError::format(path, format!("header: {e}")))?
        .clone();
    let column = |name: &str| headers.iter().position(|h| h.trim() == name);
    let (Some(c_index), Some(c_time), Some(c_file)) =
        (column("index"), column("time"), column("file"))
    else {
        return Err(PictureError::format(
            path,
            "expected columns index,time,file",
        ));
    };
    let lines = text.lines().count();
    // A run still writing may have left its last line unfinished: that line is skipped.
    let unfinished = |line: usize| line == lines && !text.ends_with('\n');
    for (row, record) in reader.records().enumerate() {
        let line = row + 2;
        let record = match record {
            Ok(r) => r,
            Err(_) if unfinished(line) => break,
            Err(e) => return Err(PictureError::format(path, format!("line {line}: {e}"))),
        };
        let field = |k: usize| record.get(k).map(str::trim).unwrap_or("");
        let index = field(c_index).parse::<usize>();
        let time = field(c_time).parse::<f64>();
        let file = field(c_file);
        match (index, time) {
            (Ok(index), Ok(time)) if !file.is_empty() && time.is_finite() => {
                out.push(SnapshotEntry {
                    index,
                    time,
                    path: parent.join(file),
                });
            }
            _ if unfinished(line) => break,
            _ => {
                return Err(PictureError::format(
                    path,
                    format!("line {line}: expected `index,time,file`, found {record:?}"),
                ));
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A scratch directory with an empty `particles/`.
    fn scratch(name: &str) -> PathBuf {
        let dir = crate::fsutil::scratch(&format!("rundir-{name}"));
        std::fs::create_dir_all(dir.join("particles")).unwrap();
        dir
    }

    #[test]
    fn reads_case_and_times() {
        let dir = scratch("ok");
        std::fs::write(
            dir.join("case.toml"),
            "version = 1\nname = \"t\"\n[domain]\nmin = [0, 0.0]\nmax = [2.0, 1]\n[resolution]\ndx = 0.01\n\
             [[fluid]]\nname = \"water\"\nrho0 = 1000.0\n[[fluid]]\nname = \"air\"\nrho0 = 1.2\n\
             [[body]]\nname = \"wedge\"\n",
        )
        .unwrap();
        std::fs::write(
            dir.join("particles/times.csv"),
            "index,time,file\n0,0,particles_000000.vtu\n1,0.01,particles_000001.vtu\n2,0.02,particles_000002.vtu\n",
        )
        .unwrap();
        let run = RunDir::open(&dir).unwrap();
        assert_eq!(run.case_name.as_deref(), Some("t"));
        assert_eq!(run.dx, Some(0.01));
        assert_eq!(run.domain, Some((DVec3::ZERO, DVec3::new(2.0, 1.0, 0.0))));
        assert_eq!(run.dimension, 2);
        assert_eq!(run.fluids.len(), 2);
        assert_eq!(run.fluids[1].name, "air");
        assert_eq!(run.body_names, vec!["wedge".to_string()]);
        assert_eq!(run.snapshots.len(), 3);
        assert_eq!(
            run.snapshots[2].path,
            dir.join("particles/particles_000002.vtu")
        );
        assert!((run.snapshot_interval().unwrap() - 0.01).abs() < 1e-12);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn errors_name_the_file() {
        let missing = std::env::temp_dir().join("airwater-no-such-run-dir");
        let e = RunDir::open(&missing).unwrap_err();
        assert!(e.is_bad_input());
        assert!(e.to_string().contains("airwater-no-such-run-dir"), "{e}");

        let dir = scratch("bad");
        std::fs::write(
            dir.join("particles/times.csv"),
            "index,time,file\n0,zero,a.vtu\n",
        )
        .unwrap();
        let e = RunDir::open(&dir).unwrap_err();
        assert!(
            e.to_string().contains("times.csv") && e.to_string().contains("line 2"),
            "{e}"
        );
        // An unfinished last line (a run still writing) is skipped.
        std::fs::write(
            dir.join("particles/times.csv"),
            "index,time,file\n0,0,a.vtu\n1,0.0",
        )
        .unwrap();
        assert_eq!(RunDir::open(&dir).unwrap().snapshots.len(), 1);
        std::fs::write(dir.join("case.toml"), "[resolution]\ndx = \"big\"\n").unwrap();
        let e = RunDir::open(&dir).unwrap_err();
        assert!(
            e.to_string().contains("case.toml") && e.to_string().contains("resolution.dx"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
