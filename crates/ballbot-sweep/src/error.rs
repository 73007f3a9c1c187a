//! The sweep's error: a bad SWEEP.toml (naming the key) versus an unreadable input file versus a
//! run that failed in the master versus an output that cannot be written. `Display` is the
//! one-line message the command line prints.

use ballbot_master::MasterError;

/// Why a sweep could not be set up, run or written.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SweepError {
    /// A bad SWEEP.toml: a parse error, an unknown key, a value out of range, a name that
    /// matches no parameter. `key` is the key the message starts with (`monte_carlo.runs`,
    /// `grid[0] (B_vk).steps`), or the unknown key, where there is one.
    #[error("{message}")]
    Config {
        key: Option<String>,
        message: String,
    },
    /// An input file that cannot be read: the SWEEP.toml itself, an identification's files, a
    /// table to resume or merge.
    #[error("{0}")]
    Input(String),
    /// The master failed: an FMU that does not load, a run that cannot be set up.
    #[error("{message}")]
    Run {
        message: String,
        #[source]
        source: MasterError,
    },
    /// The table, summary or a figure cannot be written.
    #[error("{0}")]
    Output(String),
}

impl SweepError {
    /// A SWEEP.toml error with the message `m`; its key is the one the message names.
    pub fn config(m: impl Into<String>) -> SweepError {
        let message = m.into();
        SweepError::Config {
            key: key_of(&message),
            message,
        }
    }

    pub fn output(m: impl Into<String>) -> SweepError {
        SweepError::Output(m.into())
    }

    /// The same error with its message rewritten by `f`; variant, key and source stay.
    pub fn context(self, f: impl FnOnce(&str) -> String) -> SweepError {
        match self {
            SweepError::Config { key, message } => SweepError::Config {
                key,
                message: f(&message),
            },
            SweepError::Input(m) => SweepError::Input(f(&m)),
            SweepError::Run { message, source } => SweepError::Run {
                message: f(&message),
                source,
            },
            SweepError::Output(m) => SweepError::Output(f(&m)),
        }
    }

    /// The SWEEP.toml key this error names, if it is a configuration error that names one.
    pub fn key(&self) -> Option<&str> {
        match self {
            SweepError::Config { key, .. } => key.as_deref(),
            _ => None,
        }
    }
}

/// The key a message of the checks names (they start `key = value: ...`, `key: ...`, `key is
/// missing`), or the key TOML's parser reports unknown ("unknown field `key`").
fn key_of(m: &str) -> Option<String> {
    if let Some(rest) = m.split("unknown field `").nth(1) {
        return rest.split('`').next().map(str::to_string);
    }
    let end = [" = ", ": ", " is ", " does ", " applies "]
        .iter()
        .filter_map(|s| m.find(s))
        .min()?;
    let key = &m[..end];
    (!key.is_empty() && !key.contains('\n')).then(|| key.to_string())
}

/// A master error in a sweep is a failed run (the master error as its source).
impl From<MasterError> for SweepError {
    fn from(source: MasterError) -> SweepError {
        SweepError::Run {
            message: source.to_string(),
            source,
        }
    }
}

/// For callers whose own errors are still text (the command line prints this).
impl From<SweepError> for String {
    fn from(e: SweepError) -> String {
        e.to_string()
    }
}
