//! The error of every output: an I/O failure that names the operation and the path, e.g.
//! `cannot create /x/y/diagnostics.csv: Permission denied (os error 13)`.

use std::fmt;
use std::io;
use std::path::{Path, PathBuf};

/// An output could not be written.
///
/// The message always names the operation and the path it failed on, then the system's reason.
#[derive(Debug, thiserror::Error)]
#[error("cannot {op} {}: {source}", path.display())]
pub struct IoError {
    /// What was being done ("create", "write", "create directory", ...).
    pub op: String,
    /// The file or directory it was done to.
    pub path: PathBuf,
    /// The underlying error.
    #[source]
    pub source: io::Error,
}

impl IoError {
    /// An error of operation `op` on `path`.
    pub fn new(op: impl fmt::Display, path: &Path, source: io::Error) -> Self {
        Self {
            op: op.to_string(),
            path: path.to_path_buf(),
            source,
        }
    }

    /// The kind of the underlying I/O error.
    pub fn kind(&self) -> io::ErrorKind {
        self.source.kind()
    }
}
