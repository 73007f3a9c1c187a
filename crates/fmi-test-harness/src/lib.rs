//! What every C-ABI test of this workspace needs to see what an FMU logged: a sink per instance
//! and the logger that writes into it, for FMI 2.0 ([`LogSink2`], [`callbacks2`]) and FMI 3.0
//! ([`LogSink3`], [`logger3`]). Used by fmu-export's in-process layer tests and by the tests of
//! the packaged FMUs; the fuzzer keeps its own on purpose (it must not share the tests' mistakes).
//!
//! Both loggers are called from the FMU's C-ABI code, so they never panic: a poisoned lock is
//! taken over, a NULL environment is ignored.

mod fmi2;
mod fmi3;

pub use fmi2::{callbacks2, LogLine2, LogSink2};
pub use fmi3::{logger3, LogLine3, LogSink3};

use std::ffi::{c_char, CStr};
use std::sync::{Mutex, MutexGuard};

/// The text of a C string the FMU passed, `<NULL>` for NULL.
fn text(p: *const c_char) -> String {
    if p.is_null() {
        return "<NULL>".into();
    }
    // SAFETY: the FMU passes NUL-terminated strings that live for the call.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// The lines of a sink, whether or not a test thread panicked while holding them.
fn lines<T>(m: &Mutex<Vec<T>>) -> MutexGuard<'_, Vec<T>> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}
