//! Requests that do not fit a run are refused with exit 2 and a message that says why: `render`
//! with `--frames 0`, `--times` outside the run, a `--view` that misses the world; a resume whose
//! `run.end_time` lies before its checkpoint. And a fuzz of the command line: random arguments,
//! `--set` paths and values to `run`, `render`, `plot` and `cases` never panic, never hang, and
//! exit with one of the documented codes (`FUZZ_CASES=N` for a longer fuzz, 40 by default;
//! `FUZZ_TRACE=1` prints each call's exit code).

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

fn airwater() -> Command {
    Command::new(env!("CARGO_BIN_EXE_airwater"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("airwater-edges-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The tiny still tank (dx = 5 cm) to 0.04 s with a CSV snapshot each 0.02 s.
const TINY: [&str; 12] = [
    "still-tank-water",
    "--quiet",
    "--set",
    "resolution.dx=0.05",
    "--set",
    "run.settle_time=0",
    "--set",
    "run.end_time=0.04",
    "--set",
    "run.output_interval=0.02",
    "--set",
    "output.snapshots=csv",
];

/// One tiny finished run (snapshots at 0, 0.02 and 0.04 s), made once per test process.
fn finished_run() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = scratch("finished");
        let out = airwater()
            .arg("run")
            .args(TINY)
            .arg("--out")
            .arg(&dir)
            .output()
            .unwrap();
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
    let out = airwater()
        .arg("run")
        .args(TINY)
        .args(["--no-pictures", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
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

/// Values a user might type, good and bad.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("0.05".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("1e308".to_string()),
        Just("-1e-300".to_string()),
        Just("true".to_string()),
        Just("\"vtu\"".to_string()),
        Just("[0.1, 0.2]".to_string()),
        Just("{ a = 1 }".to_string()),
        Just("".to_string()),
        Just("é∂\t\n".to_string()),
        Just("x".repeat(70_000)),
        "[a-z0-9.,=\\[\\]\"-]{0,12}",
    ]
}

/// `--set` paths: real keys, keys near them, and nonsense.
fn key() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("resolution.dx".to_string()),
        Just("run.end_time".to_string()),
        Just("run.output_interval".to_string()),
        Just("run.settle_time".to_string()),
        Just("physics.alpha".to_string()),
        Just("physics.epsilon".to_string()),
        Just("fluids.0.rho0".to_string()),
        Just("fluids.7.rho0".to_string()),
        Just("fluids.-1.eos".to_string()),
        Just("output.snapshots".to_string()),
        Just("domain.max".to_string()),
        Just("regions.0.rectangle.max".to_string()),
        Just("bodies.0.mass".to_string()),
        Just("probes.0.position".to_string()),
        Just("name".to_string()),
        Just("".to_string()),
        Just("..".to_string()),
        Just("run.".to_string()),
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
        1 => prop_oneof![Just("/dev/zero"), Just("/nonexistent"), Just("."), Just("dam-break")]
            .prop_map(|c| vec![c.to_string()]),
        1 => prop_oneof![Just("/dev/null"), Just("/nonexistent/x"), Just("")]
            .prop_map(|d| vec!["--resume".into(), d.to_string()]),
        1 => "--[a-z-]{1,10}".prop_map(|f| vec![f]),
    ]
}

/// One random argument of `render`.
fn render_arg() -> impl Strategy<Value = Vec<String>> {
    let flag = prop_oneof![
        Just("--field"),
        Just("--times"),
        Just("--frames"),
        Just("--size"),
        Just("--fps"),
        Just("--max-frames"),
        Just("--range"),
        Just("--view"),
    ];
    let render_value = prop_oneof![
        value(),
        Just("pressure".to_string()),
        Just("0,0.02".to_string()),
        Just("640x480".to_string()),
        Just("1x1".to_string()),
        Just("99999x99999".to_string()),
        Just("-1,2".to_string()),
        Just("0,0,1,1".to_string()),
        Just("100".to_string()),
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
            args.push("run".into());
            args.extend(TINY.iter().map(|s| s.to_string()));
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
    std::fs::create_dir_all(&cwd).unwrap();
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

proptest! {
    #![proptest_config(Config {
        cases: fuzz_cases(),
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        ..Config::default()
    })]

    #[test]
    fn random_command_lines_exit_with_a_documented_code(c in call(), n in any::<u64>()) {
        execute(&c, n)?;
    }
}
