//! The standard outputs of a run, each an [`Output`] opened by one [`Open`] function of
//! [`standard`]: `case.toml`, `diagnostics.csv`, `probes.csv`, the snapshots (`particles/`),
//! `bodies.csv`, `checkpoint.bin` and `summary.json` (in `summary_output.rs`).

use super::summary_output::open_summary;
use super::{End, Ending, Open, Output, Schedule, Setup};
use crate::checkpoint::{Checkpoint, RunState, SeriesMark, write_checkpoint};
use crate::error::IoError;
use crate::fsutil::{remove_stale_temporaries, write_file_atomically};
use crate::series::{BodiesWriter, DiagnosticsWriter, ProbesWriter, SeriesFile};
use crate::snapshots::{SnapshotFormat, SnapshotWriter, TIMES_FILE};
use airwater_core::bodies::RigidBody;
use airwater_core::{Diagnostics, Simulation, Vector};
use std::io;
use std::path::{Path, PathBuf};

/// The outputs of every run, in the order they are written at one time.
pub fn standard<V: Vector>() -> [Open<V>; 7] {
    [
        open_case_file,
        open_diagnostics,
        open_probes,
        open_snapshots,
        open_bodies,
        open_checkpoint,
        open_summary,
    ]
}

/// The length of series `file` the checkpoint recorded.
fn recorded(dir: &Path, state: &RunState, file: &str) -> Result<u64, IoError> {
    state.series_len(file).ok_or_else(|| {
        IoError::new(
            "resume",
            &dir.join(file),
            io::Error::new(
                io::ErrorKind::InvalidData,
                "the checkpoint records no length for it",
            ),
        )
    })
}

/// `case.toml`: the resolved case, written when the run starts (again on a resume, with the end
/// time it now has).
struct CaseFile {
    path: PathBuf,
    toml: String,
    resumed: bool,
}

fn open_case_file<V: Vector>(s: &Setup<'_, V>) -> Result<Option<Box<dyn Output<V>>>, IoError> {
    Ok(Some(Box::new(CaseFile {
        path: s.dir.join("case.toml"),
        toml: s.case_toml.to_owned(),
        resumed: s.resume.is_some(),
    })))
}

impl<V: Vector> Output<V> for CaseFile {
    fn name(&self) -> &'static str {
        "case.toml"
    }

    fn start(&mut self) -> Result<(), IoError> {
        if self.resumed {
            // No half-written temporary file of the stopped process left over.
            let dir = self.path.parent().unwrap_or(Path::new("."));
            for d in [dir.to_path_buf(), dir.join("particles")] {
                remove_stale_temporaries(&d);
            }
        }
        write_file_atomically(&self.path, self.toml.as_bytes())
    }
}

/// A series file as an output: cut back to the checkpoint's length on a resumed start, its length
/// marked for the next checkpoint; `row` writes its rows at one time.
struct SeriesOutput<W, V: Vector> {
    w: W,
    resumed: bool,
    schedule: Schedule,
    row: Box<RowWriter<W, V>>,
}

/// What writes the rows of a series at one time.
type RowWriter<W, V> = dyn Fn(&mut W, &Simulation<V>) -> Result<(), IoError>;

/// The output of the series file `w` (opened for the resume `s.resume`, if any).
fn series_output<W: SeriesFile + 'static, V: Vector>(
    w: W,
    s: &Setup<'_, V>,
    schedule: Schedule,
    row: impl Fn(&mut W, &Simulation<V>) -> Result<(), IoError> + 'static,
) -> Result<Option<Box<dyn Output<V>>>, IoError> {
    Ok(Some(Box::new(SeriesOutput {
        w,
        resumed: s.resume.is_some(),
        schedule,
        row: Box::new(row),
    })))
}

impl<W: SeriesFile, V: Vector> Output<V> for SeriesOutput<W, V> {
    fn name(&self) -> &'static str {
        W::FILE
    }

    fn schedule(&self) -> Schedule {
        self.schedule
    }

    fn start(&mut self) -> Result<(), IoError> {
        if self.resumed { self.w.cut() } else { Ok(()) }
    }

    fn write(&mut self, sim: &Simulation<V>, _: &RunState) -> Result<(), IoError> {
        (self.row)(&mut self.w, sim)
    }

    fn mark(&self, state: &mut RunState) {
        state.series.push(SeriesMark {
            file: W::FILE.into(),
            len: self.w.len(),
        });
    }
}

/// `diagnostics.csv`: one row of [`Diagnostics`] per output time.
fn open_diagnostics<V: Vector>(s: &Setup<'_, V>) -> Result<Option<Box<dyn Output<V>>>, IoError> {
    let names: Vec<&str> = s.sim.fluids.iter().map(|f| f.name.as_str()).collect();
    let len = match s.resume {
        None => None,
        Some(r) => Some(recorded(s.dir, r, DiagnosticsWriter::FILE)?),
    };
    let w = DiagnosticsWriter::open_in(V::DIM, s.dir, &names, len)?;
    series_output(w, s, Schedule::Output, |w, sim| {
        w.row(&Diagnostics::of(sim))
    })
}

/// `probes.csv`: gauge pressure at the probes per output time (a run without probes has none).
fn open_probes<V: Vector>(s: &Setup<'_, V>) -> Result<Option<Box<dyn Output<V>>>, IoError> {
    if s.probes.is_empty() {
        return Ok(None);
    }
    let names: Vec<&str> = s.probes.iter().map(|(n, _)| n.as_str()).collect();
    let w = match s.resume {
        None => ProbesWriter::new(s.dir, &names)?,
        Some(r) => ProbesWriter::reopen(s.dir, &names, recorded(s.dir, r, ProbesWriter::FILE)?)?,
    };
    let points: Vec<V> = s.probes.iter().map(|(_, x)| *x).collect();
    series_output(w, s, Schedule::Output, move |w, sim| {
        let values: Vec<Option<f64>> = points
            .iter()
            .map(|x| sim.probe_gauge_pressure(*x))
            .collect();
        w.row(sim.time, &values)
    })
}

/// The snapshots in `particles/` with `times.csv` (and `particles.pvd`), per output time.
struct Snapshots(SnapshotWriter, bool);

fn open_snapshots<V: Vector>(s: &Setup<'_, V>) -> Result<Option<Box<dyn Output<V>>>, IoError> {
    if s.snapshots == SnapshotFormat::None {
        return Ok(None);
    }
    let times = format!("particles/{TIMES_FILE}");
    let w = match s.resume {
        None => SnapshotWriter::new(s.dir, s.snapshots)?,
        Some(r) => SnapshotWriter::reopen(
            s.dir,
            s.snapshots,
            r.snapshots.clone(),
            recorded(s.dir, r, &times)?,
        )?,
    };
    Ok(Some(Box::new(Snapshots(w, s.resume.is_some()))))
}

impl<V: Vector> Output<V> for Snapshots {
    fn name(&self) -> &'static str {
        "snapshots"
    }

    fn schedule(&self) -> Schedule {
        Schedule::Output
    }

    fn start(&mut self) -> Result<(), IoError> {
        if self.1 { self.0.cut() } else { Ok(()) }
    }

    fn write(&mut self, sim: &Simulation<V>, _: &RunState) -> Result<(), IoError> {
        self.0.write(sim).map(|_| ())
    }

    fn mark(&self, state: &mut RunState) {
        state.series.push(SeriesMark {
            file: format!("particles/{TIMES_FILE}"),
            len: self.0.times_len(),
        });
        state.snapshots = self.0.entries().to_vec();
    }
}

/// `bodies.csv`: one row per body per body time (a run without bodies has none).
fn open_bodies<V: Vector>(s: &Setup<'_, V>) -> Result<Option<Box<dyn Output<V>>>, IoError> {
    if s.sim.bodies.is_empty() {
        return Ok(None);
    }
    let len = match s.resume {
        None => None,
        Some(r) => Some(recorded(s.dir, r, BodiesWriter::FILE)?),
    };
    let w = BodiesWriter::open_in(V::DIM, s.dir, len)?;
    series_output(w, s, Schedule::Bodies, |w, sim: &Simulation<V>| {
        for b in &sim.bodies {
            w.row(sim.time, b.name(), &b.row())?;
        }
        Ok(())
    })
}

/// `checkpoint.bin` on the checkpoint clock and at the end (not after an output error: the series
/// may be a row ahead of the loop, the last good checkpoint stays).
struct CheckpointFile {
    dir: PathBuf,
    case_toml: String,
}

fn open_checkpoint<V: Vector>(s: &Setup<'_, V>) -> Result<Option<Box<dyn Output<V>>>, IoError> {
    Ok(Some(Box::new(CheckpointFile {
        dir: s.dir.to_path_buf(),
        case_toml: s.case_toml.to_owned(),
    })))
}

impl CheckpointFile {
    fn save<V: Vector>(&self, sim: &Simulation<V>, state: &RunState) -> Result<(), IoError> {
        write_checkpoint(
            &self.dir,
            &Checkpoint {
                writer: format!("airwater {}", env!("CARGO_PKG_VERSION")),
                case_toml: self.case_toml.clone(),
                sim: sim.state(),
                run: state.clone(),
            },
        )
    }
}

impl<V: Vector> Output<V> for CheckpointFile {
    fn name(&self) -> &'static str {
        "checkpoint"
    }

    fn schedule(&self) -> Schedule {
        Schedule::Checkpoint
    }

    fn write(&mut self, sim: &Simulation<V>, state: &RunState) -> Result<(), IoError> {
        self.save(sim, state)
    }

    fn finish(&mut self, sim: &Simulation<V>, ending: &Ending<'_>) -> Result<(), IoError> {
        match ending.end {
            End::Output(_) => Ok(()),
            _ => self.save(sim, ending.state),
        }
    }
}
