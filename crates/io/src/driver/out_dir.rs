//! The output directory before a run: whether it holds another run's files ([`previous_run`]),
//! clearing them and only them ([`clear_previous_run`]: the files of the output contract, never
//! anything else), and whether it can take the run at all ([`check_writable`]: creatable, writable,
//! room for the first snapshot), so that a bad `--out` is found before the build.

use crate::error::IoError;
use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// The files a run writes at the top of its directory.
pub const RUN_FILES: [&str; 7] = [
    "case.toml",
    "diagnostics.csv",
    "probes.csv",
    "bodies.csv",
    "summary.json",
    "checkpoint.bin",
    "particles.pvd",
];

/// Whether `name` in subdirectory `sub` of a run directory is a file a run (or `render`, `plot`)
/// writes there.
fn is_run_file(sub: &str, name: &str) -> bool {
    let temporary = name.starts_with('.') && name.ends_with(".tmp");
    match sub {
        "particles" => {
            name == "times.csv"
                || temporary
                || name
                    .strip_prefix("particles_")
                    .and_then(|n| n.strip_suffix(".vtu").or_else(|| n.strip_suffix(".csv")))
                    .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
        }
        "pictures" => temporary || name.ends_with(".png") || name.ends_with(".gif"),
        "plots" => temporary || name.ends_with(".png"),
        _ => false,
    }
}

/// Bytes of a snapshot per particle (fluid and boundary), about: a `.vtu` holds 105 bytes of
/// arrays per particle in base64 (140), a `.csv` row about as much.
pub const SNAPSHOT_BYTES_PER_PARTICLE: u64 = 150;

/// The subdirectories a run (and `render`, `plot`) writes into.
const RUN_DIRS: [&str; 3] = ["particles", "pictures", "plots"];

/// The files of a run in `dir` (contract files and the run's files in `particles/`, `pictures/`,
/// `plots/`); empty for an empty, absent or foreign directory, and for one whose only such file is
/// `case.toml` (a case file kept there).
pub fn previous_run(dir: &Path) -> Vec<PathBuf> {
    let mut found: Vec<PathBuf> = RUN_FILES
        .iter()
        .map(|f| dir.join(f))
        .filter(|p| p.is_file())
        .collect();
    if let Ok(list) = fs::read_dir(dir) {
        for e in list.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') && name.ends_with(".tmp") && e.path().is_file() {
                found.push(e.path());
            }
        }
    }
    for sub in RUN_DIRS {
        let Ok(list) = fs::read_dir(dir.join(sub)) else {
            continue;
        };
        for e in list.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if is_run_file(sub, &name) && e.path().is_file() {
                found.push(e.path());
            }
        }
    }
    // A lone `case.toml` may be the user's case file, not a run.
    if found.len() == 1 && found[0] == dir.join("case.toml") {
        found.clear();
    }
    found.sort();
    found
}

/// Removes the files [`previous_run`] lists, and `particles/`, `pictures/`, `plots/` where that
/// leaves them empty. Returns how many files it removed.
pub fn clear_previous_run(dir: &Path) -> Result<usize, IoError> {
    let files = previous_run(dir);
    for f in &files {
        fs::remove_file(f).map_err(|e| IoError::new("remove", f, e))?;
    }
    for sub in RUN_DIRS {
        let d = dir.join(sub);
        if fs::read_dir(&d).is_ok_and(|mut l| l.next().is_none()) {
            fs::remove_dir(&d).map_err(|e| IoError::new("remove", &d, e))?;
        }
    }
    Ok(files.len())
}

/// Checks that `dir` can take a run: creates it (and its parents), writes `bytes` into a
/// temporary file there (the estimated first snapshot, so a disk without room for it says so
/// now) and removes it. The error names the directory.
pub fn check_writable(dir: &Path, bytes: u64) -> Result<(), IoError> {
    fs::create_dir_all(dir).map_err(|e| IoError::new("create the output directory", dir, e))?;
    let probe = dir.join(format!(".airwater-probe.{}.tmp", std::process::id()));
    let written = (|| -> io::Result<()> {
        let mut f = fs::File::create(&probe)?;
        let block = vec![0u8; 1 << 16];
        let mut left = bytes;
        while left > 0 {
            let n = left.min(block.len() as u64) as usize;
            f.write_all(&block[..n])?;
            left -= n as u64;
        }
        f.flush()
    })();
    let _ = fs::remove_file(&probe);
    written.map_err(|e| IoError::new("write into the output directory", dir, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_run_files_are_listed_and_cleared() {
        let dir = std::env::temp_dir().join(format!("airwater-outdir-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(dir.join("particles")).unwrap();
        fs::create_dir_all(dir.join("pictures")).unwrap();
        assert!(
            previous_run(&dir).is_empty(),
            "empty directories are no run"
        );
        for f in [
            "case.toml",
            "diagnostics.csv",
            "notes.txt",
            "particles/times.csv",
            "particles/particles_000003.vtu",
            "particles/mine.vtu",
            "pictures/fluid_000010.png",
            "pictures/speed.gif",
            ".summary.json.123.tmp",
        ] {
            fs::write(dir.join(f), "x").unwrap();
        }
        assert_eq!(previous_run(&dir).len(), 7);
        assert_eq!(clear_previous_run(&dir).unwrap(), 7);
        assert!(dir.join("notes.txt").exists());
        assert!(dir.join("particles/mine.vtu").exists());
        assert!(
            !dir.join("pictures").exists(),
            "an emptied run directory goes"
        );
        assert!(previous_run(&dir).is_empty());
        check_writable(&dir.join("new/deeper"), 100_000).unwrap();
        assert_eq!(fs::read_dir(dir.join("new/deeper")).unwrap().count(), 0);
        assert!(check_writable(Path::new("/dev/null/x"), 1).is_err());
        let _ = fs::remove_dir_all(&dir);
    }
}
