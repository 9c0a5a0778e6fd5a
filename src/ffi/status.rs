//! Status codes and the thread-local last-error message.

use crate::error::GkError;
use std::cell::RefCell;
use std::ffi::{c_char, CString};

/// Result of every grainkit C function. `GK_OK` is 0; every failure is non-zero and leaves a
/// message for `gk_last_error()`.
#[allow(non_camel_case_types)]
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum gk_status {
    /// Success.
    GK_OK = 0,
    /// A required pointer argument was NULL.
    GK_ERR_NULL = 1,
    /// An argument is out of range, non-finite, inconsistent or not valid UTF-8.
    GK_ERR_INVALID_ARGUMENT = 2,
    /// A file could not be opened, read, written or renamed.
    GK_ERR_IO = 3,
    /// A file is malformed or truncated.
    GK_ERR_PARSE = 4,
    /// The mesh lacks a required property (closed, manifold, oriented, non-empty).
    GK_ERR_INVALID_MESH = 5,
    /// Geometrically degenerate input (e.g. coplanar points for a 3D hull).
    GK_ERR_DEGENERATE = 6,
    /// A numerical method failed.
    GK_ERR_NUMERICAL = 7,
    /// The output buffer is too small; the required count was written.
    GK_ERR_BUFFER_TOO_SMALL = 8,
    /// Unsupported format or option.
    GK_ERR_UNSUPPORTED = 9,
    /// A bug: grainkit panicked. The handle arguments may be in an unspecified (but safe to
    /// free) state.
    GK_ERR_PANIC = 10,
    /// The caller's progress callback asked to stop.
    GK_ERR_CANCELLED = 11,
}

/// A failure at the boundary: a library error or an argument problem found by the FFI layer.
#[derive(Debug)]
pub enum FfiError {
    Null(&'static str),
    BufferTooSmall { needed: usize, capacity: usize },
    Gk(GkError),
}

impl From<GkError> for FfiError {
    fn from(e: GkError) -> Self {
        FfiError::Gk(e)
    }
}

impl FfiError {
    pub(crate) fn status(&self) -> gk_status {
        match self {
            FfiError::Null(_) => gk_status::GK_ERR_NULL,
            FfiError::BufferTooSmall { .. } => gk_status::GK_ERR_BUFFER_TOO_SMALL,
            FfiError::Gk(e) => match e {
                GkError::InvalidArgument(_) => gk_status::GK_ERR_INVALID_ARGUMENT,
                GkError::Io { .. } => gk_status::GK_ERR_IO,
                GkError::Parse { .. } => gk_status::GK_ERR_PARSE,
                GkError::InvalidMesh(_) => gk_status::GK_ERR_INVALID_MESH,
                GkError::Degenerate(_) => gk_status::GK_ERR_DEGENERATE,
                GkError::Numerical(_) => gk_status::GK_ERR_NUMERICAL,
                GkError::Unsupported(_) => gk_status::GK_ERR_UNSUPPORTED,
                GkError::Cancelled(_) => gk_status::GK_ERR_CANCELLED,
            },
        }
    }

    pub(crate) fn message(&self) -> String {
        match self {
            FfiError::Null(arg) => format!("argument '{arg}' is NULL"),
            FfiError::BufferTooSmall { needed, capacity } => {
                format!("buffer holds {capacity} elements but {needed} are needed")
            }
            FfiError::Gk(e) => e.to_string(),
        }
    }
}

pub(crate) fn invalid(msg: impl Into<String>) -> FfiError {
    FfiError::Gk(GkError::InvalidArgument(msg.into()))
}

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

/// Records `msg` as this thread's last error.
pub(crate) fn set_last_error(msg: &str) {
    let c = CString::new(msg.replace('\0', "?")).expect("no interior NUL");
    LAST_ERROR.with(|e| *e.borrow_mut() = c);
}

/// The message of the most recent failing grainkit call on the calling thread ("" if none).
/// The string is owned by grainkit and stays valid until the next failing call on this
/// thread; copy it to keep it. Successful calls do not clear it.
#[no_mangle]
pub extern "C" fn gk_last_error() -> *const c_char {
    LAST_ERROR.with(|e| e.borrow().as_ptr())
}

/// A static English name for a status code, e.g. "GK_ERR_PARSE" ("unknown status" for values
/// outside the enumeration). Never NULL; never freed.
#[no_mangle]
pub extern "C" fn gk_status_name(status: i32) -> *const c_char {
    let s: &'static [u8] = match status {
        0 => b"GK_OK\0",
        1 => b"GK_ERR_NULL\0",
        2 => b"GK_ERR_INVALID_ARGUMENT\0",
        3 => b"GK_ERR_IO\0",
        4 => b"GK_ERR_PARSE\0",
        5 => b"GK_ERR_INVALID_MESH\0",
        6 => b"GK_ERR_DEGENERATE\0",
        7 => b"GK_ERR_NUMERICAL\0",
        8 => b"GK_ERR_BUFFER_TOO_SMALL\0",
        9 => b"GK_ERR_UNSUPPORTED\0",
        10 => b"GK_ERR_PANIC\0",
        11 => b"GK_ERR_CANCELLED\0",
        _ => b"unknown status\0",
    };
    s.as_ptr() as *const c_char
}
