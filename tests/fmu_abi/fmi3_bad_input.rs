//! Bad input through the fmi3* C symbols of every FMU's FMI 3.0 archive (the library unzipped from
//! target/fmu/fmi3/<id>.fmu): NULL instances and arrays, a wrong instantiation token, calls in the
//! wrong state or of the wrong interface, unknown value references, wrong types, non-finite values
//! and the functions the layer does not serve. Each is answered with fmi3Error (instantiation: NULL)
//! and a log line naming the function and the culprit, never a crash (docs/FMI.md, "Validation
//! tests").

use crate::common;
use crate::common::fmi3 as common3;

use common::per_fmu;
use common3::{token, Api3, LogSink3, Raw3, Reply};
use fmu_build::registry::Fmu;
use fmu_export::tooling::fmi3::ffi::*;
use fmu_export::tooling::fmi3::fsm::{Fmi3Func, Fmi3Interface, Fmi3State, ALL_FMI3_FUNCS};
use fmu_export::{Causality, VarType};
use std::ptr::{null, null_mut};

const OK: fmi3Status = fmi3Status::fmi3OK;
const ERR: fmi3Status = fmi3Status::fmi3Error;

/// The interfaces `f` declares: `true` is Co-Simulation.
fn kinds(f: &Fmu) -> Vec<bool> {
    let mut k = Vec::new();
    if f.info.co_simulation {
        k.push(true);
    }
    if f.info.model_exchange {
        k.push(false);
    }
    k
}

fn interface(cs: bool) -> Fmi3Interface {
    if cs {
        Fmi3Interface::CoSimulation
    } else {
        Fmi3Interface::ModelExchange
    }
}

fn expect(what: &str, got: fmi3Status, want: fmi3Status) -> Result<(), String> {
    if got == want {
        Ok(())
    } else {
        Err(format!("{what}: got {got:?}, expected {want:?}"))
    }
}

/// `status` must be fmi3Error and one line logged since the last look must be an fmi3Error
/// line containing every piece of `words`.
fn refused(what: &str, r: &Raw3, status: fmi3Status, words: &[&str]) -> Result<(), String> {
    expect(what, status, ERR)?;
    let log = r.log();
    if log
        .iter()
        .any(|l| l.status == ERR && words.iter().all(|w| l.message.contains(w)))
    {
        Ok(())
    } else {
        Err(format!(
            "{what}: no error logged mentioning {words:?}: {log:?}"
        ))
    }
}

/// The functions the layer exports but does not serve (all of fmu-export's
/// fmi3/entry/unsupported.rs): these must be refused in every state with a message saying so.
const UNSUPPORTED: &[Fmi3Func] = &[
    Fmi3Func::GetFloat32,
    Fmi3Func::GetInt8,
    Fmi3Func::GetUInt8,
    Fmi3Func::GetInt16,
    Fmi3Func::GetUInt16,
    Fmi3Func::GetUInt32,
    Fmi3Func::GetInt64,
    Fmi3Func::GetUInt64,
    Fmi3Func::GetString,
    Fmi3Func::GetBinary,
    Fmi3Func::GetClock,
    Fmi3Func::SetFloat32,
    Fmi3Func::SetInt8,
    Fmi3Func::SetUInt8,
    Fmi3Func::SetInt16,
    Fmi3Func::SetUInt16,
    Fmi3Func::SetUInt32,
    Fmi3Func::SetInt64,
    Fmi3Func::SetUInt64,
    Fmi3Func::SetString,
    Fmi3Func::SetBinary,
    Fmi3Func::SetClock,
    Fmi3Func::GetNumberOfVariableDependencies,
    Fmi3Func::GetVariableDependencies,
    Fmi3Func::EnterConfigurationMode,
    Fmi3Func::ExitConfigurationMode,
    Fmi3Func::GetIntervalDecimal,
    Fmi3Func::GetIntervalFraction,
    Fmi3Func::GetShiftDecimal,
    Fmi3Func::GetShiftFraction,
    Fmi3Func::SetIntervalDecimal,
    Fmi3Func::SetIntervalFraction,
    Fmi3Func::SetShiftDecimal,
    Fmi3Func::SetShiftFraction,
    Fmi3Func::EvaluateDiscreteStates,
    Fmi3Func::GetOutputDerivatives,
    Fmi3Func::ActivateModelPartition,
];

fn is_instantiate(f: Fmi3Func) -> bool {
    matches!(
        f,
        Fmi3Func::InstantiateModelExchange
            | Fmi3Func::InstantiateCoSimulation
            | Fmi3Func::InstantiateScheduledExecution
    )
}

per_fmu!(null_instance_is_refused_by_every_function, |f| {
    let api = Api3::load(f)?;
    for func in ALL_FMI3_FUNCS {
        // SAFETY: a NULL instance and zero arguments; the NULL is what is tested.
        let got = unsafe { api.call_zeroed(func.name(), null_mut()) }
            .ok_or_else(|| format!("{} is not in the loaded API", func.name()))?;
        let want = match func {
            Fmi3Func::GetVersion => Reply::Pointer { null: false },
            Fmi3Func::FreeInstance => Reply::Nothing,
            // NULL name, token and logger.
            _ if is_instantiate(func) => Reply::Pointer { null: true },
            _ => Reply::Status(ERR),
        };
        if got != want {
            return Err(format!(
                "{}(NULL, ...): got {got:?}, expected {want:?}",
                func.name()
            ));
        }
    }
    Ok(())
});

per_fmu!(
    every_function_with_zeroed_arguments_answers_and_names_itself,
    |f| {
        let api = Api3::load(f)?;
        for cs in kinds(f) {
            for func in ALL_FMI3_FUNCS {
                if func == Fmi3Func::GetVersion
                    || func == Fmi3Func::FreeInstance
                    || is_instantiate(func)
                {
                    continue;
                }
                // A fresh instance in Instantiated for every function, so that one call's
                // state change does not decide the next one's answer.
                let r = Raw3::new(&api, f, cs)?;
                r.log();
                // SAFETY: a live instance that is not freed by the call (FreeInstance is
                // skipped); NULL arrays come with length 0, out-pointers are NULL.
                let got = unsafe { api.call_zeroed(func.name(), r.inst) };
                let what = format!("{}{}", func.name(), if cs { " (CS)" } else { " (ME)" });
                let Some(Reply::Status(s)) = got else {
                    return Err(format!("{what}: answered {got:?}"));
                };
                let must_refuse = UNSUPPORTED.contains(&func)
                    || !func.applies_to(interface(cs))
                    || !func.allowed().contains(Fmi3State::Instantiated);
                if must_refuse {
                    let why = if UNSUPPORTED.contains(&func) {
                        "not supported by"
                    } else {
                        "illegal call sequence"
                    };
                    refused(&what, &r, s, &[func.name(), why])?;
                } else if s != OK {
                    // Accepted in this state, so a refusal can only be about the NULL
                    // out-pointers, and must say which function refused.
                    refused(&what, &r, s, &[func.name()])?;
                }
            }
        }
        Ok(())
    }
);

per_fmu!(instantiate_refuses_wrong_token_name_and_interface, |f| {
    let api = Api3::load(f)?;
    for cs in kinds(f) {
        let r = Raw3::with_token(&api, f, cs, "{00000000-0000-0000-0000-000000000000}");
        if !r.inst.is_null() {
            return Err("wrong instantiationToken accepted".into());
        }
        refused(
            "wrong token",
            &r,
            ERR,
            &["instantiationToken", "does not match"],
        )?;
    }
    // An interface the FMU does not declare, and Scheduled Execution (declared by none).
    let sink = Box::<LogSink3>::default();
    let env = sink.env();
    let tok = std::ffi::CString::new(token(f)).unwrap();
    if !f.info.model_exchange {
        // SAFETY: valid strings, a logger writing to `sink` which outlives the call.
        let c = unsafe {
            (api.fmi3InstantiateModelExchange)(
                c"x".as_ptr(),
                tok.as_ptr(),
                null(),
                false,
                false,
                env,
                Some(common3::logger3()),
            )
        };
        if !c.is_null() {
            return Err("Model Exchange instantiated, but not declared".into());
        }
    }
    // SAFETY: as above.
    let c = unsafe {
        (api.fmi3InstantiateScheduledExecution)(
            c"x".as_ptr(),
            tok.as_ptr(),
            null(),
            false,
            false,
            env,
            Some(common3::logger3()),
            None,
            None,
            None,
        )
    };
    if !c.is_null() {
        return Err("Scheduled Execution instantiated".into());
    }
    // An empty instance name.
    // SAFETY: as above.
    let c = unsafe {
        (api.fmi3InstantiateCoSimulation)(
            c"".as_ptr(),
            tok.as_ptr(),
            null(),
            false,
            false,
            false,
            false,
            null(),
            0,
            env,
            Some(common3::logger3()),
            None,
        )
    };
    if !c.is_null() {
        return Err("empty instance name accepted".into());
    }
    let log = sink.take();
    let mut needles = vec![
        vec!["fmi3InstantiateScheduledExecution"],
        vec!["fmi3InstantiateCoSimulation", "instanceName is empty"],
    ];
    if !f.info.model_exchange {
        needles.push(vec!["fmi3InstantiateModelExchange"]);
    }
    for words in needles {
        if !log
            .iter()
            .any(|l| l.status == ERR && words.iter().all(|w| l.message.contains(w)))
        {
            return Err(format!("no error logged mentioning {words:?}: {log:?}"));
        }
    }
    Ok(())
});

per_fmu!(illegal_call_sequences_are_refused_and_named, |f| {
    let api = Api3::load(f)?;
    let t0 = f.info.default_experiment.start;
    for cs in kinds(f) {
        if cs {
            let r = Raw3::new(&api, f, true)?;
            refused(
                "fmi3DoStep before init",
                &r,
                r.do_step(t0, f.test.step),
                &["fmi3DoStep", "illegal call sequence in state Instantiated"],
            )?;
            // A Model Exchange function on a Co-Simulation instance.
            let r = Raw3::new(&api, f, true)?;
            expect("init", r.init(t0), OK)?;
            let mut x = [0.0; 8];
            // SAFETY: a live instance and a buffer of the length passed.
            let s = unsafe { (api.fmi3GetContinuousStates)(r.inst, x.as_mut_ptr(), 0) };
            refused(
                "fmi3GetContinuousStates on CS",
                &r,
                s,
                &["fmi3GetContinuousStates", "not a function of Co-Simulation"],
            )?;
            // SAFETY: a live instance.
            let s = unsafe { (api.fmi3SetTime)(r.inst, t0) };
            refused("fmi3SetTime in Error", &r, s, &["fmi3SetTime"])?;
        } else {
            let r = Raw3::new(&api, f, false)?;
            // SAFETY: a live instance.
            let s = unsafe { (api.fmi3EnterContinuousTimeMode)(r.inst) };
            refused(
                "fmi3EnterContinuousTimeMode before init",
                &r,
                s,
                &[
                    "fmi3EnterContinuousTimeMode",
                    "illegal call sequence in state Instantiated",
                ],
            )?;
            let r = Raw3::new(&api, f, false)?;
            expect("init", r.init(t0), OK)?;
            refused(
                "fmi3DoStep on ME",
                &r,
                r.do_step(t0, 0.1),
                &["fmi3DoStep", "not a function of Model Exchange"],
            )?;
        }
        // Initialization twice, and after terminate: set and step refused, get allowed.
        let r = Raw3::new(&api, f, cs)?;
        expect("init", r.init(t0), OK)?;
        // SAFETY: a live instance.
        let s = unsafe { (api.fmi3EnterInitializationMode)(r.inst, false, 0.0, t0, false, 0.0) };
        let state = if cs { "StepMode" } else { "EventMode" };
        refused(
            "fmi3EnterInitializationMode twice",
            &r,
            s,
            &[
                "fmi3EnterInitializationMode",
                &format!("illegal call sequence in state {state}"),
            ],
        )?;
        let r = Raw3::new(&api, f, cs)?;
        expect("init", r.init(t0), OK)?;
        // SAFETY: a live instance.
        expect("terminate", unsafe { (api.fmi3Terminate)(r.inst) }, OK)?;
        if let Some(u) = f
            .info
            .variables
            .iter()
            .position(|v| v.causality == Causality::Input && v.ty == VarType::Real)
        {
            refused(
                "fmi3SetFloat64 after terminate",
                &r,
                r.set_f64(&[u as u32], &[0.0]),
                &[
                    "fmi3SetFloat64",
                    "illegal call sequence in state Terminated",
                ],
            )?;
            // The refusal moved the instance to Error; reading is still allowed there.
            let (s, _) = r.get_f64(&[u as u32]);
            expect("fmi3GetFloat64 in Error", s, OK)?;
            expect(
                "fmi3Reset from Error",
                // SAFETY: a live instance.
                unsafe { (api.fmi3Reset)(r.inst) },
                OK,
            )?;
            expect("init after reset", r.init(t0), OK)?;
        }
    }
    Ok(())
});

per_fmu!(
    unknown_references_wrong_types_and_null_arrays_name_the_culprit,
    |f| {
        let api = Api3::load(f)?;
        let t0 = f.info.default_experiment.start;
        let n = f.info.variables.len() as u32;
        let real = f
            .info
            .variables
            .iter()
            .position(|v| v.ty == VarType::Real)
            .ok_or("no Float64 variable")? as u32;
        for cs in kinds(f) {
            let fresh = || -> Result<Raw3, String> {
                let r = Raw3::new(&api, f, cs)?;
                expect("init", r.init(t0), OK)?;
                r.log();
                Ok(r)
            };
            let r = fresh()?;
            refused(
                "unknown vr",
                &r,
                r.get_f64(&[real, n + 5]).0,
                &[
                    "fmi3GetFloat64",
                    &format!("unknown value reference {}", n + 5),
                ],
            )?;
            let r = fresh()?;
            // SAFETY: a live instance; the NULL values array with nValues = 1 is the error.
            let s = unsafe { (api.fmi3GetFloat64)(r.inst, &real, 1, null_mut(), 1) };
            refused(
                "NULL values",
                &r,
                s,
                &["fmi3GetFloat64", "values is NULL, but its length is 1"],
            )?;
            let r = fresh()?;
            let x = [0.0];
            // SAFETY: a live instance; the NULL valueReferences with nValueReferences = 1.
            let s = unsafe { (api.fmi3SetFloat64)(r.inst, null(), 1, x.as_ptr(), 1) };
            refused(
                "NULL valueReferences",
                &r,
                s,
                &["fmi3SetFloat64", "valueReferences is NULL"],
            )?;
            let r = fresh()?;
            let mut out = [0.0; 2];
            // SAFETY: a live instance, arrays of at least the lengths passed; nValues (2)
            // differs from nValueReferences (1) for scalar variables.
            let s = unsafe { (api.fmi3GetFloat64)(r.inst, &real, 1, out.as_mut_ptr(), 2) };
            refused(
                "nValues mismatch",
                &r,
                s,
                &["fmi3GetFloat64", "nValues = 2"],
            )?;
            // A Float64 variable read as Int32 and as Boolean.
            let r = fresh()?;
            let mut i = [0i32];
            // SAFETY: a live instance and arrays of the lengths passed.
            let s = unsafe { (api.fmi3GetInt32)(r.inst, &real, 1, i.as_mut_ptr(), 1) };
            let name = f.info.variables[real as usize].name;
            refused("Float64 as Int32", &r, s, &["fmi3GetInt32", name])?;
            let r = fresh()?;
            let mut b = [false];
            // SAFETY: as above.
            let s = unsafe { (api.fmi3GetBoolean)(r.inst, &real, 1, b.as_mut_ptr(), 1) };
            refused("Float64 as Boolean", &r, s, &["fmi3GetBoolean", name])?;
            // Valid arguments to functions of types the FMU has none of.
            let r = fresh()?;
            let mut x32 = [0f32];
            // SAFETY: a live instance and arrays of the lengths passed.
            let s = unsafe { (api.fmi3GetFloat32)(r.inst, &real, 1, x32.as_mut_ptr(), 1) };
            refused(
                "fmi3GetFloat32",
                &r,
                s,
                &["fmi3GetFloat32", "not supported by", f.info.name, "Float32"],
            )?;
            let r = fresh()?;
            let mut clock = [false];
            // SAFETY: as above.
            let s = unsafe { (api.fmi3GetClock)(r.inst, &real, 1, clock.as_mut_ptr()) };
            refused("fmi3GetClock", &r, s, &["fmi3GetClock", "no clocks"])?;
            if !cs {
                // Model Exchange state arrays: NULL with the right length, and a wrong length.
                let r = fresh()?;
                let mut nx = usize::MAX;
                // SAFETY: a live instance and a pointer to a local.
                let s = unsafe { (api.fmi3GetNumberOfContinuousStates)(r.inst, &mut nx) };
                expect("fmi3GetNumberOfContinuousStates", s, OK)?;
                if nx > 0 {
                    // SAFETY: a live instance; the NULL array of length nx is the error.
                    let s = unsafe { (api.fmi3GetContinuousStates)(r.inst, null_mut(), nx) };
                    refused(
                        "NULL continuous states",
                        &r,
                        s,
                        &["fmi3GetContinuousStates", "is NULL"],
                    )?;
                    let r = fresh()?;
                    let mut x = vec![0.0; nx + 1];
                    // SAFETY: a live instance and an array of the length passed.
                    let s = unsafe {
                        (api.fmi3GetContinuousStateDerivatives)(r.inst, x.as_mut_ptr(), nx + 1)
                    };
                    refused(
                        "derivatives of a wrong length",
                        &r,
                        s,
                        &["fmi3GetContinuousStateDerivatives", &format!("{}", nx + 1)],
                    )?;
                }
            }
        }
        Ok(())
    }
);

per_fmu!(non_finite_values_and_bad_steps_name_the_culprit, |f| {
    let api = Api3::load(f)?;
    let t0 = f.info.default_experiment.start;
    let vars = f.info.variables;
    for cs in kinds(f) {
        if let Some(u) = vars
            .iter()
            .position(|v| v.causality == Causality::Input && v.ty == VarType::Real)
        {
            for bad in [f64::NAN, f64::INFINITY] {
                let r = Raw3::new(&api, f, cs)?;
                expect("init", r.init(t0), OK)?;
                refused(
                    &format!("input = {bad}"),
                    &r,
                    r.set_f64(&[u as u32], &[bad]),
                    &["fmi3SetFloat64", vars[u].name, "not finite"],
                )?;
            }
        }
        if !cs {
            let r = Raw3::new(&api, f, false)?;
            expect("init", r.init(t0), OK)?;
            expect(
                "continuous time",
                // SAFETY: a live instance.
                unsafe { (api.fmi3EnterContinuousTimeMode)(r.inst) },
                OK,
            )?;
            // SAFETY: a live instance.
            let s = unsafe { (api.fmi3SetTime)(r.inst, f64::NAN) };
            refused("fmi3SetTime(NaN)", &r, s, &["fmi3SetTime", "NaN"])?;
            continue;
        }
        let h = f.test.step;
        for (bad_t, bad_h, word) in [
            (t0, 0.0, "communicationStepSize = 0"),
            (t0, -h, "must be > 0"),
            (t0, f64::NAN, "communicationStepSize = NaN"),
            (t0 + 0.5, h, "currentCommunicationPoint"),
        ] {
            let r = Raw3::new(&api, f, true)?;
            expect("init", r.init(t0), OK)?;
            refused(
                &format!("fmi3DoStep({bad_t}, {bad_h})"),
                &r,
                r.do_step(bad_t, bad_h),
                &["fmi3DoStep", word],
            )?;
        }
        // NULL out-pointers of fmi3DoStep.
        let r = Raw3::new(&api, f, true)?;
        expect("init", r.init(t0), OK)?;
        // SAFETY: a live instance; the NULL out-pointers are the error.
        let s = unsafe {
            (api.fmi3DoStep)(
                r.inst,
                t0,
                h,
                true,
                null_mut(),
                null_mut(),
                null_mut(),
                null_mut(),
            )
        };
        refused("fmi3DoStep NULL outputs", &r, s, &["fmi3DoStep", "is NULL"])?;
    }
    Ok(())
});

per_fmu!(foreign_fake_and_corrupt_fmu_states_are_refused, |f| {
    let api = Api3::load(f)?;
    let t0 = f.info.default_experiment.start;
    let cs = kinds(f)[0];
    let r = Raw3::new(&api, f, cs)?;
    expect("init", r.init(t0), OK)?;
    let mut own: fmi3FMUState = null_mut();
    expect(
        "fmi3GetFMUState",
        // SAFETY: a live instance and a pointer to a NULL state variable (a new state).
        unsafe { (api.fmi3GetFMUState)(r.inst, &mut own) },
        OK,
    )?;
    if own.is_null() {
        return Err("fmi3GetFMUState gave NULL".into());
    }
    // A state of another FMU (another library of this layer) and a fake one.
    let other = common::registry()
        .iter()
        .find(|g| g.info.name != f.info.name)
        .ok_or("the registry has one FMU only")?;
    let api_other = Api3::load(other)?;
    let o = Raw3::new(&api_other, other, kinds(other)[0])?;
    expect(
        "init other",
        o.init(other.info.default_experiment.start),
        OK,
    )?;
    let mut foreign: fmi3FMUState = null_mut();
    // SAFETY: as above, on the other FMU's instance.
    let s = unsafe { (api_other.fmi3GetFMUState)(o.inst, &mut foreign) };
    expect("fmi3GetFMUState (other FMU)", s, OK)?;
    let mut fake = [0u64; 64];
    for (what, state) in [
        (other.info.name, foreign),
        ("a fake", fake.as_mut_ptr() as fmi3FMUState),
    ] {
        let r = Raw3::new(&api, f, cs)?;
        expect("init", r.init(t0), OK)?;
        r.log();
        // SAFETY: a live instance; the state points to readable memory that is not one of
        // this FMU's states, which is what is tested.
        let s = unsafe { (api.fmi3SetFMUState)(r.inst, state) };
        refused(
            &format!("fmi3SetFMUState with {what} state"),
            &r,
            s,
            &["fmi3SetFMUState", "not created by this FMU"],
        )?;
    }
    // SAFETY: the other FMU's own state, freed once by its library.
    let s = unsafe { (api_other.fmi3FreeFMUState)(o.inst, &mut foreign) };
    expect("fmi3FreeFMUState (other FMU)", s, OK)?;
    // Serialization into a buffer one byte short, and garbage to deserialize.
    let r2 = Raw3::new(&api, f, cs)?;
    expect("init", r2.init(t0), OK)?;
    let mut n = 0usize;
    // SAFETY: a live instance, this FMU's state and a pointer to a local.
    let s = unsafe { (api.fmi3SerializedFMUStateSize)(r2.inst, own, &mut n) };
    expect("fmi3SerializedFMUStateSize", s, OK)?;
    if n == 0 {
        return Err("serialized size 0".into());
    }
    let mut buf = vec![0u8; n];
    r2.log();
    // SAFETY: a buffer of at least the length passed.
    let s = unsafe { (api.fmi3SerializeFMUState)(r2.inst, own, buf.as_mut_ptr(), n - 1) };
    refused(
        "fmi3SerializeFMUState one byte short",
        &r2,
        s,
        &["fmi3SerializeFMUState"],
    )?;
    let r3 = Raw3::new(&api, f, cs)?;
    expect("init", r3.init(t0), OK)?;
    // SAFETY: as above, with the right length.
    let s = unsafe { (api.fmi3SerializeFMUState)(r3.inst, own, buf.as_mut_ptr(), n) };
    expect("fmi3SerializeFMUState", s, OK)?;
    for (what, bytes) in [
        (
            "garbage",
            (0..n).map(|k| (k * 37 % 251) as u8).collect::<Vec<u8>>(),
        ),
        ("a truncated state", buf[..n / 2].to_vec()),
    ] {
        let mut out: fmi3FMUState = null_mut();
        r3.log();
        // SAFETY: a live instance, `bytes.len()` bytes, a pointer to a NULL state variable.
        let s = unsafe {
            (api.fmi3DeserializeFMUState)(r3.inst, bytes.as_ptr(), bytes.len(), &mut out)
        };
        if s == OK {
            return Err(format!("fmi3DeserializeFMUState accepted {what}"));
        }
        refused(
            &format!("fmi3DeserializeFMUState of {what}"),
            &r3,
            s,
            &["fmi3DeserializeFMUState"],
        )?;
        if !out.is_null() {
            return Err(format!("{what}: a refused deserialization wrote a state"));
        }
    }
    // Freeing a NULL state is ignored (FMI 3.0, fmi3FreeFMUState); then the real one.
    let r4 = Raw3::new(&api, f, cs)?;
    let mut none: fmi3FMUState = null_mut();
    expect(
        "fmi3FreeFMUState(NULL state)",
        // SAFETY: a live instance and a pointer to a NULL state variable.
        unsafe { (api.fmi3FreeFMUState)(r4.inst, &mut none) },
        OK,
    )?;
    expect(
        "fmi3FreeFMUState",
        // SAFETY: the state of `r`, freed once, by it.
        unsafe { (api.fmi3FreeFMUState)(r.inst, &mut own) },
        OK,
    )?;
    if !own.is_null() {
        return Err("fmi3FreeFMUState did not clear the state variable".into());
    }
    Ok(())
});

/// One value reference at the very end of a readable page, the next page inaccessible: a body
/// that reads past the first element faults at once.
struct EndOfPage {
    base: *mut libc::c_void,
    len: usize,
    at: *mut u32,
}

impl EndOfPage {
    fn new(vr: u32) -> EndOfPage {
        // SAFETY: sysconf has no preconditions.
        let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) } as usize;
        let len = 2 * page;
        // SAFETY: an anonymous private mapping with no address hint.
        let base = unsafe {
            libc::mmap(
                std::ptr::null_mut(),
                len,
                libc::PROT_READ | libc::PROT_WRITE,
                libc::MAP_PRIVATE | libc::MAP_ANONYMOUS,
                -1,
                0,
            )
        };
        assert_ne!(base, libc::MAP_FAILED);
        // SAFETY: the second page lies inside the mapping.
        let rc = unsafe { libc::mprotect((base as usize + page) as *mut _, page, libc::PROT_NONE) };
        assert_eq!(rc, 0);
        let at = (base as usize + page - 4) as *mut u32;
        // SAFETY: the last four bytes of the first, writable page.
        unsafe { at.write(vr) };
        EndOfPage { base, len, at }
    }
}

impl Drop for EndOfPage {
    fn drop(&mut self) {
        // SAFETY: the mapping made in `new`, unmapped once.
        unsafe { libc::munmap(self.base, self.len) };
    }
}

per_fmu!(impossible_counts_stop_at_the_first_bad_reference, |f| {
    // nValueReferences = nValues = 2^31 with arrays of one element whose value reference is
    // unknown (or of another type): refused at that first reference, nothing read past it.
    let api = Api3::load(f)?;
    let n = 1usize << 31;
    let unknown = u32::MAX - 3;
    let real = f
        .info
        .variables
        .iter()
        .position(|v| v.ty == VarType::Real)
        .ok_or("no Float64 variable")? as u32;
    for cs in kinds(f) {
        // (what, first value reference, whether the Float64 functions are called too: a
        // Float64 variable is refused only by the others)
        for (what, vr, float) in [("unknown", unknown, true), ("a Float64", real, false)] {
            let r = Raw3::new(&api, f, cs)?;
            expect("init", r.init(f.info.default_experiment.start), OK)?;
            r.log();
            let refs = EndOfPage::new(vr);
            let vals = EndOfPage::new(0);
            let mut statuses = Vec::new();
            // SAFETY: a live instance; the counts are wrong on purpose, the arrays hold one
            // element each and end at an inaccessible page.
            unsafe {
                if float {
                    statuses.push((api.fmi3GetFloat64)(r.inst, refs.at, n, vals.at.cast(), n));
                    statuses.push((api.fmi3SetFloat64)(r.inst, refs.at, n, vals.at.cast(), n));
                }
                statuses.push((api.fmi3GetInt32)(r.inst, refs.at, n, vals.at.cast(), n));
                statuses.push((api.fmi3SetInt32)(r.inst, refs.at, n, vals.at.cast(), n));
                statuses.push((api.fmi3GetBoolean)(r.inst, refs.at, n, vals.at.cast(), n));
                statuses.push((api.fmi3SetBoolean)(r.inst, refs.at, n, vals.at.cast(), n));
            }
            if statuses.iter().any(|s| *s != ERR) {
                return Err(format!("first reference {what} (cs = {cs}): {statuses:?}"));
            }
        }
    }
    Ok(())
});
