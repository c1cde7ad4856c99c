//! Helpers shared by the case tests.

use airwater_case::{CaseError, builtin, parse};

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

/// The origin the tests parse their cases with.
pub const ORIGIN: &str = "cases/x.toml";

/// The error `text` is refused with.
pub fn parse_err(text: &str) -> CaseError {
    match parse(text, ORIGIN, &[]) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    }
}

/// `text` is refused at `key`, from [`ORIGIN`], with all of `words` in one paragraph.
pub fn assert_error(text: &str, key: &str, words: &[&str]) {
    let e = parse_err(text);
    let msg = e.to_string();
    assert!(msg.starts_with(ORIGIN), "no origin: {msg}");
    assert!(
        msg.contains(&format!("key `{key}`")),
        "no key `{key}`: {msg}"
    );
    for w in words {
        assert!(msg.contains(w), "no `{w}`: {msg}");
    }
    assert!(!msg.contains('\n'), "not one paragraph: {msg}");
}
