//! airwater-validate: the paper's tests (Yan, Monaghan, Valizadeh & Xu 2015) as a library. It
//! analyses the directory a finished run left (`bodies.csv`, `summary.json`, the snapshots) and
//! compares it with theory; it runs no simulation.
//!
//! - [`theory`]: the analytic and semi-analytic results (wedge entry, piston, bubble, air pocket,
//!   elliptical drop);
//! - [`analysis`]: fits, periods, derivatives and clusters of sampled series;
//! - [`cases`]: one file per paper case behind [`PaperCase`], listed in [`CASES`]; [`pairs`]: the
//!   comparisons of a case with air and its twin without;
//! - [`voids`]: the void in the air near a body, checked for every case with air and a body;
//! - [`Run`]: what a case run left; [`Check`]: one comparison; [`quick_widening`]: the tolerances
//!   of `--quick`.

pub mod analysis;
pub mod cases;
mod check;
pub mod pairs;
mod run;
pub mod theory;
pub mod voids;

pub use cases::{CASES, PaperCase, analyse, find};
pub use check::{Check, Plot, QUICK_ORDER, percent, quick_widening};
pub use run::{Analysis, Run};
