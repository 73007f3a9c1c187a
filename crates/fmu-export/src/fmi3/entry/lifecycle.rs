//! Instantiation (Model Exchange, Co-Simulation; Scheduled Execution refused), debug logging,
//! initialization, event mode, termination, reset, freeing and the version query.

use super::args::*;
use super::{call, log_to, Fmi3Instance};
use crate::ffi::fmi2CallbackFunctions;
use crate::fmi3::ffi::*;
use crate::fmi3::fsm::{Fmi3Func, Fmi3Interface};
use crate::instance::{error, FmiResult, Instance};
use crate::logging::{Category, Logger};
use crate::model::FmuModel;
use std::ffi::{c_char, CString};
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
        inst.inner
            .logger_mut()
            .set_debug_logging(logging_on, &names)
            .map_err(error)
    })
}

/// The checks and construction shared by the instantiate functions: the instance name, the
/// interface, the instantiationToken, the resource path and the start values shipped there.
/// Errors are logged (as fmi3Instantiate*) and give NULL.
unsafe fn instantiate<M: FmuModel>(
    f: Fmi3Func,
    interface: Fmi3Interface,
    name: fmi3String,
    token: fmi3String,
    resources: fmi3String,
    logging_on: bool,
    env: fmi3InstanceEnvironment,
    log: Option<fmi3LogMessageCallback>,
    refusal: Option<String>,
) -> fmi3Instance {
    let built = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: instanceName is NULL or NUL-terminated.
        let name_str = unsafe { c_str(name, "instanceName") }.unwrap_or("");
        let result = match refusal {
            Some(why) => Err(error(why)),
            // SAFETY: the token and the resource path are NULL or NUL-terminated strings.
            None => unsafe { build::<M>(name_str, interface, token, resources) },
        };
        match result {
            Ok((guid, dir, start_values)) => {
                // The FMI 2.0 instance logs nowhere: this layer logs through the FMI 3.0 callback.
                let silent = fmi2CallbackFunctions {
                    logger: None,
                    allocateMemory: None,
                    freeMemory: None,
                    stepFinished: None,
                    componentEnvironment: std::ptr::null_mut(),
                };
                let cname = CString::new(name_str).unwrap_or_default();
                let logger = Logger::new(silent, cname, logging_on);
                let cs = interface == Fmi3Interface::CoSimulation;
                let n = start_values.len();
                let inner = Instance::<M>::new(&super::FMI3, logger, guid, cs, dir, start_values);
                let inst = Box::new(Fmi3Instance::new(inner, interface, log, env));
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
                Box::into_raw(inst) as fmi3Instance
            }
            Err(e) => {
                log_to(
                    log,
                    env,
                    true,
                    fmi3Status::fmi3Error,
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
/// one FMU are alike), the resource folder and the start values in it.
type Built = (String, Option<std::path::PathBuf>, Vec<(usize, f64)>);

unsafe fn build<M: FmuModel>(
    name: &str,
    interface: Fmi3Interface,
    token: fmi3String,
    resources: fmi3String,
) -> FmiResult<Built> {
    if name.trim().is_empty() {
        return Err(error(
            "instanceName is empty, blank or NULL (it needs a visible character)",
        ));
    }
    let info = &M::INFO;
    let supported = match interface {
        Fmi3Interface::ModelExchange => info.model_exchange,
        Fmi3Interface::CoSimulation => info.co_simulation,
        _ => false,
    };
    if !supported {
        return Err(error(format!(
            "{} does not support {}",
            info.name,
            match interface {
                Fmi3Interface::ModelExchange => "Model Exchange",
                Fmi3Interface::CoSimulation => "Co-Simulation",
                _ => "Scheduled Execution",
            }
        )));
    }
    let ours = crate::metadata::instantiation_token::<M>()
        .map_err(|e| error(format!("the model declaration is broken: {e}")))?;
    // SAFETY: by this function's contract.
    let given = unsafe { c_str(token, "instantiationToken") }?;
    if given != ours {
        return Err(error(format!(
            "instantiationToken {given} does not match {}'s instantiationToken {ours}",
            info.name
        )));
    }
    let guid = crate::metadata::guid::<M>()
        .map_err(|e| error(format!("the model declaration is broken: {e}")))?;
    // FMI 3.0 passes the resources folder as a native path (not a URI), NULL if there is none.
    let dir = if resources.is_null() {
        None
    } else {
        // SAFETY: by this function's contract.
        let loc = unsafe { c_str(resources, "resourcePath") }?;
        (!loc.is_empty()).then(|| std::path::PathBuf::from(loc))
    };
    let start_values = match &dir {
        Some(d) if d.is_dir() => crate::start_values::load(info, d, &super::FMI3).map_err(error)?,
        _ => Vec::new(),
    };
    Ok((guid.to_string(), dir, start_values))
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
            Fmi3Interface::ModelExchange,
            name,
            token,
            resources,
            logging_on,
            env,
            log,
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
            Fmi3Interface::CoSimulation,
            name,
            token,
            resources,
            logging_on,
            env,
            log,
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
            Fmi3Interface::ScheduledExecution,
            name,
            token,
            resources,
            logging_on,
            env,
            log,
            Some(why),
        )
    }
}

pub unsafe fn free_instance<M: FmuModel>(c: fmi3Instance) {
    if c.is_null() {
        return;
    }
    let mut legal = false;
    call::<M>(c, Fmi3Func::FreeInstance, |_| {
        legal = true;
        Ok(())
    });
    if legal {
        // SAFETY: c came from Box::into_raw in fmi3Instantiate* and is freed exactly once: the
        // importer must not use it afterwards.
        let inst = unsafe { Box::from_raw(c as *mut Fmi3Instance<M>) };
        // Dropping only frees memory; a panic here would be a bug in a Drop impl of the model.
        let _ = catch_unwind(AssertUnwindSafe(move || drop(inst)));
    }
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
        i.inner
            .setup_experiment(tol_def.then_some(tol), t0, t1_def.then_some(t1))?;
        i.inner.enter_initialization_mode()?;
        i.log_event(&format!("enter initialization mode at t = {t0}"));
        Ok(())
    })
}

pub unsafe fn exit_initialization_mode<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    call::<M>(c, Fmi3Func::ExitInitializationMode, |i| {
        i.inner.exit_initialization_mode()?;
        i.log_event(&format!("initialized at t = {}", i.inner.time()));
        Ok(())
    })
}

/// Model Exchange only: Co-Simulation without Event Mode never enters it (the state machine
/// allows the call in Step Mode only for instances with eventModeUsed, which are refused).
pub unsafe fn enter_event_mode<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    call::<M>(c, Fmi3Func::EnterEventMode, |i| {
        if i.interface == Fmi3Interface::CoSimulation {
            return Err(error(
                "this Co-Simulation instance has no Event Mode (eventModeUsed = false)",
            ));
        }
        i.inner.enter_event_mode()?;
        i.log_event(&format!("enter event mode at t = {}", i.inner.time()));
        Ok(())
    })
}

pub unsafe fn terminate<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    call::<M>(c, Fmi3Func::Terminate, |i| {
        i.inner.terminate()?;
        i.log_event(&format!("terminated at t = {}", i.inner.time()));
        Ok(())
    })
}

pub unsafe fn reset<M: FmuModel>(c: fmi3Instance) -> fmi3Status {
    call::<M>(c, Fmi3Func::Reset, |i| {
        i.inner.reset()?;
        i.log_event("reset");
        Ok(())
    })
}
