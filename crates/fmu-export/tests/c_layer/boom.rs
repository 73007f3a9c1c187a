//! A tiny test model of the layer whose equations panic for large inputs (panics.rs), and a
//! second model type for the FMU-state tests (fmu_state.rs).

use fmu_export::{declare_variables, DefaultExperiment, FmuModel, ModelInfo, ModelResult};
use fmu_export::{Values, Var};

/// Above this input the equations panic.
const LIMIT: f64 = 100.0;

declare_variables! {
    pub static BOOM_VARS;
    U = Var::input("u", "N", "Force; above LIMIT the equations panic"),
    X = Var::state_output("x", "m", "Position").start(1.0),
    DER_X = Var::derivative("der(x)", X, "m/s", "Derivative of x").depends(&[X, U]),
}

/// x' = u - x, with equations that panic for u > LIMIT.
#[derive(Clone)]
pub struct Boom;

fn equations(v: &mut Values) {
    if v[U] > LIMIT {
        panic!("boom: u = {} is above {LIMIT}", v[U]);
    }
    v[DER_X] = v[U] - v[X];
}

impl FmuModel for Boom {
    const INFO: ModelInfo = ModelInfo {
        name: "Boom",
        description: "A model whose equations panic for large inputs",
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
        variables: BOOM_VARS,
    };

    fn initialize(v: &mut Values, _t: f64) -> ModelResult<Self> {
        equations(v);
        Ok(Boom)
    }

    type Evolving = ();

    fn evolving(&self) {}

    fn restore(_: &Values, _: f64, (): ()) -> ModelResult<Self> {
        Ok(Boom)
    }

    fn evaluate(&mut self, v: &mut Values, _t: f64) {
        equations(v);
    }
}
