//! Small helpers shared by the writers: atomic whole-file writes (temporary file in the same
//! directory, then rename), creating series files, and quoting for CSV and XML.

use crate::error::IoError;
use std::borrow::Cow;
use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// Size of the write buffer of every output file \[bytes\].
pub(crate) const BUFFER: usize = 1 << 16;

/// The temporary sibling of `path`: `DIR/.NAME.PID.tmp`.
fn temporary(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// Writes `path` as a whole: `fill` writes into a temporary file in the same directory, which then
/// replaces `path` by a rename, so `path` is never seen half-written. On failure the temporary file
/// is removed and the error names `path`.
pub(crate) fn write_atomically(
    path: &Path,
    fill: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
) -> Result<(), IoError> {
    write_atomically_with(path, |w| {
        fill(w).map_err(|e| IoError::new("write", path, e))
    })
}

/// Like [`write_atomically`] for a `fill` with its own error type (which must hold an [`IoError`]).
pub(crate) fn write_atomically_with<E: From<IoError>>(
    path: &Path,
    fill: impl FnOnce(&mut BufWriter<File>) -> Result<(), E>,
) -> Result<(), E> {
    let tmp = temporary(path);
    let file = File::create(&tmp).map_err(|e| IoError::new("write", path, e))?;
    let mut w = BufWriter::with_capacity(BUFFER, file);
    let filled = fill(&mut w);
    let flushed = w.flush();
    drop(w);
    let result = filled.and_then(|()| flushed.map_err(|e| IoError::new("write", path, e).into()));
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
        return result;
    }
    fs::rename(&tmp, path).map_err(|e| {
        let _ = fs::remove_file(&tmp);
        IoError::new(format_args!("rename {} to", tmp.display()), path, e).into()
    })
}

/// Writes `bytes` to `path` as a whole (temporary sibling, then rename).
pub fn write_file_atomically(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    write_atomically(path, |w| w.write_all(bytes))
}

/// Removes the temporary files [`write_file_atomically`] and the other whole-file writers leave in
/// `dir` when the process dies mid-write (`.NAME.PID.tmp`); returns how many.
pub fn remove_stale_temporaries(dir: &Path) -> usize {
    let Ok(list) = fs::read_dir(dir) else {
        return 0;
    };
    let mut removed = 0;
    for e in list.flatten() {
        let name = e.file_name();
        let Some(name) = name.to_str() else { continue };
        let stale = name
            .strip_prefix('.')
            .and_then(|n| n.strip_suffix(".tmp"))
            .and_then(|n| n.rsplit_once('.'))
            .is_some_and(|(file, pid)| {
                !file.is_empty() && !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit())
            });
        if stale && e.file_type().is_ok_and(|t| t.is_file()) && fs::remove_file(e.path()).is_ok() {
            removed += 1;
        }
    }
    removed
}

/// An error of resuming `path`: its content is not what the checkpoint says.
pub(crate) fn resume_error(path: &Path, what: String) -> IoError {
    IoError::new(
        "resume",
        path,
        io::Error::new(io::ErrorKind::InvalidData, what),
    )
}

/// Opens the series file `path` of a resumed run for reading and writing, checking that it still
/// holds at least the `len` bytes it had at the checkpoint.
pub(crate) fn open_to_resume(path: &Path, len: u64) -> Result<File, IoError> {
    let file = OpenOptions::new()
        .read(true)
        .write(true)
        .open(path)
        .map_err(|e| IoError::new("open", path, e))?;
    let have = file
        .metadata()
        .map_err(|e| IoError::new("open", path, e))?
        .len();
    if have < len {
        return Err(resume_error(
            path,
            format!(
                "it has {have} bytes, fewer than the {len} it had at the checkpoint (changed or lost since)"
            ),
        ));
    }
    Ok(file)
}

/// Cuts `file` (at `path`) back to its first `len` bytes and returns a writer appending there.
pub(crate) fn append_at(file: File, path: &Path, len: u64) -> Result<BufWriter<File>, IoError> {
    file.set_len(len)
        .map_err(|e| IoError::new("truncate", path, e))?;
    let mut w = BufWriter::with_capacity(BUFFER, file);
    w.seek(SeekFrom::Start(len))
        .map_err(|e| IoError::new("seek in", path, e))?;
    Ok(w)
}

/// Creates (truncates) `path` for writing.
pub(crate) fn create(path: &Path) -> Result<BufWriter<File>, IoError> {
    let file = File::create(path).map_err(|e| IoError::new("create", path, e))?;
    Ok(BufWriter::with_capacity(BUFFER, file))
}

/// Creates directory `path` and its parents.
pub(crate) fn create_dir(path: &Path) -> Result<(), IoError> {
    fs::create_dir_all(path).map_err(|e| IoError::new("create directory", path, e))
}

/// A CSV field: quoted (RFC 4180) when it holds a comma, a quote or a line break.
pub(crate) fn csv_field(s: &str) -> Cow<'_, str> {
    if s.contains([',', '"', '\n', '\r']) {
        Cow::Owned(format!("\"{}\"", s.replace('"', "\"\"")))
    } else {
        Cow::Borrowed(s)
    }
}

/// Text escaped for an XML attribute value or element content.
pub(crate) fn xml_escape(s: &str) -> Cow<'_, str> {
    if !s.contains(['&', '<', '>', '"', '\'']) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    Cow::Owned(out)
}

/// An empty directory `airwater-io-PID-name` under the system's temporary directory (unit tests).
#[cfg(test)]
pub(crate) fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("airwater-io-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting() {
        assert_eq!(csv_field("water"), "water");
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(xml_escape("a<b & 'c'"), "a&lt;b &amp; &apos;c&apos;");
        assert_eq!(xml_escape("plain"), "plain");
    }
}
