//! Hostile input: the case parser, the `--set` overrides and the geometry builders never
//! panic and never allocate without bound, whatever the bytes. Random and mutated case files —
//! numbers made huge, NaN, negative or zero, keys deleted or duplicated, degenerate and
//! self-intersecting shapes, things outside the domain, resolutions that would need billions of
//! particles — give a clean `Err` or a valid case, which then builds (or is refused, within a small
//! memory budget) and takes a few steps without a panic.
//!
//! Every input that once failed lives in `tests/corpus/` and is replayed by
//! `corpus_inputs_fail_cleanly`; the property test is bounded (a fixed number of cases, a few
//! seconds in release) so CI stays fast. Set `PROPTEST_CASES` for a longer hunt (20,000 cases took
//! 160 s on two cores and found nothing after the fixes), `HOSTILE_TRACE=1` to print every outcome
//! and each input slower than half a second.

use airwater_case::{Case, builtins, parse};
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};
use std::path::Path;

/// The memory a fuzzed case may build in: about 20,000 particles.
const BUDGET: u64 = 32 << 20;

/// Parses, round-trips, builds and steps `text` with `sets`; panics only on a broken property.
fn exercise(text: &str, sets: &[String]) {
    let parsed = parse(text, "fuzz.toml", sets);
    if std::env::var_os("HOSTILE_TRACE").is_some() {
        match &parsed {
            Ok(_) => eprintln!("TRACE ok"),
            Err(e) => eprintln!("TRACE err {e}"),
        }
    }
    let Ok(case) = parsed else {
        return;
    };
    check_valid(&case);
}

fn check_valid(case: &Case) {
    // The resolved case runs again as it is.
    let again = parse(&case.to_toml(), "case.toml", &[])
        .unwrap_or_else(|e| panic!("case.toml of a valid case does not parse: {e}"));
    assert_eq!(&again, case, "case.toml does not round-trip");
    let e = case.estimate();
    assert!(e.bytes.is_finite() && e.bytes > 0.0, "{e:?}");
    let built = case.build_within(BUDGET, &mut |_| {});
    if std::env::var_os("HOSTILE_TRACE").is_some() {
        match &built {
            Ok(b) => eprintln!("TRACE built {}", b.simulation.len()),
            Err(e) => eprintln!("TRACE builderr {e}"),
        }
    }
    let Ok(built) = built else {
        return;
    };
    let mut sim = built.simulation;
    // A case with bodies may have no fluid (bodies moving in vacuum).
    assert!(!sim.is_empty() || !sim.bodies.is_empty());
    for _ in 0..3 {
        if sim.step().is_err() {
            break;
        }
    }
}

/// The built-in cases without comment lines, so that edits hit keys.
fn seeds() -> Vec<String> {
    builtins()
        .iter()
        .map(|b| {
            b.toml
                .lines()
                .filter(|l| !l.trim_start().starts_with('#'))
                .collect::<Vec<_>>()
                .join("\n")
                + "\n"
        })
        .collect()
}

/// Values that break things.
const HOSTILE: &[&str] = &[
    "0",
    "0.0",
    "-0.0",
    "-1",
    "-1.0",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "5e-324",
    "1e-300",
    "1e-12",
    "1e-7",
    "nan",
    "inf",
    "-inf",
    "9223372036854775807",
    "-9223372036854775808",
    "123456789012345678901234567890",
    "1e6",
    "3",
    "0.5",
    "\"text\"",
    "[]",
    "[1.0]",
    "[nan, nan]",
    "[1e308, -1e308]",
    "{}",
    "true",
];

/// Tables that break things, appended to a case.
const SNIPPETS: &[&str] = &[
    // Self-intersecting polygon (bow tie; shoelace area zero).
    "[[region]]\nfluid = \"water\"\npolygon = [[0.1, 0.1], [0.9, 0.5], [0.9, 0.1], [0.1, 0.5]]\n",
    // Zero-area polygon (collinear), and one with repeated points.
    "[[region]]\nfluid = \"water\"\npolygon = [[0.1, 0.1], [0.2, 0.2], [0.3, 0.3]]\n",
    "[[region]]\nfluid = \"water\"\npolygon = [[0.1, 0.1], [0.1, 0.1], [0.1, 0.1], [0.1, 0.1]]\n",
    // Zero-area and inverted rectangles, a zero circle.
    "[[region]]\nfluid = \"water\"\nrectangle = { min = [0.2, 0.2], max = [0.2, 0.4] }\n",
    "[[region]]\nfluid = \"water\"\nrectangle = { min = [0.4, 0.4], max = [0.2, 0.2] }\n",
    "[[region]]\nfluid = \"water\"\ncircle = { center = [0.5, 0.5], radius = 0.0 }\n",
    "[[region]]\nfluid = \"water\"\ncircle = { center = [0.5, 0.5], radius = 1e-9 }\n",
    // Outside the domain.
    "[[region]]\nfluid = \"water\"\nrectangle = { min = [-5.0, -5.0], max = [-4.0, -4.0] }\n",
    "[[region]]\nfluid = \"water\"\ncircle = { center = [1e300, 0.5], radius = 1e300 }\n",
    "[[wall]]\npoints = [[-1.0, 0.0], [5.0, 0.0]]\n",
    "[[wall]]\npoints = [[0.5, 0.5]]\n",
    "[[wall]]\npoints = [[0.5, 0.5], [0.5, 0.5]]\n",
    "[[wall]]\npoints = [[0.2, 0.2], [0.8, 0.8], [0.8, 0.2], [0.2, 0.8], [0.2, 0.2]]\n",
    "[[wall]]\nbox = { min = [0.3, 0.3], max = [0.3, 0.3] }\n",
    "[[wall]]\nbox = { min = [0.1, 0.1], max = [0.2, 0.2] }\npoints = [[0.1, 0.1], [0.2, 0.2]]\n",
    "[[wall]]\n",
    "[[probe]]\nname = \"out\"\nposition = [50.0, 50.0]\n",
    "[[probe]]\nname = \"half\"\nposition = [0.5, 0.5]\n",
    "[[probe]]\nname = \"\"\nposition = [0.5, 0.5]\n",
    "[[fluid]]\nname = \"water\"\neos = \"tait\"\nrho0 = 1000.0\nsound_speed = 30.0\n",
    "[[fluid]]\nname = \"gas\"\neos = \"adiabatic\"\nrho0 = 1e-300\n",
    "[[fluid]]\nname = \"odd\"\neos = \"plasma\"\nrho0 = 1.0\n",
    "[[body]]\nname = \"wedge\"\n",
    "[[region]]\nfluid = \"nobody\"\nrectangle = { min = [0.1, 0.1], max = [0.2, 0.2] }\n",
    "[[region]]\nfluid = \"water\"\nrectangle = { min = [0.1, 0.1], max = [0.2, 0.2] }\ncircle = { center = [0.5, 0.5], radius = 0.1 }\n",
    "[[region]]\nfluid = \"water\"\nrectangle = { min = [0.1, 0.1], max = [0.3, 0.3] }\nvelocity_gradient = [[1e300, 1e300], [1e300, 1e300]]\n",
    "[[region]]\nfluid = \"water\"\nrectangle = { min = [0.1, 0.1], max = [0.3, 0.3] }\npressure_paraboloid = { center = [0.2, 0.2], radius = 0.1, peak = 1e308 }\n",
    "[physics]\ngravity = [0.0, -1e308]\n",
    "[physics]\ncentral_force = { center = [0.5, 0.5], omega = 1e200 }\n",
    "[output]\nsnapshots = \"gif\"\n",
    "version = 2\n",
    "[domain]\nmin = [0.0, 0.0]\nmax = [1e300, 1e300]\n",
    "x = [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]\n",
    "\u{0}\u{feff}\u{202e}",
];

/// `--set` keys.
const KEYS: &[&str] = &[
    "resolution.dx",
    "resolution.h_over_dx",
    "resolution.boundary_ratio",
    "run.end_time",
    "run.output_interval",
    "run.cfl",
    "run.settle_time",
    "run.settle_damping",
    "run.dt_floor_fraction",
    "run.checkpoint_interval",
    "run.stop_on_crossing",
    "domain.min",
    "domain.max",
    "fluid.0.rho0",
    "fluid.0.sound_speed",
    "fluid.0.gamma",
    "fluid.0.eos",
    "fluid.water.wall_strength",
    "fluid.9.rho0",
    "region.0.rectangle.max",
    "region.0.velocity",
    "wall.0.box.min",
    "wall.0",
    "probe.0.position",
    "physics.gravity",
    "physics.background_pressure",
    "physics.viscosity_alpha",
    "output.snapshots",
    "output.body_interval",
    "name",
    "version",
    "nope.nothing",
    "",
    "..",
];

#[derive(Clone, Debug)]
enum Mutation {
    /// Replace the n-th number by a hostile value.
    Number(usize, usize),
    /// Replace the n-th number by an arbitrary float.
    Float(usize, f64),
    /// Delete line n.
    DeleteLine(usize),
    /// Duplicate line n.
    DuplicateLine(usize),
    /// Swap lines n and m.
    SwapLines(usize, usize),
    /// Append snippet n.
    Snippet(usize),
    /// Replace the byte at n by b.
    Byte(usize, u8),
    /// Cut the text at n.
    Truncate(usize),
    /// Add `--set KEY=VALUE`.
    Set(usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        8 => (any::<usize>(), any::<usize>()).prop_map(|(n, v)| Mutation::Number(n, v)),
        4 => (any::<usize>(), any::<f64>()).prop_map(|(n, v)| Mutation::Float(n, v)),
        1 => any::<usize>().prop_map(Mutation::DeleteLine),
        1 => any::<usize>().prop_map(Mutation::DuplicateLine),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        4 => any::<usize>().prop_map(Mutation::Snippet),
        1 => (any::<usize>(), any::<u8>()).prop_map(|(n, b)| Mutation::Byte(n, b)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
        6 => (any::<usize>(), any::<usize>()).prop_map(|(k, v)| Mutation::Set(k, v)),
    ]
}

/// Byte ranges of the number literals in `text`.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit()
            || (matches!(b[i], b'-' | b'+') && b.get(i + 1).is_some_and(u8::is_ascii_digit));
        let after_word = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if starts && !after_word {
            let s = i;
            i += 1;
            while i < b.len()
                && (b[i].is_ascii_digit()
                    || matches!(b[i], b'.' | b'e' | b'E' | b'_' | b'-' | b'+'))
            {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

fn apply(text: &mut String, sets: &mut Vec<String>, m: &Mutation) {
    let lines = || text.lines().map(str::to_owned).collect::<Vec<_>>();
    match *m {
        Mutation::Number(n, v) => {
            let nums = numbers(text);
            if !nums.is_empty() {
                let (s, e) = nums[n % nums.len()];
                text.replace_range(s..e, HOSTILE[v % HOSTILE.len()]);
            }
        }
        Mutation::Float(n, v) => {
            let nums = numbers(text);
            if !nums.is_empty() {
                let (s, e) = nums[n % nums.len()];
                let lit = if v.is_nan() {
                    "nan".to_owned()
                } else if v.is_infinite() {
                    if v > 0.0 { "inf" } else { "-inf" }.to_owned()
                } else {
                    format!("{v:e}")
                };
                text.replace_range(s..e, &lit);
            }
        }
        Mutation::DeleteLine(n) => {
            let mut l = lines();
            if !l.is_empty() {
                l.remove(n % l.len());
                *text = l.join("\n") + "\n";
            }
        }
        Mutation::DuplicateLine(n) => {
            let mut l = lines();
            if !l.is_empty() {
                let k = n % l.len();
                l.insert(k, l[k].clone());
                *text = l.join("\n") + "\n";
            }
        }
        Mutation::SwapLines(a, b) => {
            let mut l = lines();
            if !l.is_empty() {
                let len = l.len();
                l.swap(a % len, b % len);
                *text = l.join("\n") + "\n";
            }
        }
        Mutation::Snippet(n) => {
            text.push('\n');
            text.push_str(SNIPPETS[n % SNIPPETS.len()]);
        }
        Mutation::Byte(n, b) => {
            let mut bytes = std::mem::take(text).into_bytes();
            if !bytes.is_empty() {
                let k = n % bytes.len();
                bytes[k] = b;
            }
            *text = String::from_utf8_lossy(&bytes).into_owned();
        }
        Mutation::Truncate(n) => {
            let mut k = n % (text.len() + 1);
            while !text.is_char_boundary(k) {
                k -= 1;
            }
            text.truncate(k);
        }
        Mutation::Set(k, v) => {
            sets.push(format!(
                "{}={}",
                KEYS[k % KEYS.len()],
                HOSTILE[v % HOSTILE.len()]
            ));
        }
    }
}

fn config() -> Config {
    Config {
        // A few seconds in release on two cores; PROPTEST_CASES overrides.
        cases: std::env::var("PROPTEST_CASES")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(600),
        max_shrink_iters: 2000,
        // Failures go to tests/corpus/ by hand, with their story.
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn mutated_cases_fail_cleanly(
        seed in any::<usize>(),
        mutations in prop::collection::vec(mutation(), 1..4),
    ) {
        let seeds = seeds();
        let mut text = seeds[seed % seeds.len()].clone();
        let mut sets = Vec::new();
        for m in &mutations {
            apply(&mut text, &mut sets, m);
        }
        let t0 = std::time::Instant::now();
        exercise(&text, &sets);
        if std::env::var_os("HOSTILE_TRACE").is_some() && t0.elapsed().as_secs_f64() > 0.5 {
            eprintln!("TRACE slow {:.1} s: {sets:?}\n{text}", t0.elapsed().as_secs_f64());
        }
    }

    #[test]
    fn random_text_fails_cleanly(text in "\\PC{0,400}") {
        exercise(&text, &[]);
        exercise(&format!("version = 1\n{text}"), &[]);
    }
}

/// Replays `tests/corpus/*.toml`. A file's leading `# set: KEY=VALUE` lines are `--set` overrides.
#[test]
fn corpus_inputs_fail_cleanly() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no corpus in {}", dir.display());
    for f in files {
        let bytes = std::fs::read(&f).unwrap();
        let text = String::from_utf8_lossy(&bytes);
        let sets: Vec<String> = text
            .lines()
            .map_while(|l| l.strip_prefix("# set: "))
            .map(str::to_owned)
            .collect();
        // In a thread, so that a hang (as two corpus files once did) fails instead of stalling CI.
        let (tx, rx) = std::sync::mpsc::channel();
        let text = text.into_owned();
        std::thread::spawn(move || {
            let outcome = std::panic::catch_unwind(|| exercise(&text, &sets));
            let _ = tx.send(outcome.is_ok());
        });
        match rx.recv_timeout(std::time::Duration::from_secs(30)) {
            Ok(true) => {}
            Ok(false) => panic!("{} panicked", f.display()),
            Err(_) => panic!("{} took longer than 30 s", f.display()),
        }
    }
}

/// A resolution needing billions of particles is refused by validation, naming `resolution.dx` and
/// the estimate; one that merely exceeds the memory at hand is refused before allocating.
#[test]
fn huge_resolutions_are_refused_up_front() {
    let text = seeds()
        .into_iter()
        .find(|s| s.contains("name = \"still-tank-water\""))
        .unwrap();
    let e = parse(&text, "x.toml", &["resolution.dx=1e-5".into()]).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("resolution.dx") && msg.contains("particles"),
        "{msg}"
    );
    let case = parse(&text, "x.toml", &["resolution.dx=0.001".into()]).unwrap();
    let est = case.estimate();
    assert!(est.fluid_particles > 5e5, "{est:?}");
    let e = case
        .build_within(64 << 20, &mut |_| {})
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("resolution.dx") && e.contains("needs about") && e.contains("available"),
        "{e}"
    );
    // The estimate bounds what a build holds: the built-in case at its own resolution fits.
    let case = parse(&text, "x.toml", &[]).unwrap();
    assert!(case.estimate().bytes < 256.0 * 1024.0 * 1024.0);
    assert!(case.build_within(256 << 20, &mut |_| {}).is_ok());
}

/// A box wall's band is counted as the shell it is, not the box's volume: the 3D dam break at
/// dx = 5 mm (about 4 million water and 1.8 million wall particles) is a valid case; at dx = 1 mm
/// (5.6e7 band points, 5e8 water particles) it is refused, naming `resolution.dx`.
#[test]
fn a_box_walls_band_is_counted_as_a_shell() {
    let text = seeds()
        .into_iter()
        .find(|s| s.contains("name = \"dam-break-3d\""))
        .unwrap();
    if let Err(e) = parse(&text, "x.toml", &["resolution.dx=0.005".into()]) {
        panic!("{e}");
    }
    let e = parse(&text, "x.toml", &["resolution.dx=0.001".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("resolution.dx"), "{e}");
}

/// Peak resident memory of this test process stays small: no input allocated without bound.
#[test]
fn zz_peak_memory_stays_small() {
    // Run after (or beside) the others in this binary; on Linux only.
    for _ in 0..20 {
        for s in seeds() {
            exercise(&s, &["resolution.dx=1e-9".into()]);
            exercise(&s, &["resolution.dx=2e-4".into()]);
        }
    }
    let Ok(status) = std::fs::read_to_string("/proc/self/status") else {
        return;
    };
    let hwm_kb: u64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.split_whitespace().next()?.parse().ok())
        .unwrap_or(0);
    assert!(hwm_kb < 1 << 20, "peak resident memory {hwm_kb} kB");
}
