//! The Co-Simulation functions, with FMI 2.0's status queries (FMI 3.0 has none: fmi3DoStep
//! returns what they tell).

use super::call;
use crate::c_abi::arrays::out_ref;
use crate::core::status::{discard, error};
use crate::fmi2::ffi::*;
use crate::fmi2::fsm::Func;
use crate::model::FmuModel;

fn kind_name(kind: fmi2StatusKind) -> String {
    match kind {
        fmi2DoStepStatus => "fmi2DoStepStatus".into(),
        fmi2PendingStatus => "fmi2PendingStatus".into(),
        fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime".into(),
        fmi2Terminated => "fmi2Terminated".into(),
        k => format!("unknown status kind {k}"),
    }
}

pub unsafe fn set_real_input_derivatives<M: FmuModel>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    call::<M>(c, Func::SetRealInputDerivatives, |_| {
        Err(error(
            "fmi2SetRealInputDerivatives: not supported (canInterpolateInputs=\"false\")",
        ))
    })
}

pub unsafe fn get_real_output_derivatives<M: FmuModel>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    call::<M>(c, Func::GetRealOutputDerivatives, |_| {
        Err(error(
            "fmi2GetRealOutputDerivatives: not supported (maxOutputDerivativeOrder=\"0\")",
        ))
    })
}

pub unsafe fn do_step<M: FmuModel>(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    _no_set_prior: fmi2Boolean,
) -> fmi2Status {
    call::<M>(c, Func::DoStep, |i| i.do_step(t, h))
}

pub unsafe fn cancel_step<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // Steps are synchronous, so StepInProgress never occurs and the mask always refuses.
    call::<M>(c, Func::CancelStep, |_| {
        Err(error("fmi2CancelStep: no asynchronous step to cancel"))
    })
}

pub unsafe fn get_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    call::<M>(c, Func::GetStatus, |_| {
        // SAFETY: the importer passes a pointer to an fmi2Status.
        let out = unsafe { out_ref(value, "value") }?;
        *out = match kind {
            // Steps are synchronous: the last one, if it returned at all, returned fmi2OK.
            fmi2DoStepStatus => fmi2Status::fmi2OK,
            k => {
                return Err(discard(format!(
                    "fmi2GetStatus: {} has no fmi2Status value",
                    kind_name(k)
                )))
            }
        };
        Ok(())
    })
}

pub unsafe fn get_real_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    call::<M>(c, Func::GetRealStatus, |inst| {
        // SAFETY: the importer passes a pointer to an fmi2Real.
        let out = unsafe { out_ref(value, "value") }?;
        *out = match kind {
            fmi2LastSuccessfulTime => inst.last_successful_time(),
            k => {
                return Err(discard(format!(
                    "fmi2GetRealStatus: {} has no Real value",
                    kind_name(k)
                )))
            }
        };
        Ok(())
    })
}

pub unsafe fn get_integer_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    call::<M>(c, Func::GetIntegerStatus, |_| {
        // SAFETY: the importer passes a pointer to an fmi2Integer.
        let _out = unsafe { out_ref(value, "value") }?;
        Err(discard(format!(
            "fmi2GetIntegerStatus: {} has no Integer value",
            kind_name(kind)
        )))
    })
}

pub unsafe fn get_boolean_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    call::<M>(c, Func::GetBooleanStatus, |_| {
        // SAFETY: the importer passes a pointer to an fmi2Boolean.
        let out = unsafe { out_ref(value, "value") }?;
        *out = match kind {
            // The model never asks to stop the simulation.
            fmi2Terminated => fmi2False,
            k => {
                return Err(discard(format!(
                    "fmi2GetBooleanStatus: {} has no Boolean value",
                    kind_name(k)
                )))
            }
        };
        Ok(())
    })
}

pub unsafe fn get_string_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    call::<M>(c, Func::GetStringStatus, |_| {
        // SAFETY: the importer passes a pointer to an fmi2String.
        let out = unsafe { out_ref(value, "value") }?;
        *out = c"".as_ptr();
        Err(discard(format!(
            "fmi2GetStringStatus: status kind {kind} has no String value (no asynchronous steps)"
        )))
    })
}
