//! airwater-io: the outputs of a run. They observe a [`airwater_core::Simulation`] and never change
//! it:
//!
//! - [`vtu`]: a snapshot as a VTK XML UnstructuredGrid for ParaView; [`pvd`]: the collection of
//!   snapshots with their times;
//! - [`csv_snapshot`]: a snapshot of the fluid particles as CSV;
//! - [`snapshots`]: numbered snapshots in `DIR/particles/` with `times.csv` and `particles.pvd`;
//! - [`series`]: `diagnostics.csv`, `probes.csv`, `bodies.csv`, flushed row by row; [`series_read`]:
//!   the same read back by column name, and `summary.json` as its [`Summary`];
//! - [`summary`]: `summary.json` at the end of a run;
//! - [`checkpoint`]: `checkpoint.bin`, the state to resume a run from;
//! - [`driver`]: the time loop of a run, which hands the simulation to every output on its clock;
//! - [`error`]: [`IoError`], which names the operation and the path, and [`PictureError`].
//!
//! Pictures and plots of a finished (or running) run, read back from its directory:
//!
//! - [`run_dir`]: `DIR/case.toml` (dx, domain, fluids, bodies) and `DIR/particles/times.csv`;
//! - [`snapshot_read`]: a `.vtu` or `.csv` snapshot read back into reused buffers;
//! - [`render`]: particle pictures (PNG) coloured by fluid or by a field;
//! - [`animation`]: an animated GIF of the run;
//! - [`plot`]: line plots with title, axis labels, legend, solid and dashed series (the library
//!   for `plot` and `validate`); [`run_plots`]: the plots of `bodies.csv`, `probes.csv` and
//!   `diagnostics.csv`;
//! - [`colour`]: every colour and colour map; [`image`]: the RGB buffer and PNG encoding; [`text`]:
//!   the embedded font.
//!
//! Whole files (snapshots, the collection, the summary) are written to a temporary sibling and
//! renamed into place, so none is ever seen half-written.

pub mod animation;
pub mod checkpoint;
pub mod colour;
pub mod csv_snapshot;
pub mod driver;
pub mod error;
mod fsutil;
pub mod image;
pub mod plot;
pub mod projection;
pub mod pvd;
pub mod render;
pub mod run_dir;
pub mod run_plots;
pub mod series;
pub mod series_read;
pub mod snapshot_read;
pub mod snapshots;
pub mod summary;
pub mod text;
pub mod vtu;

pub use checkpoint::{
    CHECKPOINT_FILE, Checkpoint, RunState, SeriesMark, read_checkpoint, write_checkpoint,
};
pub use csv_snapshot::{CSV_SNAPSHOT_HEADER, write_csv_snapshot, write_csv_snapshot_to};
pub use error::{IoError, PictureError};
pub use fsutil::{remove_stale_temporaries, write_file_atomically};
pub use pvd::{write_pvd, write_pvd_to};
pub use series::{
    BODIES_HEADER, BodiesWriter, DIAGNOSTICS_COLUMNS, DiagnosticsWriter, PEAK_SPEED_COLUMN,
    ProbesWriter,
};
pub use series_read::{
    BodyRow, DiagnosticsRow, DiagnosticsSeries, FluidColumns, ProbesSeries, SeriesTable,
    read_bodies, read_diagnostics, read_probes, read_summary,
};
pub use snapshots::{SnapshotFormat, SnapshotWriter};
pub use summary::{Failure, Status, Summary};
pub use vtu::{write_vtu, write_vtu_to};
