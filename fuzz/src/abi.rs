//! One FMU library of either FMI version behind one set of calls, for the calls both versions
//! have with the same arguments (an FMI 3.0 scalar array's nValues is its nValueReferences, a
//! directional derivative's nSeed and nSensitivity are nKnowns and nUnknowns). The calls whose
//! arguments differ (instantiation, initialization, Booleans, steps, event updates) and those only
//! one version has are made by exec.rs on [`Lib::V2`] or [`Lib::V3`] directly.

use crate::api::{Api, Status};
use crate::api3::Api3;
use std::ffi::{c_char, c_int, c_void};

pub type Component = *mut c_void;
pub type State = *mut c_void;
pub type Vr = u32;

/// The library of an FMU (boxed: the tables are large and of different sizes).
pub enum Lib {
    V2(Box<Api>),
    V3(Box<Api3>),
}

/// Forward one call to the version's function with the same arguments.
macro_rules! same {
    ($self:ident, $f2:ident, $f3:ident, ($($a:expr),*)) => {
        // SAFETY: the caller's contract, which is this function's (the standard's).
        unsafe {
            match $self {
                Lib::V2(a) => (a.$f2)($($a),*),
                Lib::V3(a) => (a.$f3)($($a),*),
            }
        }
    };
}

#[allow(clippy::missing_safety_doc, clippy::too_many_arguments)]
impl Lib {
    pub fn fmi3(&self) -> bool {
        matches!(self, Lib::V3(_))
    }

    /// The version string (fmi2GetVersion / fmi3GetVersion).
    pub unsafe fn version(&self) -> *const c_char {
        same!(self, fmi2GetVersion, fmi3GetVersion, ())
    }

    pub unsafe fn free_instance(&self, c: Component) {
        same!(self, fmi2FreeInstance, fmi3FreeInstance, (c))
    }

    pub unsafe fn set_debug_logging(
        &self,
        c: Component,
        on: bool,
        n: usize,
        cats: *const *const c_char,
    ) -> Status {
        // SAFETY: the caller's contract.
        unsafe {
            match self {
                Lib::V2(a) => (a.fmi2SetDebugLogging)(c, c_int::from(on), n, cats),
                Lib::V3(a) => (a.fmi3SetDebugLogging)(c, on, n, cats),
            }
        }
    }

    pub unsafe fn exit_init(&self, c: Component) -> Status {
        same!(
            self,
            fmi2ExitInitializationMode,
            fmi3ExitInitializationMode,
            (c)
        )
    }

    pub unsafe fn terminate(&self, c: Component) -> Status {
        same!(self, fmi2Terminate, fmi3Terminate, (c))
    }

    pub unsafe fn reset(&self, c: Component) -> Status {
        same!(self, fmi2Reset, fmi3Reset, (c))
    }

    pub unsafe fn enter_event_mode(&self, c: Component) -> Status {
        same!(self, fmi2EnterEventMode, fmi3EnterEventMode, (c))
    }

    pub unsafe fn enter_continuous_time_mode(&self, c: Component) -> Status {
        same!(
            self,
            fmi2EnterContinuousTimeMode,
            fmi3EnterContinuousTimeMode,
            (c)
        )
    }

    pub unsafe fn set_time(&self, c: Component, t: f64) -> Status {
        same!(self, fmi2SetTime, fmi3SetTime, (c, t))
    }

    pub unsafe fn get_real(&self, c: Component, vr: *const Vr, n: usize, out: *mut f64) -> Status {
        // SAFETY: the caller's contract.
        unsafe {
            match self {
                Lib::V2(a) => (a.fmi2GetReal)(c, vr, n, out),
                Lib::V3(a) => (a.fmi3GetFloat64)(c, vr, n, out, n),
            }
        }
    }

    pub unsafe fn get_integer(
        &self,
        c: Component,
        vr: *const Vr,
        n: usize,
        out: *mut c_int,
    ) -> Status {
        // SAFETY: the caller's contract.
        unsafe {
            match self {
                Lib::V2(a) => (a.fmi2GetInteger)(c, vr, n, out),
                Lib::V3(a) => (a.fmi3GetInt32)(c, vr, n, out, n),
            }
        }
    }

    pub unsafe fn set_real(&self, c: Component, vr: *const Vr, n: usize, x: *const f64) -> Status {
        // SAFETY: the caller's contract.
        unsafe {
            match self {
                Lib::V2(a) => (a.fmi2SetReal)(c, vr, n, x),
                Lib::V3(a) => (a.fmi3SetFloat64)(c, vr, n, x, n),
            }
        }
    }

    pub unsafe fn set_integer(
        &self,
        c: Component,
        vr: *const Vr,
        n: usize,
        x: *const c_int,
    ) -> Status {
        // SAFETY: the caller's contract.
        unsafe {
            match self {
                Lib::V2(a) => (a.fmi2SetInteger)(c, vr, n, x),
                Lib::V3(a) => (a.fmi3SetInt32)(c, vr, n, x, n),
            }
        }
    }

    pub unsafe fn get_state(&self, c: Component, s: *mut State) -> Status {
        same!(self, fmi2GetFMUstate, fmi3GetFMUState, (c, s))
    }

    pub unsafe fn set_state(&self, c: Component, s: State) -> Status {
        same!(self, fmi2SetFMUstate, fmi3SetFMUState, (c, s))
    }

    pub unsafe fn free_state(&self, c: Component, s: *mut State) -> Status {
        same!(self, fmi2FreeFMUstate, fmi3FreeFMUState, (c, s))
    }

    pub unsafe fn serialized_size(&self, c: Component, s: State, n: *mut usize) -> Status {
        same!(
            self,
            fmi2SerializedFMUstateSize,
            fmi3SerializedFMUStateSize,
            (c, s, n)
        )
    }

    pub unsafe fn serialize(&self, c: Component, s: State, b: *mut u8, n: usize) -> Status {
        // SAFETY: the caller's contract.
        unsafe {
            match self {
                Lib::V2(a) => (a.fmi2SerializeFMUstate)(c, s, b.cast(), n),
                Lib::V3(a) => (a.fmi3SerializeFMUState)(c, s, b, n),
            }
        }
    }

    pub unsafe fn deserialize(
        &self,
        c: Component,
        b: *const u8,
        n: usize,
        s: *mut State,
    ) -> Status {
        // SAFETY: the caller's contract.
        unsafe {
            match self {
                Lib::V2(a) => (a.fmi2DeSerializeFMUstate)(c, b.cast(), n, s),
                Lib::V3(a) => (a.fmi3DeserializeFMUState)(c, b, n, s),
            }
        }
    }

    /// d unknowns / d knowns times the seed (one seed per known, one result per unknown).
    pub unsafe fn directional_derivative(
        &self,
        c: Component,
        u: *const Vr,
        nu: usize,
        k: *const Vr,
        nk: usize,
        seed: *const f64,
        out: *mut f64,
    ) -> Status {
        // SAFETY: the caller's contract.
        unsafe {
            match self {
                Lib::V2(a) => (a.fmi2GetDirectionalDerivative)(c, u, nu, k, nk, seed, out),
                Lib::V3(a) => (a.fmi3GetDirectionalDerivative)(c, u, nu, k, nk, seed, nk, out, nu),
            }
        }
    }

    pub unsafe fn set_continuous_states(&self, c: Component, x: *const f64, n: usize) -> Status {
        same!(
            self,
            fmi2SetContinuousStates,
            fmi3SetContinuousStates,
            (c, x, n)
        )
    }

    pub unsafe fn get_derivatives(&self, c: Component, x: *mut f64, n: usize) -> Status {
        same!(
            self,
            fmi2GetDerivatives,
            fmi3GetContinuousStateDerivatives,
            (c, x, n)
        )
    }

    pub unsafe fn get_event_indicators(&self, c: Component, x: *mut f64, n: usize) -> Status {
        same!(
            self,
            fmi2GetEventIndicators,
            fmi3GetEventIndicators,
            (c, x, n)
        )
    }

    pub unsafe fn get_continuous_states(&self, c: Component, x: *mut f64, n: usize) -> Status {
        same!(
            self,
            fmi2GetContinuousStates,
            fmi3GetContinuousStates,
            (c, x, n)
        )
    }

    pub unsafe fn get_nominals(&self, c: Component, x: *mut f64, n: usize) -> Status {
        same!(
            self,
            fmi2GetNominalsOfContinuousStates,
            fmi3GetNominalsOfContinuousStates,
            (c, x, n)
        )
    }
}
