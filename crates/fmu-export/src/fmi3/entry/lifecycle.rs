//! Instantiation (Model Exchange, Co-Simulation; Scheduled Execution refused), debug logging,
//! initialization, event mode, termination, reset, freeing and the version query.

use super::call;
use crate::c_abi::arrays::{c_str, input};
use crate::c_abi::handle::{free, into_handle};
use crate::core::instantiation::{
    check_instance_name, check_interface, check_token, declaration_broken, instantiated,
    start_values_in,
};
use crate::core::logging::{Category, LogSink, Logger};
use crate::core::status::{error, FmiResult, Status};
use crate::fmi3::ffi::*;
use crate::fmi3::fsm::Fmi3Func;
use crate::fmi3::logger::Fmi3Logger;
use crate::fmi3::FMI3;
use crate::model::FmuModel;
use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

pub fn get_version<M: FmuModel>() -> *const c_char {
    VERSION.as_ptr()
}

pub unsafe fn set_debug_logging<M: FmuModel>(
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    call::<M>(c, Fmi3Func::SetDebugLogging, |inst| {
        // SAFETY: the importer passes nCategories strings (FMI 3.0 fmi3SetDebugLogging).
        let ptrs = unsafe { input(categories, n, "categories") }?;
        let names = ptrs
            .iter()
            .enumerate()
            // SAFETY: each entry is a NUL-terminated category name.
            .map(|(i, &p)| unsafe { c_str(p, &format!("categories[{i}]")) })
            .collect::<FmiResult<Vec<&str>>>()?;
        inst.logger
            .set_debug_logging(logging_on, &names)
            .map_err(error)
    })
}

/// The checks and construction shared by the instantiate functions: the instance name, the
/// interface, the instantiationToken, the resource path and the start values shipped there.
/// Errors (and `refusal`, a reason given by the caller) are logged as `f` and give NULL.
unsafe fn instantiate<M: FmuModel>(
    f: Fmi3Func,
    co_simulation: bool,
    name: fmi3String,
    token: fmi3String,
    resources: fmi3String,
    logging_on: bool,
    sink: Fmi3Logger,
    refusal: Option<String>,
) -> fmi3Instance {
    let built = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: instanceName is NULL or NUL-terminated.
        let name = unsafe { c_str(name, "instanceName") }.unwrap_or("");
        let result = match refusal {
            Some(why) => Err(error(why)),
            // SAFETY: the token and the resource path are NULL or NUL-terminated strings.
            None => unsafe { build::<M>(name, co_simulation, token, resources) },
        };
        match result {
            Ok((guid, start_values)) => {
                let logger = Logger::new(Box::new(sink), logging_on);
                into_handle(instantiated::<M>(
                    &FMI3,
                    logger,
                    guid,
                    co_simulation,
                    start_values,
                ))
            }
            Err(e) => {
                sink.write(
                    Status::Error,
                    Category::StatusError,
                    &format!("{}: {}", f.name(), e.message),
                );
                std::ptr::null_mut()
            }
        }
    }));
    built.unwrap_or(std::ptr::null_mut())
}

/// What instantiation found: the FMI 2.0 GUID (it tags FMU states, so both versions' states of
/// one FMU are alike) and the start values in the resources.
type Built = (String, Vec<(usize, f64)>);

unsafe fn build<M: FmuModel>(
    name: &str,
    co_simulation: bool,
    token: fmi3String,
    resources: fmi3String,
) -> FmiResult<Built> {
    check_instance_name(name)?;
    check_interface::<M>(co_simulation)?;
    let ours = crate::core::metadata::instantiation_token::<M>().map_err(declaration_broken)?;
    // SAFETY: by this function's contract.
    let given = unsafe { c_str(token, "instantiationToken") }?;
    check_token::<M>(&FMI3, given, ours)?;
    let guid = crate::core::metadata::guid::<M>().map_err(declaration_broken)?;
    // FMI 3.0 passes the resources folder as a native path (not a URI), NULL if there is none.
    let dir = if resources.is_null() {
        None
    } else {
        // SAFETY: by this function's contract.
        let loc = unsafe { c_str(resources, "resourcePath") }?;
        (!loc.is_empty()).then(|| std::path::PathBuf::from(loc))
    };
    let start_values = start_values_in::<M>(dir.as_deref().filter(|d| d.is_dir()), &FMI3)?;
    Ok((guid.to_string(), start_values))
}

pub unsafe fn instantiate_model_exchange<M: FmuModel>(
    name: fmi3String,
    token: fmi3String,
    resources: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    env: fmi3InstanceEnvironment,
    log: Option<fmi3LogMessageCallback>,
) -> fmi3Instance {
    // SAFETY: the importer's strings and callback, by the standard's contract.
    unsafe {
        instantiate::<M>(
            Fmi3Func::InstantiateModelExchange,
            false,
            name,
            token,
            resources,
            logging_on,
            Fmi3Logger { log, env },
            None,
        )
    }
}

/// Co-Simulation without Event Mode: this layer's Co-Simulation has no events inside a step
/// (hasEventMode="false" in the XML), so eventModeUsed is refused. earlyReturnAllowed is only a
/// permission to return early from fmi3DoStep; the steps here never do (earlyReturn = false).
pub unsafe fn instantiate_co_simulation<M: FmuModel>(
    name: fmi3String,
    token: fmi3String,
    resources: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required: *const fmi3ValueReference,
    _n_required: usize,
    env: fmi3InstanceEnvironment,
    log: Option<fmi3LogMessageCallback>,
    _intermediate: Option<fmi3IntermediateUpdateCallback>,
) -> fmi3Instance {
    let refusal = event_mode_used.then(|| {
        format!(
            "eventModeUsed = true, but {} has no Co-Simulation Event Mode (hasEventMode=\"false\")",
            M::INFO.name
        )
    });
    // SAFETY: the importer's strings and callback, by the standard's contract.
    unsafe {
        instantiate::<M>(
            Fmi3Func::InstantiateCoSimulation,
            true,
            name,
            token,
            resources,
            logging_on,
            Fmi3Logger { log, env },
            refusal,
        )
    }
}

pub unsafe fn instantiate_scheduled_execution<M: FmuModel>(
    name: fmi3String,
    token: fmi3String,
    resources: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    env: fmi3InstanceEnvironment,
    log: Option<fmi3LogMessageCallback>,
    _clock_update: Option<fmi3ClockUpdateCallback>,
    _lock: Option<fmi3LockPreemptionCallback>,
    _unlock: Option<fmi3UnlockPreemptionCallback>,
) -> fmi3Instance {
    let why = format!(
        "{} does not support Scheduled Execution (no <ScheduledExecution> in its modelDescription.xml)",
        M::INFO.name
    );
    // SAFETY: the importer's strings and callback, by the standard's contract.
    unsafe {
        instantiate::<M>(
            Fmi3Func::InstantiateScheduledExecution,
            false,
            name,
            token,
            resources,
            logging_on,
            Fmi3Logger { log, env },
            Some(why),
        )
    }
}

pub unsafe fn free_instance<M: FmuModel>(c: fmi3Instance) {
    // SAFETY: the importer's handle, by the standard's contract.
    unsafe { free::<Fmi3Func, M>(c, Fmi3Func::FreeInstance) }
}

/// FMI 3.0 folds FMI 2.0's fmi2SetupExperiment into this call.
pub unsafe fn enter_initialization_mode<M: FmuModel>(
    c: fmi3Instance,
    tol_def: fmi3Boolean,
    tol: fmi3Float64,
    t0: fmi3Float64,
    t1_def: fmi3Boolean,
    t1: fmi3Float64,
) -> fmi3Status {
    call::<M>(c, Fmi3Func::EnterInitializationMode, |i| {
        i.setup_experiment(tol_def.then_some(tol), t0, t1_def.then_some(t1))?;
        i.enter_initialization_mode()
    })
}

pub unsafe fn exit_initialization_mode<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    call::<M>(c, Fmi3Func::ExitInitializationMode, |i| {
        i.exit_initialization_mode()
    })
}

/// Model Exchange only: Co-Simulation without Event Mode never enters it (the state machine
/// allows the call in Step Mode only for instances with eventModeUsed, which are refused).
pub unsafe fn enter_event_mode<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    call::<M>(c, Fmi3Func::EnterEventMode, |i| {
        if i.is_co_simulation() {
            return Err(error(
                "this Co-Simulation instance has no Event Mode (eventModeUsed = false)",
            ));
        }
        i.enter_event_mode()
    })
}

pub unsafe fn terminate<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    call::<M>(c, Fmi3Func::Terminate, |i| i.terminate())
}

pub unsafe fn reset<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    call::<M>(c, Fmi3Func::Reset, |i| i.reset())
}
