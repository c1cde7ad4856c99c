//! airwater-core: two-phase weakly compressible SPH (Monaghan & Rafiee 2013) with boundary force
//! particles (Monaghan & Kajtar 2009), after Yan, Monaghan, Valizadeh & Xu (2015).
//!
//! The core knows nothing of files or terminals: `airwater-case` builds a [`Simulation`], the outputs
//! observe it, and the command-line tool wires them together.

pub mod bodies;
pub mod checkpoint;
pub mod diagnostics;
pub mod fluid;
pub mod integrator;
pub mod kernel;
pub mod math;
pub mod neighbours;
pub mod particles;
pub mod physics;
pub mod relax;
pub mod rigid3;
#[doc(hidden)]
pub mod sample;
pub mod simulation;
pub mod timing;

pub use checkpoint::{ParticleState, RestoreError, SimState};
pub use diagnostics::Diagnostics;
pub use fluid::{Eos, Fluid};
pub use math::{Real, Vec2, Vec3, Vector};
pub use simulation::{Settings, SetupError, Simulation, StepError};
pub use timing::PhaseTimes;
