//! Running the calls of a case against an FMU library, with the oracles checked after every
//! call. Arrays are exact-size and followed by an inaccessible page.

use crate::api::{
    self, accepted, status_name, Api, Callbacks, Component, EventInfo, Guarded, Status,
};
use crate::case::{
    num, Arrays, Call, Cb, Guid, Name, Resource, StatusFn, Tamper, TimeArg, VecKind,
};
use crate::fmu::Fmu;
use crate::md::{Causality, VarType, Variability};
use std::ffi::{c_char, c_int, CStr, CString};
use std::ptr::{null, null_mut};

/// A broken rule: which oracle and what happened.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    pub oracle: String,
    pub detail: String,
}

fn fail<T>(oracle: &str, detail: impl Into<String>) -> Result<T, Failure> {
    Err(Failure {
        oracle: oracle.into(),
        detail: detail.into(),
    })
}

/// What the fuzzer knows about the instance.
#[derive(Clone, Debug, Default)]
struct Track {
    time: f64,
    stop: Option<f64>,
    event_mode: bool,
    next_event: Option<f64>,
}

struct Slot {
    state: api::State,
    track: Track,
    /// Why the FMU must refuse this (tampered) state.
    must_refuse: Option<String>,
}

/// How far past a defined stop time a step may end (rounding of the sum of the steps).
fn stop_slack(stop: f64) -> f64 {
    1e-6 * stop.abs().max(1.0)
}

/// Payload layout of the documented state format: header, postcard-encoded Core whose first
/// fields are the state-machine state (one varint byte), the time (f64) and the values
/// (varint count, then one f64 per variable, index = value reference).
struct Layout {
    head: usize,
    payload: usize,
}

fn layout(b: &[u8]) -> Result<Layout, String> {
    if b.len() < 12 {
        return Err(format!(
            "serialized state of {} bytes is shorter than the header",
            b.len()
        ));
    }
    let g = u16::from_le_bytes([b[10], b[11]]) as usize;
    let head = 12 + g + 8;
    if b.len() < head + 4 {
        return Err("serialized state shorter than its header".into());
    }
    let mut p = [0u8; 8];
    p.copy_from_slice(&b[12 + g..head]);
    let p = u64::from_le_bytes(p) as usize;
    if head.checked_add(p).and_then(|x| x.checked_add(4)) != Some(b.len()) {
        return Err("payload length field does not match the size".into());
    }
    Ok(Layout { head, payload: p })
}

fn varint(b: &[u8]) -> Option<(u64, usize)> {
    let mut v = 0u64;
    for (i, x) in b.iter().enumerate().take(10) {
        v |= u64::from(x & 0x7f) << (7 * i);
        if x & 0x80 == 0 {
            return Some((v, i + 1));
        }
    }
    None
}

fn fix(b: &mut Vec<u8>, l: &Layout, new_payload: usize) {
    let g = u16::from_le_bytes([b[10], b[11]]) as usize;
    b[12 + g..l.head].copy_from_slice(&(new_payload as u64).to_le_bytes());
    let n = b.len();
    b.truncate(n - 4);
    let crc = crc32fast::hash(b);
    b.extend_from_slice(&crc.to_le_bytes());
}

pub struct Exec<'a> {
    fmu: &'a Fmu,
    api: &'a Api,
    comp: Component,
    cs: bool,
    /// Boxed so that each keeps its address while an instance holds a pointer to it.
    #[allow(clippy::vec_box)]
    callbacks: Vec<Box<Callbacks>>,
    slots: Vec<Slot>,
    bufs: Vec<(Vec<u8>, Track)>,
    track: Track,
    in_init: bool,
    init_read: Option<Vec<f64>>,
    after_exit: Option<Vec<f64>>,
    /// The component is NULL for the current call (misuse).
    null_comp: bool,
    /// The importer switched log categories off (fmi2SetDebugLogging(fmi2False, ...)), so an
    /// fmi2Error need not come with a message.
    quiet: bool,
    /// The first call that returned fmi2Error, while the instance is still in the Error state.
    error_after: Option<String>,
    /// Lines describing what each FMI call returned (repro mode).
    pub trace: Option<Vec<String>>,
}

impl<'a> Exec<'a> {
    pub fn new(fmu: &'a Fmu, trace: bool) -> Exec<'a> {
        let api: &Api = fmu
            .cs
            .as_deref()
            .or(fmu.me.as_deref())
            .expect("an FMU has an interface");
        Exec {
            fmu,
            api,
            comp: null_mut(),
            cs: fmu.cs.is_some(),
            callbacks: Vec::new(),
            slots: (0..3)
                .map(|_| Slot {
                    state: null_mut(),
                    track: Track::default(),
                    must_refuse: None,
                })
                .collect(),
            bufs: (0..3).map(|_| (Vec::new(), Track::default())).collect(),
            track: Track::default(),
            in_init: false,
            init_read: None,
            after_exit: None,
            null_comp: false,
            quiet: false,
            error_after: None,
            trace: trace.then(Vec::new),
        }
    }

    fn note(&mut self, s: impl FnOnce() -> String) {
        if let Some(t) = self.trace.as_mut() {
            t.push(s());
        }
    }

    fn comp(&self) -> Component {
        if self.null_comp {
            null_mut()
        } else {
            self.comp
        }
    }

    /// One FMI call with the checks every call gets: a valid fmi2Status, no fmi2Fatal (the
    /// FMU's last resort for internal errors), fmi2Error only with a log message.
    fn call(
        &mut self,
        f: &str,
        pending_ok: bool,
        g: impl FnOnce(&Api, Component) -> Status,
    ) -> Result<Status, Failure> {
        let before = api::logged();
        let s = g(self.api, self.comp());
        self.note(|| format!("    {f} -> {}", status_name(s)));
        let valid = (api::OK..=api::FATAL).contains(&s) || (pending_ok && s == api::PENDING);
        if !valid {
            return fail(
                "status-value",
                format!("{f} returned {s}, not an fmi2Status"),
            );
        }
        if s == api::FATAL {
            return fail(
                "fatal",
                format!(
                    "{f} returned fmi2Fatal: {}",
                    api::last_messages().join(" | ")
                ),
            );
        }
        if s == api::ERROR && !self.null_comp && self.error_after.is_none() {
            self.error_after = Some(f.to_string());
        }
        if self.null_comp {
            if accepted(s) {
                return fail(
                    "null-component-accepted",
                    format!("{f}(NULL, ...) returned {}", status_name(s)),
                );
            }
        } else if s == api::ERROR && api::logged() == before && !self.quiet {
            return fail(
                "error-without-log",
                format!("{f} returned fmi2Error without a log message"),
            );
        }
        Ok(s)
    }

    fn finite(
        &self,
        f: &str,
        s: Status,
        vals: &[f64],
        names: impl Fn(usize) -> String,
    ) -> Result<(), Failure> {
        if !accepted(s) {
            return Ok(());
        }
        if let Some((i, v)) = vals.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return fail(
                "nonfinite-ok",
                format!(
                    "{f} returned {} with {} = {}{}",
                    status_name(s),
                    names(i),
                    num(*v),
                    self.error_after.as_ref().map_or(String::new(), |e| format!(
                        " (in the Error state since {e} returned fmi2Error)"
                    ))
                ),
            );
        }
        Ok(())
    }

    fn time(&self, t: &TimeArg) -> f64 {
        match t {
            TimeArg::Current => self.track.time,
            TimeArg::Abs(x) => *x,
            TimeArg::Plus(d) => self.track.time + d,
        }
    }

    fn free_states(&mut self) -> Result<(), Failure> {
        for i in 0..self.slots.len() {
            if !self.slots[i].state.is_null() {
                let mut p = self.slots[i].state;
                self.call("fmi2FreeFMUstate", false, |a, c| {
                    // SAFETY: p is a state this instance returned and that was not freed yet.
                    unsafe { (a.fmi2FreeFMUstate)(c, &mut p) }
                })?;
                self.slots[i].state = null_mut();
            }
        }
        Ok(())
    }

    fn free_instance(&mut self) -> Result<(), Failure> {
        if self.comp.is_null() {
            return Ok(());
        }
        self.free_states()?;
        let c = self.comp;
        // SAFETY: c was returned by fmi2Instantiate of this library and is freed once.
        unsafe { (self.api.fmi2FreeInstance)(c) };
        self.note(|| "    fmi2FreeInstance".into());
        self.comp = null_mut();
        Ok(())
    }

    /// Free everything the case left (states, instance).
    pub fn finish(&mut self) -> Result<(), Failure> {
        self.null_comp = false;
        self.free_instance()
    }

    /// Run one call of a case.
    pub fn run(&mut self, call: &Call) -> Result<(), Failure> {
        match call {
            Call::Get { .. } => {}
            Call::ExitInit => self.after_exit = None,
            _ => {
                self.init_read = None;
                self.after_exit = None;
            }
        }
        let needs_instance = !matches!(
            call,
            Call::Instantiate { .. } | Call::NullComponent(_) | Call::TypesPlatformVersion
        );
        if needs_instance && self.comp.is_null() && !self.null_comp {
            self.note(|| "    (skipped: no instance)".into());
            return Ok(());
        }
        let fmu: &'a Fmu = self.fmu;
        let md = &fmu.md;
        match call {
            Call::Instantiate {
                ty,
                name,
                guid,
                resource,
                callbacks,
                logging,
            } => {
                if self.null_comp {
                    // fmi2Instantiate takes no component: the NULL variant is fmi2FreeInstance(NULL).
                    // SAFETY: FMI 2.0 makes fmi2FreeInstance(NULL) a no-op.
                    unsafe { (self.api.fmi2FreeInstance)(null_mut()) };
                    return Ok(());
                }
                self.free_instance()?;
                let api: &'a Api = match ty {
                    0 => self.fmu.me.as_deref().unwrap_or(self.api),
                    _ => self.fmu.cs.as_deref().unwrap_or(self.api),
                };
                self.api = api;
                let name_c = match name {
                    Name::Good => Some(c"fuzz".to_owned()),
                    Name::Null => None,
                    Name::Empty => Some(CString::default()),
                    Name::Blank(b) => CString::new(*b).ok(),
                };
                let guid_c = match guid {
                    Guid::Good => CString::new(md.guid.clone()).ok(),
                    Guid::Null => None,
                    Guid::Wrong => Some(c"{00000000-0000-0000-0000-000000000000}".to_owned()),
                };
                let res_c = match resource {
                    Resource::Good => Some(self.fmu.resources.clone()),
                    Resource::Null => None,
                    Resource::Text(t) => CString::new(*t).ok(),
                };
                let cb = Box::new(api::callbacks(*callbacks != Cb::NoLogger));
                let cb_ptr: *const Callbacks = if *callbacks == Cb::Null { null() } else { &*cb };
                self.callbacks.push(cb);
                let p = |c: &Option<CString>| c.as_ref().map_or(null(), |c| c.as_ptr());
                let supported = match ty {
                    0 => md.me.is_some(),
                    1 => md.cs.is_some(),
                    _ => false,
                };
                let must_refuse = match (name, guid, callbacks) {
                    (Name::Blank(b), _, _) => {
                        Some(("blank-name-accepted", format!("instance name {b:?}")))
                    }
                    (Name::Null | Name::Empty, _, _) => Some((
                        "bad-instantiate-accepted",
                        "NULL or empty instance name".to_string(),
                    )),
                    (_, Guid::Null | Guid::Wrong, _) => {
                        Some(("bad-instantiate-accepted", "NULL or wrong GUID".to_string()))
                    }
                    (_, _, Cb::Null | Cb::NoLogger) => Some((
                        "bad-instantiate-accepted",
                        "NULL callbacks or logger".to_string(),
                    )),
                    _ if !supported => Some((
                        "bad-instantiate-accepted",
                        format!("fmuType {ty}, which the FMU does not declare"),
                    )),
                    _ => None,
                };
                // SAFETY: every pointer is NULL or a NUL-terminated string / callbacks struct that
                // lives as long as this Exec (the callbacks box is kept in self.callbacks).
                let c = unsafe {
                    (api.fmi2Instantiate)(
                        p(&name_c),
                        *ty as c_int,
                        p(&guid_c),
                        p(&res_c),
                        cb_ptr,
                        0,
                        c_int::from(*logging),
                    )
                };
                self.note(|| {
                    format!(
                        "    fmi2Instantiate -> {}",
                        if c.is_null() { "NULL" } else { "instance" }
                    )
                });
                self.track = Track::default();
                self.quiet = false;
                self.error_after = None;
                self.in_init = false;
                self.cs = *ty == 1;
                if !c.is_null() {
                    self.comp = c;
                    if let Some((oracle, what)) = must_refuse {
                        return fail(oracle, format!("fmi2Instantiate accepted {what}"));
                    }
                }
                Ok(())
            }
            Call::FreeInstance => {
                if self.null_comp {
                    // SAFETY: FMI 2.0 makes fmi2FreeInstance(NULL) a no-op.
                    unsafe { (self.api.fmi2FreeInstance)(null_mut()) };
                    return Ok(());
                }
                self.free_instance()
            }
            Call::SetDebugLogging { on, cats, n } => {
                let owned: Vec<CString> = cats
                    .iter()
                    .flatten()
                    .filter_map(|c| CString::new(c.as_str()).ok())
                    .collect();
                let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
                let (p, n) = match cats {
                    Some(_) => (ptrs.as_ptr(), ptrs.len()),
                    None => (null(), *n),
                };
                let s = self.call("fmi2SetDebugLogging", false, |a, c| {
                    // SAFETY: p is NULL or points to n valid C strings.
                    unsafe { (a.fmi2SetDebugLogging)(c, c_int::from(*on), n, p) }
                })?;
                if accepted(s) && !self.null_comp {
                    if !*on {
                        self.quiet = true;
                    } else if n == 0
                        || owned
                            .iter()
                            .any(|c| matches!(c.to_bytes(), b"logAll" | b"logStatusError"))
                    {
                        self.quiet = false;
                    }
                }
                Ok(())
            }
            Call::SetupExperiment { tol, start, stop } => {
                let s = self.call("fmi2SetupExperiment", false, |a, c| {
                    // SAFETY: plain values.
                    unsafe {
                        (a.fmi2SetupExperiment)(
                            c,
                            c_int::from(tol.is_some()),
                            tol.unwrap_or(0.0),
                            *start,
                            c_int::from(stop.is_some()),
                            stop.unwrap_or(0.0),
                        )
                    }
                })?;
                let bad = !start.is_finite()
                    || stop.is_some_and(|x| !x.is_finite())
                    || tol.is_some_and(|x| !x.is_finite());
                if accepted(s) && !self.null_comp {
                    if bad {
                        return fail(
                            "nonfinite-time-accepted",
                            format!(
                                "fmi2SetupExperiment returned {} for a non-finite argument",
                                status_name(s)
                            ),
                        );
                    }
                    self.track.time = *start;
                    self.track.stop = *stop;
                }
                Ok(())
            }
            Call::EnterInit => {
                let s = self.call("fmi2EnterInitializationMode", false, |a, c| {
                    // SAFETY: the component pointer is the instance or NULL.
                    unsafe { (a.fmi2EnterInitializationMode)(c) }
                })?;
                if accepted(s) && !self.null_comp {
                    self.in_init = true;
                }
                Ok(())
            }
            Call::ExitInit => {
                let s = self.call("fmi2ExitInitializationMode", false, |a, c| {
                    // SAFETY: the component pointer is the instance or NULL.
                    unsafe { (a.fmi2ExitInitializationMode)(c) }
                })?;
                if accepted(s) && !self.null_comp {
                    self.in_init = false;
                    self.after_exit = self.init_read.take();
                    self.track.event_mode = !self.cs;
                }
                Ok(())
            }
            Call::Terminate => {
                self.call("fmi2Terminate", false, |a, c| {
                    // SAFETY: the component pointer is the instance or NULL.
                    unsafe { (a.fmi2Terminate)(c) }
                })?;
                Ok(())
            }
            Call::Reset => {
                let s = self.call("fmi2Reset", false, |a, c| {
                    // SAFETY: the component pointer is the instance or NULL.
                    unsafe { (a.fmi2Reset)(c) }
                })?;
                if accepted(s) && !self.null_comp {
                    self.track = Track::default();
                    self.in_init = false;
                    self.error_after = None;
                }
                Ok(())
            }
            Call::Get { ty, vrs, arrays } => self.get(*ty, vrs, *arrays),
            Call::Set {
                ty,
                vrs,
                vals,
                arrays,
            } => self.set(*ty, vrs, vals, *arrays),
            Call::SetString { vrs, null_strings } => {
                let v = Guarded::new(vrs);
                let text = c"fuzz";
                let strs: Vec<*const c_char> = vrs
                    .iter()
                    .map(|_| if *null_strings { null() } else { text.as_ptr() })
                    .collect();
                let strs = Guarded::new(&strs);
                self.call("fmi2SetString", false, |a, c| {
                    // SAFETY: both arrays hold exactly vrs.len() elements.
                    unsafe { (a.fmi2SetString)(c, v.ptr(), vrs.len(), strs.ptr()) }
                })?;
                Ok(())
            }
            Call::GetState { slot, null_out } => {
                if *null_out {
                    self.call("fmi2GetFMUstate", false, |a, c| {
                        // SAFETY: a NULL output pointer is what is being tested; the FMU must refuse it.
                        unsafe { (a.fmi2GetFMUstate)(c, null_mut()) }
                    })?;
                    return Ok(());
                }
                let mut p = self.slots[*slot].state;
                let s = self.call("fmi2GetFMUstate", false, |a, c| {
                    // SAFETY: p is NULL or a state of this instance not modified since it was returned.
                    unsafe { (a.fmi2GetFMUstate)(c, &mut p) }
                })?;
                if !self.null_comp {
                    self.slots[*slot].state = p;
                    if accepted(s) {
                        self.slots[*slot].track = self.track.clone();
                        self.slots[*slot].must_refuse = None;
                    }
                }
                Ok(())
            }
            Call::SetState { slot } => {
                let p = self.slots[*slot].state;
                let s = self.call("fmi2SetFMUstate", false, |a, c| {
                    // SAFETY: p is NULL or a state this instance returned.
                    unsafe { (a.fmi2SetFMUstate)(c, p) }
                })?;
                if accepted(s) && !self.null_comp {
                    if let Some(why) = self.slots[*slot].must_refuse.clone() {
                        return fail(
                            "tampered-state-accepted",
                            format!(
                                "fmi2SetFMUstate returned {} for a state with {why}",
                                status_name(s)
                            ),
                        );
                    }
                    self.track = self.slots[*slot].track.clone();
                    self.in_init = false;
                    self.error_after = None;
                }
                Ok(())
            }
            Call::FreeState { slot } => {
                let mut p = self.slots[*slot].state;
                self.call("fmi2FreeFMUstate", false, |a, c| {
                    // SAFETY: p is NULL or a state this instance returned and did not free.
                    unsafe { (a.fmi2FreeFMUstate)(c, &mut p) }
                })?;
                if !self.null_comp {
                    self.slots[*slot].state = p;
                }
                Ok(())
            }
            Call::SerializedSize { slot, null_out } => {
                let p = self.slots[*slot].state;
                let mut n = 0usize;
                let out: *mut usize = if *null_out { null_mut() } else { &mut n };
                self.call("fmi2SerializedFMUstateSize", false, |a, c| {
                    // SAFETY: p is NULL or a state of this instance; out is NULL or valid.
                    unsafe { (a.fmi2SerializedFMUstateSize)(c, p, out) }
                })?;
                Ok(())
            }
            Call::Serialize { slot, buf, short } => {
                let p = self.slots[*slot].state;
                let mut n = 0usize;
                let s = self.call("fmi2SerializedFMUstateSize", false, |a, c| {
                    // SAFETY: p is NULL or a state of this instance; &mut n is valid.
                    unsafe { (a.fmi2SerializedFMUstateSize)(c, p, &mut n) }
                })?;
                if !accepted(s) {
                    return Ok(());
                }
                if n > 1 << 30 {
                    return fail(
                        "state-size",
                        format!("fmi2SerializedFMUstateSize says {n} bytes"),
                    );
                }
                let len = n.saturating_sub(*short);
                let mut b = Guarded::new(&vec![0 as c_char; len]);
                let s = self.call("fmi2SerializeFMUstate", false, |a, c| {
                    // SAFETY: the buffer holds exactly len bytes.
                    unsafe { (a.fmi2SerializeFMUstate)(c, p, b.mut_ptr(), len) }
                })?;
                if accepted(s) && *short == 0 && !self.null_comp {
                    let bytes: Vec<u8> = b.to_vec().into_iter().map(|x| x as u8).collect();
                    self.bufs[*buf] = (bytes, self.slots[*slot].track.clone());
                }
                Ok(())
            }
            Call::Deserialize {
                buf,
                slot,
                tamper,
                null_bytes,
            } => {
                let (mut bytes, track) = self.bufs[*buf].clone();
                let mut must_refuse = None;
                if let Some(t) = tamper {
                    if bytes.is_empty() {
                        self.note(|| "    (no serialized state to tamper with)".into());
                        return Ok(());
                    }
                    must_refuse = self.tamper(&mut bytes, t)?;
                }
                let b = Guarded::new(&bytes.iter().map(|x| *x as c_char).collect::<Vec<_>>());
                let (ptr, n) = if *null_bytes {
                    (null(), bytes.len().max(16))
                } else {
                    (b.ptr(), bytes.len())
                };
                let mut p = self.slots[*slot].state;
                let s = self.call("fmi2DeSerializeFMUstate", false, |a, c| {
                    // SAFETY: ptr is NULL or holds exactly n bytes; p is NULL or a state of this
                    // instance.
                    unsafe { (a.fmi2DeSerializeFMUstate)(c, ptr, n, &mut p) }
                })?;
                if !self.null_comp {
                    self.slots[*slot].state = p;
                    if accepted(s) {
                        self.slots[*slot].track = track;
                        self.slots[*slot].must_refuse = must_refuse;
                        if tamper.is_some() {
                            self.slots[*slot].track.stop = None;
                        }
                    }
                }
                Ok(())
            }
            Call::DirDeriv {
                unknowns,
                knowns,
                arrays,
            } => {
                let u = Guarded::new(unknowns);
                let k = Guarded::new(knowns);
                let dv = Guarded::new(&vec![1.0; knowns.len()]);
                let mut out = Guarded::new(&vec![0.0; unknowns.len()]);
                let (up, dvp) = match arrays {
                    Arrays::NullVr => (null(), dv.ptr()),
                    Arrays::NullValues => (u.ptr(), null()),
                    _ => (u.ptr(), dv.ptr()),
                };
                let s = self.call("fmi2GetDirectionalDerivative", false, |a, c| {
                    // SAFETY: every array is NULL or exactly as long as the count passed with it.
                    unsafe {
                        (a.fmi2GetDirectionalDerivative)(
                            c,
                            up,
                            unknowns.len(),
                            k.ptr(),
                            knowns.len(),
                            dvp,
                            out.mut_ptr(),
                        )
                    }
                })?;
                let vals = out.to_vec();
                self.finite("fmi2GetDirectionalDerivative", s, &vals, |i| {
                    format!("d{}", md.name(unknowns[i]))
                })
            }
            Call::EnterEventMode => {
                let s = self.call("fmi2EnterEventMode", false, |a, c| {
                    // SAFETY: the component pointer is the instance or NULL.
                    unsafe { (a.fmi2EnterEventMode)(c) }
                })?;
                if accepted(s) && !self.null_comp {
                    self.track.event_mode = true;
                }
                Ok(())
            }
            Call::NewDiscreteStates { null } => {
                let mut info = EventInfo::default();
                let p: *mut EventInfo = if *null { null_mut() } else { &mut info };
                let s = self.call("fmi2NewDiscreteStates", false, |a, c| {
                    // SAFETY: p is NULL or a valid fmi2EventInfo.
                    unsafe { (a.fmi2NewDiscreteStates)(c, p) }
                })?;
                if accepted(s) && !*null && !self.null_comp {
                    self.track.next_event =
                        (info.next_event_time_defined != 0).then_some(info.next_event_time);
                }
                Ok(())
            }
            Call::EnterCT => {
                let s = self.call("fmi2EnterContinuousTimeMode", false, |a, c| {
                    // SAFETY: the component pointer is the instance or NULL.
                    unsafe { (a.fmi2EnterContinuousTimeMode)(c) }
                })?;
                if accepted(s) && !self.null_comp {
                    self.track.event_mode = false;
                }
                Ok(())
            }
            Call::CompletedIntegratorStep { null_out } => {
                let (mut e, mut t) = (0, 0);
                let (ep, tp): (*mut c_int, *mut c_int) = if *null_out {
                    (null_mut(), null_mut())
                } else {
                    (&mut e, &mut t)
                };
                self.call("fmi2CompletedIntegratorStep", false, |a, c| {
                    // SAFETY: ep/tp are NULL or valid.
                    unsafe { (a.fmi2CompletedIntegratorStep)(c, 1, ep, tp) }
                })?;
                Ok(())
            }
            Call::SetTime(t) => {
                let t = self.time(t);
                self.set_time(t).map(|_| ())
            }
            Call::SetStates { n, val } => {
                let nx = md.states();
                let n = n.unwrap_or(nx);
                let vals = match val {
                    Some(v) => vec![*v; n],
                    None => {
                        let (s, x) = self.get_vec(VecKind::States, nx)?;
                        if !accepted(s) {
                            return Ok(());
                        }
                        let mut x = x;
                        x.resize(n, 0.0);
                        x
                    }
                };
                self.set_states(&vals).map(|_| ())
            }
            Call::GetVec { kind, n, null } => {
                let n = n.unwrap_or(match kind {
                    VecKind::EventIndicators => md.event_indicators,
                    _ => md.states(),
                });
                if *null {
                    self.call("fmi2Get(vector)", false, |a, c| {
                        // SAFETY: a NULL array is what is being tested; the FMU must not touch it.
                        unsafe {
                            match kind {
                                VecKind::Derivatives => (a.fmi2GetDerivatives)(c, null_mut(), n),
                                VecKind::EventIndicators => {
                                    (a.fmi2GetEventIndicators)(c, null_mut(), n)
                                }
                                VecKind::States => (a.fmi2GetContinuousStates)(c, null_mut(), n),
                                VecKind::Nominals => {
                                    (a.fmi2GetNominalsOfContinuousStates)(c, null_mut(), n)
                                }
                            }
                        }
                    })?;
                    return Ok(());
                }
                self.get_vec(*kind, n).map(|_| ())
            }
            Call::MeStep { h } => self.me_step(*h),
            Call::EventIteration => self.event_iteration(),
            Call::DoStep { t, h, no_prior } => {
                let t = self.time(t);
                let s = self.call("fmi2DoStep", true, |a, c| {
                    // SAFETY: plain values.
                    unsafe { (a.fmi2DoStep)(c, t, *h, *no_prior) }
                })?;
                if !accepted(s) || self.null_comp {
                    return Ok(());
                }
                if !t.is_finite() || !h.is_finite() {
                    return fail(
                        "nonfinite-time-accepted",
                        format!(
                            "fmi2DoStep(t={}, h={}) returned {}",
                            num(t),
                            num(*h),
                            status_name(s)
                        ),
                    );
                }
                if let Some(stop) = self.track.stop {
                    if t + h > stop + stop_slack(stop) {
                        return fail(
                            "stop-time",
                            format!(
                                "fmi2DoStep(t={}, h={}) returned {} past stopTime = {}",
                                num(t),
                                num(*h),
                                status_name(s),
                                num(stop)
                            ),
                        );
                    }
                }
                self.track.time = t + h;
                Ok(())
            }
            Call::CancelStep => {
                self.call("fmi2CancelStep", false, |a, c| {
                    // SAFETY: the component pointer is the instance or NULL.
                    unsafe { (a.fmi2CancelStep)(c) }
                })?;
                Ok(())
            }
            Call::GetStatus {
                which,
                kind,
                null_out,
            } => {
                let k = *kind as c_int;
                let nul = *null_out;
                match which {
                    StatusFn::Status => {
                        let mut v: Status = 0;
                        let p: *mut Status = if nul { null_mut() } else { &mut v };
                        let s = self.call("fmi2GetStatus", false, |a, c| {
                            // SAFETY: p is NULL or valid.
                            unsafe { (a.fmi2GetStatus)(c, k, p) }
                        })?;
                        if accepted(s) && !nul && !(api::OK..=api::PENDING).contains(&v) {
                            return fail(
                                "status-value",
                                format!("fmi2GetStatus reported status {v}"),
                            );
                        }
                    }
                    StatusFn::Real => {
                        let mut v = 0.0;
                        let p: *mut f64 = if nul { null_mut() } else { &mut v };
                        let s = self.call("fmi2GetRealStatus", false, |a, c| {
                            // SAFETY: p is NULL or valid.
                            unsafe { (a.fmi2GetRealStatus)(c, k, p) }
                        })?;
                        if !nul {
                            self.finite("fmi2GetRealStatus", s, &[v], |_| "value".into())?;
                        }
                    }
                    StatusFn::Integer | StatusFn::Boolean => {
                        let mut v = 0;
                        let p: *mut c_int = if nul { null_mut() } else { &mut v };
                        self.call("fmi2Get{Integer,Boolean}Status", false, |a, c| {
                            // SAFETY: p is NULL or valid.
                            unsafe {
                                if *which == StatusFn::Integer {
                                    (a.fmi2GetIntegerStatus)(c, k, p)
                                } else {
                                    (a.fmi2GetBooleanStatus)(c, k, p)
                                }
                            }
                        })?;
                    }
                    StatusFn::String => {
                        let mut v: *const c_char = null();
                        let p: *mut *const c_char = if nul { null_mut() } else { &mut v };
                        self.call("fmi2GetStringStatus", false, |a, c| {
                            // SAFETY: p is NULL or valid.
                            unsafe { (a.fmi2GetStringStatus)(c, k, p) }
                        })?;
                    }
                }
                Ok(())
            }
            Call::SetInputDerivatives { vrs, order } => {
                let v = Guarded::new(vrs);
                let o = Guarded::new(&vec![*order as c_int; vrs.len()]);
                let x = Guarded::new(&vec![0.0; vrs.len()]);
                self.call("fmi2SetRealInputDerivatives", false, |a, c| {
                    // SAFETY: the arrays hold exactly vrs.len() elements.
                    unsafe {
                        (a.fmi2SetRealInputDerivatives)(c, v.ptr(), vrs.len(), o.ptr(), x.ptr())
                    }
                })?;
                Ok(())
            }
            Call::GetOutputDerivatives { vrs, order } => {
                let v = Guarded::new(vrs);
                let o = Guarded::new(&vec![*order as c_int; vrs.len()]);
                let mut x = Guarded::new(&vec![0.0; vrs.len()]);
                let s = self.call("fmi2GetRealOutputDerivatives", false, |a, c| {
                    // SAFETY: the arrays hold exactly vrs.len() elements.
                    unsafe {
                        (a.fmi2GetRealOutputDerivatives)(
                            c,
                            v.ptr(),
                            vrs.len(),
                            o.ptr(),
                            x.mut_ptr(),
                        )
                    }
                })?;
                let vals = x.to_vec();
                self.finite("fmi2GetRealOutputDerivatives", s, &vals, |i| {
                    md.name(vrs[i])
                })
            }
            Call::TypesPlatformVersion => {
                // SAFETY: no arguments; the FMU returns static strings.
                let (tp, v) = unsafe {
                    (
                        (self.api.fmi2GetTypesPlatform)(),
                        (self.api.fmi2GetVersion)(),
                    )
                };
                let s = |p: *const c_char| {
                    if p.is_null() {
                        None
                    } else {
                        // SAFETY: a non-NULL result is a NUL-terminated static string.
                        Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
                    }
                };
                let (tp, v) = (s(tp), s(v));
                if tp.as_deref() != Some("default") || v.as_deref() != Some("2.0") {
                    return fail(
                        "version",
                        format!("fmi2GetTypesPlatform = {tp:?}, fmi2GetVersion = {v:?}"),
                    );
                }
                Ok(())
            }
            Call::NullComponent(inner) => {
                self.null_comp = true;
                let r = self.run(inner);
                self.null_comp = false;
                r
            }
        }
    }

    fn names(&self, vrs: &[u32]) -> impl Fn(usize) -> String + '_ {
        let md = &self.fmu.md;
        let vrs = vrs.to_vec();
        move |i| md.name(vrs[i])
    }

    fn get(&mut self, ty: VarType, vrs: &[u32], arrays: Arrays) -> Result<(), Failure> {
        let (vr_src, n): (Vec<u32>, usize) = match arrays {
            Arrays::Huge(n) => (vrs.iter().take(1).copied().collect(), n),
            _ => (vrs.to_vec(), vrs.len()),
        };
        let v = Guarded::new(&vr_src);
        let vp = if arrays == Arrays::NullVr {
            null()
        } else {
            v.ptr()
        };
        let null_vals = arrays == Arrays::NullValues;
        match ty {
            VarType::Real => {
                let mut out = Guarded::new(&vec![0.0f64; vr_src.len()]);
                let op = if null_vals { null_mut() } else { out.mut_ptr() };
                let s = self.call("fmi2GetReal", false, |a, c| {
                    // SAFETY: the arrays are NULL or exactly n long, except in the Huge case
                    // where they end at a guard page (a read past it is the crash we look for).
                    unsafe { (a.fmi2GetReal)(c, vp, n, op) }
                })?;
                if arrays != Arrays::Exact || self.null_comp {
                    return Ok(());
                }
                let vals = out.to_vec();
                self.finite("fmi2GetReal", s, &vals, self.names(vrs))?;
                if accepted(s) && vrs == self.fmu.md.real_outputs().as_slice() {
                    if self.in_init {
                        self.init_read = Some(vals.clone());
                    }
                    if let Some(before) = self.after_exit.take() {
                        if let Some(i) =
                            (0..vals.len()).find(|&i| before[i].to_bits() != vals[i].to_bits())
                        {
                            return fail(
                                "init-reads-differ",
                                format!(
                                    "output {} read {} in Initialization Mode, {} right after fmi2ExitInitializationMode",
                                    self.fmu.md.name(vrs[i]),
                                    num(before[i]),
                                    num(vals[i])
                                ),
                            );
                        }
                    }
                }
                Ok(())
            }
            VarType::String => {
                let mut out = Guarded::new(&vec![null::<c_char>(); vr_src.len()]);
                let op = if null_vals { null_mut() } else { out.mut_ptr() };
                self.call("fmi2GetString", false, |a, c| {
                    // SAFETY: as for fmi2GetReal.
                    unsafe { (a.fmi2GetString)(c, vp, n, op) }
                })?;
                Ok(())
            }
            _ => {
                let mut out = Guarded::new(&vec![0 as c_int; vr_src.len()]);
                let op = if null_vals { null_mut() } else { out.mut_ptr() };
                let bool_ = ty == VarType::Boolean;
                let s = self.call(
                    if bool_ {
                        "fmi2GetBoolean"
                    } else {
                        "fmi2GetInteger"
                    },
                    false,
                    |a, c| {
                        // SAFETY: as for fmi2GetReal.
                        unsafe {
                            if bool_ {
                                (a.fmi2GetBoolean)(c, vp, n, op)
                            } else {
                                (a.fmi2GetInteger)(c, vp, n, op)
                            }
                        }
                    },
                )?;
                if bool_ && accepted(s) && arrays == Arrays::Exact && !self.null_comp {
                    if let Some((i, b)) = out
                        .to_vec()
                        .iter()
                        .enumerate()
                        .find(|(_, b)| **b != 0 && **b != 1)
                    {
                        return fail(
                            "boolean-value",
                            format!(
                                "fmi2GetBoolean returned {b} for {}",
                                self.fmu.md.name(vrs[i])
                            ),
                        );
                    }
                }
                Ok(())
            }
        }
    }

    fn set(
        &mut self,
        ty: VarType,
        vrs: &[u32],
        vals: &[f64],
        arrays: Arrays,
    ) -> Result<(), Failure> {
        let (vr_src, val_src, n) = match arrays {
            Arrays::Huge(n) => (
                vrs[..1.min(vrs.len())].to_vec(),
                vals[..1.min(vals.len())].to_vec(),
                n,
            ),
            _ => (vrs.to_vec(), vals.to_vec(), vrs.len()),
        };
        let v = Guarded::new(&vr_src);
        let vp = if arrays == Arrays::NullVr {
            null()
        } else {
            v.ptr()
        };
        let null_vals = arrays == Arrays::NullValues;
        let s = match ty {
            VarType::Real => {
                let x = Guarded::new(&val_src);
                let xp = if null_vals { null() } else { x.ptr() };
                self.call("fmi2SetReal", false, |a, c| {
                    // SAFETY: the arrays are NULL or exactly n long, except in the Huge case
                    // where they end at a guard page.
                    unsafe { (a.fmi2SetReal)(c, vp, n, xp) }
                })?
            }
            _ => {
                let ints: Vec<c_int> = val_src.iter().map(|x| *x as c_int).collect();
                let x = Guarded::new(&ints);
                let xp = if null_vals { null() } else { x.ptr() };
                let bool_ = ty == VarType::Boolean;
                self.call(
                    if bool_ {
                        "fmi2SetBoolean"
                    } else {
                        "fmi2SetInteger"
                    },
                    false,
                    |a, c| {
                        // SAFETY: as for fmi2SetReal.
                        unsafe {
                            if bool_ {
                                (a.fmi2SetBoolean)(c, vp, n, xp)
                            } else {
                                (a.fmi2SetInteger)(c, vp, n, xp)
                            }
                        }
                    },
                )?
            }
        };
        if accepted(s) && arrays == Arrays::Exact && !self.null_comp {
            for (vr, x) in vrs.iter().zip(vals) {
                let Some(var) = self.fmu.md.by_vr(*vr) else {
                    return fail(
                        "bad-value-accepted",
                        format!(
                            "fmi2Set returned {} for unknown value reference {vr}",
                            status_name(s)
                        ),
                    );
                };
                let (lo, hi) = var.range();
                if !x.is_finite() || *x < lo || *x > hi {
                    return fail(
                        "bad-value-accepted",
                        format!(
                            "fmi2Set{:?} returned {} for {} = {} (declared range [{}, {}])",
                            ty,
                            status_name(s),
                            var.name,
                            num(*x),
                            num(lo),
                            num(hi)
                        ),
                    );
                }
            }
        }
        Ok(())
    }

    fn get_vec(&mut self, kind: VecKind, n: usize) -> Result<(Status, Vec<f64>), Failure> {
        let mut out = Guarded::new(&vec![0.0f64; n]);
        let f = match kind {
            VecKind::Derivatives => "fmi2GetDerivatives",
            VecKind::EventIndicators => "fmi2GetEventIndicators",
            VecKind::States => "fmi2GetContinuousStates",
            VecKind::Nominals => "fmi2GetNominalsOfContinuousStates",
        };
        let s = self.call(f, false, |a, c| {
            // SAFETY: the array holds exactly n elements.
            unsafe {
                match kind {
                    VecKind::Derivatives => (a.fmi2GetDerivatives)(c, out.mut_ptr(), n),
                    VecKind::EventIndicators => (a.fmi2GetEventIndicators)(c, out.mut_ptr(), n),
                    VecKind::States => (a.fmi2GetContinuousStates)(c, out.mut_ptr(), n),
                    VecKind::Nominals => (a.fmi2GetNominalsOfContinuousStates)(c, out.mut_ptr(), n),
                }
            }
        })?;
        let vals = out.to_vec();
        self.finite(f, s, &vals, |i| format!("element {i}"))?;
        Ok((s, vals))
    }

    fn set_time(&mut self, t: f64) -> Result<Status, Failure> {
        let s = self.call("fmi2SetTime", false, |a, c| {
            // SAFETY: plain values.
            unsafe { (a.fmi2SetTime)(c, t) }
        })?;
        if accepted(s) && !self.null_comp {
            if !t.is_finite() {
                return fail(
                    "nonfinite-time-accepted",
                    format!("fmi2SetTime({}) returned {}", num(t), status_name(s)),
                );
            }
            self.track.time = t;
        }
        Ok(s)
    }

    fn set_states(&mut self, x: &[f64]) -> Result<Status, Failure> {
        let g = Guarded::new(x);
        self.call("fmi2SetContinuousStates", false, |a, c| {
            // SAFETY: the array holds exactly x.len() elements.
            unsafe { (a.fmi2SetContinuousStates)(c, g.ptr(), x.len()) }
        })
    }

    fn me_step(&mut self, h: f64) -> Result<(), Failure> {
        let nx = self.fmu.md.states();
        let t0 = self.track.time;
        let (s, x) = self.get_vec(VecKind::States, nx)?;
        if !accepted(s) {
            return Ok(());
        }
        let (s, dx) = self.get_vec(VecKind::Derivatives, nx)?;
        if !accepted(s) {
            return Ok(());
        }
        let mut t1 = t0 + h;
        let mut event = false;
        if let Some(te) = self.track.next_event {
            if te <= t1 {
                t1 = te;
                event = true;
            }
        }
        if !accepted(self.set_time(t1)?) {
            return Ok(());
        }
        let dt = t1 - t0;
        let x1: Vec<f64> = x.iter().zip(&dx).map(|(x, d)| x + dt * d).collect();
        if nx > 0 && !accepted(self.set_states(&x1)?) {
            return Ok(());
        }
        let (mut enter, mut term) = (0, 0);
        let s = self.call("fmi2CompletedIntegratorStep", false, |a, c| {
            // SAFETY: both outputs are valid.
            unsafe { (a.fmi2CompletedIntegratorStep)(c, 1, &mut enter, &mut term) }
        })?;
        if accepted(s) && term == 0 && (event || enter != 0) {
            self.event_iteration()?;
        }
        Ok(())
    }

    fn event_iteration(&mut self) -> Result<(), Failure> {
        if !self.track.event_mode {
            let s = self.call("fmi2EnterEventMode", false, |a, c| {
                // SAFETY: the component pointer is the instance or NULL.
                unsafe { (a.fmi2EnterEventMode)(c) }
            })?;
            if !accepted(s) {
                return Ok(());
            }
            self.track.event_mode = true;
        }
        const MAX: usize = 1000;
        for i in 0.. {
            if i == MAX {
                return fail(
                    "event-iteration",
                    format!("fmi2NewDiscreteStates still asks for another iteration after {MAX}"),
                );
            }
            let mut info = EventInfo::default();
            let s = self.call("fmi2NewDiscreteStates", false, |a, c| {
                // SAFETY: info is a valid fmi2EventInfo.
                unsafe { (a.fmi2NewDiscreteStates)(c, &mut info) }
            })?;
            if !accepted(s) {
                return Ok(());
            }
            if info.next_event_time_defined != 0 {
                if !info.next_event_time.is_finite() {
                    return fail(
                        "nonfinite-ok",
                        format!(
                            "fmi2NewDiscreteStates returned nextEventTime = {}",
                            info.next_event_time
                        ),
                    );
                }
                self.track.next_event = Some(info.next_event_time);
            } else {
                self.track.next_event = None;
            }
            if info.terminate_simulation != 0 {
                return Ok(());
            }
            if info.new_discrete_states_needed == 0 {
                break;
            }
        }
        let s = self.call("fmi2EnterContinuousTimeMode", false, |a, c| {
            // SAFETY: the component pointer is the instance or NULL.
            unsafe { (a.fmi2EnterContinuousTimeMode)(c) }
        })?;
        if accepted(s) {
            self.track.event_mode = false;
        }
        Ok(())
    }

    /// Apply a tamper to serialized bytes and recompute the checksum; returns why the FMU must
    /// refuse the result, if it must.
    fn tamper(&mut self, b: &mut Vec<u8>, t: &Tamper) -> Result<Option<String>, Failure> {
        let fmu: &'a Fmu = self.fmu;
        let md = &fmu.md;
        let l = layout(b).or_else(|e| fail("payload-layout", e))?;
        let p0 = l.head;
        let np = l.payload;
        let layout_err = |what: &str| {
            fail(
                "payload-layout",
                format!("the state payload does not start as documented (state byte, time, {} values): {what}; update fuzz/src/exec.rs", md.variables.len()),
            )
        };
        let mut why = None;
        match t {
            Tamper::Time(x) => {
                if np < 9 || b[p0] >= 0x80 {
                    return layout_err("no one-byte state tag and time");
                }
                b[p0 + 1..p0 + 9].copy_from_slice(&x.to_le_bytes());
                if !x.is_finite() {
                    why = Some(format!("time = {}", num(*x)));
                }
            }
            Tamper::Value { vr, v } => {
                if np < 9 || b[p0] >= 0x80 {
                    return layout_err("no one-byte state tag and time");
                }
                let Some((count, k)) = varint(&b[p0 + 9..p0 + np]) else {
                    return layout_err("no value count");
                };
                if count as usize != md.variables.len() || 9 + k + 8 * md.variables.len() > np {
                    return layout_err(&format!("value count {count}"));
                }
                if *vr as usize >= md.variables.len() {
                    return layout_err(&format!("value reference {vr} is not an index"));
                }
                let off = p0 + 9 + k + 8 * *vr as usize;
                b[off..off + 8].copy_from_slice(&v.to_le_bytes());
                if let Some(var) = md.by_vr(*vr) {
                    let settable = var.causality == Causality::Input
                        || (var.causality == Causality::Parameter
                            && var.variability != Variability::Constant)
                        || matches!(var.initial(), "exact" | "approx")
                            && var.variability != Variability::Constant;
                    let (lo, hi) = var.range();
                    let bad_kind = match var.ty {
                        VarType::Boolean => *v != 0.0 && *v != 1.0,
                        VarType::Integer | VarType::Enumeration => v.fract() != 0.0,
                        _ => false,
                    };
                    if settable && (!v.is_finite() || *v < lo || *v > hi || bad_kind) {
                        why = Some(format!(
                            "{} = {} (fmi2Set would refuse it: declared range [{}, {}])",
                            var.name,
                            num(*v),
                            num(lo),
                            num(hi)
                        ));
                    }
                }
            }
            Tamper::StateTag(x) => {
                if np > 0 {
                    b[p0] = *x;
                }
            }
            Tamper::Flip(f) => {
                if np > 0 {
                    for (off, mask) in f {
                        b[p0 + off % np] ^= mask;
                    }
                }
            }
            Tamper::Truncate(k) => {
                let k = (*k).min(np);
                let tail = b.len() - 4;
                b.drain(p0 + k..tail);
                fix(b, &l, k);
                return Ok(None);
            }
            Tamper::Append(extra) => {
                let at = b.len() - 4;
                b.splice(at..at, extra.iter().copied());
                fix(b, &l, np + extra.len());
                return Ok(None);
            }
        }
        fix(b, &l, np);
        Ok(why)
    }
}
