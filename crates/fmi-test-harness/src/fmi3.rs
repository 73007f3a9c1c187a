//! The FMI 3.0 side: an fmi3LogMessageCallback that records into a [`LogSink3`].

use crate::{lines, text};
use fmu_export::tooling::fmi3::ffi::*;
use std::sync::Mutex;

/// One message an FMI 3.0 instance logged.
#[derive(Clone, Debug)]
pub struct LogLine3 {
    pub status: fmi3Status,
    pub category: String,
    pub message: String,
}

/// Where one instance's logger writes; [`LogSink3::env`] is the instanceEnvironment to pass with
/// [`logger3`], so the sink must outlive the instance and not move (box it when the owner moves).
#[derive(Default)]
pub struct LogSink3(Mutex<Vec<LogLine3>>);

impl LogSink3 {
    /// Every message logged since the last `take`.
    pub fn take(&self) -> Vec<LogLine3> {
        std::mem::take(&mut *lines(&self.0))
    }

    /// The newest message, kept.
    pub fn last(&self) -> Option<LogLine3> {
        lines(&self.0).last().cloned()
    }

    /// The instanceEnvironment that makes [`logger3`] write here.
    pub fn env(&self) -> fmi3InstanceEnvironment {
        self as *const LogSink3 as *mut _
    }
}

unsafe extern "C" fn record(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: env is a `LogSink3::env`; the test keeps that sink alive and in place until the
    // instance is freed.
    let sink = unsafe { &*(env as *const LogSink3) };
    let line = LogLine3 {
        status,
        category: text(category),
        message: text(message),
    };
    lines(&sink.0).push(line);
}

/// The recording logger: pass it with a [`LogSink3::env`] as instanceEnvironment.
pub fn logger3() -> fmi3LogMessageCallback {
    record
}
