//! The importer's FMI 3.0 logger: fmi3LogMessageCallback, which takes the message as it is (no
//! printf format), and may be NULL.

use super::ffi::{fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3Status};
use crate::core::logging::{Category, LogSink};
use crate::core::status::Status;
use std::ffi::CString;

/// Where an FMI 3.0 instance's messages go: the callback and environment the importer passed
/// to fmi3Instantiate*.
pub(crate) struct Fmi3Logger {
    pub(crate) log: Option<fmi3LogMessageCallback>,
    pub(crate) env: fmi3InstanceEnvironment,
}

impl LogSink for Fmi3Logger {
    fn write(&self, status: Status, category: Category, message: &str) {
        let Some(log) = self.log else { return };
        // Only NULs must go.
        let text = CString::new(message.replace('\0', "\\0"))
            .unwrap_or_else(|_| c"(unprintable message)".into());
        // SAFETY: the callback is the importer's fmi3LogMessageCallback, which the standard
        // requires to stay callable for the instance's lifetime; both strings are NUL-terminated
        // and outlive the call.
        unsafe {
            log(
                self.env,
                fmi3Status::from(status),
                category.name().as_ptr(),
                text.as_ptr(),
            )
        };
    }
}
