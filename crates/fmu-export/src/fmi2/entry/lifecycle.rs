//! Instantiation, setup, initialization, termination, reset, debug logging and the two version
//! queries.

use super::call;
use crate::c_abi::arrays::{c_str, input};
use crate::c_abi::handle::{free, into_handle};
use crate::core::instantiation::{
    check_instance_name, check_interface, check_token, declaration_broken, instantiated,
    start_values_in,
};
use crate::core::logging::{Category, LogSink, Logger};
use crate::core::status::{error, FmiResult, Status};
use crate::fmi2::ffi::*;
use crate::fmi2::fsm::Func;
use crate::fmi2::logger::Fmi2Logger;
use crate::fmi2::FMI2;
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
        let sink = Fmi2Logger {
            callbacks,
            instance_name: CString::new(if name.is_empty() { "?" } else { name })
                .unwrap_or_default(),
        };
        // SAFETY: fmuGUID and fmuResourceLocation are NULL or NUL-terminated strings.
        match unsafe { build::<M>(name, fmu_type, guid, resource_location) } {
            Ok((guid, cs, start_values)) => {
                let logger = Logger::new(Box::new(sink), logging_on != fmi2False);
                into_handle(instantiated::<M>(&FMI2, logger, guid, cs, start_values))
            }
            Err(e) => {
                sink.write(
                    Status::Error,
                    Category::StatusError,
                    &format!("fmi2Instantiate: {}", e.message),
                );
                std::ptr::null_mut()
            }
        }
    }));
    built.unwrap_or(std::ptr::null_mut())
}

/// What fmi2Instantiate found: the GUID, Co-Simulation or not, and the start values shipped in
/// the resources.
type Built = (String, bool, Vec<(usize, f64)>);

/// The checks of fmi2Instantiate: the GUID, the interface type, the resource location and the
/// start values in the resources.
unsafe fn build<M: FmuModel>(
    name: &str,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
) -> FmiResult<Built> {
    check_instance_name(name)?;
    let cs = match fmu_type {
        fmi2ModelExchange => false,
        fmi2CoSimulation => true,
        t => return Err(error(format!("unknown fmuType {t}"))),
    };
    check_interface::<M>(cs)?;
    let ours = crate::core::metadata::guid::<M>().map_err(declaration_broken)?;
    // SAFETY: by this function's contract.
    let given = unsafe { c_str(guid, "fmuGUID") }?;
    check_token::<M>(&FMI2, given, ours)?;
    let dir = if resource_location.is_null() {
        None
    } else {
        // SAFETY: by this function's contract.
        let loc = unsafe { c_str(resource_location, "fmuResourceLocation") }?;
        if loc.is_empty() {
            return Ok((ours.to_string(), cs, Vec::new()));
        }
        Some(
            crate::fmi2::uri::file_uri_to_path(loc)
                .map_err(|e| error(format!("fmuResourceLocation: {e}")))?,
        )
    };
    let start_values = start_values_in::<M>(dir.as_deref(), &FMI2)?;
    Ok((ours.to_string(), cs, start_values))
}

pub unsafe fn free_instance<M: FmuModel>(c: fmi2Component) {
    // SAFETY: the importer's handle, by the standard's contract.
    unsafe { free::<Func, M>(c, Func::FreeInstance) }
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
