//! Case files: parsing, errors with key paths, `--set`, round trips, and what a build produces.

use airwater_case::{Case, builtin, builtins, load, parse};
use airwater_core::math::{G, distance_to_segment};
use airwater_core::physics::boundary_force::{balance_gap, mass_factor};
use airwater_core::{Real, Vec2};

mod common;

use common::{ORIGIN, assert_error, base, edited, parse_err};

fn sets(s: &[&str]) -> Vec<String> {
    s.iter().map(|s| s.to_string()).collect()
}

#[test]
fn every_builtin_parses_builds_and_round_trips() {
    for b in builtins() {
        let case = load(b.name, &[]).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(case.name, b.name);
        assert_eq!(
            case.description, b.description,
            "{}: description differs from the file",
            b.name
        );
        let text = case.to_toml();
        let again =
            parse(&text, "case.toml", &[]).unwrap_or_else(|e| panic!("{}: {e}\n{text}", b.name));
        assert_eq!(again, case, "{} does not round-trip:\n{text}", b.name);
        assert_eq!(again.to_toml(), text);
        assert!(
            text.contains("settle_time")
                && text.contains("wall_strength")
                && text.contains("gamma")
        );
        if b.name == "dam-break" {
            continue; // 20k particles: built below only where cheap; covered by the same code.
        }
        if b.name == "cone-entry-air" {
            // 55,000 particles and a relaxation of 17,000 air particles (35 s): `cone-entry` and
            // `catamaran-extruded` (a 3D body under air) build by the same code.
            continue;
        }
        if case.dimension() == 3 {
            let built = case.build_3d().unwrap_or_else(|e| panic!("{e}"));
            assert!(!built.simulation.is_empty());
            continue;
        }
        let built = case.build().unwrap_or_else(|e| panic!("{e}"));
        assert!(!built.simulation.is_empty());
        assert_eq!(built.probes.len(), case.probes.len());
    }
    assert!(load("dam-break", &[]).unwrap().build().is_ok());
}

#[test]
fn defaults_are_filled_in() {
    let case = load("still-tank", &[]).unwrap();
    assert_eq!(case.resolution.h_over_dx, 1.6);
    assert_eq!(case.resolution.boundary_ratio, 2.0);
    assert_eq!(case.run.cfl, 0.25);
    assert_eq!(case.physics.background_pressure, Some(101_325.0));
    assert_eq!(case.fluids[0].gamma, Some(7.0));
    assert_eq!(case.fluids[1].gamma, Some(1.4));
    assert_eq!(case.fluids[1].reference_pressure, Some(101_325.0));
    // With the wall pressure model (the default) no long-range repulsion; the hard core is 10 c0².
    assert!(case.physics.wall_pressure);
    assert_eq!(case.fluids[0].wall_strength, Some(0.0));
    assert_eq!(case.fluids[0].wall_core_strength, Some(9000.0));
    // Without it, the default K holds each fluid's first layer at 1.0 dx from the wall's row at its
    // reference pressure P_bg + ρ0 g H (H = 0.6 m of water, 0.4 m of air).
    let plain = load("still-tank", &sets(&["physics.wall_pressure=false"])).unwrap();
    for (f, height) in [(&plain.fluids[0], 0.6), (&plain.fluids[1], 0.4)] {
        let k = f.wall_strength.unwrap();
        let p_ref = 101_325.0 + f.rho0 * G * height;
        let mf = mass_factor(f.rho0 * 0.0004, 1000.0 * 0.0004 / 2.0);
        let gap = balance_gap(k * mf / (p_ref / f.rho0), 1.6, 2.0, false, 0.5, 2.0);
        assert!((gap - 1.0).abs() < 1e-3, "{}: K = {k}, gap {gap}", f.name);
    }
    let water = load("still-tank-water", &[]).unwrap();
    assert_eq!(water.physics.background_pressure, Some(0.0));
    let drop = load("elliptical-drop", &[]).unwrap();
    assert_eq!(drop.run.settle_time, Some(0.0));
    // Density diffusion: 0.2, but 0 on "minimum" (which does not resist its compaction), and
    // derived again when an override changes the reference; a given value is kept.
    assert_eq!(case.physics.density_diffusion, Some(0.2));
    let minimum = sets(&["physics.pressure_reference=\"minimum\""]);
    assert_eq!(
        load("still-tank", &minimum)
            .unwrap()
            .physics
            .density_diffusion,
        Some(0.0)
    );
    let mut given = minimum.clone();
    given.push("physics.density_diffusion=0.05".into());
    assert_eq!(
        load("still-tank", &given)
            .unwrap()
            .physics
            .density_diffusion,
        Some(0.05)
    );
}

#[test]
fn bad_inputs_name_the_key() {
    // (the still tank's text to replace, its replacement, the key named, words of the message)
    let edits: &[(&str, &str, &str, &[&str])] = &[
        (
            "dx = 0.02",
            "dx = -0.01",
            "resolution.dx",
            &["must be positive", "-0.01"],
        ),
        ("dx = 0.02", "dx = 0.0", "resolution.dx", &["positive"]),
        ("dx = 0.02", "dx = nan", "resolution.dx", &["positive"]),
        (
            "output_interval = 0.01",
            "output_interval = 0.01\nsnapshots = \"vtu\"",
            "run.snapshots",
            &["unknown field", "expected one of"],
        ),
        (
            "eos = \"adiabatic\"",
            "eos = \"gass\"",
            "fluid[1].eos",
            &["unknown variant `gass`", "tait", "adiabatic"],
        ),
        (
            "dx = 0.02",
            "dx = \"fine\"",
            "resolution.dx",
            &["invalid type", "line"],
        ),
        (
            "[resolution]\ndx = 0.02",
            "[resolution]\nh_over_dx = 1.5",
            "resolution.dx",
            &["missing"],
        ),
        ("end_time = 1.0\n", "", "run.end_time", &["missing"]),
        (
            "max = [1.0, 0.6]",
            "max = [1.0, 1.2]",
            "region[0]",
            &["not inside the domain"],
        ),
        (
            "rectangle = { min = [0.0, 0.6], max = [1.0, 1.0] }",
            "circle = { center = [0.5, 0.9], radius = 0.2 }",
            "region[1]",
            &["not inside the domain"],
        ),
        (
            "fluid = \"air\"",
            "fluid = \"steam\"",
            "region[1].fluid",
            &["unknown fluid `steam`", "water, air"],
        ),
        (
            "box = { min = [0.0, 0.0], max = [1.0, 1.0] }",
            "points = [[0.0, 0.0], [1.5, 0.0]]",
            "wall[0].points[1]",
            &["outside the domain"],
        ),
        (
            "box = { min = [0.0, 0.0], max = [1.0, 1.0] }",
            "box = { min = [0.0, 0.0], max = [1.0, 1.1] }",
            "wall[0].box",
            &["not inside"],
        ),
        (
            "position = [0.5, 0.3]",
            "position = [0.5, -0.3]",
            "probe[1].position",
            &["outside the domain"],
        ),
        (
            "name = \"air\"",
            "name = \"water\"",
            "fluid[1].name",
            &["duplicate fluid name"],
        ),
        (
            "version = 1",
            "version = 2",
            "version",
            &["unsupported version 2"],
        ),
        ("version = 1\n", "", "version", &["missing"]),
        (
            "dx = 0.02",
            "dx = 1e-6",
            "resolution.dx",
            &["particles", "at most 20000000"],
        ),
        ("dx = 0.02", "dx = 1e-300", "resolution.dx", &["particles"]),
        (
            "max = [1.0, 1.0]\n\n[resolution]",
            "max = [1e6, 1.0]\n\n[resolution]",
            "domain",
            &["spans"],
        ),
        (
            "rho0 = 1.2",
            "rho0 = 1.2\nsound_speed = 340.0",
            "fluid[1].sound_speed",
            &["not allowed"],
        ),
        (
            "sound_speed = 30.0\n",
            "",
            "fluid[0].sound_speed",
            &["missing"],
        ),
        (
            "dx = 0.02",
            "dx = 0.02\nboundary_ratio = 0.5",
            "resolution.boundary_ratio",
            &["β ≥ 1"],
        ),
        (
            "rectangle = { min = [0.0, 0.0], max = [1.0, 0.6] }",
            "rectangle = { min = [0.0, 0.0], max = [1.0, 0.6] }\ncircle = { center = [0.5, 0.5], radius = 0.1 }",
            "region[0]",
            &["exactly one shape"],
        ),
        (
            "max = [1.0, 1.0]\n\n[resolution]",
            "max = [inf, 1.0]\n\n[resolution]",
            "domain.max",
            &["finite"],
        ),
    ];
    for (from, to, key, words) in edits {
        assert_error(&edited(from, to), key, words);
    }
    // (a body added to the still tank, the key named, words of the message)
    let bodies: &[(&str, &str, &[&str])] = &[
        ("name = \"b\"\n", "body[0].position", &["missing"]),
        (
            "name = \"b\"\nposition = [0.5, 0.8]\nmass = 1.0\n",
            "body[0]",
            &["exactly one shape"],
        ),
        (
            "name = \"b\"\nposition = [0.5, 0.8]\ncircle = { radius = 0.1 }\nmass = 1.0\nmotion = { y = \"floating\" }\n",
            "body[0].motion.y",
            &["free", "fixed", "velocity"],
        ),
        (
            "name = \"b\"\nposition = [0.95, 0.8]\ncircle = { radius = 0.1 }\ndensity = 500.0\n",
            "body[0].position",
            &["outside the domain"],
        ),
        (
            "name = \"b\"\nposition = [0.5, 0.8]\npolygon = [[0.0, 0.0], [0.1, 0.1], [0.1, 0.0], [0.0, 0.1]]\ndensity = 500.0\n",
            "body[0].polygon",
            &["intersects itself"],
        ),
    ];
    for (body, key, words) in bodies {
        assert_error(&format!("{}\n[[body]]\n{body}", base()), key, words);
    }
}

#[test]
fn syntax_errors_give_line_and_column() {
    let e = parse_err(&edited("dx = 0.02", "dx = = 0.02"));
    let msg = e.to_string();
    assert!(
        msg.starts_with(ORIGIN) && msg.contains("TOML syntax error at line 10, column 6"),
        "{msg}"
    );
    assert!(msg.contains("column"), "{msg}");
    assert!(!msg.contains('\n'));
}

#[test]
fn odd_inputs_never_panic() {
    let odd = [
        "",
        "version = 1",
        "version = 1\nname = \"x\"",
        "version = \"1\"",
        "version = 1.0",
        "[[fluid]]",
        "version = 1\nfluid = 3",
        "\u{0}\u{1}",
    ];
    for text in odd {
        assert!(parse(text, ORIGIN, &[]).is_err(), "accepted {text:?}");
    }
    let edits = [
        ("max = [1.0, 0.6]", "max = [1e308, 0.6]"),
        (
            "rectangle = { min = [0.0, 0.6], max = [1.0, 1.0] }",
            "polygon = []",
        ),
        (
            "rectangle = { min = [0.0, 0.6], max = [1.0, 1.0] }",
            "polygon = [[0.1, 0.7], [0.9, 0.9], [0.9, 0.7], [0.1, 0.9]]",
        ),
        (
            "rectangle = { min = [0.0, 0.6], max = [1.0, 1.0] }",
            "polygon = [[0.1, 0.7], [0.1, 0.7], [0.1, 0.7]]",
        ),
        (
            "box = { min = [0.0, 0.0], max = [1.0, 1.0] }",
            "points = []",
        ),
        (
            "box = { min = [0.0, 0.0], max = [1.0, 1.0] }",
            "points = [[0.5, 0.5], [0.5, 0.5]]",
        ),
        (
            "box = { min = [0.0, 0.0], max = [1.0, 1.0] }",
            "points = [[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]]",
        ),
        ("dx = 0.02", "dx = 0.02\nh_over_dx = 1e-300"),
        ("dx = 0.02", "dx = 1e308"),
        (
            "dx = 0.02",
            "dx = 0.2\nh_over_dx = 10.0\nboundary_ratio = 10.0",
        ),
        ("rho0 = 1000.0", "rho0 = 1e308"),
        ("rho0 = 1000.0", "rho0 = -inf"),
        ("sound_speed = 30.0", "sound_speed = 1e-300"),
        (
            "output_interval = 0.01",
            "output_interval = 0.01\nsettle_time = nan",
        ),
        (
            "[[fluid]]\nname = \"water\"",
            "[physics]\ngravity = [1e308, -1e308]\n\n[[fluid]]\nname = \"water\"",
        ),
        (
            "[[fluid]]\nname = \"water\"",
            "[physics]\nbackground_pressure = -1e6\n\n[[fluid]]\nname = \"water\"",
        ),
        (
            "[[fluid]]\nname = \"water\"",
            "[physics]\nbackground_pressure = \"none\"\n\n[[fluid]]\nname = \"water\"",
        ),
        (
            "fluid = \"water\"",
            "fluid = \"water\"\nvelocity_gradient = [[1e308, 0.0], [0.0, 1e308]]",
        ),
        (
            "fluid = \"water\"",
            "fluid = \"water\"\npressure_paraboloid = { center = [0.5, 0.3], radius = 1e-300, peak = 1e308 }",
        ),
        ("position = [0.5, 0.3]", "position = [0.5]"),
        ("name = \"half\"", "name = \"\""),
    ];
    for (from, to) in edits {
        let text = edited(from, to);
        if let Ok(case) = parse(&text, ORIGIN, &[]) {
            let _ = case.build();
        }
    }
}

#[test]
fn set_changes_an_existing_key() {
    let case = load(
        "still-tank",
        &sets(&[
            "run.end_time=0.05",
            "output.snapshots=csv",
            "fluid.water.sound_speed=60",
        ]),
    )
    .unwrap();
    assert_eq!(case.run.end_time, 0.05);
    assert_eq!(case.output.snapshots, airwater_case::Snapshots::Csv);
    assert_eq!(case.fluids[0].sound_speed, Some(60.0));
    // A derived default follows the keys it derives from.
    assert_eq!(
        case.fluids[0].wall_strength,
        Some(case.default_wall_strength(&case.fluids[0]))
    );
    let case = load(
        "still-tank",
        &sets(&[
            "fluid.1.rho0=1.25",
            "physics.gravity=[0.0, -1.0]",
            "domain.max.1=1.0",
        ]),
    )
    .unwrap();
    assert_eq!(case.fluids[1].rho0, 1.25);
    assert_eq!(&*case.physics.gravity, &[0.0, -1.0]);
    // An explicit --set of a derived key sticks; an optional key the case leaves out can be added.
    let case = load(
        "still-tank",
        &sets(&[
            "fluid.water.wall_strength=100",
            "fluid.water.sound_speed=60",
            "output.body_interval=0.001",
        ]),
    )
    .unwrap();
    assert_eq!(case.fluids[0].wall_strength, Some(100.0));
    assert_eq!(case.output.body_interval, Some(0.001));
    // The resolved case repeats the run exactly.
    assert_eq!(parse(&case.to_toml(), "case.toml", &[]).unwrap(), case);
}

#[test]
fn set_on_a_missing_key_names_it() {
    let refused = |set: &str| load("still-tank", &sets(&[set])).unwrap_err().to_string();
    let e = refused("run.end_tim=1");
    assert!(
        e.contains("--set run.end_tim=1: no key `run.end_tim` in the case; keys of `run` are:"),
        "{e}"
    );
    assert!(e.starts_with("built-in case \"still-tank\""), "{e}");
    // (the override, words of the message)
    let cases: &[(&str, &[&str])] = &[
        ("run.end_tim=1", &["end_time", "output_interval"]),
        ("runn.end_time=1", &["no key `runn`", "top-level keys are"]),
        (
            "fluid.steam.rho0=1",
            &["no element `steam`", "0 (water), 1 (air)"],
        ),
        (
            "fluid.water.colour=1",
            &["no key `fluid.0.colour`", "keys of `fluid.0` are", "rho0"],
        ),
        (
            "resolution.dx=-1",
            &["(with --set resolution.dx=-1): key `resolution.dx`: must be positive"],
        ),
        ("run.end_time=soon", &["key `run.end_time`", "invalid type"]),
        ("run.end_time", &["expected `dotted.key=value`"]),
        ("run.end_time.x=1", &["is a value, not a table"]),
    ];
    for (set, words) in cases {
        let e = refused(set);
        assert!(words.iter().all(|w| e.contains(w)), "{set}: {e}");
    }
}

#[test]
fn load_reports_unknown_sources() {
    let e = load("no-such-case", &[]).unwrap_err().to_string();
    assert!(
        e.contains("no-such-case") && e.contains("still-tank"),
        "{e}"
    );
}

fn build(case: &Case) -> airwater_case::Built {
    case.build().unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn box_wall_particles_lie_on_the_outline_without_the_wall_pressure_model() {
    let case = load("still-tank", &sets(&["physics.wall_pressure=false"])).unwrap();
    let sim = build(&case).simulation;
    let b = &sim.boundary;
    // 4 sides of 1 m at dx/β = 0.01 m.
    assert_eq!(b.len(), 400);
    for (k, &p) in b.pos.iter().enumerate() {
        let off = [p.x, 1.0 - p.x, p.y, 1.0 - p.y]
            .into_iter()
            .fold(f64::INFINITY, f64::min)
            .abs();
        assert!(off < 1e-12, "{p:?} off the outline");
        let nearest = b
            .pos
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != k)
            .map(|(_, q)| (*q - p).length())
            .fold(f64::INFINITY, f64::min);
        assert!((nearest - 0.01).abs() < 1e-12, "spacing {nearest} at {p:?}");
    }
    let corners = b.watch.iter().filter(|w| !**w).count();
    assert_eq!(corners, 4);
}

#[test]
fn still_tank_is_hydrostatic_and_set_back_from_the_walls() {
    let case = load("still-tank", &[]).unwrap();
    let sim = build(&case).simulation;
    // The fluid fills the box up to the wall line: every lattice point is kept.
    let n = sim.len();
    assert_eq!(n, 50 * 50);
    let fp = &sim.particles;
    let water: Vec<usize> = (0..n)
        .filter(|&i| sim.fluids[fp.fluid[i] as usize].name == "water")
        .collect();
    // Deepest water particle: the hydrostatic pressure of its depth under 0.6 m of water and 0.4 m of air.
    let &deep = water
        .iter()
        .min_by(|&&a, &&b| fp.pos[a].y.total_cmp(&fp.pos[b].y))
        .unwrap();
    let y = fp.pos[deep].y;
    let expected = 1000.0 * G * (0.6 - y) + 1.2 * G * 0.4;
    let p = sim.gauge_pressure(deep);
    assert!(
        (p / expected - 1.0).abs() < 0.03,
        "gauge {p} Pa at y = {y}, expected {expected}"
    );
    // Every particle's gauge pressure is hydrostatic.
    for &i in &water {
        let e = 1000.0 * G * (0.6 - fp.pos[i].y) + 1.2 * G * 0.4;
        assert!(
            (sim.gauge_pressure(i) - e).abs() < 0.03 * e + 1.0,
            "{} vs {e}",
            sim.gauge_pressure(i)
        );
    }
    let segs = [
        (0.0, 0.0, 1.0, 0.0),
        (1.0, 0.0, 1.0, 1.0),
        (1.0, 1.0, 0.0, 1.0),
        (0.0, 1.0, 0.0, 0.0),
    ];
    let dist = |p: Vec2| {
        segs.iter()
            .map(|&(ax, ay, bx, by)| distance_to_segment(p, Vec2::new(ax, ay), Vec2::new(bx, by)))
            .fold(f64::INFINITY, f64::min)
    };
    // The water's first layer lies half a dx from the wall line, the wall's band behind it; the
    // relaxed air (`resolution.relax`) keeps 0.9 dx from every boundary particle (the hard core's
    // reach).
    let dx = 0.02;
    for i in 0..n {
        let p = fp.pos[i];
        if water.contains(&i) {
            assert!((dist(p) - 0.5 * dx) > -1e-9, "{p:?}");
        } else {
            let nearest = sim
                .boundary
                .pos
                .iter()
                .map(|&k| (k - p).length())
                .fold(f64::INFINITY, f64::min);
            assert!(nearest > 0.9 * dx - 1e-9, "{p:?}: {nearest}");
        }
    }
    assert!(
        sim.boundary
            .pos
            .iter()
            .all(|&p| p.x < 0.0 || p.y < 0.0 || p.x > 1.0 || p.y > 1.0)
    );
}

#[test]
fn elliptical_drop_starts_from_its_analytic_state() {
    let sim = build(&load("elliptical-drop", &[]).unwrap()).simulation;
    let fp = &sim.particles;
    // π R²/dx² = 1257 lattice points in the unit circle at dx = 0.05.
    assert!(
        (sim.len() as f64 - std::f64::consts::PI / 0.0025).abs() < 20.0,
        "{}",
        sim.len()
    );
    assert!(sim.boundary.is_empty());
    assert_eq!(sim.time, 0.0);
    for i in 0..sim.len() {
        let x = fp.pos[i];
        assert!((fp.vel[i] - Vec2::new(x.x, -x.y)).length() < 1e-12);
        let q = 1000.0 * (1.0 - x.length_squared());
        assert!(
            (sim.gauge_pressure(i) - q).abs() < 1e-6 * 1000.0,
            "{} vs {q}",
            sim.gauge_pressure(i)
        );
    }
    assert_eq!(sim.params.body_force.central, Some((Vec2::ZERO, 1.0)));
    assert_eq!(sim.params.body_force.gravity, Vec2::ZERO);
}

#[test]
fn later_regions_override_earlier_ones() {
    let sim = build(&load("dam-break-air", &[]).unwrap()).simulation;
    let fp = &sim.particles;
    for i in 0..sim.len() {
        let name = &sim.fluids[fp.fluid[i] as usize].name;
        let in_column = fp.pos[i].x < 1.0 && fp.pos[i].y < 2.0;
        assert_eq!(name == "water", in_column, "{name} at {:?}", fp.pos[i]);
        assert!((fp.mass[i] / fp.rho[i] - 0.0004).abs() < 1e-15);
    }
    // Where the fluid changes, the pressure adds half a cell of each.
    let below_interface = (0..sim.len())
        .filter(|&i| (fp.pos[i].y - 1.99).abs() < 1e-9 && (fp.pos[i].x - 0.51).abs() < 1e-9)
        .map(|i| sim.gauge_pressure(i))
        .next()
        .unwrap();
    let air_above = 1.2 * G * 1.0;
    let expected = air_above - 1.2 * G * 0.01 + G * 0.02 * (1.2 + 1000.0) / 2.0;
    assert!(
        (below_interface - expected).abs() < 1e-6,
        "{below_interface} vs {expected}"
    );
}

/// Every number of the small built-ins (and a polygon variant) replaced by odd values: errors, no panics.
#[test]
fn mutated_numbers_never_panic() {
    let polygon = builtin("still-tank").unwrap().toml.replace(
        "rectangle = { min = [0.0, 0.6], max = [1.0, 1.0] }",
        "polygon = [[0.0, 0.6], [1.0, 0.6], [0.5, 1.0], [0.2, 0.7]]",
    );
    let texts = [
        builtin("still-tank").unwrap().toml.to_owned(),
        builtin("still-tank-water").unwrap().toml.to_owned(),
        builtin("elliptical-drop").unwrap().toml.to_owned(),
        polygon,
    ];
    let odd = [
        "0", "-1", "1e308", "-1e308", "1e-308", "nan", "inf", "-inf", "\"x\"", "[]", "{}", "3",
    ];
    let mut built = 0;
    for text in &texts {
        let body: String = text
            .lines()
            .filter(|l| !l.starts_with('#'))
            .collect::<Vec<_>>()
            .join("\n");
        // Byte ranges of numeric tokens.
        let bytes = body.as_bytes();
        let mut tokens = Vec::new();
        let mut i = 0;
        while i < bytes.len() {
            let starts = (bytes[i].is_ascii_digit() || bytes[i] == b'-')
                && (i == 0 || b" [=,".contains(&bytes[i - 1]));
            if starts {
                let j = (i + 1..bytes.len())
                    .find(|&j| !(bytes[j].is_ascii_digit() || b".e-".contains(&bytes[j])))
                    .unwrap_or(bytes.len());
                tokens.push((i, j));
                i = j;
            } else {
                i += 1;
            }
        }
        assert!(tokens.len() > 10);
        for &(a, b) in &tokens {
            for v in odd {
                let t = format!("{}{v}{}", &body[..a], &body[b..]);
                if let Ok(case) = parse(&t, ORIGIN, &[]) {
                    if case.build().is_ok() {
                        built += 1;
                    }
                    let _ = parse(&case.to_toml(), "case.toml", &[]).map(|c| assert_eq!(c, case));
                }
            }
        }
    }
    assert!(built > 0);
}

/// Every allowed smoothing length builds the walled cases: a wall's band lies 2.5 dx behind the
/// wall line, beyond a small kernel's support (h/dx = 1.2 made `dam-break` fail to build: its
/// wall's particles fell outside the neighbour grid).
#[test]
fn walled_cases_build_at_small_and_large_h_over_dx() {
    for h in ["1.0", "1.2", "1.3", "2.0", "2.5"] {
        for name in ["dam-break", "still-tank", "wedge"] {
            let set = sets(&["resolution.dx=0.04", &format!("resolution.h_over_dx={h}")]);
            let case = airwater_case::load(name, &set).unwrap();
            if let Err(e) = case.build() {
                panic!("{name} at h/dx = {h}: {e}");
            }
        }
    }
}

/// A case's dimension is the length of `domain.min`: a 3D case gets 3D defaults, keys of the
/// other dimension are refused by name, and the built-in 3D tank is the full lattice of its box
/// inside a band three layers deep.
#[test]
fn a_case_in_three_dimensions_is_told_by_its_domain() {
    let tank = load("still-tank-3d", &[]).unwrap();
    assert_eq!(tank.dimension(), 3);
    assert_eq!(&*tank.physics.gravity, &[0.0, 0.0, -9.81]);
    assert!(tank.build().is_err(), "a 3D case is not built as 2D");
    let built = tank.build_3d().unwrap();
    // 15 × 15 × 20 lattice points fill the box; the band is the shell three layers deep.
    assert_eq!(built.simulation.len(), 15 * 15 * 20);
    assert_eq!(built.simulation.boundary.len(), 21 * 21 * 26 - 15 * 15 * 20);
    assert_eq!(built.probes.len(), 3);
    for (name, from, to, key, word) in [
        (
            "still-tank-3d",
            "box = { min = [0.0, 0.0, 0.0], max = [0.3, 0.3, 0.24] }",
            "rectangle = { min = [0.0, 0.0], max = [0.3, 0.24] }",
            "region[1].rectangle",
            "3D",
        ),
        (
            "still-tank-3d",
            "[[fluid]]\nname = \"water\"",
            "[physics]\ngravity = [0.0, -9.81]\n\n[[fluid]]\nname = \"water\"",
            "physics.gravity",
            "give 3",
        ),
        (
            "still-tank-water",
            "rectangle = { min = [0.0, 0.0], max = [1.0, 0.6] }",
            "sphere = { center = [0.5, 0.3, 0.0], radius = 0.2 }",
            "region[0].sphere",
            "2D",
        ),
    ] {
        refused_when_edited(name, from, to, key, word);
    }
}

/// The built-in case `name` with `from` replaced by `to` is refused naming `key`, with `word` in
/// the message.
fn refused_when_edited(name: &str, from: &str, to: &str, key: &str, word: &str) {
    let text = builtin(name).unwrap().toml;
    let edited = text.replace(from, to);
    assert_ne!(edited, text, "{name}: no `{from}`");
    let e = parse(&edited, "t.toml", &[]).unwrap_err().to_string();
    assert!(e.contains(key) && e.contains(word), "{key}: {e}");
}

/// A 3D body is one of the solids, placed on the fluid's lattice with its band and mass; the keys
/// of a 2D body, a 2D shape in 3D, a solid in 2D, a negative size and a body outside the domain
/// are refused by name.
#[test]
fn a_body_in_three_dimensions_is_a_solid_on_the_lattice() {
    let cone = load("cone-entry", &[]).unwrap();
    let built = cone.build_3d().unwrap();
    let sim = &built.simulation;
    assert_eq!(sim.bodies.len(), 1);
    let body = &sim.bodies[0];
    // Density 500 over the cone's volume π R² H / 3; the centroid 3H/4 above the apex.
    let volume = std::f64::consts::PI * 0.1732_f64.powi(2) * 0.1 / 3.0;
    assert!((body.rigid.mass / (500.0 * volume) - 1.0).abs() < 1e-12);
    assert!((body.rigid.pos.z - (0.16 + 0.075)).abs() < 1e-12);
    // No fluid particle inside the cone.
    let inside = (0..sim.len()).filter(|&a| {
        let p = sim.particles.pos[a] - airwater_core::math::Vec3::new(0.22, 0.22, 0.16);
        let rho = (p.x * p.x + p.y * p.y).sqrt();
        p.z > 0.0 && p.z < 0.1 && rho < p.z * 1.732
    });
    assert_eq!(inside.count(), 0);
    let cone = "cone = { apex = [0.0, 0.0, 0.0], axis = [0.0, 0.0, 1.0], height = 0.1, base_radius = 0.1732 }";
    let at = "position = [0.22, 0.22, 0.16]";
    for (name, from, to, key, word) in [
        (
            "cone-entry",
            "density = 500.0",
            "density = 500.0\nangle_deg = 10.0",
            "body[0].angle_deg",
            "",
        ),
        (
            "cone-entry",
            cone,
            "circle = { radius = 0.1 }",
            "body[0].circle",
            "",
        ),
        (
            "cone-entry",
            at,
            "position = [0.22, 0.22, 0.25]",
            "body[0].position",
            "",
        ),
        (
            "cone-entry",
            at,
            "position = [0.22, 0.22]",
            "body[0].position",
            "",
        ),
        (
            "wedge",
            "wedge = { deadrise_deg = 30.0, breadth = 0.5, height = 0.29 }",
            "sphere = { center = [0.0, 0.0, 0.0], radius = 0.1 }",
            "body[0].sphere",
            "2D",
        ),
    ] {
        refused_when_edited(name, from, to, key, word);
    }
}

/// The void closure's coefficient (0 to 4) and the band's viscosity (0 to 10) are bounded: outside
/// (or not a number) each is refused by its key with what is allowed.
#[test]
fn the_void_closure_and_the_band_viscosity_are_bounded() {
    for (key, bad, allowed, good) in [
        (
            "physics.void_closure",
            ["-0.1", "5", "nan"],
            "from 0 (none) to 4",
            "0",
        ),
        (
            "physics.wall_viscosity",
            ["-0.1", "11", "nan"],
            "from 0 (none) to 10",
            "1",
        ),
    ] {
        for v in bad {
            let e = load("wedge", &sets(&[&format!("{key}={v}")]))
                .unwrap_err()
                .to_string();
            assert!(e.contains(key) && e.contains(allowed), "{key} = {v}: {e}");
        }
        assert!(load("wedge", &sets(&[&format!("{key}={good}")])).is_ok());
    }
}

/// A 3D box that is not a whole number of spacings (0.3 m at dx = 0.04: 7.5) has no empty row
/// between its fluid and its band: the lattice point on the box's face is fluid, as in 2D.
#[test]
fn a_3d_box_of_half_a_spacing_more_leaves_no_row_empty_beside_its_walls() {
    let dx = 0.04;
    let tank = load("still-tank-3d", &sets(&["resolution.dx=0.04"])).unwrap();
    let built = tank.build_3d().unwrap();
    let sim = &built.simulation;
    let fluid_x = sim.particles.pos[..sim.len()]
        .iter()
        .map(|p| p.x)
        .fold(Real::NEG_INFINITY, Real::max);
    let band_x = sim
        .boundary
        .pos
        .iter()
        .filter(|p| p.x > 0.3 - 1e-9 && p.y > 0.1 && p.y < 0.2 && p.z > 0.1 && p.z < 0.2)
        .map(|p| p.x)
        .fold(Real::INFINITY, Real::min);
    // Before, the fluid ended at 0.26 and the band began at 0.34: a gap of 2 dx.
    assert!(
        (band_x - fluid_x - dx).abs() < 1e-9,
        "fluid to x = {fluid_x}, band from {band_x}"
    );
}

/// A gas that faces empty space is refused before the run, naming its region; one closed in by
/// walls is not, nor one beside a gap that a wall off the lattice leaves.
#[test]
fn a_gas_facing_empty_space_is_refused_by_name() {
    let text = builtin("still-tank").unwrap().toml;
    let closed = "box = { min = [0.0, 0.0], max = [1.0, 1.0] }";
    assert!(text.contains(closed));
    // The lid off: the wall along the left, the floor and the right.
    let open = text.replace(
        closed,
        "points = [[0.0, 1.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]",
    );
    let coarse = sets(&["resolution.dx=0.04"]);
    let e = parse(&open, "open.toml", &coarse).unwrap().build().err();
    let msg = e.expect("the open tank built").to_string();
    for w in ["key `region[1]`", "`air`", "faces empty space", "[[wall]]"] {
        assert!(msg.contains(w), "no `{w}`: {msg}");
    }
    // Closed, at a spacing that is no divisor of the box (a gap of 0.2 dx more beside the walls).
    for dx in ["resolution.dx=0.04", "resolution.dx=0.033"] {
        let case = parse(text, "closed.toml", &sets(&[dx])).unwrap();
        case.build().unwrap_or_else(|e| panic!("{dx}: {e}"));
    }
}
