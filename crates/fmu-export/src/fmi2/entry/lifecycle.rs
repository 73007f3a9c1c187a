//! Instantiation, setup, initialization, termination, reset, debug logging and the two version
//! queries.

use super::call;
use super::pointers::*;
use crate::ffi::*;
use crate::fsm::Func;
use crate::instance::Instance;
use crate::instance::{error, FmiResult};
use crate::logging::{Category, Logger};
use crate::model::FmuModel;
use std::ffi::{c_char, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

pub fn get_types_platform<M: FmuModel>() -> *const c_char {
    TYPES_PLATFORM.as_ptr()
}

pub fn get_version<M: FmuModel>() -> *const c_char {
    VERSION.as_ptr()
}

pub unsafe fn set_debug_logging<M: FmuModel>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    call::<M>(c, Func::SetDebugLogging, |inst| {
        // SAFETY: the importer passes nCategories strings (FMI 2.0 section 2.1.5).
        let ptrs = unsafe { input(categories, n, "categories") }?;
        let names = ptrs
            .iter()
            .enumerate()
            // SAFETY: each entry is a NUL-terminated category name.
            .map(|(i, &p)| unsafe { c_str(p, &format!("categories[{i}]")) })
            .collect::<FmiResult<Vec<&str>>>()?;
        inst.logger
            .set_debug_logging(logging_on != fmi2False, &names)
            .map_err(error)
    })
}

/// fmi2Instantiate: NULL for a wrong GUID, an unsupported type, NULL callbacks or logger, or an
/// empty instance name (each logged when there is a logger to log to).
pub unsafe fn instantiate<M: FmuModel>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-NULL; the importer passes a valid fmi2CallbackFunctions. We copy it, so it
    // need not outlive this call.
    let callbacks = unsafe { *functions };
    if callbacks.logger.is_none() {
        return std::ptr::null_mut();
    }
    let built = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: instanceName is NULL or NUL-terminated.
        let name = unsafe { c_str(instance_name, "instanceName") }.unwrap_or("");
        let logger = Logger::new(
            callbacks,
            CString::new(if name.is_empty() { "?" } else { name }).unwrap_or_default(),
            logging_on != fmi2False,
        );
        // SAFETY: fmuGUID and fmuResourceLocation are NULL or NUL-terminated strings.
        let result = unsafe { build::<M>(name, fmu_type, guid, resource_location) };
        match result {
            Ok((guid, cs, dir, start_values)) => {
                let n = start_values.len();
                let inst = Box::new(Instance::<M>::new(
                    &super::FMI2,
                    logger,
                    guid,
                    cs,
                    dir,
                    start_values,
                ));
                if n > 0 {
                    inst.log_event(&format!(
                        "{n} start values from resources/{}",
                        crate::start_values::FILE
                    ));
                }
                inst.log_event(&format!(
                    "instantiated {} for {}",
                    M::INFO.name,
                    if cs {
                        "Co-Simulation"
                    } else {
                        "Model Exchange"
                    }
                ));
                Box::into_raw(inst) as fmi2Component
            }
            Err(e) => {
                logger.log(
                    fmi2Status::fmi2Error,
                    Category::StatusError,
                    &format!("fmi2Instantiate: {}", e.message),
                );
                std::ptr::null_mut()
            }
        }
    }));
    built.unwrap_or(std::ptr::null_mut())
}

/// What fmi2Instantiate found: the GUID, Co-Simulation or not, the resource folder and the
/// start values shipped in it.
type Built = (String, bool, Option<std::path::PathBuf>, Vec<(usize, f64)>);

/// The checks of fmi2Instantiate: the GUID, the interface type, the resource location and the
/// start values in the resources.
unsafe fn build<M: FmuModel>(
    name: &str,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
) -> FmiResult<Built> {
    if name.trim().is_empty() {
        return Err(error(
            "instanceName is empty, blank or NULL (it needs a visible character)",
        ));
    }
    let info = &M::INFO;
    let cs = match fmu_type {
        fmi2ModelExchange if info.model_exchange => false,
        fmi2CoSimulation if info.co_simulation => true,
        fmi2ModelExchange | fmi2CoSimulation => {
            return Err(error(format!(
                "{} does not support {}",
                info.name,
                if fmu_type == fmi2CoSimulation {
                    "Co-Simulation"
                } else {
                    "Model Exchange"
                }
            )))
        }
        t => return Err(error(format!("unknown fmuType {t}"))),
    };
    let ours = crate::metadata::guid::<M>()
        .map_err(|e| error(format!("the model declaration is broken: {e}")))?;
    // SAFETY: by this function's contract.
    let given = unsafe { c_str(guid, "fmuGUID") }?;
    if given != ours {
        return Err(error(format!(
            "fmuGUID {given} does not match {}'s GUID {ours}",
            info.name
        )));
    }
    let dir = if resource_location.is_null() {
        None
    } else {
        // SAFETY: by this function's contract.
        let loc = unsafe { c_str(resource_location, "fmuResourceLocation") }?;
        if loc.is_empty() {
            return Ok((ours.to_string(), cs, None, Vec::new()));
        }
        Some(
            crate::uri::file_uri_to_path(loc)
                .map_err(|e| error(format!("fmuResourceLocation: {e}")))?,
        )
    };
    let start_values = match &dir {
        Some(d) => crate::start_values::load(info, d, &super::FMI2).map_err(error)?,
        None => Vec::new(),
    };
    Ok((ours.to_string(), cs, dir, start_values))
}

pub unsafe fn free_instance<M: FmuModel>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let mut legal = false;
    call::<M>(c, Func::FreeInstance, |_| {
        legal = true;
        Ok(())
    });
    if legal {
        // SAFETY: c came from Box::into_raw in fmi2Instantiate and is freed exactly once: the
        // importer must not use it afterwards.
        let inst = unsafe { Box::from_raw(c as *mut Instance<M>) };
        // Dropping only frees memory; a panic here would be a bug in a Drop impl of the model.
        let _ = catch_unwind(AssertUnwindSafe(move || drop(inst)));
    }
}

pub unsafe fn setup_experiment<M: FmuModel>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    call::<M>(c, Func::SetupExperiment, |inst| {
        inst.setup_experiment(
            (tolerance_defined != fmi2False).then_some(tolerance),
            start_time,
            (stop_time_defined != fmi2False).then_some(stop_time),
        )
    })
}

pub unsafe fn enter_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, Func::EnterInitializationMode, |i| {
        i.enter_initialization_mode()
    })
}

pub unsafe fn exit_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, Func::ExitInitializationMode, |i| {
        i.exit_initialization_mode()
    })
}

pub unsafe fn terminate<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, Func::Terminate, |i| i.terminate())
}

pub unsafe fn reset<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, Func::Reset, |i| i.reset())
}
