//! The FMI 2.0 backend: the C types ([`ffi`]), the one table of the 44 functions
//! ([`functions`]) with the state machine generated from it ([`fsm`]), the C entry points
//! ([`entry`], wrapped for one model type by `export_fmu!` of export.rs) over the core's
//! instance, the importer's printf-like logger (logger.rs), fmuResourceLocation URIs (uri.rs)
//! and the modelDescription.xml ([`xml`]). Its words for the core's messages are [`FMI2`].

#[cfg(test)]
mod abi_check;
pub mod entry;
pub(crate) mod export;
pub mod ffi;
pub mod fsm;
pub mod functions;
mod logger;
mod uri;
pub mod xml;

use crate::core::state::State;
use crate::core::status::Status;
use crate::core::version::{Operation, Version};

fn function(op: Operation) -> &'static str {
    match op {
        Operation::SetupExperiment => "fmi2SetupExperiment",
        Operation::ExitInitializationMode => "fmi2ExitInitializationMode",
        Operation::SetTime => "fmi2SetTime",
    }
}

fn status_name(s: Status) -> &'static str {
    ffi::fmi2Status::from(s).name()
}

/// The words and rules of FMI 2.0 for the core (core/version.rs).
pub static FMI2: Version = Version {
    function,
    token_argument: "fmuGUID",
    token_name: "GUID",
    false_literal: "fmi2False",
    integer_type: "fmi2Integer",
    directional_attribute: "providesDirectionalDerivative",
    type_name: crate::core::access::type_name,
    state_name: State::name,
    status_name,
    states_settable_after_initialization: false,
};
