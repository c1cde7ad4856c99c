//! Helpers shared by the command-line tests: the binary, scratch directories, and cases built in
//! process.
#![allow(dead_code)] // each test file uses its own part

use airwater_core::Simulation;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `airwater` binary under test.
pub fn airwater() -> Command {
    Command::new(env!("CARGO_BIN_EXE_airwater"))
}

/// An empty directory `airwater-TEST-PID-name` under the system's temporary directory.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "airwater-{}-{}-{name}",
        env!("CARGO_CRATE_NAME"),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// What the command wrote to stderr.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Asserts that the command succeeded (its stderr in the message when not).
pub fn ok(out: &Output) {
    ok_for("", out);
}

/// Asserts that the command for `what` succeeded (`what` and its stderr in the message when not).
pub fn ok_for(what: &str, out: &Output) {
    assert!(
        out.status.success(),
        "{what}: exit {:?}: {}",
        out.status.code(),
        stderr(out)
    );
}

/// Owned copies of `s` (`--set` overrides).
pub fn strings(s: &[&str]) -> Vec<String> {
    s.iter().map(|s| s.to_string()).collect()
}

/// The simulation of the case text `text` with the overrides `sets`.
pub fn build(text: &str, sets: &[&str]) -> Simulation {
    let case = airwater_case::parse(text, "test", &strings(sets)).unwrap();
    case.build().unwrap().simulation
}

/// The simulation of the built-in case `name` with the overrides `sets`.
pub fn load(name: &str, sets: &[&str]) -> Simulation {
    let case = airwater_case::load(name, &strings(sets)).unwrap();
    case.build().unwrap().simulation
}

/// `--set` before each of `sets`.
pub fn set_args(sets: &[&str]) -> Vec<String> {
    sets.iter()
        .flat_map(|s| ["--set".to_owned(), s.to_string()])
        .collect()
}

/// `run still-tank-water --quiet` at dx = 0.05 m (240 particles), with `--set` before each of
/// `sets`.
pub fn tiny_tank(sets: &[&str]) -> Vec<String> {
    let mut args = strings(&["run", "still-tank-water", "--quiet"]);
    args.extend(set_args(&["resolution.dx=0.05"]));
    args.extend(set_args(sets));
    args
}

/// `run CASE --quiet --out DIR` with the further arguments `args`.
pub fn run_quiet(case: impl AsRef<OsStr>, dir: &Path, args: &[String]) -> Output {
    airwater()
        .arg("run")
        .arg(case)
        .args(["--quiet", "--out"])
        .arg(dir)
        .args(args)
        .output()
        .unwrap()
}

/// `run --quiet --resume DIR` with the further arguments `args`.
pub fn resume(dir: &Path, args: &[&str]) -> Output {
    airwater()
        .args(["run", "--quiet", "--resume"])
        .arg(dir)
        .args(args)
        .output()
        .unwrap()
}
