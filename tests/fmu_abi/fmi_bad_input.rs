//! Bad input through the C symbols of every FMU of the registry: each is
//! answered with an error and a log line, never a crash.

use crate::common;

use common::raw::{instantiate, Api, LogSink2, Raw};
use common::{library, oscillator, per_fmu};
use fmu_export::tooling::fmi2::ffi::*;
use fmu_export::tooling::fmi2::xml;
use fmu_export::{Causality, VarType};
use std::ffi::CString;
use std::ptr::{null, null_mut};

const OK: fmi2Status = fmi2Status::fmi2OK;
const ERR: fmi2Status = fmi2Status::fmi2Error;

fn load(f: &fmu_build::registry::Fmu) -> Result<Api, String> {
    Api::load(&library(f)?)
}

/// Co-Simulation if the FMU has it, else Model Exchange.
fn kind(f: &fmu_build::registry::Fmu) -> bool {
    f.info.co_simulation
}

fn expect(what: &str, got: fmi2Status, want: fmi2Status) -> Result<(), String> {
    if got == want {
        Ok(())
    } else {
        Err(format!("{what}: got {got:?}, expected {want:?}"))
    }
}

/// `status` must be fmi2Error and the last log line must contain every piece of `words`.
fn refused(what: &str, r: &Raw, status: fmi2Status, words: &[&str]) -> Result<(), String> {
    expect(what, status, ERR)?;
    let msg = r.last_message();
    if words.iter().all(|w| msg.contains(w)) {
        Ok(())
    } else {
        Err(format!("{what}: log line {msg:?} should mention {words:?}"))
    }
}

per_fmu!(
    instantiate_refuses_wrong_guid_type_callbacks_and_name,
    |f| {
        let api = load(f)?;
        let guid = xml::guid(f.info)?;
        let sink = LogSink2::default();
        let ty = if kind(f) {
            fmi2CoSimulation
        } else {
            fmi2ModelExchange
        };
        if !instantiate(
            &api,
            "x",
            ty,
            "{00000000-0000-0000-0000-000000000000}",
            None,
            &sink,
        )
        .is_null()
        {
            return Err("wrong GUID accepted".into());
        }
        if !instantiate(&api, "x", 7, &guid, None, &sink).is_null() {
            return Err("fmuType 7 accepted".into());
        }
        if !instantiate(&api, "", ty, &guid, None, &sink).is_null() {
            return Err("empty instance name accepted".into());
        }
        let unsupported = if !f.info.model_exchange {
            Some(fmi2ModelExchange)
        } else if !f.info.co_simulation {
            Some(fmi2CoSimulation)
        } else {
            None
        };
        if let Some(t) = unsupported {
            if !instantiate(&api, "x", t, &guid, None, &sink).is_null() {
                return Err(format!("unsupported fmuType {t} accepted"));
            }
        }
        let log = sink.take();
        for needle in [
            "does not match",
            "unknown fmuType 7",
            "instanceName is empty",
        ] {
            if !log
                .iter()
                .any(|l| l.message.contains(needle) && l.status == ERR)
            {
                return Err(format!("no error logged containing {needle:?}: {log:?}"));
            }
        }
        // NULL callbacks and a NULL logger: NULL, and nothing to log to.
        let name = CString::new("x").unwrap();
        let g = CString::new(guid).unwrap();
        // SAFETY: valid strings; the NULL callback pointer is what is being tested.
        let c =
            unsafe { (api.fmi2Instantiate)(name.as_ptr(), ty, g.as_ptr(), null(), null(), 0, 0) };
        if !c.is_null() {
            return Err("NULL callbacks accepted".into());
        }
        let mut cb = common::raw::callbacks2(&sink);
        cb.logger = None;
        // SAFETY: as above, with a NULL logger.
        let c = unsafe { (api.fmi2Instantiate)(name.as_ptr(), ty, g.as_ptr(), null(), &cb, 0, 0) };
        if !c.is_null() {
            return Err("NULL logger accepted".into());
        }
        Ok(())
    }
);

per_fmu!(illegal_call_sequences_are_refused_and_named, |f| {
    let api = load(f)?;
    let cs = kind(f);
    // Before initialization.
    let r = Raw::new(&api, f, cs);
    if cs {
        refused(
            "doStep before init",
            &r,
            r.do_step(0.0, 0.1),
            &["fmi2DoStep", "illegal call sequence in state Instantiated"],
        )?;
    } else {
        // SAFETY: live instance.
        let s = unsafe { (api.fmi2EnterContinuousTimeMode)(r.c) };
        refused(
            "enterContinuousTimeMode before init",
            &r,
            s,
            &["illegal call sequence in state Instantiated"],
        )?;
    }
    // An ME function on a CS instance (or the other way round) is illegal too.
    let r = Raw::new(&api, f, cs);
    let mut x = [0.0; 1];
    // SAFETY: live instance, valid buffers.
    let s = unsafe {
        if cs {
            (api.fmi2GetContinuousStates)(r.c, x.as_mut_ptr(), 0)
        } else {
            (api.fmi2DoStep)(r.c, 0.0, 0.1, 0)
        }
    };
    refused("wrong interface", &r, s, &["illegal call sequence"])?;
    // Initialization twice.
    let r = Raw::new(&api, f, cs);
    expect("init", r.init(f.info.default_experiment.start), OK)?;
    // SAFETY: live instance.
    let s = unsafe { (api.fmi2EnterInitializationMode)(r.c) };
    let state = if cs { "StepComplete" } else { "EventMode" };
    refused(
        "enterInitializationMode twice",
        &r,
        s,
        &[&format!("illegal call sequence in state {state}")],
    )?;
    // After terminate: set, step and terminate are refused; get is allowed.
    let r = Raw::new(&api, f, cs);
    expect("init", r.init(f.info.default_experiment.start), OK)?;
    // SAFETY: live instance.
    expect("terminate", unsafe { (api.fmi2Terminate)(r.c) }, OK)?;
    if let Some(u) = f
        .info
        .variables
        .iter()
        .position(|v| v.causality == Causality::Input && v.ty == VarType::Real)
    {
        let s = r.set_real(&[u as u32], &[0.0]);
        refused(
            "setReal after terminate",
            &r,
            s,
            &["fmi2SetReal", "illegal call sequence in state Terminated"],
        )?;
    }
    // The Error state only allows inspection, reset and free.
    if cs {
        let s = r.do_step(0.0, 0.1);
        refused(
            "doStep in Error",
            &r,
            s,
            &["illegal call sequence in state Error"],
        )?;
    }
    let out = f
        .info
        .variables
        .iter()
        .position(|v| v.ty == VarType::Real)
        .unwrap_or(0) as u32;
    expect("getReal in Error", r.get_real(&[out]).0, OK)?;
    // SAFETY: live instance.
    expect("reset from Error", unsafe { (api.fmi2Reset)(r.c) }, OK)?;
    expect(
        "init after reset",
        r.init(f.info.default_experiment.start),
        OK,
    )?;
    Ok(())
});

per_fmu!(bad_step_sizes_and_communication_points, |f| {
    if !f.info.co_simulation {
        return Ok(());
    }
    let api = load(f)?;
    let t0 = f.info.default_experiment.start;
    let h = f.test.step;
    for (bad_t, bad_h, words) in [
        (t0, 0.0, vec!["communicationStepSize = 0"]),
        (t0, -h, vec!["must be > 0"]),
        (t0, f64::NAN, vec!["communicationStepSize = NaN"]),
        (
            t0 + 0.5,
            h,
            vec![
                "currentCommunicationPoint",
                "differs from the instance's time",
            ],
        ),
    ] {
        let r = Raw::new(&api, f, true);
        expect("init", r.init(t0), OK)?;
        refused(
            &format!("doStep({bad_t}, {bad_h})"),
            &r,
            r.do_step(bad_t, bad_h),
            &words,
        )?;
    }
    // A communication point within the relative tolerance is accepted, and the last
    // successful time follows the steps.
    let r = Raw::new(&api, f, true);
    expect("init", r.init(t0), OK)?;
    expect("step 1", r.do_step(t0, h), OK)?;
    expect("step 2", r.do_step(t0 + h + 1e-13, h), OK)?;
    let mut t = f64::NAN;
    expect(
        "getRealStatus",
        // SAFETY: live instance, valid out pointer.
        unsafe { (api.fmi2GetRealStatus)(r.c, fmi2LastSuccessfulTime, &mut t) },
        OK,
    )?;
    if (t - (t0 + 2.0 * h)).abs() > 1e-9 {
        return Err(format!(
            "fmi2LastSuccessfulTime = {t}, expected {}",
            t0 + 2.0 * h
        ));
    }
    let mut b = 7;
    expect(
        "getBooleanStatus",
        // SAFETY: as above.
        unsafe { (api.fmi2GetBooleanStatus)(r.c, fmi2Terminated, &mut b) },
        OK,
    )?;
    if b != fmi2False {
        return Err("fmi2Terminated is true".into());
    }
    let mut st = fmi2Status::fmi2Fatal;
    expect(
        "getStatus",
        // SAFETY: as above.
        unsafe { (api.fmi2GetStatus)(r.c, fmi2DoStepStatus, &mut st) },
        OK,
    )?;
    let mut i = 0;
    // SAFETY: as above.
    let s = unsafe { (api.fmi2GetIntegerStatus)(r.c, fmi2DoStepStatus, &mut i) };
    expect("getIntegerStatus", s, fmi2Status::fmi2Discard)
});

per_fmu!(value_reference_and_array_checks, |f| {
    let api = load(f)?;
    let cs = kind(f);
    let n = f.info.variables.len() as u32;
    let r = Raw::new(&api, f, cs);
    expect("init", r.init(f.info.default_experiment.start), OK)?;
    // nvr = 0 with NULL arrays is fine.
    expect(
        "getReal nvr=0",
        // SAFETY: live instance; NULL arrays with length 0 are allowed by FMI.
        unsafe { (api.fmi2GetReal)(r.c, null(), 0, null_mut()) },
        OK,
    )?;
    expect(
        "setReal nvr=0",
        // SAFETY: as above.
        unsafe { (api.fmi2SetReal)(r.c, null(), 0, null()) },
        OK,
    )?;
    expect(
        "getString nvr=0",
        // SAFETY: as above.
        unsafe { (api.fmi2GetString)(r.c, null(), 0, null_mut()) },
        OK,
    )?;
    let real = f
        .info
        .variables
        .iter()
        .position(|v| v.ty == VarType::Real)
        .unwrap_or(0) as u32;
    let r = Raw::new(&api, f, cs);
    expect("init", r.init(f.info.default_experiment.start), OK)?;
    let (s, _) = r.get_real(&[real, n + 5]);
    refused(
        "unknown vr",
        &r,
        s,
        &[&format!("unknown value reference {}", n + 5)],
    )?;
    let r = Raw::new(&api, f, cs);
    expect("init", r.init(f.info.default_experiment.start), OK)?;
    // SAFETY: live instance; the NULL value array with nvr = 1 is the tested error.
    let s = unsafe { (api.fmi2GetReal)(r.c, &real, 1, null_mut()) };
    refused("NULL values", &r, s, &["value is NULL"])?;
    if let Some(i) = f.info.variables.iter().position(|v| v.ty != VarType::Real) {
        let r = Raw::new(&api, f, cs);
        expect("init", r.init(f.info.default_experiment.start), OK)?;
        let (s, _) = r.get_real(&[i as u32]);
        refused(
            "type mismatch",
            &r,
            s,
            &[f.info.variables[i].name, "not Real"],
        )?;
    }
    let r = Raw::new(&api, f, cs);
    expect("init", r.init(f.info.default_experiment.start), OK)?;
    let mut sp: fmi2String = null();
    // SAFETY: live instance, valid arrays of length 1.
    let s = unsafe { (api.fmi2GetString)(r.c, &real, 1, &mut sp) };
    refused("getString", &r, s, &["not a String variable"])?;
    Ok(())
});

per_fmu!(
    forbidden_writes_and_non_finite_values_name_the_variable,
    |f| {
        let api = load(f)?;
        let cs = kind(f);
        let vars = f.info.variables;
        let t0 = f.info.default_experiment.start;
        if let Some(u) = vars
            .iter()
            .position(|v| v.causality == Causality::Input && v.ty == VarType::Real)
        {
            let r = Raw::new(&api, f, cs);
            expect("init", r.init(t0), OK)?;
            let s = r.set_real(&[u as u32], &[f64::NAN]);
            refused("NaN input", &r, s, &[vars[u].name, "not finite"])?;
            let r = Raw::new(&api, f, cs);
            let s = r.set_real(&[u as u32], &[f64::INFINITY]);
            refused("inf input", &r, s, &[vars[u].name, "not finite"])?;
        }
        if let Some(o) = vars.iter().position(|v| {
            v.causality == Causality::Output
                && v.initial == Some(fmu_export::Initial::Calculated)
                && v.ty == VarType::Real
        }) {
            let r = Raw::new(&api, f, cs);
            let s = r.set_real(&[o as u32], &[0.0]);
            refused(
                "set calculated output",
                &r,
                s,
                &[vars[o].name, "cannot set"],
            )?;
        }
        if let Some(p) = vars.iter().position(|v| {
            v.causality == Causality::Parameter
                && v.variability == fmu_export::Variability::Fixed
                && v.ty == VarType::Real
        }) {
            let r = Raw::new(&api, f, cs);
            expect("init", r.init(t0), OK)?;
            let s = r.set_real(&[p as u32], &[vars[p].start]);
            refused(
                "set fixed parameter after init",
                &r,
                s,
                &[vars[p].name, "fixed parameter"],
            )?;
        }
        if let Some(p) = vars.iter().position(|v| {
            v.causality == Causality::Parameter && v.ty == VarType::Real && v.min.is_some()
        }) {
            let r = Raw::new(&api, f, cs);
            let below = vars[p].min.unwrap() - 1.0;
            let s = r.set_real(&[p as u32], &[below]);
            refused(
                "parameter below min",
                &r,
                s,
                &[vars[p].name, "outside its range"],
            )?;
        }
        Ok(())
    }
);

#[test]
fn bad_parameter_is_refused_at_exit_initialization() {
    let f = oscillator();
    let api = load(f).unwrap();
    let r = Raw::new(&api, f, true);
    assert_eq!(r.set_real(&[r.vr("lever")], &[-0.1]), OK, "{:?}", r.log());
    // SAFETY: live instance.
    unsafe {
        assert_eq!((api.fmi2SetupExperiment)(r.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!((api.fmi2EnterInitializationMode)(r.c), OK);
        let s = (api.fmi2ExitInitializationMode)(r.c);
        refused("bad parameter", &r, s, &["lever", "-0.1", "must be > 0"]).unwrap();
    }
}

per_fmu!(
    free_instance_without_terminate_and_reset_rerun_bit_identical,
    |f| {
        if !f.info.co_simulation {
            return Ok(());
        }
        let api = load(f)?;
        {
            let r = Raw::new(&api, f, true);
            expect("init", r.init(f.info.default_experiment.start), OK)?;
            expect(
                "step",
                r.do_step(f.info.default_experiment.start, f.test.step),
                OK,
            )?;
            // dropped here: fmi2FreeInstance straight from StepComplete
        }
        let r = Raw::new(&api, f, true);
        let run = |r: &Raw| -> Result<Vec<u64>, String> {
            expect("init", r.init(f.info.default_experiment.start), OK)?;
            let outs: Vec<u32> = (0..f.info.variables.len())
                .filter(|&i| f.info.variables[i].ty == VarType::Real)
                .map(|i| i as u32)
                .collect();
            let mut bits = Vec::new();
            for k in 0..20 {
                let t = f.info.default_experiment.start + k as f64 * f.test.step;
                expect("step", r.do_step(t, f.test.step), OK)?;
                let (s, v) = r.get_real(&outs);
                expect("get", s, OK)?;
                bits.extend(v.iter().map(|x| x.to_bits()));
            }
            Ok(bits)
        };
        let first = run(&r)?;
        // SAFETY: live instance.
        expect("reset", unsafe { (api.fmi2Reset)(r.c) }, OK)?;
        let second = run(&r)?;
        if first != second {
            return Err("a run after fmi2Reset differs from the first run".into());
        }
        Ok(())
    }
);

#[test]
fn two_instances_in_two_threads_are_independent() {
    let f = oscillator();
    let api = load(f).unwrap();
    let run = |x0: f64| {
        let r = Raw::new(&api, f, true);
        assert_eq!(r.set_real(&[r.vr("x")], &[x0]), OK);
        assert_eq!(r.init(0.0), OK);
        for k in 0..200 {
            assert_eq!(r.do_step(k as f64 * 0.01, 0.01), OK, "{:?}", r.log());
        }
        r.get_real(&[r.vr("x"), r.vr("v")]).1
    };
    let alone = (run(1.0), run(-2.0));
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(|| run(1.0));
        let b = s.spawn(|| run(-2.0));
        (a.join().unwrap(), b.join().unwrap())
    });
    assert_eq!(
        (a, b),
        alone,
        "instances in threads must not influence each other"
    );
    assert_ne!(alone.0, alone.1);
}

per_fmu!(fmu_state_round_trips_and_rejects_bad_bytes, |f| {
    if !f.info.co_simulation {
        return Ok(());
    }
    let api = load(f)?;
    let h = f.test.step;
    let t0 = f.info.default_experiment.start;
    let r = Raw::new(&api, f, true);
    expect("init", r.init(t0), OK)?;
    for k in 0..5 {
        expect("step", r.do_step(t0 + k as f64 * h, h), OK)?;
    }
    let mut st: fmi2FMUstate = null_mut();
    expect(
        "getFMUstate",
        // SAFETY: live instance, valid out pointer.
        unsafe { (api.fmi2GetFMUstate)(r.c, &mut st) },
        OK,
    )?;
    let reals: Vec<u32> = (0..f.info.variables.len() as u32)
        .filter(|&i| f.info.variables[i as usize].ty == VarType::Real)
        .collect();
    let continue_run = |r: &Raw| -> Result<Vec<u64>, String> {
        let mut bits = vec![];
        for k in 5..15 {
            expect("step", r.do_step(t0 + k as f64 * h, h), OK)?;
            bits.extend(r.get_real(&reals).1.iter().map(|x| x.to_bits()));
        }
        Ok(bits)
    };
    let a = continue_run(&r)?;
    // SAFETY: st is a state of this instance.
    expect("setFMUstate", unsafe { (api.fmi2SetFMUstate)(r.c, st) }, OK)?;
    let b = continue_run(&r)?;
    if a != b {
        return Err("restore-and-rerun is not bit-identical".into());
    }
    let mut size = 0usize;
    expect(
        "size",
        // SAFETY: as above.
        unsafe { (api.fmi2SerializedFMUstateSize)(r.c, st, &mut size) },
        OK,
    )?;
    let mut bytes = vec![0 as fmi2Byte; size];
    expect(
        "serialize",
        // SAFETY: buffer of `size` bytes.
        unsafe { (api.fmi2SerializeFMUstate)(r.c, st, bytes.as_mut_ptr(), size) },
        OK,
    )?;
    // A second instance takes the state from the bytes and continues identically.
    let r2 = Raw::new(&api, f, true);
    let mut st2: fmi2FMUstate = null_mut();
    expect(
        "deserialize",
        // SAFETY: buffer of `size` bytes, valid out pointer.
        unsafe { (api.fmi2DeSerializeFMUstate)(r2.c, bytes.as_ptr(), size, &mut st2) },
        OK,
    )?;
    expect(
        "setFMUstate 2",
        // SAFETY: st2 is a state of this FMU.
        unsafe { (api.fmi2SetFMUstate)(r2.c, st2) },
        OK,
    )?;
    let c = continue_run(&r2)?;
    if a != c {
        return Err("a deserialized state does not continue bit-identically".into());
    }
    // Short, corrupted and foreign bytes.
    let mut corrupt = bytes.clone();
    let mid = corrupt.len() / 2;
    corrupt[mid] ^= 0x55;
    let mut foreign = bytes.clone();
    foreign[14] ^= 0x01; // a byte of the GUID, with the checksum fixed up
    let body = foreign.len() - 4;
    let crc = crc32(&foreign[..body]);
    for (d, b) in foreign[body..].iter_mut().zip(crc.to_le_bytes()) {
        *d = b as fmi2Byte;
    }
    let mut longer = bytes.clone();
    longer.push(0);
    for (what, data, words) in [
        ("short", &bytes[..size / 2], vec!["wrong size"]),
        ("tiny", &bytes[..5], vec!["too short"]),
        ("longer", &longer[..], vec!["wrong size"]),
        ("corrupted", &corrupt[..], vec!["corrupted"]),
        ("foreign", &foreign[..], vec!["another FMU"]),
    ] {
        let r3 = Raw::new(&api, f, true);
        let mut s3: fmi2FMUstate = null_mut();
        // SAFETY: buffer of data.len() bytes, valid out pointer.
        let s = unsafe { (api.fmi2DeSerializeFMUstate)(r3.c, data.as_ptr(), data.len(), &mut s3) };
        refused(what, &r3, s, &words)?;
        if !s3.is_null() {
            return Err(format!("{what}: a state was returned"));
        }
    }
    // SAFETY: states of this FMU, freed once; the slot is cleared.
    unsafe {
        expect("free", (api.fmi2FreeFMUstate)(r.c, &mut st), OK)?;
        expect("free 2", (api.fmi2FreeFMUstate)(r2.c, &mut st2), OK)?;
    }
    if !st.is_null() {
        return Err("fmi2FreeFMUstate did not clear the pointer".into());
    }
    Ok(())
});

/// CRC-32 (IEEE), bitwise: the test's own implementation, to forge a consistent checksum.
fn crc32(data: &[fmi2Byte]) -> u32 {
    let mut crc = !0u32;
    for &b in data {
        crc ^= b as u8 as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

#[test]
fn debug_logging_categories_and_percent_escaping() {
    let f = oscillator();
    let api = load(f).unwrap();
    let r = Raw::new(&api, f, true);
    let cats = [CString::new("logEvents").unwrap()];
    let ptrs: Vec<fmi2String> = cats.iter().map(|c| c.as_ptr()).collect();
    assert_eq!(
        // SAFETY: live instance; array of one C string.
        unsafe { (api.fmi2SetDebugLogging)(r.c, fmi2True, 1, ptrs.as_ptr()) },
        OK
    );
    assert_eq!(r.init(0.0), OK);
    let log = r.log();
    assert!(
        log.iter()
            .any(|l| l.category == "logEvents" && l.message.contains("initialized")),
        "{log:?}"
    );
    let bad = [CString::new("100% wrong").unwrap()];
    let ptrs: Vec<fmi2String> = bad.iter().map(|c| c.as_ptr()).collect();
    // SAFETY: as above.
    let s = unsafe { (api.fmi2SetDebugLogging)(r.c, fmi2True, 1, ptrs.as_ptr()) };
    assert_eq!(s, ERR);
    let last = r.sink.last().unwrap();
    assert_eq!(last.category, "logStatusError");
    // The logger receives a printf format: the '%' arrives doubled.
    assert!(last.message.contains("\"100%% wrong\""), "{}", last.message);
}

#[test]
fn resource_location_with_spaces_is_decoded() {
    let f = oscillator();
    let api = load(f).unwrap();
    let guid = xml::guid(f.info).unwrap();
    let sink = LogSink2::default();
    let c = instantiate(
        &api,
        "res",
        fmi2CoSimulation,
        &guid,
        Some("file:///tmp/a%20dir%20with%20spaces/resources"),
        &sink,
    );
    assert!(!c.is_null(), "{:?}", sink.take());
    // SAFETY: live instance.
    unsafe { (api.fmi2FreeInstance)(c) };
    let c = instantiate(
        &api,
        "res",
        fmi2CoSimulation,
        &guid,
        Some("http://example.invalid/x"),
        &sink,
    );
    assert!(c.is_null());
    assert!(sink.take().iter().any(
        |l| l.message.contains("fmuResourceLocation") && l.message.contains("not a file: URI")
    ));
}
