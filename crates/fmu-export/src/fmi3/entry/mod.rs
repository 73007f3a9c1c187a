//! The generic bodies of the FMI 3.0 C entry points (one per row of the table in
//! ../functions.rs); `export_fmi3!` wraps each in a `#[no_mangle]` function for one model type.
//!
//! An FMI 3.0 instance ([`Fmi3Instance`]) wraps the FMI 2.0 [`Instance`]: Model Exchange and
//! Co-Simulation mean the same for both versions, so values, modes, steps and FMU states are the
//! FMI 2.0 implementation's. Its FMI 2.0 state is read as an FMI 3.0 one ([`fmi3_state`]: Step
//! Complete is Step Mode). Every call goes through [`call`]: NULL check, the FMI 3.0 state
//! machine (the masks of ../fsm.rs), the answer turned into a status and a log line through the
//! FMI 3.0 logger, and no panic escaping (fmi3Fatal instead). Functions this layer does not
//! serve answer fmi3Error naming themselves (unsupported.rs). See docs/FMI.md.
#![allow(
    non_snake_case,
    non_upper_case_globals,
    clippy::missing_safety_doc,
    clippy::too_many_arguments
)]

use crate::c_abi::arrays as args;
mod co_simulation;
mod fmu_state;
mod lifecycle;
mod model_exchange;
mod unsupported;
mod values;

pub use co_simulation::*;
pub use fmu_state::*;
pub use lifecycle::*;
pub use model_exchange::*;
pub use unsupported::*;
pub use values::*;

use super::ffi::*;
use super::fsm::{Fmi3Func, Fmi3Interface, Fmi3State};
use crate::ffi::fmi2Status;
use crate::fsm::State;
use crate::instance::{FmiResult, Instance, Refusal};
use crate::logging::Category;
use crate::model::{FmuModel, VarType};
use crate::version::Version;
use std::any::Any;
use std::ffi::CString;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// One FMI 3.0 instance: the FMI 2.0 instance doing the work (its own logger is silent; its
/// category switches are the ones fmi3SetDebugLogging sets) and the FMI 3.0 logger.
pub struct Fmi3Instance<M: FmuModel> {
    pub(crate) inner: Instance<M>,
    pub(crate) interface: Fmi3Interface,
    log: Option<fmi3LogMessageCallback>,
    env: fmi3InstanceEnvironment,
}

/// The FMI 3.0 state an FMI 2.0 state stands for. The FMI 2.0 step states other than Step
/// Complete never occur (steps are synchronous) and are read as Step Mode.
pub fn fmi3_state(s: State) -> Fmi3State {
    match s {
        State::StartAndEnd => Fmi3State::StartAndEnd,
        State::Instantiated => Fmi3State::Instantiated,
        State::InitializationMode => Fmi3State::InitializationMode,
        State::EventMode => Fmi3State::EventMode,
        State::ContinuousTimeMode => Fmi3State::ContinuousTimeMode,
        State::StepComplete | State::StepInProgress | State::StepFailed | State::StepCanceled => {
            Fmi3State::StepMode
        }
        State::Terminated => Fmi3State::Terminated,
        State::Error => Fmi3State::Error,
        State::Fatal => Fmi3State::Fatal,
    }
}

fn status3(s: fmi2Status) -> fmi3Status {
    match s {
        fmi2Status::fmi2OK | fmi2Status::fmi2Pending => fmi3Status::fmi3OK,
        fmi2Status::fmi2Warning => fmi3Status::fmi3Warning,
        fmi2Status::fmi2Discard => fmi3Status::fmi3Discard,
        fmi2Status::fmi2Error => fmi3Status::fmi3Error,
        fmi2Status::fmi2Fatal => fmi3Status::fmi3Fatal,
    }
}

fn status_name3(s: fmi2Status) -> &'static str {
    status3(s).name()
}

fn state_name3(s: State) -> &'static str {
    fmi3_state(s).name()
}

fn type_name3(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
    }
}

/// The words and rules of FMI 3.0 for the shared implementation (version.rs): its function,
/// type, status and state names, and fmi3SetFloat64 of continuous states in Event Mode and
/// Continuous-Time Mode.
pub static FMI3: Version = Version {
    name: "FMI 3.0",
    setup_call: "fmi3EnterInitializationMode",
    exit_initialization_call: "fmi3ExitInitializationMode",
    set_time_call: "fmi3SetTime",
    false_literal: "fmi3False",
    integer_type: "fmi3Int32",
    directional_attribute: "providesDirectionalDerivatives",
    type_name: type_name3,
    state_name: state_name3,
    status_name: status_name3,
    states_settable_after_initialization: true,
};

impl<M: FmuModel> Fmi3Instance<M> {
    pub(crate) fn new(
        inner: Instance<M>,
        interface: Fmi3Interface,
        log: Option<fmi3LogMessageCallback>,
        env: fmi3InstanceEnvironment,
    ) -> Fmi3Instance<M> {
        Fmi3Instance {
            inner,
            interface,
            log,
            env,
        }
    }

    /// The FMI 3.0 state.
    pub fn state(&self) -> Fmi3State {
        fmi3_state(self.inner.state())
    }

    /// Log `message` under `category` through the importer's fmi3LogMessageCallback, if that
    /// category is switched on.
    pub(crate) fn log(&self, status: fmi3Status, category: Category, message: &str) {
        log_to(
            self.log,
            self.env,
            self.inner.logger().is_enabled(category),
            status,
            category,
            message,
        );
    }

    pub(crate) fn log_event(&self, message: &str) {
        self.log(fmi3Status::fmi3OK, Category::Events, message);
    }

    /// Refuse a call the FMI 3.0 state machine does not allow here.
    fn check_call(&self, f: Fmi3Func) -> FmiResult {
        let s = self.state();
        if !f.applies_to(self.interface) {
            let kind = match self.interface {
                Fmi3Interface::CoSimulation => "Co-Simulation",
                _ => "Model Exchange",
            };
            return Err(crate::instance::error(format!(
                "{}: not a function of {kind} (illegal call sequence in state {})",
                f.name(),
                s.name()
            )));
        }
        if !f.allowed().contains(s) {
            return Err(crate::instance::error(format!(
                "{}: illegal call sequence in state {}",
                f.name(),
                s.name()
            )));
        }
        Ok(())
    }

    /// Log a non-OK answer and move the state machine: fmi3Error to Error (the standard's
    /// Terminated after an error), fmi3Fatal to Fatal.
    fn finish(&mut self, f: Fmi3Func, reply: Refusal) -> fmi3Status {
        let status = status3(reply.status);
        // The shared bodies name no function (version.rs): the message gets the name of the
        // function that was called, unless it starts with it already.
        let prefix = format!("{}:", f.name());
        let msg = if reply.message.starts_with(&prefix) {
            reply.message
        } else {
            format!("{prefix} {}", reply.message)
        };
        self.log(status, Category::for_status(reply.status), &msg);
        match status {
            fmi3Status::fmi3Error if self.inner.data.state != State::Fatal => {
                self.inner.data.state = State::Error
            }
            fmi3Status::fmi3Fatal => self.inner.data.state = State::Fatal,
            _ => {}
        }
        status
    }
}

/// The one place the FMI 3.0 logger is called (also before an instance exists).
pub(crate) fn log_to(
    log: Option<fmi3LogMessageCallback>,
    env: fmi3InstanceEnvironment,
    enabled: bool,
    status: fmi3Status,
    category: Category,
    message: &str,
) {
    let Some(log) = log else { return };
    if !enabled {
        return;
    }
    // FMI 3.0's logger takes the message as it is (no printf format); only NULs must go.
    let text = CString::new(message.replace('\0', "\\0"))
        .unwrap_or_else(|_| c"(unprintable message)".into());
    // SAFETY: the callback is the importer's fmi3LogMessageCallback, which the standard requires
    // to stay callable for the instance's lifetime; both strings are NUL-terminated and outlive
    // the call.
    unsafe { log(env, status, category.name().as_ptr(), text.as_ptr()) };
}

fn panic_text(p: &(dyn Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

/// Run `body` on the instance behind `c` after the FMI 3.0 state-machine check, turning its
/// answer into a status (with log line and state change) and a panic into fmi3Fatal.
fn call<M: FmuModel>(
    c: fmi3Instance,
    f: Fmi3Func,
    body: impl FnOnce(&mut Fmi3Instance<M>) -> FmiResult,
) -> fmi3Status {
    if c.is_null() {
        return fmi3Status::fmi3Error;
    }
    // SAFETY: a non-NULL fmi3Instance is, by the standard, a pointer an fmi3Instantiate* of this
    // library returned (a `Box<Fmi3Instance<M>>`) and not yet freed; the importer calls one
    // instance from one thread at a time, so this is the only reference.
    let inst = unsafe { &mut *(c as *mut Fmi3Instance<M>) };
    inst.log(fmi3Status::fmi3OK, Category::Calls, f.name());
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        inst.check_call(f)?;
        body(inst)
    }));
    match outcome {
        Ok(Ok(())) => fmi3Status::fmi3OK,
        Ok(Err(reply)) => inst.finish(f, reply),
        Err(p) => {
            let reply = Refusal {
                status: fmi2Status::fmi2Fatal,
                message: format!("{}: internal error (panic): {}", f.name(), panic_text(&*p)),
            };
            // Logging itself must not unwind into C either.
            catch_unwind(AssertUnwindSafe(|| inst.finish(f, reply)))
                .unwrap_or(fmi3Status::fmi3Fatal)
        }
    }
}

/// Answer fmi3Error for a function this layer does not serve, in any state: the message names
/// the function and why (`why`), which says more than a state-machine refusal would.
fn refuse<M: FmuModel>(c: fmi3Instance, f: Fmi3Func, why: &str) -> fmi3Status {
    if c.is_null() {
        return fmi3Status::fmi3Error;
    }
    // SAFETY: as in `call`: a live instance of this library, used from one thread at a time.
    let inst = unsafe { &mut *(c as *mut Fmi3Instance<M>) };
    let reply = crate::instance::error(format!(
        "{}: not supported by {} ({why})",
        f.name(),
        M::INFO.name
    ));
    catch_unwind(AssertUnwindSafe(|| inst.finish(f, reply))).unwrap_or(fmi3Status::fmi3Fatal)
}
