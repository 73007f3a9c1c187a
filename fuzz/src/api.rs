//! The FMI 2.0 C ABI as the fuzzer calls it: the function table of one library, the callbacks
//! (a logger that counts messages, also for FMI 3.0's, api3.rs), and arrays that end right before
//! an inaccessible page.
#![allow(non_snake_case)]

use std::ffi::{c_char, c_int, c_uint, c_void, CStr};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

pub type Component = *mut c_void;
pub type State = *mut c_void;
pub type Vr = c_uint;
pub type Status = c_int;

pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;
pub const PENDING: Status = 5;

/// A status by its name (FMI 3.0 numbers them as FMI 2.0 does, without Pending).
pub fn status_name(s: Status) -> String {
    match s {
        OK => "OK".into(),
        WARNING => "Warning".into(),
        DISCARD => "Discard".into(),
        ERROR => "Error".into(),
        FATAL => "Fatal".into(),
        PENDING => "Pending".into(),
        s => format!("invalid status {s}"),
    }
}

/// OK or Warning: the call was accepted.
pub fn accepted(s: Status) -> bool {
    s == OK || s == WARNING
}

/// The logger as it is received. FMI declares it variadic; the FMUs pass no variadic arguments
/// for a message without format directives, and on the x86_64 and aarch64 Linux ABIs a
/// variadic call with only the fixed arguments reaches a function with those parameters.
pub type Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char);
pub type Allocate = unsafe extern "C" fn(usize, usize) -> *mut c_void;
pub type Free = unsafe extern "C" fn(*mut c_void);
pub type StepFinished = unsafe extern "C" fn(*mut c_void, Status);

#[repr(C)]
pub struct Callbacks {
    pub logger: Option<Logger>,
    pub allocate: Option<Allocate>,
    pub free: Option<Free>,
    pub step_finished: Option<StepFinished>,
    pub env: *mut c_void,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct EventInfo {
    pub new_discrete_states_needed: c_int,
    pub terminate_simulation: c_int,
    pub nominals_changed: c_int,
    pub values_changed: c_int,
    pub next_event_time_defined: c_int,
    pub next_event_time: f64,
}

static LOGGED: AtomicUsize = AtomicUsize::new(0);
static LAST: Mutex<Vec<String>> = Mutex::new(Vec::new());

/// Number of messages logged so far (by any instance of this process).
pub fn logged() -> usize {
    LOGGED.load(Ordering::SeqCst)
}

/// The last messages logged (at most 4).
pub fn last_messages() -> Vec<String> {
    LAST.lock().map(|v| v.clone()).unwrap_or_default()
}

fn text(p: *const c_char) -> String {
    if p.is_null() {
        return "<NULL>".into();
    }
    // SAFETY: the FMI standard makes every string argument of the logger NUL-terminated.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

unsafe extern "C" fn log_message(
    _env: *mut c_void,
    _name: *const c_char,
    status: Status,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the FMI 2.0 standard makes the strings NUL-terminated (or NULL, handled).
    unsafe { record_message(status, category, message) }
}

/// Count and keep one message of either version's logger.
///
/// # Safety
/// `category` and `message` are NULL or NUL-terminated strings.
pub unsafe fn record_message(status: Status, category: *const c_char, message: *const c_char) {
    LOGGED.fetch_add(1, Ordering::SeqCst);
    let line = format!(
        "[{}] {}: {}",
        status_name(status),
        text(category),
        text(message)
    );
    if let Ok(mut v) = LAST.lock() {
        if v.len() >= 4 {
            v.remove(0);
        }
        v.push(line);
    }
}

unsafe extern "C" fn allocate(n: usize, size: usize) -> *mut c_void {
    // SAFETY: calloc is callable with any arguments; it returns NULL on overflow or failure.
    unsafe { libc::calloc(n, size) }
}

unsafe extern "C" fn free(p: *mut c_void) {
    // SAFETY: p came from `allocate` (calloc) or is NULL, as fmi2CallbackFreeMemory requires.
    unsafe { libc::free(p) }
}

/// The callbacks the fuzzer passes, with or without the logger.
pub fn callbacks(with_logger: bool) -> Callbacks {
    Callbacks {
        logger: if with_logger { Some(log_message) } else { None },
        allocate: Some(allocate),
        free: Some(free),
        step_finished: None,
        env: std::ptr::null_mut(),
    }
}

macro_rules! table {
    ($($name:ident : fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// The 44 functions of one FMU library.
        pub struct Api {
            _lib: libloading::Library,
            $(pub $name: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
        }

        impl Api {
            /// Load every fmi2 symbol of the shared library at `path`.
            pub fn load(path: &Path) -> Result<Api, String> {
                // SAFETY: loading an FMU's library runs its initialisers; that is what testing
                // the FMU means.
                let lib = unsafe { libloading::Library::new(path) }
                    .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
                $(
                    // SAFETY: the symbol has this signature by the FMI 2.0 standard (fmi2Functions.h).
                    let $name = *unsafe {
                        lib.get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>(
                            concat!(stringify!($name), "\0").as_bytes(),
                        )
                    }
                    .map_err(|e| format!("{}: missing symbol {}: {e}", path.display(), stringify!($name)))?;
                )*
                Ok(Api { _lib: lib, $($name,)* })
            }
        }
    };
}

table! {
    fmi2GetTypesPlatform: fn() -> *const c_char;
    fmi2GetVersion: fn() -> *const c_char;
    fmi2SetDebugLogging: fn(Component, c_int, usize, *const *const c_char) -> Status;
    fmi2Instantiate: fn(*const c_char, c_int, *const c_char, *const c_char, *const Callbacks, c_int, c_int) -> Component;
    fmi2FreeInstance: fn(Component);
    fmi2SetupExperiment: fn(Component, c_int, f64, f64, c_int, f64) -> Status;
    fmi2EnterInitializationMode: fn(Component) -> Status;
    fmi2ExitInitializationMode: fn(Component) -> Status;
    fmi2Terminate: fn(Component) -> Status;
    fmi2Reset: fn(Component) -> Status;
    fmi2GetReal: fn(Component, *const Vr, usize, *mut f64) -> Status;
    fmi2GetInteger: fn(Component, *const Vr, usize, *mut c_int) -> Status;
    fmi2GetBoolean: fn(Component, *const Vr, usize, *mut c_int) -> Status;
    fmi2GetString: fn(Component, *const Vr, usize, *mut *const c_char) -> Status;
    fmi2SetReal: fn(Component, *const Vr, usize, *const f64) -> Status;
    fmi2SetInteger: fn(Component, *const Vr, usize, *const c_int) -> Status;
    fmi2SetBoolean: fn(Component, *const Vr, usize, *const c_int) -> Status;
    fmi2SetString: fn(Component, *const Vr, usize, *const *const c_char) -> Status;
    fmi2GetFMUstate: fn(Component, *mut State) -> Status;
    fmi2SetFMUstate: fn(Component, State) -> Status;
    fmi2FreeFMUstate: fn(Component, *mut State) -> Status;
    fmi2SerializedFMUstateSize: fn(Component, State, *mut usize) -> Status;
    fmi2SerializeFMUstate: fn(Component, State, *mut c_char, usize) -> Status;
    fmi2DeSerializeFMUstate: fn(Component, *const c_char, usize, *mut State) -> Status;
    fmi2GetDirectionalDerivative: fn(Component, *const Vr, usize, *const Vr, usize, *const f64, *mut f64) -> Status;
    fmi2EnterEventMode: fn(Component) -> Status;
    fmi2NewDiscreteStates: fn(Component, *mut EventInfo) -> Status;
    fmi2EnterContinuousTimeMode: fn(Component) -> Status;
    fmi2CompletedIntegratorStep: fn(Component, c_int, *mut c_int, *mut c_int) -> Status;
    fmi2SetTime: fn(Component, f64) -> Status;
    fmi2SetContinuousStates: fn(Component, *const f64, usize) -> Status;
    fmi2GetDerivatives: fn(Component, *mut f64, usize) -> Status;
    fmi2GetEventIndicators: fn(Component, *mut f64, usize) -> Status;
    fmi2GetContinuousStates: fn(Component, *mut f64, usize) -> Status;
    fmi2GetNominalsOfContinuousStates: fn(Component, *mut f64, usize) -> Status;
    fmi2SetRealInputDerivatives: fn(Component, *const Vr, usize, *const c_int, *const f64) -> Status;
    fmi2GetRealOutputDerivatives: fn(Component, *const Vr, usize, *const c_int, *mut f64) -> Status;
    fmi2DoStep: fn(Component, f64, f64, c_int) -> Status;
    fmi2CancelStep: fn(Component) -> Status;
    fmi2GetStatus: fn(Component, c_int, *mut Status) -> Status;
    fmi2GetRealStatus: fn(Component, c_int, *mut f64) -> Status;
    fmi2GetIntegerStatus: fn(Component, c_int, *mut c_int) -> Status;
    fmi2GetBooleanStatus: fn(Component, c_int, *mut c_int) -> Status;
    fmi2GetStringStatus: fn(Component, c_int, *mut *const c_char) -> Status;
}

fn page() -> usize {
    // SAFETY: sysconf has no preconditions.
    let p = unsafe { libc::sysconf(libc::_SC_PAGESIZE) };
    if p > 0 {
        p as usize
    } else {
        4096
    }
}

/// An array of exactly `len` elements followed by an inaccessible page, so that a read or
/// write past its end is a SIGSEGV at the culprit instead of silent corruption.
pub struct Guarded<T: Copy> {
    base: *mut c_void,
    total: usize,
    data: *mut T,
    len: usize,
}

impl<T: Copy> Guarded<T> {
    pub fn new(values: &[T]) -> Guarded<T> {
        let size = std::mem::size_of_val(values);
        let pg = page();
        let data_pages = size.div_ceil(pg).max(1);
        let total = (data_pages + 1) * pg;
        // SAFETY: an anonymous private mapping with no address hint has no preconditions.
        let base = unsafe {
            libc::mmap(
                std::ptr::null_mut(),
                total,
                libc::PROT_READ | libc::PROT_WRITE,
                libc::MAP_PRIVATE | libc::MAP_ANONYMOUS,
                -1,
                0,
            )
        };
        assert!(base != libc::MAP_FAILED, "mmap of {total} bytes failed");
        let guard = base as usize + data_pages * pg;
        // SAFETY: [guard, guard + pg) lies inside the mapping made above.
        let rc = unsafe { libc::mprotect(guard as *mut c_void, pg, libc::PROT_NONE) };
        assert_eq!(rc, 0, "mprotect of the guard page failed");
        // The element size divides the page size for every type used here, so the end of the
        // data stays aligned.
        let data = (guard - size) as *mut T;
        // SAFETY: `data .. data + len` is inside the writable part of the mapping, aligned, and
        // not aliased by anything else.
        unsafe { std::ptr::copy_nonoverlapping(values.as_ptr(), data, values.len()) };
        Guarded {
            base,
            total,
            data,
            len: values.len(),
        }
    }

    pub fn ptr(&self) -> *const T {
        self.data
    }

    pub fn mut_ptr(&mut self) -> *mut T {
        self.data
    }

    pub fn to_vec(&self) -> Vec<T> {
        // SAFETY: `data` points to `len` initialised elements owned by this mapping.
        unsafe { std::slice::from_raw_parts(self.data, self.len) }.to_vec()
    }
}

impl<T: Copy> Drop for Guarded<T> {
    fn drop(&mut self) {
        // SAFETY: base/total are exactly the mapping made in `new`, unmapped once.
        unsafe { libc::munmap(self.base, self.total) };
    }
}
