//! How an operation of the core ends when it does not simply succeed: a [`Status`] and the
//! message to log. The core names no FMI version's status type: each backend turns a [`Status`]
//! into its own (`fmi2Status`, `fmi3Status`) when it answers the importer, and gives its name
//! in messages ([`Version::status_name`](super::version::Version::status_name)).

/// The answer of an FMI function in the core's words. Every FMI version has these five.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

/// A non-OK answer of an FMI function: its status and the message to log.
#[derive(Debug, Clone, PartialEq)]
pub struct Refusal {
    pub status: Status,
    pub message: String,
}

/// What the core's operations return: `Ok` is the version's OK status.
pub type FmiResult<T = ()> = Result<T, Refusal>;

/// An Error answer.
pub fn error(message: impl Into<String>) -> Refusal {
    Refusal {
        status: Status::Error,
        message: message.into(),
    }
}

/// A Discard answer.
pub fn discard(message: impl Into<String>) -> Refusal {
    Refusal {
        status: Status::Discard,
        message: message.into(),
    }
}
