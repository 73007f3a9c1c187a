//! The generic bodies of the FMI 2.0 C entry points (one per row of the table in functions.rs);
//! `export_fmu!` wraps each in a `#[no_mangle]` function for one model type. Every call goes
//! through [`call`]: the state-machine check, raw pointers made into slices (pointers.rs), the
//! answer turned into a status and a log line, and no panic escaping (fmi2Fatal instead).
#![allow(
    non_snake_case,
    non_upper_case_globals,
    clippy::missing_safety_doc,
    clippy::too_many_arguments
)]

mod co_simulation;
mod fmu_state;
mod lifecycle;
mod model_exchange;
pub(crate) use crate::c_abi::arrays as pointers;
mod values;

pub use co_simulation::*;
pub use fmu_state::*;
pub use lifecycle::*;
pub use model_exchange::*;
pub use values::*;

use crate::ffi::*;
use crate::fsm::Func;
use crate::fsm::State;
use crate::instance::{FmiResult, Instance, Refusal};
use crate::logging::Category;
use crate::model::FmuModel;
use crate::version::Version;
use std::any::Any;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The words and rules of FMI 2.0 for the shared implementation (version.rs).
pub static FMI2: Version = Version {
    name: "FMI 2.0",
    setup_call: "fmi2SetupExperiment",
    exit_initialization_call: "fmi2ExitInitializationMode",
    set_time_call: "fmi2SetTime",
    false_literal: "fmi2False",
    integer_type: "fmi2Integer",
    directional_attribute: "providesDirectionalDerivative",
    type_name: crate::access::type_name,
    state_name: State::name,
    status_name: fmi2Status::name,
    states_settable_after_initialization: false,
};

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
/// into a status (with log line and state change) and a panic into fmi2Fatal.
fn call<M: FmuModel>(
    c: fmi2Component,
    f: Func,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi2Status {
    if c.is_null() {
        return fmi2Status::fmi2Error;
    }
    // SAFETY: a non-NULL fmi2Component is, by the standard, a pointer fmi2Instantiate of this
    // library returned (a `Box<Instance<M>>`) and not yet freed; the importer calls one instance
    // from one thread at a time, so this is the only reference.
    let inst = unsafe { &mut *(c as *mut Instance<M>) };
    if inst.logger.is_enabled(Category::Calls) {
        inst.logger
            .log(fmi2Status::fmi2OK, Category::Calls, f.name());
    }
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        inst.check_call(f)?;
        body(inst)
    }));
    match outcome {
        Ok(Ok(())) => fmi2Status::fmi2OK,
        Ok(Err(reply)) => inst.finish(f, reply),
        Err(p) => {
            let reply = Refusal {
                status: fmi2Status::fmi2Fatal,
                message: format!("{}: internal error (panic): {}", f.name(), panic_text(&*p)),
            };
            // Logging itself must not unwind into C either.
            catch_unwind(AssertUnwindSafe(|| inst.finish(f, reply)))
                .unwrap_or(fmi2Status::fmi2Fatal)
        }
    }
}
