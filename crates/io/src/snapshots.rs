//! The particle snapshots of a run. A [`SnapshotWriter`] owns `DIR/particles/`:
//!
//! - `particles/particles_NNNNNN.vtu` (or `.csv`), numbered from 0 with six digits;
//! - `particles/times.csv`: `index,time,file`, one row per snapshot, flushed at once (file
//!   relative to `particles/`);
//! - for VTU, `DIR/particles.pvd`, the ParaView collection of all snapshots so far, rewritten after
//!   each one (its paths relative to `DIR`).
//!
//! With [`SnapshotFormat::None`] nothing is created or written.
//!
//! [`SnapshotWriter::resume`] continues the numbering of a resumed run: `times.csv` is cut back to
//! its length at the checkpoint, snapshot files numbered past the checkpoint's are removed (they are
//! written again), and the collection is rewritten from the checkpoint's list.

use crate::csv_snapshot::write_csv_snapshot;
use crate::error::IoError;
use crate::fsutil::{self, create, create_dir};
use crate::pvd::write_pvd;
use crate::vtu::write_vtu;
use airwater_core::{Simulation, Vector};
use std::fmt;
use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Read, Write};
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

/// The header of `particles/times.csv`.
pub const TIMES_HEADER: &str = "index,time,file";
/// `times.csv`, in `DIR/particles/`.
pub const TIMES_FILE: &str = "times.csv";

/// Writes numbered particle snapshots into `DIR/particles/`.
#[derive(Debug)]
pub struct SnapshotWriter {
    dir: PathBuf,
    format: SnapshotFormat,
    /// `times.csv` and its path, open while the format is not `None`.
    times: Option<(BufWriter<File>, PathBuf)>,
    /// Bytes in `times.csv`.
    times_len: u64,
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
            writeln!(w, "{TIMES_HEADER}")
                .and_then(|()| w.flush())
                .map_err(|e| IoError::new("write", &path, e))?;
            times = Some((w, path));
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            format,
            times,
            times_len: TIMES_HEADER.len() as u64 + 1,
            entries: Vec::new(),
        })
    }

    /// Continues the snapshots of a resumed run: `entries` are the snapshots the checkpoint lists
    /// (time \[s\], path relative to `dir`), `times_len` the length `times.csv` had then. Cuts
    /// `times.csv` back to it, removes snapshot files numbered from `entries.len()` on and rewrites
    /// `particles.pvd` (VTU).
    pub fn resume(
        dir: &Path,
        format: SnapshotFormat,
        entries: Vec<(f64, String)>,
        times_len: u64,
    ) -> Result<Self, IoError> {
        let mut w = Self::reopen(dir, format, entries, times_len)?;
        w.cut()?;
        Ok(w)
    }

    /// [`Self::resume`] without changing anything: checks `times.csv` against the checkpoint and
    /// keeps it open; [`Self::cut`] then does the rest.
    pub(crate) fn reopen(
        dir: &Path,
        format: SnapshotFormat,
        entries: Vec<(f64, String)>,
        times_len: u64,
    ) -> Result<Self, IoError> {
        if format == SnapshotFormat::None {
            return Ok(Self {
                dir: dir.to_path_buf(),
                format,
                times: None,
                times_len: 0,
                entries,
            });
        }
        let path = dir.join("particles").join(TIMES_FILE);
        let file = fsutil::open_to_resume(&path, times_len)?;
        let rows = BufReader::new((&file).take(times_len))
            .lines()
            .count()
            .saturating_sub(1);
        if rows != entries.len() {
            return Err(fsutil::resume_error(
                &path,
                format!(
                    "{rows} snapshots listed up to the checkpoint, the checkpoint has {}",
                    entries.len()
                ),
            ));
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            format,
            times: Some((BufWriter::new(file), path)),
            times_len,
            entries,
        })
    }

    /// After [`Self::reopen`]: cuts `times.csv` back to its length at the checkpoint, removes the
    /// snapshot files numbered from the checkpoint's count on (they are written again) and rewrites
    /// `particles.pvd` (VTU).
    pub(crate) fn cut(&mut self) -> Result<(), IoError> {
        let (Some(ext), Some((times, path))) = (self.format.extension(), self.times.as_mut())
        else {
            return Ok(());
        };
        let file = times
            .get_ref()
            .try_clone()
            .map_err(|e| IoError::new("open", path, e))?;
        *times = fsutil::append_at(file, path, self.times_len)?;
        let particles = self.dir.join("particles");
        if let Ok(list) = std::fs::read_dir(&particles) {
            for e in list.flatten() {
                let name = e.file_name();
                let Some(index) = name
                    .to_str()
                    .and_then(|n| n.strip_prefix("particles_"))
                    .and_then(|n| n.strip_suffix(&format!(".{ext}")))
                    .and_then(|n| n.parse::<usize>().ok())
                else {
                    continue;
                };
                if index >= self.entries.len() {
                    std::fs::remove_file(e.path())
                        .map_err(|err| IoError::new("remove", &e.path(), err))?;
                }
            }
        }
        if self.format == SnapshotFormat::Vtu {
            write_pvd(&self.dir.join("particles.pvd"), &self.entries)?;
        }
        Ok(())
    }

    /// The snapshots written so far: (time \[s\], path relative to the output directory).
    pub fn entries(&self) -> &[(f64, String)] {
        &self.entries
    }

    /// Length of `particles/times.csv` so far \[bytes\] (0 without snapshots).
    pub fn times_len(&self) -> u64 {
        self.times_len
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
    pub fn write<V: Vector>(&mut self, sim: &Simulation<V>) -> Result<Option<PathBuf>, IoError> {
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
        let row = format!("{index},{},{}\n", sim.time, fsutil::csv_field(&name));
        times
            .write_all(row.as_bytes())
            .and_then(|()| times.flush())
            .map_err(|e| IoError::new("write", times_path, e))?;
        self.times_len += row.len() as u64;
        Ok(Some(path))
    }
}
