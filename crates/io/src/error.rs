//! The errors of the outputs: [`IoError`], an I/O failure that names the operation and the path, e.g.
//! `cannot create /x/y/diagnostics.csv: Permission denied (os error 13)`; [`PictureError`], for
//! pictures and plots, which also covers reading a run back.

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

/// Pictures and plots could not be made: an input of a run could not be read or made sense of, or a
/// picture could not be encoded or written. Every message names the file.
#[derive(Debug, thiserror::Error)]
pub enum PictureError {
    /// A file could not be read or written.
    #[error(transparent)]
    Io(#[from] IoError),
    /// An input file is not what it should be (`what` says where and why).
    #[error("{}: {what}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        what: String,
    },
    /// A run directory holds nothing to draw, or a request does not fit the run.
    #[error("{}: {what}", path.display())]
    Missing {
        /// The directory or file.
        path: PathBuf,
        /// What is missing.
        what: String,
    },
    /// A picture could not be drawn or encoded.
    #[error("cannot draw {}: {what}", path.display())]
    Draw {
        /// The picture being made.
        path: PathBuf,
        /// Why.
        what: String,
    },
}

impl PictureError {
    /// An input file that is not what it should be.
    pub fn format(path: &Path, what: impl fmt::Display) -> Self {
        Self::Format {
            path: path.to_path_buf(),
            what: what.to_string(),
        }
    }

    /// Something to draw that is not there.
    pub fn missing(path: &Path, what: impl fmt::Display) -> Self {
        Self::Missing {
            path: path.to_path_buf(),
            what: what.to_string(),
        }
    }

    /// A picture that could not be drawn or encoded.
    pub fn draw(path: &Path, what: impl fmt::Display) -> Self {
        Self::Draw {
            path: path.to_path_buf(),
            what: what.to_string(),
        }
    }

    /// Whether the error lies in the input (a missing or malformed file of the run, a request that
    /// does not fit it) rather than in writing the pictures. The command line exits 2 for these.
    pub fn is_bad_input(&self) -> bool {
        match self {
            Self::Format { .. } | Self::Missing { .. } => true,
            Self::Io(e) => e.op == "read" || e.op == "open",
            Self::Draw { .. } => false,
        }
    }
}
