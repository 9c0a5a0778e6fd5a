//! Library and ABI versions.

use std::ffi::c_char;

/// ABI version of this header; bumped on any incompatible change of the C interface.
pub const GK_ABI_VERSION: u32 = 2;

/// The library version, e.g. "0.1.0". Static; never freed.
#[no_mangle]
pub extern "C" fn gk_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr() as *const c_char
}

/// The ABI version the library was built with; compare with `GK_ABI_VERSION` from the header.
#[no_mangle]
pub extern "C" fn gk_abi_version() -> u32 {
    GK_ABI_VERSION
}
