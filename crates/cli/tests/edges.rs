//! Requests that do not fit a run are refused with exit 2 and a message that says why: `render`
//! with `--frames 0`, `--times` outside the run, a `--view` that misses the world; a resume whose
//! `run.end_time` lies before its checkpoint. And a fuzz of the command line: random arguments,
//! `--set` paths and values to `run`, `render`, `plot` and `cases` never panic, never hang, and
//! exit with one of the documented codes (`FUZZ_CASES=N` for a longer fuzz, 40 by default;
//! `FUZZ_TRACE=1` prints each call's exit code).

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

mod common;
use common::{airwater, run_quiet, scratch, set_args, stderr};

/// The tiny still tank (dx = 5 cm) to 0.04 s with a CSV snapshot each 0.02 s: `--set` arguments.
fn tiny() -> Vec<String> {
    set_args(&[
        "resolution.dx=0.05",
        "run.settle_time=0",
        "run.end_time=0.04",
        "run.output_interval=0.02",
        "output.snapshots=csv",
    ])
}

/// One tiny finished run (snapshots at 0, 0.02 and 0.04 s), made once per test process.
fn finished_run() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = scratch("finished");
        let out = run_quiet("still-tank-water", &dir, &tiny());
        assert!(out.status.success(), "{}", stderr(&out));
        dir
    })
}

/// `render` of the finished run into a scratch directory with `args`: exit code and stderr.
fn render(name: &str, args: &[&str]) -> (Option<i32>, String) {
    let pictures = scratch(name);
    let out = airwater()
        .arg("render")
        .arg(finished_run())
        .arg("--out")
        .arg(&pictures)
        .args(args)
        .output()
        .unwrap();
    let _ = std::fs::remove_dir_all(&pictures);
    (out.status.code(), stderr(&out))
}

#[test]
fn render_refuses_what_does_not_fit_the_run() {
    let (c, err) = render("frames0", &["--frames", "0"]);
    assert_eq!(c, Some(2), "{err}");
    assert!(err.contains("--frames"), "{err}");
    let (c, err) = render("maxframes0", &["--animate", "--max-frames", "0"]);
    assert_eq!(c, Some(2), "{err}");
    for t in ["5", "-0.5", "0.07"] {
        let (c, err) = render("late", &["--times", &format!("0,{t}")]);
        assert_eq!(c, Some(2), "--times {t}: {err}");
        assert!(err.contains("--times") && err.contains("0.04"), "{err}");
    }
    // Within half a snapshot spacing of the ends is the end snapshot.
    let (c, err) = render("near", &["--times", "0.049,-0.009"]);
    assert_eq!(c, Some(0), "{err}");
    // The world is the 1 m × 1 m tank and its walls.
    for view in ["5,5,6,6", "-3,0,-2,1", "0,1.2,1,2"] {
        let (c, err) = render("view", &[&format!("--view={view}")]);
        assert_eq!(c, Some(2), "--view {view}: {err}");
        assert!(err.contains("outside the run's world"), "{err}");
    }
    let (c, err) = render("inside", &["--view=0.5,0.5,3,3"]);
    assert_eq!(c, Some(0), "a view overlapping the world: {err}");
}

#[test]
fn a_resume_whose_end_time_is_before_its_checkpoint_is_refused_changing_nothing() {
    let dir = scratch("resume-early");
    let mut args = tiny();
    args.push("--no-pictures".into());
    let out = run_quiet("still-tank-water", &dir, &args);
    assert!(out.status.success(), "{}", stderr(&out));
    let before = std::fs::read(dir.join("diagnostics.csv")).unwrap();
    let out = airwater()
        .args(["run", "--quiet", "--resume"])
        .arg(&dir)
        .args(["--set", "run.end_time=0.01"])
        .output()
        .unwrap();
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("run.end_time") && err.contains("before the checkpoint"),
        "{err}"
    );
    assert!(std::fs::read(dir.join("diagnostics.csv")).unwrap() == before);
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- the command-line fuzz ----

fn fuzz_cases() -> u32 {
    std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(40)
}

/// One of `words`, owned.
fn one_of(words: &'static [&'static str]) -> impl Strategy<Value = String> {
    prop::sample::select(words).prop_map(str::to_string)
}

/// Values a user might type, good and bad.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        one_of(&[
            "0",
            "-1",
            "0.05",
            "nan",
            "inf",
            "1e308",
            "-1e-300",
            "true",
            "\"vtu\"",
            "[0.1, 0.2]",
            "{ a = 1 }",
            "",
            "é∂\t\n",
        ]),
        Just("x".repeat(70_000)),
        "[a-z0-9.,=\\[\\]\"-]{0,12}",
    ]
}

/// `--set` paths: real keys, keys near them, and nonsense.
fn key() -> impl Strategy<Value = String> {
    prop_oneof![
        one_of(&[
            "resolution.dx",
            "run.end_time",
            "run.output_interval",
            "run.settle_time",
            "physics.alpha",
            "physics.epsilon",
            "fluids.0.rho0",
            "fluids.7.rho0",
            "fluids.-1.eos",
            "output.snapshots",
            "domain.max",
            "regions.0.rectangle.max",
            "bodies.0.mass",
            "probes.0.position",
            "name",
            "",
            "..",
            "run.",
        ]),
        "[a-z_.0-9]{1,20}",
    ]
}

/// One random argument of `run` (after the tiny base, so most runs stay tiny).
fn run_arg() -> impl Strategy<Value = Vec<String>> {
    let s = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    prop_oneof![
        4 => (key(), value()).prop_map(|(k, v)| vec!["--set".into(), format!("{k}={v}")]),
        1 => value().prop_map(|v| vec!["--set".into(), v]),
        1 => value().prop_map(|v| vec!["--threads".into(), v]),
        1 => Just(s(&["--force"])),
        1 => Just(s(&["--no-pictures"])),
        1 => one_of(&["/dev/zero", "/nonexistent", ".", "dam-break"]).prop_map(|c| vec![c]),
        1 => one_of(&["/dev/null", "/nonexistent/x", ""])
            .prop_map(|d| vec!["--resume".into(), d]),
        1 => "--[a-z-]{1,10}".prop_map(|f| vec![f]),
    ]
}

/// One random argument of `render`.
fn render_arg() -> impl Strategy<Value = Vec<String>> {
    let flag = one_of(&[
        "--field",
        "--times",
        "--frames",
        "--size",
        "--fps",
        "--max-frames",
        "--range",
        "--view",
    ]);
    let render_value = prop_oneof![
        value(),
        one_of(&[
            "pressure",
            "0,0.02",
            "640x480",
            "1x1",
            "99999x99999",
            "-1,2",
            "0,0,1,1",
            "100",
        ]),
    ];
    prop_oneof![
        6 => (flag, render_value).prop_map(|(f, v)| vec![format!("{f}={v}")]),
        1 => Just(vec!["--animate".to_string()]),
    ]
}

#[derive(Clone, Debug)]
enum Call {
    Run(Vec<Vec<String>>),
    Render(Vec<Vec<String>>),
    Plot(Vec<String>),
    Cases(Vec<String>),
    Other(Vec<String>),
}

fn call() -> impl Strategy<Value = Call> {
    prop_oneof![
        5 => prop::collection::vec(run_arg(), 0..5).prop_map(Call::Run),
        3 => prop::collection::vec(render_arg(), 0..5).prop_map(Call::Render),
        1 => prop::collection::vec(value(), 0..3).prop_map(Call::Plot),
        1 => prop::collection::vec(prop_oneof![value(), Just("--show".to_string())], 0..3)
            .prop_map(Call::Cases),
        1 => prop::collection::vec(value(), 0..4).prop_map(Call::Other),
    ]
}

/// Runs one call with a deadline: one that outlives it is sent SIGINT and must stop at once.
fn execute(call: &Call, n: u64) -> Result<(), TestCaseError> {
    let out = scratch(&format!("fuzz-{n}"));
    let pictures = out.join("pictures");
    let mut args: Vec<String> = Vec::new();
    let flat = |v: &[Vec<String>]| v.iter().flatten().cloned().collect::<Vec<_>>();
    match call {
        Call::Run(extra) => {
            args.extend(["run".into(), "still-tank-water".into(), "--quiet".into()]);
            args.extend(tiny());
            args.extend(flat(extra));
            args.extend(["--out".into(), out.display().to_string()]);
        }
        Call::Render(extra) => {
            args.push("render".into());
            args.push(finished_run().display().to_string());
            args.extend(["--quiet".into(), "--out".into()]);
            args.push(pictures.display().to_string());
            args.extend(flat(extra));
        }
        Call::Plot(extra) => {
            args.push("plot".into());
            args.push(finished_run().display().to_string());
            args.extend(["--out".into(), out.display().to_string()]);
            args.extend(extra.iter().cloned());
        }
        Call::Cases(extra) => {
            args.push("cases".into());
            args.extend(extra.iter().cloned());
        }
        Call::Other(extra) => args.extend(extra.iter().cloned()),
    }
    // In a directory of its own: a random `run` or `bench` with no --out writes there.
    let cwd = scratch(&format!("fuzz-cwd-{n}"));
    let mut child = airwater()
        .args(&args)
        .current_dir(&cwd)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Read on the side: a message longer than the pipe must not block the child.
    let mut pipe = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        use std::io::Read;
        let mut s = String::new();
        let _ = pipe.read_to_string(&mut s);
        s
    });
    let started = Instant::now();
    let mut interrupted = false;
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        let waited = started.elapsed();
        if !interrupted && waited > Duration::from_secs(20) {
            let _ = Command::new("kill")
                .args(["-INT", &child.id().to_string()])
                .status();
            interrupted = true;
        }
        prop_assert!(
            waited < Duration::from_secs(25),
            "{args:?} did not stop after SIGINT"
        );
        std::thread::sleep(Duration::from_millis(5));
    };
    let err = reader.join().unwrap();
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&cwd);
    let code = status.code();
    if std::env::var_os("FUZZ_TRACE").is_some() {
        let kind = match call {
            Call::Run(_) => "run",
            Call::Render(_) => "render",
            Call::Plot(_) => "plot",
            Call::Cases(_) => "cases",
            Call::Other(_) => "other",
        };
        eprintln!("fuzz: {kind} exit {code:?}");
    }
    prop_assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    prop_assert!(
        matches!(code, Some(0..=3) | Some(130)),
        "{args:?} exited {status}: {err}"
    );
    if code == Some(2) {
        prop_assert!(!err.trim().is_empty(), "{args:?} exited 2 saying nothing");
    }
    Ok(())
}

/// `FUZZ_CASES` calls; a failure is reported, not saved to a file in the tree.
fn config() -> Config {
    let mut config = Config::with_cases(fuzz_cases());
    config.failure_persistence = Some(Box::new(FileFailurePersistence::Off));
    config
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn random_command_lines_exit_with_a_documented_code(c in call(), n in any::<u64>()) {
        execute(&c, n)?;
    }
}
