//! The crate's error type. Every fallible function returns [`Result`]; the C ABI maps each
//! variant to one `gk_status` code (see `ffi::status`).

use std::fmt;
use std::path::{Path, PathBuf};

/// What went wrong, with a message meant for a person.
#[derive(Debug)]
pub enum GkError {
    /// An argument is out of range, empty, non-finite or otherwise unusable.
    InvalidArgument(String),
    /// The operating system refused a file operation.
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A file's content is malformed: `line` is 1-based where known (0 for binary data).
    Parse {
        path: PathBuf,
        line: usize,
        message: String,
    },
    /// The mesh lacks a property the computation needs (closed, manifold, oriented...).
    InvalidMesh(String),
    /// The input is geometrically degenerate for this computation (e.g. coplanar points).
    Degenerate(String),
    /// A numerical method failed (no convergence, internal inconsistency).
    Numerical(String),
    /// The file format or option is not supported.
    Unsupported(String),
    /// The caller stopped the computation (an observer's or a progress callback's request).
    Cancelled(String),
}

/// Short for `std::result::Result<T, GkError>`.
pub type Result<T> = std::result::Result<T, GkError>;

impl GkError {
    pub(crate) fn io(path: &Path, source: std::io::Error) -> Self {
        GkError::Io {
            path: path.to_path_buf(),
            source,
        }
    }

    pub(crate) fn parse(path: &Path, line: usize, message: impl Into<String>) -> Self {
        GkError::Parse {
            path: path.to_path_buf(),
            line,
            message: message.into(),
        }
    }
}

impl fmt::Display for GkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GkError::InvalidArgument(m) => write!(f, "invalid argument: {m}"),
            GkError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            GkError::Parse {
                path,
                line,
                message,
            } => {
                if *line > 0 {
                    write!(f, "{}:{line}: {message}", path.display())
                } else {
                    write!(f, "{}: {message}", path.display())
                }
            }
            GkError::InvalidMesh(m) => write!(f, "invalid mesh: {m}"),
            GkError::Degenerate(m) => write!(f, "degenerate input: {m}"),
            GkError::Numerical(m) => write!(f, "numerical failure: {m}"),
            GkError::Unsupported(m) => write!(f, "unsupported: {m}"),
            GkError::Cancelled(m) => write!(f, "cancelled: {m}"),
        }
    }
}

impl std::error::Error for GkError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            GkError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}
