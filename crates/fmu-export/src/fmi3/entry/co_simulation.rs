//! The Co-Simulation functions: fmi3DoStep (synchronous, never early even where
//! earlyReturnAllowed permits it, no events inside a step)
//! and fmi3EnterStepMode (unreachable without Event Mode, refused by the state machine).

use super::call;
use crate::c_abi::arrays::*;
use crate::fmi3::ffi::*;
use crate::fmi3::fsm::Fmi3Func;
use crate::model::FmuModel;

pub unsafe fn enter_step_mode<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    // Allowed only in Event Mode, which a Co-Simulation instance here never reaches; the state
    // check refuses every call, and a Model Exchange instance is refused as not Co-Simulation.
    call::<M>(c, Fmi3Func::EnterStepMode, |_| Ok(()))
}

pub unsafe fn do_step<M: FmuModel>(
    c: fmi3Instance,
    t: fmi3Float64,
    h: fmi3Float64,
    _no_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    call::<M>(c, Fmi3Func::DoStep, |inst| {
        // SAFETY: the importer passes a pointer to each of the four results.
        let (e, s, r, l) = unsafe {
            (
                out_ref(event_handling_needed, "eventHandlingNeeded")?,
                out_ref(terminate, "terminateSimulation")?,
                out_ref(early_return, "earlyReturn")?,
                out_ref(last_successful_time, "lastSuccessfulTime")?,
            )
        };
        *e = false;
        *s = false;
        *r = false;
        let result = inst.do_step(t, h);
        // Also after a refused step: where the instance's time stands.
        *l = inst.last_successful_time();
        result
    })
}
