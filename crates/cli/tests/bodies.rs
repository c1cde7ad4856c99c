//! Rigid bodies: motion laws in vacuum, loads in still water and air, and
//! the conservation of momentum between fluid and body.

use airwater_case::sample;
use airwater_core::{Diagnostics, Simulation, Vec2};

mod common;

use common::{airwater, build, scratch, set_args};

const G: f64 = 9.81;

fn body<'a>(sim: &'a Simulation, name: &str) -> &'a airwater_core::bodies::Body {
    sim.bodies.iter().find(|b| b.name == name).unwrap()
}

/// Three bodies in vacuum: one free, one driven, one held.
fn vacuum() -> String {
    let rectangle = "rectangle = { width = 0.2, height = 0.1 }";
    sample::head("vacuum", [1.0, 3.0], 0.02, 0.6, 0.1)
        + "settle_time = 0.0\n"
        + &sample::water(20.0)
        + &sample::body("falling", rectangle, [0.3, 2.8])
        + "angle_deg = 10.0\ndensity = 500.0\nvelocity = [0.0, 0.5]\nangular_velocity = 1.5\n"
        + &sample::body("driven", "circle = { radius = 0.1 }", [0.7, 1.5])
        + "mass = 3.0\nmotion = { x = { sine = { amplitude = 0.3, omega = 6.0, phase = 0.2 } }, y = { table = [[0.0, 0.0], [0.2, -1.0], [0.4, 0.5]] }, rotation = { velocity = 2.0 } }\n"
        + &sample::body(
            "held",
            "polygon = [[0.0, 0.0], [0.2, 0.0], [0.1, 0.15]]",
            [0.4, 0.5],
        )
        + "density = 800.0\n"
        + sample::HELD
}

/// A free body falls with `y = y0 + v0 t − g t²/2` and turns at its initial rate; a prescribed one
/// follows the exact integral of its law; a fixed one does not move. The boundary particles keep
/// their body-frame offsets exactly (rigid).
#[test]
fn bodies_in_vacuum_follow_their_laws() {
    let mut sim = build(&vacuum(), &[]);
    let first = |sim: &Simulation, name: &str| {
        let b = body(sim, name);
        (b.pos, b.theta)
    };
    let (f0, t0) = first(&sim, "falling");
    let (d0, _) = first(&sim, "driven");
    let held0 = sim.boundary.pos[body(&sim, "held").first..body(&sim, "held").last].to_vec();
    while sim.time < 0.6 {
        sim.step().unwrap();
    }
    let t = sim.time;
    let f = body(&sim, "falling");
    let y = f0.y + 0.5 * t - 0.5 * G * t * t;
    assert!((f.pos.y - y).abs() < 1e-12, "y {} vs {y}", f.pos.y);
    assert!((f.vel.y - (0.5 - G * t)).abs() < 1e-12);
    assert!((f.pos.x - f0.x).abs() < 1e-15);
    assert!((f.theta - (t0 + 1.5 * t)).abs() < 1e-12);
    // Rigid: every particle at its offset from the centre of mass, turned by θ.
    let rot = Vec2::from_angle(f.theta);
    for k in f.first..f.last {
        let expected = f.pos + rot.rotate(sim.boundary.body_offset(k));
        assert!((sim.boundary.pos[k] - expected).length() < 1e-14);
    }

    let d = body(&sim, "driven");
    let x = d0.x - 0.3 / 6.0 * ((6.0 * t + 0.2).cos() - 0.2f64.cos());
    // ∫ of the table to t ≥ 0.4: the two trapezoids, then 0.5 m/s beyond the last point.
    let y = d0.y - 0.5 * 0.2 * 1.0 + 0.5 * 0.2 * (-1.0 + 0.5) + 0.5 * (t - 0.4);
    assert!((d.pos.x - x).abs() < 1e-14, "x {} vs {x}", d.pos.x);
    assert!((d.pos.y - y).abs() < 1e-14, "y {} vs {y}", d.pos.y);
    assert!((d.theta - 2.0 * t).abs() < 1e-13);
    assert!((d.vel.x - 0.3 * (6.0 * t + 0.2).sin()).abs() < 1e-14);
    assert_eq!(d.vel.y, 0.5);

    let h = body(&sim, "held");
    assert_eq!(&sim.boundary.pos[h.first..h.last], &held0[..]);
    assert_eq!(h.vel, Vec2::ZERO);
}

/// A block held in the middle of a tank of water 0.6 m deep.
fn tank() -> String {
    sample::head("tank", [1.0, 0.8], 0.02, 0.5, 0.01)
        + &sample::water(30.0)
        + &sample::region("water", [0.0, 0.0], [1.0, 0.6])
        + &sample::walls([1.0, 0.8])
        + &sample::held_block([0.5, 0.31])
}

/// Mean fluid force on the body over `[from, to]` (after settling), sampled every step.
fn mean_force(sim: &mut Simulation, name: &str, from: f64, to: f64) -> (Vec2, f64) {
    while sim.time < from {
        sim.step().unwrap();
    }
    let (mut sum, mut torque, mut n) = (Vec2::ZERO, 0.0, 0.0);
    while sim.time < to {
        sim.step().unwrap();
        let b = body(sim, name);
        sum += b.force;
        torque += b.torque;
        n += 1.0;
    }
    (sum / n, torque / n)
}

/// A body held in still water feels the buoyancy `ρ g A`: the gauge-pressure
/// reaction on its band. The block's faces lie on lattice lines (half a dx from the nearest fluid
/// row), so the fluid fills the tank up to them; with its faces a quarter of a dx off the lattice
/// (centre at y = 0.3) the fluid moved out of the block's way leaves a disordered layer, and the
/// mean buoyancy over 0.3–1 s is 2.5 % low with ±10 % swings.
#[test]
fn held_body_in_still_water_feels_the_buoyancy() {
    let mut sim = build(&tank(), &[]);
    let (f, torque) = mean_force(&mut sim, "block", 0.1, 0.4);
    let buoyancy = 1000.0 * G * 0.2 * 0.1;
    eprintln!(
        "buoyancy at dx = 0.02: {:.3} N/m against {buoyancy:.3} ({:+.2} %), fx {:.2e}, torque {:.2e}",
        f.y,
        100.0 * (f.y / buoyancy - 1.0),
        f.x,
        torque
    );
    assert!((f.y / buoyancy - 1.0).abs() < 0.03);
    assert!(f.x.abs() < 0.01 * buoyancy);
    assert_eq!(sim.crossings, 0);
}

/// Water and a free body with no walls near and no gravity: the body's reaction is exact, so the
/// total momentum (fluid and body) is conserved to round-off.
#[test]
fn fluid_and_body_conserve_momentum() {
    let text = sample::head("blob", [1.0, 1.0], 0.02, 0.05, 0.01)
        + "settle_time = 0.0\n[physics]\ngravity = [0.0, 0.0]\n"
        + &sample::water(20.0)
        + "[[region]]\nfluid = \"water\"\ncircle = { center = [0.0, 0.0], radius = 0.3 }\nvelocity = [0.2, 0.0]\n"
        + &sample::body(
            "stone",
            "rectangle = { width = 0.16, height = 0.08 }",
            [0.05, 0.02],
        )
        + "angle_deg = 20.0\ndensity = 2000.0\nvelocity = [-0.5, 1.0]\nangular_velocity = 3.0\n";
    let mut sim = build(&text, &["domain.min=[-1.0, -1.0]"]);
    let d0 = Diagnostics::of(&sim);
    let fluid_only = |sim: &Simulation| {
        let fp = &sim.particles;
        (0..fp.len()).map(|i| fp.mass[i] * fp.vel[i]).sum::<Vec2>()
    };
    let p0_fluid = fluid_only(&sim);
    while sim.time < 0.05 {
        sim.step().unwrap();
    }
    let d1 = Diagnostics::of(&sim);
    let b = body(&sim, "stone");
    let scale = b.mass * 1.2;
    let exchanged = (fluid_only(&sim) - p0_fluid).length();
    eprintln!(
        "momentum: drift {:.3e} kg m/s of {scale:.3e} exchanged {exchanged:.3e}; angular drift {:.3e}",
        (d1.momentum - d0.momentum).length(),
        (d1.angular_momentum - d0.angular_momentum).abs()
    );
    // The body really pushed the fluid.
    assert!(exchanged > 1e-3 * scale);
    assert!((d1.momentum - d0.momentum).length() < 1e-10 * scale);
}

/// The same case with 1 and 2 threads: bit-identical `bodies.csv` (gather-only passes, body sums in
/// a fixed order).
#[test]
fn bodies_csv_does_not_depend_on_the_thread_count() {
    let dir = scratch("threads");
    let case = dir.join("case.toml");
    let text = tank()
        .replace(
            "motion = { x = \"fixed\", y = \"fixed\", rotation = \"fixed\" }",
            "",
        )
        .replace(
            "position = [0.5, 0.31]",
            "position = [0.5, 0.55]\nangle_deg = 5.0",
        );
    std::fs::write(&case, text).unwrap();
    let run = |threads: &str| {
        let out = dir.join(format!("t{threads}"));
        let status = airwater()
            .arg("run")
            .arg(&case)
            .args(["--quiet", "--no-pictures", "--threads", threads, "--out"])
            .arg(&out)
            .args(set_args(&[
                "run.end_time=0.05",
                "run.settle_time=0.01",
                "output.snapshots=none",
            ]))
            .status()
            .unwrap();
        assert!(status.success());
        std::fs::read(out.join("bodies.csv")).unwrap()
    };
    let (one, two) = (run("1"), run("2"));
    assert!(one.len() > 200);
    assert_eq!(one, two);
    std::fs::remove_dir_all(&dir).ok();
}

/// The water level away from a body: the mean over lattice columns of the highest water particle
/// centre, plus half a spacing (a particle stands for a dx × dx cell), in the columns of `x` within
/// `[lo, hi]`.
fn water_level(sim: &Simulation, dx: f64, lo: f64, hi: f64) -> f64 {
    let columns = ((hi - lo) / dx).round() as usize;
    let mut top = vec![f64::NEG_INFINITY; columns];
    for p in &sim.particles.pos {
        if p.x >= lo && p.x < hi {
            let c = (((p.x - lo) / dx) as usize).min(columns - 1);
            top[c] = top[c].max(p.y);
        }
    }
    let found: Vec<f64> = top.into_iter().filter(|y| y.is_finite()).collect();
    found.iter().sum::<f64>() / found.len() as f64 + 0.5 * dx
}

/// A block of density 500 kg/m³ released with its bottom on the still surface floats at the
/// Archimedes draft (half its height) below the water level within 3 %: mean over the last 2 s of
/// 3 s, the level measured in the water away from the block (0.1 m from each wall and from the
/// block). dx = 0.01 (the draft is 5 dx).
///
/// Measured: −0.5 % (49.8 mm against 50; −1.1 % without density diffusion). At dx = 0.02 (a draft of
/// 2.5 dx) it is −3.3 % (−5.4 % without diffusion): the block rides 1.6 mm (0.08 dx) high there,
/// 0.25 mm (0.025 dx) at dx = 0.01. The level is right at both (within 0.3 mm of what the water's
/// area gives), and so is the static load (held across the surface: within 0.2 %, the test above).
/// The heave (±8 mm decaying, period about 1 s) is still alive at 3 s; the mean covers two periods.
#[test]
fn floating_block_settles_at_the_archimedes_draft() {
    let text = tank()
        .replace("max = [1.0, 0.6] }", "max = [1.0, 0.4] }")
        .replace(
            "motion = { x = \"fixed\", y = \"fixed\", rotation = \"fixed\" }",
            "motion = { x = \"fixed\", rotation = \"fixed\" }",
        )
        .replace("position = [0.5, 0.31]", "position = [0.5, 0.45]");
    let dx = 0.01;
    let mut sim = build(&text, &["run.end_time=3.0", "resolution.dx=0.01"]);
    while sim.time < 1.0 {
        sim.step().unwrap();
    }
    let (mut y, mut level, mut n) = (0.0, 0.0, 0.0);
    while sim.time < 3.0 {
        sim.step().unwrap();
        y += body(&sim, "block").pos.y;
        level += 0.5 * (water_level(&sim, dx, 0.1, 0.3) + water_level(&sim, dx, 0.7, 0.9));
        n += 1.0;
    }
    let (y, level) = (y / n, level / n);
    let (width, height, tank) = (0.2, 0.1, 1.0);
    let draft0 = 0.5 * height;
    let level_from_area = 0.4 + width * draft0 / tank;
    let draft = level - (y - 0.5 * height);
    eprintln!(
        "floating block at dx = {dx}: mean centre {y:.4} m, water level {level:.4} m ({:+.1} mm \
         above the area's {level_from_area:.4}), draft {draft:.4} m against {draft0:.4} ({:+.1} %)",
        1e3 * (level - level_from_area),
        100.0 * (draft / draft0 - 1.0)
    );
    // Penetration: fluid particles inside the block's outline at the end (none), and the closest
    // approach of a fluid particle to the outline (reported; 0.29 dx measured at dx = 0.01).
    let c = body(&sim, "block").pos;
    let (inside, gap) = sim.particles.pos.iter().fold((0, f64::MAX), |(n, gap), p| {
        let (dx_, dy_) = (
            (p.x - c.x).abs() - 0.5 * width,
            (p.y - c.y).abs() - 0.5 * height,
        );
        let outside = dx_.max(0.0).hypot(dy_.max(0.0));
        if dx_ < 0.0 && dy_ < 0.0 {
            (n + 1, gap)
        } else {
            (n, gap.min(outside))
        }
    });
    eprintln!(
        "fluid particles inside the block: {inside}; closest approach to its outline {:.2} dx",
        gap / dx
    );
    assert!((draft / draft0 - 1.0).abs() < 0.03);
    assert_eq!(sim.crossings, 0);
    assert_eq!(inside, 0);
}

/// A neutrally buoyant circle (density 1000 kg/m³, radius 0.05 m) released at mid-depth stays
/// within dx of where it started for 1 s, free in x, y and rotation, dx = 0.02.
/// Measured: 0.0150 m at most (0.75 dx).
#[test]
fn a_neutrally_buoyant_circle_stays_where_it_is() {
    let text = tank()
        .replace(
            "rectangle = { width = 0.2, height = 0.1 }",
            "circle = { radius = 0.05 }",
        )
        .replace("density = 500.0", "density = 1000.0")
        .replace(
            "motion = { x = \"fixed\", y = \"fixed\", rotation = \"fixed\" }",
            "motion = { x = \"free\", y = \"free\", rotation = \"free\" }",
        );
    let dx = 0.02;
    let mut sim = build(&text, &["run.end_time=1.0"]);
    while sim.settling() {
        sim.step().unwrap();
    }
    let start = body(&sim, "block").pos;
    let mut worst: f64 = 0.0;
    while sim.time < 1.0 {
        sim.step().unwrap();
        worst = worst.max((body(&sim, "block").pos - start).length());
    }
    eprintln!("neutral circle: largest drift {worst:.5} m over 1 s (dx = {dx})");
    assert!(worst < dx, "drifted {worst} m");
    assert_eq!(sim.crossings, 0);
}

/// A body that falls onto the floor (a body overlapping a wall) stops the run: exit 1,
/// `summary.json` failed with the body, the wall and the place, the series intact.
#[test]
fn a_body_hitting_a_wall_stops_the_run() {
    let dir = scratch("overlap");
    let case = dir.join("case.toml");
    let text = sample::head("drop", [1.0, 1.0], 0.02, 1.0, 0.05)
        + "settle_time = 0.0\n[output]\nsnapshots = \"csv\"\n"
        + &sample::water(20.0)
        + &sample::walls([1.0, 1.0])
        + &sample::body(
            "stone",
            "rectangle = { width = 0.2, height = 0.1 }",
            [0.5, 0.3],
        )
        + "density = 2000.0\nmotion = { x = \"fixed\", rotation = \"fixed\" }\n";
    std::fs::write(&case, text).unwrap();
    let out = dir.join("out");
    let run = airwater()
        .arg("run")
        .arg(&case)
        .args(["--quiet", "--no-pictures", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("body \"stone\" overlaps a wall"),
        "{stderr}"
    );
    let summary = airwater_io::read_summary(&out).unwrap();
    assert_eq!(summary.status, airwater_io::Status::Failed);
    let reason = summary.reason.as_deref().unwrap();
    assert!(reason.contains("overlaps a wall"), "{reason}");
    // It fell 0.25 − 0.75 dx ≈ 0.235 m: about 0.22 s.
    let t = summary.simulated_time;
    assert!(t > 0.15 && t < 0.3, "{t}");
    // Every row whole: the reader refuses a row with a missing or unparsable column.
    let rows = airwater_io::read_bodies(&out).unwrap();
    assert!(rows.len() >= 3);
    assert!(rows.iter().all(|r| r.body == "stone"), "{rows:?}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A block held across the free surface feels the buoyancy of its submerged part, `ρ g A_sub`
/// within 1 % (the dry top face and the contact lines included): block 0.2 × 0.1 m, bottom 0.04 m
/// below the still level (the water's lattice rows reach 0.40 m), dx = 0.02, mean over 0.5–1.5 s.
/// Measured −0.16 %.
#[test]
fn a_held_block_across_the_surface_feels_the_buoyancy_of_its_submerged_part() {
    let text = tank()
        .replace("max = [1.0, 0.6] }", "max = [1.0, 0.41] }")
        .replace("position = [0.5, 0.31]", "position = [0.5, 0.41]");
    let mut sim = build(&text, &["run.end_time=3.0"]);
    let (f, _) = mean_force(&mut sim, "block", 0.5, 1.5);
    let (level, bottom, width) = (0.40, 0.41 - 0.05, 0.2);
    let w = 1000.0 * 9.81 * (level - bottom) * width;
    eprintln!(
        "held across the surface: fy {:.3} N/m vs ρ g A_sub = {w:.3} ({:+.2} %)",
        f.y,
        100.0 * (f.y / w - 1.0)
    );
    assert!((f.y / w - 1.0).abs() < 0.01, "fy {} vs {w}", f.y);
    assert!(f.x.abs() < 0.01 * w, "fx {}", f.x);
}
