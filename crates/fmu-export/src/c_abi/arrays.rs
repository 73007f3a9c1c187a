//! The one reader of the importer's raw pointers, for both FMI versions: arrays made into slices
//! or read one element at a time where a length cannot be trusted up front ([`CArray`]), single
//! output values and strings, each with NULL and length checks naming the argument.

use crate::core::status::{error, FmiResult};
use std::ffi::{c_char, CStr};

/// The longest array an importer can mean: more elements than 32-bit value references can
/// address is a wrong length, refused before anything is read.
pub(crate) const MAX_ARRAY: usize = u32::MAX as usize;

pub(crate) fn checked_len<T>(n: usize, what: &str) -> FmiResult {
    if n > MAX_ARRAY || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(error(format!("{what}: length {n} is impossibly large")));
    }
    Ok(())
}

/// A C array read or written one element at a time, so that a length larger than the array
/// is caught at the first bad element instead of being trusted up front.
pub(crate) struct CArray<T> {
    p: *mut T,
    n: usize,
}

impl<T: Copy> CArray<T> {
    /// # Safety
    /// `p` must be NULL or point to `n` elements of `T`, as the FMI function's contract says.
    pub(crate) unsafe fn new(p: *const T, n: usize, what: &str) -> FmiResult<CArray<T>> {
        if n > 0 && p.is_null() {
            return Err(error(format!("{what} is NULL, but its length is {n}")));
        }
        checked_len::<T>(n, what)?;
        Ok(CArray { p: p as *mut T, n })
    }

    pub(crate) fn at(&self, k: usize) -> T {
        assert!(k < self.n, "CArray index {k} out of 0..{}", self.n);
        // SAFETY: k < n and, by the contract of `new`, the array has n readable elements.
        unsafe { self.p.add(k).read() }
    }

    pub(crate) fn put(&self, k: usize, x: T) {
        assert!(k < self.n, "CArray index {k} out of 0..{}", self.n);
        // SAFETY: k < n; output arrays are writable for n elements (contract of `new`).
        unsafe { self.p.add(k).write(x) }
    }
}

/// An input array of `n` elements; NULL is only allowed for `n == 0`.
///
/// # Safety
/// `p` must be NULL or point to `n` readable, initialised `T` that outlive `'a`.
pub(crate) unsafe fn input<'a, T>(p: *const T, n: usize, what: &str) -> FmiResult<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(error(format!("{what} is NULL, but its length is {n}")));
    }
    checked_len::<T>(n, what)?;
    // SAFETY: non-NULL and, by this function's contract, valid for n elements.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// An output array of `n` elements; NULL is only allowed for `n == 0`.
///
/// # Safety
/// `p` must be NULL or point to `n` writable `T` that outlive `'a` and nothing else aliases.
pub(crate) unsafe fn output<'a, T>(p: *mut T, n: usize, what: &str) -> FmiResult<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(error(format!("{what} is NULL, but its length is {n}")));
    }
    checked_len::<T>(n, what)?;
    // SAFETY: non-NULL and, by this function's contract, valid and unaliased for n elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// One output value.
///
/// # Safety
/// `p` must be NULL or point to a writable `T`.
pub(crate) unsafe fn out_ref<'a, T>(p: *mut T, what: &str) -> FmiResult<&'a mut T> {
    if p.is_null() {
        return Err(error(format!("{what} is NULL")));
    }
    // SAFETY: non-NULL and valid by this function's contract.
    Ok(unsafe { &mut *p })
}

/// A C string argument as UTF-8.
///
/// # Safety
/// `p` must be NULL or a NUL-terminated string.
pub(crate) unsafe fn c_str<'a>(p: *const c_char, what: &str) -> FmiResult<&'a str> {
    if p.is_null() {
        return Err(error(format!("{what} is NULL")));
    }
    // SAFETY: non-NULL and NUL-terminated by this function's contract.
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| error(format!("{what} is not valid UTF-8")))
}
