//! The paper's cases, one file each, behind [`PaperCase`]; [`CASES`] lists them in the order
//! `airwater validate` runs them, and [`analyse`] compares a set of runs with theory (each case's
//! own checks, then [`crate::pairs`]).

mod bubble;
mod catamaran;
mod constant_speed;
mod entry3d;
mod free_fall;
mod piston;
mod still_tank;

use crate::check::{Check, Plot};
use crate::run::{Analysis, Run};

/// A case of the paper: its name (the built-in case file), its `--quick` resolution, and the
/// comparisons of its run with theory.
pub trait PaperCase: Sync {
    /// The built-in case's name.
    fn name(&self) -> &'static str;
    /// The `--quick` resolution \[m\].
    fn quick_dx(&self) -> f64;
    /// The checks of `run` and the plots written into its directory.
    fn analyse(&self, run: &Run) -> Analysis;
}

/// A [`PaperCase`] given by its name, its `--quick` resolution and its analysis.
pub struct Case {
    /// The built-in case's name.
    pub name: &'static str,
    /// The `--quick` resolution \[m\].
    pub quick_dx: f64,
    /// The checks of a run and the plots written into its directory.
    pub analyse: fn(&Run) -> Analysis,
}

impl PaperCase for Case {
    fn name(&self) -> &'static str {
        self.name
    }

    fn quick_dx(&self) -> f64 {
        self.quick_dx
    }

    fn analyse(&self, run: &Run) -> Analysis {
        (self.analyse)(run)
    }
}

/// Every case, in the order `airwater validate` runs them: the wedge at constant speed and in free
/// fall, the piston, the rising bubble and the catamaran, each with air and without where it has
/// both; then the 3D cone (without air and with it) and sphere at constant speed, the cone and the sphere in free fall, the
/// wedge at constant speed extruded along a periodic axis, the piston in a square duct, the
/// catamaran extruded along a periodic axis, the bubble in 3D and water under air at rest in
/// a closed box, in 2D and in 3D. A static, so that each case has one address: [`find`]
/// returns the very entry.
pub static CASES: &[&dyn PaperCase] = &[
    &case(
        "wedge-constant-speed-no-air",
        0.01,
        constant_speed::constant_speed,
    ),
    &case("wedge-constant-speed", 0.01, constant_speed::constant_speed),
    &case("wedge-no-air", 0.01, free_fall::free_fall),
    &case("wedge", 0.01, free_fall::free_fall),
    &case("piston", 0.01, piston::piston),
    &case("bubble", 0.01, bubble::bubble_rise),
    &case("catamaran-no-air", 0.02, catamaran::catamaran),
    &case("catamaran", 0.02, catamaran::catamaran),
    &case("cone-entry", 0.0075, entry3d::constant_speed),
    &case("cone-entry-air", 0.01, entry3d::constant_speed),
    &case("sphere-entry", 0.0075, entry3d::constant_speed),
    &case("cone-drop", 0.0075, entry3d::free_fall),
    &case("sphere-drop", 0.0075, entry3d::free_fall),
    &case("wedge-extruded", 0.01, constant_speed::constant_speed),
    &case("piston-3d", 0.01, piston::piston),
    &case("catamaran-extruded", 0.02, catamaran::catamaran),
    &case("bubble-3d", 0.02, bubble::bubble_rise),
    &case("still-tank", 0.02, still_tank::still_tank),
    &case("still-tank-3d", 0.02, still_tank::still_tank),
];

const fn case(name: &'static str, quick_dx: f64, analyse: fn(&Run) -> Analysis) -> Case {
    Case {
        name,
        quick_dx,
        analyse,
    }
}

/// The case called `name`.
pub fn find(name: &str) -> Option<&'static dyn PaperCase> {
    CASES.iter().copied().find(|c| c.name() == name)
}

/// The checks and plots of `runs` (each a run of one of [`CASES`]): each case's own, a failed
/// `analysis` check where one could not be made, the void in the air near the body
/// ([`crate::voids`]) of each case with both, then those of the pairs with and without air.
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
        match crate::voids::check(run) {
            Ok(c) => checks.extend(c),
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
        assert_eq!(names.len(), 19);
        for c in CASES {
            let case = airwater_case::load(c.name(), &[]).unwrap();
            assert!(c.quick_dx() >= case.resolution.dx, "{}", c.name());
            assert!(std::ptr::eq(find(c.name()).unwrap().name(), c.name()));
        }
        assert!(find("dam-break").is_none());
    }

    /// A quick run resolves every fluid region by the solver's own rule (no resolution warning
    /// names a region: the bubble at R/10, not R/5). A thin rigid body (the piston's 5 dx) may
    /// still be named. The one exception is the 3D bubble, quick at R/5: at R/10 its run to the
    /// cap takes hours on two cores.
    #[test]
    fn quick_resolutions_resolve_every_region() {
        for c in CASES.iter().filter(|c| c.name() != "bubble-3d") {
            let dx = format!("resolution.dx={}", c.quick_dx());
            let case = airwater_case::load(c.name(), &[dx]).unwrap();
            let regions: Vec<String> = airwater_case::coarse::coarse_features(&case)
                .into_iter()
                .filter(|line| line.contains("region["))
                .collect();
            assert!(regions.is_empty(), "{}: {regions:?}", c.name());
        }
    }
}
