//! Running the calls of a case against an FMU library of either FMI version, with the oracles
//! checked after every call. Arrays are exact-size and followed by an inaccessible page. The
//! calls both versions share go through [`Lib`]; FMI 3.0 folds fmi2SetupExperiment into
//! fmi3EnterInitializationMode, so there a SetupExperiment call only records its arguments.

use crate::abi::Lib;
use crate::api::{self, accepted, status_name, Callbacks, Component, EventInfo, Guarded, Status};
use crate::api3;
use crate::case::{
    num, Arrays, Call, Cb, Guid, Name, Resource, StatusFn, Tamper, TimeArg, VecKind, UNSUPPORTED,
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

/// How many of `md`'s variables a state's `count` values hold: the variables with value
/// references below `count`, which must be exactly `count` (value reference = index). A version
/// may add variables of its own above them (FMI 3.0's time and event indicators): those are not
/// stored. `None` when the values are not the declared variables in that order.
fn stored_values(md: &crate::md::ModelDescription, count: u64) -> Option<usize> {
    let below = md
        .variables
        .iter()
        .filter(|v| u64::from(v.vr) < count)
        .count();
    (below as u64 == count).then_some(below)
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
    api: &'a Lib,
    comp: Component,
    cs: bool,
    /// FMI 3.0: the arguments of the last SetupExperiment (tolerance, start, stop), given to
    /// fmi3EnterInitializationMode.
    setup: (Option<f64>, f64, Option<f64>),
    /// FMI 3.0 Co-Simulation: the instance was made with earlyReturnAllowed.
    early_return_allowed: bool,
    /// The last SetState of the instance was accepted (a round trip may follow).
    restored: bool,
    /// FMI 3.0: the instance was made without logMessage, so it logs nothing at all.
    silent: bool,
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
        let api: &Lib = fmu
            .cs
            .as_deref()
            .or(fmu.me.as_deref())
            .expect("an FMU has an interface");
        Exec {
            fmu,
            api,
            comp: null_mut(),
            cs: fmu.cs.is_some(),
            setup: (None, 0.0, None),
            early_return_allowed: false,
            restored: false,
            silent: false,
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

    /// The name of the FMI 2.0 function `f` in this FMU's version.
    fn fname(&self, f: &str) -> String {
        match f.strip_prefix("fmi2") {
            Some(rest) => self.fmu.md.func(rest),
            None => f.to_string(),
        }
    }

    fn fmi3(&self) -> bool {
        self.fmu.md.fmi3
    }

    /// One FMI call with the checks every call gets: a valid status, no Fatal (the FMU's last
    /// resort for internal errors), Error only with a log message. `f` is the FMI 2.0 name.
    fn call(
        &mut self,
        f: &str,
        pending_ok: bool,
        g: impl FnOnce(&Lib, Component) -> Status,
    ) -> Result<Status, Failure> {
        let f = &self.fname(f);
        let before = api::logged();
        let s = g(self.api, self.comp());
        self.note(|| format!("    {f} -> {}", status_name(s)));
        let valid = (api::OK..=api::FATAL).contains(&s)
            || (pending_ok && !self.fmi3() && s == api::PENDING);
        if !valid {
            return fail("status-value", format!("{f} returned {s}, not a status"));
        }
        if s == api::FATAL {
            return fail(
                "fatal",
                format!("{f} returned Fatal: {}", api::last_messages().join(" | ")),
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
                format!("{f} returned Error without a log message"),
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
                        " (in the Error state since {e} returned Error)"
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
                    unsafe { a.free_state(c, &mut p) }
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
        unsafe { self.api.free_instance(c) };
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
                event_mode,
                early_return,
            } => {
                if self.null_comp {
                    // Instantiation takes no component: the NULL variant is FreeInstance(NULL).
                    // SAFETY: both versions make FreeInstance(NULL) a no-op.
                    unsafe { self.api.free_instance(null_mut()) };
                    return Ok(());
                }
                self.free_instance()?;
                let api: &'a Lib = match ty {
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
                let fmi3 = self.fmi3();
                // FMI 3.0 allows logMessage = NULL (the FMU then logs nothing).
                let no_logger = !fmi3 && matches!(callbacks, Cb::Null | Cb::NoLogger);
                let no_event_mode = md.cs.as_ref().is_some_and(|i| !i.has_event_mode);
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
                    _ if no_logger => Some((
                        "bad-instantiate-accepted",
                        "NULL callbacks or logger".to_string(),
                    )),
                    _ if !supported => Some((
                        "bad-instantiate-accepted",
                        format!("interface {ty}, which the FMU does not declare"),
                    )),
                    _ if fmi3 && *ty == 1 && *event_mode && no_event_mode => Some((
                        "bad-instantiate-accepted",
                        "eventModeUsed, but the FMU declares hasEventMode=\"false\"".to_string(),
                    )),
                    _ => None,
                };
                let c = match api {
                    // SAFETY: every pointer is NULL or a NUL-terminated string / callbacks struct
                    // that lives as long as this Exec (the callbacks box is kept in
                    // self.callbacks).
                    Lib::V2(a) => unsafe {
                        (a.fmi2Instantiate)(
                            p(&name_c),
                            *ty as c_int,
                            p(&guid_c),
                            p(&res_c),
                            cb_ptr,
                            0,
                            c_int::from(*logging),
                        )
                    },
                    Lib::V3(a) => {
                        let log = (*callbacks == Cb::Good)
                            .then_some(api3::log_message as api3::LogMessage);
                        // SAFETY: every pointer is NULL or a NUL-terminated string that lives
                        // for the call; the logger is a function of this program; no
                        // intermediate variables, no other callbacks.
                        unsafe {
                            match ty {
                                0 => (a.fmi3InstantiateModelExchange)(
                                    p(&name_c),
                                    p(&guid_c),
                                    p(&res_c),
                                    false,
                                    *logging,
                                    null_mut(),
                                    log,
                                ),
                                1 => (a.fmi3InstantiateCoSimulation)(
                                    p(&name_c),
                                    p(&guid_c),
                                    p(&res_c),
                                    false,
                                    *logging,
                                    *event_mode,
                                    *early_return,
                                    null(),
                                    0,
                                    null_mut(),
                                    log,
                                    None,
                                ),
                                _ => (a.fmi3InstantiateScheduledExecution)(
                                    p(&name_c),
                                    p(&guid_c),
                                    p(&res_c),
                                    false,
                                    *logging,
                                    null_mut(),
                                    log,
                                    None,
                                    None,
                                    None,
                                ),
                            }
                        }
                    }
                };
                let f = self.fname("fmi2Instantiate");
                self.note(|| {
                    format!(
                        "    {f} -> {}",
                        if c.is_null() { "NULL" } else { "instance" }
                    )
                });
                self.track = Track::default();
                self.silent = fmi3 && *callbacks != Cb::Good;
                self.quiet = self.silent;
                self.setup = (None, 0.0, None);
                self.early_return_allowed = *early_return;
                self.restored = false;
                self.error_after = None;
                self.in_init = false;
                self.cs = *ty == 1;
                if !c.is_null() {
                    self.comp = c;
                    if let Some((oracle, what)) = must_refuse {
                        return fail(oracle, format!("{f} accepted {what}"));
                    }
                } else if must_refuse.is_none()
                    && matches!(resource, Resource::Good | Resource::Null)
                {
                    // Everything asked is legal (earlyReturnAllowed included: a permission).
                    return fail(
                        "instantiate-refused",
                        format!(
                            "{f} returned NULL for legal arguments: {}",
                            api::last_messages().join(" | ")
                        ),
                    );
                }
                Ok(())
            }
            Call::FreeInstance => {
                if self.null_comp {
                    // SAFETY: FMI 2.0 makes fmi2FreeInstance(NULL) a no-op.
                    unsafe { self.api.free_instance(null_mut()) };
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
                    unsafe { a.set_debug_logging(c, *on, n, p) }
                })?;
                if accepted(s) && !self.null_comp {
                    if !*on {
                        self.quiet = true;
                    } else if !self.silent
                        && (n == 0
                            || owned
                                .iter()
                                .any(|c| matches!(c.to_bytes(), b"logAll" | b"logStatusError")))
                    {
                        self.quiet = false;
                    }
                }
                Ok(())
            }
            Call::SetupExperiment { tol, start, stop } if self.fmi3() => {
                // FMI 3.0 passes these to fmi3EnterInitializationMode.
                if !self.null_comp {
                    self.setup = (*tol, *start, *stop);
                }
                self.note(|| "    (kept for fmi3EnterInitializationMode)".into());
                Ok(())
            }
            Call::SetupExperiment { tol, start, stop } => {
                let s = self.call("fmi2SetupExperiment", false, |a, c| {
                    let Lib::V2(a) = a else { return api::ERROR };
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
                let (tol, start, stop) = self.setup;
                let s = self.call("fmi2EnterInitializationMode", false, |a, c| match a {
                    // SAFETY: the component pointer is the instance or NULL.
                    Lib::V2(a) => unsafe { (a.fmi2EnterInitializationMode)(c) },
                    // SAFETY: as above, and plain values.
                    Lib::V3(a) => unsafe {
                        (a.fmi3EnterInitializationMode)(
                            c,
                            tol.is_some(),
                            tol.unwrap_or(0.0),
                            start,
                            stop.is_some(),
                            stop.unwrap_or(0.0),
                        )
                    },
                })?;
                if accepted(s) && !self.null_comp {
                    if self.fmi3() {
                        let bad = !start.is_finite()
                            || stop.is_some_and(|x| !x.is_finite())
                            || tol.is_some_and(|x| !x.is_finite());
                        if bad {
                            return fail(
                                "nonfinite-time-accepted",
                                format!(
                                    "fmi3EnterInitializationMode returned {} for a non-finite \
                                     start, stop or tolerance",
                                    status_name(s)
                                ),
                            );
                        }
                        self.track.time = start;
                        self.track.stop = stop;
                    }
                    self.in_init = true;
                }
                Ok(())
            }
            Call::ExitInit => {
                let s = self.call("fmi2ExitInitializationMode", false, |a, c| {
                    // SAFETY: the component pointer is the instance or NULL.
                    unsafe { a.exit_init(c) }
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
                    unsafe { a.terminate(c) }
                })?;
                Ok(())
            }
            Call::Reset => {
                let s = self.call("fmi2Reset", false, |a, c| {
                    // SAFETY: the component pointer is the instance or NULL.
                    unsafe { a.reset(c) }
                })?;
                if accepted(s) && !self.null_comp {
                    self.track = Track::default();
                    self.setup = (None, 0.0, None);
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
                let n = vrs.len();
                self.call("fmi2SetString", false, |a, c| match a {
                    // SAFETY: both arrays hold exactly n elements.
                    Lib::V2(a) => unsafe { (a.fmi2SetString)(c, v.ptr(), n, strs.ptr()) },
                    // SAFETY: as above.
                    Lib::V3(a) => unsafe { (a.fmi3SetString)(c, v.ptr(), n, strs.ptr(), n) },
                })?;
                Ok(())
            }
            Call::GetState { slot, null_out } => {
                if *null_out {
                    self.call("fmi2GetFMUstate", false, |a, c| {
                        // SAFETY: a NULL output pointer is what is being tested; the FMU must refuse it.
                        unsafe { a.get_state(c, null_mut()) }
                    })?;
                    return Ok(());
                }
                let mut p = self.slots[*slot].state;
                let s = self.call("fmi2GetFMUstate", false, |a, c| {
                    // SAFETY: p is NULL or a state of this instance not modified since it was returned.
                    unsafe { a.get_state(c, &mut p) }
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
                    unsafe { a.set_state(c, p) }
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
                if !self.null_comp {
                    self.restored = accepted(s);
                }
                Ok(())
            }
            Call::FreeState { slot } => {
                let mut p = self.slots[*slot].state;
                self.call("fmi2FreeFMUstate", false, |a, c| {
                    // SAFETY: p is NULL or a state this instance returned and did not free.
                    unsafe { a.free_state(c, &mut p) }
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
                    unsafe { a.serialized_size(c, p, out) }
                })?;
                Ok(())
            }
            Call::Serialize { slot, buf, short } => {
                let p = self.slots[*slot].state;
                let mut n = 0usize;
                let s = self.call("fmi2SerializedFMUstateSize", false, |a, c| {
                    // SAFETY: p is NULL or a state of this instance; &mut n is valid.
                    unsafe { a.serialized_size(c, p, &mut n) }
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
                    unsafe { a.serialize(c, p, b.mut_ptr().cast(), len) }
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
                    unsafe { a.deserialize(c, ptr.cast(), n, &mut p) }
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
                seed,
            } => self.derivative(false, unknowns, knowns, *arrays, *seed),
            Call::AdjDeriv {
                unknowns,
                knowns,
                arrays,
                seed,
            } => {
                if !self.fmi3() {
                    self.note(|| "    (FMI 2.0 has no adjoint derivatives)".into());
                    return Ok(());
                }
                self.derivative(true, unknowns, knowns, *arrays, *seed)
            }
            Call::Unsupported(k) => self.unsupported(*k),
            Call::RoundTrip => self.round_trip(),
            Call::EnterEventMode => {
                let s = self.call("fmi2EnterEventMode", false, |a, c| {
                    // SAFETY: the component pointer is the instance or NULL.
                    unsafe { a.enter_event_mode(c) }
                })?;
                if accepted(s) && !self.null_comp {
                    self.track.event_mode = true;
                }
                Ok(())
            }
            Call::NewDiscreteStates { null } => {
                let (s, info) = self.new_discrete_states(*null)?;
                if accepted(s) && !*null && !self.null_comp {
                    self.track.next_event =
                        (info.next_event_time_defined != 0).then_some(info.next_event_time);
                }
                Ok(())
            }
            Call::EnterCT => {
                let s = self.call("fmi2EnterContinuousTimeMode", false, |a, c| {
                    // SAFETY: the component pointer is the instance or NULL.
                    unsafe { a.enter_continuous_time_mode(c) }
                })?;
                if accepted(s) && !self.null_comp {
                    self.track.event_mode = false;
                }
                Ok(())
            }
            Call::CompletedIntegratorStep { null_out } => {
                self.completed_integrator_step(*null_out)?;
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
                                VecKind::Derivatives => a.get_derivatives(c, null_mut(), n),
                                VecKind::EventIndicators => {
                                    a.get_event_indicators(c, null_mut(), n)
                                }
                                VecKind::States => a.get_continuous_states(c, null_mut(), n),
                                VecKind::Nominals => a.get_nominals(c, null_mut(), n),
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
                // FMI 3.0's results: eventHandlingNeeded, terminateSimulation, earlyReturn (as
                // bytes) and lastSuccessfulTime.
                let mut flags = [0u8; 3];
                let mut last = f64::NAN;
                let s = self.call("fmi2DoStep", true, |a, c| match a {
                    // SAFETY: plain values.
                    Lib::V2(a) => unsafe { (a.fmi2DoStep)(c, t, *h, *no_prior) },
                    Lib::V3(a) => {
                        let b: *mut bool = flags.as_mut_ptr().cast();
                        // SAFETY: plain values, and pointers to three bytes (C bools) and an
                        // f64 of this frame.
                        unsafe {
                            (a.fmi3DoStep)(
                                c,
                                t,
                                *h,
                                *no_prior != 0,
                                b,
                                b.wrapping_add(1),
                                b.wrapping_add(2),
                                &mut last,
                            )
                        }
                    }
                })?;
                if self.fmi3() && !self.null_comp {
                    self.do_step_results(s, t, *h, flags, last)?;
                }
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
            Call::CancelStep | Call::GetStatus { .. } | Call::SetInputDerivatives { .. }
                if self.fmi3() =>
            {
                self.note(|| "    (no FMI 3.0 function)".into());
                Ok(())
            }
            Call::CancelStep => {
                self.call("fmi2CancelStep", false, |a, c| {
                    let Lib::V2(a) = a else { return api::ERROR };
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
                            let Lib::V2(a) = a else { return api::ERROR };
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
                            let Lib::V2(a) = a else { return api::ERROR };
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
                            let Lib::V2(a) = a else { return api::ERROR };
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
                            let Lib::V2(a) = a else { return api::ERROR };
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
                    let Lib::V2(a) = a else { return api::ERROR };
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
                let n = vrs.len();
                let s = self.call("fmi2GetRealOutputDerivatives", false, |a, c| match a {
                    // SAFETY: the arrays hold exactly n elements.
                    Lib::V2(a) => unsafe {
                        (a.fmi2GetRealOutputDerivatives)(c, v.ptr(), n, o.ptr(), x.mut_ptr())
                    },
                    // SAFETY: as above.
                    Lib::V3(a) => unsafe {
                        (a.fmi3GetOutputDerivatives)(c, v.ptr(), n, o.ptr(), x.mut_ptr(), n)
                    },
                })?;
                let vals = x.to_vec();
                self.finite("fmi2GetRealOutputDerivatives", s, &vals, |i| {
                    md.name(vrs[i])
                })
            }
            Call::TypesPlatformVersion => {
                let (tp, v) = match self.api {
                    // SAFETY: no arguments; the FMU returns static strings.
                    Lib::V2(a) => unsafe { ((a.fmi2GetTypesPlatform)(), (a.fmi2GetVersion)()) },
                    // SAFETY: as above (FMI 3.0 has no types platform).
                    Lib::V3(a) => (c"default".as_ptr(), unsafe { (a.fmi3GetVersion)() }),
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
                let want = if self.fmi3() { "3.0" } else { "2.0" };
                if tp.as_deref() != Some("default") || v.as_deref() != Some(want) {
                    return fail(
                        "version",
                        format!("types platform {tp:?}, version {v:?} (expected {want:?})"),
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
                    unsafe { a.get_real(c, vp, n, op) }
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
                self.call("fmi2GetString", false, |a, c| match a {
                    // SAFETY: as for fmi2GetReal.
                    Lib::V2(a) => unsafe { (a.fmi2GetString)(c, vp, n, op) },
                    // SAFETY: as above.
                    Lib::V3(a) => unsafe { (a.fmi3GetString)(c, vp, n, op, n) },
                })?;
                Ok(())
            }
            VarType::Boolean if self.fmi3() => {
                // fmi3Boolean is a C bool: read back as bytes, which may hold anything.
                let mut out = Guarded::new(&vec![0u8; vr_src.len()]);
                let op: *mut bool = if null_vals {
                    null_mut()
                } else {
                    out.mut_ptr().cast()
                };
                let s = self.call("fmi2GetBoolean", false, |a, c| {
                    let Lib::V3(a) = a else { return api::ERROR };
                    // SAFETY: as for fmi2GetReal, with one byte per value.
                    unsafe { (a.fmi3GetBoolean)(c, vp, n, op, n) }
                })?;
                if accepted(s) && arrays == Arrays::Exact && !self.null_comp {
                    if let Some((i, b)) = out.to_vec().iter().enumerate().find(|(_, b)| **b > 1) {
                        return fail(
                            "boolean-value",
                            format!(
                                "fmi3GetBoolean returned {b} for {}",
                                self.fmu.md.name(vrs[i])
                            ),
                        );
                    }
                }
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
                            match a {
                                Lib::V2(a) if bool_ => (a.fmi2GetBoolean)(c, vp, n, op),
                                _ => a.get_integer(c, vp, n, op),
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
                    unsafe { a.set_real(c, vp, n, xp) }
                })?
            }
            VarType::Boolean if self.fmi3() => {
                let bools: Vec<bool> = val_src.iter().map(|x| *x != 0.0).collect();
                let x = Guarded::new(&bools);
                let xp = if null_vals { null() } else { x.ptr() };
                self.call("fmi2SetBoolean", false, |a, c| {
                    let Lib::V3(a) = a else { return api::ERROR };
                    // SAFETY: as for fmi2SetReal.
                    unsafe { (a.fmi3SetBoolean)(c, vp, n, xp, n) }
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
                            match a {
                                Lib::V2(a) if bool_ => (a.fmi2SetBoolean)(c, vp, n, xp),
                                _ => a.set_integer(c, vp, n, xp),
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
                    VecKind::Derivatives => a.get_derivatives(c, out.mut_ptr(), n),
                    VecKind::EventIndicators => a.get_event_indicators(c, out.mut_ptr(), n),
                    VecKind::States => a.get_continuous_states(c, out.mut_ptr(), n),
                    VecKind::Nominals => a.get_nominals(c, out.mut_ptr(), n),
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
            unsafe { a.set_time(c, t) }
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
            unsafe { a.set_continuous_states(c, g.ptr(), x.len()) }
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
        let (s, enter, term) = self.completed_integrator_step(false)?;
        if accepted(s) && term == 0 && (event || enter != 0) {
            self.event_iteration()?;
        }
        Ok(())
    }

    fn event_iteration(&mut self) -> Result<(), Failure> {
        if !self.track.event_mode {
            let s = self.call("fmi2EnterEventMode", false, |a, c| {
                // SAFETY: the component pointer is the instance or NULL.
                unsafe { a.enter_event_mode(c) }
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
            let (s, info) = self.new_discrete_states(false)?;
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
            unsafe { a.enter_continuous_time_mode(c) }
        })?;
        if accepted(s) {
            self.track.event_mode = false;
        }
        Ok(())
    }

    /// A directional (or, FMI 3.0, adjoint) derivative with `seed` for every seed entry. An
    /// accepted call must carry only finite numbers, come from an FMU that declares the
    /// capability, and name only Real variables it has (also when one list is empty).
    fn derivative(
        &mut self,
        adjoint: bool,
        unknowns: &[u32],
        knowns: &[u32],
        arrays: Arrays,
        seed: f64,
    ) -> Result<(), Failure> {
        let md: &'a crate::md::ModelDescription = &self.fmu.md;
        let (nu, nk) = (unknowns.len(), knowns.len());
        let (n_seed, n_out) = if adjoint { (nu, nk) } else { (nk, nu) };
        let u = Guarded::new(unknowns);
        let k = Guarded::new(knowns);
        let dv = Guarded::new(&vec![seed; n_seed]);
        let mut out = Guarded::new(&vec![0.0; n_out]);
        let (up, dvp) = match arrays {
            Arrays::NullVr => (null(), dv.ptr()),
            Arrays::NullValues => (u.ptr(), null()),
            _ => (u.ptr(), dv.ptr()),
        };
        let f = if adjoint {
            "fmi3GetAdjointDerivative".to_string()
        } else {
            self.fname("fmi2GetDirectionalDerivative")
        };
        let s = self.call(&f, false, |a, c| match a {
            // SAFETY: every array is NULL or exactly as long as the count passed with it.
            Lib::V3(a) if adjoint => unsafe {
                (a.fmi3GetAdjointDerivative)(
                    c,
                    up,
                    nu,
                    k.ptr(),
                    nk,
                    dvp,
                    n_seed,
                    out.mut_ptr(),
                    n_out,
                )
            },
            // SAFETY: as above.
            _ => unsafe { a.directional_derivative(c, up, nu, k.ptr(), nk, dvp, out.mut_ptr()) },
        })?;
        let vals = out.to_vec();
        self.finite(&f, s, &vals, |i| {
            if adjoint {
                format!("the sensitivity for {}", md.name(knowns[i]))
            } else {
                format!("d{}", md.name(unknowns[i]))
            }
        })?;
        if !accepted(s) || self.null_comp {
            return Ok(());
        }
        let iface = if self.cs { &md.cs } else { &md.me };
        let provided = iface.as_ref().is_some_and(|i| {
            if adjoint {
                i.adjoint_derivative
            } else {
                i.directional_derivative
            }
        });
        if !provided {
            return fail(
                "derivative-not-provided",
                format!(
                    "{f} returned {} from an FMU that declares it does not provide it",
                    status_name(s)
                ),
            );
        }
        let unknown = unknowns
            .iter()
            .chain(knowns)
            .find(|vr| md.by_vr(**vr).is_none_or(|v| v.ty != VarType::Real));
        if let Some(vr) = unknown {
            return fail(
                "derivative-unknown-vr-accepted",
                format!(
                    "{f} returned {} with value reference {vr} (nUnknowns = {nu}, nKnowns = {nk}), which names no Real variable",
                    status_name(s)
                ),
            );
        }
        let null_with_entries = match arrays {
            Arrays::NullVr => nu > 0,
            Arrays::NullValues => n_seed > 0,
            _ => false,
        };
        if null_with_entries {
            return fail(
                "null-array-accepted",
                format!(
                    "{f} returned {} for a NULL array with entries",
                    status_name(s)
                ),
            );
        }
        Ok(())
    }

    /// FMI 3.0: one of the functions these FMUs do not serve, with plausible arguments (one
    /// value reference of the FMU, arrays of one element): it must be refused.
    fn unsupported(&mut self, k: usize) -> Result<(), Failure> {
        let Lib::V3(a3) = self.api else {
            self.note(|| "    (an FMI 3.0 function)".into());
            return Ok(());
        };
        let name = UNSUPPORTED[k % UNSUPPORTED.len()];
        let vr = self.fmu.md.variables.first().map_or(0, |v| v.vr);
        let v = Guarded::new(&[vr]);
        if name == "InstantiateScheduledExecution" {
            let tok = CString::new(self.fmu.md.guid.clone()).unwrap_or_default();
            // SAFETY: NUL-terminated strings that live for the call, this program's logger.
            let c = unsafe {
                (a3.fmi3InstantiateScheduledExecution)(
                    c"fuzz".as_ptr(),
                    tok.as_ptr(),
                    self.fmu.resources.as_ptr(),
                    false,
                    false,
                    null_mut(),
                    Some(api3::log_message),
                    None,
                    None,
                    None,
                )
            };
            if !c.is_null() {
                // SAFETY: the instance just made, freed once.
                unsafe { (a3.fmi3FreeInstance)(c) };
                return fail(
                    "unsupported-accepted",
                    "fmi3InstantiateScheduledExecution returned an instance, but the FMU declares no Scheduled Execution",
                );
            }
            return Ok(());
        }
        let mut f32s = Guarded::new(&[0f32]);
        let i8s = Guarded::new(&[1i8]);
        let mut u64s = Guarded::new(&[0u64]);
        let mut u64b = Guarded::new(&[1u64]);
        let mut strs = Guarded::new(&[null::<c_char>()]);
        let byte = [7u8];
        let sizes = Guarded::new(&[1usize]);
        let bins = Guarded::new(&[byte.as_ptr()]);
        let mut bytes = Guarded::new(&[0u8]);
        let mut f64s = Guarded::new(&[0f64]);
        let mut i32s = Guarded::new(&[0i32]);
        let mut n = 0usize;
        let t = self.track.time;
        let f = format!("fmi3{name}");
        let s = self.call(&f, false, |a, c| {
            let Lib::V3(a) = a else { return api::ERROR };
            // SAFETY: every array holds exactly the one element its count says; the Binary
            // value points to one byte of this frame.
            unsafe {
                match name {
                    "GetFloat32" => (a.fmi3GetFloat32)(c, v.ptr(), 1, f32s.mut_ptr(), 1),
                    "SetInt8" => (a.fmi3SetInt8)(c, v.ptr(), 1, i8s.ptr(), 1),
                    "GetUInt64" => (a.fmi3GetUInt64)(c, v.ptr(), 1, u64s.mut_ptr(), 1),
                    "GetString" => (a.fmi3GetString)(c, v.ptr(), 1, strs.mut_ptr(), 1),
                    "SetBinary" => (a.fmi3SetBinary)(c, v.ptr(), 1, sizes.ptr(), bins.ptr(), 1),
                    "GetClock" => (a.fmi3GetClock)(c, v.ptr(), 1, bytes.mut_ptr().cast()),
                    "GetNumberOfVariableDependencies" => {
                        (a.fmi3GetNumberOfVariableDependencies)(c, vr, &mut n)
                    }
                    "EnterConfigurationMode" => (a.fmi3EnterConfigurationMode)(c),
                    "GetIntervalDecimal" => {
                        (a.fmi3GetIntervalDecimal)(c, v.ptr(), 1, f64s.mut_ptr(), i32s.mut_ptr())
                    }
                    "SetShiftFraction" => {
                        (a.fmi3SetShiftFraction)(c, v.ptr(), 1, u64s.ptr(), u64b.mut_ptr())
                    }
                    "EvaluateDiscreteStates" => (a.fmi3EvaluateDiscreteStates)(c),
                    "EnterStepMode" => (a.fmi3EnterStepMode)(c),
                    _ => (a.fmi3ActivateModelPartition)(c, vr, t),
                }
            }
        })?;
        if accepted(s) && !self.null_comp {
            return fail(
                "unsupported-accepted",
                format!(
                    "{f} returned {}, but the FMU declares nothing it needs",
                    status_name(s)
                ),
            );
        }
        Ok(())
    }

    /// What the instance computes next: in Co-Simulation a step of the default size and then
    /// every Real, in Model Exchange every Real and the derivatives; with each call's status.
    fn observe(&mut self) -> Result<Vec<u64>, Failure> {
        let md: &'a crate::md::ModelDescription = &self.fmu.md;
        let mut seen = Vec::new();
        if self.cs {
            let (t, h) = (self.track.time, md.default_step.unwrap_or(1e-3));
            self.run(&Call::DoStep {
                t: TimeArg::Abs(t),
                h,
                no_prior: 1,
            })?;
            seen.push(self.track.time.to_bits());
        }
        let reals = md.vrs(VarType::Real, |_| true);
        let v = Guarded::new(&reals);
        let mut out = Guarded::new(&vec![0.0f64; reals.len()]);
        let n = reals.len();
        let s = self.call("fmi2GetReal", false, |a, c| {
            // SAFETY: both arrays hold exactly n elements.
            unsafe { a.get_real(c, v.ptr(), n, out.mut_ptr()) }
        })?;
        seen.push(s as u64);
        seen.extend(out.to_vec().iter().map(|x| x.to_bits()));
        if !self.cs && md.states() > 0 {
            let (s, dx) = self.get_vec(VecKind::Derivatives, md.states())?;
            seen.push(s as u64);
            seen.extend(dx.iter().map(|x| x.to_bits()));
        }
        Ok(seen)
    }

    /// After an accepted SetState (of a state that may have been tampered with): serialize the
    /// instance's own state, observe what it computes next, restore the serialized state and
    /// observe again. The two must be identical: an accepted state behaves exactly like one the
    /// FMU produced itself.
    fn round_trip(&mut self) -> Result<(), Failure> {
        let md: &'a crate::md::ModelDescription = &self.fmu.md;
        let iface = if self.cs { &md.cs } else { &md.me };
        let capable = iface
            .as_ref()
            .is_some_and(|i| i.can_get_and_set_state && i.can_serialize_state);
        if !self.restored || self.null_comp || !capable {
            self.note(|| "    (no restored state to round-trip)".into());
            return Ok(());
        }
        let mut st: crate::abi::State = null_mut();
        let s = self.call("fmi2GetFMUstate", false, |a, c| {
            // SAFETY: a pointer to a NULL state variable: a new state.
            unsafe { a.get_state(c, &mut st) }
        })?;
        if !accepted(s) || st.is_null() {
            return Ok(());
        }
        let mut size = 0usize;
        let s = self.call("fmi2SerializedFMUstateSize", false, |a, c| {
            // SAFETY: the state this instance just returned and a valid out-pointer.
            unsafe { a.serialized_size(c, st, &mut size) }
        })?;
        let mut bytes = Guarded::new(&vec![0u8; if accepted(s) { size.min(1 << 30) } else { 0 }]);
        let len = bytes.to_vec().len();
        let s = if accepted(s) {
            self.call("fmi2SerializeFMUstate", false, |a, c| {
                // SAFETY: the buffer holds exactly len bytes.
                unsafe { a.serialize(c, st, bytes.mut_ptr(), len) }
            })?
        } else {
            s
        };
        let free = |me: &mut Exec, mut p: crate::abi::State| -> Result<(), Failure> {
            me.call("fmi2FreeFMUstate", false, |a, c| {
                // SAFETY: a state this instance returned, freed once.
                unsafe { a.free_state(c, &mut p) }
            })
            .map(|_| ())
        };
        if !accepted(s) {
            return free(self, st);
        }
        let track = self.track.clone();
        let first = self.observe()?;
        let mut back: crate::abi::State = null_mut();
        let s = self.call("fmi2DeSerializeFMUstate", false, |a, c| {
            // SAFETY: the bytes the instance serialized, and a pointer to a NULL state.
            unsafe { a.deserialize(c, bytes.ptr(), len, &mut back) }
        })?;
        if !accepted(s) {
            free(self, st)?;
            return fail(
                "state-round-trip",
                format!(
                    "{} refused a state the FMU serialized itself",
                    self.fname("fmi2DeSerializeFMUstate")
                ),
            );
        }
        let s = self.call("fmi2SetFMUstate", false, |a, c| {
            // SAFETY: the state just deserialized by this instance.
            unsafe { a.set_state(c, back) }
        })?;
        free(self, back)?;
        free(self, st)?;
        if !accepted(s) {
            return fail(
                "state-round-trip",
                format!(
                    "{} refused a state the FMU serialized itself",
                    self.fname("fmi2SetFMUstate")
                ),
            );
        }
        self.track = track;
        self.error_after = None;
        let second = self.observe()?;
        if first != second {
            let at = first.iter().zip(&second).position(|(a, b)| a != b);
            return fail(
                "state-round-trip",
                format!(
                    "after an accepted state the instance computes otherwise than after restoring the state it then serialized (first difference at observation {at:?})"
                ),
            );
        }
        Ok(())
    }

    /// FMI 3.0 fmi3DoStep's results: Booleans are 0 or 1, no early return unless it was
    /// allowed, and an accepted full step ends at t + h.
    fn do_step_results(
        &mut self,
        s: Status,
        t: f64,
        h: f64,
        flags: [u8; 3],
        last: f64,
    ) -> Result<(), Failure> {
        if !accepted(s) {
            return Ok(());
        }
        if let Some(i) = flags.iter().position(|&b| b > 1) {
            return fail(
                "boolean-value",
                format!("fmi3DoStep returned {} in its Boolean result {i}", flags[i]),
            );
        }
        let early = flags[2] == 1;
        if early && !self.early_return_allowed {
            return fail(
                "early-return",
                "fmi3DoStep returned earlyReturn = true, but the instance was made without earlyReturnAllowed",
            );
        }
        if !last.is_finite() {
            return fail(
                "nonfinite-ok",
                format!(
                    "fmi3DoStep returned {} with lastSuccessfulTime = {}",
                    status_name(s),
                    num(last)
                ),
            );
        }
        if !early && (last - (t + h)).abs() > 1e-9 * (t + h).abs().max(1.0) {
            return fail(
                "last-successful-time",
                format!(
                    "fmi3DoStep(t={}, h={}) returned {} with lastSuccessfulTime = {}",
                    num(t),
                    num(h),
                    status_name(s),
                    num(last)
                ),
            );
        }
        Ok(())
    }

    /// fmi2NewDiscreteStates or fmi3UpdateDiscreteStates, its results as an fmi2EventInfo;
    /// `null`: every output pointer NULL. An FMI 3.0 Boolean result must be 0 or 1.
    fn new_discrete_states(&mut self, null: bool) -> Result<(Status, EventInfo), Failure> {
        let mut info = EventInfo::default();
        // FMI 3.0's six results: five Booleans (read as bytes) and the next event time.
        let mut flags = [0u8; 5];
        let mut next = 0.0f64;
        let s = self.call("fmi2NewDiscreteStates", false, |a, c| match a {
            Lib::V2(a) => {
                let p: *mut EventInfo = if null { null_mut() } else { &mut info };
                // SAFETY: p is NULL or a valid fmi2EventInfo.
                unsafe { (a.fmi2NewDiscreteStates)(c, p) }
            }
            Lib::V3(a) => {
                let base: *mut bool = flags.as_mut_ptr().cast();
                // The i-th Boolean result (NULL for `null`).
                let b = |i: usize| {
                    if null {
                        null_mut()
                    } else {
                        base.wrapping_add(i)
                    }
                };
                let t: *mut f64 = if null { null_mut() } else { &mut next };
                // SAFETY: each pointer is NULL or one byte (a C bool) or the f64 of this frame.
                unsafe { (a.fmi3UpdateDiscreteStates)(c, b(0), b(1), b(2), b(3), b(4), t) }
            }
        })?;
        if self.fmi3() && !null {
            if accepted(s) && !self.null_comp {
                if let Some(i) = flags.iter().position(|&x| x > 1) {
                    return fail(
                        "boolean-value",
                        format!(
                            "fmi3UpdateDiscreteStates returned {} in its Boolean result {i}",
                            flags[i]
                        ),
                    );
                }
            }
            info = EventInfo {
                new_discrete_states_needed: c_int::from(flags[0]),
                terminate_simulation: c_int::from(flags[1]),
                nominals_changed: c_int::from(flags[2]),
                values_changed: c_int::from(flags[3]),
                next_event_time_defined: c_int::from(flags[4]),
                next_event_time: next,
            };
        }
        Ok((s, info))
    }

    /// fmi2/fmi3CompletedIntegratorStep: status, enterEventMode, terminateSimulation.
    fn completed_integrator_step(
        &mut self,
        null_out: bool,
    ) -> Result<(Status, c_int, c_int), Failure> {
        let (mut e, mut t) = (0 as c_int, 0 as c_int);
        let (mut e3, mut t3) = (0u8, 0u8);
        let s = self.call("fmi2CompletedIntegratorStep", false, |a, c| match a {
            Lib::V2(a) => {
                let (ep, tp): (*mut c_int, *mut c_int) = if null_out {
                    (null_mut(), null_mut())
                } else {
                    (&mut e, &mut t)
                };
                // SAFETY: ep/tp are NULL or valid.
                unsafe { (a.fmi2CompletedIntegratorStep)(c, 1, ep, tp) }
            }
            Lib::V3(a) => {
                let (ep, tp): (*mut bool, *mut bool) = if null_out {
                    (null_mut(), null_mut())
                } else {
                    ((&mut e3 as *mut u8).cast(), (&mut t3 as *mut u8).cast())
                };
                // SAFETY: ep/tp are NULL or one byte each (a C bool).
                unsafe { (a.fmi3CompletedIntegratorStep)(c, true, ep, tp) }
            }
        })?;
        if self.fmi3() {
            if accepted(s) && !null_out && !self.null_comp && (e3 > 1 || t3 > 1) {
                return fail(
                    "boolean-value",
                    format!("fmi3CompletedIntegratorStep returned {e3} and {t3} as Booleans"),
                );
            }
            e = c_int::from(e3);
            t = c_int::from(t3);
        }
        Ok((s, e, t))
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
                let n = stored_values(md, count);
                if n.is_none() || 9 + k + 8 * count as usize > np {
                    return layout_err(&format!("value count {count}"));
                }
                if u64::from(*vr) >= count {
                    // A variable the FMI version adds (FMI 3.0's time): not in the state.
                    fix(b, &l, np);
                    return Ok(None);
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
            Tamper::ModelBytes { at, x } => {
                if np < 9 || b[p0] >= 0x80 {
                    return layout_err("no one-byte state tag and time");
                }
                let Some((count, k)) = varint(&b[p0 + 9..p0 + np]) else {
                    return layout_err("no value count");
                };
                let model = p0 + 9 + k + 8 * count as usize;
                let end = p0 + np;
                if model > end {
                    return layout_err(&format!("value count {count}"));
                }
                // The model's part (after the values); nothing to change before initialization.
                if end - model >= 8 {
                    let off = model + at % (end - model - 7);
                    b[off..off + 8].copy_from_slice(&x.to_le_bytes());
                }
            }
        }
        fix(b, &l, np);
        Ok(why)
    }
}
