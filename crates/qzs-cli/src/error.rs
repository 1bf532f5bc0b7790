//! The one error type of the tool: a one-line message and an exit code.

use std::fmt;

/// Exit code for bad input (arguments, files).
pub const USAGE: i32 = 2;
/// Exit code for a computation or I/O failure on valid input.
pub const FAILURE: i32 = 1;

/// An error shown to the user as one line on stderr (`error: <message>`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CliError {
    /// The message, one line, naming the argument and what is allowed.
    pub message: String,
    /// Process exit code.
    pub code: i32,
}

impl CliError {
    /// Bad input: names the argument `arg` and says what is allowed.
    pub fn arg(arg: &str, message: impl fmt::Display) -> Self {
        CliError {
            message: one_line(&format!("{arg}: {message}")),
            code: USAGE,
        }
    }

    /// A failure on valid input.
    pub fn failure(message: impl fmt::Display) -> Self {
        CliError {
            message: one_line(&message.to_string()),
            code: FAILURE,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

/// Collapses any line breaks so an error always fits on one line.
pub fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_are_one_line() {
        let e = CliError::arg("--params", "bad\nfile\r\n  here");
        assert_eq!(e.message, "--params: bad file here");
        assert_eq!(e.code, USAGE);
    }
}
