//! airwater-io: the outputs of a run. They observe a [`airwater_core::Simulation`] and never change
//! it:
//!
//! - [`vtu`]: a snapshot as a VTK XML UnstructuredGrid for ParaView; [`pvd`]: the collection of
//!   snapshots with their times;
//! - [`csv_snapshot`]: a snapshot of the fluid particles as CSV;
//! - [`snapshots`]: numbered snapshots in `DIR/particles/` with `times.csv` and `particles.pvd`;
//! - [`series`]: `diagnostics.csv`, `probes.csv`, `bodies.csv`, flushed row by row;
//! - [`summary`]: `summary.json` at the end of a run;
//! - [`checkpoint`]: `checkpoint.bin`, the state to resume a run from;
//! - [`error`]: [`IoError`], which names the operation and the path.
//!
//! Whole files (snapshots, the collection, the summary) are written to a temporary sibling and
//! renamed into place, so none is ever seen half-written.

pub mod checkpoint;
pub mod csv_snapshot;
pub mod error;
mod fsutil;
pub mod pvd;
pub mod series;
pub mod snapshots;
pub mod summary;
pub mod vtu;

pub use checkpoint::{
    CHECKPOINT_FILE, Checkpoint, RunState, SeriesMark, read_checkpoint, write_checkpoint,
};
pub use csv_snapshot::{CSV_SNAPSHOT_HEADER, write_csv_snapshot, write_csv_snapshot_to};
pub use error::IoError;
pub use fsutil::{remove_stale_temporaries, write_file_atomically};
pub use pvd::{write_pvd, write_pvd_to};
pub use series::{
    BODIES_HEADER, BodiesWriter, DIAGNOSTICS_COLUMNS, DiagnosticsWriter, ProbesWriter,
};
pub use snapshots::{SnapshotFormat, SnapshotWriter};
pub use summary::{Failure, Status, Summary};
pub use vtu::{write_vtu, write_vtu_to};
