//! The execution pattern of a sampled (discrete-time) model, owned by the layer: the model gives
//! its period and one sample; [`Sampled`] gives it Co-Simulation (every sample due in a
//! communication step, inputs held) and Model Exchange (each sample a time event), on the drift-free
//! [`SampleClock`] (sample_clock.rs).

use super::sample_clock::{ClockPosition, SampleClock};
use crate::{FmuModel, ModelInfo, ModelResult, Values};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// A model whose outputs change only at its samples, `t0 + k * period()`.
pub trait SampledModel: Clone + Send + 'static {
    const INFO: ModelInfo;

    /// What of the model evolves from sample to sample ([`FmuModel::Evolving`]).
    type Evolving: Clone + Send + Serialize + DeserializeOwned + 'static;

    /// Build the model from the parameters in `v` (refusing bad ones, naming them) and set the
    /// outputs' values before the first sample.
    fn initialize(v: &mut Values) -> ModelResult<Self>;

    /// The sample period, s (fixed at initialization).
    fn period(&self) -> f64;

    /// One sample at time `t` with the inputs in `v`: update the internal state and the outputs.
    fn sample(&mut self, v: &mut Values, t: f64);

    /// The part of the model an FMU state carries.
    fn evolving(&self) -> Self::Evolving;

    /// As [`FmuModel::restore`]: the model for the parameters in `v`, continuing from
    /// `evolving`.
    fn restore(v: &Values, evolving: Self::Evolving) -> ModelResult<Self>;
}

/// The FMU of a [`SampledModel`]: the model and its sample clock.
#[derive(Clone, Debug)]
pub struct Sampled<S> {
    clock: SampleClock,
    model: S,
}

/// What of a [`Sampled`] model evolves: where its clock stands and the model's own part (the
/// period comes from the model, which gets it from the parameters).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SampledEvolving<E> {
    clock: ClockPosition,
    model: E,
}

impl<S> Sampled<S> {
    /// The sampled model.
    pub fn model(&self) -> &S {
        &self.model
    }
}

impl<S: SampledModel> FmuModel for Sampled<S> {
    const INFO: ModelInfo = S::INFO;
    const EVALUATES: bool = false;
    type Evolving = SampledEvolving<S::Evolving>;

    fn initialize(v: &mut Values, t: f64) -> ModelResult<Self> {
        let model = S::initialize(v)?;
        Ok(Sampled {
            clock: SampleClock::new(t, model.period()),
            model,
        })
    }

    fn evolving(&self) -> Self::Evolving {
        SampledEvolving {
            clock: self.clock.position(),
            model: self.model.evolving(),
        }
    }

    fn restore(v: &Values, time: f64, e: Self::Evolving) -> ModelResult<Self> {
        let model = S::restore(v, e.model)?;
        let clock = SampleClock::restored(e.clock, model.period(), time)?;
        Ok(Sampled { clock, model })
    }

    /// The outputs are discrete: nothing changes between samples.
    fn evaluate(&mut self, _v: &mut Values, _t: f64) {}

    fn event_update(&mut self, v: &mut Values, t: f64) -> ModelResult<Option<f64>> {
        let model = &mut self.model;
        Ok(Some(self.clock.run_event(t, |_, tk| model.sample(v, tk))?))
    }

    fn do_step(&mut self, v: &mut Values, t: f64, h: f64) -> ModelResult {
        let model = &mut self.model;
        self.clock.run_step(t, h, |_, tk| model.sample(v, tk))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{declare_variables, DefaultExperiment, Var};

    declare_variables! {
        static VARS;
        PERIOD = Var::parameter("period", 0.01, "s", "").min(1e-6),
        IN = Var::input("in", "", ""),
        TOTAL = Var::discrete_output("total", "", "").depends(&[IN]),
    }

    /// Adds its input to `total` at every sample.
    #[derive(Clone)]
    struct Summer {
        period: f64,
    }

    impl SampledModel for Summer {
        const INFO: ModelInfo = ModelInfo {
            name: "Summer",
            description: "",
            version: "1",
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
            variables: VARS,
        };
        fn initialize(v: &mut Values) -> ModelResult<Self> {
            v[TOTAL] = 0.0;
            Ok(Summer { period: v[PERIOD] })
        }
        fn period(&self) -> f64 {
            self.period
        }
        fn sample(&mut self, v: &mut Values, _t: f64) {
            v[TOTAL] += v[IN];
        }
        type Evolving = ();
        fn evolving(&self) {}
        fn restore(v: &Values, (): ()) -> ModelResult<Self> {
            Ok(Summer { period: v[PERIOD] })
        }
    }

    #[test]
    fn co_simulation_takes_every_sample_of_a_step_and_model_exchange_one_per_event() {
        let mut v = vec![0.01, 2.0, 0.0];
        let mut cs = Sampled::<Summer>::initialize(&mut v, 1.0).unwrap();
        // Samples at 1.00, 1.01, 1.02 lie in [1.0, 1.025).
        cs.do_step(&mut v, 1.0, 0.025).unwrap();
        assert_eq!(v[TOTAL], 6.0);
        let mut w = vec![0.01, 2.0, 0.0];
        let mut me = Sampled::<Summer>::initialize(&mut w, 1.0).unwrap();
        let next = me.event_update(&mut w, 1.0).unwrap().unwrap();
        assert_eq!((w[TOTAL], next), (2.0, 1.01));
        assert_eq!(me.event_update(&mut w, 1.005).unwrap(), Some(1.01));
        assert_eq!(w[TOTAL], 2.0);
        // A restored model takes its period from the parameter, and the clock must fit it.
        let e = me.evolving();
        let back = Sampled::<Summer>::restore(&w, 1.005, e.clone()).unwrap();
        assert_eq!(back.model.period, 0.01);
        assert!(Sampled::<Summer>::restore(&w, 1.5, e.clone()).is_err());
        w[PERIOD] = 0.2;
        let slow = Sampled::<Summer>::restore(&w, 1.005, e).unwrap();
        assert_eq!(slow.model.period, 0.2);
    }
}
