//! GL error recording (GL 2.1 §2.5): each failing call records one error code; the first one
//! recorded sticks until `get_error` reads it. The failing call has no other effect.

use crate::consts;

/// The GL error codes, typed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GlError {
    InvalidEnum,
    InvalidValue,
    InvalidOperation,
    StackOverflow,
    StackUnderflow,
    OutOfMemory,
}

impl GlError {
    /// The GL enumerant (`GL_INVALID_ENUM` …).
    pub fn code(self) -> u32 {
        match self {
            GlError::InvalidEnum => consts::INVALID_ENUM,
            GlError::InvalidValue => consts::INVALID_VALUE,
            GlError::InvalidOperation => consts::INVALID_OPERATION,
            GlError::StackOverflow => consts::STACK_OVERFLOW,
            GlError::StackUnderflow => consts::STACK_UNDERFLOW,
            GlError::OutOfMemory => consts::OUT_OF_MEMORY,
        }
    }
}

/// A failed call: the code GL records and a message naming the call and the problem (kept for
/// [`crate::Context::last_error_message`], which GL itself does not have).
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Fail {
    pub(crate) error: GlError,
    pub(crate) message: String,
}

pub(crate) type GlResult<T = ()> = Result<T, Fail>;

pub(crate) fn invalid_enum(call: &str, what: &str, value: u32) -> Fail {
    Fail {
        error: GlError::InvalidEnum,
        message: format!("{call}: invalid {what} 0x{value:04X}"),
    }
}

pub(crate) fn invalid_value(call: &str, msg: impl std::fmt::Display) -> Fail {
    Fail {
        error: GlError::InvalidValue,
        message: format!("{call}: {msg}"),
    }
}

pub(crate) fn invalid_op(call: &str, msg: impl std::fmt::Display) -> Fail {
    Fail {
        error: GlError::InvalidOperation,
        message: format!("{call}: {msg}"),
    }
}

pub(crate) fn fail(error: GlError, call: &str, msg: impl std::fmt::Display) -> Fail {
    Fail {
        error,
        message: format!("{call}: {msg}"),
    }
}

/// The sticky error flag.
#[derive(Debug, Default)]
pub(crate) struct ErrorState {
    pending: Option<GlError>,
    last_message: Option<String>,
}

impl ErrorState {
    pub(crate) fn record(&mut self, f: Fail) {
        if self.pending.is_none() {
            self.pending = Some(f.error);
        }
        self.last_message = Some(f.message);
    }

    pub(crate) fn take(&mut self) -> u32 {
        self.pending.take().map_or(consts::NO_ERROR, GlError::code)
    }

    pub(crate) fn last_message(&self) -> Option<&str> {
        self.last_message.as_deref()
    }
}
