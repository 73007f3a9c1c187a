//! The FMI 2.0 side: fmi2CallbackFunctions whose logger records into a [`LogSink2`].

use crate::{lines, text};
use fmu_export::tooling::fmi2::ffi::*;
use std::sync::Mutex;

/// One message an FMI 2.0 instance logged.
#[derive(Clone, Debug)]
pub struct LogLine2 {
    pub instance: String,
    pub status: fmi2Status,
    pub category: String,
    pub message: String,
}

/// Where one instance's logger writes; its address is the componentEnvironment, so it must
/// outlive the instance and not move (box it when the owner moves).
#[derive(Default)]
pub struct LogSink2(Mutex<Vec<LogLine2>>);

impl LogSink2 {
    /// Every message logged since the last `take`.
    pub fn take(&self) -> Vec<LogLine2> {
        std::mem::take(&mut *lines(&self.0))
    }

    /// The newest message, kept.
    pub fn last(&self) -> Option<LogLine2> {
        lines(&self.0).last().cloned()
    }
}

/// The logger, written with the fixed parameters of fmi2CallbackLogger only: stable Rust cannot
/// define a variadic function. The FMUs escape every '%' of a message and pass no variadic
/// argument, and on the C ABIs of x86_64 and aarch64 a variadic call with no variadic arguments
/// reaches a function with the same fixed parameters unchanged.
unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: env is the `LogSink2` the test passed as componentEnvironment (`callbacks2`); the
    // test keeps it alive and in place until the instance is freed.
    let sink = unsafe { &*(env as *const LogSink2) };
    let line = LogLine2 {
        instance: text(instance),
        status,
        category: text(category),
        message: text(message),
    };
    lines(&sink.0).push(line);
}

/// The callbacks of an instance whose messages go to `sink` (no allocator: FMI 2.0 FMUs of
/// this workspace allocate with Rust's).
pub fn callbacks2(sink: &LogSink2) -> fmi2CallbackFunctions {
    type Fixed = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
    );
    // SAFETY: same fixed parameters and return type; the variadic part is always empty (see
    // `record`).
    let logger = unsafe { std::mem::transmute::<Fixed, fmi2CallbackLogger>(record) };
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: sink as *const LogSink2 as *mut _,
    }
}
