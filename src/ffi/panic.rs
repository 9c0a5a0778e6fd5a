//! The panic boundary and argument helpers shared by every entry point (after rustls-ffi's
//! `ffi_panic_boundary!`): a body returning `Result<(), FfiError>` runs under
//! `catch_unwind`; its error or panic becomes a status code plus the thread's last error.

use super::status::{gk_status, invalid, set_last_error, FfiError};
use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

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

/// `&*p`, or a NULL error naming the argument.
pub(crate) fn deref<'a, T>(p: *const T, name: &'static str) -> Result<&'a T, FfiError> {
    // SAFETY: the caller promises p is NULL or a valid pointer from grainkit / to a live object.
    unsafe { p.as_ref() }.ok_or(FfiError::Null(name))
}

/// Stores a new boxed handle made by `make` in `*out`; `*out` is NULL first, so a failure
/// leaves NULL there.
pub(crate) fn new_handle<T>(
    out: *mut *mut T,
    make: impl FnOnce() -> Result<T, FfiError>,
) -> gk_status {
    boundary(|| {
        let slot = deref_mut(out, "out")?;
        *slot = std::ptr::null_mut();
        *slot = Box::into_raw(Box::new(make()?));
        Ok(())
    })
}

/// Drops a handle made by [`new_handle`]; NULL is ignored.
pub(crate) fn free_handle<T>(p: *mut T) {
    if !p.is_null() {
        // SAFETY: p came from Box::into_raw in `new_handle` (the caller's promise) and is not
        // used again; dropping our types only frees memory, so nothing unwinds into C.
        drop(unsafe { Box::from_raw(p) });
    }
}

/// `Some(&*p)` for an optional argument, `None` when it is NULL.
pub(crate) fn optional<'a, T>(p: *const T) -> Option<&'a T> {
    // SAFETY: the caller promises p is NULL or points to a live object.
    unsafe { p.as_ref() }
}

/// `&mut *p`, or a NULL error naming the argument.
pub(crate) fn deref_mut<'a, T>(p: *mut T, name: &'static str) -> Result<&'a mut T, FfiError> {
    // SAFETY: as in `deref`, and the caller promises exclusive access.
    unsafe { p.as_mut() }.ok_or(FfiError::Null(name))
}

/// A slice over `len` elements at `p`; NULL is allowed only when `len` is 0.
pub(crate) fn slice<'a, T>(
    p: *const T,
    len: usize,
    name: &'static str,
) -> Result<&'a [T], FfiError> {
    if len == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(FfiError::Null(name));
    }
    if len > crate::limits::MAX_ARRAY_ELEMENTS {
        return Err(invalid(format!(
            "{name}: length {len} exceeds grainkit's limit of {} elements",
            crate::limits::MAX_ARRAY_ELEMENTS
        )));
    }
    // SAFETY: non-null, and the caller promises `len` readable elements.
    Ok(unsafe { std::slice::from_raw_parts(p, len) })
}

/// A mutable slice over `len` caller-allocated elements at `p`; NULL only when `len` is 0.
pub(crate) fn slice_mut<'a, T>(
    p: *mut T,
    len: usize,
    name: &'static str,
) -> Result<&'a mut [T], FfiError> {
    if len == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(FfiError::Null(name));
    }
    if len > crate::limits::MAX_ARRAY_ELEMENTS {
        return Err(invalid(format!(
            "{name}: length {len} exceeds grainkit's limit of {} elements",
            crate::limits::MAX_ARRAY_ELEMENTS
        )));
    }
    // SAFETY: non-null, and the caller promises `len` writable elements used by no one else.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, len) })
}

/// A file path from a NUL-terminated C string (bytes taken as-is on Unix).
pub(crate) fn path(p: *const c_char, name: &'static str) -> Result<PathBuf, FfiError> {
    if p.is_null() {
        return Err(FfiError::Null(name));
    }
    // SAFETY: non-null and the caller promises a NUL-terminated string.
    let bytes = unsafe { CStr::from_ptr(p) }.to_bytes();
    if bytes.is_empty() {
        return Err(invalid(format!("{name} is an empty path")));
    }
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        Ok(PathBuf::from(std::ffi::OsStr::from_bytes(bytes)))
    }
    #[cfg(not(unix))]
    {
        std::str::from_utf8(bytes)
            .map(PathBuf::from)
            .map_err(|_| invalid(format!("{name} is not UTF-8")))
    }
}

/// Writes `*out = value` if `out` is non-null, else a NULL error.
pub(crate) fn put<T>(out: *mut T, value: T, name: &'static str) -> Result<(), FfiError> {
    *deref_mut(out, name)? = value;
    Ok(())
}

/// The two-call pattern: always stores the needed element count in `*count`; copies `data`
/// into `buf` when `buf` is non-null and `capacity` suffices.
pub(crate) fn copy_out<T: Copy>(
    data: &[T],
    buf: *mut T,
    capacity: usize,
    count: *mut usize,
) -> Result<(), FfiError> {
    put(count, data.len(), "count")?;
    if buf.is_null() {
        return Ok(());
    }
    if capacity < data.len() {
        return Err(FfiError::BufferTooSmall {
            needed: data.len(),
            capacity,
        });
    }
    // SAFETY: buf is non-null with room for `capacity >= data.len()` elements (caller's promise).
    unsafe { std::ptr::copy_nonoverlapping(data.as_ptr(), buf, data.len()) };
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ffi::status::gk_last_error;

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

    #[test]
    fn two_call_pattern() {
        let data = [1.0, 2.0, 3.0];
        let mut n = 0usize;
        copy_out(&data, std::ptr::null_mut(), 0, &mut n).unwrap();
        assert_eq!(n, 3);
        let mut small = [0.0; 2];
        let e = copy_out(&data, small.as_mut_ptr(), 2, &mut n).unwrap_err();
        assert_eq!(e.status(), gk_status::GK_ERR_BUFFER_TOO_SMALL);
        let mut buf = [0.0; 3];
        copy_out(&data, buf.as_mut_ptr(), 3, &mut n).unwrap();
        assert_eq!(buf, data);
        assert!(copy_out(&data, buf.as_mut_ptr(), 3, std::ptr::null_mut()).is_err());
    }
}
