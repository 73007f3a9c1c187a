//! fmi2Get*/fmi2Set* of Real, Integer, Boolean and String values, and directional derivatives.

use super::call;
use crate::c_abi::arrays::{input, output, CArray};
use crate::core::status::{error, FmiResult};
use crate::fmi2::ffi::*;
use crate::fmi2::fsm::Func;
use crate::model::{FmuModel, VarType};
use std::ffi::c_int;

/// Shared body of the three typed getters.
unsafe fn get_typed<M: FmuModel, T: Copy>(
    c: fmi2Component,
    f: Func,
    ty: VarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    conv: impl Fn(f64) -> T,
) -> fmi2Status {
    call::<M>(c, f, |inst| {
        // SAFETY: the importer passes nvr value references and room for nvr values.
        let (vrs, out) = unsafe {
            (
                CArray::new(vr, nvr, "vr")?,
                CArray::new(value, nvr, "value")?,
            )
        };
        inst.get(ty, nvr, |k| vrs.at(k), |k, x| out.put(k, conv(x)))
    })
}

/// Shared body of the three typed setters.
unsafe fn set_typed<M: FmuModel, T: Copy>(
    c: fmi2Component,
    f: Func,
    ty: VarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    conv: impl Fn(T) -> f64,
) -> fmi2Status {
    call::<M>(c, f, |inst| {
        // SAFETY: the importer passes nvr value references and nvr values.
        let (vrs, vals) = unsafe {
            (
                CArray::new(vr, nvr, "vr")?,
                CArray::new(value, nvr, "value")?,
            )
        };
        inst.set(ty, nvr, |k| vrs.at(k), |k| conv(vals.at(k)))
    })
}

pub unsafe fn get_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: pointer contracts forwarded from the C caller.
    unsafe { get_typed::<M, f64>(c, Func::GetReal, VarType::Real, vr, nvr, value, |x| x) }
}

pub unsafe fn get_integer<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: pointer contracts forwarded from the C caller.
    unsafe {
        get_typed::<M, c_int>(c, Func::GetInteger, VarType::Integer, vr, nvr, value, |x| {
            x as c_int
        })
    }
}

pub unsafe fn get_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: pointer contracts forwarded from the C caller.
    unsafe {
        get_typed::<M, fmi2Boolean>(c, Func::GetBoolean, VarType::Boolean, vr, nvr, value, |x| {
            if x != 0.0 {
                fmi2True
            } else {
                fmi2False
            }
        })
    }
}

pub unsafe fn set_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: pointer contracts forwarded from the C caller.
    unsafe { set_typed::<M, f64>(c, Func::SetReal, VarType::Real, vr, nvr, value, |x| x) }
}

pub unsafe fn set_integer<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: pointer contracts forwarded from the C caller.
    unsafe {
        set_typed::<M, c_int>(c, Func::SetInteger, VarType::Integer, vr, nvr, value, |x| {
            x as f64
        })
    }
}

pub unsafe fn set_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: pointer contracts forwarded from the C caller.
    unsafe {
        set_typed::<M, fmi2Boolean>(c, Func::SetBoolean, VarType::Boolean, vr, nvr, value, |x| {
            if x != fmi2False {
                1.0
            } else {
                0.0
            }
        })
    }
}

fn no_strings(f: Func, vrs: &[fmi2ValueReference]) -> FmiResult {
    match vrs.first() {
        None => Ok(()),
        Some(vr) => Err(error(format!(
            "{}: value reference {vr} is not a String variable (this FMU has none)",
            f.name()
        ))),
    }
}

pub unsafe fn get_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    call::<M>(c, Func::GetString, |_| {
        // SAFETY: the importer passes nvr value references and room for nvr values.
        let vrs = unsafe { input(vr, nvr, "vr") }?;
        // SAFETY: as above.
        unsafe { output(value, nvr, "value") }?;
        no_strings(Func::GetString, vrs)
    })
}

pub unsafe fn set_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    call::<M>(c, Func::SetString, |_| {
        // SAFETY: the importer passes nvr value references and nvr values.
        let vrs = unsafe { input(vr, nvr, "vr") }?;
        // SAFETY: as above.
        unsafe { input(value, nvr, "value") }?;
        no_strings(Func::SetString, vrs)
    })
}

pub unsafe fn get_directional_derivative<M: FmuModel>(
    c: fmi2Component,
    unknown: *const fmi2ValueReference,
    n_unknown: usize,
    known: *const fmi2ValueReference,
    n_known: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    call::<M>(c, Func::GetDirectionalDerivative, |inst| {
        // SAFETY: the importer passes arrays of the given lengths.
        let (u, k, dk, du) = unsafe {
            (
                input(unknown, n_unknown, "vUnknown_ref")?,
                input(known, n_known, "vKnown_ref")?,
                input(dv_known, n_known, "dvKnown")?,
                output(dv_unknown, n_unknown, "dvUnknown")?,
            )
        };
        inst.directional_derivative(u, k, dk, du)
    })
}
