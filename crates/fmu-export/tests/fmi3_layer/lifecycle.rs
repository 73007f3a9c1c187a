//! Model Exchange and Co-Simulation lifecycles through the FMI 3.0 bodies, step for step beside
//! the FMI 2.0 bodies: the same model code behind both, so the results are bit-identical.

use crate::harness::*;
use fmu_export::tooling::fmi3::ffi::fmi3Status::*;
use fmu_export::tooling::fmi3::xml::{EVENT_INDICATOR_VR, TIME_VR};

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn co_simulation_steps_equal_the_fmi2_bodies_bit_for_bit() {
    let f3 = Fmi3::cs();
    assert!(!f3.inst.is_null(), "{:?}", f3.log());
    let f2 = Fmi2::new(true);
    let outs: Vec<u32> = ["x", "v", "a", "theta", "x_sampled"].map(vr).to_vec();
    assert_eq!(f3.set_f64(&[vr("u")], &[0.3]), fmi3OK);
    f2.set_real(&[vr("u")], &[0.3]);
    assert_eq!(f3.init(0.0, Some(2.0)), fmi3OK, "{:?}", f3.log());
    f2.init(0.0, Some(2.0));
    let h = 0.01;
    for k in 0..200 {
        let t = k as f64 * h;
        let (s, (event, stop, early, last)) = f3.do_step(t, h);
        assert_eq!(s, fmi3OK, "step {k}: {:?}", f3.log());
        assert!(!event && !stop && !early, "step {k}");
        f2.do_step(t, h);
        assert_eq!(last, t + h, "lastSuccessfulTime after step {k}");
        let (s, y3) = f3.get_f64(&outs);
        assert_eq!(s, fmi3OK);
        assert_eq!(
            bits(&y3),
            bits(&f2.get_real(&outs)),
            "outputs after step {k}"
        );
        let (s, time) = f3.get_f64(&[TIME_VR]);
        assert_eq!((s, time[0]), (fmi3OK, t + h), "time after step {k}");
    }
    let (s, crossings) = f3.get_i32(&[vr("crossings")]);
    assert_eq!(s, fmi3OK);
    assert!(
        crossings[0] >= 1,
        "x crosses zero within 2 s: {crossings:?}"
    );
    assert_eq!(f3.terminate(), fmi3OK);
    // Terminated: values stay readable, steps do not.
    assert_eq!(f3.get_f64(&outs).0, fmi3OK);
    assert_eq!(f3.do_step(2.0, h).0, fmi3Error);
}

#[test]
fn model_exchange_integration_equals_the_fmi2_bodies_bit_for_bit() {
    let f3 = Fmi3::me();
    assert!(!f3.inst.is_null(), "{:?}", f3.log());
    let f2 = Fmi2::new(false);
    let (s, n) = f3.n_states();
    assert_eq!((s, n), (fmi3OK, 2));
    let (s, ni) = f3.n_event_indicators();
    assert_eq!((s, ni), (fmi3OK, 1));
    assert_eq!(f3.init(0.0, None), fmi3OK, "{:?}", f3.log());
    f2.init(0.0, None);
    // Event Mode after initialization: the first update announces the sampling time event.
    let (s, _, next) = f3.update_discrete_states();
    assert_eq!(s, fmi3OK, "{:?}", f3.log());
    assert!(next.is_some_and(|te| te > 0.0), "next time event {next:?}");
    assert_eq!(f3.enter_ct(), fmi3OK);
    f2.enter_ct();
    let h = 1e-3;
    for k in 1..=50 {
        let t = k as f64 * h;
        let (s, x) = f3.states(n);
        assert_eq!(s, fmi3OK);
        assert_eq!(bits(&x), bits(&f2.states(n)));
        let (s, dx) = f3.derivatives(n);
        assert_eq!(s, fmi3OK, "{:?}", f3.log());
        assert_eq!(
            bits(&dx),
            bits(&f2.derivatives(n)),
            "derivatives at step {k}"
        );
        let next: Vec<f64> = x.iter().zip(&dx).map(|(x, d)| x + h * d).collect();
        assert_eq!(f3.set_time(t), fmi3OK);
        f2.set_time(t);
        assert_eq!(f3.set_states(&next), fmi3OK);
        f2.set_states(&next);
        let (s, enter, stop) = f3.completed_step();
        assert_eq!((s, enter, stop), (fmi3OK, false, false));
    }
    // The event indicator, read both ways, and time as a variable.
    let (s, z) = f3.event_indicators(ni);
    assert_eq!(s, fmi3OK);
    let (s, zv) = f3.get_f64(&[EVENT_INDICATOR_VR, TIME_VR]);
    assert_eq!(s, fmi3OK);
    assert_eq!(zv[0].to_bits(), z[0].to_bits());
    assert_eq!(zv[1], 50.0 * h);
    assert!(z[0].is_finite());
    // An event and back.
    assert_eq!(f3.enter_event(), fmi3OK);
    assert_eq!(f3.update_discrete_states().0, fmi3OK);
    assert_eq!(f3.enter_ct(), fmi3OK);
    assert_eq!(f3.terminate(), fmi3OK);
    assert_eq!(f3.reset(), fmi3OK);
    // Reset: Instantiated again, ready for a new run.
    assert_eq!(f3.n_states(), (fmi3OK, 2));
    assert_eq!(f3.init(0.0, None), fmi3OK, "{:?}", f3.log());
    let (s, x) = f3.states(n);
    assert_eq!(s, fmi3OK);
    assert_eq!(x[0], 1.0, "x starts at its start value after reset");
}

#[test]
fn integer_and_boolean_parameters_go_through_int32_and_boolean() {
    let f3 = Fmi3::cs();
    assert_eq!(f3.set_i32(&[vr("substeps")], &[20]), fmi3OK);
    assert_eq!(f3.set_bool(&[vr("damped")], &[false]), fmi3OK);
    assert_eq!(f3.init(0.0, None), fmi3OK, "{:?}", f3.log());
    assert_eq!(f3.get_i32(&[vr("substeps")]), (fmi3OK, vec![20]));
    assert_eq!(f3.get_bool(&[vr("damped")]), (fmi3OK, vec![false]));
}

#[test]
fn directional_derivatives_equal_the_fmi2_bodies() {
    let f3 = Fmi3::cs();
    let f2 = Fmi2::new(true);
    assert_eq!(f3.init(0.0, None), fmi3OK);
    f2.init(0.0, None);
    let unknowns = [vr("a"), vr("der(v)")];
    let knowns = [vr("x"), vr("u")];
    let seed = [1.0, 0.5];
    let mut d3 = [f64::NAN; 2];
    let mut d2 = [f64::NAN; 2];
    // SAFETY: arrays of the lengths passed, live instances.
    let (s3, s2) = unsafe {
        (
            fmu_export::tooling::fmi3::entry::get_directional_derivative::<M>(
                f3.inst,
                unknowns.as_ptr(),
                2,
                knowns.as_ptr(),
                2,
                seed.as_ptr(),
                2,
                d3.as_mut_ptr(),
                2,
            ),
            f2.directional_derivative(&unknowns, &knowns, &seed, &mut d2),
        )
    };
    assert_eq!(s3, fmi3OK, "{:?}", f3.log());
    assert!(s2);
    assert_eq!(bits(&d3), bits(&d2));
    assert!(d3.iter().all(|x| x.is_finite() && *x != 0.0), "{d3:?}");
    // Seed and sensitivity lengths must match the knowns and unknowns.
    // SAFETY: arrays at least as long as the lengths passed.
    let s = unsafe {
        fmu_export::tooling::fmi3::entry::get_directional_derivative::<M>(
            f3.inst,
            unknowns.as_ptr(),
            2,
            knowns.as_ptr(),
            2,
            seed.as_ptr(),
            1,
            d3.as_mut_ptr(),
            2,
        )
    };
    assert_eq!(s, fmi3Error);
    assert!(f3.log().iter().any(|m| m.contains("nSeed = 1")));
}

#[test]
fn debug_logging_switches_categories_on() {
    let f3 = Fmi3::cs();
    assert_eq!(f3.init(0.0, None), fmi3OK);
    assert!(f3.log().is_empty(), "only errors are logged by default");
    let cats = [c"logCalls".as_ptr()];
    // SAFETY: one NUL-terminated category name.
    let s = unsafe {
        fmu_export::tooling::fmi3::entry::set_debug_logging::<M>(f3.inst, true, 1, cats.as_ptr())
    };
    assert_eq!(s, fmi3OK);
    assert_eq!(f3.do_step(0.0, 0.1).0, fmi3OK);
    let lines = f3.sink.take();
    assert!(
        lines
            .iter()
            .any(|l| l.message == "fmi3DoStep" && l.category == "logCalls"),
        "{lines:?}"
    );
    let bad = [c"noSuchCategory".as_ptr()];
    // SAFETY: one NUL-terminated category name.
    let s = unsafe {
        fmu_export::tooling::fmi3::entry::set_debug_logging::<M>(f3.inst, true, 1, bad.as_ptr())
    };
    assert_eq!(s, fmi3Error);
    assert!(f3.log().iter().any(|m| m.contains("\"noSuchCategory\"")));
}

#[test]
fn adjoint_derivatives_are_the_transposed_directional_derivatives() {
    let f3 = Fmi3::cs();
    assert_eq!(f3.init(0.0, None), fmi3OK);
    let unknowns = [vr("a"), vr("der(v)"), vr("der(x)")];
    let knowns = [vr("x"), vr("v"), vr("u")];
    // The Jacobian column by column through the directional derivative.
    let mut jac = [[0.0; 3]; 3]; // jac[i][j] = d unknown_i / d known_j
    for (j, k) in knowns.iter().enumerate() {
        let mut col = [f64::NAN; 3];
        // SAFETY: arrays of the lengths passed, live instance.
        let s = unsafe {
            fmu_export::tooling::fmi3::entry::get_directional_derivative::<M>(
                f3.inst,
                unknowns.as_ptr(),
                3,
                k,
                1,
                [1.0].as_ptr(),
                1,
                col.as_mut_ptr(),
                3,
            )
        };
        assert_eq!(s, fmi3OK, "{:?}", f3.log());
        for i in 0..3 {
            jac[i][j] = col[i];
        }
    }
    let seed = [0.3, -1.5, 2.0];
    let mut adjoint = [f64::NAN; 3];
    // SAFETY: arrays of the lengths passed, live instance.
    let s = unsafe {
        fmu_export::tooling::fmi3::entry::get_adjoint_derivative::<M>(
            f3.inst,
            unknowns.as_ptr(),
            3,
            knowns.as_ptr(),
            3,
            seed.as_ptr(),
            3,
            adjoint.as_mut_ptr(),
            3,
        )
    };
    assert_eq!(s, fmi3OK, "{:?}", f3.log());
    for j in 0..3 {
        let expected: f64 = (0..3).map(|i| seed[i] * jac[i][j]).sum();
        assert_eq!(adjoint[j].to_bits(), expected.to_bits(), "known {j}");
    }
    assert!(adjoint.iter().any(|x| *x != 0.0), "{adjoint:?}");
    // A non-finite seed and mismatched lengths are refused, naming the culprit.
    let bad = [0.0, f64::NAN, 0.0];
    // SAFETY: as above.
    let s = unsafe {
        fmu_export::tooling::fmi3::entry::get_adjoint_derivative::<M>(
            f3.inst,
            unknowns.as_ptr(),
            3,
            knowns.as_ptr(),
            3,
            bad.as_ptr(),
            3,
            adjoint.as_mut_ptr(),
            3,
        )
    };
    assert_eq!(s, fmi3Error);
    assert!(
        f3.log()
            .iter()
            .any(|l| l.contains("fmi3GetAdjointDerivative") && l.contains("seed[1]")),
        "{:?}",
        f3.log()
    );
}
