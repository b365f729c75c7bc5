//! What an FMI call returns: the status ([`Status`]), the rejection of a call ([`FmiError`],
//! with the message logged once at the C boundary) and the status kinds of FMI 2.0's
//! `fmi2Get*Status` ([`StatusKind`]). Both versions' status enums have the same values, so
//! nothing here depends on the version; the fronts map [`Status`] to their C type.

use crate::logging::Category;
use crate::{ModelError, Severity};

/// An FMI status as returned by the functions of the standard.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// `fmi2OK`
    Ok,
    /// `fmi2Warning`
    Warning,
    /// `fmi2Discard`
    Discard,
    /// `fmi2Error`
    Error,
    /// `fmi2Fatal`
    Fatal,
}

impl Status {
    /// The log category of messages with this status.
    pub fn category(self) -> Category {
        match self {
            Status::Ok => Category::Calls,
            Status::Warning => Category::Warning,
            Status::Discard => Category::Discard,
            Status::Error => Category::Error,
            Status::Fatal => Category::Fatal,
        }
    }
}

/// A rejected call: the status to return and the message to log ([`Rejection`], read through
/// `Deref`: `e.status`, `e.message`). Boxed, so that an [`FmiResult`] is one pointer wide and
/// the calls of every communication step return `Ok` in a register rather than through memory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FmiError(Box<Rejection>);

/// What an [`FmiError`] holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rejection {
    /// `Discard`, `Error` or `Fatal`.
    pub status: Status,
    /// What was wrong, naming the variable and the reason (without the function name).
    pub message: String,
}

impl std::ops::Deref for FmiError {
    type Target = Rejection;
    fn deref(&self) -> &Rejection {
        &self.0
    }
}

impl std::ops::DerefMut for FmiError {
    fn deref_mut(&mut self) -> &mut Rejection {
        &mut self.0
    }
}

impl FmiError {
    /// An `fmi2Error`.
    #[cold]
    pub fn error(message: impl Into<String>) -> Self {
        Self(Box::new(Rejection {
            status: Status::Error,
            message: message.into(),
        }))
    }
    /// An `fmi2Discard`.
    #[cold]
    pub fn discard(message: impl Into<String>) -> Self {
        Self(Box::new(Rejection {
            status: Status::Discard,
            message: message.into(),
        }))
    }
}

impl From<ModelError> for FmiError {
    fn from(e: ModelError) -> Self {
        let fault = e.into_fault();
        match fault.severity {
            Severity::Discard => FmiError::discard(fault.message),
            Severity::Error => FmiError::error(fault.message),
        }
    }
}

impl std::fmt::Display for FmiError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for FmiError {}

/// Result of an instance method.
pub type FmiResult<T = ()> = Result<T, FmiError>;

/// The `fmi2StatusKind` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StatusKind {
    /// `fmi2DoStepStatus`
    DoStepStatus,
    /// `fmi2PendingStatus`
    PendingStatus,
    /// `fmi2LastSuccessfulTime`
    LastSuccessfulTime,
    /// `fmi2Terminated`
    Terminated,
}

impl StatusKind {
    /// The kind with C value `code`, or an error naming it.
    pub fn from_code(code: u32) -> FmiResult<StatusKind> {
        match code {
            0 => Ok(StatusKind::DoStepStatus),
            1 => Ok(StatusKind::PendingStatus),
            2 => Ok(StatusKind::LastSuccessfulTime),
            3 => Ok(StatusKind::Terminated),
            _ => Err(FmiError::error(format!("unknown fmi2StatusKind {code}"))),
        }
    }
}
