//! One comparison of a run with theory ([`Check`]), a plot written beside it ([`Plot`]), and the
//! widening of the relative tolerances with `--quick` ([`quick_widening`]).

/// One comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// The case's name.
    pub case: String,
    /// What is compared.
    pub quantity: String,
    /// The value measured, in words and numbers.
    pub measured: String,
    /// The value expected.
    pub theory: String,
    /// The tolerance, in words (`±3.2 %`, `within`, `0`).
    pub tolerance: String,
    /// Whether the comparison holds.
    pub pass: bool,
}

impl Check {
    /// A failed check of `case` saying that its analysis failed, and why.
    pub fn analysis_failed(case: &str, why: &anyhow::Error) -> Self {
        Check {
            case: case.into(),
            quantity: "analysis".into(),
            measured: format!("{why:#}"),
            theory: "—".into(),
            tolerance: "—".into(),
            pass: false,
        }
    }
}

/// A plot an analysis wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct Plot {
    /// The case's name.
    pub case: String,
    /// The PNG's path relative to the output directory of the suite (`CASE/FILE`).
    pub file: String,
}

/// `100 f` with the digits it needs (2, 3.2, 26).
pub fn percent(f: f64) -> String {
    let p = 100.0 * f;
    if (p - p.round()).abs() < 1e-9 || p >= 10.0 {
        format!("{p:.0}")
    } else {
        format!("{p:.1}")
    }
}

/// The order at which `--quick` widens the tolerances: the slowest convergence measured among the
/// paper's cases, the piston's period error (order 0.7).
pub const QUICK_ORDER: f64 = 0.7;

/// With `--quick`, every relative tolerance is multiplied by `(dx_quick / dx_case)^0.7`: the error
/// a check allows at the case's own resolution, grown as the slowest measured convergence would
/// grow it at the coarse one (wedges × 1.62, piston, bubble and catamaran × 2.64). Band checks with
/// no tolerance ("within", "< 1", "earlier", counts) are not widened, nor the wedges' force noise
/// (its limit is stated at the run's dx) and the void in the air near a body ([`crate::voids`]).
pub fn quick_widening(dx_quick: f64, dx_case: f64) -> f64 {
    (dx_quick / dx_case).powf(QUICK_ORDER).max(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quick_widens_by_the_slowest_measured_order() {
        // Twice the dx: 2^0.7 = 1.6245; four times: 4^0.7 = 2.6390; never narrower.
        assert!((quick_widening(0.01, 0.005) - 1.624_504_792_7).abs() < 1e-9);
        assert!((quick_widening(0.02, 0.005) - 2.639_015_821_5).abs() < 1e-9);
        assert_eq!(quick_widening(0.005, 0.01), 1.0);
        assert_eq!(percent(0.02), "2");
        assert_eq!(percent(0.02 * 1.6245), "3.2");
        assert_eq!(percent(0.2 * 2.639), "53");
    }
}
