//! Tests of the simulation's step.

use crate::checkpoint::tests::sim;

/// Lists kept over several steps with a skin give the run of lists built every step, within
/// round-off (the pairs come in another order; those beyond the support add exactly zero). The
/// swirl moves about 0.1 h per step: a skin of h keeps the lists for a few steps.
#[test]
fn kept_neighbour_lists_agree_with_lists_built_every_step() {
    let mut kept = sim().with_neighbour_skin(1.0).unwrap();
    let mut every = sim().with_neighbour_skin(0.0).unwrap();
    let (kept0, every0) = (kept.neighbour_builds, every.neighbour_builds);
    for _ in 0..60 {
        kept.step().unwrap();
        every.step().unwrap();
    }
    assert_eq!(every.neighbour_builds - every0, 60);
    let builds = kept.neighbour_builds - kept0;
    assert!(builds > 1 && builds < 30, "{builds} builds");
    assert_eq!(kept.time.to_bits(), every.time.to_bits());
    let (ka, ea) = (kept.id_order(), every.id_order());
    for (&i, &j) in ka.iter().zip(&ea) {
        let (i, j) = (i as usize, j as usize);
        let (pk, pe) = (&kept.particles, &every.particles);
        assert!((pk.pos[i] - pe.pos[j]).length() < 1e-12, "{i}");
        assert!((pk.rho[i] - pe.rho[j]).abs() < 1e-9 * pe.rho[j], "{i}");
        assert!((pk.acc[i] - pe.acc[j]).length() < 1e-9 * (1.0 + pe.acc[j].length()));
    }
}
