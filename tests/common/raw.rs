//! Calling an FMU's shared library directly through its C symbols (libloading), with a logger
//! that records every message, for the tests that must pass what no safe importer would.
#![allow(dead_code, non_snake_case)]

use fmu_build::registry::Fmu;
use fmu_export::tooling::fmi2::ffi::*;
use std::ffi::{c_char, CString};
use std::path::Path;

pub use fmi_test_harness::{callbacks2, LogLine2, LogSink2};

macro_rules! api {
    ($($name:ident : $ty:ty;)*) => {
        /// The 44 functions of one loaded library.
        pub struct Api {
            _lib: libloading::Library,
            $(pub $name: $ty,)*
        }
        impl Api {
            pub fn load(path: &Path) -> Result<Api, String> {
                // SAFETY: loading our own FMU library runs no initialisers with preconditions.
                let lib = unsafe { libloading::Library::new(path) }.map_err(|e| format!("{}: {e}", path.display()))?;
                $(
                    // SAFETY: the symbol has this C signature (FMI 2.0 headers); checked by name.
                    let $name: $ty = *unsafe { lib.get::<$ty>(stringify!($name).as_bytes()) }
                        .map_err(|e| format!("{}: {e}", stringify!($name)))?;
                )*
                Ok(Api { _lib: lib, $($name,)* })
            }
        }
    };
}

type C = fmi2Component;
type Vr = *const fmi2ValueReference;
api! {
    fmi2GetTypesPlatform: unsafe extern "C" fn() -> *const c_char;
    fmi2GetVersion: unsafe extern "C" fn() -> *const c_char;
    fmi2SetDebugLogging: unsafe extern "C" fn(C, fmi2Boolean, usize, *const fmi2String) -> fmi2Status;
    fmi2Instantiate: unsafe extern "C" fn(fmi2String, fmi2Type, fmi2String, fmi2String, *const fmi2CallbackFunctions, fmi2Boolean, fmi2Boolean) -> C;
    fmi2FreeInstance: unsafe extern "C" fn(C);
    fmi2SetupExperiment: unsafe extern "C" fn(C, fmi2Boolean, f64, f64, fmi2Boolean, f64) -> fmi2Status;
    fmi2EnterInitializationMode: unsafe extern "C" fn(C) -> fmi2Status;
    fmi2ExitInitializationMode: unsafe extern "C" fn(C) -> fmi2Status;
    fmi2Terminate: unsafe extern "C" fn(C) -> fmi2Status;
    fmi2Reset: unsafe extern "C" fn(C) -> fmi2Status;
    fmi2GetReal: unsafe extern "C" fn(C, Vr, usize, *mut f64) -> fmi2Status;
    fmi2GetInteger: unsafe extern "C" fn(C, Vr, usize, *mut fmi2Integer) -> fmi2Status;
    fmi2GetBoolean: unsafe extern "C" fn(C, Vr, usize, *mut fmi2Boolean) -> fmi2Status;
    fmi2GetString: unsafe extern "C" fn(C, Vr, usize, *mut fmi2String) -> fmi2Status;
    fmi2SetReal: unsafe extern "C" fn(C, Vr, usize, *const f64) -> fmi2Status;
    fmi2SetInteger: unsafe extern "C" fn(C, Vr, usize, *const fmi2Integer) -> fmi2Status;
    fmi2SetBoolean: unsafe extern "C" fn(C, Vr, usize, *const fmi2Boolean) -> fmi2Status;
    fmi2SetString: unsafe extern "C" fn(C, Vr, usize, *const fmi2String) -> fmi2Status;
    fmi2GetFMUstate: unsafe extern "C" fn(C, *mut fmi2FMUstate) -> fmi2Status;
    fmi2SetFMUstate: unsafe extern "C" fn(C, fmi2FMUstate) -> fmi2Status;
    fmi2FreeFMUstate: unsafe extern "C" fn(C, *mut fmi2FMUstate) -> fmi2Status;
    fmi2SerializedFMUstateSize: unsafe extern "C" fn(C, fmi2FMUstate, *mut usize) -> fmi2Status;
    fmi2SerializeFMUstate: unsafe extern "C" fn(C, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status;
    fmi2DeSerializeFMUstate: unsafe extern "C" fn(C, *const fmi2Byte, usize, *mut fmi2FMUstate) -> fmi2Status;
    fmi2GetDirectionalDerivative: unsafe extern "C" fn(C, Vr, usize, Vr, usize, *const f64, *mut f64) -> fmi2Status;
    fmi2EnterEventMode: unsafe extern "C" fn(C) -> fmi2Status;
    fmi2NewDiscreteStates: unsafe extern "C" fn(C, *mut fmi2EventInfo) -> fmi2Status;
    fmi2EnterContinuousTimeMode: unsafe extern "C" fn(C) -> fmi2Status;
    fmi2CompletedIntegratorStep: unsafe extern "C" fn(C, fmi2Boolean, *mut fmi2Boolean, *mut fmi2Boolean) -> fmi2Status;
    fmi2SetTime: unsafe extern "C" fn(C, f64) -> fmi2Status;
    fmi2SetContinuousStates: unsafe extern "C" fn(C, *const f64, usize) -> fmi2Status;
    fmi2GetDerivatives: unsafe extern "C" fn(C, *mut f64, usize) -> fmi2Status;
    fmi2GetEventIndicators: unsafe extern "C" fn(C, *mut f64, usize) -> fmi2Status;
    fmi2GetContinuousStates: unsafe extern "C" fn(C, *mut f64, usize) -> fmi2Status;
    fmi2GetNominalsOfContinuousStates: unsafe extern "C" fn(C, *mut f64, usize) -> fmi2Status;
    fmi2SetRealInputDerivatives: unsafe extern "C" fn(C, Vr, usize, *const fmi2Integer, *const f64) -> fmi2Status;
    fmi2GetRealOutputDerivatives: unsafe extern "C" fn(C, Vr, usize, *const fmi2Integer, *mut f64) -> fmi2Status;
    fmi2DoStep: unsafe extern "C" fn(C, f64, f64, fmi2Boolean) -> fmi2Status;
    fmi2CancelStep: unsafe extern "C" fn(C) -> fmi2Status;
    fmi2GetStatus: unsafe extern "C" fn(C, fmi2StatusKind, *mut fmi2Status) -> fmi2Status;
    fmi2GetRealStatus: unsafe extern "C" fn(C, fmi2StatusKind, *mut f64) -> fmi2Status;
    fmi2GetIntegerStatus: unsafe extern "C" fn(C, fmi2StatusKind, *mut fmi2Integer) -> fmi2Status;
    fmi2GetBooleanStatus: unsafe extern "C" fn(C, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status;
    fmi2GetStringStatus: unsafe extern "C" fn(C, fmi2StatusKind, *mut fmi2String) -> fmi2Status;
}

/// An instance made through [`Api`], freed on drop. The sink is boxed so its address is stable.
pub struct Raw<'a> {
    pub api: &'a Api,
    pub c: fmi2Component,
    pub sink: Box<LogSink2>,
    pub fmu: &'a Fmu,
}

impl<'a> Raw<'a> {
    /// Instantiate with the FMU's own GUID; panics with the log if that fails.
    pub fn new(api: &'a Api, fmu: &'a Fmu, cs: bool) -> Raw<'a> {
        let sink = Box::new(LogSink2::default());
        let guid = fmu_export::tooling::fmi2::xml::guid(fmu.info).unwrap();
        let c = instantiate(
            api,
            "test",
            if cs {
                fmi2CoSimulation
            } else {
                fmi2ModelExchange
            },
            &guid,
            None,
            &sink,
        );
        assert!(!c.is_null(), "fmi2Instantiate failed: {:?}", sink.take());
        Raw { api, c, sink, fmu }
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.fmu.info.vr_of(name).unwrap() as u32
    }

    pub fn get_real(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: valid instance and arrays of the given length.
        let s =
            unsafe { (self.api.fmi2GetReal)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }

    pub fn set_real(&self, vrs: &[u32], vals: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), vals.len());
        // SAFETY: valid instance and arrays of the given length.
        unsafe { (self.api.fmi2SetReal)(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) }
    }

    pub fn init(&self, t0: f64) -> fmi2Status {
        // SAFETY: valid instance.
        unsafe {
            let s = (self.api.fmi2SetupExperiment)(self.c, fmi2False, 0.0, t0, fmi2False, 0.0);
            if s != fmi2Status::fmi2OK {
                return s;
            }
            let s = (self.api.fmi2EnterInitializationMode)(self.c);
            if s != fmi2Status::fmi2OK {
                return s;
            }
            (self.api.fmi2ExitInitializationMode)(self.c)
        }
    }

    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: valid instance.
        unsafe { (self.api.fmi2DoStep)(self.c, t, h, fmi2True) }
    }

    /// The instance's current FMU state, serialized (fmi2GetFMUstate, fmi2SerializeFMUstate).
    pub fn serialized(&self) -> Result<Vec<u8>, String> {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        let mut size = 0usize;
        // SAFETY: a live instance and valid out-pointers; the state is freed below, once.
        unsafe {
            if (self.api.fmi2GetFMUstate)(self.c, &mut st) != fmi2Status::fmi2OK
                || (self.api.fmi2SerializedFMUstateSize)(self.c, st, &mut size)
                    != fmi2Status::fmi2OK
            {
                return Err(self.last_message());
            }
            let mut bytes = vec![0 as fmi2Byte; size];
            let s = (self.api.fmi2SerializeFMUstate)(self.c, st, bytes.as_mut_ptr(), size);
            (self.api.fmi2FreeFMUstate)(self.c, &mut st);
            if s != fmi2Status::fmi2OK {
                return Err(self.last_message());
            }
            Ok(bytes.into_iter().map(|b| b as u8).collect())
        }
    }

    /// fmi2DeSerializeFMUstate of `bytes`, then fmi2SetFMUstate: the first status other than
    /// fmi2OK, or fmi2OK.
    pub fn restore(&self, bytes: &[u8]) -> fmi2Status {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: a live instance, a buffer of the given size, a valid out-pointer; the state is
        // freed once.
        unsafe {
            let s = (self.api.fmi2DeSerializeFMUstate)(
                self.c,
                bytes.as_ptr() as *const fmi2Byte,
                bytes.len(),
                &mut st,
            );
            if s != fmi2Status::fmi2OK {
                return s;
            }
            let s = (self.api.fmi2SetFMUstate)(self.c, st);
            (self.api.fmi2FreeFMUstate)(self.c, &mut st);
            s
        }
    }

    /// The messages logged so far (and forget them).
    pub fn log(&self) -> Vec<LogLine2> {
        self.sink.take()
    }

    /// The last message, for assertions.
    pub fn last_message(&self) -> String {
        self.sink
            .last()
            .map(|l| l.message)
            .unwrap_or_else(|| "<nothing logged>".into())
    }
}

impl Drop for Raw<'_> {
    fn drop(&mut self) {
        // SAFETY: the instance is live and freed once.
        unsafe { (self.api.fmi2FreeInstance)(self.c) };
    }
}

pub fn instantiate(
    api: &Api,
    name: &str,
    ty: fmi2Type,
    guid: &str,
    resources: Option<&str>,
    sink: &LogSink2,
) -> fmi2Component {
    let name = CString::new(name).unwrap();
    let guid = CString::new(guid).unwrap();
    let res = resources.map(|r| CString::new(r).unwrap());
    let cb = callbacks2(sink);
    // SAFETY: all strings are NUL-terminated and outlive the call; cb is copied by the FMU.
    unsafe {
        (api.fmi2Instantiate)(
            name.as_ptr(),
            ty,
            guid.as_ptr(),
            res.as_ref().map_or(std::ptr::null(), |r| r.as_ptr()),
            &cb,
            fmi2False,
            fmi2False,
        )
    }
}
