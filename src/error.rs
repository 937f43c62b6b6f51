//! Why a command did not succeed, and the exit code that says so. Every layer that talks
//! to the user (commands, the script runner, the terminal) returns this; `main` prints it.

use std::process::ExitCode;

/// Why a command did not succeed.
#[derive(Debug, thiserror::Error)]
pub enum Failure {
    /// Bad input: unknown id, malformed value, invalid file. Exit code 2.
    #[error("{0}")]
    BadInput(String),
    /// A check that did not hold (a script's `expect`, training that diverged). Exit code 1.
    #[error("{0}")]
    Failed(String),
}

impl Failure {
    pub fn bad(message: impl Into<String>) -> Self {
        Failure::BadInput(message.into())
    }

    /// Ok when nothing failed; else a failure (exit 1) saying how many did (`counted` says
    /// it of the count), then which: "2 of 5 failed: a, b".
    pub fn unless_none_failed(failed: &[String], counted: impl FnOnce(usize) -> String) -> Result<(), Self> {
        if failed.is_empty() {
            Ok(())
        } else {
            Err(Failure::Failed(format!(
                "{}: {}",
                counted(failed.len()),
                failed.join(", ")
            )))
        }
    }

    pub fn exit_code(&self) -> ExitCode {
        match self {
            Failure::BadInput(_) => ExitCode::from(2),
            Failure::Failed(_) => ExitCode::from(1),
        }
    }
}

impl From<crate::rl::env::EnvError> for Failure {
    fn from(e: crate::rl::env::EnvError) -> Self {
        Failure::BadInput(e.to_string())
    }
}

impl From<crate::train::SessionError> for Failure {
    fn from(e: crate::train::SessionError) -> Self {
        Failure::BadInput(e.to_string())
    }
}

impl From<crate::lesson::LessonError> for Failure {
    fn from(e: crate::lesson::LessonError) -> Self {
        Failure::BadInput(e.to_string())
    }
}
