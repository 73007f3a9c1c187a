//! The whole life of an instance, Co-Simulation and Model Exchange, through the C bodies, with
//! every result compared with the model called directly on the same values.

use crate::harness::CInstance;
use fmu_export::example::{self as osc, Oscillator};
use fmu_export::tooling::fmi2::ffi::*;
use fmu_export::{FmuModel, VarType};

const OK: fmi2Status = fmi2Status::fmi2OK;

/// The value references of every Real variable.
fn reals() -> Vec<usize> {
    (0..osc::VARS.len())
        .filter(|&i| osc::VARS[i].ty == VarType::Real)
        .collect()
}

/// The values right after instantiation: every start value.
fn start_values() -> Vec<f64> {
    osc::VARS.iter().map(|v| v.start).collect()
}

/// Asserts that the instance's Real values are bit for bit the direct model's.
fn assert_same_reals(inst: &CInstance<Oscillator>, direct: &[f64], when: &str) {
    let vr = reals();
    let (s, got) = inst.get_reals(&vr);
    assert_eq!(s, OK, "{when}: {:?}", inst.logs());
    for (&i, g) in vr.iter().zip(got) {
        assert_eq!(
            g.to_bits(),
            direct[i].to_bits(),
            "{when}: \"{}\" is {g} through C, {} directly",
            osc::VARS[i].name,
            direct[i]
        );
    }
}

#[test]
fn co_simulation_steps_equal_the_model_called_directly() {
    let inst = CInstance::<Oscillator>::cs();
    let mut v = start_values();
    // Parameters of all three types, set before initialization.
    assert_eq!(inst.set_reals(&[osc::K, osc::C], &[9.0, 0.7]), OK);
    assert_eq!(inst.set_integers(&[osc::SUBSTEPS.vr()], &[7]), OK);
    assert_eq!(inst.set_booleans(&[osc::DAMPED.vr()], &[fmi2True]), OK);
    v[osc::K] = 9.0;
    v[osc::C] = 0.7;
    osc::SUBSTEPS.set(&mut v, 7);
    assert_eq!(inst.setup(0.0, Some(2.0)), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK, "{:?}", inst.logs());
    let mut model = Oscillator::initialize(&mut v, 0.0).unwrap();
    assert_same_reals(&inst, &v, "after initialization");
    assert_eq!(inst.get_integers(&[osc::SUBSTEPS.vr()]), (OK, vec![7]));
    assert_eq!(inst.get_booleans(&[osc::DAMPED.vr()]), (OK, vec![fmi2True]));

    let h = 0.05;
    let mut crossings_seen = false;
    for k in 0..40 {
        let t = k as f64 * h;
        if k == 10 {
            // An input set between steps reaches the outputs at once (direct feedthrough of a).
            assert_eq!(inst.set_reals(&[osc::U], &[1.5]), OK);
            v[osc::U] = 1.5;
            model.evaluate(&mut v, t);
            assert_same_reals(&inst, &v, "after setting u");
        }
        if k == 20 {
            // A tunable parameter changed between steps is taken by the model from then on.
            assert_eq!(inst.set_reals(&[osc::C], &[1.1]), OK, "{:?}", inst.logs());
            v[osc::C] = 1.1;
            model.retune(&v).unwrap();
            model.evaluate(&mut v, t);
            assert_same_reals(&inst, &v, "after retuning c");
        }
        assert_eq!(inst.do_step(t, h), OK, "step {k}: {:?}", inst.logs());
        model.do_step(&mut v, t, h).unwrap();
        assert_same_reals(&inst, &v, &format!("after step {k}"));
        let (s, n) = inst.get_integers(&[osc::CROSSINGS.vr()]);
        assert_eq!((s, n[0]), (OK, osc::CROSSINGS.get(&v)));
        crossings_seen |= n[0] > 0;
        assert_eq!(inst.last_successful_time(), (OK, t + h));
    }
    assert!(
        crossings_seen,
        "x crosses zero within 2 s (period about 2 s)"
    );
    assert_eq!(inst.terminate(), OK);
    // Values stay readable after fmi2Terminate.
    assert_same_reals(&inst, &v, "after terminate");
    assert!(inst.messages(fmi2Status::fmi2Error).is_empty());

    // fmi2Reset goes back to the start values, not to the ones set before.
    assert_eq!(inst.reset(), OK);
    inst.init(0.0);
    assert_eq!(inst.real(osc::K), 4.0);
    assert_eq!(inst.get_integers(&[osc::SUBSTEPS.vr()]), (OK, vec![10]));
    assert_eq!(inst.real(osc::X), osc::VARS[osc::X].start);
}

#[test]
fn initialization_mode_reads_what_initialization_will_give() {
    let inst = CInstance::<Oscillator>::me();
    assert_eq!(inst.set_reals(&[osc::X], &[2.0]), OK);
    assert_eq!(inst.setup(0.0, None), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.set_reals(&[osc::U], &[0.25]), OK);
    let mut v = start_values();
    v[osc::X] = 2.0;
    v[osc::U] = 0.25;
    Oscillator::initialize(&mut v, 0.0).unwrap();
    let before = inst.real(osc::A);
    assert_eq!(before.to_bits(), v[osc::A].to_bits());
    assert_eq!(inst.exit_init(), OK);
    assert_eq!(inst.real(osc::A).to_bits(), before.to_bits());
}

#[test]
fn model_exchange_integration_equals_the_model_called_directly() {
    let inst = CInstance::<Oscillator>::me();
    inst.init(0.0);
    let mut v = start_values();
    let mut model = Oscillator::initialize(&mut v, 0.0).unwrap();

    // Event iteration at the start: the model announces its first sample time.
    let (s, info) = inst.new_discrete_states();
    assert_eq!(s, OK);
    let next = model.event_update(&mut v, 0.0).unwrap();
    assert_eq!(info.newDiscreteStatesNeeded, fmi2False);
    assert_eq!(info.terminateSimulation, fmi2False);
    assert_eq!(info.nextEventTimeDefined, fmi2True);
    assert_eq!(Some(info.nextEventTime), next);
    assert_eq!(info.nextEventTime, osc::VARS[osc::SAMPLE_PERIOD].start);
    assert_eq!(inst.enter_continuous_time_mode(), OK);

    let nx = 2;
    assert_eq!(inst.get_nominals(nx), (OK, vec![1.0, 1.0]));
    let (s, mut x) = inst.get_states(nx);
    assert_eq!((s, x.clone()), (OK, vec![v[osc::X], v[osc::V]]));

    // Explicit Euler by the importer; a time event every sample_period.
    let h = 0.01;
    let mut next_event = info.nextEventTime;
    let mut events = 0;
    for k in 1..=50 {
        let (s, dx) = inst.get_derivatives(nx);
        assert_eq!(s, OK, "{:?}", inst.logs());
        model.evaluate(&mut v, (k - 1) as f64 * h);
        assert_eq!(dx, vec![v[osc::DER_X], v[osc::DER_V]], "step {k}");
        let (s, z) = inst.get_event_indicators(1);
        assert_eq!((s, z), (OK, vec![v[osc::X]]));

        let t = k as f64 * h;
        x = vec![x[0] + h * dx[0], x[1] + h * dx[1]];
        assert_eq!(inst.set_time(t), OK);
        assert_eq!(inst.set_states(&x), OK);
        v[osc::X] = x[0];
        v[osc::V] = x[1];
        model.evaluate(&mut v, t);
        assert_same_reals(&inst, &v, &format!("Euler step {k}"));
        assert_eq!(inst.completed_integrator_step(), (OK, fmi2False, fmi2False));

        if t >= next_event - 1e-12 {
            assert_eq!(inst.enter_event_mode(), OK);
            let (s, info) = inst.new_discrete_states();
            assert_eq!(s, OK, "{:?}", inst.logs());
            let direct_next = model.event_update(&mut v, t).unwrap();
            assert_eq!(Some(info.nextEventTime), direct_next);
            assert_eq!(info.valuesOfContinuousStatesChanged, fmi2False);
            assert_eq!(inst.real(osc::X_SAMPLED).to_bits(), x[0].to_bits());
            assert_same_reals(&inst, &v, &format!("event at t = {t}"));
            next_event = info.nextEventTime;
            events += 1;
            assert_eq!(inst.enter_continuous_time_mode(), OK);
        }
    }
    assert_eq!(events, 5, "sample times 0.1 .. 0.5");
    assert_eq!(inst.terminate(), OK);
    assert!(inst.messages(fmi2Status::fmi2Error).is_empty());
}

#[test]
fn directional_derivatives_equal_the_model_called_directly() {
    let inst = CInstance::<Oscillator>::me();
    assert_eq!(inst.set_reals(&[osc::K, osc::M], &[6.0, 2.0]), OK);
    inst.init(0.0);
    let mut v = start_values();
    v[osc::K] = 6.0;
    v[osc::M] = 2.0;
    let mut model = Oscillator::initialize(&mut v, 0.0).unwrap();
    let unknown = [osc::DER_X, osc::DER_V, osc::THETA];
    let known = [osc::X, osc::V, osc::U];
    let seed = [1.0, 0.5, -2.0];
    let (s, got) = inst.directional_derivative(&unknown, &known, &seed);
    assert_eq!(s, OK, "{:?}", inst.logs());
    let mut want = vec![0.0; 3];
    model
        .directional_derivative(&v, &unknown, &known, &seed, &mut want)
        .unwrap();
    assert_eq!(got, want);
    // d(der v) = (-k dx - c dv + du) / m
    let c = osc::VARS[osc::C].start;
    assert!((got[1] - (-6.0 * 1.0 - c * 0.5 - 2.0) / 2.0).abs() < 1e-15);
}

#[test]
fn version_queries_answer_the_standard_strings() {
    let p = fmu_export::tooling::fmi2::entry::get_version::<Oscillator>();
    // SAFETY: the layer returns a static NUL-terminated string.
    assert_eq!(unsafe { std::ffi::CStr::from_ptr(p) }, c"2.0");
    let p = fmu_export::tooling::fmi2::entry::get_types_platform::<Oscillator>();
    // SAFETY: as above.
    assert_eq!(unsafe { std::ffi::CStr::from_ptr(p) }, c"default");
}

#[test]
fn logging_on_at_instantiation_logs_events_under_the_instance_name() {
    let sink = crate::harness::LogSink2::default();
    let cb = crate::harness::callbacks2(&sink);
    let guid = crate::harness::guid_of::<Oscillator>();
    // SAFETY: valid strings and callbacks; the sink outlives the instance, freed below.
    let c = unsafe {
        fmu_export::tooling::fmi2::entry::instantiate::<Oscillator>(
            c"logged".as_ptr(),
            fmi2ModelExchange,
            guid.as_ptr(),
            c"".as_ptr(),
            &cb,
            fmi2False,
            fmi2True,
        )
    };
    assert!(!c.is_null(), "{:?}", sink.take());
    // SAFETY: the live instance just made.
    let refused = unsafe { fmu_export::tooling::fmi2::entry::terminate::<Oscillator>(c) };
    assert_eq!(refused, fmi2Status::fmi2Error);
    let logs = sink.take();
    // SAFETY: freed once; not used afterwards.
    unsafe { fmu_export::tooling::fmi2::entry::free_instance::<Oscillator>(c) };
    assert!(logs.iter().all(|l| l.instance == "logged"), "{logs:?}");
    let event = logs
        .iter()
        .find(|l| l.category == "logEvents")
        .unwrap_or_else(|| panic!("{logs:?}"));
    assert_eq!(event.message, "instantiated Oscillator for Model Exchange");
    assert!(logs
        .iter()
        .any(|l| l.category == "logCalls" && l.message == "fmi2Terminate"));
    assert!(logs.iter().any(|l| l.category == "logStatusError"
        && l.message == "fmi2Terminate: illegal call sequence in state Instantiated"));
}

#[test]
fn co_simulation_steps_up_to_the_stop_time_and_not_past_it() {
    let inst = CInstance::<Oscillator>::cs();
    assert_eq!(inst.setup(0.0, Some(1.0)), OK);
    assert_eq!(inst.enter_init(), OK);
    assert_eq!(inst.exit_init(), OK);
    // The importer accumulates its time, rounding and all.
    let mut t = 0.0;
    for _ in 0..10 {
        assert_eq!(inst.do_step(t, 0.1), OK, "t = {t}: {:?}", inst.logs());
        t += 0.1;
    }
    assert!((inst.last_successful_time().1 - 1.0).abs() < 1e-12);
    assert_eq!(inst.do_step(t, 0.1), fmi2Status::fmi2Error);
    inst.assert_logged(
        fmi2Status::fmi2Error,
        &["fmi2DoStep", "passes the stopTime 1"],
    );
}
