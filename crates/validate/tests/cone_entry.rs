//! The built-in 3D `cone-entry` at its own resolution (dx = 7.5 mm): the impulse of the water's
//! vertical force on a 30° cone driven in at 1 m/s, from 20 ms (Wagner wetted radius 6 dx) to
//! 45 ms, lies between the impulses of the von Kármán and the Wagner models of the wetted disc.

use airwater_case::load;
use airwater_core::Real;
use airwater_validate::theory::entry3d::{AddedMass, Body, Model};

#[test]
fn a_cone_driven_into_water_feels_a_force_between_von_karman_and_wagner_in_3d() {
    let case = load("cone-entry", &[]).unwrap_or_else(|e| panic!("{e}"));
    let mut sim = case.build_3d().unwrap_or_else(|e| panic!("{e}")).simulation;
    let (from, end) = (0.02, case.run.end_time);
    let mut impulse = 0.0;
    let mut last = (sim.time, sim.bodies[0].force.z);
    while sim.time < end {
        sim.step().unwrap_or_else(|e| panic!("{e}"));
        let now = (sim.time, sim.bodies[0].force.z);
        if last.0 >= from {
            impulse += 0.5 * (last.1 + now.1) * (now.0 - last.0);
        }
        last = now;
    }
    let body = Body::Cone {
        deadrise: (30.0 as Real).to_radians(),
    };
    // `F = a p (V t)^{p−1} V²` at V = 1 m/s, integrated from `from` to the last step's time.
    let theory = |model| {
        let m = AddedMass::of(body, model, 1000.0);
        m.a * (last.0.powf(m.p) - from.powf(m.p))
    };
    let (karman, wagner) = (theory(Model::VonKarman), theory(Model::Wagner));
    eprintln!(
        "cone impulse {impulse:.4} N s: {:.3} of Wagner's {wagner:.4}, {:.3} of von Kármán's {karman:.4}",
        impulse / wagner,
        impulse / karman
    );
    assert!(
        karman < impulse && impulse < wagner,
        "impulse {impulse} N s outside von Kármán {karman} – Wagner {wagner}"
    );
}
