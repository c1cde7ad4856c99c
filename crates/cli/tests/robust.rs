//! Robust runs: a run killed at a random moment and resumed ends bit for bit where an
//! uninterrupted one does; SIGINT / SIGTERM checkpoint and say `interrupted`; every kind of failure
//! stops with its message, its exit code, a checkpoint and whole, parseable outputs; an unwritable
//! directory or a full disk is a clean error. Tiny cases (dx = 0.05 m): seconds in all.

use airwater_case::sample;
use airwater_io::{Status, Summary};
use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

mod common;

use common::{airwater, resume, scratch, stderr, strings, tiny_tank};

/// The tiny still tank: 240 particles, about 2,000 steps to t = 1 s.
fn tank() -> Vec<String> {
    tiny_tank(&[
        "run.end_time=1.0",
        "run.output_interval=0.02",
        "run.settle_time=0.05",
        "output.snapshots=csv",
        "run.checkpoint_interval=0.03",
    ])
}

fn run_to(dir: &Path, args: &[impl AsRef<OsStr>]) -> Output {
    airwater()
        .args(args)
        .arg("--out")
        .arg(dir)
        .output()
        .unwrap()
}

fn spawn_to(dir: &Path, args: &[String]) -> Child {
    airwater()
        .args(args)
        .arg("--out")
        .arg(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn summary(dir: &Path) -> Summary {
    airwater_io::read_summary(dir).unwrap()
}

/// The kind of the failure `s` records.
fn failure(s: &Summary) -> &str {
    &s.failure.as_ref().expect("a failure in the summary").kind
}

/// Waits until `dir/checkpoint.bin` exists (the run has passed its first checkpoint).
fn wait_for_checkpoint(dir: &Path, child: &mut Child) {
    let t0 = Instant::now();
    while !dir.join("checkpoint.bin").exists() {
        assert!(child.try_wait().unwrap().is_none(), "the run ended first");
        assert!(t0.elapsed() < Duration::from_secs(60), "no checkpoint");
        std::thread::sleep(Duration::from_millis(2));
    }
}

/// A pseudo-random number in [0, 1) from the clock (printed, so a failure can be replayed).
fn random() -> f64 {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .subsec_nanos();
    // The splitmix64 finaliser.
    let mut x = u64::from(nanos).wrapping_add(0x9e37_79b9_7f4a_7c15);
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^= x >> 31;
    (x >> 11) as f64 / (1u64 << 53) as f64
}

/// Every output of a run that must not depend on interruptions: the series and every snapshot.
fn assert_same_outputs(a: &Path, b: &Path) {
    for f in ["diagnostics.csv", "probes.csv", "particles/times.csv"] {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(
            x == y,
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
    let list = |d: &Path| {
        let mut v: Vec<_> = std::fs::read_dir(d.join("particles"))
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        v.sort();
        v
    };
    let files = list(a);
    assert_eq!(files, list(b), "the snapshot files differ");
    for f in files {
        let p = Path::new("particles").join(&f);
        assert!(
            std::fs::read(a.join(&p)).unwrap() == std::fs::read(b.join(&p)).unwrap(),
            "{} differs",
            p.display()
        );
    }
}

/// Every row of a CSV file has the header's number of fields, and every field in the named numeric
/// columns parses as a number.
fn assert_csv_whole(path: &Path, numeric: &[&str]) -> usize {
    let mut r = csv::Reader::from_path(path).unwrap();
    let headers = r.headers().unwrap().clone();
    let width = headers.len();
    let columns: Vec<usize> = numeric
        .iter()
        .map(|n| {
            headers
                .iter()
                .position(|h| h == *n)
                .unwrap_or_else(|| panic!("{}: no column {n}", path.display()))
        })
        .collect();
    let mut rows = 0;
    for rec in r.records() {
        let rec = rec.unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(rec.len(), width, "{}: a short row", path.display());
        for &c in &columns {
            let field = &rec[c];
            field
                .parse::<f64>()
                .unwrap_or_else(|_| panic!("{}: `{field}` is no number", path.display()));
        }
        rows += 1;
    }
    rows
}

/// The fixed numeric columns of `diagnostics.csv`.
fn diagnostics_columns() -> Vec<&'static str> {
    airwater_io::DIAGNOSTICS_COLUMNS.split(',').collect()
}

fn reference() -> PathBuf {
    // One uninterrupted run per test binary.
    static REF: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    REF.get_or_init(|| {
        let dir = scratch("reference");
        let out = run_to(&dir, &tank());
        assert!(out.status.success(), "{}", stderr(&out));
        assert_eq!(summary(&dir).status, Status::Completed);
        dir
    })
    .clone()
}

/// Resumes the run in `dir`, which must succeed and end with the outputs of `reference`.
fn assert_resumes_to(reference: &Path, dir: &Path) {
    let out = resume(dir, &[]);
    assert!(out.status.success(), "resume: {}", stderr(&out));
    assert_same_outputs(reference, dir);
}

#[test]
fn sigkill_at_a_random_moment_then_resume_matches_an_uninterrupted_run() {
    let reference = reference();
    for attempt in 0..2 {
        let dir = scratch(&format!("killed-{attempt}"));
        let mut child = spawn_to(&dir, &tank());
        wait_for_checkpoint(&dir, &mut child);
        let delay = Duration::from_secs_f64(0.5 * random());
        std::thread::sleep(delay);
        child.kill().unwrap(); // SIGKILL
        let status = child.wait().unwrap();
        eprintln!(
            "attempt {attempt}: SIGKILL after {delay:?} past the first checkpoint ({status})"
        );
        assert_resumes_to(&reference, &dir);
        assert_eq!(summary(&dir).status, Status::Completed);
        // A second resume of a completed run changes nothing.
        assert_resumes_to(&reference, &dir);
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn sigint_and_sigterm_checkpoint_and_resume_cleanly() {
    let reference = reference();
    for (signal, code) in [("INT", 130), ("TERM", 143)] {
        let dir = scratch(&format!("sig{signal}"));
        let mut child = spawn_to(&dir, &tank());
        wait_for_checkpoint(&dir, &mut child);
        std::thread::sleep(Duration::from_millis(50));
        let sent = Command::new("kill")
            .arg(format!("-{signal}"))
            .arg(child.id().to_string())
            .status()
            .unwrap();
        assert!(sent.success());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        if out.status.code() == Some(0) {
            // The run finished before the signal arrived: nothing to check this time.
            eprintln!("SIG{signal} came too late");
            continue;
        }
        assert_eq!(out.status.code(), Some(code), "SIG{signal}: {err}");
        let s = summary(&dir);
        assert_eq!(s.status, Status::Interrupted, "{s:?}");
        assert!(
            s.reason
                .as_deref()
                .unwrap()
                .contains(&format!("SIG{signal}")),
            "{s:?}"
        );
        assert_eq!(failure(&s), "signal");
        let t = s.simulated_time;
        assert!(t > 0.0 && t < 1.0, "{t}");
        assert!(dir.join("checkpoint.bin").exists());
        assert_csv_whole(&dir.join("diagnostics.csv"), &diagnostics_columns());
        assert_resumes_to(&reference, &dir);
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn resume_refuses_what_it_cannot_continue_exactly() {
    let reference = reference();
    let dir = scratch("refuse");
    let out = resume(&dir, &[]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("checkpoint.bin"), "{}", stderr(&out));
    // A copy of the finished reference run.
    for f in [
        "case.toml",
        "checkpoint.bin",
        "diagnostics.csv",
        "probes.csv",
        "summary.json",
    ] {
        std::fs::copy(reference.join(f), dir.join(f)).unwrap();
    }
    std::fs::create_dir_all(dir.join("particles")).unwrap();
    for e in std::fs::read_dir(reference.join("particles")).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), dir.join("particles").join(e.file_name())).unwrap();
    }
    // Keys that change the state may not change on resume.
    let out = resume(&dir, &["--set", "resolution.dx=0.02"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("run.end_time"), "{}", stderr(&out));
    // A series shorter than at the checkpoint cannot be continued exactly.
    let diag = std::fs::read(dir.join("diagnostics.csv")).unwrap();
    std::fs::write(dir.join("diagnostics.csv"), &diag[..diag.len() / 2]).unwrap();
    let out = resume(&dir, &[]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("diagnostics.csv") && stderr(&out).contains("fewer"),
        "{}",
        stderr(&out)
    );
    std::fs::write(dir.join("diagnostics.csv"), &diag).unwrap();
    // A damaged checkpoint is named as such.
    let mut ck = std::fs::read(dir.join("checkpoint.bin")).unwrap();
    let n = ck.len();
    ck[n / 2] ^= 0x55;
    std::fs::write(dir.join("checkpoint.bin"), &ck).unwrap();
    let out = resume(&dir, &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("damaged"), "{}", stderr(&out));
    // The end time may grow: the run goes on from its end.
    ck[n / 2] ^= 0x55;
    std::fs::write(dir.join("checkpoint.bin"), &ck).unwrap();
    let out = resume(&dir, &["--set", "run.end_time=1.1"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let s = summary(&dir);
    assert!(s.simulated_time >= 1.1 - 1e-9, "{s:?}");
    let rows = assert_csv_whole(&dir.join("diagnostics.csv"), &diagnostics_columns());
    assert_eq!(rows, 56, "one row per 0.02 s from 0 to 1.1 s");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Runs a failing case; checks the exit code, the message, the summary, the checkpoint and that the
/// outputs before the failure are whole. Returns the summary.
fn assert_fails(name: &str, args: &[impl AsRef<OsStr>], kind: &str, words: &[&str]) -> Summary {
    let dir = scratch(name);
    let out = run_to(&dir, args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{name}: {err}");
    assert!(!err.contains("panicked"), "{name}: {err}");
    for w in words {
        assert!(err.contains(w), "{name}: no `{w}` in: {err}");
    }
    let s = summary(&dir);
    assert_eq!(s.status, Status::Failed, "{name}: {s:?}");
    assert_eq!(failure(&s), kind, "{name}: {s:?}");
    let reason = s.reason.as_deref().unwrap();
    for w in words {
        assert!(
            reason.contains(w),
            "{name}: no `{w}` in the reason {reason}"
        );
    }
    assert!(dir.join("checkpoint.bin").exists(), "{name}: no checkpoint");
    let rows = assert_csv_whole(&dir.join("diagnostics.csv"), &diagnostics_columns());
    assert!(rows >= 2, "{name}: {rows} rows (the start and the failure)");
    let snaps = assert_csv_whole(&dir.join("particles/times.csv"), &["index", "time"]);
    assert_eq!(snaps, rows, "{name}: one snapshot per row");
    let last = airwater_io::run_dir::RunDir::open(&dir).unwrap().snapshots;
    let numeric = ["x", "y", "vx", "vy", "rho", "p"];
    assert_csv_whole(&last.last().unwrap().path, &numeric);
    let _ = std::fs::remove_dir_all(&dir);
    s
}

fn tiny(extra: &[&str]) -> Vec<String> {
    let mut args = tiny_tank(&[
        "run.settle_time=0",
        "run.end_time=0.5",
        "run.output_interval=0.01",
        "output.snapshots=csv",
    ]);
    args.extend(strings(extra));
    args
}

#[test]
fn a_non_finite_state_fails_with_the_particle() {
    // An absurd (but finite) viscosity: Π = α c h μ/ρ̄ overflows on the first approaching pair.
    assert_fails(
        "nan",
        &tiny(&["--set", "physics.viscosity_alpha=1e308"]),
        "non_finite",
        &["non-finite", "fluid particle", "(water) at ("],
    );
}

#[test]
fn a_time_step_below_its_floor_fails_with_the_limiting_particle() {
    // A floor just under the first step: the tank's slight motion trips it within a few steps.
    assert_fails(
        "floor",
        &tiny(&["--set", "run.dt_floor_fraction=0.99999"]),
        "time_step",
        &[
            "fell below the floor",
            "largest acceleration",
            "fluid particle",
        ],
    );
}

fn write_case(name: &str, text: &str) -> PathBuf {
    let dir = scratch(&format!("{name}-case"));
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// A block of water thrown to the right at 10 m/s, no gravity.
fn thrown() -> String {
    sample::head("thrown", [2.0, 1.0], 0.05, 0.3, 0.01)
        + "settle_time = 0.0\n[output]\nsnapshots = \"csv\"\n"
        + "[physics]\ngravity = [0.0, 0.0]\nwall_pressure = false\n"
        + &sample::water(20.0)
        + "wall_strength = 0.0\nwall_core_strength = 0.0\n"
        + &sample::region("water", [0.3, 0.3], [0.7, 0.7])
        + "velocity = [10.0, 0.0]\n"
}

#[test]
fn a_particle_leaving_the_domain_fails_with_its_position() {
    let path = write_case("thrown", &thrown());
    let s = assert_fails(
        "left",
        &["run", path.to_str().unwrap(), "--quiet"],
        "left_domain",
        &["left the domain", "fluid particle"],
    );
    let x = s.failure.as_ref().unwrap().position.as_ref().unwrap()[0];
    assert!(x > 2.0, "{s:?}");
}

#[test]
fn a_crossing_of_a_wall_fails_unless_only_counted() {
    // A wall with no force (K = 0, no hard core) across the thrown block's path.
    let text = thrown() + "\n[[wall]]\npoints = [[1.2, 0.1], [1.2, 0.9]]\n";
    let path = write_case("crossing", &text);
    let p = path.to_str().unwrap();
    let s = assert_fails(
        "crossing",
        &["run", p, "--quiet"],
        "crossing",
        &[
            "crossed a boundary line",
            "fluid particle",
            "run.stop_on_crossing",
        ],
    );
    let x = s.failure.as_ref().unwrap().position.as_ref().unwrap()[0];
    assert!((1.2..1.5).contains(&x), "{s:?}");
    // Counting only: the block goes through and out of the domain, the crossings in the summary.
    let dir = scratch("crossing-counted");
    let out = run_to(
        &dir,
        &["run", p, "--quiet", "--set", "run.stop_on_crossing=false"],
    );
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let s = summary(&dir);
    assert_eq!(failure(&s), "left_domain", "{s:?}");
    assert!(s.results["crossings"].as_u64().unwrap() > 0, "{s:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn unwritable_outputs_are_clean_errors() {
    // A directory that cannot be created, even by root: its parent is a file.
    let out = airwater()
        .args(tiny(&[]))
        .args(["--out", "/dev/null/airwater"])
        .output()
        .unwrap();
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(
        err.contains("/dev/null/airwater") && !err.contains("panicked"),
        "{err}"
    );
    // A full disk: diagnostics.csv is /dev/full.
    let dir = scratch("full");
    std::os::unix::fs::symlink("/dev/full", dir.join("diagnostics.csv")).unwrap();
    let out = run_to(&dir, &tiny(&[]));
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(
        err.contains("diagnostics.csv") && err.contains("No space left"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
    // Mid-run: the snapshot directory turns into a file. The run stops at the next snapshot with
    // exit 3 and a failed summary; the rows before are whole and the last checkpoint resumes.
    let dir = scratch("midrun");
    let mut child = spawn_to(&dir, &tank());
    wait_for_checkpoint(&dir, &mut child);
    let moved = dir.join("particles-moved");
    std::fs::rename(dir.join("particles"), &moved).unwrap();
    std::fs::write(dir.join("particles"), "in the way").unwrap();
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    if out.status.code() != Some(0) {
        assert_eq!(out.status.code(), Some(3), "{err}");
        assert!(
            err.contains("particles") && !err.contains("panicked"),
            "{err}"
        );
        let s = summary(&dir);
        assert_eq!(s.status, Status::Failed, "{s:?}");
        assert_eq!(failure(&s), "output", "{s:?}");
        assert_csv_whole(&dir.join("diagnostics.csv"), &diagnostics_columns());
        std::fs::remove_file(dir.join("particles")).unwrap();
        std::fs::rename(&moved, dir.join("particles")).unwrap();
        let out = resume(&dir, &[]);
        assert!(out.status.success(), "{}", stderr(&out));
        assert_same_outputs(&reference(), &dir);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
