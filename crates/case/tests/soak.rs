//! Soak test: random valid cases — a random tank, one or two fluids, regions, walls, bodies of
//! every shape and probes, at a coarse dx (at most about 2,000 particles) — each built and run
//! 200 steps with `Simulation::step`: no panic, and each step either succeeds or fails with a
//! `StepError` naming the time and what went wrong where.
//!
//! A few cases by default (seconds in release); `SOAK_CASES=1000` for a long soak,
//! `SOAK_TRACE=1` to print each case's outcome.

use airwater_case::{parse, sample};
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};

/// How a body is shaped, sized to fit in a slot of half-width `s` \[m\].
#[derive(Clone, Debug)]
enum Shape {
    Polygon,
    Circle,
    Rectangle,
    Wedge(f64),
    Catamaran(f64),
}

#[derive(Clone, Debug)]
struct Spec {
    width: f64,
    height: f64,
    particles: f64,
    depth: f64,
    air: bool,
    sound_speed: f64,
    pocket: Option<(f64, f64, f64)>,
    baffle: Option<f64>,
    bodies: Vec<(Shape, f64, f64, f64)>,
    probes: Vec<(f64, f64)>,
    settle: bool,
}

fn shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        Just(Shape::Polygon),
        Just(Shape::Circle),
        Just(Shape::Rectangle),
        (10.0..45.0f64).prop_map(Shape::Wedge),
        (0.0..20.0f64).prop_map(Shape::Catamaran),
    ]
}

fn spec() -> impl Strategy<Value = Spec> {
    (
        (0.4..1.2f64, 0.4..1.2f64, 400.0..1500.0f64, 0.2..0.5f64),
        (any::<bool>(), 15.0..40.0f64, any::<bool>(), any::<bool>()),
        (0.2..0.8f64, 0.2..0.8f64, 0.05..0.15f64),
        (0.3..0.7f64, any::<bool>()),
        prop::collection::vec((shape(), 0.5..1.0f64, 0.0..1.0f64, -30.0..30.0f64), 0..=2),
        prop::collection::vec((0.05..0.95f64, 0.05..0.95f64), 0..=2),
    )
        .prop_map(|(tank, fluids, pocket, baffle, bodies, probes)| Spec {
            width: tank.0,
            height: tank.1,
            particles: tank.2,
            depth: tank.3,
            air: fluids.0,
            sound_speed: fluids.1,
            pocket: fluids.2.then_some(pocket),
            baffle: baffle.1.then_some(baffle.0),
            bodies,
            probes,
            settle: fluids.3,
        })
}

/// The `[[body]]` table of body `i` of `n` in its slot: shape, size (of the slot) `size`, height
/// in the air `lift` (0 at the surface, 1 near the top) and angle.
fn body_toml(s: &Spec, i: usize, n: usize, b: &(Shape, f64, f64, f64)) -> String {
    let (shape, size, lift, angle) = b;
    // Slots side by side across the tank; with a baffle at mid-width, one slot a half. A body
    // reaches at most 1.3 `half` from its reference point: clear of the walls, the baffle, the
    // other body, the top and (at the start) the water.
    let slots = if s.baffle.is_some() { 2 } else { n };
    let slot = s.width / (2 * slots) as f64;
    let x = slot * (2 * i + 1) as f64;
    let surface = s.height * s.depth;
    let room = s.height - surface;
    let half = size * (0.3 * slot).min(0.19 * room);
    let y = surface + room * (0.25 + 0.5 * lift);
    let angle = if matches!(shape, Shape::Circle) {
        0.0
    } else {
        *angle
    };
    let shape = match shape {
        Shape::Polygon => format!(
            "polygon = [[{:.4}, {:.4}], [{:.4}, {:.4}], [0.0, {:.4}]]",
            -half,
            -0.6 * half,
            half,
            -0.6 * half,
            0.6 * half
        ),
        Shape::Circle => format!("circle = {{ radius = {:.4} }}", 0.7 * half),
        Shape::Rectangle => format!(
            "rectangle = {{ width = {:.4}, height = {:.4} }}",
            1.4 * half,
            0.8 * half
        ),
        Shape::Wedge(deadrise) => format!(
            "wedge = {{ deadrise_deg = {deadrise:.2}, breadth = {:.4}, height = {:.4} }}",
            1.2 * half,
            0.6 * half * (1.0 + deadrise.to_radians().tan())
        ),
        Shape::Catamaran(deck) => format!(
            "catamaran = {{ beam = {:.4}, hull_depth = {:.4}, hull_width = {:.4}, deck_height = {:.4}, deck_deadrise_deg = {deck:.2} }}",
            1.4 * half,
            0.5 * half,
            0.35 * half,
            0.3 * half
        ),
    };
    let motion = match i % 3 {
        0 => "",
        1 => "motion = { x = \"fixed\", rotation = \"fixed\" }\n",
        _ => "motion = { y = { velocity = -0.5 } }\n",
    };
    format!(
        "[[body]]\nname = \"body{i}\"\n{shape}\nposition = [{x:.4}, {y:.4}]\nangle_deg = {angle:.2}\ndensity = 500.0\n{motion}"
    )
}

fn case_toml(s: &Spec) -> String {
    let (w, h) = (s.width, s.height);
    let dx = (w * h / s.particles).sqrt();
    let surface = h * s.depth;
    let mut t = sample::head("soak", [w, h], dx, 1.0, 0.1)
        + &format!("settle_time = {:?}\n", if s.settle { 0.01 } else { 0.0 })
        + &sample::water(s.sound_speed);
    if s.air {
        t += sample::AIR;
        t += &sample::region("air", [0.0, 0.0], [w, h]);
    }
    t += &sample::region("water", [0.0, 0.0], [w, surface]);
    if let (Some((px, py, r)), true) = (s.pocket, s.air) {
        // An air pocket under the surface, later so it overrides the water.
        let r = r * surface.min(w) * 0.5;
        let (cx, cy) = (r + (w - 2.0 * r) * px, r + (surface - 2.0 * r) * py);
        t += &format!(
            "[[region]]\nfluid = \"air\"\ncircle = {{ center = [{cx}, {cy}], radius = {r} }}\n"
        );
    }
    t += &sample::walls([w, h]);
    if let Some(f) = s.baffle {
        t += &format!(
            "[[wall]]\npoints = [[{x}, 0.0], [{x}, {y}]]\n",
            x = 0.5 * w,
            y = f * surface
        );
    }
    for (i, b) in s.bodies.iter().enumerate() {
        t += &body_toml(s, i, s.bodies.len(), b);
    }
    for (i, &(x, y)) in s.probes.iter().enumerate() {
        t += &format!(
            "[[probe]]\nname = \"p{i}\"\nposition = [{}, {}]\n",
            x * w,
            y * h
        );
    }
    t
}

fn cases() -> u32 {
    std::env::var("SOAK_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(4)
}

fn soak(s: &Spec) -> Result<(), TestCaseError> {
    let text = case_toml(s);
    let case = parse(&text, "soak.toml", &[])
        .map_err(|e| TestCaseError::fail(format!("a valid case refused: {e}\n{text}")))?;
    let built = case
        .build()
        .map_err(|e| TestCaseError::fail(format!("a valid case not built: {e}\n{text}")))?;
    let mut sim = built.simulation;
    prop_assert!(sim.len() <= 2_500, "{} particles", sim.len());
    let mut outcome = "ran 200 steps".to_owned();
    for _ in 0..200 {
        if let Err(e) = sim.step() {
            let msg = e.to_string();
            // Every failure names the time and step, and what failed.
            prop_assert!(
                msg.starts_with("at t = ") && msg.contains("(step "),
                "{msg}"
            );
            outcome = format!("stopped: {msg}");
            break;
        }
    }
    if std::env::var_os("SOAK_TRACE").is_some() {
        eprintln!(
            "SOAK {} particles, {} bodies: {outcome}",
            sim.len(),
            sim.bodies.len()
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(Config {
        cases: cases(),
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        ..Config::default()
    })]

    #[test]
    fn random_valid_cases_build_and_run_or_fail_with_a_named_step_error(s in spec()) {
        soak(&s)?;
    }
}

/// Found by the soak: the relaxed air beside a tilted block near the top of a closed tank once
/// took a particle 0.04 dx past the top wall, out of the domain, and the case did not build.
#[test]
fn a_relaxed_start_leaves_every_particle_in_the_domain() {
    let (w, h) = (1.1799224077579453, 0.7053965686533623);
    let text = sample::head("soak", [w, h], 0.031338784782471804, 1.0, 0.1)
        + "settle_time = 0.0\n"
        + &sample::water(15.0)
        + sample::AIR
        + &sample::region("air", [0.0, 0.0], [w, h])
        + &sample::region("water", [0.0, 0.0], [w, 0.30858464750593106])
        + &sample::walls([w, h])
        + &sample::body(
            "body0",
            "rectangle = { width = 0.2375, height = 0.1357 }",
            [0.2950, 0.5199],
        )
        + "angle_deg = -27.08\ndensity = 500.0\n";
    let case = parse(&text, "soak.toml", &[]).unwrap();
    let built = case.build().unwrap_or_else(|e| panic!("{e}"));
    assert!(built.relaxed.moved > 0);
    let (lo, hi) = (case.domain.min, case.domain.max);
    for p in &built.simulation.particles.pos {
        assert!(
            p.x >= lo[0] && p.y >= lo[1] && p.x <= hi[0] && p.y <= hi[1],
            "{p:?}"
        );
    }
}
