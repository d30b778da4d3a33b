//! C arguments as Rust values, checked: a NULL array with a non-zero count, a NULL string or out
//! pointer becomes an error naming the argument instead of undefined behaviour.

use crate::instance::{Failure, Result};
use std::ffi::{c_char, CStr};

/// A C array argument as a slice: null is allowed only for an empty array.
///
/// # Safety
/// A non-null `ptr` must point to `n` valid elements.
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(Failure::error(format!("{what} is NULL but {n} elements were announced")))
    } else {
        // SAFETY: non-null, and the caller promises n valid elements.
        Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// # Safety
/// As [`slice`], for writing.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T]> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(Failure::error(format!("{what} is NULL but {n} elements were announced")))
    } else {
        // SAFETY: non-null, and the caller promises n writable elements.
        Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

/// # Safety
/// A non-null `ptr` must be a NUL-terminated string.
pub unsafe fn string(ptr: *const c_char, what: &str) -> Result<String> {
    if ptr.is_null() {
        Err(Failure::error(format!("{what} is NULL")))
    } else {
        // SAFETY: non-null and NUL-terminated by the caller's contract.
        Ok(unsafe { CStr::from_ptr(ptr) }.to_string_lossy().into_owned())
    }
}

/// # Safety
/// `ptr` must be null or point to a writable `T`.
pub unsafe fn out<'a, T>(ptr: *mut T, what: &str) -> Result<&'a mut T> {
    // SAFETY: null is handled; otherwise the caller promises a writable T.
    unsafe { ptr.as_mut() }.ok_or_else(|| Failure::error(format!("{what} is NULL")))
}

/// Log categories passed to SetDebugLogging.
///
/// # Safety
/// `categories` must be null (with `n` = 0) or hold `n` strings.
pub unsafe fn categories(categories: *const *const c_char, n: usize) -> Result<Vec<String>> {
    // SAFETY: forwarded contract.
    unsafe { slice(categories, n, "categories")? }
        .iter()
        // SAFETY: each element is a string by the caller's contract.
        .map(|c| unsafe { string(*c, "a log category") })
        .collect()
}
