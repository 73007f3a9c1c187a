//! Log categories, which of them are switched on, and the instance's way to its importer's
//! logger ([`LogSink`], written by each backend: fmi2/logger.rs, fmi3/logger.rs).

use super::status::Status;
use super::version::Version;
use std::ffi::CStr;

/// A log category: its name in the XML and in fmi2SetDebugLogging / fmi3SetDebugLogging, and its
/// description.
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
            |s: Status| format!("Messages of calls that return {}", (version.status_name)(s));
        match self {
            Category::Events => "Mode changes, time events and discrete-state updates".into(),
            Category::StatusWarning => returning(Status::Warning),
            Category::StatusDiscard => returning(Status::Discard),
            Category::StatusError => returning(Status::Error),
            Category::StatusFatal => returning(Status::Fatal),
            Category::Calls => "Every call of an FMI function with its arguments".into(),
        }
    }

    /// The category a status message is logged under.
    pub fn for_status(status: Status) -> Category {
        match status {
            Status::Warning => Category::StatusWarning,
            Status::Discard => Category::StatusDiscard,
            Status::Error => Category::StatusError,
            Status::Fatal => Category::StatusFatal,
            Status::Ok => Category::Events,
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// "logAll": the standard's name for every category at once.
pub const LOG_ALL: &str = "logAll";

/// Where an instance's messages go: the importer's logger, called the way the FMI version the
/// instance was created through calls it.
pub trait LogSink {
    /// Hand one message to the importer (the [`Logger`] has checked that its category is on).
    fn write(&self, status: Status, category: Category, message: &str);
}

/// The importer's logger plus which categories are switched on. One per instance.
pub struct Logger {
    sink: Box<dyn LogSink>,
    enabled: [bool; Category::ALL.len()],
}

impl Logger {
    /// `logging_on` switches every category on; otherwise only the status categories are
    /// (warnings, discards, errors, fatal errors), so that a failing or doubtful call always
    /// explains itself while nothing is formatted for the others.
    pub fn new(sink: Box<dyn LogSink>, logging_on: bool) -> Logger {
        let mut enabled = [logging_on; Category::ALL.len()];
        for c in [
            Category::StatusWarning,
            Category::StatusDiscard,
            Category::StatusError,
            Category::StatusFatal,
        ] {
            enabled[c.index()] = true;
        }
        Logger { sink, enabled }
    }

    #[inline]
    pub fn is_enabled(&self, category: Category) -> bool {
        self.enabled[category.index()]
    }

    /// fmi2SetDebugLogging / fmi3SetDebugLogging: no categories means all of them; "logAll"
    /// means all of them.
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
    #[inline]
    pub fn log(&self, status: Status, category: Category, message: &str) {
        if self.is_enabled(category) {
            self.sink.write(status, category, message);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Nowhere;
    impl LogSink for Nowhere {
        fn write(&self, _: Status, _: Category, _: &str) {}
    }

    fn quiet() -> Logger {
        Logger::new(Box::new(Nowhere), false)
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
