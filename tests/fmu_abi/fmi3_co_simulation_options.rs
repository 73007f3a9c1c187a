//! The options of fmi3InstantiateCoSimulation through every Co-Simulation FMU's FMI 3.0 archive:
//! earlyReturnAllowed = true is a permission, so it is accepted and fmi3DoStep never returns
//! early (the results equal those of an instance without it); eventModeUsed = true is refused,
//! as these FMUs have no Co-Simulation Event Mode (hasEventMode="false") (docs/FMI.md, "FMI 3.0").

use crate::common;
use crate::common::fmi3 as common3;

use common::per_fmu;
use common3::{token, Api3, LogLine3, LogSink3};
use fmu_build::registry::Fmu;
use fmu_export::tooling::fmi3::ffi::*;
use fmu_export::VarType;
use std::ffi::CString;
use std::ptr::null;

const OK: fmi3Status = fmi3Status::fmi3OK;

/// An FMI 3.0 Co-Simulation instance with the two options, freed on drop.
struct Cs<'a> {
    api: &'a Api3,
    inst: fmi3Instance,
    sink: Box<LogSink3>,
}

impl<'a> Cs<'a> {
    fn new(api: &'a Api3, f: &Fmu, event_mode_used: bool, early_return_allowed: bool) -> Cs<'a> {
        let sink = Box::<LogSink3>::default();
        let env = sink.env();
        let tok = CString::new(token(f)).unwrap();
        // SAFETY: NUL-terminated strings that outlive the call and a logger writing to `sink`,
        // which outlives the instance (freed in drop, before the sink).
        let inst = unsafe {
            (api.fmi3InstantiateCoSimulation)(
                c"options".as_ptr(),
                tok.as_ptr(),
                null(),
                false,
                false,
                event_mode_used,
                early_return_allowed,
                null(),
                0,
                env,
                Some(common3::logger3()),
                None,
            )
        };
        Cs { api, inst, sink }
    }

    fn log(&self) -> Vec<LogLine3> {
        self.sink.take()
    }

    fn init(&self, t0: f64) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe {
            let s = (self.api.fmi3EnterInitializationMode)(self.inst, false, 0.0, t0, false, 0.0);
            if s != OK {
                return s;
            }
            (self.api.fmi3ExitInitializationMode)(self.inst)
        }
    }

    /// fmi3DoStep: status, earlyReturn and lastSuccessfulTime.
    fn step(&self, t: f64, h: f64) -> (fmi3Status, bool, f64) {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        // SAFETY: a live instance and pointers to four locals.
        let s = unsafe {
            (self.api.fmi3DoStep)(
                self.inst,
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        assert!(!event && !terminate, "eventHandlingNeeded or terminate set");
        (s, early, last)
    }

    fn reals(&self, vrs: &[u32]) -> Vec<f64> {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: a live instance and arrays of the lengths passed.
        let s = unsafe {
            (self.api.fmi3GetFloat64)(
                self.inst,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        assert_eq!(s, OK, "{:?}", self.log());
        out
    }
}

impl Drop for Cs<'_> {
    fn drop(&mut self) {
        if !self.inst.is_null() {
            // SAFETY: a live instance, freed once.
            unsafe { (self.api.fmi3FreeInstance)(self.inst) };
        }
    }
}

per_fmu!(early_return_is_allowed_and_never_taken, |f| {
    if !f.info.co_simulation {
        return Ok(());
    }
    let api = Api3::load(f)?;
    let allowed = Cs::new(&api, f, false, true);
    if allowed.inst.is_null() {
        return Err(format!(
            "earlyReturnAllowed = true refused: {:?}",
            allowed.log()
        ));
    }
    let plain = Cs::new(&api, f, false, false);
    if plain.inst.is_null() {
        return Err(format!("plain instantiation failed: {:?}", plain.log()));
    }
    let t0 = f.info.default_experiment.start;
    let h = f.test.step;
    for c in [&allowed, &plain] {
        if c.init(t0) != OK {
            return Err(format!("init: {:?}", c.log()));
        }
    }
    let reals: Vec<u32> = (0..f.info.variables.len())
        .filter(|&i| f.info.variables[i].ty == VarType::Real)
        .map(|i| i as u32)
        .collect();
    let mut t = t0;
    for k in 0..50 {
        let (s, early, last) = allowed.step(t, h);
        if s != OK || early {
            return Err(format!(
                "step {k}: {s:?}, earlyReturn = {early}: {:?}",
                allowed.log()
            ));
        }
        if last != t + h {
            return Err(format!(
                "step {k}: lastSuccessfulTime {last}, expected {}",
                t + h
            ));
        }
        let (s, _, _) = plain.step(t, h);
        if s != OK {
            return Err(format!("plain step {k}: {:?}", plain.log()));
        }
        t += h;
        let (a, b) = (allowed.reals(&reals), plain.reals(&reals));
        if a.iter().zip(&b).any(|(x, y)| x.to_bits() != y.to_bits()) {
            return Err(format!("step {k}: results differ: {a:?} vs {b:?}"));
        }
    }
    Ok(())
});

per_fmu!(event_mode_used_is_refused, |f| {
    if !f.info.co_simulation {
        return Ok(());
    }
    let api = Api3::load(f)?;
    for early in [false, true] {
        let c = Cs::new(&api, f, true, early);
        if !c.inst.is_null() {
            return Err(format!(
                "eventModeUsed = true accepted (earlyReturnAllowed = {early})"
            ));
        }
        let log = c.log();
        if !log.iter().any(|l| {
            l.status == fmi3Status::fmi3Error
                && l.message.contains("fmi3InstantiateCoSimulation")
                && l.message.contains("eventModeUsed")
                && l.message.contains("hasEventMode")
        }) {
            return Err(format!("no message naming eventModeUsed: {log:?}"));
        }
    }
    Ok(())
});
