//! The crate's error: one line for the user, and the exit code it maps to.

use std::fmt;

/// What went wrong, as one line naming the field or file and the fix.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// Bad input (scene, file, option): exit code 2.
    Input(String),
    /// The run itself failed (blow-up, write failure): exit code 1.
    Run(String),
}

impl Error {
    /// Process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Input(_) => 2,
            Error::Run(_) => 1,
        }
    }

    /// An input error for `field`: `"{field}: {msg}"`, or `"{field} = …"` when `msg`
    /// starts by quoting the value (`"= -1: must be > 0"`).
    pub fn field(field: impl fmt::Display, msg: impl fmt::Display) -> Self {
        let msg = msg.to_string();
        let sep = if msg.starts_with('=') { " " } else { ": " };
        Error::Input(format!("{field}{sep}{msg}"))
    }

    /// A run error from an I/O failure on `path`.
    pub fn io(path: &std::path::Path, e: std::io::Error) -> Self {
        Error::Run(format!("{}: {e}", path.display()))
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Input(m) | Error::Run(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for Error {}
