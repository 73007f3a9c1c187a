//! Cases: a list of calls generated from (seed, case number) and the FMU's modelDescription, and
//! their one-line rendering.

use crate::md::{Causality, ModelDescription, VarType, Variability, Variable};
use rand::seq::IndexedRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::fmt::Write;

/// How the arrays of a value-access call are passed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Arrays {
    /// Exactly as long as nvr says.
    Exact,
    /// The value-reference array is NULL (nvr > 0).
    NullVr,
    /// The value array is NULL (nvr > 0).
    NullValues,
    /// nvr is this huge number, the arrays hold one element each (the first value reference is
    /// unknown) followed by an inaccessible page.
    Huge(usize),
}

#[derive(Clone, Debug, PartialEq)]
pub enum Name {
    Good,
    Null,
    Empty,
    Blank(&'static str),
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Guid {
    Good,
    Null,
    Wrong,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Resource {
    Good,
    Null,
    Text(&'static str),
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cb {
    Good,
    Null,
    NoLogger,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeArg {
    /// The time the fuzzer tracks for the instance.
    Current,
    Abs(f64),
    /// Tracked time + offset.
    Plus(f64),
}

/// A change to a serialized FMU state before it is deserialized; the checksum is recomputed.
#[derive(Clone, Debug, PartialEq)]
pub enum Tamper {
    /// The time field of the payload.
    Time(f64),
    /// The stored value of one variable.
    Value { vr: u32, v: f64 },
    /// The first payload byte (the state-machine state).
    StateTag(u8),
    /// XOR these payload bytes (offset, mask).
    Flip(Vec<(usize, u8)>),
    /// Keep this many payload bytes (the length field follows).
    Truncate(usize),
    /// Append bytes to the payload (the length field follows).
    Append(Vec<u8>),
    /// Write the 8 bytes of `x` at offset `at` (modulo its length) of the model's part of the
    /// payload, the bytes after the values.
    ModelBytes { at: usize, x: f64 },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VecKind {
    Derivatives,
    EventIndicators,
    States,
    Nominals,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StatusFn {
    Status,
    Real,
    Integer,
    Boolean,
    String,
}

/// The FMI 3.0 functions this project's FMUs do not serve, called with plausible arguments by
/// [`Call::Unsupported`]: each must be refused (the FMU declares no variable, clock or mode
/// they need).
pub const UNSUPPORTED: [&str; 14] = [
    "GetFloat32",
    "SetInt8",
    "GetUInt64",
    "GetString",
    "SetBinary",
    "GetClock",
    "GetNumberOfVariableDependencies",
    "EnterConfigurationMode",
    "GetIntervalDecimal",
    "SetShiftFraction",
    "EvaluateDiscreteStates",
    "EnterStepMode",
    "ActivateModelPartition",
    "InstantiateScheduledExecution",
];

#[derive(Clone, Debug, PartialEq)]
pub enum Call {
    Instantiate {
        ty: i32,
        name: Name,
        guid: Guid,
        resource: Resource,
        callbacks: Cb,
        logging: bool,
        /// FMI 3.0 Co-Simulation: eventModeUsed and earlyReturnAllowed.
        event_mode: bool,
        early_return: bool,
    },
    FreeInstance,
    /// Categories None: NULL array with `n` entries claimed.
    SetDebugLogging {
        on: bool,
        cats: Option<Vec<String>>,
        n: usize,
    },
    SetupExperiment {
        tol: Option<f64>,
        start: f64,
        stop: Option<f64>,
    },
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    Get {
        ty: VarType,
        vrs: Vec<u32>,
        arrays: Arrays,
    },
    /// Real, Integer and Boolean values all as f64 (converted at the call).
    Set {
        ty: VarType,
        vrs: Vec<u32>,
        vals: Vec<f64>,
        arrays: Arrays,
    },
    SetString {
        vrs: Vec<u32>,
        null_strings: bool,
    },
    GetState {
        slot: usize,
        null_out: bool,
    },
    SetState {
        slot: usize,
    },
    FreeState {
        slot: usize,
    },
    SerializedSize {
        slot: usize,
        null_out: bool,
    },
    /// Serialize the state in `slot` into buffer `buf`; `short` bytes fewer than needed.
    Serialize {
        slot: usize,
        buf: usize,
        short: usize,
    },
    Deserialize {
        buf: usize,
        slot: usize,
        tamper: Option<Tamper>,
        null_bytes: bool,
    },
    /// Directional derivative with `seed` for every known.
    DirDeriv {
        unknowns: Vec<u32>,
        knowns: Vec<u32>,
        arrays: Arrays,
        seed: f64,
    },
    /// FMI 3.0 adjoint derivative with `seed` for every unknown.
    AdjDeriv {
        unknowns: Vec<u32>,
        knowns: Vec<u32>,
        arrays: Arrays,
        seed: f64,
    },
    /// FMI 3.0: the function `UNSUPPORTED[k]` with plausible arguments.
    Unsupported(usize),
    /// After a restored (possibly tampered) state was accepted: what the instance computes next
    /// must equal what it computes after restoring a state it serialized itself right now.
    RoundTrip,
    EnterEventMode,
    NewDiscreteStates {
        null: bool,
    },
    EnterCT,
    CompletedIntegratorStep {
        null_out: bool,
    },
    SetTime(TimeArg),
    /// fmi2SetContinuousStates with `n` entries (None: the declared number), all `val`, or
    /// (val None) the current states.
    SetStates {
        n: Option<usize>,
        val: Option<f64>,
    },
    GetVec {
        kind: VecKind,
        n: Option<usize>,
        null: bool,
    },
    /// A forward-Euler step of an ME instance, stopping at a time event and handling it.
    MeStep {
        h: f64,
    },
    /// EnterEventMode (unless in event mode), NewDiscreteStates until none is needed,
    /// EnterContinuousTimeMode.
    EventIteration,
    DoStep {
        t: TimeArg,
        h: f64,
        no_prior: i32,
    },
    CancelStep,
    GetStatus {
        which: StatusFn,
        kind: i32,
        null_out: bool,
    },
    SetInputDerivatives {
        vrs: Vec<u32>,
        order: i32,
    },
    GetOutputDerivatives {
        vrs: Vec<u32>,
        order: i32,
    },
    TypesPlatformVersion,
    /// The inner call with a NULL fmi2Component.
    NullComponent(Box<Call>),
}

fn ty_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
        VarType::Enumeration => "Integer",
    }
}

/// A number as call lists show it (`inf`, `nan`, `DBL_MAX`, exponents for tiny and huge).
pub fn num(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else if x == f64::MAX {
        "DBL_MAX".into()
    } else if x != 0.0 && (x.abs() < 1e-4 || x.abs() >= 1e6) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

fn time(t: &TimeArg) -> String {
    match t {
        TimeArg::Current => "t".into(),
        TimeArg::Abs(x) => num(*x),
        TimeArg::Plus(d) => format!("t+{}", num(*d)),
    }
}

fn arrays_note(a: &Arrays) -> String {
    match a {
        Arrays::Exact => String::new(),
        Arrays::NullVr => ", vr=NULL".into(),
        Arrays::NullValues => ", value=NULL".into(),
        Arrays::Huge(n) => format!(", nvr={n} with 1-element arrays"),
    }
}

fn names(md: &ModelDescription, vrs: &[u32]) -> String {
    let all_of = |ty: VarType| vrs.len() > 2 && md.vrs(ty, |_| true) == vrs;
    if all_of(VarType::Real) {
        return "all Reals".into();
    }
    if all_of(VarType::Integer) {
        return "all Integers".into();
    }
    if all_of(VarType::Boolean) {
        return "all Booleans".into();
    }
    if vrs.len() > 2 && md.real_outputs() == vrs {
        return "all Real outputs".into();
    }
    vrs.iter()
        .map(|v| md.name(*v))
        .collect::<Vec<_>>()
        .join(",")
}

impl Call {
    /// One line: the FMI function and its arguments (variable names for value references).
    pub fn show(&self, md: &ModelDescription) -> String {
        match self {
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
                let t = match ty {
                    0 => "ME".to_string(),
                    1 => "CS".to_string(),
                    t => format!("type={t}"),
                };
                let f = match (md.fmi3, ty) {
                    (false, _) => "fmi2Instantiate",
                    (true, 0) => "fmi3InstantiateModelExchange",
                    (true, 1) => "fmi3InstantiateCoSimulation",
                    (true, _) => "fmi3InstantiateScheduledExecution",
                };
                let mut s = format!("{f}({t}");
                match name {
                    Name::Good => {}
                    Name::Null => s += ", name=NULL",
                    Name::Empty => s += ", name=\"\"",
                    Name::Blank(b) => {
                        let _ = write!(s, ", name={b:?}");
                    }
                }
                match guid {
                    Guid::Good => {}
                    Guid::Null => s += ", guid=NULL",
                    Guid::Wrong => s += ", guid=wrong",
                }
                match resource {
                    Resource::Good => {}
                    Resource::Null => s += ", resources=NULL",
                    Resource::Text(r) => {
                        let _ = write!(s, ", resources={r:?}");
                    }
                }
                match callbacks {
                    Cb::Good => {}
                    Cb::Null => s += ", callbacks=NULL",
                    Cb::NoLogger => s += ", logger=NULL",
                }
                if *logging {
                    s += ", loggingOn";
                }
                if *event_mode {
                    s += ", eventModeUsed";
                }
                if *early_return {
                    s += ", earlyReturnAllowed";
                }
                s + ")"
            }
            Call::FreeInstance => md.func("FreeInstance"),
            Call::SetDebugLogging { on, cats, n } => match cats {
                Some(c) => format!("{}({on}, {c:?})", md.func("SetDebugLogging")),
                None => format!("{}({on}, NULL, n={n})", md.func("SetDebugLogging")),
            },
            Call::SetupExperiment { tol, start, stop } => {
                let mut s = format!("{}(start={}", md.func("SetupExperiment"), num(*start));
                if let Some(t) = tol {
                    let _ = write!(s, ", tol={}", num(*t));
                }
                if let Some(t) = stop {
                    let _ = write!(s, ", stop={}", num(*t));
                }
                s + ")"
            }
            Call::EnterInit => md.func("EnterInitializationMode"),
            Call::ExitInit => md.func("ExitInitializationMode"),
            Call::Terminate => md.func("Terminate"),
            Call::Reset => md.func("Reset"),
            Call::Get { ty, vrs, arrays } => format!(
                "{}({}{})",
                md.func(&format!("Get{}", ty_name(*ty))),
                names(md, vrs),
                arrays_note(arrays)
            ),
            Call::Set {
                ty,
                vrs,
                vals,
                arrays,
            } => {
                let pairs: Vec<String> = vrs
                    .iter()
                    .zip(vals)
                    .map(|(v, x)| format!("{}={}", md.name(*v), num(*x)))
                    .collect();
                format!(
                    "{}({}{})",
                    md.func(&format!("Set{}", ty_name(*ty))),
                    pairs.join(", "),
                    arrays_note(arrays)
                )
            }
            Call::SetString { vrs, null_strings } => format!(
                "{}({}{})",
                md.func("SetString"),
                names(md, vrs),
                if *null_strings { ", NULL strings" } else { "" }
            ),
            Call::GetState { slot, null_out } => {
                if *null_out {
                    format!("{}(NULL)", md.func("GetFMUstate"))
                } else {
                    format!("{}(-> s{slot})", md.func("GetFMUstate"))
                }
            }
            Call::SetState { slot } => format!("{}(s{slot})", md.func("SetFMUstate")),
            Call::FreeState { slot } => format!("{}(s{slot})", md.func("FreeFMUstate")),
            Call::SerializedSize { slot, null_out } => format!(
                "{}(s{slot}{})",
                md.func("SerializedFMUstateSize"),
                if *null_out { ", NULL" } else { "" }
            ),
            Call::Serialize { slot, buf, short } => {
                if *short > 0 {
                    format!("{}(s{slot} -> b{buf}, size {short} too small)", md.func("SerializeFMUstate"))
                } else {
                    format!("{}(s{slot} -> b{buf})", md.func("SerializeFMUstate"))
                }
            }
            Call::Deserialize {
                buf,
                slot,
                tamper,
                null_bytes,
            } => {
                let what = if *null_bytes {
                    "NULL".to_string()
                } else {
                    match tamper {
                        None => format!("b{buf}"),
                        Some(Tamper::Time(t)) => format!("b{buf} with time={}", num(*t)),
                        Some(Tamper::Value { vr, v }) => {
                            format!("b{buf} with {}={}", md.name(*vr), num(*v))
                        }
                        Some(Tamper::StateTag(b)) => format!("b{buf} with state byte {b}"),
                        Some(Tamper::Flip(f)) => format!("b{buf} with payload bytes flipped {f:?}"),
                        Some(Tamper::Truncate(n)) => format!("b{buf} with payload cut to {n} bytes"),
                        Some(Tamper::Append(a)) => {
                            format!("b{buf} with {} bytes appended to the payload", a.len())
                        }
                        Some(Tamper::ModelBytes { at, x }) => {
                            format!("b{buf} with {} written at model byte {at}", num(*x))
                        }
                    }
                };
                let crc = if tamper.is_some() {
                    ", checksum recomputed"
                } else {
                    ""
                };
                format!("{}({what}{crc} -> s{slot})", md.func("DeSerializeFMUstate"))
            }
            Call::DirDeriv {
                unknowns,
                knowns,
                arrays,
                seed,
            } => format!(
                "{}(d[{}]/d[{}], seeds {}{})",
                md.func("GetDirectionalDerivative"),
                names(md, unknowns),
                names(md, knowns),
                num(*seed),
                arrays_note(arrays)
            ),
            Call::AdjDeriv {
                unknowns,
                knowns,
                arrays,
                seed,
            } => format!(
                "fmi3GetAdjointDerivative(d[{}]/d[{}], seeds {}{})",
                names(md, unknowns),
                names(md, knowns),
                num(*seed),
                arrays_note(arrays)
            ),
            Call::Unsupported(k) => format!("fmi3{}(plausible arguments)", UNSUPPORTED[*k % UNSUPPORTED.len()]),
            Call::RoundTrip => {
                "round_trip(serialize, step and read; restore that state, step and read again)"
                    .into()
            }
            Call::EnterEventMode => md.func("EnterEventMode"),
            Call::NewDiscreteStates { null } => {
                if *null {
                    format!("{}(NULL)", md.func("NewDiscreteStates"))
                } else {
                    md.func("NewDiscreteStates")
                }
            }
            Call::EnterCT => md.func("EnterContinuousTimeMode"),
            Call::CompletedIntegratorStep { null_out } => {
                if *null_out {
                    format!("{}(NULL outputs)", md.func("CompletedIntegratorStep"))
                } else {
                    md.func("CompletedIntegratorStep")
                }
            }
            Call::SetTime(t) => format!("{}({})", md.func("SetTime"), time(t)),
            Call::SetStates { n, val } => {
                let n = n.map_or("nx".to_string(), |n| n.to_string());
                match val {
                    Some(v) => format!("{}(n={n}, all {})", md.func("SetContinuousStates"), num(*v)),
                    None => format!("{}(n={n}, current)", md.func("SetContinuousStates")),
                }
            }
            Call::GetVec { kind, n, null } => {
                let f = match kind {
                    VecKind::Derivatives => "GetDerivatives",
                    VecKind::EventIndicators => "GetEventIndicators",
                    VecKind::States => "GetContinuousStates",
                    VecKind::Nominals => "GetNominalsOfContinuousStates",
                };
                let f = md.func(f);
                let n = n.map_or("declared".to_string(), |n| n.to_string());
                format!("{f}(n={n}{})", if *null { ", NULL" } else { "" })
            }
            Call::MeStep { h } => format!("me_step(h={}: SetTime, SetContinuousStates(x+h*dx), CompletedIntegratorStep, events)", num(*h)),
            Call::EventIteration => "event_iteration(EnterEventMode, NewDiscreteStates*, EnterContinuousTimeMode)".into(),
            Call::DoStep { t, h, no_prior } => {
                let mut s = format!("{}(t={}, h={}", md.func("DoStep"), time(t), num(*h));
                if *no_prior != 1 {
                    let _ = write!(s, ", noSetFMUStatePriorToCurrentPoint={no_prior}");
                }
                s + ")"
            }
            Call::CancelStep => md.func("CancelStep"),
            Call::GetStatus {
                which,
                kind,
                null_out,
            } => {
                let f = match which {
                    StatusFn::Status => "GetStatus",
                    StatusFn::Real => "GetRealStatus",
                    StatusFn::Integer => "GetIntegerStatus",
                    StatusFn::Boolean => "GetBooleanStatus",
                    StatusFn::String => "GetStringStatus",
                };
                let f = md.func(f);
                format!("{f}(kind={kind}{})", if *null_out { ", NULL" } else { "" })
            }
            Call::SetInputDerivatives { vrs, order } => format!(
                "{}({}, order {order})",
                md.func("SetRealInputDerivatives"),
                names(md, vrs)
            ),
            Call::GetOutputDerivatives { vrs, order } => format!(
                "{}({}, order {order})",
                md.func("GetRealOutputDerivatives"),
                names(md, vrs)
            ),
            Call::TypesPlatformVersion if md.fmi3 => md.func("GetVersion"),
            Call::TypesPlatformVersion => "fmi2GetTypesPlatform ; fmi2GetVersion".into(),
            Call::NullComponent(c) => format!("{} with component NULL", c.show(md)),
        }
    }
}

/// Render a case as `call ; call ; ...`.
pub fn show(calls: &[Call], md: &ModelDescription) -> String {
    calls
        .iter()
        .map(|c| c.show(md))
        .collect::<Vec<_>>()
        .join(" ; ")
}

/// The kinds of case, chosen per case number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Kind {
    Legal,
    Misuse,
    OutOfOrder,
    NonFinite,
    Huge,
    Tampered,
    Random,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Legal => "legal",
            Kind::Misuse => "misuse",
            Kind::OutOfOrder => "out-of-order",
            Kind::NonFinite => "non-finite",
            Kind::Huge => "huge",
            Kind::Tampered => "tampered-state",
            Kind::Random => "random",
        }
    }
}

const BLANKS: [&str; 4] = [" ", "   ", "\t\n", " \r\t "];
const RESOURCES: [&str; 6] = [
    "",
    "http://example.invalid/res",
    "file:relative/dir",
    "not a uri",
    "file:///nonexistent/dir/",
    "file://otherhost/res",
];
const TINY_HUGE: [f64; 10] = [
    1e-300,
    1e-12,
    1e-9,
    0.0,
    -1e-300,
    1e9,
    1e12,
    1e300,
    -1e300,
    f64::MAX,
];
const NON_FINITE: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

/// Case generator for one FMU.
pub struct Gen<'a> {
    md: &'a ModelDescription,
    rng: ChaCha8Rng,
    calls: Vec<Call>,
    /// Co-Simulation (else Model Exchange) for the current instance.
    cs: bool,
    h: f64,
}

/// The seed of case `case` of run `seed`.
pub fn case_seed(seed: u64, case: u64) -> u64 {
    let mut z = seed ^ case.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Case `case` of run `seed` for this FMU.
pub fn generate(md: &ModelDescription, seed: u64, case: u64) -> (Kind, Vec<Call>) {
    let mut g = Gen {
        md,
        rng: ChaCha8Rng::seed_from_u64(case_seed(seed, case)),
        calls: Vec::new(),
        cs: true,
        h: 1e-3,
    };
    let kind = match g.rng.random_range(0..100) {
        0..25 => Kind::Legal,
        25..40 => Kind::Misuse,
        40..50 => Kind::OutOfOrder,
        50..60 => Kind::NonFinite,
        60..70 => Kind::Huge,
        70..85 => Kind::Tampered,
        _ => Kind::Random,
    };
    g.cs = match (&md.cs, &md.me) {
        (Some(_), Some(_)) => g.rng.random_bool(0.6),
        (Some(_), None) => true,
        _ => false,
    };
    let iface = if g.cs { &md.cs } else { &md.me };
    let states_ok = iface.as_ref().is_some_and(|i| i.can_get_and_set_state);
    let kind = if kind == Kind::Tampered
        && !(states_ok && iface.as_ref().is_some_and(|i| i.can_serialize_state))
    {
        Kind::Misuse
    } else {
        kind
    };
    match kind {
        Kind::Legal => {
            let stop = g.rng.random_bool(0.4);
            g.setup(stop);
            let n = g.rng.random_range(3..40);
            g.ops(n);
            g.end();
        }
        Kind::Misuse => {
            if g.rng.random_bool(0.2) {
                g.bad_instantiate();
            }
            let upto = g.rng.random_range(0..3);
            g.prefix(upto);
            for _ in 0..g.rng.random_range(1..4) {
                let c = g.misuse();
                g.calls.push(c);
            }
            g.tail();
        }
        Kind::OutOfOrder => {
            let upto = g.rng.random_range(0..4);
            g.prefix(upto);
            for _ in 0..g.rng.random_range(1..6) {
                let c = g.random_call();
                g.calls.push(c);
            }
            g.tail();
        }
        Kind::NonFinite => g.non_finite(),
        Kind::Huge => g.huge(),
        Kind::Tampered => g.tampered(),
        Kind::Random => {
            if g.rng.random_bool(0.9) {
                g.instantiate();
            }
            for _ in 0..g.rng.random_range(5..40) {
                let c = g.random_call();
                g.calls.push(c);
            }
            g.calls.push(Call::FreeInstance);
        }
    }
    (kind, g.calls)
}

impl<'a> Gen<'a> {
    fn vars(&self, pick: impl Fn(&Variable) -> bool) -> Vec<&'a Variable> {
        let md: &'a ModelDescription = self.md;
        md.variables
            .iter()
            .filter(|v| v.ty != VarType::String && pick(v))
            .collect()
    }

    fn all_vrs(&self, ty: VarType) -> Vec<u32> {
        self.md.vrs(ty, |_| true)
    }

    /// A value for `v` within its declared range: mostly near its start, sometimes extreme.
    fn value(&mut self, v: &Variable, extreme: f64) -> f64 {
        let (lo, hi) = v.range();
        match v.ty {
            VarType::Boolean => return f64::from(self.rng.random_bool(0.5) as u8),
            VarType::Integer | VarType::Enumeration => {
                let lo = lo.max(i32::MIN as f64);
                let hi = hi.min(i32::MAX as f64);
                if self.rng.random_bool(extreme) {
                    return if self.rng.random_bool(0.5) { lo } else { hi };
                }
                let s = v.start.unwrap_or(0.0).clamp(lo, hi);
                let span = (s.abs() * 2.0).max(3.0);
                return (s + self.rng.random_range(-span..=span))
                    .round()
                    .clamp(lo, hi);
            }
            _ => {}
        }
        if self.rng.random_bool(extreme) {
            let mut c: Vec<f64> = TINY_HUGE
                .iter()
                .copied()
                .filter(|x| *x >= lo && *x <= hi)
                .collect();
            if lo.is_finite() {
                c.push(lo);
            }
            if hi.is_finite() {
                c.push(hi);
            }
            if let Some(x) = c.choose(&mut self.rng) {
                return *x;
            }
        }
        let s = v.start.unwrap_or(0.0);
        let x = if s != 0.0 {
            s * self.rng.random_range(0.5f64.ln()..2f64.ln()).exp()
        } else {
            self.rng.random_range(-1.0..1.0)
        };
        if x < lo || x > hi {
            if lo.is_finite() && hi.is_finite() {
                self.rng.random_range(lo..=hi)
            } else {
                x.clamp(lo, hi)
            }
        } else {
            x
        }
    }

    /// Set 1-3 variables picked from `vars`, one call per type.
    fn sets(&mut self, vars: &[&Variable], extreme: f64) {
        if vars.is_empty() {
            return;
        }
        let n = self.rng.random_range(1..=3.min(vars.len()));
        let chosen: Vec<Variable> = vars
            .choose_multiple(&mut self.rng, n)
            .map(|v| (*v).clone())
            .collect();
        for ty in [VarType::Real, VarType::Integer, VarType::Boolean] {
            let mut vrs = Vec::new();
            let mut vals = Vec::new();
            for v in chosen.iter().filter(|v| v.ty == ty) {
                vrs.push(v.vr);
                let x = self.value(v, extreme);
                vals.push(x);
            }
            if !vrs.is_empty() {
                self.calls.push(Call::Set {
                    ty,
                    vrs,
                    vals,
                    arrays: Arrays::Exact,
                });
            }
        }
    }

    fn settable_instantiated(v: &Variable) -> bool {
        v.variability != Variability::Constant
            && v.causality != Causality::Independent
            && (v.causality == Causality::Input || matches!(v.initial(), "exact" | "approx"))
    }

    fn settable_init(v: &Variable) -> bool {
        v.variability != Variability::Constant
            && v.causality != Causality::Independent
            && (v.causality == Causality::Input || v.initial() == "exact")
    }

    fn settable_running(v: &Variable) -> bool {
        v.causality == Causality::Input
            || (v.causality == Causality::Parameter && v.variability == Variability::Tunable)
    }

    fn settable_ct(v: &Variable) -> bool {
        v.causality == Causality::Input
            && v.ty == VarType::Real
            && v.variability == Variability::Continuous
    }

    fn step_size(&mut self) -> f64 {
        let d = self.md.default_step.unwrap_or(1e-3);
        match self.rng.random_range(0..10) {
            0..6 => d,
            6..9 => 10f64.powf(self.rng.random_range(-4.0..-1.0)),
            _ => *[0.5, 1.0].choose(&mut self.rng).unwrap_or(&1.0),
        }
    }

    fn instantiate(&mut self) {
        self.calls.push(Call::Instantiate {
            ty: if self.cs { 1 } else { 0 },
            name: Name::Good,
            guid: Guid::Good,
            resource: if self.rng.random_bool(0.9) {
                Resource::Good
            } else {
                Resource::Null
            },
            callbacks: Cb::Good,
            logging: self.rng.random_bool(0.3),
            event_mode: false,
            // A permission FMI 3.0 Co-Simulation must accept (and need not use).
            early_return: self.md.fmi3 && self.cs && self.rng.random_bool(0.3),
        });
    }

    fn bad_instantiate(&mut self) {
        let ty = if self.cs { 1 } else { 0 };
        let mut c = Call::Instantiate {
            ty,
            name: Name::Good,
            guid: Guid::Good,
            resource: Resource::Good,
            callbacks: Cb::Good,
            logging: false,
            event_mode: false,
            early_return: false,
        };
        if let Call::Instantiate {
            ty,
            name,
            guid,
            resource,
            callbacks,
            event_mode,
            ..
        } = &mut c
        {
            let kinds = if self.md.fmi3 { 10 } else { 9 };
            match self.rng.random_range(0..kinds) {
                // FMI 3.0: Event Mode in Co-Simulation, which these FMUs declare they lack.
                9 => {
                    *ty = 1;
                    *event_mode = true;
                }
                0 => *name = Name::Null,
                1 => *name = Name::Empty,
                2 | 3 => *name = Name::Blank(BLANKS.choose(&mut self.rng).copied().unwrap_or(" ")),
                4 => {
                    *guid = *[Guid::Null, Guid::Wrong]
                        .choose(&mut self.rng)
                        .unwrap_or(&Guid::Wrong)
                }
                5 => {
                    *callbacks = *[Cb::Null, Cb::NoLogger]
                        .choose(&mut self.rng)
                        .unwrap_or(&Cb::Null)
                }
                6 => *ty = *[2, -1, 1000].choose(&mut self.rng).unwrap_or(&2),
                7 => {
                    // The interface the FMU does not have, if any.
                    *ty = match (&self.md.me, &self.md.cs) {
                        (None, _) => 0,
                        (_, None) => 1,
                        _ => 2,
                    }
                }
                _ => {
                    *resource =
                        Resource::Text(RESOURCES.choose(&mut self.rng).copied().unwrap_or(""))
                }
            }
        }
        self.calls.push(c);
    }

    /// Instantiate, optional parameters, SetupExperiment (with a stop time if `stop`),
    /// initialization with the output reads around ExitInitializationMode.
    fn setup(&mut self, stop: bool) {
        self.instantiate();
        if self.rng.random_bool(0.15) {
            self.calls.push(Call::SetDebugLogging {
                on: true,
                cats: Some(if self.rng.random_bool(0.5) {
                    vec![]
                } else {
                    vec!["logAll".into()]
                }),
                n: 0,
            });
        }
        let vars = self.vars(Self::settable_instantiated);
        for _ in 0..self.rng.random_range(0..3) {
            self.sets(&vars, 0.1);
        }
        self.h = self.step_size();
        let start = if self.rng.random_bool(0.2) {
            self.rng.random_range(0.0..10.0)
        } else {
            0.0
        };
        let stop = stop.then(|| start + self.h * self.rng.random_range(1..20) as f64);
        self.calls.push(Call::SetupExperiment {
            tol: self.rng.random_bool(0.5).then_some(1e-6),
            start,
            stop,
        });
        self.calls.push(Call::EnterInit);
        let vars = self.vars(Self::settable_init);
        if self.rng.random_bool(0.3) {
            self.sets(&vars, 0.1);
        }
        let outs = self.md.real_outputs();
        if !outs.is_empty() {
            self.calls.push(Call::Get {
                ty: VarType::Real,
                vrs: outs.clone(),
                arrays: Arrays::Exact,
            });
        }
        self.calls.push(Call::ExitInit);
        if !outs.is_empty() {
            self.calls.push(Call::Get {
                ty: VarType::Real,
                vrs: outs,
                arrays: Arrays::Exact,
            });
        }
        if !self.cs {
            self.calls.push(Call::EventIteration);
        }
    }

    /// A legal prefix: 0 Instantiate only, 1 up to initialization, 2 initialized, 3 a few steps.
    fn prefix(&mut self, upto: u32) {
        match upto {
            0 => self.instantiate(),
            1 => {
                self.instantiate();
                self.calls.push(Call::SetupExperiment {
                    tol: None,
                    start: 0.0,
                    stop: None,
                });
                self.calls.push(Call::EnterInit);
            }
            2 => self.setup(false),
            _ => {
                let stop = self.rng.random_bool(0.3);
                self.setup(stop);
                let n = self.rng.random_range(1..6);
                self.ops(n);
            }
        }
    }

    /// Some reads and a step or two after a disturbance, then the end.
    fn tail(&mut self) {
        self.calls.push(Call::Get {
            ty: VarType::Real,
            vrs: self.all_vrs(VarType::Real),
            arrays: Arrays::Exact,
        });
        let n = self.rng.random_range(0..4);
        self.ops(n);
        self.end();
    }

    fn end(&mut self) {
        if self.rng.random_bool(0.9) {
            self.calls.push(Call::Terminate);
        }
        self.calls.push(Call::FreeInstance);
    }

    fn step(&mut self) -> Call {
        if self.cs {
            Call::DoStep {
                t: TimeArg::Current,
                h: self.h,
                no_prior: 1,
            }
        } else {
            Call::MeStep { h: self.h }
        }
    }

    /// Legal operations on an initialized instance.
    fn ops(&mut self, n: usize) {
        let states = if self.cs { &self.md.cs } else { &self.md.me };
        let states = states.clone();
        let can_state = states.as_ref().is_some_and(|i| i.can_get_and_set_state);
        let can_ser = states.as_ref().is_some_and(|i| i.can_serialize_state);
        let dd = states.as_ref().is_some_and(|i| i.directional_derivative);
        for _ in 0..n {
            match self.rng.random_range(0..100) {
                0..40 => {
                    let s = self.step();
                    self.calls.push(s);
                }
                40..55 => {
                    let md = self.md;
                    let vars = if self.cs {
                        self.vars(Self::settable_running)
                    } else if md.fmi3 {
                        // FMI 3.0.2 lets fmi3SetFloat64 set continuous states in
                        // Continuous-Time Mode too.
                        self.vars(|v| Self::settable_ct(v) || md.is_state(v.vr))
                    } else {
                        self.vars(Self::settable_ct)
                    };
                    self.sets(&vars, 0.05);
                }
                55..65 => self.calls.push(Call::Get {
                    ty: VarType::Real,
                    vrs: self.all_vrs(VarType::Real),
                    arrays: Arrays::Exact,
                }),
                65..70 => {
                    let ty = if self.rng.random_bool(0.5) {
                        VarType::Integer
                    } else {
                        VarType::Boolean
                    };
                    let vrs = self.all_vrs(ty);
                    if !vrs.is_empty() {
                        self.calls.push(Call::Get {
                            ty,
                            vrs,
                            arrays: Arrays::Exact,
                        });
                    }
                }
                70..82 if can_state => {
                    let slot = self.rng.random_range(0..3);
                    match self.rng.random_range(0..5) {
                        0 | 1 => self.calls.push(Call::GetState {
                            slot,
                            null_out: false,
                        }),
                        2 => self.calls.push(Call::SetState { slot }),
                        3 if can_ser => {
                            self.calls.push(Call::GetState {
                                slot,
                                null_out: false,
                            });
                            self.calls.push(Call::SerializedSize {
                                slot,
                                null_out: false,
                            });
                            self.calls.push(Call::Serialize {
                                slot,
                                buf: 0,
                                short: 0,
                            });
                            let to = self.rng.random_range(0..3);
                            self.calls.push(Call::Deserialize {
                                buf: 0,
                                slot: to,
                                tamper: None,
                                null_bytes: false,
                            });
                            self.calls.push(Call::SetState { slot: to });
                            if self.rng.random_bool(0.5) {
                                self.calls.push(Call::RoundTrip);
                            }
                        }
                        _ => self.calls.push(Call::FreeState { slot }),
                    }
                }
                82..87 => {
                    self.calls.push(Call::Reset);
                    let vars = self.vars(Self::settable_instantiated);
                    self.sets(&vars, 0.1);
                    self.calls.push(Call::SetupExperiment {
                        tol: None,
                        start: 0.0,
                        stop: None,
                    });
                    self.calls.push(Call::EnterInit);
                    self.calls.push(Call::ExitInit);
                    if !self.cs {
                        self.calls.push(Call::EventIteration);
                    }
                }
                87..92 if dd => {
                    let unknowns = self.pick_vrs(|v| {
                        v.ty == VarType::Real
                            && v.variability == Variability::Continuous
                            && (v.causality == Causality::Output || v.derivative_of.is_some())
                    });
                    let md = self.md;
                    let knowns = self.pick_vrs(|v| {
                        v.ty == VarType::Real
                            && (v.causality == Causality::Input || md.is_state(v.vr))
                    });
                    if !unknowns.is_empty() && !knowns.is_empty() {
                        let seed = self.seed();
                        let adjoint = states.as_ref().is_some_and(|i| i.adjoint_derivative)
                            && self.rng.random_bool(0.5);
                        self.calls.push(if adjoint {
                            Call::AdjDeriv {
                                unknowns,
                                knowns,
                                arrays: Arrays::Exact,
                                seed,
                            }
                        } else {
                            Call::DirDeriv {
                                unknowns,
                                knowns,
                                arrays: Arrays::Exact,
                                seed,
                            }
                        });
                    }
                }
                92..96 if self.cs => {
                    let which = *[StatusFn::Status, StatusFn::Real, StatusFn::Boolean]
                        .choose(&mut self.rng)
                        .unwrap_or(&StatusFn::Status);
                    let kind = match which {
                        StatusFn::Real => 2,
                        StatusFn::Boolean => 3,
                        _ => 0,
                    };
                    self.calls.push(Call::GetStatus {
                        which,
                        kind,
                        null_out: false,
                    });
                }
                92..96 => {
                    let kind = *[
                        VecKind::Derivatives,
                        VecKind::EventIndicators,
                        VecKind::States,
                        VecKind::Nominals,
                    ]
                    .choose(&mut self.rng)
                    .unwrap_or(&VecKind::States);
                    self.calls.push(Call::GetVec {
                        kind,
                        n: None,
                        null: false,
                    });
                }
                _ => {
                    let s = self.step();
                    self.calls.push(s);
                }
            }
        }
    }

    fn pick_vrs(&mut self, pick: impl Fn(&Variable) -> bool) -> Vec<u32> {
        let all: Vec<u32> = self
            .md
            .variables
            .iter()
            .filter(|v| pick(v))
            .map(|v| v.vr)
            .collect();
        if all.is_empty() {
            return all;
        }
        let n = self.rng.random_range(1..=all.len().min(4));
        all.choose_multiple(&mut self.rng, n).copied().collect()
    }

    /// A derivative seed: mostly 1, sometimes at the edges of the f64 range.
    fn seed(&mut self) -> f64 {
        if self.rng.random_bool(0.7) {
            1.0
        } else {
            *[f64::MAX, -f64::MAX, 1e308, 1e154, 5e-324, -1e-300, 0.0]
                .choose(&mut self.rng)
                .unwrap_or(&f64::MAX)
        }
    }

    /// Derivative calls that must be refused or answered with finite numbers: unknown value
    /// references (also where the other list is empty), NULL arrays, extreme seeds; and, in
    /// FMI 3.0, a function these FMUs do not serve.
    fn derivative_misuse(&mut self, real: u32, unknown: u32) -> Call {
        let fmi3 = self.md.fmi3;
        let bad = *[unknown, u32::MAX, u32::MAX - 15]
            .choose(&mut self.rng)
            .unwrap_or(&unknown);
        let (unknowns, knowns) = match self.rng.random_range(0..5) {
            // nKnowns = 0 or nUnknowns = 0 with an unknown reference in the other list.
            0 => (vec![bad], vec![]),
            1 => (vec![], vec![bad]),
            2 => (vec![real], vec![bad]),
            3 => (vec![bad, real], vec![real]),
            _ => {
                let u = self.pick_vrs(|v| v.ty == VarType::Real);
                let k = self.pick_vrs(|v| v.ty == VarType::Real);
                (u, k)
            }
        };
        let arrays = *[
            Arrays::Exact,
            Arrays::Exact,
            Arrays::Exact,
            Arrays::NullVr,
            Arrays::NullValues,
        ]
        .choose(&mut self.rng)
        .unwrap_or(&Arrays::Exact);
        let seed = if self.rng.random_bool(0.5) {
            1.0
        } else {
            *[f64::MAX, -f64::MAX, 1e308, f64::NAN, f64::INFINITY]
                .choose(&mut self.rng)
                .unwrap_or(&f64::MAX)
        };
        match self.rng.random_range(0..if fmi3 { 3 } else { 1 }) {
            1 => Call::AdjDeriv {
                unknowns,
                knowns,
                arrays,
                seed,
            },
            2 => Call::Unsupported(self.rng.random_range(0..UNSUPPORTED.len())),
            _ => Call::DirDeriv {
                unknowns,
                knowns,
                arrays,
                seed,
            },
        }
    }

    fn any_var(&mut self, ty: VarType) -> Option<u32> {
        self.all_vrs(ty).choose(&mut self.rng).copied()
    }

    /// A targeted misuse call.
    fn misuse(&mut self) -> Call {
        let real = self.any_var(VarType::Real).unwrap_or(0);
        let unknown = self.md.unknown_vr();
        let huge = *[1usize << 31, 1usize << 40, usize::MAX, usize::MAX / 8 + 1]
            .choose(&mut self.rng)
            .unwrap_or(&usize::MAX);
        let nx = self.md.states();
        let nz = self.md.event_indicators;
        let ty = *[VarType::Real, VarType::Integer, VarType::Boolean]
            .choose(&mut self.rng)
            .unwrap_or(&VarType::Real);
        match self.rng.random_range(0..24) {
            0 => {
                let inner = self.random_call();
                Call::NullComponent(Box::new(inner))
            }
            1 => Call::Get {
                ty,
                vrs: vec![real],
                arrays: if self.rng.random_bool(0.5) {
                    Arrays::NullVr
                } else {
                    Arrays::NullValues
                },
            },
            2 => Call::Set {
                ty,
                vrs: vec![real],
                vals: vec![0.0],
                arrays: if self.rng.random_bool(0.5) {
                    Arrays::NullVr
                } else {
                    Arrays::NullValues
                },
            },
            3 => Call::Get {
                ty,
                vrs: vec![unknown],
                arrays: Arrays::Huge(huge),
            },
            4 => Call::Set {
                ty,
                vrs: vec![u32::MAX],
                vals: vec![1.0],
                arrays: Arrays::Huge(huge),
            },
            5 => Call::Get {
                ty,
                vrs: vec![*[unknown, u32::MAX]
                    .choose(&mut self.rng)
                    .unwrap_or(&unknown)],
                arrays: Arrays::Exact,
            },
            6 => {
                // Type mismatch: a Real value reference through the Integer/Boolean functions.
                Call::Get {
                    ty: if self.rng.random_bool(0.5) {
                        VarType::Integer
                    } else {
                        VarType::Boolean
                    },
                    vrs: vec![real],
                    arrays: Arrays::Exact,
                }
            }
            7 => {
                let reals: Vec<Variable> = self
                    .vars(|v| v.ty == VarType::Real && v.causality != Causality::Independent)
                    .into_iter()
                    .cloned()
                    .collect();
                let Some(v) = reals.choose(&mut self.rng).cloned() else {
                    return Call::TypesPlatformVersion;
                };
                // Non-finite or out of the declared range.
                let (lo, hi) = v.range();
                let mut c: Vec<f64> = NON_FINITE.to_vec();
                if lo.is_finite() {
                    c.push(lo - 1.0 - lo.abs());
                }
                if hi.is_finite() {
                    c.push(hi + 1.0 + hi.abs());
                }
                Call::Set {
                    ty: VarType::Real,
                    vrs: vec![v.vr],
                    vals: vec![*c.choose(&mut self.rng).unwrap_or(&f64::NAN)],
                    arrays: Arrays::Exact,
                }
            }
            8 => Call::GetState {
                slot: 0,
                null_out: true,
            },
            9 => Call::SerializedSize {
                slot: 0,
                null_out: true,
            },
            10 => Call::Serialize {
                slot: 0,
                buf: 1,
                short: self.rng.random_range(1..40),
            },
            11 => Call::Deserialize {
                buf: 1,
                slot: 1,
                tamper: None,
                null_bytes: true,
            },
            12 => Call::GetStatus {
                which: *[
                    StatusFn::Status,
                    StatusFn::Real,
                    StatusFn::Integer,
                    StatusFn::Boolean,
                    StatusFn::String,
                ]
                .choose(&mut self.rng)
                .unwrap_or(&StatusFn::Status),
                kind: *[-1, 4, 99, 0, 1, 2, 3].choose(&mut self.rng).unwrap_or(&99),
                null_out: self.rng.random_bool(0.5),
            },
            13 => Call::DoStep {
                t: TimeArg::Current,
                h: self.h,
                no_prior: *[2, -1, 0].choose(&mut self.rng).unwrap_or(&2),
            },
            14 => Call::SetDebugLogging {
                on: true,
                cats: if self.rng.random_bool(0.5) {
                    None
                } else {
                    Some(vec!["noSuchCategory".into(), String::new()])
                },
                n: 3,
            },
            15 => self.derivative_misuse(real, unknown),
            16 => Call::GetVec {
                kind: *[
                    VecKind::Derivatives,
                    VecKind::EventIndicators,
                    VecKind::States,
                    VecKind::Nominals,
                ]
                .choose(&mut self.rng)
                .unwrap_or(&VecKind::States),
                n: Some(
                    *[nx + 1, nx.saturating_sub(1), nz + 1, 0]
                        .choose(&mut self.rng)
                        .unwrap_or(&0),
                ),
                null: self.rng.random_bool(0.3),
            },
            17 => Call::SetStates {
                n: Some(
                    *[nx + 1, nx.saturating_sub(1), nx]
                        .choose(&mut self.rng)
                        .unwrap_or(&nx),
                ),
                val: Some(
                    *[f64::NAN, f64::INFINITY, 1e300, 0.0]
                        .choose(&mut self.rng)
                        .unwrap_or(&f64::NAN),
                ),
            },
            18 => Call::NewDiscreteStates { null: true },
            19 => Call::CompletedIntegratorStep { null_out: true },
            20 => Call::SetTime(
                *[TimeArg::Plus(-1.0), TimeArg::Abs(-1e300)]
                    .choose(&mut self.rng)
                    .unwrap_or(&TimeArg::Plus(-1.0)),
            ),
            21 => Call::SetString {
                vrs: vec![*[real, unknown].choose(&mut self.rng).unwrap_or(&real)],
                null_strings: self.rng.random_bool(0.5),
            },
            22 => Call::GetOutputDerivatives {
                vrs: vec![real],
                order: 1,
            },
            _ => Call::SetInputDerivatives {
                vrs: vec![real],
                order: *[1, 0, -1].choose(&mut self.rng).unwrap_or(&1),
            },
        }
    }

    /// Any FMI function with plausible arguments, regardless of the state of the instance.
    fn random_call(&mut self) -> Call {
        let ty = *[VarType::Real, VarType::Integer, VarType::Boolean]
            .choose(&mut self.rng)
            .unwrap_or(&VarType::Real);
        let slot = self.rng.random_range(0..3);
        match self.rng.random_range(0..34) {
            0 => Call::SetupExperiment {
                tol: None,
                start: 0.0,
                stop: self.rng.random_bool(0.3).then_some(0.05),
            },
            1 => Call::EnterInit,
            2 => Call::ExitInit,
            3 => Call::Terminate,
            4 => Call::Reset,
            5 | 6 => {
                let vrs = self.all_vrs(ty);
                Call::Get {
                    ty,
                    vrs,
                    arrays: Arrays::Exact,
                }
            }
            7 | 8 => {
                let vars: Vec<Variable> = self
                    .vars(|v| v.ty == ty && v.causality != Causality::Independent)
                    .into_iter()
                    .cloned()
                    .collect();
                let Some(v) = vars.choose(&mut self.rng).cloned() else {
                    return Call::TypesPlatformVersion;
                };
                let x = self.value(&v, 0.1);
                Call::Set {
                    ty,
                    vrs: vec![v.vr],
                    vals: vec![x],
                    arrays: Arrays::Exact,
                }
            }
            9 => Call::GetState {
                slot,
                null_out: false,
            },
            10 => Call::SetState { slot },
            11 => Call::FreeState { slot },
            12 => Call::SerializedSize {
                slot,
                null_out: false,
            },
            13 => Call::Serialize {
                slot,
                buf: slot,
                short: 0,
            },
            14 => Call::Deserialize {
                buf: slot,
                slot: self.rng.random_range(0..3),
                tamper: None,
                null_bytes: false,
            },
            15 => {
                let u = self.pick_vrs(|v| v.ty == VarType::Real);
                let k = self.pick_vrs(|v| v.ty == VarType::Real);
                let seed = self.seed();
                if self.md.fmi3 && self.rng.random_bool(0.5) {
                    Call::AdjDeriv {
                        unknowns: u,
                        knowns: k,
                        arrays: Arrays::Exact,
                        seed,
                    }
                } else {
                    Call::DirDeriv {
                        unknowns: u,
                        knowns: k,
                        arrays: Arrays::Exact,
                        seed,
                    }
                }
            }
            16 => Call::EnterEventMode,
            17 => Call::NewDiscreteStates { null: false },
            18 => Call::EnterCT,
            19 => Call::CompletedIntegratorStep { null_out: false },
            20 => Call::SetTime(TimeArg::Plus(self.h)),
            21 => Call::SetStates { n: None, val: None },
            22 => Call::GetVec {
                kind: *[
                    VecKind::Derivatives,
                    VecKind::EventIndicators,
                    VecKind::States,
                    VecKind::Nominals,
                ]
                .choose(&mut self.rng)
                .unwrap_or(&VecKind::States),
                n: None,
                null: false,
            },
            23 | 24 => Call::DoStep {
                t: TimeArg::Current,
                h: self.h,
                no_prior: 1,
            },
            25 => Call::MeStep { h: self.h },
            26 => Call::CancelStep,
            27 => Call::GetStatus {
                which: StatusFn::Status,
                kind: self.rng.random_range(0..4),
                null_out: false,
            },
            28 => Call::GetStatus {
                which: *[
                    StatusFn::Real,
                    StatusFn::Integer,
                    StatusFn::Boolean,
                    StatusFn::String,
                ]
                .choose(&mut self.rng)
                .unwrap_or(&StatusFn::Real),
                kind: self.rng.random_range(0..4),
                null_out: false,
            },
            29 => Call::SetDebugLogging {
                on: self.rng.random_bool(0.5),
                cats: Some(vec!["logAll".into()]),
                n: 1,
            },
            30 => Call::EventIteration,
            31 if self.md.fmi3 && self.rng.random_bool(0.5) => {
                Call::Unsupported(self.rng.random_range(0..UNSUPPORTED.len()))
            }
            31 => Call::TypesPlatformVersion,
            32 => {
                let real = self.all_vrs(VarType::Real);
                let vrs = real
                    .choose(&mut self.rng)
                    .map(|v| vec![*v])
                    .unwrap_or_default();
                Call::SetInputDerivatives { vrs, order: 1 }
            }
            _ => {
                if self.rng.random_bool(0.5) {
                    Call::FreeInstance
                } else {
                    self.cs = !self.cs && self.md.cs.is_some() || self.md.me.is_none();
                    Call::Instantiate {
                        ty: if self.cs { 1 } else { 0 },
                        name: Name::Good,
                        guid: Guid::Good,
                        resource: Resource::Good,
                        callbacks: Cb::Good,
                        logging: false,
                        event_mode: false,
                        early_return: false,
                    }
                }
            }
        }
    }

    /// Non-finite times and step sizes, at setup or after initialization.
    fn non_finite(&mut self) {
        let bad = *NON_FINITE.choose(&mut self.rng).unwrap_or(&f64::NAN);
        match self.rng.random_range(0..3) {
            0 => {
                // In SetupExperiment.
                self.instantiate();
                let (tol, start, stop) = match self.rng.random_range(0..3) {
                    0 => (None, bad, None),
                    1 => (None, 0.0, Some(bad)),
                    _ => (Some(bad), 0.0, None),
                };
                self.calls.push(Call::SetupExperiment { tol, start, stop });
                self.calls.push(Call::EnterInit);
                self.calls.push(Call::ExitInit);
                if !self.cs {
                    self.calls.push(Call::EventIteration);
                }
            }
            _ => {
                let stop = self.rng.random_bool(0.3);
                self.setup(stop);
                let n = self.rng.random_range(0..4);
                self.ops(n);
                if self.cs {
                    let (t, h) = match self.rng.random_range(0..3) {
                        0 => (TimeArg::Abs(bad), self.h),
                        1 => (TimeArg::Current, bad),
                        _ => (TimeArg::Abs(bad), bad),
                    };
                    self.calls.push(Call::DoStep { t, h, no_prior: 1 });
                } else {
                    self.calls.push(Call::SetTime(TimeArg::Abs(bad)));
                    if self.rng.random_bool(0.5) {
                        self.calls.push(Call::EventIteration);
                    }
                }
            }
        }
        let n = self.rng.random_range(1..4);
        self.ops(n);
        self.end();
    }

    /// Huge or tiny steps, time jumps and extreme (in-range) parameters.
    fn huge(&mut self) {
        let extreme_params = self.rng.random_bool(0.5);
        self.instantiate();
        if extreme_params {
            let vars = self.vars(|v| {
                Self::settable_instantiated(v)
                    && v.causality == Causality::Parameter
                    && v.ty != VarType::Boolean
            });
            for _ in 0..self.rng.random_range(1..3) {
                self.sets(&vars, 1.0);
            }
        }
        self.h = self.step_size();
        self.calls.push(Call::SetupExperiment {
            tol: None,
            start: 0.0,
            stop: None,
        });
        self.calls.push(Call::EnterInit);
        self.calls.push(Call::ExitInit);
        if !self.cs {
            self.calls.push(Call::EventIteration);
        }
        if !extreme_params {
            let big = *[1e5, 1e9, 1e12, 1e300, f64::MAX, 5e-324, 1e-300]
                .choose(&mut self.rng)
                .unwrap_or(&1e12);
            if self.cs {
                self.calls.push(Call::DoStep {
                    t: TimeArg::Current,
                    h: big,
                    no_prior: 1,
                });
            } else {
                self.calls.push(Call::SetTime(TimeArg::Abs(big)));
                self.calls.push(Call::EventIteration);
            }
        }
        let n = self.rng.random_range(1..5);
        self.ops(n);
        self.calls.push(Call::Get {
            ty: VarType::Real,
            vrs: self.all_vrs(VarType::Real),
            arrays: Arrays::Exact,
        });
        self.end();
    }

    /// A serialized state, tampered with (checksum recomputed), deserialized and restored.
    fn tampered(&mut self) {
        self.setup(false);
        let n = self.rng.random_range(0..4);
        self.ops(n);
        self.calls.push(Call::GetState {
            slot: 0,
            null_out: false,
        });
        self.calls.push(Call::Serialize {
            slot: 0,
            buf: 0,
            short: 0,
        });
        let tamper = match self.rng.random_range(0..13) {
            10..13 => Tamper::ModelBytes {
                at: self.rng.random_range(0..4096),
                x: *[
                    f64::NAN,
                    f64::INFINITY,
                    1e308,
                    -1e308,
                    0.0,
                    -0.0,
                    5e-324,
                    1e19,
                    -3.7,
                    0.5,
                    123.456,
                ]
                .choose(&mut self.rng)
                .unwrap_or(&f64::NAN),
            },
            0 => Tamper::Time(
                *[f64::NAN, f64::INFINITY, -1.0, 1e300, f64::NEG_INFINITY]
                    .choose(&mut self.rng)
                    .unwrap_or(&f64::NAN),
            ),
            1..6 => {
                let all: Vec<Variable> = self
                    .md
                    .variables
                    .iter()
                    .filter(|v| v.ty != VarType::String)
                    .cloned()
                    .collect();
                let v = all.choose(&mut self.rng).cloned();
                let (vr, range) = v.map_or((0, (f64::NEG_INFINITY, f64::INFINITY)), |v| {
                    (v.vr, v.range())
                });
                let mut c = vec![f64::NAN, f64::INFINITY, -1.0, 0.0, 1e-300, 1e300, -1e300];
                if range.0.is_finite() {
                    c.push(range.0 - 1.0 - range.0.abs());
                }
                if range.1.is_finite() {
                    c.push(range.1 + 1.0 + range.1.abs());
                }
                Tamper::Value {
                    vr,
                    v: *c.choose(&mut self.rng).unwrap_or(&f64::NAN),
                }
            }
            6 => Tamper::StateTag(self.rng.random_range(0..=255)),
            7 | 8 => {
                let k = self.rng.random_range(1..5);
                Tamper::Flip(
                    (0..k)
                        .map(|_| {
                            (
                                self.rng.random_range(0..4096),
                                1u8 << self.rng.random_range(0..8),
                            )
                        })
                        .collect(),
                )
            }
            _ => {
                if self.rng.random_bool(0.5) {
                    Tamper::Truncate(self.rng.random_range(0..200))
                } else {
                    Tamper::Append(vec![0xff; self.rng.random_range(1..16)])
                }
            }
        };
        self.calls.push(Call::Deserialize {
            buf: 0,
            slot: 1,
            tamper: Some(tamper),
            null_bytes: false,
        });
        self.calls.push(Call::SetState { slot: 1 });
        self.calls.push(Call::RoundTrip);
        self.calls.push(Call::Get {
            ty: VarType::Real,
            vrs: self.all_vrs(VarType::Real),
            arrays: Arrays::Exact,
        });
        let s = self.step();
        self.calls.push(s);
        self.calls.push(Call::Get {
            ty: VarType::Real,
            vrs: self.all_vrs(VarType::Real),
            arrays: Arrays::Exact,
        });
        let n = self.rng.random_range(0..3);
        self.ops(n);
        self.end();
    }
}
