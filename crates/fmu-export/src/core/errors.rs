//! The errors a caller of the layer's tooling can tell apart: a declaration the layer refuses
//! ([`DeclarationError`]) and a modelDescription.xml that cannot be written ([`XmlError`]). Each
//! displays as the one-line message the layer has always given, and converts into a `String` for
//! callers that only pass the message on.

use std::fmt;

/// A declaration the layer refuses: a rule of the FMI standard or of this layer it breaks
/// (`check_declaration`). The message names the model or the variable at fault.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DeclarationError {
    variable: Option<usize>,
    message: String,
}

impl DeclarationError {
    /// A fault of the model as a whole (its name, its interfaces, its default experiment).
    pub(crate) fn of_model(message: String) -> DeclarationError {
        DeclarationError {
            variable: None,
            message,
        }
    }

    /// A fault of the variable at value reference `vr`.
    pub(crate) fn of_variable(vr: usize, message: String) -> DeclarationError {
        DeclarationError {
            variable: Some(vr),
            message,
        }
    }

    /// The value reference of the variable at fault, `None` for a fault of the model as a whole.
    pub fn variable(&self) -> Option<usize> {
        self.variable
    }
}

impl fmt::Display for DeclarationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for DeclarationError {}

impl From<DeclarationError> for String {
    fn from(e: DeclarationError) -> String {
        e.message
    }
}

/// Why a modelDescription.xml cannot be written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum XmlError {
    /// The declaration is refused ([`DeclarationError`]).
    Declaration(DeclarationError),
    /// The declaration is valid but the FMI version cannot say it: an FMI 3.0 Int32 attribute
    /// out of range, a name FMI 3.0 gives its own variables (`time`, `eventIndicator<k>`), a
    /// display unit without a known factor. The message names the variable.
    Unrepresentable(String),
    /// The XML writer failed.
    Write(String),
}

impl fmt::Display for XmlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            XmlError::Declaration(e) => e.fmt(f),
            XmlError::Unrepresentable(m) | XmlError::Write(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for XmlError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            XmlError::Declaration(e) => Some(e),
            _ => None,
        }
    }
}

impl From<DeclarationError> for XmlError {
    fn from(e: DeclarationError) -> XmlError {
        XmlError::Declaration(e)
    }
}

impl From<XmlError> for String {
    fn from(e: XmlError) -> String {
        e.to_string()
    }
}
