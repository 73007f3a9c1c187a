//! fmi3Get*/fmi3Set* of Float64, Int32 and Boolean values (the types a declaration maps to, see
//! ../mod.rs), with the variables FMI 3.0 adds: `time` at [`TIME_VR`] and the event indicators
//! from [`EVENT_INDICATOR_VR`], both read-only; and directional derivatives.

use super::call;
use crate::c_abi::arrays::*;
use crate::core::status::{error, FmiResult};
use crate::fmi3::ffi::*;
use crate::fmi3::fsm::Fmi3Func;
use crate::fmi3::xml::{EVENT_INDICATOR_VR, TIME_VR};
use crate::model::{FmuModel, VarType};

/// What a value reference of the FMI 3.0 modelDescription names.
#[derive(Clone, Copy, PartialEq)]
enum Target {
    Declared,
    Time,
    EventIndicator(usize),
}

fn target<M: FmuModel>(vr: u32) -> Target {
    let n = M::INFO.event_indicators as u64;
    if vr == TIME_VR {
        Target::Time
    } else if vr >= EVENT_INDICATOR_VR && u64::from(vr - EVENT_INDICATOR_VR) < n {
        Target::EventIndicator((vr - EVENT_INDICATOR_VR) as usize)
    } else {
        Target::Declared
    }
}

/// FMI 3.0 counts array elements in nValues; every variable here is a scalar.
fn check_scalars(f: Fmi3Func, n_vr: usize, n_values: usize) -> FmiResult {
    if n_vr != n_values {
        return Err(error(format!(
            "{}: nValues = {n_values}, but the {n_vr} value references name {n_vr} scalars",
            f.name()
        )));
    }
    Ok(())
}

/// What the value references `vrs.at(0..n)` name, in order, up to and including the first one
/// the FMI 2.0 instance will refuse (unknown, or not of type `ty`): an array shorter than `n`
/// says so at its first bad reference and is never read past it, as in FMI 2.0.
fn targets<M: FmuModel>(ty: VarType, vrs: &CArray<u32>, n: usize) -> Vec<(usize, Target)> {
    let mut out = Vec::new();
    for k in 0..n {
        let r = vrs.at(k);
        let t = if ty == VarType::Real {
            target::<M>(r)
        } else {
            Target::Declared
        };
        out.push((k, t));
        let refused =
            t == Target::Declared && M::INFO.variables.get(r as usize).is_none_or(|v| v.ty != ty);
        if refused {
            break;
        }
    }
    out
}

/// Shared body of the three getters; `conv` turns the stored f64 into the C type. Time and event
/// indicators are only Float64 variables: for another type their value references fall through
/// to the declared ones and are refused as unknown there.
unsafe fn get_typed<M: FmuModel, T: Copy>(
    c: fmi3Instance,
    f: Fmi3Func,
    ty: VarType,
    vr: *const fmi3ValueReference,
    n_vr: usize,
    values: *mut T,
    n_values: usize,
    conv: impl Fn(f64) -> T,
) -> fmi3Status {
    call::<M>(c, f, |inst| {
        check_scalars(f, n_vr, n_values)?;
        // SAFETY: the importer passes nValueReferences references and room for nValues values.
        let (vrs, out) = unsafe {
            (
                CArray::new(vr, n_vr, "valueReferences")?,
                CArray::new(values as *const T, n_values, "values")?,
            )
        };
        let kinds = targets::<M>(ty, &vrs, n_vr);
        let declared: Vec<usize> = kinds
            .iter()
            .filter(|(_, t)| *t == Target::Declared)
            .map(|(k, _)| *k)
            .collect();
        // The declared variables first: a bad reference is refused before anything is written.
        inst.get(
            ty,
            declared.len(),
            |j| vrs.at(declared[j]),
            |j, x| out.put(declared[j], conv(x)),
        )?;
        if kinds
            .iter()
            .any(|(_, t)| matches!(t, Target::EventIndicator(_)))
        {
            let mut z = vec![0.0; M::INFO.event_indicators];
            inst.get_event_indicators(&mut z)?;
            for (k, t) in &kinds {
                if let Target::EventIndicator(i) = t {
                    out.put(*k, conv(z[*i]));
                }
            }
        }
        for (k, t) in &kinds {
            if *t == Target::Time {
                out.put(*k, conv(inst.time()));
            }
        }
        Ok(())
    })
}

/// Shared body of the three setters: all-or-nothing, as in FMI 2.0.
unsafe fn set_typed<M: FmuModel, T: Copy>(
    c: fmi3Instance,
    f: Fmi3Func,
    ty: VarType,
    vr: *const fmi3ValueReference,
    n_vr: usize,
    values: *const T,
    n_values: usize,
    conv: impl Fn(T) -> f64,
) -> fmi3Status {
    call::<M>(c, f, |inst| {
        check_scalars(f, n_vr, n_values)?;
        // SAFETY: the importer passes nValueReferences references and nValues values.
        let (vrs, vals) = unsafe {
            (
                CArray::new(vr, n_vr, "valueReferences")?,
                CArray::new(values, n_values, "values")?,
            )
        };
        for (k, t) in targets::<M>(ty, &vrs, n_vr) {
            let r = vrs.at(k);
            match t {
                Target::Time => {
                    return Err(error(format!(
                        "cannot set \"time\" (value reference {r}): it is the independent \
                         variable; use fmi3SetTime or fmi3DoStep"
                    )))
                }
                Target::EventIndicator(i) => {
                    return Err(error(format!(
                        "cannot set \"eventIndicator{}\" (value reference {r}): event \
                         indicators are computed by the FMU",
                        i + 1
                    )))
                }
                Target::Declared => {}
            }
        }
        // The instance checks every reference and value in order, stopping at the first it
        // refuses, before it stores any.
        inst.set(ty, n_vr, |k| vrs.at(k), |k| conv(vals.at(k)))
    })
}

pub unsafe fn get_float64<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vr: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: pointer contracts forwarded from the C caller.
    unsafe {
        get_typed::<M, f64>(
            c,
            Fmi3Func::GetFloat64,
            VarType::Real,
            vr,
            n_vr,
            values,
            n_values,
            |x| x,
        )
    }
}

pub unsafe fn get_int32<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vr: usize,
    values: *mut fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: pointer contracts forwarded from the C caller.
    unsafe {
        get_typed::<M, i32>(
            c,
            Fmi3Func::GetInt32,
            VarType::Integer,
            vr,
            n_vr,
            values,
            n_values,
            // Integer values are stored exactly (the XML checks they fit in 32 bits).
            |x| x as i32,
        )
    }
}

pub unsafe fn get_boolean<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vr: usize,
    values: *mut fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: pointer contracts forwarded from the C caller.
    unsafe {
        get_typed::<M, bool>(
            c,
            Fmi3Func::GetBoolean,
            VarType::Boolean,
            vr,
            n_vr,
            values,
            n_values,
            |x| x != 0.0,
        )
    }
}

pub unsafe fn set_float64<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vr: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: pointer contracts forwarded from the C caller.
    unsafe {
        set_typed::<M, f64>(
            c,
            Fmi3Func::SetFloat64,
            VarType::Real,
            vr,
            n_vr,
            values,
            n_values,
            |x| x,
        )
    }
}

pub unsafe fn set_int32<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vr: usize,
    values: *const fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: pointer contracts forwarded from the C caller.
    unsafe {
        set_typed::<M, i32>(
            c,
            Fmi3Func::SetInt32,
            VarType::Integer,
            vr,
            n_vr,
            values,
            n_values,
            f64::from,
        )
    }
}

pub unsafe fn set_boolean<M: FmuModel>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    n_vr: usize,
    values: *const fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: pointer contracts forwarded from the C caller.
    unsafe {
        set_typed::<M, bool>(
            c,
            Fmi3Func::SetBoolean,
            VarType::Boolean,
            vr,
            n_vr,
            values,
            n_values,
            |b| if b { 1.0 } else { 0.0 },
        )
    }
}

/// The four arrays of a directional (`adjoint` false) or adjoint derivative call, after the
/// length checks: FMI 3.0 passes the lengths of seed and sensitivity separately; for scalars
/// they are the numbers of knowns and unknowns (swapped for the adjoint).
///
/// # Safety
/// Each pointer must be NULL or point to as many elements as its length says.
#[allow(clippy::type_complexity)]
unsafe fn derivative_arrays<'a>(
    adjoint: bool,
    (unknowns, n_unknowns): (*const fmi3ValueReference, usize),
    (knowns, n_knowns): (*const fmi3ValueReference, usize),
    (seed, n_seed): (*const fmi3Float64, usize),
    (sensitivity, n_sensitivity): (*mut fmi3Float64, usize),
) -> FmiResult<(&'a [u32], &'a [u32], &'a [f64], &'a mut [f64])> {
    let (seed_of, sensitivity_of) = if adjoint {
        (("nUnknowns", n_unknowns), ("nKnowns", n_knowns))
    } else {
        (("nKnowns", n_knowns), ("nUnknowns", n_unknowns))
    };
    if n_seed != seed_of.1 || n_sensitivity != sensitivity_of.1 {
        return Err(error(format!(
            "nSeed = {n_seed} and nSensitivity = {n_sensitivity} must equal {} = {} and {} = {} \
             (all variables are scalars)",
            seed_of.0, seed_of.1, sensitivity_of.0, sensitivity_of.1
        )));
    }
    // SAFETY: by this function's contract.
    unsafe {
        Ok((
            input(unknowns, n_unknowns, "unknowns")?,
            input(knowns, n_knowns, "knowns")?,
            input(seed, n_seed, "seed")?,
            output(sensitivity, n_sensitivity, "sensitivity")?,
        ))
    }
}

pub unsafe fn get_directional_derivative<M: FmuModel>(
    c: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const fmi3Float64,
    n_seed: usize,
    sensitivity: *mut fmi3Float64,
    n_sensitivity: usize,
) -> fmi3Status {
    call::<M>(c, Fmi3Func::GetDirectionalDerivative, |inst| {
        // SAFETY: the importer passes arrays of the lengths it gives.
        let (u, k, s, out) = unsafe {
            derivative_arrays(
                false,
                (unknowns, n_unknowns),
                (knowns, n_knowns),
                (seed, n_seed),
                (sensitivity, n_sensitivity),
            )
        }?;
        inst.directional_derivative(u, k, s, out)
    })
}

/// The adjoint derivative `sensitivity[j] = sum_i seed[i] * d unknown_i / d known_j`, one
/// directional derivative per known (its column of the Jacobian): exact, and bounded by
/// nKnowns x nUnknowns evaluations of the model's Jacobian rows. Every value reference of both
/// lists is checked before anything is computed, also when the other list is empty, and an FMU
/// without derivatives refuses the call. fmi3OK never comes with a non-finite sensitivity: a
/// weighted sum that overflows is refused, naming the known and the unknown at which it did.
pub unsafe fn get_adjoint_derivative<M: FmuModel>(
    c: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const fmi3Float64,
    n_seed: usize,
    sensitivity: *mut fmi3Float64,
    n_sensitivity: usize,
) -> fmi3Status {
    call::<M>(c, Fmi3Func::GetAdjointDerivative, |inst| {
        // SAFETY: the importer passes arrays of the lengths it gives.
        let (u, k, s, out) = unsafe {
            derivative_arrays(
                true,
                (unknowns, n_unknowns),
                (knowns, n_knowns),
                (seed, n_seed),
                (sensitivity, n_sensitivity),
            )
        }?;
        let (u, k) = inst.derivative_variables(u, k, "providesAdjointDerivatives")?;
        crate::model::check_work(n_knowns as f64 * n_unknowns as f64, || {
            (
                "Jacobian entries".into(),
                "ask for fewer knowns or unknowns per call".into(),
            )
        })
        .map_err(error)?;
        let name = |i: usize| M::INFO.variables[i].name;
        if let Some((i, x)) = s.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(error(format!(
                "seed[{i}] = {x} for \"{}\" is not finite",
                name(u[i])
            )));
        }
        let mut column = vec![0.0; u.len()];
        let mut sums = vec![0.0; k.len()];
        for (j, &known) in k.iter().enumerate() {
            inst.derivatives_of(&u, &[known], &[1.0], &mut column)?;
            for (i, (&d, &w)) in column.iter().zip(s).enumerate() {
                sums[j] += d * w;
                if !sums[j].is_finite() {
                    return Err(error(format!(
                        "the sensitivity for \"{}\" is {}: adding seed[{i}] = {w} times \
                         d \"{}\" / d \"{}\" = {d} leaves the range of a Float64 (use smaller seeds)",
                        name(known),
                        sums[j],
                        name(u[i]),
                        name(known)
                    )));
                }
            }
        }
        out.copy_from_slice(&sums);
        Ok(())
    })
}
