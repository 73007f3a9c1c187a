//! The Model Exchange functions.

use super::call;
use crate::c_abi::arrays::{input, out_ref, output};
use crate::fmi2::ffi::*;
use crate::fmi2::fsm::Func;
use crate::model::FmuModel;

pub unsafe fn enter_event_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, Func::EnterEventMode, |i| i.enter_event_mode())
}

pub unsafe fn new_discrete_states<M: FmuModel>(
    c: fmi2Component,
    info: *mut fmi2EventInfo,
) -> fmi2Status {
    call::<M>(c, Func::NewDiscreteStates, |inst| {
        // SAFETY: the importer passes a pointer to an fmi2EventInfo.
        let info = unsafe { out_ref(info, "fmi2eventInfo") }?;
        let update = inst.new_discrete_states()?;
        let flag = |b: bool| if b { fmi2True } else { fmi2False };
        *info = fmi2EventInfo {
            newDiscreteStatesNeeded: fmi2False,
            terminateSimulation: fmi2False,
            nominalsOfContinuousStatesChanged: fmi2False,
            valuesOfContinuousStatesChanged: flag(update.states_changed),
            nextEventTimeDefined: flag(update.next_event.is_some()),
            nextEventTime: update.next_event.unwrap_or(0.0),
        };
        Ok(())
    })
}

pub unsafe fn enter_continuous_time_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, Func::EnterContinuousTimeMode, |i| {
        i.enter_continuous_time_mode()
    })
}

pub unsafe fn completed_integrator_step<M: FmuModel>(
    c: fmi2Component,
    _no_set_prior: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    call::<M>(c, Func::CompletedIntegratorStep, |inst| {
        // SAFETY: the importer passes pointers to two fmi2Boolean.
        let (e, t) = unsafe {
            (
                out_ref(enter_event_mode, "enterEventMode")?,
                out_ref(terminate_simulation, "terminateSimulation")?,
            )
        };
        let (enter, stop) = inst.completed_integrator_step()?;
        *e = enter as fmi2Boolean;
        *t = stop as fmi2Boolean;
        Ok(())
    })
}

pub unsafe fn set_time<M: FmuModel>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    call::<M>(c, Func::SetTime, |i| i.set_time(time))
}

pub unsafe fn set_continuous_states<M: FmuModel>(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    call::<M>(c, Func::SetContinuousStates, |inst| {
        // SAFETY: the importer passes nx values.
        let x = unsafe { input(x, nx, "x") }?;
        inst.set_continuous_states(x)
    })
}

pub unsafe fn get_derivatives<M: FmuModel>(
    c: fmi2Component,
    dx: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    call::<M>(c, Func::GetDerivatives, |inst| {
        // SAFETY: the importer passes room for nx values.
        let dx = unsafe { output(dx, nx, "derivatives") }?;
        inst.get_derivatives(dx)
    })
}

pub unsafe fn get_event_indicators<M: FmuModel>(
    c: fmi2Component,
    z: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    call::<M>(c, Func::GetEventIndicators, |inst| {
        // SAFETY: the importer passes room for ni values.
        let z = unsafe { output(z, ni, "eventIndicators") }?;
        inst.get_event_indicators(z)
    })
}

pub unsafe fn get_continuous_states<M: FmuModel>(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    call::<M>(c, Func::GetContinuousStates, |inst| {
        // SAFETY: the importer passes room for nx values.
        let x = unsafe { output(x, nx, "x") }?;
        inst.get_continuous_states(x)
    })
}

pub unsafe fn get_nominals_of_continuous_states<M: FmuModel>(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    call::<M>(c, Func::GetNominalsOfContinuousStates, |inst| {
        // SAFETY: the importer passes room for nx values.
        let x = unsafe { output(x, nx, "x_nominal") }?;
        inst.get_nominals(x)
    })
}
