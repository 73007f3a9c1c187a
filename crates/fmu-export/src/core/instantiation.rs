//! What instantiation checks and does in both FMI versions once the backend has read its C
//! arguments: a visible instance name, an interface the model has, the model's token (the GUID
//! or the instantiationToken) equal to the importer's, and the new instance's first log lines.
//! The backends keep what differs (FMI 2.0's fmuType and resource URI, FMI 3.0's three
//! instantiate functions and resource path; fmi2/entry/lifecycle.rs, fmi3/entry/lifecycle.rs).

use super::instance::Instance;
use super::logging::Logger;
use super::start_values;
use super::status::{error, FmiResult, Refusal};
use super::version::Version;
use crate::model::FmuModel;
use std::fmt::Display;

/// The instance name needs a visible character.
pub fn check_instance_name(name: &str) -> FmiResult {
    if name.trim().is_empty() {
        return Err(error(
            "instanceName is empty, blank or NULL (it needs a visible character)",
        ));
    }
    Ok(())
}

/// The model supports the interface asked for.
pub fn check_interface<M: FmuModel>(co_simulation: bool) -> FmiResult {
    let info = &M::INFO;
    let supported = if co_simulation {
        info.co_simulation
    } else {
        info.model_exchange
    };
    if supported {
        return Ok(());
    }
    Err(error(format!(
        "{} does not support {}",
        info.name,
        interface_name(co_simulation)
    )))
}

/// The token the importer passed (`given`) is the model's (`ours`).
pub fn check_token<M: FmuModel>(version: &Version, given: &str, ours: &str) -> FmiResult {
    if given == ours {
        return Ok(());
    }
    Err(error(format!(
        "{} {given} does not match {}'s {} {ours}",
        version.token_argument,
        M::INFO.name,
        version.token_name
    )))
}

/// The refusal of an instance whose model's declaration is broken.
pub fn declaration_broken(e: impl Display) -> Refusal {
    error(format!("the model declaration is broken: {e}"))
}

/// "Co-Simulation" or "Model Exchange".
pub fn interface_name(co_simulation: bool) -> &'static str {
    if co_simulation {
        "Co-Simulation"
    } else {
        "Model Exchange"
    }
}

/// The start values in the resources folder `dir`, if there is one.
pub fn start_values_in<M: FmuModel>(
    dir: Option<&std::path::Path>,
    version: &Version,
) -> FmiResult<Vec<(usize, f64)>> {
    match dir {
        Some(d) => start_values::load(&M::INFO, d, version).map_err(error),
        None => Ok(Vec::new()),
    }
}

/// A new instance that passed the checks, after its first log lines (the start values it took
/// from its resources, the interface).
pub fn instantiated<M: FmuModel>(
    version: &'static Version,
    logger: Logger,
    guid: String,
    co_simulation: bool,
    start_values: Vec<(usize, f64)>,
) -> Box<Instance<M>> {
    let n = start_values.len();
    let inst = Box::new(Instance::<M>::new(
        version,
        logger,
        guid,
        co_simulation,
        start_values,
    ));
    if n > 0 {
        inst.log_event(&format!(
            "{n} start values from resources/{}",
            start_values::FILE
        ));
    }
    inst.log_event(&format!(
        "instantiated {} for {}",
        M::INFO.name,
        interface_name(co_simulation)
    ));
    inst
}
