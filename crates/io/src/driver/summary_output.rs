//! `summary.json` as an [`Output`]: how the run ended ([`End`]) and its key results, written at the
//! end.

use super::{End, Ending, Output, Setup};
use crate::error::IoError;
use crate::summary::{Failure, Status, Summary};
use airwater_core::bodies::RigidBody;
use airwater_core::simulation::Place;
use airwater_core::{Diagnostics, Simulation, StepError, Vector};
use std::path::{Path, PathBuf};

/// The name of signal `sig` (SIGINT, SIGTERM).
pub fn signal_name(sig: i32) -> &'static str {
    match sig {
        2 => "SIGINT",
        15 => "SIGTERM",
        _ => "a signal",
    }
}

impl End {
    /// The status `summary.json` gives this end.
    pub fn status(&self) -> Status {
        match self {
            End::Completed => Status::Completed,
            End::Failed(_) | End::Output(_) => Status::Failed,
            End::Interrupted(_) => Status::Interrupted,
        }
    }

    /// Why the run stopped, in words (none for a completed run); `dir` is the output directory,
    /// named for the resume.
    pub fn reason<V: Vector>(&self, sim: &Simulation<V>, dir: &Path) -> Option<String> {
        match self {
            End::Completed => None,
            End::Failed(e) => Some(e.to_string()),
            End::Interrupted(sig) => Some(format!(
                "interrupted by {} at t = {:.6} s (step {}); continue with `airwater run --resume {}`",
                signal_name(*sig),
                sim.time,
                sim.step_count,
                dir.display()
            )),
            End::Output(e) => Some(format!("an output could not be written: {e}")),
        }
    }

    /// The same for scripts.
    pub fn failure<V: Vector>(&self, sim: &Simulation<V>) -> Option<Failure> {
        let at = |kind: &str| Failure {
            kind: kind.into(),
            time: sim.time,
            step: sim.step_count,
            ..Default::default()
        };
        match self {
            End::Completed => None,
            End::Failed(e) => Some(failure_of(e)),
            End::Interrupted(_) => Some(at("signal")),
            End::Output(_) => Some(at("output")),
        }
    }
}

/// The structured form of a step error.
fn failure_of(e: &StepError) -> Failure {
    let at = |kind: &str, time: f64, step: u64| Failure {
        kind: kind.into(),
        time,
        step,
        ..Default::default()
    };
    let placed = |kind: &str, time: f64, step: u64, what: &str, place: &Place| Failure {
        particle: Some(what.to_owned()),
        position: Some(place.0.clone()),
        ..at(kind, time, step)
    };
    match e {
        StepError::LeftDomain {
            time,
            step,
            what,
            at,
        } => placed("left_domain", *time, *step, what, at),
        StepError::NonFinite { time, step, .. } => at("non_finite", *time, *step),
        StepError::TimeStepTooSmall { time, step, .. } => at("time_step", *time, *step),
        StepError::Crossed {
            time,
            step,
            what,
            at,
            ..
        } => placed("crossing", *time, *step, what, at),
        StepError::BodyOverlap {
            time,
            step,
            what,
            at,
        } => placed("body_overlap", *time, *step, what, at),
    }
}

/// The key results of `summary.json`.
pub fn results<V: Vector>(
    sim: &Simulation<V>,
    probes: &[(String, V)],
) -> serde_json::Map<String, serde_json::Value> {
    let diag = Diagnostics::of(sim);
    let mut results = serde_json::Map::new();
    results.insert("max_speed".into(), diag.max_speed.into());
    results.insert("crossings".into(), diag.crossings.into());
    results.insert("kinetic_energy".into(), diag.kinetic_energy.into());
    for (f, d) in sim.fluids.iter().zip(&diag.fluids) {
        let f = &f.name;
        results.insert(format!("mass_{f}"), d.mass.into());
        results.insert(format!("rho_min_{f}"), d.rho_min.into());
        results.insert(format!("rho_max_{f}"), d.rho_max.into());
    }
    for (name, x) in probes {
        if let Some(p) = sim.probe_gauge_pressure(*x) {
            results.insert(format!("probe_{name}"), p.into());
        }
    }
    // 2D: x, y, θ, v_y and f_y; 3D: x, y, z, v_z and f_z (the vertical is the last axis).
    let up = V::DIM - 1;
    let names = if V::DIM == 3 {
        ["x", "y", "z", "vz", "fz"]
    } else {
        ["x", "y", "theta", "vy", "fy"]
    };
    for b in &sim.bodies {
        let n = b.name();
        let (x, v, (f, _)) = (b.position(), b.velocity(), b.loads());
        let third = if V::DIM == 3 { x.axis(2) } else { b.row()[2] };
        let values = [x.axis(0), x.axis(1), third, v.axis(up), f.axis(up)];
        for (key, value) in names.iter().zip(values) {
            results.insert(format!("body_{n}_{key}"), value.into());
        }
    }
    results
}

/// `summary.json`.
struct SummaryFile<V> {
    dir: PathBuf,
    case: String,
    probes: Vec<(String, V)>,
}

pub(super) fn open_summary<V: Vector>(
    s: &Setup<'_, V>,
) -> Result<Option<Box<dyn Output<V>>>, IoError> {
    Ok(Some(Box::new(SummaryFile {
        dir: s.dir.to_path_buf(),
        case: s.case_name.to_owned(),
        probes: s.probes.to_vec(),
    })))
}

impl<V: Vector> Output<V> for SummaryFile<V> {
    fn name(&self) -> &'static str {
        "summary.json"
    }

    fn finish(&mut self, sim: &Simulation<V>, ending: &Ending<'_>) -> Result<(), IoError> {
        let end = ending.end;
        Summary {
            case: self.case.clone(),
            status: end.status(),
            reason: end.reason(sim, &self.dir),
            failure: end.failure(sim),
            particles: sim.len(),
            boundary_particles: sim.boundary_len(),
            steps: sim.step_count,
            simulated_time: sim.time.max(0.0),
            wall_seconds: ending.wall_seconds,
            particle_steps_per_second: ending.particle_steps_per_second,
            results: results(sim, &self.probes),
        }
        .write(&self.dir)
        .map(|_| ())
    }
}
