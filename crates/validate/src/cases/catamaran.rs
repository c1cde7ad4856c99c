//! The catamaran dropped onto calm water, with air (`catamaran`) or without: no particle across the
//! hull or a wall, and with air the pocket under its wet deck against the adiabat ([`pocket`]).

mod pocket;

use crate::run::{Analysis, BodySeries, Run};
use airwater_io::plot::{LinePlot, Series};

/// The checks of the catamaran, with air (`catamaran`) or without (`catamaran-no-air`).
pub(super) fn catamaran(run: &Run) -> Analysis {
    let s = BodySeries::of(run)?;
    let p = LinePlot::new(
        format!("{}: vertical force", run.name),
        "time [s]",
        "force [kN/m]",
    )
    .with(Series::line(
        "airwater",
        s.t.iter().zip(&s.fy).map(|(&t, &f)| (t, f / 1e3)).collect(),
    ));
    let mut plots = vec![run.plot("force.png", p)?];
    // Boundary crossings of the whole run (any fluid particle through the hull or a wall).
    let crossings = run.crossings();
    let mut checks = vec![run.check(
        "particles across the hull or a wall",
        crossings.map_or("— (no summary.json)".into(), |n| n.to_string()),
        "0".into(),
        "0",
        crossings == Some(0),
    )];
    // The pocket's analysis reads 2D snapshots; an extruded catamaran is compared with the 2D
    // one instead ([`crate::pairs`]).
    if run.case.dimension() == 2 && run.case.fluids.iter().any(|f| f.name == "air") {
        let (c, p) = pocket::air_pocket(run, &s)?;
        checks.extend(c);
        plots.extend(p);
    }
    Ok((checks, plots))
}
