//! The instance behind a C handle (`fmi2Component`, `fmi3Instance`): the core's
//! `Box<Instance<M>>` made into a pointer at instantiation, borrowed by every call, freed once.

use super::call::{call, Function};
use crate::core::instance::Instance;
use crate::model::FmuModel;
use std::ffi::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The handle an instantiate function returns.
pub(crate) fn into_handle<M: FmuModel>(inst: Box<Instance<M>>) -> *mut c_void {
    Box::into_raw(inst) as *mut c_void
}

/// The instance behind a handle.
///
/// # Safety
/// `c` must be non-NULL and, as both standards require, a handle an instantiate function of
/// this library returned for `M` and that is not yet freed; the importer calls one instance from
/// one thread at a time, so the reference is the only one.
pub(crate) unsafe fn instance<'a, M: FmuModel>(c: *mut c_void) -> &'a mut Instance<M> {
    // SAFETY: by this function's contract, c is a live `Box<Instance<M>>` made by
    // `into_handle`, and nothing else refers to it during the call.
    unsafe { &mut *(c as *mut Instance<M>) }
}

/// fmi2FreeInstance / fmi3FreeInstance: frees the instance if the state machine allows `f` now
/// (it refuses, logging why, otherwise).
///
/// # Safety
/// `c` must be NULL or a live handle of this library for `M`; the importer must not use it
/// after a call that freed it.
pub(crate) unsafe fn free<F: Function, M: FmuModel>(c: *mut c_void, f: F) {
    if c.is_null() {
        return;
    }
    let mut legal = false;
    call::<F, M>(c, f, |_| {
        legal = true;
        Ok(())
    });
    if legal {
        // SAFETY: c came from `into_handle` and is freed exactly once: the importer must not use
        // it afterwards.
        let inst = unsafe { Box::from_raw(c as *mut Instance<M>) };
        // Dropping only frees memory; a panic here would be a bug in a Drop impl of the model.
        let _ = catch_unwind(AssertUnwindSafe(move || drop(inst)));
    }
}
