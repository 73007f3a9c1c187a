//! The FMI 3.0 backend, the mirror of the FMI 2.0 one (fmi2/) over the same core and the same
//! [`ModelInfo`] declarations: the FMI 3.0 modelDescription.xml ([`xml`]; fmu-build checks it in
//! as `modelDescription/fmi3/<id>.xml`), the C types ([`ffi`]), the one table of the 75 FMI 3.0
//! functions with their allowed states ([`functions`]) and the state machine generated from it
//! ([`fsm`]), every signature checked at compile time against fmi-sys's bindings of the
//! standard's headers (tests), the importer's logger (logger.rs) and the C entry points
//! ([`entry`]). Its words for the core's messages are [`FMI3`].
//!
//! How a declaration maps onto FMI 3.0 (what FMI 3.0 needs that FMI 2.0 declarations lack):
//! - Value references: a declared variable keeps its FMI 2.0 one (its index in the declaration).
//! - Types: Real -> `Float64`, Integer -> `Int32` (min/max/start must fit in 32 bits, else an
//!   error names the variable), Boolean -> `Boolean`.
//! - FMI 3.0 requires exactly one `independent` variable; FMI 2.0 declarations have none. Unless
//!   one is declared, the XML adds a Float64 `time` (unit s if the model uses s) at value
//!   reference [`xml::TIME_VR`] = 1000000000, far above the declared ones so that adding
//!   variables never moves it. A declared non-independent variable named `time` is an error.
//! - FMI 3.0 has no numberOfEventIndicators: event indicators are variables listed in
//!   `<ModelStructure><EventIndicator>`. The XML adds `eventIndicator1..n`, local continuous
//!   Float64 at [`xml::EVENT_INDICATOR_VR`] + k - 1, in the order of the model's event-indicator
//!   array, without `dependencies` (the declaration does not say; omitted means all knowns).
//! - `derivative` and ModelStructure's `valueReference` / `dependencies` are value references,
//!   not FMI 2.0's 1-based indices; the dependency sets are the FMI 2.0 ones.
//! - Interface flags: FMI 2.0's canGetAndSetFMUstate / canSerializeFMUstate /
//!   providesDirectionalDerivative become canGetAndSetFMUState / canSerializeFMUState /
//!   providesDirectionalDerivatives; completedIntegratorStepNotNeeded="true" becomes
//!   needsCompletedIntegratorStep="false"; canNotUseMemoryManagementFunctions is gone (FMI 3.0
//!   has no memory callbacks); Co-Simulation says hasEventMode="false".
//! - guid becomes instantiationToken: the hash of the declaration for FMI 3.0 (guid.rs).
//!
//! The C entry points ([`entry`], wrapped for one model type by `export_fmi3!` of [`export`])
//! serve these value references: `time` and the event indicators are read-only Float64.
//!
//! [`ModelInfo`]: crate::model::ModelInfo

#[cfg(test)]
mod abi_check;
pub mod entry;
mod export;
pub mod ffi;
pub mod fsm;
pub mod functions;
mod logger;
pub mod xml;

use crate::core::state::State;
use crate::core::status::Status;
use crate::core::version::{Operation, Version};
use crate::model::VarType;

fn function(op: Operation) -> &'static str {
    match op {
        Operation::SetupExperiment => "fmi3EnterInitializationMode",
        Operation::ExitInitializationMode => "fmi3ExitInitializationMode",
        Operation::SetTime => "fmi3SetTime",
    }
}

fn status_name(s: Status) -> &'static str {
    ffi::fmi3Status::from(s).name()
}

fn state_name(s: State) -> &'static str {
    fsm::fmi3_state(s).name()
}

fn type_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
    }
}

/// The words and rules of FMI 3.0 for the core (core/version.rs): its function, type, status
/// and state names, and fmi3SetFloat64 of continuous states in Event Mode and Continuous-Time
/// Mode.
pub static FMI3: Version = Version {
    function,
    token_argument: "instantiationToken",
    token_name: "instantiationToken",
    false_literal: "fmi3False",
    integer_type: "fmi3Int32",
    directional_attribute: "providesDirectionalDerivatives",
    type_name,
    state_name,
    status_name,
    states_settable_after_initialization: true,
};
