//! The master's error: what a caller must tell apart (a refused FMU file, a failed FMU call, a
//! bad input, an unwritable output), each with the one-line message the command line prints.

use ballbot_record::RecordError;

/// Why the master could not do what it was asked. `Display` is the whole one-line message,
/// context included ("scenario step_x on the planar plant: fmi2DoStep failed: Error").
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum MasterError {
    /// An FMU file refused or not loaded: the archive, its modelDescription.xml, its FMI
    /// version, its library and the functions that must export, before any instance exists.
    #[error("{0}")]
    Fmu(String),
    /// A call into an FMU that failed or asked to stop the simulation.
    #[error("{message}")]
    Call {
        /// The function in the FMU's FMI version (`fmi2DoStep`, `fmi3SetFloat64`, ...).
        function: String,
        /// The status the FMU returned as the `fmi` crate names it (`Error`, `Discard`, ...),
        /// or `terminateSimulation` where it asked to stop.
        status: String,
        /// The whole message: context, call, status and what the FMU logged.
        message: String,
    },
    /// A bad input: an SSP file, start values, a CSV read, the wiring and names (an unknown
    /// variable or component, an unconnected input), an option out of range.
    #[error("{0}")]
    Input(String),
    /// An output (CSV, plot, summary, table, SSP) that cannot be written where asked.
    #[error("{0}")]
    Output(String),
    /// What the host would not give the master: blocking signals, starting a thread.
    #[error("{0}")]
    Host(String),
    /// The run's row callback stopped it with this reason.
    #[error("{0}")]
    Stopped(String),
}

impl MasterError {
    pub fn fmu(m: impl Into<String>) -> MasterError {
        MasterError::Fmu(m.into())
    }

    pub fn input(m: impl Into<String>) -> MasterError {
        MasterError::Input(m.into())
    }

    pub fn output(m: impl Into<String>) -> MasterError {
        MasterError::Output(m.into())
    }

    /// A failed call `function` that returned `status`, with the whole `message`.
    pub fn call(function: &str, status: impl Into<String>, message: String) -> MasterError {
        MasterError::Call {
            function: function.to_string(),
            status: status.into(),
            message,
        }
    }

    /// The same error with its message rewritten by `f` (context put around it); the variant
    /// and the failed call it names stay.
    pub fn context(self, f: impl FnOnce(&str) -> String) -> MasterError {
        match self {
            MasterError::Fmu(m) => MasterError::Fmu(f(&m)),
            MasterError::Call {
                function,
                status,
                message,
            } => MasterError::Call {
                function,
                status,
                message: f(&message),
            },
            MasterError::Input(m) => MasterError::Input(f(&m)),
            MasterError::Output(m) => MasterError::Output(f(&m)),
            MasterError::Host(m) => MasterError::Host(f(&m)),
            MasterError::Stopped(m) => MasterError::Stopped(f(&m)),
        }
    }

    /// The failed FMU function, where this is a failed call.
    pub fn function(&self) -> Option<&str> {
        match self {
            MasterError::Call { function, .. } => Some(function),
            _ => None,
        }
    }
}

/// A recording that cannot be read or lacks a column is a bad input; one that cannot be written
/// is an output error.
impl From<RecordError> for MasterError {
    fn from(e: RecordError) -> MasterError {
        match e {
            RecordError::Read(m) | RecordError::Column(m) => MasterError::Input(m),
            RecordError::Write(m) => MasterError::Output(m),
        }
    }
}

/// For callers whose own errors are still text (the command line prints this).
impl From<MasterError> for String {
    fn from(e: MasterError) -> String {
        e.to_string()
    }
}
