//! What the FMI 3.0 bodies refuse, each with fmi3Error (or NULL) and a message naming the
//! culprit: NULL pointers, a wrong instantiationToken, interfaces and options this FMU lacks,
//! calls in the wrong state or of the other interface, and the functions it does not serve.

use crate::harness::*;
use fmu_export::tooling::fmi3::entry as e3;
use fmu_export::tooling::fmi3::ffi::fmi3Status::*;
use fmu_export::tooling::fmi3::xml::TIME_VR;

fn any_contains(log: &[String], parts: &[&str]) -> bool {
    log.iter().any(|m| parts.iter().all(|p| m.contains(p)))
}

#[test]
fn a_wrong_token_gives_null_and_says_why() {
    let f = Fmi3::me_with(c"{00000000-0000-0000-0000-000000000000}");
    assert!(f.inst.is_null());
    let log = f.log();
    assert!(
        any_contains(
            &log,
            &[
                "fmi3InstantiateModelExchange",
                "instantiationToken {00000000"
            ]
        ),
        "{log:?}"
    );
}

#[test]
fn co_simulation_event_mode_is_refused_early_return_allowed() {
    for early in [false, true] {
        let f = Fmi3::cs_with(true, early);
        assert!(
            f.inst.is_null(),
            "eventModeUsed with earlyReturnAllowed = {early}"
        );
        let log = f.log();
        assert!(
            any_contains(&log, &["fmi3InstantiateCoSimulation", "eventModeUsed"]),
            "{log:?}"
        );
    }
    // earlyReturnAllowed is a permission: accepted, and no step returns early.
    let f = Fmi3::cs_with(false, true);
    assert!(!f.inst.is_null(), "{:?}", f.log());
    assert_eq!(f.init(0.0, None), fmi3OK);
    let (s, (event, stop, early, last)) = f.do_step(0.0, 0.25);
    assert_eq!(s, fmi3OK);
    assert!(!event && !stop && !early);
    assert_eq!(last, 0.25);
}

#[test]
fn scheduled_execution_is_refused() {
    let f = Fmi3::se();
    assert!(f.inst.is_null());
    let log = f.log();
    assert!(
        any_contains(
            &log,
            &["fmi3InstantiateScheduledExecution", "Scheduled Execution"]
        ),
        "{log:?}"
    );
}

#[test]
fn a_null_instance_is_an_error_everywhere() {
    let mut x = 0.0;
    let vr = 0u32;
    // SAFETY: NULL instances, which the layer must refuse without touching anything.
    unsafe {
        assert_eq!(
            e3::get_float64::<M>(std::ptr::null_mut(), &vr, 1, &mut x, 1),
            fmi3Error
        );
        assert_eq!(e3::terminate::<M>(std::ptr::null_mut()), fmi3Error);
        assert_eq!(
            e3::get_float32::<M>(std::ptr::null_mut(), &vr, 1, std::ptr::null_mut(), 1),
            fmi3Error
        );
        e3::free_instance::<M>(std::ptr::null_mut());
    }
}

#[test]
fn null_arrays_and_wrong_lengths_are_refused_by_name() {
    let f = Fmi3::cs();
    assert_eq!(f.init(0.0, None), fmi3OK);
    let mut x = [0.0; 2];
    // SAFETY: a NULL value-reference array with a length of 1, which the layer must refuse.
    let s = unsafe { e3::get_float64::<M>(f.inst, std::ptr::null(), 1, x.as_mut_ptr(), 1) };
    assert_eq!(s, fmi3Error);
    assert!(any_contains(
        &f.log(),
        &["fmi3GetFloat64", "valueReferences is NULL"]
    ));

    let f = Fmi3::cs();
    assert_eq!(f.init(0.0, None), fmi3OK);
    let vrs = [vr("x")];
    // SAFETY: arrays at least as long as the lengths passed.
    let s = unsafe { e3::get_float64::<M>(f.inst, vrs.as_ptr(), 1, x.as_mut_ptr(), 2) };
    assert_eq!(s, fmi3Error);
    assert!(any_contains(&f.log(), &["fmi3GetFloat64", "nValues = 2"]));

    let f = Fmi3::cs();
    assert_eq!(f.init(0.0, None), fmi3OK);
    // SAFETY: a NULL out-argument, which the layer must refuse.
    let s = unsafe {
        e3::do_step::<M>(
            f.inst,
            0.0,
            0.1,
            true,
            std::ptr::null_mut(),
            &mut false,
            &mut false,
            &mut 0.0,
        )
    };
    assert_eq!(s, fmi3Error);
    assert!(any_contains(
        &f.log(),
        &["fmi3DoStep", "eventHandlingNeeded is NULL"]
    ));
}

#[test]
fn unknown_references_time_and_wrong_types_are_refused() {
    let f = Fmi3::cs();
    assert_eq!(f.init(0.0, None), fmi3OK);
    assert_eq!(f.get_f64(&[999]).0, fmi3Error);
    let log = f.log();
    assert!(
        any_contains(&log, &["fmi3GetFloat64:", "unknown value reference 999"]),
        "{log:?}"
    );
    assert!(
        !log.iter().any(|m| m.contains("fmi2")),
        "FMI 3.0 messages name FMI 3.0: {log:?}"
    );

    let f = Fmi3::cs();
    assert_eq!(f.set_f64(&[TIME_VR], &[1.0]), fmi3Error);
    assert!(any_contains(
        &f.log(),
        &["fmi3SetFloat64", "cannot set \"time\""]
    ));

    let f = Fmi3::cs();
    assert_eq!(f.init(0.0, None), fmi3OK);
    assert_eq!(f.get_i32(&[vr("x")]).0, fmi3Error);
    assert!(any_contains(&f.log(), &["fmi3GetInt32", "\"x\""]));
}

#[test]
fn calls_in_the_wrong_state_or_of_the_other_interface_are_refused() {
    let f = Fmi3::cs();
    assert_eq!(f.do_step(0.0, 0.1).0, fmi3Error, "before initialization");
    assert!(any_contains(
        &f.log(),
        &["fmi3DoStep", "illegal call sequence in state Instantiated"]
    ));

    let f = Fmi3::cs();
    assert_eq!(f.init(0.0, None), fmi3OK);
    assert_eq!(f.set_time(1.0), fmi3Error);
    assert!(any_contains(
        &f.log(),
        &["fmi3SetTime", "not a function of Co-Simulation"]
    ));

    let f = Fmi3::cs();
    assert_eq!(f.init(0.0, None), fmi3OK);
    assert_eq!(f.enter_event(), fmi3Error);
    assert!(any_contains(
        &f.log(),
        &["fmi3EnterEventMode", "no Event Mode"]
    ));

    let f = Fmi3::me();
    assert_eq!(f.do_step(0.0, 0.1).0, fmi3Error);
    assert!(any_contains(
        &f.log(),
        &["fmi3DoStep", "not a function of Model Exchange"]
    ));

    // After an error, the instance is in the error state: only what Terminated allows.
    let f = Fmi3::me();
    assert_eq!(f.init(0.0, None), fmi3OK);
    assert_eq!(f.get_f64(&[999]).0, fmi3Error);
    f.log();
    assert_eq!(f.enter_ct(), fmi3Error);
    assert!(any_contains(
        &f.log(),
        &["fmi3EnterContinuousTimeMode", "state Error"]
    ));
    assert_eq!(f.reset(), fmi3OK, "reset leaves the error state");
}

#[test]
fn unsupported_functions_answer_error_naming_themselves() {
    let f = Fmi3::cs();
    assert_eq!(f.init(0.0, None), fmi3OK);
    let vrs = [vr("x")];
    let mut y = [0f32];
    // SAFETY: arrays of the lengths passed.
    let s = unsafe { e3::get_float32::<M>(f.inst, vrs.as_ptr(), 1, y.as_mut_ptr(), 1) };
    assert_eq!(s, fmi3Error);
    assert!(any_contains(
        &f.log(),
        &["fmi3GetFloat32", "not supported by Oscillator"]
    ));

    let f = Fmi3::me();
    // SAFETY: a live instance; the function takes no further argument.
    let s = unsafe { e3::enter_configuration_mode::<M>(f.inst) };
    assert_eq!(s, fmi3Error);
    assert!(any_contains(
        &f.log(),
        &["fmi3EnterConfigurationMode", "not supported"]
    ));

    let f = Fmi3::cs();
    assert_eq!(f.init(0.0, None), fmi3OK);
    let mut out = [0.0];
    // SAFETY: arrays of the lengths passed.
    let s = unsafe {
        e3::get_output_derivatives::<M>(f.inst, vrs.as_ptr(), 1, [1].as_ptr(), out.as_mut_ptr(), 1)
    };
    assert_eq!(s, fmi3Error);
    assert!(any_contains(
        &f.log(),
        &["fmi3GetOutputDerivatives", "maxOutputDerivativeOrder"]
    ));
}
