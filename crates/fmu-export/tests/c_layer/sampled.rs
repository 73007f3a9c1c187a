//! A sampled model (`Sampled<S>`) through the C layer. Its reads compute and scan nothing
//! (`FmuModel::EVALUATES` is false, docs/FMI.md), so these tests check what that relies on: a
//! sample that writes a non-finite value is refused by the call that ran it, naming the variable,
//! and a read hands out exactly what the last sample and the last set wrote.

use crate::boom::Boom;
use crate::harness::CInstance;
use fmu_export::tooling::fmi2::ffi::*;
use fmu_export::{declare_variables, FmuModel, ModelInfo, ModelResult, Values, Var};
use fmu_export::{Sampled, SampledModel};

declare_variables! {
    static VARS;
    PERIOD = Var::parameter("period", 0.01, "s", "Sample period").min(1e-6),
    GAIN = Var::input("gain", "1", "Factor applied at every sample"),
    ACC = Var::discrete_output("acc", "1", "Product of the gains sampled so far").depends(&[GAIN]),
}

/// `acc` is multiplied by `gain` at every sample: a large gain overflows it to infinity.
#[derive(Clone)]
struct Multiplier {
    period: f64,
}

impl SampledModel for Multiplier {
    // The other fields as the layer's other test model has them.
    const INFO: ModelInfo = ModelInfo {
        name: "Multiplier",
        description: "A sampled product of its input",
        variables: VARS,
        ..<Boom as FmuModel>::INFO
    };
    fn initialize(v: &mut Values) -> ModelResult<Self> {
        v[ACC] = 1.0;
        Ok(Multiplier { period: v[PERIOD] })
    }
    fn period(&self) -> f64 {
        self.period
    }
    fn sample(&mut self, v: &mut Values, _t: f64) {
        v[ACC] *= v[GAIN];
    }
    type Evolving = ();
    fn evolving(&self) {}
    fn restore(v: &Values, (): ()) -> ModelResult<Self> {
        Ok(Multiplier { period: v[PERIOD] })
    }
}

type Fmu = Sampled<Multiplier>;

#[test]
fn co_simulation_reads_what_the_samples_wrote_and_a_step_that_overflows_is_refused() {
    let inst = CInstance::<Fmu>::cs();
    inst.init(0.0);
    assert_eq!(inst.set_reals(&[GAIN], &[1e200]), fmi2Status::fmi2OK);
    // [0, 0.01) holds the sample at 0.
    assert_eq!(inst.do_step(0.0, 0.01), fmi2Status::fmi2OK);
    assert_eq!(
        inst.get_reals(&[ACC, GAIN]),
        (fmi2Status::fmi2OK, vec![1e200, 1e200])
    );
    // A set between samples changes the input, not the output.
    assert_eq!(inst.set_reals(&[GAIN], &[2.0]), fmi2Status::fmi2OK);
    assert_eq!(
        inst.get_reals(&[GAIN, ACC]),
        (fmi2Status::fmi2OK, vec![2.0, 1e200])
    );
    assert_eq!(inst.set_reals(&[GAIN], &[1e200]), fmi2Status::fmi2OK);
    // The sample at 0.01 gives 1e400: the step is refused, naming the output.
    assert_eq!(inst.do_step(0.01, 0.01), fmi2Status::fmi2Error);
    inst.assert_logged(fmi2Status::fmi2Error, &["fmi2DoStep", "\"acc\"", "inf"]);
    // Nor does a read hand the infinity out afterwards.
    let (status, _) = inst.get_reals(&[ACC]);
    assert_eq!(status, fmi2Status::fmi2Error);
    inst.assert_logged(fmi2Status::fmi2Error, &["\"acc\"", "inf"]);
}

#[test]
fn model_exchange_refuses_the_event_that_overflows() {
    let inst = CInstance::<Fmu>::me();
    inst.init(0.0);
    assert_eq!(inst.set_reals(&[GAIN], &[1e200]), fmi2Status::fmi2OK);
    // The first event iteration samples at 0.
    let (status, info) = inst.new_discrete_states();
    assert_eq!(status, fmi2Status::fmi2OK, "{:?}", inst.logs());
    assert_eq!(info.nextEventTime, 0.01);
    assert_eq!(inst.get_reals(&[ACC]), (fmi2Status::fmi2OK, vec![1e200]));
    assert_eq!(inst.enter_continuous_time_mode(), fmi2Status::fmi2OK);
    assert_eq!(inst.set_time(0.01), fmi2Status::fmi2OK);
    assert_eq!(inst.enter_event_mode(), fmi2Status::fmi2OK);
    let (status, _) = inst.new_discrete_states();
    assert_eq!(status, fmi2Status::fmi2Error);
    inst.assert_logged(fmi2Status::fmi2Error, &["\"acc\"", "inf"]);
}
