//! One FMI 3.0 instance of the example Oscillator driven through the generic bodies of
//! `fmu_export::tooling::fmi3::entry`, with a logger that records every message; and one FMI 2.0
//! instance through `fmu_export::tooling::fmi2::entry`, to compare with. Each method is one call
//! and returns its status (and what it wrote).
#![allow(dead_code)]

use fmu_export::example::Oscillator;
use fmu_export::tooling::fmi2::ffi::*;
use fmu_export::tooling::fmi3::entry as e3;
use fmu_export::tooling::fmi3::ffi::*;
use fmu_export::{tooling::fmi2::entry as e2, FmuModel};
use std::ffi::{CStr, CString};

pub type M = Oscillator;

pub use fmi_test_harness::{callbacks2, logger3, LogSink2, LogSink3};

/// The value reference of the Oscillator's variable `name`.
pub fn vr(name: &str) -> u32 {
    M::INFO
        .variables
        .iter()
        .position(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}")) as u32
}

pub fn token() -> CString {
    token_of::<M>()
}

/// The instantiationToken of any model's FMI 3.0 modelDescription.
pub fn token_of<T: FmuModel>() -> CString {
    CString::new(fmu_export::tooling::fmi3::xml::instantiation_token(&T::INFO).unwrap()).unwrap()
}

/// An FMI 3.0 instance (possibly NULL if instantiation was refused) and its log.
pub struct Fmi3 {
    pub inst: fmi3Instance,
    pub sink: Box<LogSink3>,
}

impl Fmi3 {
    fn env(sink: &LogSink3) -> fmi3InstanceEnvironment {
        sink.env()
    }

    pub fn me() -> Fmi3 {
        Fmi3::me_with(&token())
    }

    pub fn me_with(token: &CStr) -> Fmi3 {
        let sink = Box::<LogSink3>::default();
        // SAFETY: valid strings and a logger that lives as long as the sink.
        let inst = unsafe {
            e3::instantiate_model_exchange::<M>(
                c"osc".as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                false,
                false,
                Self::env(&sink),
                Some(logger3()),
            )
        };
        Fmi3 { inst, sink }
    }

    pub fn cs() -> Fmi3 {
        Fmi3::cs_with(false, false)
    }

    pub fn cs_with(event_mode: bool, early_return: bool) -> Fmi3 {
        let sink = Box::<LogSink3>::default();
        let t = token();
        // SAFETY: valid strings and a logger that lives as long as the sink.
        let inst = unsafe {
            e3::instantiate_co_simulation::<M>(
                c"osc".as_ptr(),
                t.as_ptr(),
                std::ptr::null(),
                false,
                false,
                event_mode,
                early_return,
                std::ptr::null(),
                0,
                Self::env(&sink),
                Some(logger3()),
                None,
            )
        };
        Fmi3 { inst, sink }
    }

    pub fn se() -> Fmi3 {
        let sink = Box::<LogSink3>::default();
        let t = token();
        // SAFETY: valid strings and a logger that lives as long as the sink.
        let inst = unsafe {
            e3::instantiate_scheduled_execution::<M>(
                c"osc".as_ptr(),
                t.as_ptr(),
                std::ptr::null(),
                false,
                false,
                Self::env(&sink),
                Some(logger3()),
                None,
                None,
                None,
            )
        };
        Fmi3 { inst, sink }
    }

    /// The messages logged since the last call, one string each.
    pub fn log(&self) -> Vec<String> {
        self.sink.take().into_iter().map(|l| l.message).collect()
    }

    pub fn init(&self, t0: f64, stop: Option<f64>) -> fmi3Status {
        // SAFETY: a live instance (or NULL, which the layer refuses).
        unsafe {
            let s = e3::enter_initialization_mode::<M>(
                self.inst,
                false,
                0.0,
                t0,
                stop.is_some(),
                stop.unwrap_or(0.0),
            );
            if s != fmi3Status::fmi3OK {
                return s;
            }
            e3::exit_initialization_mode::<M>(self.inst)
        }
    }

    pub fn get_f64(&self, vrs: &[u32]) -> (fmi3Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: arrays of the lengths passed.
        let s = unsafe {
            e3::get_float64::<M>(
                self.inst,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        (s, out)
    }

    pub fn set_f64(&self, vrs: &[u32], x: &[f64]) -> fmi3Status {
        // SAFETY: arrays of the lengths passed.
        unsafe { e3::set_float64::<M>(self.inst, vrs.as_ptr(), vrs.len(), x.as_ptr(), x.len()) }
    }

    pub fn get_i32(&self, vrs: &[u32]) -> (fmi3Status, Vec<i32>) {
        let mut out = vec![-1; vrs.len()];
        // SAFETY: arrays of the lengths passed.
        let s = unsafe {
            e3::get_int32::<M>(
                self.inst,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        (s, out)
    }

    pub fn set_i32(&self, vrs: &[u32], x: &[i32]) -> fmi3Status {
        // SAFETY: arrays of the lengths passed.
        unsafe { e3::set_int32::<M>(self.inst, vrs.as_ptr(), vrs.len(), x.as_ptr(), x.len()) }
    }

    pub fn get_bool(&self, vrs: &[u32]) -> (fmi3Status, Vec<bool>) {
        let mut out = vec![false; vrs.len()];
        // SAFETY: arrays of the lengths passed.
        let s = unsafe {
            e3::get_boolean::<M>(
                self.inst,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        (s, out)
    }

    pub fn set_bool(&self, vrs: &[u32], x: &[bool]) -> fmi3Status {
        // SAFETY: arrays of the lengths passed.
        unsafe { e3::set_boolean::<M>(self.inst, vrs.as_ptr(), vrs.len(), x.as_ptr(), x.len()) }
    }

    /// fmi3DoStep: status and (eventHandlingNeeded, terminate, earlyReturn, lastSuccessfulTime).
    pub fn do_step(&self, t: f64, h: f64) -> (fmi3Status, (bool, bool, bool, f64)) {
        let (mut a, mut b, mut c, mut d) = (true, true, true, f64::NAN);
        // SAFETY: pointers to four locals.
        let s = unsafe { e3::do_step::<M>(self.inst, t, h, true, &mut a, &mut b, &mut c, &mut d) };
        (s, (a, b, c, d))
    }

    pub fn n_states(&self) -> (fmi3Status, usize) {
        let mut n = usize::MAX;
        // SAFETY: a pointer to a local.
        let s = unsafe { e3::get_number_of_continuous_states::<M>(self.inst, &mut n) };
        (s, n)
    }

    pub fn n_event_indicators(&self) -> (fmi3Status, usize) {
        let mut n = usize::MAX;
        // SAFETY: a pointer to a local.
        let s = unsafe { e3::get_number_of_event_indicators::<M>(self.inst, &mut n) };
        (s, n)
    }

    pub fn states(&self, n: usize) -> (fmi3Status, Vec<f64>) {
        let mut x = vec![f64::NAN; n];
        // SAFETY: an array of n.
        let s = unsafe { e3::get_continuous_states::<M>(self.inst, x.as_mut_ptr(), n) };
        (s, x)
    }

    pub fn set_states(&self, x: &[f64]) -> fmi3Status {
        // SAFETY: an array of its length.
        unsafe { e3::set_continuous_states::<M>(self.inst, x.as_ptr(), x.len()) }
    }

    pub fn derivatives(&self, n: usize) -> (fmi3Status, Vec<f64>) {
        let mut x = vec![f64::NAN; n];
        // SAFETY: an array of n.
        let s = unsafe { e3::get_continuous_state_derivatives::<M>(self.inst, x.as_mut_ptr(), n) };
        (s, x)
    }

    pub fn event_indicators(&self, n: usize) -> (fmi3Status, Vec<f64>) {
        let mut x = vec![f64::NAN; n];
        // SAFETY: an array of n.
        let s = unsafe { e3::get_event_indicators::<M>(self.inst, x.as_mut_ptr(), n) };
        (s, x)
    }

    pub fn set_time(&self, t: f64) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe { e3::set_time::<M>(self.inst, t) }
    }

    /// fmi3UpdateDiscreteStates: status, (valuesChanged, nextEventTime if defined).
    pub fn update_discrete_states(&self) -> (fmi3Status, bool, Option<f64>) {
        let (mut a, mut b, mut c, mut d, mut e, mut f) = (true, true, true, false, false, 0.0);
        // SAFETY: pointers to six locals.
        let s = unsafe {
            e3::update_discrete_states::<M>(
                self.inst, &mut a, &mut b, &mut c, &mut d, &mut e, &mut f,
            )
        };
        assert!(
            !a && !b && !c,
            "no new update, termination or nominal change expected"
        );
        (s, d, e.then_some(f))
    }

    pub fn enter_ct(&self) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe { e3::enter_continuous_time_mode::<M>(self.inst) }
    }

    pub fn enter_event(&self) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe { e3::enter_event_mode::<M>(self.inst) }
    }

    pub fn completed_step(&self) -> (fmi3Status, bool, bool) {
        let (mut a, mut b) = (true, true);
        // SAFETY: pointers to two locals.
        let s = unsafe { e3::completed_integrator_step::<M>(self.inst, true, &mut a, &mut b) };
        (s, a, b)
    }

    pub fn terminate(&self) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe { e3::terminate::<M>(self.inst) }
    }

    pub fn reset(&self) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe { e3::reset::<M>(self.inst) }
    }

    pub fn get_state(&self, slot: &mut fmi3FMUState) -> fmi3Status {
        // SAFETY: a pointer to the caller's slot.
        unsafe { e3::get_fmu_state::<M>(self.inst, slot) }
    }

    pub fn set_state(&self, state: fmi3FMUState) -> fmi3Status {
        // SAFETY: a state of this FMU or a foreign pointer the layer must refuse by its tag.
        unsafe { e3::set_fmu_state::<M>(self.inst, state) }
    }

    pub fn free_state(&self, slot: &mut fmi3FMUState) -> fmi3Status {
        // SAFETY: a pointer to the caller's slot.
        unsafe { e3::free_fmu_state::<M>(self.inst, slot) }
    }

    pub fn serialize(&self, state: fmi3FMUState) -> (fmi3Status, Vec<u8>) {
        let mut n = 0usize;
        // SAFETY: a state of this FMU and a pointer to a local.
        let s = unsafe { e3::serialized_fmu_state_size::<M>(self.inst, state, &mut n) };
        if s != fmi3Status::fmi3OK {
            return (s, Vec::new());
        }
        let mut bytes = vec![0u8; n];
        // SAFETY: a buffer of n bytes.
        let s = unsafe { e3::serialize_fmu_state::<M>(self.inst, state, bytes.as_mut_ptr(), n) };
        (s, bytes)
    }

    pub fn deserialize(&self, bytes: &[u8], slot: &mut fmi3FMUState) -> fmi3Status {
        // SAFETY: the bytes and a pointer to the caller's slot.
        unsafe { e3::deserialize_fmu_state::<M>(self.inst, bytes.as_ptr(), bytes.len(), slot) }
    }
}

impl Drop for Fmi3 {
    fn drop(&mut self) {
        // SAFETY: the instance is freed once, before its sink.
        unsafe { e3::free_instance::<M>(self.inst) };
    }
}

/// An FMI 2.0 instance of the same model, for comparisons; its log (kept in the boxed sink, whose
/// address the layer holds) is not read.
pub struct Fmi2(fmi2Component, Box<LogSink2>);

impl Fmi2 {
    pub fn new(co_simulation: bool) -> Fmi2 {
        let sink = Box::<LogSink2>::default();
        let cb = callbacks2(&sink);
        let guid = CString::new(fmu_export::tooling::guid::<M>().unwrap()).unwrap();
        // SAFETY: valid strings and callbacks (copied by the layer).
        let c = unsafe {
            e2::instantiate::<M>(
                c"osc2".as_ptr(),
                if co_simulation {
                    fmi2CoSimulation
                } else {
                    fmi2ModelExchange
                },
                guid.as_ptr(),
                std::ptr::null(),
                &cb,
                fmi2False,
                fmi2False,
            )
        };
        assert!(
            !c.is_null(),
            "FMI 2.0 instantiation failed: {:?}",
            sink.take()
        );
        Fmi2(c, sink)
    }

    pub fn init(&self, t0: f64, stop: Option<f64>) {
        // SAFETY: a live instance.
        unsafe {
            let s = e2::setup_experiment::<M>(
                self.0,
                fmi2False,
                0.0,
                t0,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            );
            assert_eq!(s, fmi2Status::fmi2OK);
            assert_eq!(
                e2::enter_initialization_mode::<M>(self.0),
                fmi2Status::fmi2OK
            );
            assert_eq!(
                e2::exit_initialization_mode::<M>(self.0),
                fmi2Status::fmi2OK
            );
        }
    }

    pub fn get_real(&self, vrs: &[u32]) -> Vec<f64> {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: arrays of the lengths passed.
        let s = unsafe { e2::get_real::<M>(self.0, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        assert_eq!(s, fmi2Status::fmi2OK);
        out
    }

    pub fn set_real(&self, vrs: &[u32], x: &[f64]) {
        // SAFETY: arrays of the lengths passed.
        let s = unsafe { e2::set_real::<M>(self.0, vrs.as_ptr(), vrs.len(), x.as_ptr()) };
        assert_eq!(s, fmi2Status::fmi2OK);
    }

    pub fn do_step(&self, t: f64, h: f64) {
        // SAFETY: a live instance.
        let s = unsafe { e2::do_step::<M>(self.0, t, h, fmi2True) };
        assert_eq!(s, fmi2Status::fmi2OK);
    }

    pub fn set_time(&self, t: f64) {
        // SAFETY: a live instance.
        assert_eq!(unsafe { e2::set_time::<M>(self.0, t) }, fmi2Status::fmi2OK);
    }

    pub fn enter_ct(&self) {
        // SAFETY: a live instance.
        unsafe {
            let mut info = fmi2EventInfo {
                newDiscreteStatesNeeded: fmi2False,
                terminateSimulation: fmi2False,
                nominalsOfContinuousStatesChanged: fmi2False,
                valuesOfContinuousStatesChanged: fmi2False,
                nextEventTimeDefined: fmi2False,
                nextEventTime: 0.0,
            };
            assert_eq!(
                e2::new_discrete_states::<M>(self.0, &mut info),
                fmi2Status::fmi2OK
            );
            assert_eq!(
                e2::enter_continuous_time_mode::<M>(self.0),
                fmi2Status::fmi2OK
            );
        }
    }

    pub fn states(&self, n: usize) -> Vec<f64> {
        let mut x = vec![f64::NAN; n];
        // SAFETY: an array of n.
        let s = unsafe { e2::get_continuous_states::<M>(self.0, x.as_mut_ptr(), n) };
        assert_eq!(s, fmi2Status::fmi2OK);
        x
    }

    pub fn set_states(&self, x: &[f64]) {
        // SAFETY: an array of its length.
        let s = unsafe { e2::set_continuous_states::<M>(self.0, x.as_ptr(), x.len()) };
        assert_eq!(s, fmi2Status::fmi2OK);
    }

    pub fn derivatives(&self, n: usize) -> Vec<f64> {
        let mut x = vec![f64::NAN; n];
        // SAFETY: an array of n.
        let s = unsafe { e2::get_derivatives::<M>(self.0, x.as_mut_ptr(), n) };
        assert_eq!(s, fmi2Status::fmi2OK);
        x
    }
}

impl Fmi2 {
    /// fmi2GetDirectionalDerivative; whether it answered fmi2OK.
    pub fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> bool {
        assert_eq!((knowns.len(), unknowns.len()), (seed.len(), out.len()));
        // SAFETY: arrays of the lengths passed.
        let s = unsafe {
            e2::get_directional_derivative::<M>(
                self.0,
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        s == fmi2Status::fmi2OK
    }
}

impl Drop for Fmi2 {
    fn drop(&mut self) {
        // SAFETY: freed once.
        unsafe { e2::free_instance::<M>(self.0) };
    }
}
