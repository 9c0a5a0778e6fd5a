//! The panic boundary every entry point runs in (after rustls-ffi's
//! `ffi_panic_boundary!`): a body returning `Result<(), FfiError>` runs under
//! `catch_unwind`; its error or panic becomes a status code plus the thread's last error.
//! Handles are made and freed here too.

// The pointer work itself: every unsafe operation in an explicit block with its SAFETY
// reason, even inside these `unsafe fn`s. (The entry points' files only call these helpers
// and may not write `unsafe {`, tests/ffi_boundary.rs; their `unsafe fn` bodies are the
// unsafe context that makes the calls, with the contracts the header states.)
#![deny(unsafe_op_in_unsafe_fn)]

use super::args::deref_mut;
use super::status::{gk_status, set_last_error, FfiError};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Runs `body`, converting errors and panics into a status and the last-error message.
pub(crate) fn boundary(body: impl FnOnce() -> Result<(), FfiError>) -> gk_status {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => gk_status::GK_OK,
        Ok(Err(e)) => {
            set_last_error(&e.message());
            e.status()
        }
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            set_last_error(&format!("internal error (panic): {what}"));
            gk_status::GK_ERR_PANIC
        }
    }
}

/// Stores a new boxed handle made by `make` in `*out`; `*out` is NULL first, so a failure
/// leaves NULL there.
///
/// # Safety
/// `out` is NULL or points to a writable `*mut T` (the C caller's promise).
pub(crate) unsafe fn new_handle<T>(
    out: *mut *mut T,
    make: impl FnOnce() -> Result<T, FfiError>,
) -> gk_status {
    boundary(|| {
        // SAFETY: `out` is NULL (an error) or writable, this function's contract.
        let slot = unsafe { deref_mut(out, "out") }?;
        *slot = std::ptr::null_mut();
        *slot = Box::into_raw(Box::new(make()?));
        Ok(())
    })
}

/// Stores `value` as a new boxed handle in `*out` (a handle an entry point makes besides its
/// main output).
///
/// # Safety
/// `out` is NULL or points to a writable `*mut T`.
pub(crate) unsafe fn store_handle<T>(out: *mut *mut T, value: T) -> Result<(), FfiError> {
    // SAFETY: `out` is NULL (an error) or writable, this function's contract.
    *unsafe { deref_mut(out, "out") }? = Box::into_raw(Box::new(value));
    Ok(())
}

/// Drops a handle made by [`new_handle`]; NULL is ignored.
///
/// # Safety
/// `p` is NULL or came from [`new_handle`] and is not used again (the C caller's promise).
pub(crate) unsafe fn free_handle<T>(p: *mut T) {
    if !p.is_null() {
        // SAFETY: p came from Box::into_raw in `new_handle` (the caller's promise) and is not
        // used again; dropping our types only frees memory, so nothing unwinds into C.
        drop(unsafe { Box::from_raw(p) });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ffi::status::gk_last_error;
    use std::ffi::CStr;

    fn last_error() -> String {
        unsafe { CStr::from_ptr(gk_last_error()) }
            .to_string_lossy()
            .into_owned()
    }

    #[test]
    fn panic_becomes_status() {
        let prev = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        let s = boundary(|| panic!("boom {}", 42));
        std::panic::set_hook(prev);
        assert_eq!(s, gk_status::GK_ERR_PANIC);
        assert_eq!(last_error(), "internal error (panic): boom 42");
    }

    #[test]
    fn errors_set_message_and_success_keeps_it() {
        assert_eq!(
            boundary(|| Err(FfiError::Null("mesh"))),
            gk_status::GK_ERR_NULL
        );
        assert_eq!(last_error(), "argument 'mesh' is NULL");
        assert_eq!(boundary(|| Ok(())), gk_status::GK_OK);
        assert_eq!(last_error(), "argument 'mesh' is NULL");
    }
}
