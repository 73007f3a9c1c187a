//! The FMI 2.0 functions, listed once. Every row names the function, its C signature (as in
//! the standard's fmi2FunctionTypes.h), the interface it belongs to, the states it may be called
//! in (FMI 2.0.4 sections 3.2.3 and 4.2.4, ME and CS merged: ME-only states never occur in a CS
//! instance and vice versa) and its body in the backend's `entry`. From this table come the function
//! enum with its names and state masks (fsm.rs), the `#[no_mangle]` wrappers of `export_fmu!`,
//! the check of every signature against the standard's headers (this crate's tests) and the
//! table in docs/FMI.md ([`markdown_table`]).
//!
//! Deviation from the standard's tables: fmi2FreeInstance is also accepted in Fatal, so that an
//! importer that frees a broken instance does not leak it.

use super::fsm::{Interface, ALL_FUNCS};
use crate::core::state::ALL_STATES;

/// Calls `$callback! { { $extra } rows... }` with every row of the table, one per function:
/// `Variant = cName(arg: Type, ...) -> Return, Interface, [State, ...] => entry_body;`
#[doc(hidden)]
#[macro_export]
macro_rules! fmi2_function_table {
    ($callback:path, { $($extra:tt)* }) => { $callback! { { $($extra)* }
        GetTypesPlatform = fmi2GetTypesPlatform() -> *const ::std::ffi::c_char,
            Both, [StartAndEnd, Instantiated, InitializationMode, EventMode, ContinuousTimeMode,
                StepComplete, StepInProgress, StepFailed, StepCanceled, Terminated, Error, Fatal] =>
                get_types_platform;
        GetVersion = fmi2GetVersion() -> *const ::std::ffi::c_char,
            Both, [StartAndEnd, Instantiated, InitializationMode, EventMode, ContinuousTimeMode,
                StepComplete, StepInProgress, StepFailed, StepCanceled, Terminated, Error, Fatal] =>
                get_version;
        SetDebugLogging = fmi2SetDebugLogging(
            c: fmi2Component,
            on: fmi2Boolean,
            n: usize,
            cats: *const fmi2String,
        ) -> fmi2Status,
            Both, [Instantiated, InitializationMode, EventMode, ContinuousTimeMode, StepComplete,
                StepInProgress, StepFailed, StepCanceled, Terminated, Error] => set_debug_logging;
        Instantiate = fmi2Instantiate(
            name: fmi2String,
            ty: fmi2Type,
            guid: fmi2String,
            resources: fmi2String,
            functions: *const fmi2CallbackFunctions,
            visible: fmi2Boolean,
            logging_on: fmi2Boolean,
        ) -> fmi2Component,
            Both, [StartAndEnd] => instantiate;
        FreeInstance = fmi2FreeInstance(c: fmi2Component) -> (),
            Both, [Instantiated, InitializationMode, EventMode, ContinuousTimeMode, StepComplete,
                StepFailed, StepCanceled, Terminated, Error, Fatal] => free_instance;
        SetupExperiment = fmi2SetupExperiment(
            c: fmi2Component,
            tol_def: fmi2Boolean,
            tol: fmi2Real,
            t0: fmi2Real,
            t1_def: fmi2Boolean,
            t1: fmi2Real,
        ) -> fmi2Status,
            Both, [Instantiated] => setup_experiment;
        EnterInitializationMode = fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status,
            Both, [Instantiated] => enter_initialization_mode;
        ExitInitializationMode = fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status,
            Both, [InitializationMode] => exit_initialization_mode;
        Terminate = fmi2Terminate(c: fmi2Component) -> fmi2Status,
            Both, [EventMode, ContinuousTimeMode, StepComplete, StepFailed] => terminate;
        Reset = fmi2Reset(c: fmi2Component) -> fmi2Status,
            Both, [Instantiated, InitializationMode, EventMode, ContinuousTimeMode, StepComplete,
                StepFailed, StepCanceled, Terminated, Error] => reset;
        GetReal = fmi2GetReal(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            v: *mut fmi2Real,
        ) -> fmi2Status,
            Both, [InitializationMode, EventMode, ContinuousTimeMode, StepComplete, StepFailed,
                StepCanceled, Terminated, Error] => get_real;
        GetInteger = fmi2GetInteger(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            v: *mut fmi2Integer,
        ) -> fmi2Status,
            Both, [InitializationMode, EventMode, ContinuousTimeMode, StepComplete, StepFailed,
                StepCanceled, Terminated, Error] => get_integer;
        GetBoolean = fmi2GetBoolean(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            v: *mut fmi2Boolean,
        ) -> fmi2Status,
            Both, [InitializationMode, EventMode, ContinuousTimeMode, StepComplete, StepFailed,
                StepCanceled, Terminated, Error] => get_boolean;
        GetString = fmi2GetString(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            v: *mut fmi2String,
        ) -> fmi2Status,
            Both, [InitializationMode, EventMode, ContinuousTimeMode, StepComplete, StepFailed,
                StepCanceled, Terminated, Error] => get_string;
        SetReal = fmi2SetReal(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            v: *const fmi2Real,
        ) -> fmi2Status,
            Both, [Instantiated, InitializationMode, EventMode, ContinuousTimeMode, StepComplete] =>
                set_real;
        SetInteger = fmi2SetInteger(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            v: *const fmi2Integer,
        ) -> fmi2Status,
            Both, [Instantiated, InitializationMode, EventMode, StepComplete] => set_integer;
        SetBoolean = fmi2SetBoolean(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            v: *const fmi2Boolean,
        ) -> fmi2Status,
            Both, [Instantiated, InitializationMode, EventMode, StepComplete] => set_boolean;
        SetString = fmi2SetString(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            v: *const fmi2String,
        ) -> fmi2Status,
            Both, [Instantiated, InitializationMode, EventMode, StepComplete] => set_string;
        GetFMUstate = fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status,
            Both, [Instantiated, InitializationMode, EventMode, ContinuousTimeMode, StepComplete,
                StepFailed, StepCanceled, Terminated, Error] => get_fmu_state;
        SetFMUstate = fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status,
            Both, [Instantiated, InitializationMode, EventMode, ContinuousTimeMode, StepComplete,
                StepFailed, StepCanceled, Terminated, Error] => set_fmu_state;
        FreeFMUstate = fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status,
            Both, [Instantiated, InitializationMode, EventMode, ContinuousTimeMode, StepComplete,
                StepFailed, StepCanceled, Terminated, Error] => free_fmu_state;
        SerializedFMUstateSize = fmi2SerializedFMUstateSize(
            c: fmi2Component,
            s: fmi2FMUstate,
            size: *mut usize,
        ) -> fmi2Status,
            Both, [Instantiated, InitializationMode, EventMode, ContinuousTimeMode, StepComplete,
                StepFailed, StepCanceled, Terminated, Error] => serialized_fmu_state_size;
        SerializeFMUstate = fmi2SerializeFMUstate(
            c: fmi2Component,
            s: fmi2FMUstate,
            bytes: *mut fmi2Byte,
            size: usize,
        ) -> fmi2Status,
            Both, [Instantiated, InitializationMode, EventMode, ContinuousTimeMode, StepComplete,
                StepFailed, StepCanceled, Terminated, Error] => serialize_fmu_state;
        DeSerializeFMUstate = fmi2DeSerializeFMUstate(
            c: fmi2Component,
            bytes: *const fmi2Byte,
            size: usize,
            s: *mut fmi2FMUstate,
        ) -> fmi2Status,
            Both, [Instantiated, InitializationMode, EventMode, ContinuousTimeMode, StepComplete,
                StepFailed, StepCanceled, Terminated, Error] => de_serialize_fmu_state;
        GetDirectionalDerivative = fmi2GetDirectionalDerivative(
            c: fmi2Component,
            u: *const fmi2ValueReference,
            nu: usize,
            k: *const fmi2ValueReference,
            nk: usize,
            dk: *const fmi2Real,
            du: *mut fmi2Real,
        ) -> fmi2Status,
            Both, [InitializationMode, EventMode, ContinuousTimeMode, StepComplete, StepFailed,
                StepCanceled, Terminated, Error] => get_directional_derivative;
        EnterEventMode = fmi2EnterEventMode(c: fmi2Component) -> fmi2Status,
            ModelExchange, [EventMode, ContinuousTimeMode] => enter_event_mode;
        NewDiscreteStates = fmi2NewDiscreteStates(
            c: fmi2Component,
            info: *mut fmi2EventInfo,
        ) -> fmi2Status,
            ModelExchange, [EventMode] => new_discrete_states;
        EnterContinuousTimeMode = fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status,
            ModelExchange, [EventMode] => enter_continuous_time_mode;
        CompletedIntegratorStep = fmi2CompletedIntegratorStep(
            c: fmi2Component,
            no_prior: fmi2Boolean,
            enter: *mut fmi2Boolean,
            stop: *mut fmi2Boolean,
        ) -> fmi2Status,
            ModelExchange, [ContinuousTimeMode] => completed_integrator_step;
        SetTime = fmi2SetTime(c: fmi2Component, t: fmi2Real) -> fmi2Status,
            ModelExchange, [EventMode, ContinuousTimeMode] => set_time;
        SetContinuousStates = fmi2SetContinuousStates(
            c: fmi2Component,
            x: *const fmi2Real,
            n: usize,
        ) -> fmi2Status,
            ModelExchange, [ContinuousTimeMode] => set_continuous_states;
        GetDerivatives = fmi2GetDerivatives(
            c: fmi2Component,
            dx: *mut fmi2Real,
            n: usize,
        ) -> fmi2Status,
            ModelExchange, [InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error] =>
                get_derivatives;
        GetEventIndicators = fmi2GetEventIndicators(
            c: fmi2Component,
            z: *mut fmi2Real,
            n: usize,
        ) -> fmi2Status,
            ModelExchange, [InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error] =>
                get_event_indicators;
        GetContinuousStates = fmi2GetContinuousStates(
            c: fmi2Component,
            x: *mut fmi2Real,
            n: usize,
        ) -> fmi2Status,
            ModelExchange, [InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error] =>
                get_continuous_states;
        GetNominalsOfContinuousStates = fmi2GetNominalsOfContinuousStates(
            c: fmi2Component,
            x: *mut fmi2Real,
            n: usize,
        ) -> fmi2Status,
            ModelExchange, [Instantiated, EventMode, ContinuousTimeMode, Terminated, Error] =>
                get_nominals_of_continuous_states;
        SetRealInputDerivatives = fmi2SetRealInputDerivatives(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            order: *const fmi2Integer,
            v: *const fmi2Real,
        ) -> fmi2Status,
            CoSimulation, [Instantiated, InitializationMode, StepComplete] =>
                set_real_input_derivatives;
        GetRealOutputDerivatives = fmi2GetRealOutputDerivatives(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            order: *const fmi2Integer,
            v: *mut fmi2Real,
        ) -> fmi2Status,
            CoSimulation, [StepComplete, StepFailed, StepCanceled, Terminated, Error] =>
                get_real_output_derivatives;
        DoStep = fmi2DoStep(
            c: fmi2Component,
            t: fmi2Real,
            h: fmi2Real,
            no_prior: fmi2Boolean,
        ) -> fmi2Status,
            CoSimulation, [StepComplete] => do_step;
        CancelStep = fmi2CancelStep(c: fmi2Component) -> fmi2Status,
            CoSimulation, [StepInProgress] => cancel_step;
        GetStatus = fmi2GetStatus(
            c: fmi2Component,
            k: fmi2StatusKind,
            v: *mut fmi2Status,
        ) -> fmi2Status,
            CoSimulation, [StepComplete, StepInProgress, StepFailed, StepCanceled, Terminated] =>
                get_status;
        GetRealStatus = fmi2GetRealStatus(
            c: fmi2Component,
            k: fmi2StatusKind,
            v: *mut fmi2Real,
        ) -> fmi2Status,
            CoSimulation, [StepComplete, StepInProgress, StepFailed, StepCanceled, Terminated] =>
                get_real_status;
        GetIntegerStatus = fmi2GetIntegerStatus(
            c: fmi2Component,
            k: fmi2StatusKind,
            v: *mut fmi2Integer,
        ) -> fmi2Status,
            CoSimulation, [StepComplete, StepInProgress, StepFailed, StepCanceled, Terminated] =>
                get_integer_status;
        GetBooleanStatus = fmi2GetBooleanStatus(
            c: fmi2Component,
            k: fmi2StatusKind,
            v: *mut fmi2Boolean,
        ) -> fmi2Status,
            CoSimulation, [StepComplete, StepInProgress, StepFailed, StepCanceled, Terminated] =>
                get_boolean_status;
        GetStringStatus = fmi2GetStringStatus(
            c: fmi2Component,
            k: fmi2StatusKind,
            v: *mut fmi2String,
        ) -> fmi2Status,
            CoSimulation, [StepComplete, StepInProgress, StepFailed, StepCanceled, Terminated] =>
                get_string_status;
    } };
}

/// The table as Markdown (function, interface, states), the one docs/FMI.md shows.
pub fn markdown_table() -> String {
    let mut s = String::from("| function | interface | may be called in |\n|---|---|---|\n");
    for f in ALL_FUNCS {
        let states: Vec<&str> = ALL_STATES
            .iter()
            .filter(|st| f.allowed().contains(**st))
            .map(|st| st.name())
            .collect();
        let states = if states.len() == ALL_STATES.len() {
            "every state".to_string()
        } else {
            states.join(", ")
        };
        let interface = match f.interface() {
            Interface::Both => "ME + CS",
            Interface::ModelExchange => "ME",
            Interface::CoSimulation => "CS",
        };
        s.push_str(&format!("| `{}` | {interface} | {states} |\n", f.name()));
    }
    s
}
