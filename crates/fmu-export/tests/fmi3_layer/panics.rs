//! A panic inside the model never crosses into C: the call answers fmi3Fatal with the panic's
//! text, and the instance then refuses everything but fmi3FreeInstance.

use crate::harness::{logger3, token_of, LogSink3};
use fmu_export::tooling::fmi3::entry as e3;
use fmu_export::tooling::fmi3::ffi::fmi3Status::*;
use fmu_export::{declare_variables, DefaultExperiment, FmuModel, ModelInfo, ModelResult};
use fmu_export::{Values, Var};

declare_variables! {
    pub static CRASH_VARS;
    TRIGGER = Var::input("trigger", "1", "Non-zero makes the equations panic"),
    Y = Var::state_output("y", "1", "A decaying state").start(1.0),
    DER_Y = Var::derivative("der(y)", Y, "1/s", "Derivative of y").depends(&[Y, TRIGGER]),
}

/// y' = -y, whose equations panic while `trigger` is non-zero.
#[derive(Clone)]
struct Crash;

fn equations(v: &mut Values) {
    assert!(v[TRIGGER] == 0.0, "crash: trigger = {}", v[TRIGGER]);
    v[DER_Y] = -v[Y];
}

impl FmuModel for Crash {
    const INFO: ModelInfo = ModelInfo {
        name: "Crash",
        description: "A model whose equations panic on demand",
        version: "1.0",
        model_exchange: true,
        co_simulation: true,
        event_indicators: 0,
        directional_derivatives: false,
        variable_step: true,
        default_experiment: DefaultExperiment {
            start: 0.0,
            stop: 1.0,
            tolerance: 1e-6,
            step: 0.01,
        },
        variables: CRASH_VARS,
    };

    fn initialize(v: &mut Values, _t: f64) -> ModelResult<Self> {
        equations(v);
        Ok(Crash)
    }

    type Evolving = ();

    fn evolving(&self) {}

    fn restore(_: &Values, _: f64, (): ()) -> ModelResult<Self> {
        Ok(Crash)
    }

    fn evaluate(&mut self, v: &mut Values, _t: f64) {
        equations(v);
    }
}

#[test]
fn a_panicking_step_is_fatal_and_the_instance_can_still_be_freed() {
    let sink = Box::<LogSink3>::default();
    let t = token_of::<Crash>();
    // SAFETY: valid strings, a logger and its sink that outlive the instance.
    let inst = unsafe {
        e3::instantiate_co_simulation::<Crash>(
            c"crash".as_ptr(),
            t.as_ptr(),
            std::ptr::null(),
            false,
            false,
            false,
            false,
            std::ptr::null(),
            0,
            sink.env(),
            Some(logger3()),
            None,
        )
    };
    assert!(!inst.is_null());
    let (trigger, y) = (TRIGGER as u32, Y as u32);
    let (mut a, mut b, mut c, mut d) = (false, false, false, 0.0);
    let mut out = [0.0];
    // SAFETY: a live instance; pointers to locals and arrays of the lengths passed.
    unsafe {
        assert_eq!(
            e3::enter_initialization_mode::<Crash>(inst, false, 0.0, 0.0, false, 0.0),
            fmi3OK
        );
        assert_eq!(e3::exit_initialization_mode::<Crash>(inst), fmi3OK);
        assert_eq!(e3::set_float64::<Crash>(inst, &trigger, 1, &1.0, 1), fmi3OK);
        let s = e3::do_step::<Crash>(inst, 0.0, 0.1, true, &mut a, &mut b, &mut c, &mut d);
        assert_eq!(s, fmi3Fatal);
        let log = sink.take();
        assert!(
            log.iter().any(|l| l.status == fmi3Fatal
                && l.message.contains("fmi3DoStep")
                && l.message.contains("crash: trigger = 1")),
            "{log:?}"
        );
        assert_eq!(
            e3::get_float64::<Crash>(inst, &y, 1, out.as_mut_ptr(), 1),
            fmi3Error
        );
        assert!(sink
            .take()
            .iter()
            .any(|l| l.message.contains("state Fatal")));
        e3::free_instance::<Crash>(inst);
    }
}
