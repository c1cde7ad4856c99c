//! The one error type of the case crate: a single paragraph naming where the case came from (a file
//! path, or `built-in case "NAME"`), the key path inside it (`fluid[1].eos`, serde_path_to_error's
//! notation) and what is allowed there.

use std::fmt;

/// A bad case: origin, key path and message, displayed as `ORIGIN: key `KEY`: MESSAGE`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CaseError {
    /// Where the case came from: a file path, `built-in case "NAME"`, or `case "NAME"` for a built case,
    /// followed by the `--set` overrides when they took part.
    pub origin: String,
    /// The key path the problem is at (`resolution.dx`, `region[2]`), when there is one.
    pub key: Option<String>,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl CaseError {
    /// An error at a key path.
    pub fn at(origin: &str, key: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            origin: origin.to_owned(),
            key: Some(key.into()),
            message: message.into(),
        }
    }

    /// An error about the case as a whole.
    pub fn whole(origin: &str, message: impl Into<String>) -> Self {
        Self {
            origin: origin.to_owned(),
            key: None,
            message: message.into(),
        }
    }
}

impl fmt::Display for CaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // One paragraph: messages from the TOML parser may carry newlines.
        let message = self
            .message
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        match &self.key {
            Some(key) => write!(f, "{}: key `{key}`: {message}", self.origin),
            None => write!(f, "{}: {message}", self.origin),
        }
    }
}

impl std::error::Error for CaseError {}

/// A serde message in the case's words: the kinds of TOML value, not Rust's types (`expected f64`
/// → `expected a number`, `expected struct Run` → `expected a table`, `invalid type: map` →
/// `invalid type: a table`).
pub(crate) fn plain_words(message: &str) -> String {
    // Rust type names that follow a word and end at the first character not in an identifier.
    let mut out = message.to_owned();
    for (word, plain) in [
        ("struct ", "a table"),
        ("enum ", "a string (one of the allowed words)"),
    ] {
        let pattern = format!("expected {word}");
        while let Some(at) = out.find(&pattern) {
            let name_start = at + pattern.len();
            let name_end = out[name_start..]
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .map_or(out.len(), |n| name_start + n);
            out.replace_range(at..name_end, &format!("expected {plain}"));
        }
    }
    const WORDS: &[(&str, &str)] = &[
        ("expected f64", "expected a number"),
        ("expected f32", "expected a number"),
        ("expected i64", "expected a whole number"),
        ("expected u64", "expected a whole number"),
        ("expected u32", "expected a whole number"),
        ("expected usize", "expected a whole number"),
        ("expected a sequence", "expected an array"),
        ("expected a map", "expected a table"),
        ("expected a boolean", "expected true or false"),
        ("invalid type: map", "invalid type: a table"),
        ("invalid type: sequence", "invalid type: an array"),
        ("invalid type: floating point", "invalid type: the number"),
        ("invalid type: integer", "invalid type: the whole number"),
        ("invalid type: string", "invalid type: the string"),
        ("invalid type: boolean", "invalid type:"),
    ];
    for (from, to) in WORDS {
        out = out.replace(from, to);
    }
    out
}

/// 1-based line and column of byte `offset` in `text`.
pub(crate) fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn displays_one_paragraph() {
        let e = CaseError::at("cases/x.toml", "resolution.dx", "must be\npositive");
        assert_eq!(
            e.to_string(),
            "cases/x.toml: key `resolution.dx`: must be positive"
        );
        assert_eq!(line_column("a = 1\nbc = é2", 12), (2, 6));
        assert_eq!(line_column("", 5), (1, 1));
    }

    #[test]
    fn serde_messages_name_the_kind_of_value_in_plain_words() {
        let cases = [
            (
                "invalid type: string \"fine\", expected f64",
                "invalid type: the string \"fine\", expected a number",
            ),
            (
                "invalid type: integer `3`, expected struct Run",
                "invalid type: the whole number `3`, expected a table",
            ),
            (
                "invalid type: map, expected a sequence",
                "invalid type: a table, expected an array",
            ),
            (
                "invalid type: floating point `1.5`, expected enum EosKind",
                "invalid type: the number `1.5`, expected a string (one of the allowed words)",
            ),
            (
                "invalid type: boolean `true`, expected i64",
                "invalid type: `true`, expected a whole number",
            ),
            (
                "unknown field `x`, expected one of `a`, `b`",
                "unknown field `x`, expected one of `a`, `b`",
            ),
        ];
        for (serde, plain) in cases {
            assert_eq!(plain_words(serde), plain);
        }
    }
}
