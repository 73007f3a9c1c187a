//! The one guard every C function of both versions goes through: NULL instance, the version's
//! state-machine check, the answer turned into the version's status with a log line naming the
//! function and the state change the standard asks for, and no panic escaping into C (Fatal
//! instead). Generic over the backend's function enum ([`Function`]: `fmi2::fsm::Func`,
//! `fmi3::fsm::Fmi3Func`), which says its name, its status type and its state-machine rule.

use super::handle::instance;
use crate::core::instance::Instance;
use crate::core::logging::Category;
use crate::core::status::{error, FmiResult, Refusal, Status};
use crate::model::FmuModel;
use std::any::Any;
use std::ffi::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// A function of one FMI version's C API, as the guard needs to know it.
pub(crate) trait Function: Copy {
    /// The version's status type.
    type Status: From<Status>;

    /// The C name, e.g. "fmi2DoStep".
    fn c_name(self) -> &'static str;

    /// `Ok` if the version's state machine allows this function on `inst` now; otherwise the
    /// refusal, which names the function and the state.
    fn check_call<M: FmuModel>(self, inst: &Instance<M>) -> FmiResult;
}

fn panic_text(p: &(dyn Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

/// Run `body` on the instance behind `c` after the state-machine check, turning its answer
/// into a status (with log line and state change) and a panic into Fatal.
#[inline]
pub(crate) fn call<F: Function, M: FmuModel>(
    c: *mut c_void,
    f: F,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> F::Status {
    if c.is_null() {
        return Status::Error.into();
    }
    // SAFETY: a non-NULL handle is, by the standard, one an instantiate function of this library
    // returned and not yet freed, used from one thread at a time.
    let inst = unsafe { instance::<M>(c) };
    inst.logger.log(Status::Ok, Category::Calls, f.c_name());
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        f.check_call(inst)?;
        body(inst)
    }));
    match outcome {
        Ok(Ok(())) => Status::Ok.into(),
        Ok(Err(reply)) => finish(inst, f, reply),
        Err(p) => {
            let reply = Refusal {
                status: Status::Fatal,
                message: format!(
                    "{}: internal error (panic): {}",
                    f.c_name(),
                    panic_text(&*p)
                ),
            };
            // Logging itself must not unwind into C either.
            catch_unwind(AssertUnwindSafe(|| finish(inst, f, reply)))
                .unwrap_or_else(|_| Status::Fatal.into())
        }
    }
}

/// Answer Error for a function this layer does not serve, in any state: the message names the
/// function and why (`why`), which says more than a state-machine refusal would.
pub(crate) fn refuse<F: Function, M: FmuModel>(c: *mut c_void, f: F, why: &str) -> F::Status {
    if c.is_null() {
        return Status::Error.into();
    }
    // SAFETY: as in `call`: a live instance of this library, used from one thread at a time.
    let inst = unsafe { instance::<M>(c) };
    let reply = error(format!(
        "{}: not supported by {} ({why})",
        f.c_name(),
        M::INFO.name
    ));
    catch_unwind(AssertUnwindSafe(|| finish(inst, f, reply)))
        .unwrap_or_else(|_| Status::Fatal.into())
}

/// Log a non-OK answer and move the state machine (Error to Error, Fatal to Fatal). The core
/// names no function (core/version.rs): the message gets the name of the function that was
/// called, unless it starts with it already.
#[cold]
#[inline(never)]
fn finish<F: Function, M: FmuModel>(inst: &mut Instance<M>, f: F, reply: Refusal) -> F::Status {
    let prefix = format!("{}:", f.c_name());
    let msg = if reply.message.starts_with(&prefix) {
        reply.message
    } else {
        format!("{prefix} {}", reply.message)
    };
    inst.logger
        .log(reply.status, Category::for_status(reply.status), &msg);
    inst.fail(reply.status);
    reply.status.into()
}
