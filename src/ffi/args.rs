//! Argument helpers: the only place (with the `_free` functions' `boundary::free_handle`)
//! where the C ABI dereferences a pointer. Each is an `unsafe fn` whose obligations are the C
//! caller's, as the header documents them for each argument; each checks what it can (NULL,
//! lengths against [`crate::limits`]) and is called inside `boundary::boundary`.

// The pointer work itself: every unsafe operation in an explicit block with its SAFETY
// reason, even inside these `unsafe fn`s. (The entry points' files only call these helpers
// and may not write `unsafe {`, tests/ffi_boundary.rs; their `unsafe fn` bodies are the
// unsafe context that makes the calls, with the contracts the header states.)
#![deny(unsafe_op_in_unsafe_fn)]

use super::status::{invalid, FfiError};
use std::ffi::{c_char, CStr};
use std::path::PathBuf;

/// `&*p`, or a NULL error naming the argument.
/// # Safety
/// `p` is NULL or points to a live, properly aligned `T` that outlives `'a`.
pub(crate) unsafe fn deref<'a, T>(p: *const T, name: &'static str) -> Result<&'a T, FfiError> {
    // SAFETY: the caller promises p is NULL or a valid pointer from grainkit / to a live object.
    unsafe { p.as_ref() }.ok_or(FfiError::Null(name))
}

/// `Some(&*p)` for an optional argument, `None` when it is NULL.
/// # Safety
/// As [`deref`].
pub(crate) unsafe fn optional<'a, T>(p: *const T) -> Option<&'a T> {
    // SAFETY: the caller promises p is NULL or points to a live object.
    unsafe { p.as_ref() }
}

/// `&mut *p`, or a NULL error naming the argument.
/// # Safety
/// As [`deref`], and nothing else reads or writes `*p` during `'a`.
pub(crate) unsafe fn deref_mut<'a, T>(
    p: *mut T,
    name: &'static str,
) -> Result<&'a mut T, FfiError> {
    // SAFETY: as in `deref`, and the caller promises exclusive access.
    unsafe { p.as_mut() }.ok_or(FfiError::Null(name))
}

/// A non-empty array argument: non-null and within grainkit's element limit.
fn check_array(null: bool, len: usize, name: &'static str) -> Result<(), FfiError> {
    if null {
        return Err(FfiError::Null(name));
    }
    if len > crate::limits::MAX_ARRAY_ELEMENTS {
        return Err(invalid(format!(
            "{name}: length {len} exceeds grainkit's limit of {} elements",
            crate::limits::MAX_ARRAY_ELEMENTS
        )));
    }
    Ok(())
}

/// A slice over `len` elements at `p`; NULL is allowed only when `len` is 0.
/// # Safety
/// `p` is NULL or points to `len` live, initialised `T` that outlive `'a`.
pub(crate) unsafe fn slice<'a, T>(
    p: *const T,
    len: usize,
    name: &'static str,
) -> Result<&'a [T], FfiError> {
    if len == 0 {
        return Ok(&[]);
    }
    check_array(p.is_null(), len, name)?;
    // SAFETY: non-null, and the caller promises `len` readable elements.
    Ok(unsafe { std::slice::from_raw_parts(p, len) })
}

/// A mutable slice over `len` caller-allocated elements at `p`; NULL only when `len` is 0.
/// # Safety
/// `p` is NULL or points to `len` writable `T`, used by no one else during `'a`.
pub(crate) unsafe fn slice_mut<'a, T>(
    p: *mut T,
    len: usize,
    name: &'static str,
) -> Result<&'a mut [T], FfiError> {
    if len == 0 {
        return Ok(&mut []);
    }
    check_array(p.is_null(), len, name)?;
    // SAFETY: non-null, and the caller promises `len` writable elements used by no one else.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, len) })
}

/// A file path from a NUL-terminated C string (bytes taken as-is on Unix).
/// # Safety
/// `p` is NULL or points to a NUL-terminated string.
pub(crate) unsafe fn path(p: *const c_char, name: &'static str) -> Result<PathBuf, FfiError> {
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
/// # Safety
/// `out` is NULL or points to a writable `T`.
pub(crate) unsafe fn put<T>(out: *mut T, value: T, name: &'static str) -> Result<(), FfiError> {
    // SAFETY: `out` is NULL (an error) or writable, this function's own contract.
    *unsafe { deref_mut(out, name) }? = value;
    Ok(())
}

/// The two-call pattern: always stores the needed element count in `*count`; copies `data`
/// into `buf` when `buf` is non-null and `capacity` suffices.
/// `Some` writable slice of `len` elements at `p`, `None` when `p` is NULL (an optional
/// output array).
///
/// # Safety
/// As [`slice_mut`].
pub(crate) unsafe fn optional_slice_mut<'a, T>(
    p: *mut T,
    len: usize,
    name: &'static str,
) -> Result<Option<&'a mut [T]>, FfiError> {
    if p.is_null() {
        Ok(None)
    } else {
        // SAFETY: as this function's contract (`p` non-null here).
        unsafe { slice_mut(p, len, name) }.map(Some)
    }
}

/// A C callback and the caller's `user` pointer: `call` runs it with an argument and says
/// whether it asked to stop (a non-zero return).
pub(crate) struct Callback<T> {
    f: Option<unsafe extern "C" fn(*const T, *mut std::ffi::c_void) -> i32>,
    user: *mut std::ffi::c_void,
}

impl<T> Callback<T> {
    /// # Safety
    /// `f` is NULL or a live function of this signature that neither unwinds nor keeps its
    /// argument past the call, for as long as the `Callback` is used; `user` is whatever the
    /// caller gave for it.
    pub(crate) unsafe fn new(
        f: Option<unsafe extern "C" fn(*const T, *mut std::ffi::c_void) -> i32>,
        user: *mut std::ffi::c_void,
    ) -> Self {
        Callback { f, user }
    }

    /// Calls the callback (none: false).
    pub(crate) fn call(&self, arg: &T) -> bool {
        match self.f {
            // SAFETY: `new`'s caller promised a valid callback; `arg` lives for the call.
            Some(f) => unsafe { f(arg, self.user) != 0 },
            None => false,
        }
    }

    pub(crate) fn is_set(&self) -> bool {
        self.f.is_some()
    }
}

/// Writes `*out = value` when `out` is non-null (an optional output).
///
/// # Safety
/// As [`put`].
pub(crate) unsafe fn put_optional<T>(out: *mut T, value: T) {
    // SAFETY: non-null, and the caller promises a writable T.
    if let Some(slot) = unsafe { out.as_mut() } {
        *slot = value;
    }
}

/// # Safety
/// `count` is NULL or points to a writable `usize`; `buf` is NULL or points to `capacity`
/// writable `T`.
pub(crate) unsafe fn copy_out<T: Copy>(
    data: &[T],
    buf: *mut T,
    capacity: usize,
    count: *mut usize,
) -> Result<(), FfiError> {
    // SAFETY: `count` is NULL (an error) or writable, this function's contract.
    unsafe { put(count, data.len(), "count") }?;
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
    use crate::ffi::status::gk_status;

    #[test]
    fn two_call_pattern() {
        let data = [1.0, 2.0, 3.0];
        let mut n = 0usize;
        // SAFETY (all calls): the pointers are to live local buffers of the stated sizes.
        unsafe { copy_out(&data, std::ptr::null_mut(), 0, &mut n) }.unwrap();
        assert_eq!(n, 3);
        let mut small = [0.0; 2];
        let e = unsafe { copy_out(&data, small.as_mut_ptr(), 2, &mut n) }.unwrap_err();
        assert_eq!(e.status(), gk_status::GK_ERR_BUFFER_TOO_SMALL);
        let mut buf = [0.0; 3];
        unsafe { copy_out(&data, buf.as_mut_ptr(), 3, &mut n) }.unwrap();
        assert_eq!(buf, data);
        assert!(unsafe { copy_out(&data, buf.as_mut_ptr(), 3, std::ptr::null_mut()) }.is_err());
    }
}
