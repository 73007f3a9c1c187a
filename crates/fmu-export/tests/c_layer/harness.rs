//! An instance driven through the generic C bodies of `fmu_export::tooling::fmi2::entry`,
//! in-process, with a logger that records every message (docs/FMI.md). Each method is one FMI call;
//! it returns the status (and what the call wrote) so a test can assert on both.
#![allow(dead_code)]

use fmu_export::tooling::fmi2::entry;
use fmu_export::tooling::fmi2::ffi::*;
use fmu_export::FmuModel;
use std::ffi::{CStr, CString};
use std::marker::PhantomData;

pub use fmi_test_harness::{callbacks2, LogLine2, LogSink2};

/// `M`'s GUID as a C string.
pub fn guid_of<M: FmuModel>() -> CString {
    CString::new(fmu_export::tooling::guid::<M>().expect("the declaration is valid"))
        .expect("a GUID has no NUL")
}

/// fmi2Instantiate (no resources, logging off) logging to `sink`; the component, maybe NULL.
pub fn instantiate_raw<M: FmuModel>(
    sink: &LogSink2,
    name: Option<&CStr>,
    kind: fmi2Type,
    guid: Option<&CStr>,
) -> fmi2Component {
    let cb = callbacks2(sink);
    let p = |s: Option<&CStr>| s.map_or(std::ptr::null(), |s| s.as_ptr());
    // SAFETY: every string is NULL or NUL-terminated and outlives the call; `cb` is a valid
    // fmi2CallbackFunctions (the layer copies it).
    unsafe {
        entry::instantiate::<M>(
            p(name),
            kind,
            p(guid),
            std::ptr::null(),
            &cb,
            fmi2False,
            fmi2False,
        )
    }
}

/// One live instance of `M`; freed on drop. The sink is boxed so its address, which the layer
/// keeps as componentEnvironment, stays put when the `CInstance` moves.
pub struct CInstance<M: FmuModel> {
    c: fmi2Component,
    sink: Box<LogSink2>,
    _model: PhantomData<M>,
}

fn vrs(v: &[usize]) -> Vec<fmi2ValueReference> {
    v.iter().map(|&i| i as fmi2ValueReference).collect()
}

impl<M: FmuModel> CInstance<M> {
    /// A new instance of the given kind (fmi2ModelExchange / fmi2CoSimulation).
    pub fn new(kind: fmi2Type) -> CInstance<M> {
        let sink = Box::<LogSink2>::default();
        let c = instantiate_raw::<M>(&sink, Some(c"inst"), kind, Some(&guid_of::<M>()));
        assert!(!c.is_null(), "fmi2Instantiate failed: {:?}", sink.take());
        CInstance {
            c,
            sink,
            _model: PhantomData,
        }
    }

    pub fn me() -> CInstance<M> {
        CInstance::new(fmi2ModelExchange)
    }

    pub fn cs() -> CInstance<M> {
        CInstance::new(fmi2CoSimulation)
    }

    pub fn raw(&self) -> fmi2Component {
        self.c
    }

    /// Everything logged since the last call.
    pub fn logs(&self) -> Vec<LogLine2> {
        self.sink.take()
    }

    /// The messages logged with `status` since the last `logs`/`messages` call.
    pub fn messages(&self, status: fmi2Status) -> Vec<String> {
        self.logs()
            .into_iter()
            .filter(|l| l.status == status)
            .map(|l| l.message)
            .collect()
    }

    /// Asserts that exactly one error was logged and that it contains every one of `parts`.
    pub fn assert_logged(&self, status: fmi2Status, parts: &[&str]) {
        let msgs = self.messages(status);
        assert_eq!(
            msgs.len(),
            1,
            "expected one {status:?} message, got {msgs:?}"
        );
        for p in parts {
            assert!(msgs[0].contains(p), "{:?} lacks {p:?}", msgs[0]);
        }
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        // SAFETY: a live instance of M.
        unsafe {
            entry::setup_experiment::<M>(
                self.c,
                fmi2False,
                0.0,
                start,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn enter_init(&self) -> fmi2Status {
        // SAFETY: a live instance of M.
        unsafe { entry::enter_initialization_mode::<M>(self.c) }
    }

    pub fn exit_init(&self) -> fmi2Status {
        // SAFETY: a live instance of M.
        unsafe { entry::exit_initialization_mode::<M>(self.c) }
    }

    /// setup (no stop time), enter and exit initialization mode, each asserted OK.
    pub fn init(&self, start: f64) {
        assert_eq!(self.setup(start, None), fmi2Status::fmi2OK);
        assert_eq!(self.enter_init(), fmi2Status::fmi2OK);
        assert_eq!(self.exit_init(), fmi2Status::fmi2OK, "{:?}", self.logs());
    }

    pub fn terminate(&self) -> fmi2Status {
        // SAFETY: a live instance of M.
        unsafe { entry::terminate::<M>(self.c) }
    }

    pub fn reset(&self) -> fmi2Status {
        // SAFETY: a live instance of M.
        unsafe { entry::reset::<M>(self.c) }
    }

    pub fn get_reals(&self, vr: &[usize]) -> (fmi2Status, Vec<f64>) {
        let (vr, mut out) = (vrs(vr), vec![f64::NAN; vr.len()]);
        // SAFETY: vr.len() references and room for as many values.
        let s = unsafe { entry::get_real::<M>(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        (s, out)
    }

    pub fn get_integers(&self, vr: &[usize]) -> (fmi2Status, Vec<i32>) {
        let (vr, mut out) = (vrs(vr), vec![i32::MIN; vr.len()]);
        // SAFETY: vr.len() references and room for as many values.
        let s = unsafe { entry::get_integer::<M>(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        (s, out)
    }

    pub fn get_booleans(&self, vr: &[usize]) -> (fmi2Status, Vec<fmi2Boolean>) {
        let (vr, mut out) = (vrs(vr), vec![-1; vr.len()]);
        // SAFETY: vr.len() references and room for as many values.
        let s = unsafe { entry::get_boolean::<M>(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        (s, out)
    }

    /// One Real value, asserted OK.
    pub fn real(&self, vr: usize) -> f64 {
        let (s, v) = self.get_reals(&[vr]);
        assert_eq!(
            s,
            fmi2Status::fmi2OK,
            "fmi2GetReal({vr}): {:?}",
            self.logs()
        );
        v[0]
    }

    pub fn set_reals(&self, vr: &[usize], x: &[f64]) -> fmi2Status {
        assert_eq!(vr.len(), x.len());
        let vr = vrs(vr);
        // SAFETY: vr.len() references and as many values.
        unsafe { entry::set_real::<M>(self.c, vr.as_ptr(), vr.len(), x.as_ptr()) }
    }

    pub fn set_integers(&self, vr: &[usize], x: &[i32]) -> fmi2Status {
        assert_eq!(vr.len(), x.len());
        let vr = vrs(vr);
        // SAFETY: vr.len() references and as many values.
        unsafe { entry::set_integer::<M>(self.c, vr.as_ptr(), vr.len(), x.as_ptr()) }
    }

    pub fn set_booleans(&self, vr: &[usize], x: &[fmi2Boolean]) -> fmi2Status {
        assert_eq!(vr.len(), x.len());
        let vr = vrs(vr);
        // SAFETY: vr.len() references and as many values.
        unsafe { entry::set_boolean::<M>(self.c, vr.as_ptr(), vr.len(), x.as_ptr()) }
    }

    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: a live instance of M.
        unsafe { entry::do_step::<M>(self.c, t, h, fmi2True) }
    }

    pub fn last_successful_time(&self) -> (fmi2Status, f64) {
        let mut t = f64::NAN;
        // SAFETY: a pointer to one fmi2Real.
        let s = unsafe { entry::get_real_status::<M>(self.c, fmi2LastSuccessfulTime, &mut t) };
        (s, t)
    }

    pub fn enter_event_mode(&self) -> fmi2Status {
        // SAFETY: a live instance of M.
        unsafe { entry::enter_event_mode::<M>(self.c) }
    }

    pub fn new_discrete_states(&self) -> (fmi2Status, fmi2EventInfo) {
        let mut info = fmi2EventInfo {
            newDiscreteStatesNeeded: -1,
            terminateSimulation: -1,
            nominalsOfContinuousStatesChanged: -1,
            valuesOfContinuousStatesChanged: -1,
            nextEventTimeDefined: -1,
            nextEventTime: f64::NAN,
        };
        // SAFETY: a pointer to one fmi2EventInfo.
        let s = unsafe { entry::new_discrete_states::<M>(self.c, &mut info) };
        (s, info)
    }

    pub fn enter_continuous_time_mode(&self) -> fmi2Status {
        // SAFETY: a live instance of M.
        unsafe { entry::enter_continuous_time_mode::<M>(self.c) }
    }

    /// (status, enterEventMode, terminateSimulation)
    pub fn completed_integrator_step(&self) -> (fmi2Status, fmi2Boolean, fmi2Boolean) {
        let (mut e, mut t) = (-1, -1);
        // SAFETY: pointers to two fmi2Boolean.
        let s = unsafe { entry::completed_integrator_step::<M>(self.c, fmi2True, &mut e, &mut t) };
        (s, e, t)
    }

    pub fn set_time(&self, t: f64) -> fmi2Status {
        // SAFETY: a live instance of M.
        unsafe { entry::set_time::<M>(self.c, t) }
    }

    pub fn set_states(&self, x: &[f64]) -> fmi2Status {
        // SAFETY: x.len() values.
        unsafe { entry::set_continuous_states::<M>(self.c, x.as_ptr(), x.len()) }
    }

    pub fn get_states(&self, n: usize) -> (fmi2Status, Vec<f64>) {
        let mut x = vec![f64::NAN; n];
        // SAFETY: room for n values.
        let s = unsafe { entry::get_continuous_states::<M>(self.c, x.as_mut_ptr(), n) };
        (s, x)
    }

    pub fn get_derivatives(&self, n: usize) -> (fmi2Status, Vec<f64>) {
        let mut x = vec![f64::NAN; n];
        // SAFETY: room for n values.
        let s = unsafe { entry::get_derivatives::<M>(self.c, x.as_mut_ptr(), n) };
        (s, x)
    }

    pub fn get_event_indicators(&self, n: usize) -> (fmi2Status, Vec<f64>) {
        let mut z = vec![f64::NAN; n];
        // SAFETY: room for n values.
        let s = unsafe { entry::get_event_indicators::<M>(self.c, z.as_mut_ptr(), n) };
        (s, z)
    }

    pub fn get_nominals(&self, n: usize) -> (fmi2Status, Vec<f64>) {
        let mut x = vec![f64::NAN; n];
        // SAFETY: room for n values.
        let s = unsafe { entry::get_nominals_of_continuous_states::<M>(self.c, x.as_mut_ptr(), n) };
        (s, x)
    }

    pub fn directional_derivative(
        &self,
        unknown: &[usize],
        known: &[usize],
        seed: &[f64],
    ) -> (fmi2Status, Vec<f64>) {
        let (u, k) = (vrs(unknown), vrs(known));
        let mut out = vec![f64::NAN; u.len()];
        // SAFETY: arrays of the lengths passed; the seed has one value per known.
        let s = unsafe {
            entry::get_directional_derivative::<M>(
                self.c,
                u.as_ptr(),
                u.len(),
                k.as_ptr(),
                k.len(),
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        (s, out)
    }

    /// fmi2GetFMUstate into a new state (`*state` NULL) or over an existing one.
    pub fn get_state(&self, state: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: a pointer to one fmi2FMUstate variable, NULL or a state of this instance.
        unsafe { entry::get_fmu_state::<M>(self.c, state) }
    }

    pub fn set_state(&self, state: fmi2FMUstate) -> fmi2Status {
        // SAFETY: the tests pass states of this FMU or pointers to at least 8 readable bytes.
        unsafe { entry::set_fmu_state::<M>(self.c, state) }
    }

    pub fn free_state(&self, state: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: a pointer to one fmi2FMUstate variable, NULL or a state of this FMU.
        unsafe { entry::free_fmu_state::<M>(self.c, state) }
    }

    /// fmi2SerializedFMUstateSize then fmi2SerializeFMUstate into a buffer of that size.
    pub fn serialize(&self, state: fmi2FMUstate) -> (fmi2Status, Vec<u8>) {
        let mut n = usize::MAX;
        // SAFETY: a state of this FMU and a pointer to one size_t.
        let s = unsafe { entry::serialized_fmu_state_size::<M>(self.c, state, &mut n) };
        if s != fmi2Status::fmi2OK {
            return (s, Vec::new());
        }
        let mut bytes = vec![0u8; n];
        // SAFETY: a buffer of n bytes.
        let s = unsafe {
            entry::serialize_fmu_state::<M>(self.c, state, bytes.as_mut_ptr() as *mut fmi2Byte, n)
        };
        (s, bytes)
    }

    /// fmi2DeSerializeFMUstate of `bytes` into `*state` (NULL: a new state).
    pub fn deserialize(&self, bytes: &[u8], state: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: bytes.len() readable bytes and a pointer to one fmi2FMUstate variable.
        unsafe {
            entry::de_serialize_fmu_state::<M>(
                self.c,
                bytes.as_ptr() as *const fmi2Byte,
                bytes.len(),
                state,
            )
        }
    }
}

impl<M: FmuModel> Drop for CInstance<M> {
    fn drop(&mut self) {
        // SAFETY: the instance came from fmi2Instantiate and is freed once, here; the sink it
        // logs to is dropped after this.
        unsafe { entry::free_instance::<M>(self.c) }
    }
}
