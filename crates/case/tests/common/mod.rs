//! Helpers shared by the case tests.

use airwater_case::builtin;

/// The still tank without its comment lines (so edits hit keys, not comments).
pub fn base() -> String {
    let text = builtin("still-tank").unwrap().toml;
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

/// The still tank with `from` replaced by `to` (which must occur).
pub fn edited(from: &str, to: &str) -> String {
    let b = base();
    assert!(b.contains(from), "`{from}` not in the base case");
    b.replacen(from, to, 1)
}
