//! Calls the standard forbids or that carry bad arguments: each answers fmi2Error (fmi2Instantiate:
//! NULL), logs one message naming the function and the culprit, changes nothing it should not,
//! and leaves the instance as usable as FMI 2.0 section 2.1.3 says (fmi2Reset or
//! fmi2SetFMUstate after an error; getters still answer).

use crate::harness::{guid_of, instantiate_raw, CInstance, LogSink2};
use fmu_export::example::{self as osc, Oscillator};
use fmu_export::tooling::fmi2::entry;
use fmu_export::tooling::fmi2::ffi::*;
use std::ffi::CStr;
use std::ptr::{null, null_mut};

const OK: fmi2Status = fmi2Status::fmi2OK;
const ERROR: fmi2Status = fmi2Status::fmi2Error;

fn initialized_cs() -> CInstance<Oscillator> {
    let inst = CInstance::<Oscillator>::cs();
    inst.init(0.0);
    inst
}

fn initialized_me() -> CInstance<Oscillator> {
    let inst = CInstance::<Oscillator>::me();
    inst.init(0.0);
    inst
}

/// After an fmi2Error: fmi2Reset brings the instance back, and a full initialization and step
/// work again.
fn assert_recovers_by_reset(inst: &CInstance<Oscillator>, co_simulation: bool) {
    assert_eq!(inst.reset(), OK, "{:?}", inst.logs());
    inst.init(0.0);
    if co_simulation {
        assert_eq!(inst.do_step(0.0, 0.01), OK, "{:?}", inst.logs());
    } else {
        assert_eq!(inst.enter_continuous_time_mode(), OK, "{:?}", inst.logs());
        assert_eq!(inst.get_derivatives(2).0, OK);
    }
    assert!(inst.messages(ERROR).is_empty());
}

#[test]
fn a_null_instance_is_refused_by_every_kind_of_call() {
    let c = null_mut();
    let mut x = [0.0; 2];
    let vr = [0u32];
    let mut st: fmi2FMUstate = null_mut();
    // SAFETY: NULL instances are what is tested; every other pointer is valid.
    unsafe {
        assert_eq!(
            entry::setup_experiment::<Oscillator>(c, 0, 0.0, 0.0, 0, 0.0),
            ERROR
        );
        assert_eq!(entry::enter_initialization_mode::<Oscillator>(c), ERROR);
        assert_eq!(
            entry::get_real::<Oscillator>(c, vr.as_ptr(), 1, x.as_mut_ptr()),
            ERROR
        );
        assert_eq!(
            entry::set_real::<Oscillator>(c, vr.as_ptr(), 1, x.as_ptr()),
            ERROR
        );
        assert_eq!(entry::do_step::<Oscillator>(c, 0.0, 0.1, 1), ERROR);
        assert_eq!(entry::set_time::<Oscillator>(c, 0.0), ERROR);
        assert_eq!(
            entry::get_derivatives::<Oscillator>(c, x.as_mut_ptr(), 2),
            ERROR
        );
        assert_eq!(entry::get_fmu_state::<Oscillator>(c, &mut st), ERROR);
        assert_eq!(entry::terminate::<Oscillator>(c), ERROR);
        assert_eq!(entry::reset::<Oscillator>(c), ERROR);
        // fmi2FreeInstance(NULL) is a no-op, as free(NULL) is.
        entry::free_instance::<Oscillator>(c);
    }
    assert!(st.is_null());
    assert_eq!(x, [0.0; 2], "a refused call wrote its output");
}

#[test]
fn instantiate_refuses_bad_arguments_with_null_and_a_message() {
    let guid = guid_of::<Oscillator>();
    type InstantiateCase<'a> = (Option<&'a CStr>, fmi2Type, Option<&'a CStr>, &'a [&'a str]);
    let cases: [InstantiateCase; 6] = [
        (
            Some(c"a"),
            fmi2CoSimulation,
            Some(c"{00000000-0000-0000-0000-000000000000}"),
            &[
                "fmi2Instantiate",
                "fmuGUID {00000000-",
                "does not match",
                "Oscillator",
            ],
        ),
        (
            Some(c"a"),
            2,
            Some(&guid),
            &["fmi2Instantiate", "unknown fmuType 2"],
        ),
        (Some(c"a"), -1, Some(&guid), &["unknown fmuType -1"]),
        (Some(c"a"), fmi2ModelExchange, None, &["fmuGUID is NULL"]),
        (
            Some(c" "),
            fmi2ModelExchange,
            Some(&guid),
            &["instanceName is empty"],
        ),
        (None, fmi2CoSimulation, Some(&guid), &["instanceName"]),
    ];
    for (name, kind, g, parts) in cases {
        let sink = LogSink2::default();
        let c = instantiate_raw::<Oscillator>(&sink, name, kind, g);
        assert!(c.is_null(), "{name:?} {kind} {g:?} was accepted");
        let logs = sink.take();
        assert_eq!(logs.len(), 1, "{logs:?}");
        assert_eq!(logs[0].status, ERROR);
        assert_eq!(logs[0].category, "logStatusError");
        for p in parts {
            assert!(
                logs[0].message.contains(p),
                "{:?} lacks {p:?}",
                logs[0].message
            );
        }
    }
}

#[test]
fn instantiate_without_callbacks_or_logger_is_null() {
    let guid = guid_of::<Oscillator>();
    let sink = LogSink2::default();
    let mut cb = crate::harness::callbacks2(&sink);
    cb.logger = None;
    // SAFETY: valid strings; NULL callbacks and a NULL logger are what is tested.
    unsafe {
        let c = entry::instantiate::<Oscillator>(
            c"a".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            null(),
            null(),
            0,
            0,
        );
        assert!(c.is_null());
        let c = entry::instantiate::<Oscillator>(
            c"a".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            null(),
            &cb,
            0,
            0,
        );
        assert!(c.is_null());
    }
}

#[test]
fn a_resource_location_that_is_no_file_uri_is_refused() {
    let guid = guid_of::<Oscillator>();
    let sink = LogSink2::default();
    let cb = crate::harness::callbacks2(&sink);
    // SAFETY: valid strings and callbacks.
    let c = unsafe {
        entry::instantiate::<Oscillator>(
            c"a".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            c"http://example.invalid/resources".as_ptr(),
            &cb,
            0,
            0,
        )
    };
    assert!(c.is_null());
    let logs = sink.take();
    assert_eq!(logs.len(), 1, "{logs:?}");
    assert!(logs[0].message.contains("fmuResourceLocation"), "{logs:?}");
}

#[test]
fn null_arrays_with_a_length_are_refused_naming_the_argument() {
    // (call on a fresh initialized instance, interface, expected parts of the message)
    type NullArrayCase = (
        fn(fmi2Component) -> fmi2Status,
        bool,
        &'static [&'static str],
    );
    let cases: Vec<NullArrayCase> = vec![
        (
            // SAFETY: the NULL pointer is what is tested; every other pointer is valid.
            |c| unsafe { entry::get_real::<Oscillator>(c, null(), 2, [0.0; 2].as_mut_ptr()) },
            true,
            &["fmi2GetReal", "vr is NULL, but its length is 2"],
        ),
        (
            // SAFETY: the NULL pointer is what is tested; every other pointer is valid.
            |c| unsafe { entry::get_real::<Oscillator>(c, [0u32].as_ptr(), 1, null_mut()) },
            true,
            &["fmi2GetReal", "value is NULL, but its length is 1"],
        ),
        (
            // SAFETY: the NULL pointer is what is tested; every other pointer is valid.
            |c| unsafe { entry::set_real::<Oscillator>(c, [7u32].as_ptr(), 1, null()) },
            true,
            &["fmi2SetReal", "value is NULL"],
        ),
        (
            // SAFETY: the NULL pointer is what is tested; every other pointer is valid.
            |c| unsafe { entry::get_integer::<Oscillator>(c, null(), 3, [0; 3].as_mut_ptr()) },
            true,
            &["fmi2GetInteger", "vr is NULL, but its length is 3"],
        ),
        (
            // SAFETY: the NULL pointer is what is tested; every other pointer is valid.
            |c| unsafe { entry::set_boolean::<Oscillator>(c, null(), 1, [1].as_ptr()) },
            true,
            &["fmi2SetBoolean", "vr is NULL"],
        ),
        (
            // SAFETY: the NULL pointer is what is tested; every other pointer is valid.
            |c| unsafe { entry::get_derivatives::<Oscillator>(c, null_mut(), 2) },
            false,
            &[
                "fmi2GetDerivatives",
                "derivatives is NULL, but its length is 2",
            ],
        ),
        (
            // SAFETY: the NULL pointer is what is tested; every other pointer is valid.
            |c| unsafe {
                entry::enter_continuous_time_mode::<Oscillator>(c);
                entry::set_continuous_states::<Oscillator>(c, null(), 2)
            },
            false,
            &["fmi2SetContinuousStates", "x is NULL"],
        ),
        (
            // SAFETY: the NULL pointer is what is tested; every other pointer is valid.
            |c| unsafe { entry::get_fmu_state::<Oscillator>(c, null_mut()) },
            true,
            &["fmi2GetFMUstate", "FMUstate is NULL"],
        ),
        (
            // SAFETY: the NULL pointer is what is tested; every other pointer is valid.
            |c| unsafe {
                entry::de_serialize_fmu_state::<Oscillator>(c, null(), 40, &mut null_mut())
            },
            true,
            &[
                "fmi2DeSerializeFMUstate",
                "serializedState is NULL, but its length is 40",
            ],
        ),
        (
            // SAFETY: the NULL pointer is what is tested; every other pointer is valid.
            |c| unsafe { entry::set_debug_logging::<Oscillator>(c, fmi2True, 1, null()) },
            true,
            &["fmi2SetDebugLogging", "categories is NULL"],
        ),
        (
            // SAFETY: the NULL pointer is what is tested; every other pointer is valid.
            |c| unsafe {
                let cats = [c"logEvents".as_ptr(), null()];
                entry::set_debug_logging::<Oscillator>(c, fmi2True, 2, cats.as_ptr())
            },
            true,
            &["fmi2SetDebugLogging", "categories[1] is NULL"],
        ),
        (
            // SAFETY: the NULL pointer is what is tested; every other pointer is valid.
            |c| unsafe {
                entry::get_real_status::<Oscillator>(c, fmi2LastSuccessfulTime, null_mut())
            },
            true,
            &["fmi2GetRealStatus", "value is NULL"],
        ),
        (
            // SAFETY: the NULL pointer is what is tested; every other pointer is valid.
            |c| unsafe {
                entry::get_directional_derivative::<Oscillator>(
                    c,
                    [osc::DER_V as u32].as_ptr(),
                    1,
                    [osc::X as u32].as_ptr(),
                    1,
                    null(),
                    [0.0].as_mut_ptr(),
                )
            },
            false,
            &["fmi2GetDirectionalDerivative", "dvKnown is NULL"],
        ),
    ];
    for (k, (call, cs, parts)) in cases.into_iter().enumerate() {
        let inst = if cs {
            initialized_cs()
        } else {
            initialized_me()
        };
        assert_eq!(call(inst.raw()), ERROR, "case {k}");
        inst.assert_logged(ERROR, parts);
        assert_recovers_by_reset(&inst, cs);
    }
    // NULL with length 0 is no array at all and fine.
    let inst = initialized_cs();
    // SAFETY: zero-length arrays may be NULL.
    unsafe {
        assert_eq!(
            entry::get_real::<Oscillator>(inst.raw(), null(), 0, null_mut()),
            OK
        );
        assert_eq!(
            entry::set_integer::<Oscillator>(inst.raw(), null(), 0, null()),
            OK
        );
    }
    assert_eq!(inst.get_reals(&[osc::X, osc::V]).0, OK);
}

#[test]
fn calls_in_a_wrong_state_are_refused_and_reset_recovers() {
    let inst = CInstance::<Oscillator>::cs();
    assert_eq!(inst.do_step(0.0, 0.1), ERROR);
    inst.assert_logged(
        ERROR,
        &["fmi2DoStep", "illegal call sequence in state Instantiated"],
    );
    // In Error, getters still answer; what would advance the instance does not.
    assert_eq!(inst.enter_init(), ERROR);
    inst.assert_logged(ERROR, &["fmi2EnterInitializationMode", "state Error"]);
    assert_recovers_by_reset(&inst, true);

    let inst = CInstance::<Oscillator>::me();
    assert_eq!(inst.get_reals(&[osc::X]).0, ERROR);
    inst.assert_logged(ERROR, &["fmi2GetReal", "state Instantiated"]);
    assert_recovers_by_reset(&inst, false);

    let inst = CInstance::<Oscillator>::cs();
    assert_eq!(inst.exit_init(), ERROR);
    inst.assert_logged(ERROR, &["fmi2ExitInitializationMode", "state Instantiated"]);
    assert_recovers_by_reset(&inst, true);

    let inst = initialized_cs();
    assert_eq!(inst.terminate(), OK);
    assert_eq!(inst.do_step(0.0, 0.1), ERROR);
    inst.assert_logged(ERROR, &["fmi2DoStep", "state Terminated"]);
    assert_recovers_by_reset(&inst, true);
}

#[test]
fn a_function_of_the_other_interface_is_refused() {
    let cs = initialized_cs();
    assert_eq!(cs.set_time(0.5), ERROR);
    cs.assert_logged(ERROR, &["fmi2SetTime", "not a function of Co-Simulation"]);
    assert_recovers_by_reset(&cs, true);
    assert_eq!(cs.get_derivatives(2).0, ERROR);
    cs.assert_logged(
        ERROR,
        &["fmi2GetDerivatives", "not a function of Co-Simulation"],
    );

    let me = initialized_me();
    assert_eq!(me.do_step(0.0, 0.1), ERROR);
    me.assert_logged(ERROR, &["fmi2DoStep", "not a function of Model Exchange"]);
    assert_recovers_by_reset(&me, false);
    assert_eq!(me.last_successful_time().0, ERROR);
    me.assert_logged(
        ERROR,
        &["fmi2GetRealStatus", "not a function of Model Exchange"],
    );
}

#[test]
fn bad_value_references_types_and_values_are_refused_and_change_nothing() {
    let inst = initialized_cs();
    let u0 = inst.real(osc::U);
    // A fixed parameter after initialization, together with an input: all or nothing.
    assert_eq!(inst.set_reals(&[osc::U, osc::M], &[3.0, 5.0]), ERROR);
    inst.assert_logged(
        ERROR,
        &["fmi2SetReal", "cannot set \"m\"", "fixed parameter"],
    );
    assert_eq!(
        inst.real(osc::U),
        u0,
        "a refused fmi2SetReal stored the input"
    );
    assert_recovers_by_reset(&inst, true);

    let inst = initialized_cs();
    assert_eq!(inst.get_reals(&[osc::X, 999]).0, ERROR);
    inst.assert_logged(ERROR, &["fmi2GetReal", "unknown value reference 999"]);

    let inst = initialized_cs();
    assert_eq!(inst.get_integers(&[osc::M]).0, ERROR);
    inst.assert_logged(
        ERROR,
        &["fmi2GetInteger", "\"m\"", "is a Real variable, not Integer"],
    );

    let inst = initialized_cs();
    assert_eq!(inst.set_reals(&[osc::U], &[f64::NAN]), ERROR);
    inst.assert_logged(ERROR, &["fmi2SetReal", "\"u\""]);

    let inst = CInstance::<Oscillator>::cs();
    assert_eq!(inst.set_reals(&[osc::M], &[-1.0]), ERROR);
    inst.assert_logged(ERROR, &["fmi2SetReal", "\"m\""]);

    let inst = initialized_me();
    assert_eq!(inst.enter_continuous_time_mode(), OK);
    assert_eq!(inst.get_states(3).0, ERROR);
    inst.assert_logged(
        ERROR,
        &["fmi2GetContinuousStates", "nx = 3", "2 continuous states"],
    );

    let inst = initialized_me();
    assert_eq!(inst.get_event_indicators(2).0, ERROR);
    inst.assert_logged(ERROR, &["fmi2GetEventIndicators", "ni = 2"]);
}

#[test]
fn bad_step_arguments_are_refused_naming_them() {
    let inst = CInstance::<Oscillator>::cs();
    assert_eq!(inst.setup(0.0, Some(1.0)), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK);
    assert_eq!(inst.do_step(0.5, 0.1), ERROR);
    inst.assert_logged(
        ERROR,
        &[
            "fmi2DoStep",
            "currentCommunicationPoint = 0.5",
            "instance's time 0",
        ],
    );
    assert_recovers_by_reset(&inst, true);

    let inst = CInstance::<Oscillator>::cs();
    assert_eq!(inst.setup(0.0, Some(1.0)), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK);
    assert_eq!(inst.do_step(0.0, 2.0), ERROR);
    inst.assert_logged(ERROR, &["fmi2DoStep", "stopTime 1"]);

    let inst = initialized_cs();
    assert_eq!(inst.do_step(0.0, -0.1), ERROR);
    inst.assert_logged(ERROR, &["communicationStepSize = -0.1"]);

    let inst = CInstance::<Oscillator>::cs();
    assert_eq!(inst.setup(1.0, Some(0.5)), ERROR);
    inst.assert_logged(
        ERROR,
        &["fmi2SetupExperiment", "stopTime 0.5 is before startTime 1"],
    );
}

#[test]
fn an_unknown_log_category_is_refused_and_log_all_logs_events() {
    let inst = CInstance::<Oscillator>::cs();
    let cats = [c"logEvents".as_ptr(), c"logNothing".as_ptr()];
    // SAFETY: two NUL-terminated category names.
    let s =
        unsafe { entry::set_debug_logging::<Oscillator>(inst.raw(), fmi2True, 2, cats.as_ptr()) };
    assert_eq!(s, ERROR);
    inst.assert_logged(ERROR, &["fmi2SetDebugLogging", "\"logNothing\""]);
    assert_eq!(inst.reset(), OK);
    let all = [c"logAll".as_ptr()];
    // SAFETY: one NUL-terminated category name.
    let s =
        unsafe { entry::set_debug_logging::<Oscillator>(inst.raw(), fmi2True, 1, all.as_ptr()) };
    assert_eq!(s, OK);
    inst.init(0.0);
    let logs = inst.logs();
    assert!(
        logs.iter()
            .any(|l| l.category == "logCalls" && l.message == "fmi2ExitInitializationMode"),
        "{logs:?}"
    );
    assert!(
        logs.iter()
            .any(|l| l.category == "logEvents" && l.message.contains("initialized at t = 0")),
        "{logs:?}"
    );
    assert!(logs.iter().all(|l| l.instance == "inst"));
}

/// The layer prefixes a refusal's message with the function's name unless the message starts
/// with it already (c_abi/call.rs, `finish`): a NULL fmi2NewDiscreteStates argument, which the
/// standard's header calls `fmi2eventInfo`, is refused naming the function.
#[test]
fn a_null_event_info_is_refused_naming_the_function() {
    let inst = initialized_me();
    // SAFETY: the NULL pointer is what is tested.
    let s = unsafe { entry::new_discrete_states::<Oscillator>(inst.raw(), null_mut()) };
    assert_eq!(s, ERROR);
    inst.assert_logged(ERROR, &["fmi2NewDiscreteStates", "fmi2eventInfo is NULL"]);
    assert_recovers_by_reset(&inst, false);
}

#[test]
fn a_parameter_the_model_refuses_is_named_by_initialization_and_its_preview() {
    // lever has no declared min, so fmi2SetReal takes -1; the model's own check refuses it.
    let inst = CInstance::<Oscillator>::cs();
    assert_eq!(inst.set_reals(&[osc::LEVER], &[-1.0]), OK);
    assert_eq!(inst.setup(0.0, None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.get_reals(&[osc::THETA]).0, ERROR);
    inst.assert_logged(ERROR, &["fmi2GetReal", "parameter lever = -1 must be > 0"]);
    assert_eq!(inst.reset(), OK);
    assert_eq!(inst.set_reals(&[osc::LEVER], &[-1.0]), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), ERROR);
    inst.assert_logged(
        ERROR,
        &[
            "fmi2ExitInitializationMode",
            "parameter lever = -1 must be > 0",
        ],
    );
    assert_recovers_by_reset(&inst, true);
}

#[test]
fn status_queries_without_a_value_discard_and_the_instance_goes_on() {
    let inst = initialized_cs();
    let c = inst.raw();
    let mut st = fmi2Status::fmi2Fatal;
    let mut i = -1;
    let mut b = -1;
    let mut s: fmi2String = null();
    // Discard messages are logged only when their category is on (errors always are).
    let cats = [c"logStatusDiscard".as_ptr()];
    // SAFETY: a live instance and pointers to one value each; one category name.
    unsafe {
        assert_eq!(
            entry::set_debug_logging::<Oscillator>(c, fmi2True, 1, cats.as_ptr()),
            OK
        );
        assert_eq!(
            entry::get_status::<Oscillator>(c, fmi2DoStepStatus, &mut st),
            OK
        );
        assert_eq!(st, OK);
        assert_eq!(
            entry::get_boolean_status::<Oscillator>(c, fmi2Terminated, &mut b),
            OK
        );
        assert_eq!(b, fmi2False);
        let d = fmi2Status::fmi2Discard;
        assert_eq!(
            entry::get_status::<Oscillator>(c, fmi2PendingStatus, &mut st),
            d
        );
        assert_eq!(
            entry::get_integer_status::<Oscillator>(c, fmi2DoStepStatus, &mut i),
            d
        );
        assert_eq!(entry::get_real_status::<Oscillator>(c, 77, &mut 0.0), d);
        assert_eq!(
            entry::get_string_status::<Oscillator>(c, fmi2PendingStatus, &mut s),
            d
        );
        assert!(!s.is_null(), "a string status is always a valid string");
    }
    let logs = inst.logs();
    assert_eq!(logs.len(), 4, "{logs:?}");
    assert!(logs
        .iter()
        .all(|l| l.status == fmi2Status::fmi2Discard && l.category == "logStatusDiscard"));
    assert!(
        logs[2].message.contains("unknown status kind 77"),
        "{logs:?}"
    );
    // fmi2Discard leaves the instance where it was (not Error): it steps on.
    assert_eq!(inst.do_step(0.0, 0.1), OK, "{:?}", inst.logs());
}

#[test]
fn string_and_derivative_functions_this_layer_lacks_are_refused_naming_why() {
    let inst = initialized_cs();
    let mut out: [fmi2String; 1] = [null()];
    // SAFETY: one value reference and room for one string.
    let s = unsafe {
        entry::get_string::<Oscillator>(inst.raw(), [0u32].as_ptr(), 1, out.as_mut_ptr())
    };
    assert_eq!(s, ERROR);
    inst.assert_logged(
        ERROR,
        &[
            "fmi2GetString",
            "value reference 0 is not a String variable",
        ],
    );

    let inst = initialized_cs();
    // SAFETY: one value reference, order and value.
    let s = unsafe {
        entry::set_real_input_derivatives::<Oscillator>(
            inst.raw(),
            [osc::U as u32].as_ptr(),
            1,
            [1].as_ptr(),
            [0.5].as_ptr(),
        )
    };
    assert_eq!(s, ERROR);
    inst.assert_logged(
        ERROR,
        &["fmi2SetRealInputDerivatives", "canInterpolateInputs"],
    );

    let inst = initialized_cs();
    // SAFETY: one value reference, order and room for one value.
    let s = unsafe {
        entry::get_real_output_derivatives::<Oscillator>(
            inst.raw(),
            [osc::X as u32].as_ptr(),
            1,
            [1].as_ptr(),
            [0.0].as_mut_ptr(),
        )
    };
    assert_eq!(s, ERROR);
    inst.assert_logged(
        ERROR,
        &["fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder"],
    );

    let inst = initialized_cs();
    // SAFETY: a live instance.
    let s = unsafe { entry::cancel_step::<Oscillator>(inst.raw()) };
    assert_eq!(s, ERROR);
    inst.assert_logged(ERROR, &["fmi2CancelStep", "state StepComplete"]);
}

/// The layer keeps the last two read lists that passed their checks; a list that differs from
/// them in one reference or in its type, or a derivative added to an outputs-only list, is
/// checked and answered as if nothing had been read before.
#[test]
fn a_read_list_that_passed_before_is_checked_again_when_anything_differs() {
    let inst = initialized_cs();
    for _ in 0..3 {
        assert_eq!(inst.get_reals(&[osc::X, osc::A]).0, OK);
        assert_eq!(inst.get_reals(&[osc::V]).0, OK);
    }
    assert_eq!(inst.get_reals(&[osc::X, 999]).0, ERROR);
    inst.assert_logged(ERROR, &["fmi2GetReal", "unknown value reference 999"]);

    let inst = initialized_cs();
    assert_eq!(inst.get_reals(&[osc::X, osc::A]).0, OK);
    assert_eq!(inst.get_integers(&[osc::X, osc::A]).0, ERROR);
    inst.assert_logged(
        ERROR,
        &["fmi2GetInteger", "\"x\"", "is a Real variable, not Integer"],
    );

    let inst = initialized_cs();
    assert_eq!(inst.get_reals(&[osc::X, osc::A]).0, OK);
    assert_eq!(inst.get_reals(&[osc::X]).0, OK);
    assert_eq!(inst.get_reals(&[osc::X, osc::A, osc::M]).0, OK);
    // A read with a derivative after outputs-only reads of a stepped instance: the derivative is
    // the one of the current states, as on a first read.
    assert_eq!(inst.do_step(0.0, 0.01), OK);
    let (_, out) = inst.get_reals(&[osc::X, osc::A]);
    assert_eq!(inst.get_reals(&[osc::X, osc::A]).0, OK);
    let (st, with_der) = inst.get_reals(&[osc::X, osc::DER_V]);
    assert_eq!(st, OK);
    let fresh = initialized_cs();
    assert_eq!(fresh.do_step(0.0, 0.01), OK);
    assert_eq!(fresh.get_reals(&[osc::X, osc::DER_V]).1, with_der);
    assert_eq!(with_der[0], out[0]);
    assert!(inst.messages(ERROR).is_empty());
}
