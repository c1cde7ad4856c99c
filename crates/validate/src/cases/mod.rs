//! The paper's cases, one file each, behind [`PaperCase`]; [`CASES`] lists them in the order
//! `airwater validate` runs them, and [`analyse`] compares a set of runs with theory (each case's
//! own checks, then [`crate::pairs`]).

mod bubble;
mod catamaran;
mod constant_speed;
mod free_fall;
mod piston;

pub use bubble::Bubble;
pub use catamaran::Catamaran;
pub use constant_speed::ConstantSpeed;
pub use free_fall::FreeFall;
pub use piston::PistonCase;

use crate::check::{Check, Plot};
use crate::run::{Analysis, Run};

/// A case of the paper: its name (the built-in case file), its `--quick` resolution, and the
/// comparisons of its run with theory.
pub trait PaperCase {
    /// The built-in case's name.
    fn name(&self) -> &'static str;
    /// The `--quick` resolution \[m\].
    fn quick_dx(&self) -> f64;
    /// The checks of `run` and the plots written into its directory.
    fn analyse(&self, run: &Run) -> Analysis;
}

/// Every case, in the order `airwater validate` runs them.
pub const CASES: &[&dyn PaperCase] = &[
    &ConstantSpeed("wedge-constant-speed-no-air"),
    &ConstantSpeed("wedge-constant-speed"),
    &FreeFall("wedge-no-air"),
    &FreeFall("wedge"),
    &PistonCase,
    &Bubble,
    &Catamaran("catamaran-no-air"),
    &Catamaran("catamaran"),
];

/// The case called `name`.
pub fn find(name: &str) -> Option<&'static dyn PaperCase> {
    CASES.iter().copied().find(|c| c.name() == name)
}

/// The checks and plots of `runs` (each a run of one of [`CASES`]): each case's own, a failed
/// `analysis` check where one could not be made, then those of the pairs with and without air.
pub fn analyse(runs: &[Run]) -> (Vec<Check>, Vec<Plot>) {
    let (mut checks, mut plots) = (Vec::new(), Vec::new());
    for run in runs {
        let result = match find(&run.name) {
            Some(case) => case.analyse(run),
            None => Err(anyhow::anyhow!("`{}` is not a validated case", run.name)),
        };
        match result {
            Ok((c, p)) => {
                checks.extend(c);
                plots.extend(p);
            }
            Err(e) => checks.push(Check::analysis_failed(&run.name, &e)),
        }
    }
    checks.extend(crate::pairs::pairs(runs));
    (checks, plots)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_case_is_a_built_in_case_with_its_quick_dx() {
        let names: Vec<&str> = CASES.iter().map(|c| c.name()).collect();
        assert_eq!(names.len(), 8);
        for c in CASES {
            let case = airwater_case::load(c.name(), &[]).unwrap();
            assert!(c.quick_dx() >= case.resolution.dx, "{}", c.name());
            assert!(std::ptr::eq(find(c.name()).unwrap().name(), c.name()));
        }
        assert!(find("dam-break").is_none());
    }
}
