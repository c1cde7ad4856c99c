//! `summary.json`: how a run ended and its key figures, written at the end (pretty-printed,
//! atomically): `status` `completed`, `failed` (with `reason` and `failure`) or `interrupted` (a
//! signal; `reason` names it, and the run continues with `airwater run --resume DIR`).

use crate::error::IoError;
use crate::fsutil::write_atomically;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use std::io::Write;
use std::path::{Path, PathBuf};

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Reached its end time.
    Completed,
    /// Stopped by an error (see `reason`).
    Failed,
    /// Stopped by the user.
    Interrupted,
}

/// Where and why a run stopped early, for scripts (`reason` says the same in words).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    /// `non_finite`, `left_domain`, `time_step`, `crossing`, `body_overlap`, `output` (a file could
    /// not be written) or `signal` (interrupted).
    pub kind: String,
    /// Simulated time \[s\].
    pub time: f64,
    /// Step.
    pub step: u64,
    /// The particle concerned ("fluid particle 12 (water)"), when there is one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub particle: Option<String>,
    /// Its position \[m\], when known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<Vec<f64>>,
}

/// The summary of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Case name.
    pub case: String,
    /// How the run ended.
    pub status: Status,
    /// Why it failed or was interrupted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// The same, structured.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<Failure>,
    /// Number of fluid particles.
    pub particles: usize,
    /// Number of boundary (wall and body) particles.
    pub boundary_particles: usize,
    /// Time steps taken.
    pub steps: u64,
    /// Simulated time reached \[s\].
    pub simulated_time: f64,
    /// Wall-clock duration of the run \[s\].
    pub wall_seconds: f64,
    /// Fluid particles × steps per wall-clock second [1/s].
    pub particle_steps_per_second: f64,
    /// The case's key results, by name.
    pub results: Map<String, Value>,
}

impl Summary {
    /// Writes `dir/summary.json` (pretty-printed, atomically) and returns its path.
    pub fn write(&self, dir: &Path) -> Result<PathBuf, IoError> {
        let path = dir.join("summary.json");
        write_atomically(&path, |w| {
            serde_json::to_writer_pretty(&mut *w, self)?;
            writeln!(w)
        })?;
        Ok(path)
    }
}
