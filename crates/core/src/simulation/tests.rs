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

/// The peak speed is the largest fluid speed of every state the run passed through, the ones
/// between the output times included: after each step, the running maximum taken by hand.
#[test]
fn the_peak_speed_is_the_largest_speed_of_every_step() {
    let mut s = sim();
    let fastest = |s: &crate::Simulation| {
        s.particles.vel[..s.len()]
            .iter()
            .map(|v| v.length())
            .fold(0.0, crate::Real::max)
    };
    let mut by_hand = fastest(&s);
    let mut dipped = false;
    for _ in 0..60 {
        s.step().unwrap();
        let now = fastest(&s);
        dipped |= now < by_hand;
        by_hand = by_hand.max(now);
        let d = crate::diagnostics::Diagnostics::of(&s);
        assert_eq!(d.peak_speed, by_hand);
        assert_eq!(d.max_speed, now);
    }
    // The swirl slows where it meets the wall: the speed now is below the peak.
    assert!(dipped);
}
