//! A signal at every stage of `run` — placing the particles, relaxing the gas, the first forces,
//! settling, the time loop, the end pictures — stops it within a second with the exit code
//! `128 + signal` and a clean state: nothing written during the set-up, an `interrupted` summary
//! and a checkpoint from the loop, whole pictures at the end. The run is frozen (SIGSTOP) the
//! moment it names the stage, signalled, and let go, so the signal lands in that stage.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

mod common;
use common::{airwater, scratch, set_args};

/// `run CASE` with `flags` and `--set` before each of `sets`.
fn run(case: &str, flags: &[&str], sets: &[&str]) -> Vec<String> {
    let mut args = vec!["run".to_string(), case.to_string()];
    args.extend(flags.iter().map(|f| f.to_string()));
    args.extend(set_args(sets));
    args
}

fn kill(signal: &str, pid: u32) {
    let sent = Command::new("kill")
        .args([signal, &pid.to_string()])
        .status()
        .unwrap();
    assert!(sent.success(), "kill {signal} {pid}");
}

/// Runs `args` into `dir`, sends `signal` once a line of stderr starts with `marker`, and returns
/// the exit code (asserting it came within a second of the signal) and the stderr.
fn signal_at(args: &[String], dir: &Path, marker: &str, signal: &str) -> (Option<i32>, String) {
    let mut child = airwater()
        .args(args)
        .arg("--out")
        .arg(dir)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let (tx, rx) = mpsc::channel();
    let stderr = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut all = String::new();
        for line in BufReader::new(stderr).lines() {
            let line = line.unwrap();
            let _ = tx.send(line.clone());
            all.push_str(&line);
            all.push('\n');
        }
        all
    });
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        let line = rx
            .recv_timeout(deadline.saturating_duration_since(Instant::now()))
            .unwrap_or_else(|_| panic!("no line starting `{marker}` from {args:?}"));
        if line.starts_with(marker) {
            break;
        }
    }
    kill("-STOP", child.id());
    kill(signal, child.id());
    kill("-CONT", child.id());
    let signalled = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        assert!(
            signalled.elapsed() < Duration::from_secs(1),
            "{marker}: still running a second after {signal}"
        );
        std::thread::sleep(Duration::from_millis(5));
    };
    (status.code(), reader.join().unwrap())
}

fn status(dir: &Path) -> String {
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let summary: serde_json::Value = serde_json::from_str(&text).unwrap();
    summary["status"].as_str().unwrap().to_string()
}

#[test]
fn a_signal_in_each_stage_of_the_set_up_exits_at_once_writing_nothing() {
    // The still tank at dx = 2 mm (150,000 particles) takes a tenth of a second to place and to
    // evaluate; dam-break-air relaxes its air for seconds.
    let tank = run("still-tank-water", &[], &["resolution.dx=0.002"]);
    let air = run("dam-break-air", &[], &["resolution.dx=0.02"]);
    for (args, marker, signal, code) in [
        (&tank, "airwater: placing the particles", "-INT", 130),
        (&air, "airwater: relaxing the gas", "-TERM", 143),
        (&tank, "airwater: evaluating the first forces", "-INT", 130),
    ] {
        let dir = scratch("setup");
        let (got, err) = signal_at(args, &dir, marker, signal);
        assert_eq!(got, Some(code), "{marker}: {err}");
        assert!(!dir.join("summary.json").exists(), "{marker}: {err}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn a_signal_while_settling_or_running_stops_at_the_step_with_a_checkpoint() {
    // The still tank at dx = 2 cm, settling 0.2 s of a 2 s run: log lines each tenth.
    let tank = run(
        "still-tank-water",
        &["--no-pictures"],
        &[
            "resolution.dx=0.02",
            "run.settle_time=0.2",
            "run.end_time=2",
            "output.snapshots=none",
        ],
    );
    for (marker, phase) in [
        ("airwater: settling", "settling"),
        ("airwater: t = ", "the run"),
    ] {
        let dir = scratch("loop");
        let (got, err) = signal_at(&tank, &dir, marker, "-INT");
        assert_eq!(got, Some(130), "{phase}: {err}");
        assert_eq!(status(&dir), "interrupted", "{phase}");
        assert!(dir.join("checkpoint.bin").is_file(), "{phase}: {err}");
        assert!(err.contains("--resume"), "{phase}: {err}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn a_signal_while_drawing_the_end_pictures_exits_at_once_leaving_whole_files() {
    // The still tank at dx = 2 mm (150,000 particles) for a few steps: the drawing is the longest
    // part of the run.
    let dir = scratch("pictures");
    let args = run(
        "still-tank-water",
        &[],
        &[
            "resolution.dx=0.002",
            "run.settle_time=0",
            "run.end_time=0.0001",
        ],
    );
    let (got, err) = signal_at(&args, &dir, "airwater: drawing the pictures", "-INT");
    assert_eq!(got, Some(130), "{err}");
    // The run itself had ended: its files are all there.
    assert_eq!(status(&dir), "completed");
    for sub in ["pictures", "plots"] {
        let Ok(list) = std::fs::read_dir(dir.join(sub)) else {
            continue;
        };
        for e in list.flatten() {
            let p = e.path();
            if p.extension().is_some_and(|x| x == "png") {
                let file = std::fs::File::open(&p).unwrap();
                let mut reader = png::Decoder::new(std::io::BufReader::new(file))
                    .read_info()
                    .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
                let mut buf = vec![0; reader.output_buffer_size()];
                reader
                    .next_frame(&mut buf)
                    .unwrap_or_else(|e| panic!("{} is not whole: {e}", p.display()));
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
