//! The one error type of herringbone.
//!
//! Input errors carry the dotted key (`pair.helix_angle_deg`), the value given and
//! what is allowed; the CLI prints them as one line and exits with status 2.
//! Solver errors carry the time, the state and the reason.

use std::fmt;

/// A herringbone error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A value in the case file (or on the command line) is not allowed.
    #[error("{key} = {value}: {allowed}")]
    Input {
        /// Dotted key, e.g. `pair.helix_angle_deg`.
        key: String,
        /// The value as given (formatted).
        value: String,
        /// What is allowed, e.g. `must be in [0, 45)`.
        allowed: String,
    },
    /// The case file is not valid TOML or does not fit the expected shape.
    #[error("{file}:{line}:{column}: {message}")]
    Syntax {
        file: String,
        line: usize,
        column: usize,
        message: String,
    },
    /// A numerical method failed.
    #[error("solver failed at t = {time:.6e} s: {reason} (state: {state})")]
    Solver {
        time: f64,
        /// The state vector at failure, formatted.
        state: String,
        reason: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {message}")]
    Io { path: String, message: String },
    /// Several independent problems of one case, reported together (one per line).
    #[error("{}", join_lines(.0))]
    Many(Vec<Error>),
}

fn join_lines(errors: &[Error]) -> String {
    let lines: Vec<String> = errors.iter().map(|e| e.to_string()).collect();
    lines.join("\n")
}

/// Result with the herringbone [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// An input error naming `key`, the `value` given and what is `allowed`.
    pub fn input(
        key: impl Into<String>,
        value: impl fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        Error::Input {
            key: key.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// A solver failure at time `time` with state `state`.
    pub fn solver(time: f64, state: &[f64], reason: impl Into<String>) -> Self {
        let s: Vec<String> = state.iter().map(|v| format!("{v:.6e}")).collect();
        Error::Solver {
            time,
            state: format!("[{}]", s.join(", ")),
            reason: reason.into(),
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: impl AsRef<std::path::Path>, err: impl fmt::Display) -> Self {
        Error::Io {
            path: path.as_ref().display().to_string(),
            message: err.to_string(),
        }
    }

    /// True for errors caused by bad input (exit status 2 in the CLI).
    pub fn is_input(&self) -> bool {
        match self {
            Error::Input { .. } | Error::Syntax { .. } => true,
            Error::Many(list) => list.iter().all(Error::is_input),
            _ => false,
        }
    }

    /// Prefix the key of an input error with a section, e.g. `pinion` + `teeth`.
    pub fn in_section(self, section: &str) -> Self {
        match self {
            Error::Input {
                key,
                value,
                allowed,
            } => Error::Input {
                key: format!("{section}.{key}"),
                value,
                allowed,
            },
            other => other,
        }
    }
}
