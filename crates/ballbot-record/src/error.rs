//! The error of reading or writing a recording: each variant's text is the one-line message the
//! command line prints.

/// What went wrong with a recording or an output file.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum RecordError {
    /// A CSV file that cannot be opened or is not a recording: its path, the row and what is wrong.
    #[error("{0}")]
    Read(String),
    /// An output file that cannot be created, replaced or written: its path and the system's reason.
    #[error("{0}")]
    Write(String),
    /// A column the recording does not have (the message lists those it has), or an empty
    /// recording asked for its last value.
    #[error("{0}")]
    Column(String),
}

/// For callers whose own errors are still text.
impl From<RecordError> for String {
    fn from(e: RecordError) -> String {
        e.to_string()
    }
}
