//! The particle snapshots of a run. A [`SnapshotWriter`] owns `DIR/particles/`:
//!
//! - `particles/particles_NNNNNN.vtu` (or `.csv`), numbered from 0 with six digits;
//! - `particles/times.csv`: `index,time,file`, one row per snapshot, flushed at once (file
//!   relative to `particles/`);
//! - for VTU, `DIR/particles.pvd`, the ParaView collection of all snapshots so far, rewritten after
//!   each one (its paths relative to `DIR`).
//!
//! With [`SnapshotFormat::None`] nothing is created or written.

use crate::csv_snapshot::write_csv_snapshot;
use crate::error::IoError;
use crate::fsutil::{self, create, create_dir};
use crate::pvd::write_pvd;
use crate::vtu::write_vtu;
use airwater_core::Simulation;
use std::fmt;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// The file format of particle snapshots.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum SnapshotFormat {
    /// VTK XML UnstructuredGrid (`.vtu`) plus a `.pvd` collection.
    #[default]
    Vtu,
    /// CSV of the fluid particles.
    Csv,
    /// No snapshots.
    None,
}

impl SnapshotFormat {
    /// The file extension ("vtu", "csv"), or `None` for [`SnapshotFormat::None`].
    pub fn extension(self) -> Option<&'static str> {
        match self {
            Self::Vtu => Some("vtu"),
            Self::Csv => Some("csv"),
            Self::None => None,
        }
    }
}

impl fmt::Display for SnapshotFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Vtu => "vtu",
            Self::Csv => "csv",
            Self::None => "none",
        })
    }
}

impl FromStr for SnapshotFormat {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "vtu" => Ok(Self::Vtu),
            "csv" => Ok(Self::Csv),
            "none" => Ok(Self::None),
            _ => Err(format!(
                "unknown snapshot format {s:?} (expected vtu, csv or none)"
            )),
        }
    }
}

/// Writes numbered particle snapshots into `DIR/particles/`.
#[derive(Debug)]
pub struct SnapshotWriter {
    dir: PathBuf,
    format: SnapshotFormat,
    /// `times.csv` and its path, open while the format is not `None`.
    times: Option<(BufWriter<File>, PathBuf)>,
    /// (time \[s\], path relative to `dir`) of every snapshot written.
    entries: Vec<(f64, String)>,
}

impl SnapshotWriter {
    /// Prepares snapshots of `format` under `dir`: creates `dir/particles/` and
    /// `dir/particles/times.csv` (truncated, with its header). With [`SnapshotFormat::None`] it
    /// touches nothing.
    pub fn new(dir: &Path, format: SnapshotFormat) -> Result<Self, IoError> {
        let mut times = None;
        if format != SnapshotFormat::None {
            let particles = dir.join("particles");
            create_dir(&particles)?;
            let path = particles.join("times.csv");
            let mut w = create(&path)?;
            writeln!(w, "index,time,file")
                .and_then(|()| w.flush())
                .map_err(|e| IoError::new("write", &path, e))?;
            times = Some((w, path));
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            format,
            times,
            entries: Vec::new(),
        })
    }

    /// The format.
    pub fn format(&self) -> SnapshotFormat {
        self.format
    }

    /// Number of snapshots written so far (the index of the next one).
    pub fn count(&self) -> usize {
        self.entries.len()
    }

    /// The output directory `DIR`.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Writes the next snapshot of `sim` and records it in `times.csv` (and `particles.pvd` for
    /// VTU). Returns the snapshot's path, or `None` for [`SnapshotFormat::None`].
    pub fn write(&mut self, sim: &Simulation) -> Result<Option<PathBuf>, IoError> {
        let (Some(ext), Some((times, times_path))) = (self.format.extension(), self.times.as_mut())
        else {
            return Ok(None);
        };
        let index = self.entries.len();
        let name = format!("particles_{index:06}.{ext}");
        let path = self.dir.join("particles").join(&name);
        match self.format {
            SnapshotFormat::Vtu => write_vtu(&path, sim)?,
            SnapshotFormat::Csv => write_csv_snapshot(&path, sim)?,
            SnapshotFormat::None => unreachable!("handled above"),
        }
        self.entries.push((sim.time, format!("particles/{name}")));
        if self.format == SnapshotFormat::Vtu {
            write_pvd(&self.dir.join("particles.pvd"), &self.entries)?;
        }
        writeln!(times, "{index},{},{}", sim.time, fsutil::csv_field(&name))
            .and_then(|()| times.flush())
            .map_err(|e| IoError::new("write", times_path, e))?;
        Ok(Some(path))
    }
}
