//! Output safety: a second run into the same directory is refused unless `--force`, which removes
//! the earlier run's files and nothing else; a refused resume changes nothing; an unwritable
//! directory is found before the build; the end time off the output grid gets its row, snapshot and
//! picture; a batch log shows progress; bad arguments exit 2 at once; `run --help` lists the exit
//! codes. Tiny cases (dx = 0.05 m): seconds in all. (Signals at each stage: `stages.rs`.)

use std::path::{Path, PathBuf};
use std::process::{Output, Stdio};
use std::time::{Duration, Instant};

mod common;

use common::{airwater, resume, scratch, stderr, tiny_tank};

/// The tiny still tank without settling, to `end` \[s\], a row and a CSV snapshot every 0.02 s.
fn tank(end: &str) -> Vec<String> {
    tiny_tank(&[
        "run.settle_time=0",
        "run.output_interval=0.02",
        "output.snapshots=csv",
        &format!("run.end_time={end}"),
    ])
}

fn run_to(dir: &Path, args: &[String], extra: &[&str]) -> Output {
    airwater()
        .args(args)
        .args(extra)
        .arg("--out")
        .arg(dir)
        .output()
        .unwrap()
}

/// Every file under `dir` with its bytes, sorted by path.
fn contents(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut v = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                todo.push(p);
            } else {
                v.push((
                    p.strip_prefix(dir).unwrap().to_path_buf(),
                    std::fs::read(&p).unwrap(),
                ));
            }
        }
    }
    v.sort();
    v
}

fn csv_rows(path: &Path) -> Vec<Vec<String>> {
    csv::Reader::from_path(path)
        .unwrap()
        .records()
        .map(|r| r.unwrap().iter().map(str::to_owned).collect())
        .collect()
}

#[test]
fn a_second_run_into_the_same_directory_is_refused_unless_forced() {
    // An empty directory is fine.
    let dir = scratch("again");
    let out = run_to(&dir, &tank("0.2"), &["--no-pictures"]);
    assert!(out.status.success(), "{}", stderr(&out));
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    std::fs::write(dir.join("particles/mine.csv"), "mine too").unwrap();
    let before = contents(&dir);
    // Again into the same directory: refused, naming it and --force, and nothing touched.
    let out = run_to(&dir, &tank("0.1"), &["--no-pictures"]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains(&dir.display().to_string()) && err.contains("--force"),
        "{err}"
    );
    assert!(
        contents(&dir) == before,
        "a refused run changed the directory"
    );
    // With --force the earlier run's files go (no stale snapshot of the longer run), the user's stay.
    let out = run_to(&dir, &tank("0.1"), &["--no-pictures", "--force"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(
        std::fs::read_to_string(dir.join("notes.txt")).unwrap(),
        "mine"
    );
    assert!(dir.join("particles/mine.csv").exists());
    let snapshots = std::fs::read_dir(dir.join("particles"))
        .unwrap()
        .filter(|e| {
            let name = e.as_ref().unwrap().file_name();
            name.to_string_lossy().starts_with("particles_")
        })
        .count();
    assert_eq!(
        snapshots, 6,
        "t = 0, 0.02, …, 0.1: the longer run's others are gone"
    );
    assert_eq!(csv_rows(&dir.join("diagnostics.csv")).len(), 6);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_refused_resume_changes_nothing() {
    let dir = scratch("refused");
    let out = run_to(&dir, &tank("0.1"), &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        dir.join("pictures").exists(),
        "the run drew its last snapshot"
    );
    // A probes.csv shorter than at the checkpoint: the resume is refused ...
    let probes = std::fs::read(dir.join("probes.csv")).unwrap();
    std::fs::write(dir.join("probes.csv"), &probes[..probes.len() / 2]).unwrap();
    let before = contents(&dir);
    let out = resume(&dir, &["--set", "run.end_time=0.2"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("probes.csv"), "{}", stderr(&out));
    // ... and has changed no file: not case.toml, not the series before it, not the pictures.
    for ((a, x), (b, y)) in before.iter().zip(&contents(&dir)) {
        assert_eq!(a, b);
        assert!(x == y, "the refused resume changed {}", a.display());
    }
    assert_eq!(before.len(), contents(&dir).len());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_unwritable_directory_is_found_before_the_build() {
    // A case whose build takes a while: the error must not wait for it.
    let started = Instant::now();
    let out = airwater()
        .args(["run", "dam-break-air", "--set", "resolution.dx=0.004"])
        .args(["--out", "/dev/null/airwater"])
        .output()
        .unwrap();
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(err.contains("/dev/null/airwater"), "{err}");
    assert!(!err.contains("pictures"), "a spurious warning: {err}");
    assert!(!err.contains("fluid and"), "it built the case first: {err}");
    assert!(
        started.elapsed() < Duration::from_secs(2),
        "{:?}",
        started.elapsed()
    );
}

#[test]
fn an_end_time_off_the_output_grid_gets_its_row_snapshot_and_picture() {
    let dir = scratch("offgrid");
    let out = run_to(&dir, &tank("0.105"), &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let stated = summary["simulated_time"].as_f64().unwrap();
    assert!(stated >= 0.105, "{summary}");
    let rows = csv_rows(&dir.join("diagnostics.csv"));
    assert_eq!(rows.len(), 7, "t = 0, 0.02, …, 0.1 and the end");
    let end = rows.last().unwrap()[0].parse::<f64>().unwrap();
    // (serde_json's float parsing may miss the last bit.)
    assert!((end - stated).abs() < 1e-15, "{end} {summary}");
    let snaps = csv_rows(&dir.join("particles/times.csv"));
    assert_eq!(snaps.len(), 7);
    assert_eq!(snaps.last().unwrap()[1].parse::<f64>().unwrap(), end);
    assert!(
        dir.join("pictures/fluid_000006.png").exists(),
        "no picture of the end"
    );
    // Resuming the finished run changes nothing; resuming it further continues exactly as a run
    // that went there directly (the end row is written again only at the new end).
    let resume = |sets: &[&str]| {
        let mut c = airwater();
        c.args(["run", "--quiet", "--no-pictures", "--resume"])
            .arg(&dir);
        for s in sets {
            c.args(["--set", s]);
        }
        let out = c.output().unwrap();
        assert!(out.status.success(), "{}", stderr(&out));
    };
    let diagnostics = std::fs::read(dir.join("diagnostics.csv")).unwrap();
    resume(&[]);
    assert!(std::fs::read(dir.join("diagnostics.csv")).unwrap() == diagnostics);
    resume(&["run.end_time=0.2"]);
    let direct = scratch("offgrid-direct");
    let out = run_to(&direct, &tank("0.2"), &["--no-pictures"]);
    assert!(out.status.success(), "{}", stderr(&out));
    for f in ["diagnostics.csv", "probes.csv", "particles/times.csv"] {
        assert!(
            std::fs::read(dir.join(f)).unwrap() == std::fs::read(direct.join(f)).unwrap(),
            "{f} differs from the direct run"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&direct);
}

#[test]
fn a_batch_log_shows_settling_and_the_run_each_in_tenths() {
    let dir = scratch("log");
    // `tank` without --quiet, settling 0.05 s (a later --set wins).
    let args: Vec<String> = tank("0.5").into_iter().filter(|a| a != "--quiet").collect();
    let out = airwater()
        .args(&args)
        .args(["--set", "run.settle_time=0.05", "--no-pictures", "--out"])
        .arg(&dir)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    let err = stderr(&out);
    assert!(out.status.success(), "{err}");
    let settling = err
        .lines()
        .filter(|l| l.starts_with("airwater: settling "))
        .count();
    let running: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("airwater: t = "))
        .collect();
    assert!(settling >= 9, "{settling} settling lines in: {err}");
    assert!(running.len() >= 9, "{} lines in: {err}", running.len());
    for l in &running {
        for w in ["step", "dt =", "particle-steps/s", "ETA"] {
            assert!(l.contains(w), "no `{w}` in {l}");
        }
    }
    assert!(!err.contains("ETA --") && !err.contains("t = -"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_arguments_exit_2_at_once() {
    let code = |args: &[&str]| {
        let started = Instant::now();
        let out = airwater().args(args).output().unwrap();
        assert!(
            started.elapsed() < Duration::from_secs(3),
            "{args:?} took {:?}",
            started.elapsed()
        );
        (out.status.code(), stderr(&out))
    };
    let (c, err) = code(&["run", "--threads", "100000", "--out", "/nonexistent"]);
    assert_eq!(c, Some(2), "{err}");
    assert!(err.contains("at most") && err.contains("cores"), "{err}");
    let (c, err) = code(&["bench", "no-such-case"]);
    assert_eq!(c, Some(2), "{err}");
    let (c, err) = code(&["bench", "still-tank-water", "--set", "no.such_key=1"]);
    assert_eq!(c, Some(2), "{err}");
    let (c, err) = code(&["bench", "--threads", "100000"]);
    assert_eq!(c, Some(2), "{err}");
    let empty = scratch("reuse");
    let out = empty.to_str().unwrap();
    let (c, err) = code(&["validate", "--reuse", "--out", out]);
    assert_eq!(c, Some(2), "{err}");
    assert!(err.contains("--reuse") && err.contains(out), "{err}");
    let (c, err) = code(&["validate", "--reuse", "--quick", "piston", "--out", out]);
    assert_eq!(c, Some(2), "{err}");
    let _ = std::fs::remove_dir_all(&empty);
}

#[test]
fn run_help_lists_the_exit_codes() {
    let out = airwater().args(["run", "--help"]).output().unwrap();
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    for w in [
        "Exit codes",
        "0 ",
        "1 ",
        "2 ",
        "3 ",
        "130",
        "143",
        "--force",
    ] {
        assert!(help.contains(w), "no `{w}` in: {help}");
    }
}
