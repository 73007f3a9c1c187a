//! The generic bodies of the FMI 2.0 C entry points (one per row of the table in functions.rs);
//! `export_fmu!` wraps each in a `#[no_mangle]` function for one model type. Every call goes
//! through `call` (the shared guard of c_abi/call.rs with FMI 2.0's state machine and
//! status): the state-machine check, raw pointers made into slices (c_abi/arrays.rs), the answer
//! turned into a status and a log line, and no panic escaping (fmi2Fatal instead).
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
mod values;

pub use co_simulation::*;
pub use fmu_state::*;
pub use lifecycle::*;
pub use model_exchange::*;
pub use values::*;

use super::ffi::*;
use super::fsm::Func;
use crate::c_abi::call::Function;
use crate::core::instance::Instance;
use crate::core::state::State;
use crate::core::status::{error, FmiResult};
use crate::model::FmuModel;

impl Function for Func {
    type Status = fmi2Status;

    fn c_name(self) -> &'static str {
        self.name()
    }

    #[inline]
    fn check_call<M: FmuModel>(self, inst: &Instance<M>) -> FmiResult {
        let cs = inst.is_co_simulation();
        if self.allowed_for(cs).contains(inst.state()) {
            return Ok(());
        }
        refuse_call(self, cs, inst.state())
    }
}

/// Why `f` may not be called now (only called when the masks found so).
#[cold]
#[inline(never)]
fn refuse_call(f: Func, co_simulation: bool, s: State) -> FmiResult {
    let message = if f.applies_to(co_simulation) {
        format!("{}: illegal call sequence in state {}", f.name(), s.name())
    } else {
        format!(
            "{}: not a function of {} (illegal call sequence in state {})",
            f.name(),
            crate::core::instantiation::interface_name(co_simulation),
            s.name()
        )
    };
    Err(error(message))
}

/// Run `body` on the instance behind `c` through the shared guard (c_abi/call.rs).
#[inline]
fn call<M: FmuModel>(
    c: fmi2Component,
    f: Func,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi2Status {
    crate::c_abi::call::call::<Func, M>(c, f, body)
}
