//! The checks validation is made of: each names the key and what is allowed.

use crate::error::CaseError;
use crate::limits::{MAX_DESCRIPTION_BYTES, MAX_NAME_CHARS};
use airwater_core::Real;

/// The checks of one case, naming its origin in every error.
pub(crate) struct Check<'a> {
    pub(crate) origin: &'a str,
}

impl Check<'_> {
    pub(crate) fn err(&self, key: impl Into<String>, message: impl Into<String>) -> CaseError {
        CaseError::at(self.origin, key, message)
    }

    pub(crate) fn finite(&self, key: &str, v: Real) -> Result<(), CaseError> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(self.err(key, format!("must be a finite number, got {}", num(v))))
        }
    }

    pub(crate) fn positive(&self, key: &str, v: Real) -> Result<(), CaseError> {
        if v > 0.0 && v.is_finite() {
            Ok(())
        } else {
            Err(self.err(
                key,
                format!("must be positive (and finite), got {}", num(v)),
            ))
        }
    }

    pub(crate) fn non_negative(&self, key: &str, v: Real) -> Result<(), CaseError> {
        if v >= 0.0 && v.is_finite() {
            Ok(())
        } else {
            Err(self.err(
                key,
                format!("must be zero or positive (and finite), got {}", num(v)),
            ))
        }
    }

    pub(crate) fn range(
        &self,
        key: &str,
        v: Real,
        lo: Real,
        hi: Real,
        what: &str,
    ) -> Result<(), CaseError> {
        if v >= lo && v <= hi {
            Ok(())
        } else {
            Err(self.err(key, format!("must be {what}, got {}", num(v))))
        }
    }

    pub(crate) fn point(&self, key: &str, p: impl AsRef<[Real]>) -> Result<(), CaseError> {
        let p = p.as_ref();
        if p.iter().all(|c| c.is_finite()) {
            Ok(())
        } else {
            let parts: Vec<String> = p.iter().map(|x| x.to_string()).collect();
            let names = if p.len() == 3 { "[x, y, z]" } else { "[x, y]" };
            Err(self.err(
                key,
                format!("must be a finite point {names}, got [{}]", parts.join(", ")),
            ))
        }
    }

    /// The name of `what[i]` is valid ([`Check::name`]) and not that of an earlier one, whose
    /// names are `earlier`.
    pub(crate) fn unique_name<'n>(
        &self,
        what: &str,
        i: usize,
        name: &str,
        mut earlier: impl Iterator<Item = &'n str>,
    ) -> Result<(), CaseError> {
        let key = format!("{what}[{i}].name");
        self.name(&key, name)?;
        match earlier.position(|n| n == name) {
            Some(j) => Err(self.err(
                key,
                format!("duplicate {what} name `{name}` (also {what}[{j}])"),
            )),
            None => Ok(()),
        }
    }

    /// A name: [`MAX_NAME_CHARS`] at most, of ASCII letters, digits, `-`, `_` and `.`.
    pub(crate) fn name(&self, key: &str, name: &str) -> Result<(), CaseError> {
        let count = name.chars().count();
        if count > MAX_NAME_CHARS {
            return Err(self.err(
                key,
                format!(
                    "must be at most {MAX_NAME_CHARS} characters long, got {count} ({})",
                    shown(name)
                ),
            ));
        }
        let ok = !name.is_empty()
            && !name.starts_with('.')
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'));
        if ok {
            Ok(())
        } else {
            Err(self.err(
                key,
                format!(
                    "must be a non-empty name of ASCII letters, digits, `-`, `_` and `.` (not starting with `.`), got {name:?}"
                ),
            ))
        }
    }

    /// A free text of [`MAX_DESCRIPTION_BYTES`] at most.
    pub(crate) fn text(&self, key: &str, text: &str) -> Result<(), CaseError> {
        if text.len() > MAX_DESCRIPTION_BYTES {
            return Err(self.err(
                key,
                format!(
                    "must be at most {MAX_DESCRIPTION_BYTES} bytes long, got {} ({})",
                    text.len(),
                    shown(text)
                ),
            ));
        }
        Ok(())
    }
}

/// A text as quoted in a message: its first [`MAX_NAME_CHARS`] characters, then `…`.
pub(crate) fn shown(s: &str) -> String {
    let mut head: String = s.chars().take(MAX_NAME_CHARS).collect();
    if head.len() < s.len() {
        head.push('…');
    }
    format!("{head:?}")
}

/// A number as written in a message: Rust's shortest round-trip form, or scientific notation where
/// that would run to more than a dozen characters (`1e-300`, not three hundred zeros).
pub(crate) fn num(v: Real) -> String {
    let plain = format!("{v}");
    if plain.len() > 12 {
        format!("{v:e}")
    } else {
        plain
    }
}

/// A point as written in a message.
pub(crate) fn fmt_point(p: impl AsRef<[Real]>) -> String {
    let parts: Vec<String> = p.as_ref().iter().map(|&x| num(x)).collect();
    format!("[{}]", parts.join(", "))
}

/// Whether `p` lies in the closed box `lo`–`hi`.
pub(crate) fn inside(
    p: impl AsRef<[Real]>,
    lo: impl AsRef<[Real]>,
    hi: impl AsRef<[Real]>,
) -> bool {
    let (p, lo, hi) = (p.as_ref(), lo.as_ref(), hi.as_ref());
    (0..p.len().min(lo.len()).min(hi.len())).all(|i| p[i] >= lo[i] && p[i] <= hi[i])
}
