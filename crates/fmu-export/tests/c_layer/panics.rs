//! A panic in a model's equations: the call answers fmi2Fatal with a message naming the function
//! and the panic, nothing unwinds into C, and the instance afterwards refuses everything but
//! fmi2FreeInstance (FMI 2.0 section 2.1.3; docs/FMI.md).

use crate::boom::{Boom, DER_X, U, X};
use crate::harness::CInstance;
use fmu_export::tooling::fmi2::entry;
use fmu_export::tooling::fmi2::ffi::*;
use std::ptr::null_mut;

const OK: fmi2Status = fmi2Status::fmi2OK;
const ERROR: fmi2Status = fmi2Status::fmi2Error;
const FATAL: fmi2Status = fmi2Status::fmi2Fatal;

/// Asserts the one fmi2Fatal message, then that every call but the version queries and
/// fmi2FreeInstance is refused, the instance staying in Fatal (so fmi2Reset cannot revive it).
fn assert_fatal(inst: &CInstance<Boom>, function: &str) {
    let logs = inst.logs();
    let fatal: Vec<_> = logs.iter().filter(|l| l.status == FATAL).collect();
    assert_eq!(fatal.len(), 1, "{logs:?}");
    assert_eq!(fatal[0].category, "logStatusFatal");
    for part in [function, "panic", "boom: u = 1000 is above 100"] {
        assert!(
            fatal[0].message.contains(part),
            "{:?} lacks {part:?}",
            fatal[0].message
        );
    }
    let mut s: fmi2FMUstate = null_mut();
    let refused = [
        ("fmi2GetReal", inst.get_reals(&[X]).0),
        ("fmi2SetReal", inst.set_reals(&[U], &[0.0])),
        ("fmi2Reset", inst.reset()),
        ("fmi2Terminate", inst.terminate()),
        ("fmi2GetFMUstate", inst.get_state(&mut s)),
        ("fmi2SetFMUstate", inst.set_state(null_mut())),
        ("fmi2DoStep", inst.do_step(0.0, 0.1)),
        ("fmi2GetDerivatives", inst.get_derivatives(1).0),
        ("fmi2Reset", inst.reset()),
        // SAFETY: a live instance; no categories.
        ("fmi2SetDebugLogging", unsafe {
            entry::set_debug_logging::<Boom>(inst.raw(), fmi2True, 0, std::ptr::null())
        }),
    ];
    for (f, st) in refused {
        assert_eq!(st, ERROR, "{f} in Fatal");
    }
    assert!(s.is_null());
    // One error message per refused call, each naming its function and the state.
    let logs = inst.logs();
    assert_eq!(logs.len(), refused.len(), "{logs:?}");
    for (l, (f, _)) in logs.iter().zip(refused) {
        assert_eq!(l.status, ERROR);
        assert!(
            l.message.starts_with(f) && l.message.contains("state Fatal"),
            "{l:?}"
        );
    }
    let v = entry::get_version::<Boom>();
    // SAFETY: a static NUL-terminated string.
    assert_eq!(unsafe { std::ffi::CStr::from_ptr(v) }, c"2.0");
    // Dropping `inst` frees it: legal in Fatal.
}

#[test]
fn a_panic_in_model_exchange_equations_is_fatal_and_final() {
    let inst = CInstance::<Boom>::me();
    inst.init(0.0);
    assert_eq!(inst.enter_continuous_time_mode(), OK);
    assert_eq!(inst.get_derivatives(1), (OK, vec![-1.0]));
    assert_eq!(
        inst.set_reals(&[U], &[1000.0]),
        OK,
        "setting only stores the value"
    );
    assert_eq!(inst.get_derivatives(1).0, FATAL);
    assert_fatal(&inst, "fmi2GetDerivatives");
}

#[test]
fn a_panic_in_a_co_simulation_step_is_fatal_and_final() {
    let inst = CInstance::<Boom>::cs();
    inst.init(0.0);
    assert_eq!(inst.do_step(0.0, 0.1), OK, "{:?}", inst.logs());
    assert_eq!(inst.set_reals(&[U], &[1000.0]), OK);
    assert_eq!(inst.do_step(0.1, 0.1), FATAL);
    assert_fatal(&inst, "fmi2DoStep");
}

#[test]
fn a_panic_in_initialization_is_fatal_and_final() {
    let inst = CInstance::<Boom>::cs();
    assert_eq!(inst.set_reals(&[U], &[1000.0]), OK);
    assert_eq!(inst.setup(0.0, None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), FATAL);
    assert_fatal(&inst, "fmi2ExitInitializationMode");
}

#[test]
fn a_panic_while_previewing_initialization_is_fatal_too() {
    let inst = CInstance::<Boom>::me();
    assert_eq!(inst.setup(0.0, None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.set_reals(&[U], &[1000.0]), OK);
    // A getter in Initialization Mode computes what initialization would give.
    assert_eq!(inst.get_reals(&[DER_X]).0, FATAL);
    assert_fatal(&inst, "fmi2GetReal");
}
