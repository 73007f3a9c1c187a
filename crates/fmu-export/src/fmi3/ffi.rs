//! The FMI 3.0 C types (fmi3PlatformTypes.h, fmi3FunctionTypes.h), written out in Rust.
//!
//! `fmi3Status`, only ever produced by us, is a real enum. `fmi3DependencyKind` and
//! `fmi3IntervalQualifier` are written by us into arrays the importer owns, so they stay plain
//! integers (the `unsigned int` compilers give these C enums) with their values as constants.
//! Unlike FMI 2.0, `fmi3Boolean` and `fmi3Clock` are C's `bool` (one byte, fmi3PlatformTypes.h).
#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals)]

use crate::core::status::Status;
use std::ffi::{c_char, c_uint, c_void};

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float32 = f32;
pub type fmi3Float64 = f64;
pub type fmi3Int8 = i8;
pub type fmi3UInt8 = u8;
pub type fmi3Int16 = i16;
pub type fmi3UInt16 = u16;
pub type fmi3Int32 = i32;
pub type fmi3UInt32 = u32;
pub type fmi3Int64 = i64;
pub type fmi3UInt64 = u64;
pub type fmi3Boolean = bool;
pub type fmi3Char = c_char;
pub type fmi3String = *const fmi3Char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const fmi3Byte;
pub type fmi3Clock = bool;

pub const fmi3True: fmi3Boolean = true;
pub const fmi3False: fmi3Boolean = false;
pub const fmi3ClockActive: fmi3Clock = true;
pub const fmi3ClockInactive: fmi3Clock = false;

/// `fmi3Status`; only ever produced by us, so a real enum is safe. FMI 3.0 dropped fmi2Pending.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum fmi3Status {
    fmi3OK = 0,
    fmi3Warning = 1,
    fmi3Discard = 2,
    fmi3Error = 3,
    fmi3Fatal = 4,
}

impl fmi3Status {
    /// The FMI name, for log messages.
    pub fn name(self) -> &'static str {
        match self {
            fmi3Status::fmi3OK => "fmi3OK",
            fmi3Status::fmi3Warning => "fmi3Warning",
            fmi3Status::fmi3Discard => "fmi3Discard",
            fmi3Status::fmi3Error => "fmi3Error",
            fmi3Status::fmi3Fatal => "fmi3Fatal",
        }
    }
}

impl From<Status> for fmi3Status {
    /// The core's status as FMI 3.0 says it.
    #[inline]
    fn from(s: Status) -> fmi3Status {
        match s {
            Status::Ok => fmi3Status::fmi3OK,
            Status::Warning => fmi3Status::fmi3Warning,
            Status::Discard => fmi3Status::fmi3Discard,
            Status::Error => fmi3Status::fmi3Error,
            Status::Fatal => fmi3Status::fmi3Fatal,
        }
    }
}

/// `fmi3DependencyKind`, written by fmi3GetVariableDependencies into the importer's array.
pub type fmi3DependencyKind = c_uint;
pub const fmi3Independent: fmi3DependencyKind = 0;
pub const fmi3Constant: fmi3DependencyKind = 1;
pub const fmi3Fixed: fmi3DependencyKind = 2;
pub const fmi3Tunable: fmi3DependencyKind = 3;
pub const fmi3Discrete: fmi3DependencyKind = 4;
pub const fmi3Dependent: fmi3DependencyKind = 5;

/// `fmi3IntervalQualifier`, written by fmi3GetIntervalDecimal/Fraction.
pub type fmi3IntervalQualifier = c_uint;
pub const fmi3IntervalNotYetKnown: fmi3IntervalQualifier = 0;
pub const fmi3IntervalUnchanged: fmi3IntervalQualifier = 1;
pub const fmi3IntervalChanged: fmi3IntervalQualifier = 2;

/// The logger of FMI 3.0: no longer variadic, the message arrives formatted.
pub type fmi3LogMessageCallback = unsafe extern "C" fn(
    instanceEnvironment: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
);
/// Scheduled Execution: the FMU tells the importer a clock ticked.
pub type fmi3ClockUpdateCallback =
    unsafe extern "C" fn(instanceEnvironment: fmi3InstanceEnvironment);
/// Co-Simulation: the FMU reports an intermediate point inside fmi3DoStep.
pub type fmi3IntermediateUpdateCallback = unsafe extern "C" fn(
    instanceEnvironment: fmi3InstanceEnvironment,
    intermediateUpdateTime: fmi3Float64,
    intermediateVariableSetRequested: fmi3Boolean,
    intermediateVariableGetAllowed: fmi3Boolean,
    intermediateStepFinished: fmi3Boolean,
    canReturnEarly: fmi3Boolean,
    earlyReturnRequested: *mut fmi3Boolean,
    earlyReturnTime: *mut fmi3Float64,
);
/// Scheduled Execution: enter a critical section shared with the importer's scheduler.
pub type fmi3LockPreemptionCallback = unsafe extern "C" fn();
/// Scheduled Execution: leave that critical section.
pub type fmi3UnlockPreemptionCallback = unsafe extern "C" fn();

/// fmi3GetVersion's answer (fmi3Functions.h's `fmi3Version`).
pub const VERSION: &std::ffi::CStr = c"3.0";
