//! The generic bodies of the FMI 3.0 C entry points (one per row of the table in
//! ../functions.rs); `export_fmi3!` wraps each in a `#[no_mangle]` function for one model type.
//!
//! An `fmi3Instance` is the core's instance, as an `fmi2Component` is (c_abi/handle.rs): Model
//! Exchange and Co-Simulation mean the same for both versions, so values, modes, steps and FMU
//! states are the core's, spoken in FMI 3.0's words (`fmi3::FMI3`). The core's state is
//! read as an FMI 3.0 one (`fsm::fmi3_state`: Step Complete is Step Mode).
//! Every call goes through `call` (the shared guard of c_abi/call.rs with FMI 3.0's state
//! machine and status): NULL check, the FMI 3.0 state machine (the masks of ../fsm.rs), the
//! answer turned into a status and a log line through the FMI 3.0 logger, and no panic escaping
//! (fmi3Fatal instead). Functions this layer does not serve answer fmi3Error naming themselves
//! (unsupported.rs). See docs/FMI.md.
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
mod unsupported;
mod values;

pub use co_simulation::*;
pub use fmu_state::*;
pub use lifecycle::*;
pub use model_exchange::*;
pub use unsupported::*;
pub use values::*;

use super::ffi::*;
use super::fsm::{fmi3_state, Fmi3Func, Fmi3Interface, Fmi3State};
use crate::c_abi::call::Function;
use crate::core::instance::Instance;
use crate::core::status::{error, FmiResult};
use crate::model::FmuModel;

/// The FMI 3.0 interface of an instance.
fn interface_of<M: FmuModel>(inst: &Instance<M>) -> Fmi3Interface {
    if inst.is_co_simulation() {
        Fmi3Interface::CoSimulation
    } else {
        Fmi3Interface::ModelExchange
    }
}

impl Function for Fmi3Func {
    type Status = fmi3Status;

    fn c_name(self) -> &'static str {
        self.name()
    }

    #[inline]
    fn check_call<M: FmuModel>(self, inst: &Instance<M>) -> FmiResult {
        let s = fmi3_state(inst.state());
        let interface = interface_of(inst);
        if self.applies_to(interface) && self.allowed().contains(s) {
            return Ok(());
        }
        refuse_call(self, interface, s)
    }
}

/// Why `f` may not be called now (only called when the masks found so).
#[cold]
#[inline(never)]
fn refuse_call(f: Fmi3Func, interface: Fmi3Interface, s: Fmi3State) -> FmiResult {
    if !f.applies_to(interface) {
        let kind =
            crate::core::instantiation::interface_name(interface == Fmi3Interface::CoSimulation);
        return Err(error(format!(
            "{}: not a function of {kind} (illegal call sequence in state {})",
            f.name(),
            s.name()
        )));
    }
    Err(error(format!(
        "{}: illegal call sequence in state {}",
        f.name(),
        s.name()
    )))
}

/// Run `body` on the instance behind `c` through the shared guard (c_abi/call.rs).
#[inline]
fn call<M: FmuModel>(
    c: fmi3Instance,
    f: Fmi3Func,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi3Status {
    crate::c_abi::call::call::<Fmi3Func, M>(c, f, body)
}

/// Answer fmi3Error for a function this layer does not serve (c_abi/call.rs).
fn refuse<M: FmuModel>(c: fmi3Instance, f: Fmi3Func, why: &str) -> fmi3Status {
    crate::c_abi::call::refuse::<Fmi3Func, M>(c, f, why)
}
