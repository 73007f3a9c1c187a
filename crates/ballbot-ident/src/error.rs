//! The identification's error: what a caller must tell apart (a record that cannot be used, a
//! setting out of range, an experiment that could not run, a fit that failed, a figure that could
//! not be drawn), each with the one-line message the command line prints.

#[cfg(feature = "fmus")]
use ballbot_master::MasterError;
use ballbot_record::RecordError;

/// Why an identification step could not be done. `Display` is the whole one-line message.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IdentError {
    /// A record that cannot be fitted or validated: a missing column, too few rows, a time column
    /// that does not advance uniformly, non-finite or mismatched samples.
    #[error("{0}")]
    Record(String),
    /// A setting out of range or unknown: the experiment's, the excitation's, the fit's, the
    /// parameters', a sub-model or parameter name.
    #[error("{0}")]
    Options(String),
    /// A simulated experiment that could not be completed (the robot fell, a run stopped early).
    #[error("{0}")]
    Experiment(String),
    /// The experiment through the FMUs failed in the master (a refused FMU file, a failed call).
    #[cfg(feature = "fmus")]
    #[error("{message}")]
    Master {
        /// The master's message with the experiment's context.
        message: String,
        #[source]
        source: MasterError,
    },
    /// The fit could not be done or gave no usable result: every parameter fixed, a combination
    /// the data leave undetermined, fewer residuals than parameters.
    #[error("{0}")]
    Fit(String),
    /// A figure or output that could not be drawn or written.
    #[error("{0}")]
    Output(String),
}

impl IdentError {
    pub(crate) fn record(m: impl Into<String>) -> IdentError {
        IdentError::Record(m.into())
    }

    pub(crate) fn options(m: impl Into<String>) -> IdentError {
        IdentError::Options(m.into())
    }

    /// The same error with its message rewritten by `f` (context put around it); the variant
    /// stays.
    pub fn context(self, f: impl FnOnce(&str) -> String) -> IdentError {
        match self {
            IdentError::Record(m) => IdentError::Record(f(&m)),
            IdentError::Options(m) => IdentError::Options(f(&m)),
            IdentError::Experiment(m) => IdentError::Experiment(f(&m)),
            #[cfg(feature = "fmus")]
            IdentError::Master { message, source } => IdentError::Master {
                message: f(&message),
                source,
            },
            IdentError::Fit(m) => IdentError::Fit(f(&m)),
            IdentError::Output(m) => IdentError::Output(f(&m)),
        }
    }
}

/// A recording's missing column or unreadable file is a bad record; one that cannot be written
/// is an output.
impl From<RecordError> for IdentError {
    fn from(e: RecordError) -> IdentError {
        match e {
            RecordError::Write(m) => IdentError::Output(m),
            RecordError::Read(m) | RecordError::Column(m) => IdentError::Record(m),
        }
    }
}

#[cfg(feature = "fmus")]
impl From<MasterError> for IdentError {
    fn from(source: MasterError) -> IdentError {
        IdentError::Master {
            message: source.to_string(),
            source,
        }
    }
}

/// For callers whose own errors are still text (the command line prints this).
impl From<IdentError> for String {
    fn from(e: IdentError) -> String {
        e.to_string()
    }
}
