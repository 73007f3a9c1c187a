//! Turn a Rust model into an FMI 2.0 and FMI 3.0 Functional Mock-up Unit: declare its
//! variables once, write its equations, and get every C entry point of Model Exchange and
//! Co-Simulation, the modelDescription.xml of both versions, the GUID and instantiationToken,
//! FMU states and their serialization, with the checks an importer's mistakes need (call
//! sequence, value references, types, ranges, non-finite numbers, bounded work per call, no
//! panic across the C boundary).
//!
//! # A complete FMU
//!
//! A model is a declaration ([`declare_variables!`] with [`Var`]s, a [`ModelInfo`]) and an
//! implementation of [`FmuModel`]. Its `cdylib` crate, named after the model, exports it with
//! [`export_fmu!`] (the 44 `fmi2*` functions) and, if wanted, [`export_fmi3!`] (the 75 `fmi3*`
//! functions) from the same library:
//!
//! ```
//! use fmu_export::{declare_variables, DefaultExperiment, FmuModel, ModelInfo, ModelResult};
//! use fmu_export::{Values, Var};
//!
//! declare_variables! {
//!     pub static VARIABLES;
//!     K = Var::parameter("k", 0.5, "1/s", "Decay rate").min(0.0),
//!     U = Var::input("u", "kg/s", "Inflow"),
//!     X = Var::state_output("x", "kg", "Mass in the tank").start(1.0),
//!     DER_X = Var::derivative("der(x)", X, "kg/s", "Rate of change of x").depends(&[X, U]),
//! }
//!
//! /// x' = u - k x. The struct holds what the model derives from its parameters.
//! #[derive(Clone)]
//! pub struct Tank {
//!     k: f64,
//! }
//!
//! impl FmuModel for Tank {
//!     const INFO: ModelInfo = ModelInfo {
//!         name: "Tank",
//!         description: "A tank that drains at a rate proportional to its content",
//!         version: "1.0",
//!         model_exchange: true,
//!         co_simulation: true,
//!         event_indicators: 0,
//!         directional_derivatives: false,
//!         variable_step: true,
//!         default_experiment: DefaultExperiment {
//!             start: 0.0,
//!             stop: 10.0,
//!             tolerance: 1e-6,
//!             step: 0.01,
//!         },
//!         variables: VARIABLES,
//!     };
//!     // Nothing of the model evolves but its state, which the layer keeps among the values.
//!     type Evolving = ();
//!
//!     fn initialize(v: &mut Values, t: f64) -> ModelResult<Self> {
//!         let mut tank = Tank { k: v[K] };
//!         tank.evaluate(v, t);
//!         Ok(tank)
//!     }
//!     fn evolving(&self) {}
//!     fn restore(v: &Values, _time: f64, _evolving: ()) -> ModelResult<Self> {
//!         Ok(Tank { k: v[K] })
//!     }
//!     fn evaluate(&mut self, v: &mut Values, _t: f64) {
//!         v[DER_X] = v[U] - self.k * v[X];
//!     }
//! }
//!
//! // In the model's cdylib crate (`[lib] crate-type = ["cdylib"]`, package name `Tank`):
//! fmu_export::export_fmu!(Tank);
//! fmu_export::export_fmi3!(Tank);
//!
//! # fn main() {
//! // Co-Simulation comes from the Model Exchange equations (RK4, `FmuModel::do_step`). The
//! // test `export_fmu!` adds to that crate checks the declaration and renders the XML:
//! fmu_export::tooling::check_model::<Tank>().unwrap();
//! let xml = fmu_export::tooling::fmi2::xml::model_description(&Tank::INFO).unwrap();
//! assert!(xml.contains(r#"<ScalarVariable name="der(x)" valueReference="3""#));
//! # }
//! ```
//!
//! The layer writes no files: an FMU is the zip of `modelDescription.xml` (from
//! [`tooling::fmi2::xml::model_description`], or [`tooling::fmi3::xml::model_description`] for
//! an FMI 3.0 archive) and the library under `binaries/<platform>/<name>.<so|dll|dylib>`
//! (FMI 3.0: `binaries/x86_64-linux/` and the like). The ballbot-fmu project's `fmu-build`
//! packages its FMUs that way; its docs/FMI.md, "Adding an FMU", walks through all of it.
//!
//! # What the crate gives
//!
//! - The declaration: [`Var`] (with `const fn` constructors such as [`Var::parameter`],
//!   [`Var::input`], [`Var::state_output`], [`Var::derivative`]), [`Causality`],
//!   [`Variability`], [`Initial`], [`VarType`], [`ModelInfo`], [`DefaultExperiment`] and
//!   [`declare_variables!`], which also makes typed handles ([`Int`], [`Bool`], [`Group`]).
//!   A variable's value reference is its index in the declaration.
//! - The model: [`FmuModel`], with [`Values`] (every variable's value by value reference) and
//!   [`ModelResult`] (an error is a message naming the culprit). A sampled controller implements
//!   [`SampledModel`] instead and exports [`Sampled<S>`](Sampled): Co-Simulation steps and Model
//!   Exchange time events from one sample function. [`rk4_do_step`] is the default
//!   Co-Simulation step of a continuous model; [`check_work`] and [`MAX_WORK_PER_CALL`] bound
//!   the work of a call.
//! - The export: [`export_fmu!`] and [`export_fmi3!`].
//! - [`example`]: the Oscillator, a model that uses all of the above.
//! - [`tooling`]: what a packager or a test needs (XML writers, GUID, declaration checks and
//!   their typed errors, function tables, state machines, the C bodies to drive in-process).
//!
//! Inside, a version-neutral core (one instance, its own status and states) is spoken to by two
//! mirrored backends, FMI 2.0 and FMI 3.0, through one guard per call; the project's
//! docs/ARCHITECTURE.md and docs/FMI.md describe the files.

mod c_abi;
mod core;
mod fmi2;
mod fmi3;
mod model;
pub mod tooling;

pub use crate::model::example;
pub use crate::model::{
    check_work, rk4_do_step, Bool, Causality, DefaultExperiment, FmuModel, Group, Initial, Int,
    ModelInfo, ModelResult, Sampled, SampledEvolving, SampledModel, Values, Var, VarType,
    Variability, MAX_WORK_PER_CALL,
};

/// What the export macros' expansions name; not an API.
#[doc(hidden)]
pub mod __private {
    pub mod fmi2 {
        pub use crate::fmi2::export::check_model;
        pub use crate::fmi2::{entry, ffi};
    }
    pub mod fmi3 {
        pub use crate::fmi3::{entry, ffi};
    }
}

/// The crate's README, whose example is compiled as a test.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
