//! The FMI 3.0 C ABI as the fuzzer calls it: the 75 functions of one library (each signature as
//! the standard's fmi3FunctionTypes.h declares it) and the fmi3LogMessageCallback, which counts
//! messages like the FMI 2.0 logger (api.rs).
#![allow(non_snake_case)]

use crate::api::{record_message, Status};
use std::ffi::{c_char, c_void};
use std::path::Path;

pub type Instance = *mut c_void;
pub type State = *mut c_void;
pub type Vr = u32;
type Str = *const c_char;
type Env = *mut c_void;

/// fmi3LogMessageCallback.
pub type LogMessage = unsafe extern "C" fn(Env, Status, Str, Str);
type Callback = Option<unsafe extern "C" fn()>;

/// The callback the fuzzer passes (or not) as logMessage.
///
/// # Safety
/// `category` and `message` are NULL or NUL-terminated strings, as the standard requires.
pub unsafe extern "C" fn log_message(_env: Env, status: Status, category: Str, message: Str) {
    // SAFETY: the standard makes both strings NUL-terminated (or NULL, which is handled).
    unsafe { record_message(status, category, message) }
}

macro_rules! table3 {
    ($($name:ident : fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// The 75 functions of one FMI 3.0 library.
        pub struct Api3 {
            _lib: libloading::Library,
            $(pub $name: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
        }

        impl Api3 {
            /// Load every fmi3 symbol of the shared library at `path`.
            pub fn load(path: &Path) -> Result<Api3, String> {
                // SAFETY: loading an FMU's library runs its initialisers; that is what testing
                // the FMU means.
                let lib = unsafe { libloading::Library::new(path) }
                    .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
                $(
                    // SAFETY: the symbol has this signature by the FMI 3.0 standard
                    // (fmi3FunctionTypes.h).
                    let $name = *unsafe {
                        lib.get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>(
                            concat!(stringify!($name), "\0").as_bytes(),
                        )
                    }
                    .map_err(|e| format!("{}: missing symbol {}: {e}", path.display(), stringify!($name)))?;
                )*
                Ok(Api3 { _lib: lib, $($name,)* })
            }
        }
    };
}

table3! {
    fmi3GetVersion: fn() -> *const c_char;
    fmi3SetDebugLogging: fn(Instance, bool, usize, *const Str) -> Status;
    fmi3InstantiateModelExchange: fn(Str, Str, Str, bool, bool, Env, Option<LogMessage>) -> Instance;
    fmi3InstantiateCoSimulation: fn(Str, Str, Str, bool, bool, bool, bool, *const Vr, usize, Env, Option<LogMessage>, Callback) -> Instance;
    fmi3InstantiateScheduledExecution: fn(Str, Str, Str, bool, bool, Env, Option<LogMessage>, Callback, Callback, Callback) -> Instance;
    fmi3FreeInstance: fn(Instance);
    fmi3EnterInitializationMode: fn(Instance, bool, f64, f64, bool, f64) -> Status;
    fmi3ExitInitializationMode: fn(Instance) -> Status;
    fmi3EnterEventMode: fn(Instance) -> Status;
    fmi3Terminate: fn(Instance) -> Status;
    fmi3Reset: fn(Instance) -> Status;
    fmi3GetFloat32: fn(Instance, *const Vr, usize, *mut f32, usize) -> Status;
    fmi3GetFloat64: fn(Instance, *const Vr, usize, *mut f64, usize) -> Status;
    fmi3GetInt8: fn(Instance, *const Vr, usize, *mut i8, usize) -> Status;
    fmi3GetUInt8: fn(Instance, *const Vr, usize, *mut u8, usize) -> Status;
    fmi3GetInt16: fn(Instance, *const Vr, usize, *mut i16, usize) -> Status;
    fmi3GetUInt16: fn(Instance, *const Vr, usize, *mut u16, usize) -> Status;
    fmi3GetInt32: fn(Instance, *const Vr, usize, *mut i32, usize) -> Status;
    fmi3GetUInt32: fn(Instance, *const Vr, usize, *mut u32, usize) -> Status;
    fmi3GetInt64: fn(Instance, *const Vr, usize, *mut i64, usize) -> Status;
    fmi3GetUInt64: fn(Instance, *const Vr, usize, *mut u64, usize) -> Status;
    fmi3GetBoolean: fn(Instance, *const Vr, usize, *mut bool, usize) -> Status;
    fmi3GetString: fn(Instance, *const Vr, usize, *mut Str, usize) -> Status;
    fmi3GetBinary: fn(Instance, *const Vr, usize, *mut usize, *mut *const u8, usize) -> Status;
    fmi3GetClock: fn(Instance, *const Vr, usize, *mut bool) -> Status;
    fmi3SetFloat32: fn(Instance, *const Vr, usize, *const f32, usize) -> Status;
    fmi3SetFloat64: fn(Instance, *const Vr, usize, *const f64, usize) -> Status;
    fmi3SetInt8: fn(Instance, *const Vr, usize, *const i8, usize) -> Status;
    fmi3SetUInt8: fn(Instance, *const Vr, usize, *const u8, usize) -> Status;
    fmi3SetInt16: fn(Instance, *const Vr, usize, *const i16, usize) -> Status;
    fmi3SetUInt16: fn(Instance, *const Vr, usize, *const u16, usize) -> Status;
    fmi3SetInt32: fn(Instance, *const Vr, usize, *const i32, usize) -> Status;
    fmi3SetUInt32: fn(Instance, *const Vr, usize, *const u32, usize) -> Status;
    fmi3SetInt64: fn(Instance, *const Vr, usize, *const i64, usize) -> Status;
    fmi3SetUInt64: fn(Instance, *const Vr, usize, *const u64, usize) -> Status;
    fmi3SetBoolean: fn(Instance, *const Vr, usize, *const bool, usize) -> Status;
    fmi3SetString: fn(Instance, *const Vr, usize, *const Str, usize) -> Status;
    fmi3SetBinary: fn(Instance, *const Vr, usize, *const usize, *const *const u8, usize) -> Status;
    fmi3SetClock: fn(Instance, *const Vr, usize, *const bool) -> Status;
    fmi3GetNumberOfVariableDependencies: fn(Instance, Vr, *mut usize) -> Status;
    fmi3GetVariableDependencies: fn(Instance, Vr, *mut usize, *mut Vr, *mut usize, *mut i32, usize) -> Status;
    fmi3GetFMUState: fn(Instance, *mut State) -> Status;
    fmi3SetFMUState: fn(Instance, State) -> Status;
    fmi3FreeFMUState: fn(Instance, *mut State) -> Status;
    fmi3SerializedFMUStateSize: fn(Instance, State, *mut usize) -> Status;
    fmi3SerializeFMUState: fn(Instance, State, *mut u8, usize) -> Status;
    fmi3DeserializeFMUState: fn(Instance, *const u8, usize, *mut State) -> Status;
    fmi3GetDirectionalDerivative: fn(Instance, *const Vr, usize, *const Vr, usize, *const f64, usize, *mut f64, usize) -> Status;
    fmi3GetAdjointDerivative: fn(Instance, *const Vr, usize, *const Vr, usize, *const f64, usize, *mut f64, usize) -> Status;
    fmi3EnterConfigurationMode: fn(Instance) -> Status;
    fmi3ExitConfigurationMode: fn(Instance) -> Status;
    fmi3GetIntervalDecimal: fn(Instance, *const Vr, usize, *mut f64, *mut i32) -> Status;
    fmi3GetIntervalFraction: fn(Instance, *const Vr, usize, *mut u64, *mut u64, *mut i32) -> Status;
    fmi3GetShiftDecimal: fn(Instance, *const Vr, usize, *mut f64) -> Status;
    fmi3GetShiftFraction: fn(Instance, *const Vr, usize, *mut u64, *mut u64) -> Status;
    fmi3SetIntervalDecimal: fn(Instance, *const Vr, usize, *const f64) -> Status;
    fmi3SetIntervalFraction: fn(Instance, *const Vr, usize, *const u64, *const u64) -> Status;
    fmi3SetShiftDecimal: fn(Instance, *const Vr, usize, *const f64) -> Status;
    fmi3SetShiftFraction: fn(Instance, *const Vr, usize, *const u64, *const u64) -> Status;
    fmi3EvaluateDiscreteStates: fn(Instance) -> Status;
    fmi3UpdateDiscreteStates: fn(Instance, *mut bool, *mut bool, *mut bool, *mut bool, *mut bool, *mut f64) -> Status;
    fmi3EnterContinuousTimeMode: fn(Instance) -> Status;
    fmi3CompletedIntegratorStep: fn(Instance, bool, *mut bool, *mut bool) -> Status;
    fmi3SetTime: fn(Instance, f64) -> Status;
    fmi3SetContinuousStates: fn(Instance, *const f64, usize) -> Status;
    fmi3GetContinuousStateDerivatives: fn(Instance, *mut f64, usize) -> Status;
    fmi3GetEventIndicators: fn(Instance, *mut f64, usize) -> Status;
    fmi3GetContinuousStates: fn(Instance, *mut f64, usize) -> Status;
    fmi3GetNominalsOfContinuousStates: fn(Instance, *mut f64, usize) -> Status;
    fmi3GetNumberOfEventIndicators: fn(Instance, *mut usize) -> Status;
    fmi3GetNumberOfContinuousStates: fn(Instance, *mut usize) -> Status;
    fmi3EnterStepMode: fn(Instance) -> Status;
    fmi3GetOutputDerivatives: fn(Instance, *const Vr, usize, *const i32, *mut f64, usize) -> Status;
    fmi3DoStep: fn(Instance, f64, f64, bool, *mut bool, *mut bool, *mut bool, *mut f64) -> Status;
    fmi3ActivateModelPartition: fn(Instance, Vr, f64) -> Status;
}
