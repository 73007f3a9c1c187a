//! Each FMI version's messages speak that version: no log line of an FMI 3.0 instance (errors,
//! events, calls) and no LogCategories description of an FMI 3.0 modelDescription.xml names an
//! FMI 2.0 function, type, status or state (`fmi2…`, Step Complete), and no FMI 2.0 message names
//! an FMI 3.0 one. The messages come from a broad set of refused calls through the packaged
//! libraries of both versions: every function in several states with zeroed arguments, and the
//! refusals whose messages name other functions (stop time, tolerance, Integer range, state
//! machine, settable variables, FMU states, derivatives).

use crate::common;
use crate::common::fmi3 as common3;

use common::per_fmu;
use common::raw::{Api, Raw};
use common::state_bytes::{layout, recompute_checksum};
use common3::{token, Api3, Raw3};
use fmu_build::registry::Fmu;
use fmu_export::tooling::fmi2::ffi::*;
use fmu_export::tooling::fmi3::fsm::{Fmi3Func, ALL_FMI3_FUNCS};
use fmu_export::{Causality, VarType, Variability};
use std::io::Read;

/// Words of FMI 2.0 that an FMI 3.0 message must not use (FMI 3.0 calls the state Step Mode).
const FMI2_WORDS: &[&str] = &["fmi2", "StepComplete"];
/// Words of FMI 3.0 that an FMI 2.0 message must not use.
const FMI3_WORDS: &[&str] = &["fmi3", "Float64", "StepMode"];

fn kinds(f: &Fmu) -> Vec<bool> {
    [(true, f.info.co_simulation), (false, f.info.model_exchange)]
        .into_iter()
        .filter_map(|(cs, has)| has.then_some(cs))
        .collect()
}

/// The messages among `log` that use one of `words`.
fn offending(log: &[String], words: &[&str]) -> Vec<String> {
    log.iter()
        .filter(|m| words.iter().any(|w| m.contains(w)))
        .cloned()
        .collect()
}

/// The first value reference of an Int32 (Integer) variable whose stored value may be forged in
/// a state, if the FMU has one.
fn integer_parameter(f: &Fmu) -> Option<u32> {
    f.info
        .variables
        .iter()
        .position(|v| v.ty == VarType::Integer && v.causality == Causality::Parameter)
        .map(|i| i as u32)
}

fn fixed_parameter(f: &Fmu) -> u32 {
    f.info
        .variables
        .iter()
        .position(|v| {
            v.ty == VarType::Real
                && v.causality == Causality::Parameter
                && v.variability == Variability::Fixed
        })
        .unwrap() as u32
}

/// `bytes` with the stored value of `vr` replaced by `x` and the checksum recomputed.
fn forged(bytes: &[u8], f: &Fmu, vr: u32, x: f64) -> Vec<u8> {
    let l = layout(bytes, f.info.variables.len()).unwrap();
    let mut out = bytes.to_vec();
    let at = l.values.start + 8 * vr as usize;
    out[at..at + 8].copy_from_slice(&x.to_le_bytes());
    recompute_checksum(&mut out);
    out
}

fn fmi3_messages(f: &Fmu) -> Result<Vec<String>, String> {
    let api = Api3::load(f)?;
    let tok = token(f);
    let t0 = f.info.default_experiment.start;
    let h = f.test.step;
    let mut log: Vec<String> = Vec::new();
    let new = |cs: bool| {
        let r = Raw3::instantiate(&api, f, cs, &tok, None, true);
        assert!(!r.inst.is_null(), "{:?}", r.log());
        r
    };
    let mut keep = |r: &Raw3| log.extend(r.log().into_iter().map(|l| l.message));
    for cs in kinds(f) {
        // Every function with zeroed arguments, before and after initialization and after
        // termination.
        for stage in 0..3 {
            for func in ALL_FMI3_FUNCS {
                if matches!(
                    func,
                    Fmi3Func::GetVersion
                        | Fmi3Func::FreeInstance
                        | Fmi3Func::InstantiateModelExchange
                        | Fmi3Func::InstantiateCoSimulation
                        | Fmi3Func::InstantiateScheduledExecution
                ) {
                    continue;
                }
                let r = new(cs);
                if stage > 0 {
                    r.init(t0);
                }
                if stage > 1 {
                    // SAFETY: a live instance.
                    unsafe { (api.fmi3Terminate)(r.inst) };
                }
                // SAFETY: a live instance not freed by the call; NULL arrays with length 0.
                unsafe { api.call_zeroed(func.name(), r.inst) };
                keep(&r);
            }
        }
        // A non-finite stop time, a negative tolerance.
        let r = new(cs);
        // SAFETY: a live instance.
        unsafe { (api.fmi3EnterInitializationMode)(r.inst, false, 0.0, t0, true, f64::NAN) };
        keep(&r);
        let r = new(cs);
        // SAFETY: a live instance.
        unsafe { (api.fmi3EnterInitializationMode)(r.inst, true, -1.0, t0, false, 0.0) };
        keep(&r);
        // A fixed parameter after initialization; an unknown value reference; a Float64 as Int32.
        let r = new(cs);
        r.init(t0);
        r.set_f64(&[fixed_parameter(f)], &[1.0]);
        keep(&r);
        let r = new(cs);
        r.init(t0);
        r.get_f64(&[u32::MAX - 7]);
        keep(&r);
        let r = new(cs);
        r.init(t0);
        let mut i = [0i32];
        let real = fixed_parameter(f);
        // SAFETY: a live instance and arrays of the lengths passed.
        unsafe { (api.fmi3GetInt32)(r.inst, &real, 1, i.as_mut_ptr(), 1) };
        keep(&r);
        // Derivatives: an unknown value reference, and an FMU without them.
        for adjoint in [false, true] {
            let r = new(cs);
            r.init(t0);
            let (u, k, seed, mut out) = ([u32::MAX - 7], [real], [1.0], [0.0]);
            let g = if adjoint {
                api.fmi3GetAdjointDerivative
            } else {
                api.fmi3GetDirectionalDerivative
            };
            // SAFETY: a live instance and one-element arrays.
            unsafe {
                g(
                    r.inst,
                    u.as_ptr(),
                    1,
                    k.as_ptr(),
                    1,
                    seed.as_ptr(),
                    1,
                    out.as_mut_ptr(),
                    1,
                )
            };
            keep(&r);
        }
        // FMU states: a forged Integer out of range, a parameter out of its range, a state of
        // the other interface.
        let r = new(cs);
        r.init(t0);
        let bytes = r.serialized()?;
        if let Some(vr) = integer_parameter(f) {
            let r2 = new(cs);
            r2.init(t0);
            r2.restore(&forged(&bytes, f, vr, 3e9));
            keep(&r2);
        }
        let r2 = new(cs);
        r2.init(t0);
        r2.restore(&forged(&bytes, f, fixed_parameter(f), f64::INFINITY));
        keep(&r2);
        if kinds(f).len() == 2 {
            let other = new(!cs);
            other.init(t0);
            other.restore(&bytes);
            keep(&other);
        }
        keep(&r);
        if cs {
            // A step past the stop time.
            let r = new(true);
            // SAFETY: a live instance.
            unsafe {
                (api.fmi3EnterInitializationMode)(r.inst, false, 0.0, t0, true, t0 + h);
                (api.fmi3ExitInitializationMode)(r.inst);
            }
            r.do_step(t0, 2.0 * h);
            keep(&r);
            // Steps too long for one call.
            let r = new(true);
            r.init(t0);
            r.do_step(t0, 1e9);
            keep(&r);
        } else {
            // Wrong vector lengths and non-finite states and times.
            let r = new(false);
            r.init(t0);
            let mut x = [0.0; 64];
            // SAFETY: a live instance and arrays longer than the lengths passed.
            unsafe {
                (api.fmi3GetContinuousStates)(r.inst, x.as_mut_ptr(), 63);
                (api.fmi3GetEventIndicators)(r.inst, x.as_mut_ptr(), 63);
                (api.fmi3EnterContinuousTimeMode)(r.inst);
            }
            keep(&r);
            let r = new(false);
            r.init(t0);
            // SAFETY: a live instance.
            unsafe {
                (api.fmi3EnterContinuousTimeMode)(r.inst);
                (api.fmi3SetTime)(r.inst, f64::INFINITY);
            }
            keep(&r);
        }
    }
    // The LogCategories of the FMI 3.0 modelDescription.xml.
    let path = common3::fmu3_path(f)?;
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&path).map_err(|e| e.to_string())?)
        .map_err(|e| e.to_string())?;
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .map_err(|e| e.to_string())?
        .read_to_string(&mut xml)
        .map_err(|e| e.to_string())?;
    let cats = xml
        .split("<LogCategories>")
        .nth(1)
        .and_then(|s| s.split("</LogCategories>").next())
        .ok_or("no LogCategories")?;
    log.push(cats.to_string());
    Ok(log)
}

fn fmi2_messages(f: &Fmu) -> Result<Vec<String>, String> {
    let api = Api::load(&common::library(f)?)?;
    let t0 = f.info.default_experiment.start;
    let h = f.test.step;
    let mut log: Vec<String> = Vec::new();
    let mut keep = |r: &Raw| log.extend(r.log().into_iter().map(|l| l.message));
    let on = |r: &Raw| {
        // SAFETY: a live instance; no categories means all of them.
        unsafe { (r.api.fmi2SetDebugLogging)(r.c, fmi2True, 0, std::ptr::null()) };
    };
    for cs in kinds(f) {
        let new = || {
            let r = Raw::new(&api, f, cs);
            on(&r);
            r
        };
        let r = new();
        // SAFETY: a live instance and arrays of at least the lengths passed.
        unsafe { (api.fmi2SetupExperiment)(r.c, fmi2False, 0.0, t0, fmi2True, f64::NAN) };
        keep(&r);
        let r = new();
        r.init(t0);
        r.set_real(&[fixed_parameter(f)], &[1.0]);
        r.get_real(&[u32::MAX - 7]);
        keep(&r);
        let r = new();
        r.init(t0);
        let (u, k, seed, mut out) = ([u32::MAX - 7], [fixed_parameter(f)], [1.0], [0.0]);
        // SAFETY: a live instance and arrays of at least the lengths passed.
        unsafe {
            (api.fmi2GetDirectionalDerivative)(
                r.c,
                u.as_ptr(),
                1,
                k.as_ptr(),
                1,
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        keep(&r);
        let r = new();
        r.init(t0);
        let bytes = r.serialized()?;
        if let Some(vr) = integer_parameter(f) {
            let r2 = new();
            r2.init(t0);
            r2.restore(&forged(&bytes, f, vr, 3e9));
            keep(&r2);
        }
        let r2 = new();
        r2.init(t0);
        r2.restore(&forged(&bytes, f, fixed_parameter(f), f64::INFINITY));
        keep(&r2);
        keep(&r);
        if cs {
            let r = new();
            // SAFETY: a live instance and arrays of at least the lengths passed.
            unsafe {
                (api.fmi2SetupExperiment)(r.c, fmi2False, 0.0, t0, fmi2True, t0 + h);
                (api.fmi2EnterInitializationMode)(r.c);
                (api.fmi2ExitInitializationMode)(r.c);
            }
            r.do_step(t0, 2.0 * h);
            r.do_step(t0, 1e9);
            keep(&r);
        } else {
            let r = new();
            r.init(t0);
            let mut x = [0.0; 64];
            // SAFETY: a live instance and arrays of at least the lengths passed.
            unsafe {
                (api.fmi2GetContinuousStates)(r.c, x.as_mut_ptr(), 63);
                (api.fmi2EnterContinuousTimeMode)(r.c);
                (api.fmi2SetTime)(r.c, f64::INFINITY);
            }
            keep(&r);
        }
    }
    log.push(fmu_export::tooling::fmi2::xml::model_description(f.info)?);
    Ok(log)
}

per_fmu!(fmi3_messages_use_no_fmi2_words, |f| {
    let log = fmi3_messages(f)?;
    // The sweep must have produced messages, or the check proves nothing.
    if log.len() < 100 {
        return Err(format!("only {} messages: {log:?}", log.len()));
    }
    let bad = offending(&log, FMI2_WORDS);
    if bad.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{} of {} FMI 3.0 messages use FMI 2.0 words:\n  {}",
            bad.len(),
            log.len(),
            bad.join("\n  ")
        ))
    }
});

per_fmu!(fmi2_messages_use_no_fmi3_words, |f| {
    let log = fmi2_messages(f)?;
    if log.len() < 5 {
        return Err(format!("only {} messages: {log:?}", log.len()));
    }
    let bad = offending(&log, FMI3_WORDS);
    if bad.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "FMI 2.0 messages use FMI 3.0 words:\n  {}",
            bad.join("\n  ")
        ))
    }
});
