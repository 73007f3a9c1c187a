//! What the FMUs say through the FMI logger, kept so that a failed call can give the FMU's reason
//! ("fmi2ExitInitializationMode failed: Error: parameter M_b = -2: must be positive") instead of
//! the bare status.
//!
//! The `fmi` crate forwards every `fmi2CallbackLogger` message to the `log` facade, with the
//! instance name as the target. [`install`] makes this module the process's logger (unless the
//! program has one of its own, which then gets the messages instead); it keeps the last few
//! warnings and errors per instance name, and [`take`] hands them to the error message. Two
//! instances of the same name in concurrent runs share one list; only the message text can mix.

use std::collections::HashMap;
use std::sync::{Mutex, Once, OnceLock};

/// Messages kept per instance.
const KEEP: usize = 4;

struct Keeper;

fn store() -> &'static Mutex<HashMap<String, Vec<String>>> {
    static STORE: OnceLock<Mutex<HashMap<String, Vec<String>>>> = OnceLock::new();
    STORE.get_or_init(Default::default)
}

impl log::Log for Keeper {
    fn enabled(&self, m: &log::Metadata) -> bool {
        m.level() <= log::Level::Warn
    }

    fn log(&self, r: &log::Record) {
        // The fmi crate's own diagnostics come from its modules; FMU messages from "logger".
        if !self.enabled(r.metadata()) || r.module_path() != Some("logger") {
            return;
        }
        let mut map = store().lock().unwrap_or_else(|e| e.into_inner());
        let list = map.entry(r.target().to_string()).or_default();
        list.push(r.args().to_string());
        if list.len() > KEEP {
            list.remove(0);
        }
    }

    fn flush(&self) {}
}

/// Installs the keeper as the `log` logger, once; a logger installed before stays.
pub fn install() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        if log::set_logger(&Keeper).is_ok() {
            log::set_max_level(log::LevelFilter::Warn);
        }
    });
}

/// The warnings and errors kept for `instance` since the last call, oldest first, joined by "; ";
/// `None` if it said nothing.
pub fn take(instance: &str) -> Option<String> {
    store()
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .remove(instance)
        .map(|said| said.join("; "))
}
