//! The Model Exchange functions (and fmi3UpdateDiscreteStates, common in the header but only
//! reachable in Model Exchange here: Co-Simulation has no Event Mode).

use super::call;
use crate::c_abi::arrays::{input, out_ref, output};
use crate::fmi3::ffi::*;
use crate::fmi3::fsm::Fmi3Func;
use crate::model::FmuModel;

pub unsafe fn get_number_of_continuous_states<M: FmuModel>(
    c: fmi3Instance,
    n: *mut usize,
) -> fmi3Status {
    call::<M>(c, Fmi3Func::GetNumberOfContinuousStates, |inst| {
        // SAFETY: the importer passes a pointer to a size_t.
        *unsafe { out_ref(n, "nContinuousStates") }? = inst.continuous_state_count();
        Ok(())
    })
}

pub unsafe fn get_number_of_event_indicators<M: FmuModel>(
    c: fmi3Instance,
    n: *mut usize,
) -> fmi3Status {
    call::<M>(c, Fmi3Func::GetNumberOfEventIndicators, |_| {
        // SAFETY: the importer passes a pointer to a size_t.
        *unsafe { out_ref(n, "nEventIndicators") }? = M::INFO.event_indicators;
        Ok(())
    })
}

pub unsafe fn enter_continuous_time_mode<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    call::<M>(c, Fmi3Func::EnterContinuousTimeMode, |i| {
        i.enter_continuous_time_mode()
    })
}

pub unsafe fn update_discrete_states<M: FmuModel>(
    c: fmi3Instance,
    discrete_states_need_update: *mut fmi3Boolean,
    terminate: *mut fmi3Boolean,
    nominals_changed: *mut fmi3Boolean,
    values_changed: *mut fmi3Boolean,
    next_event_time_defined: *mut fmi3Boolean,
    next_event_time: *mut fmi3Float64,
) -> fmi3Status {
    call::<M>(c, Fmi3Func::UpdateDiscreteStates, |inst| {
        // SAFETY: the importer passes a pointer to each of the six results.
        let (a, b, d, e, f, g) = unsafe {
            (
                out_ref(discrete_states_need_update, "discreteStatesNeedUpdate")?,
                out_ref(terminate, "terminateSimulation")?,
                out_ref(nominals_changed, "nominalsOfContinuousStatesChanged")?,
                out_ref(values_changed, "valuesOfContinuousStatesChanged")?,
                out_ref(next_event_time_defined, "nextEventTimeDefined")?,
                out_ref(next_event_time, "nextEventTime")?,
            )
        };
        let update = inst.new_discrete_states()?;
        *a = false;
        *b = false;
        *d = false;
        *e = update.states_changed;
        *f = update.next_event.is_some();
        *g = update.next_event.unwrap_or(0.0);
        Ok(())
    })
}

pub unsafe fn completed_integrator_step<M: FmuModel>(
    c: fmi3Instance,
    _no_prior: fmi3Boolean,
    enter_event_mode: *mut fmi3Boolean,
    terminate: *mut fmi3Boolean,
) -> fmi3Status {
    call::<M>(c, Fmi3Func::CompletedIntegratorStep, |inst| {
        // SAFETY: the importer passes pointers to two booleans.
        let (e, t) = unsafe {
            (
                out_ref(enter_event_mode, "enterEventMode")?,
                out_ref(terminate, "terminateSimulation")?,
            )
        };
        let (enter, stop) = inst.completed_integrator_step()?;
        *e = enter;
        *t = stop;
        Ok(())
    })
}

pub unsafe fn set_time<M: FmuModel>(c: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    call::<M>(c, Fmi3Func::SetTime, |i| i.set_time(time))
}

pub unsafe fn set_continuous_states<M: FmuModel>(
    c: fmi3Instance,
    x: *const fmi3Float64,
    n: usize,
) -> fmi3Status {
    call::<M>(c, Fmi3Func::SetContinuousStates, |inst| {
        // SAFETY: the importer passes nContinuousStates values.
        let x = unsafe { input(x, n, "continuousStates") }?;
        inst.set_continuous_states(x)
    })
}

pub unsafe fn get_continuous_state_derivatives<M: FmuModel>(
    c: fmi3Instance,
    dx: *mut fmi3Float64,
    n: usize,
) -> fmi3Status {
    call::<M>(c, Fmi3Func::GetContinuousStateDerivatives, |inst| {
        // SAFETY: the importer passes room for nContinuousStates values.
        let dx = unsafe { output(dx, n, "derivatives") }?;
        inst.get_derivatives(dx)
    })
}

pub unsafe fn get_event_indicators<M: FmuModel>(
    c: fmi3Instance,
    z: *mut fmi3Float64,
    n: usize,
) -> fmi3Status {
    call::<M>(c, Fmi3Func::GetEventIndicators, |inst| {
        // SAFETY: the importer passes room for nEventIndicators values.
        let z = unsafe { output(z, n, "eventIndicators") }?;
        inst.get_event_indicators(z)
    })
}

pub unsafe fn get_continuous_states<M: FmuModel>(
    c: fmi3Instance,
    x: *mut fmi3Float64,
    n: usize,
) -> fmi3Status {
    call::<M>(c, Fmi3Func::GetContinuousStates, |inst| {
        // SAFETY: the importer passes room for nContinuousStates values.
        let x = unsafe { output(x, n, "continuousStates") }?;
        inst.get_continuous_states(x)
    })
}

pub unsafe fn get_nominals_of_continuous_states<M: FmuModel>(
    c: fmi3Instance,
    nominals: *mut fmi3Float64,
    n: usize,
) -> fmi3Status {
    call::<M>(c, Fmi3Func::GetNominalsOfContinuousStates, |inst| {
        // SAFETY: the importer passes room for nContinuousStates values.
        let x = unsafe { output(nominals, n, "nominals") }?;
        inst.get_nominals(x)
    })
}
