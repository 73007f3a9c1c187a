//! Log categories and the calls through the importer's (printf-like) logger callback.

use super::ffi::{fmi2CallbackFunctions, fmi2Status};
use super::version::Version;
use std::ffi::{CStr, CString};

/// A log category: its name in the XML and in fmi2SetDebugLogging, and its description.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Events,
    StatusWarning,
    StatusDiscard,
    StatusError,
    StatusFatal,
    Calls,
}

impl Category {
    pub const ALL: [Category; 6] = [
        Category::Events,
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::StatusError,
        Category::StatusFatal,
        Category::Calls,
    ];

    pub fn name(self) -> &'static CStr {
        match self {
            Category::Events => c"logEvents",
            Category::StatusWarning => c"logStatusWarning",
            Category::StatusDiscard => c"logStatusDiscard",
            Category::StatusError => c"logStatusError",
            Category::StatusFatal => c"logStatusFatal",
            Category::Calls => c"logCalls",
        }
    }

    /// The description in the modelDescription.xml of `version` (status names are its own).
    pub fn description(self, version: &Version) -> String {
        let returning =
            |s: fmi2Status| format!("Messages of calls that return {}", (version.status_name)(s));
        match self {
            Category::Events => "Mode changes, time events and discrete-state updates".into(),
            Category::StatusWarning => returning(fmi2Status::fmi2Warning),
            Category::StatusDiscard => returning(fmi2Status::fmi2Discard),
            Category::StatusError => returning(fmi2Status::fmi2Error),
            Category::StatusFatal => returning(fmi2Status::fmi2Fatal),
            Category::Calls => "Every call of an FMI function with its arguments".into(),
        }
    }

    /// The category a status message is logged under.
    pub fn for_status(status: fmi2Status) -> Category {
        match status {
            fmi2Status::fmi2Warning => Category::StatusWarning,
            fmi2Status::fmi2Discard => Category::StatusDiscard,
            fmi2Status::fmi2Error => Category::StatusError,
            fmi2Status::fmi2Fatal => Category::StatusFatal,
            fmi2Status::fmi2OK | fmi2Status::fmi2Pending => Category::Events,
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// "logAll": the standard's name for every category at once.
pub const LOG_ALL: &str = "logAll";

/// The importer's logger plus which categories are switched on. One per instance.
pub struct Logger {
    callbacks: fmi2CallbackFunctions,
    instance_name: CString,
    enabled: [bool; Category::ALL.len()],
}

impl Logger {
    /// `logging_on` switches every category on; otherwise only the status categories are
    /// (warnings, discards, errors, fatal errors), so that a failing or doubtful call always
    /// explains itself while nothing is formatted for the others.
    pub fn new(
        callbacks: fmi2CallbackFunctions,
        instance_name: CString,
        logging_on: bool,
    ) -> Logger {
        let mut enabled = [logging_on; Category::ALL.len()];
        for c in [
            Category::StatusWarning,
            Category::StatusDiscard,
            Category::StatusError,
            Category::StatusFatal,
        ] {
            enabled[c.index()] = true;
        }
        Logger {
            callbacks,
            instance_name,
            enabled,
        }
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    pub fn is_enabled(&self, category: Category) -> bool {
        self.enabled[category.index()]
    }

    /// fmi2SetDebugLogging: no categories means all of them; "logAll" means all of them.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        if categories.is_empty() {
            self.enabled = [on; Category::ALL.len()];
            return Ok(());
        }
        // Check every name first so that a bad list changes nothing.
        let mut picked = Vec::with_capacity(categories.len());
        for name in categories {
            if *name == LOG_ALL {
                picked.extend(Category::ALL);
            } else {
                match Category::ALL
                    .iter()
                    .find(|c| c.name().to_bytes() == name.as_bytes())
                {
                    Some(c) => picked.push(*c),
                    None => {
                        return Err(format!(
                            "unknown log category \"{name}\" (known: {}, {LOG_ALL})",
                            Category::ALL
                                .iter()
                                .map(|c| c.name().to_str().unwrap_or("?"))
                                .collect::<Vec<_>>()
                                .join(", ")
                        ))
                    }
                }
            }
        }
        for c in picked {
            self.enabled[c.index()] = on;
        }
        Ok(())
    }

    /// Log `message` under `category` if that category is on.
    pub fn log(&self, status: fmi2Status, category: Category, message: &str) {
        if !self.is_enabled(category) {
            return;
        }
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
                status,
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
    use super::*;

    #[test]
    fn percent_is_doubled_and_nul_removed() {
        assert_eq!(escape_printf("50% of %s\0x"), "50%% of %%s\\0x");
    }

    fn quiet() -> Logger {
        let cb = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        Logger::new(cb, c"i".into(), false)
    }

    #[test]
    fn status_messages_are_on_by_default_events_are_not() {
        let l = quiet();
        assert!(l.is_enabled(Category::StatusError));
        assert!(l.is_enabled(Category::StatusWarning));
        assert!(!l.is_enabled(Category::Calls));
        assert!(!l.is_enabled(Category::Events));
    }

    #[test]
    fn debug_logging_by_category_and_all() {
        let mut l = quiet();
        l.set_debug_logging(true, &["logEvents"]).unwrap();
        assert!(l.is_enabled(Category::Events) && !l.is_enabled(Category::Calls));
        l.set_debug_logging(true, &[LOG_ALL]).unwrap();
        assert!(l.is_enabled(Category::Calls));
        l.set_debug_logging(false, &[]).unwrap();
        assert!(!l.is_enabled(Category::StatusError));
        let e = l
            .set_debug_logging(true, &["logEvents", "nope"])
            .unwrap_err();
        assert!(e.contains("\"nope\""), "{e}");
        assert!(
            !l.is_enabled(Category::Events),
            "a bad list must change nothing"
        );
    }
}
