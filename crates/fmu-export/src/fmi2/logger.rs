//! The importer's FMI 2.0 logger: a printf-like variadic C function, called with the instance
//! name and a message whose '%' are escaped.

use super::ffi::{fmi2CallbackFunctions, fmi2Status};
use crate::core::logging::{Category, LogSink};
use crate::core::status::Status;
use std::ffi::CString;

/// Where an FMI 2.0 instance's messages go: the fmi2CallbackLogger of the callbacks the
/// importer passed to fmi2Instantiate (copied there).
pub(crate) struct Fmi2Logger {
    pub(crate) callbacks: fmi2CallbackFunctions,
    pub(crate) instance_name: CString,
}

impl LogSink for Fmi2Logger {
    fn write(&self, status: Status, category: Category, message: &str) {
        let Some(logger) = self.callbacks.logger else {
            return;
        };
        let text = CString::new(escape_printf(message))
            .unwrap_or_else(|_| c"(unprintable message)".into());
        // SAFETY: the logger pointer came from the importer's fmi2CallbackFunctions, which the
        // standard requires to stay callable for the instance's lifetime; all string arguments
        // are NUL-terminated and outlive the call, and the message has no unescaped '%', so the
        // printf-like logger reads no variadic arguments.
        unsafe {
            logger(
                self.callbacks.componentEnvironment,
                self.instance_name.as_ptr(),
                fmi2Status::from(status),
                category.name().as_ptr(),
                text.as_ptr(),
            );
        }
    }
}

/// The logger's message is a printf format: double every '%' and drop interior NULs.
pub fn escape_printf(message: &str) -> String {
    let mut out = String::with_capacity(message.len() + 8);
    for ch in message.chars() {
        match ch {
            '%' => out.push_str("%%"),
            '\0' => out.push_str("\\0"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::escape_printf;

    #[test]
    fn percent_is_doubled_and_nul_removed() {
        assert_eq!(escape_printf("50% of %s\0x"), "50%% of %%s\\0x");
    }
}
