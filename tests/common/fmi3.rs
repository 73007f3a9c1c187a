//! The FMI 3.0 archive of an FMU (target/fmu/fmi3/<id>.fmu, packaged on first use from the library
//! the shared helpers built) and its shared library, unzipped and called through its fmi3* C
//! symbols (libloading), with a logger that records every message. For the tests that pass what no
//! safe importer would.
#![allow(dead_code, non_snake_case)]

use fmu_build::registry::Fmu;
use fmu_export::tooling::fmi3::ffi::*;
use std::collections::HashMap;
use std::ffi::CString;
use std::io::Read;
use std::path::PathBuf;
use std::sync::Mutex;

/// `<out>/fmi3/<id>.fmu` of `f`, packaged once per test binary (concurrent tests of one FMU
/// would otherwise write the same temporary file).
pub fn fmu3_path(f: &Fmu) -> Result<PathBuf, String> {
    static DONE: Mutex<Option<HashMap<&'static str, Result<PathBuf, String>>>> = Mutex::new(None);
    let mut done = DONE.lock().unwrap_or_else(|p| p.into_inner());
    let done = done.get_or_insert_with(HashMap::new);
    if let Some(r) = done.get(f.info.name) {
        return r.clone();
    }
    let r = crate::common::library(f).and_then(|lib| {
        let opts = fmu_build::Options::default();
        let platform = opts.build_target()?.platform();
        fmu_build::package(
            f,
            &lib,
            platform,
            fmu_build::FmiVersion::Fmi3,
            &opts.out_dir,
        )
    });
    done.insert(f.info.name, r.clone());
    r
}

pub use fmi_test_harness::{logger3, LogLine3, LogSink3};

/// The all-zero value of an argument: NULL, 0, false, no callback.
pub trait Zero {
    fn zero() -> Self;
}
impl<T> Zero for *mut T {
    fn zero() -> Self {
        std::ptr::null_mut()
    }
}
impl<T> Zero for *const T {
    fn zero() -> Self {
        std::ptr::null()
    }
}
impl<T> Zero for Option<T> {
    fn zero() -> Self {
        None
    }
}
impl Zero for usize {
    fn zero() -> Self {
        0
    }
}
impl Zero for u32 {
    fn zero() -> Self {
        0
    }
}
impl Zero for f64 {
    fn zero() -> Self {
        0.0
    }
}
impl Zero for bool {
    fn zero() -> Self {
        false
    }
}

/// What one call of [`Api3::call_zeroed`] answered.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reply {
    Status(fmi3Status),
    /// A pointer (fmi3GetVersion's string, an fmi3Instance): whether it is NULL.
    Pointer {
        null: bool,
    },
    /// fmi3FreeInstance.
    Nothing,
}

pub trait IntoReply {
    fn reply(self) -> Reply;
}
impl IntoReply for fmi3Status {
    fn reply(self) -> Reply {
        Reply::Status(self)
    }
}
impl<T> IntoReply for *const T {
    fn reply(self) -> Reply {
        Reply::Pointer {
            null: self.is_null(),
        }
    }
}
impl<T> IntoReply for *mut T {
    fn reply(self) -> Reply {
        Reply::Pointer {
            null: self.is_null(),
        }
    }
}
impl IntoReply for () {
    fn reply(self) -> Reply {
        Reply::Nothing
    }
}

/// The instance argument of a zeroed call: `instance` gets the instance, every other the zero.
macro_rules! zeroed_arg {
    (instance, $ty:ty, $inst:expr) => {
        $inst
    };
    ($arg:ident, $ty:ty, $inst:expr) => {
        <$ty as Zero>::zero()
    };
}

/// The struct of every fmi3* function of the table (fmu-export's fmi3/functions.rs), loaded by
/// name, and a call of each by name with zeroed arguments.
macro_rules! api3 {
    ({} $(
        $variant:ident = $cname:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty,
        $interface:ident, [$($state:ident),* $(,)?] => $body:ident;
    )*) => {
        /// The fmi3* functions of one loaded library (kept loaded with its unzipped file).
        pub struct Api3 {
            _lib: libloading::Library,
            _dir: tempfile::TempDir,
            $(pub $cname: unsafe extern "C" fn($($ty),*) -> $ret,)*
        }

        impl Api3 {
            fn from_library(lib: libloading::Library, dir: tempfile::TempDir) -> Result<Api3, String> {
                $(
                    // SAFETY: the symbol has this C signature: the table is checked against the
                    // standard's headers at compile time (fmu-export's fmi3/abi_check.rs).
                    let $cname = *unsafe {
                        lib.get::<unsafe extern "C" fn($($ty),*) -> $ret>(stringify!($cname).as_bytes())
                    }
                    .map_err(|e| format!("{}: {e}", stringify!($cname)))?;
                )*
                Ok(Api3 { _lib: lib, _dir: dir, $($cname,)* })
            }

            /// Call `name` with `inst` as its instance and every other argument zero (NULL
            /// arrays with n = 0, NULL out-pointers, no callbacks).
            ///
            /// # Safety
            /// `inst` is NULL or a live instance of this library; `name` is not fmi3FreeInstance
            /// unless `inst` may be freed.
            #[allow(unused_variables, clippy::unused_unit)]
            pub unsafe fn call_zeroed(&self, name: &str, inst: fmi3Instance) -> Option<Reply> {
                match name {
                    $(stringify!($cname) => {
                        // SAFETY: the caller's contract; all other arguments are NULL or zero,
                        // which the FMU must refuse or accept without dereferencing.
                        let r = unsafe { (self.$cname)($(zeroed_arg!($arg, $ty, inst)),*) };
                        Some(r.reply())
                    })*
                    _ => None,
                }
            }
        }
    };
}
fmu_export::tooling::fmi3::function_table!(api3, {});

impl Api3 {
    /// Unzip the library of `f`'s FMI 3.0 archive and load it.
    pub fn load(f: &Fmu) -> Result<Api3, String> {
        let path = fmu3_path(f)?;
        let platform = fmu_build::Options::default().build_target()?.platform();
        let entry = format!(
            "binaries/{}/{}.{}",
            platform.fmi3_folder, f.info.name, platform.extension
        );
        let file = std::fs::File::open(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut bytes = Vec::new();
        zip.by_name(&entry)
            .map_err(|e| format!("{}: {entry}: {e}", path.display()))?
            .read_to_end(&mut bytes)
            .map_err(|e| format!("{entry}: {e}"))?;
        let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
        let so = dir
            .path()
            .join(format!("{}.{}", f.info.name, platform.extension));
        std::fs::write(&so, bytes).map_err(|e| format!("{}: {e}", so.display()))?;
        // SAFETY: our own FMU library; loading it runs no initialisers with preconditions.
        let lib = unsafe { libloading::Library::new(&so) }
            .map_err(|e| format!("{}: {e}", so.display()))?;
        Api3::from_library(lib, dir)
    }
}

/// The instantiation token of `f`'s FMI 3.0 modelDescription.xml.
pub fn token(f: &Fmu) -> String {
    fmu_export::tooling::fmi3::xml::instantiation_token(f.info).unwrap()
}

/// An FMI 3.0 instance made through [`Api3`] (possibly NULL: instantiation refused), freed on
/// drop. The sink is boxed so that its address, the instanceEnvironment, is stable.
pub struct Raw3<'a> {
    pub api: &'a Api3,
    pub inst: fmi3Instance,
    pub sink: Box<LogSink3>,
    pub fmu: &'a Fmu,
}

impl<'a> Raw3<'a> {
    /// fmi3InstantiateCoSimulation (`cs`) or fmi3InstantiateModelExchange with `token`.
    pub fn with_token(api: &'a Api3, fmu: &'a Fmu, cs: bool, token: &str) -> Raw3<'a> {
        Raw3::instantiate(api, fmu, cs, token, None, false)
    }

    /// Instantiate with every argument chosen: the resource folder (NULL for `None`) and
    /// loggingOn (every log category on).
    pub fn instantiate(
        api: &'a Api3,
        fmu: &'a Fmu,
        cs: bool,
        token: &str,
        resources: Option<&std::path::Path>,
        logging_on: bool,
    ) -> Raw3<'a> {
        let sink = Box::<LogSink3>::default();
        let env = sink.env();
        let name = c"test";
        let token = CString::new(token).unwrap();
        let resources = resources.map(|p| CString::new(p.to_string_lossy().into_owned()).unwrap());
        let res = resources.as_ref().map_or(std::ptr::null(), |r| r.as_ptr());
        // SAFETY: NUL-terminated strings that outlive the call, a logger that lives as long as
        // the sink (the instance is freed before it, in drop).
        let inst = unsafe {
            if cs {
                (api.fmi3InstantiateCoSimulation)(
                    name.as_ptr(),
                    token.as_ptr(),
                    res,
                    false,
                    logging_on,
                    false,
                    false,
                    std::ptr::null(),
                    0,
                    env,
                    Some(logger3()),
                    None,
                )
            } else {
                (api.fmi3InstantiateModelExchange)(
                    name.as_ptr(),
                    token.as_ptr(),
                    res,
                    false,
                    logging_on,
                    env,
                    Some(logger3()),
                )
            }
        };
        Raw3 {
            api,
            inst,
            sink,
            fmu,
        }
    }

    /// Instantiate with the FMU's own token; an error carries the log if that fails.
    pub fn new(api: &'a Api3, fmu: &'a Fmu, cs: bool) -> Result<Raw3<'a>, String> {
        let r = Raw3::with_token(api, fmu, cs, &token(fmu));
        if r.inst.is_null() {
            return Err(format!("instantiation failed: {:?}", r.sink.take()));
        }
        Ok(r)
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.fmu.info.vr_of(name).unwrap() as u32
    }

    /// The messages logged so far (and forget them).
    pub fn log(&self) -> Vec<LogLine3> {
        self.sink.take()
    }

    pub fn init(&self, t0: f64) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe {
            let s = (self.api.fmi3EnterInitializationMode)(self.inst, false, 0.0, t0, false, 0.0);
            if s != fmi3Status::fmi3OK {
                return s;
            }
            (self.api.fmi3ExitInitializationMode)(self.inst)
        }
    }

    pub fn get_f64(&self, vrs: &[u32]) -> (fmi3Status, Vec<f64>) {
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
        (s, out)
    }

    pub fn set_f64(&self, vrs: &[u32], x: &[f64]) -> fmi3Status {
        // SAFETY: a live instance and arrays of the lengths passed.
        unsafe {
            (self.api.fmi3SetFloat64)(self.inst, vrs.as_ptr(), vrs.len(), x.as_ptr(), x.len())
        }
    }

    /// The instance's current FMU state, serialized (fmi3GetFMUState, fmi3SerializeFMUState).
    pub fn serialized(&self) -> Result<Vec<u8>, String> {
        let mut st: fmi3FMUState = std::ptr::null_mut();
        let mut size = 0usize;
        // SAFETY: a live instance and valid out-pointers; the state is freed below, once.
        unsafe {
            if (self.api.fmi3GetFMUState)(self.inst, &mut st) != fmi3Status::fmi3OK
                || (self.api.fmi3SerializedFMUStateSize)(self.inst, st, &mut size)
                    != fmi3Status::fmi3OK
            {
                return Err(format!("{:?}", self.log()));
            }
            let mut bytes = vec![0u8; size];
            let s = (self.api.fmi3SerializeFMUState)(self.inst, st, bytes.as_mut_ptr(), size);
            (self.api.fmi3FreeFMUState)(self.inst, &mut st);
            if s != fmi3Status::fmi3OK {
                return Err(format!("{:?}", self.log()));
            }
            Ok(bytes)
        }
    }

    /// fmi3DeserializeFMUState of `bytes`, then fmi3SetFMUState: the first status other than
    /// fmi3OK, or fmi3OK.
    pub fn restore(&self, bytes: &[u8]) -> fmi3Status {
        let mut st: fmi3FMUState = std::ptr::null_mut();
        // SAFETY: a live instance, a buffer of the given size, a valid out-pointer; the state is
        // freed once.
        unsafe {
            let s =
                (self.api.fmi3DeserializeFMUState)(self.inst, bytes.as_ptr(), bytes.len(), &mut st);
            if s != fmi3Status::fmi3OK {
                return s;
            }
            let s = (self.api.fmi3SetFMUState)(self.inst, st);
            (self.api.fmi3FreeFMUState)(self.inst, &mut st);
            s
        }
    }

    /// fmi3DoStep with valid out-pointers.
    pub fn do_step(&self, t: f64, h: f64) -> fmi3Status {
        let (mut a, mut b, mut c, mut d) = (false, false, false, 0.0);
        // SAFETY: a live instance and pointers to four locals.
        unsafe { (self.api.fmi3DoStep)(self.inst, t, h, true, &mut a, &mut b, &mut c, &mut d) }
    }
}

impl Drop for Raw3<'_> {
    fn drop(&mut self) {
        if !self.inst.is_null() {
            // SAFETY: the instance is live and freed once, here.
            unsafe { (self.api.fmi3FreeInstance)(self.inst) };
        }
    }
}
