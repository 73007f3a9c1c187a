//! The Co-Simulation functions.

use super::call;
use super::pointers::*;
use crate::ffi::*;
use crate::fsm::Func;
use crate::instance::error;
use crate::model::FmuModel;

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
    call::<M>(c, Func::GetStatus, |inst| {
        // SAFETY: the importer passes a pointer to an fmi2Status.
        let out = unsafe { out_ref(value, "value") }?;
        *out = inst.get_status(kind)?;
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
        *out = inst.get_real_status(kind)?;
        Ok(())
    })
}

pub unsafe fn get_integer_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    call::<M>(c, Func::GetIntegerStatus, |inst| {
        // SAFETY: the importer passes a pointer to an fmi2Integer.
        let out = unsafe { out_ref(value, "value") }?;
        *out = inst.get_integer_status(kind)?;
        Ok(())
    })
}

pub unsafe fn get_boolean_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    call::<M>(c, Func::GetBooleanStatus, |inst| {
        // SAFETY: the importer passes a pointer to an fmi2Boolean.
        let out = unsafe { out_ref(value, "value") }?;
        *out = inst.get_boolean_status(kind)? as fmi2Boolean;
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
        Err(crate::instance::discard(format!(
            "fmi2GetStringStatus: status kind {kind} has no String value (no asynchronous steps)"
        )))
    })
}
