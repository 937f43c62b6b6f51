//! [`AppError`]: why the app refused a request from its caller.

use crate::rl::agents::MakeAgentError;
use crate::rl::env::EnvError;

/// Why the app refused a request from its caller (the command line, a script).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AppError {
    #[error("unknown lesson `{id}`; lessons are: {known}")]
    UnknownLesson { id: String, known: String },
    #[error("no lesson is open")]
    NoLesson,
    #[error("`{name}` cannot be edited here{suggestion}; editable: {editable}")]
    NotEditable {
        name: String,
        /// Empty, or ` (did you mean `X`?)`.
        suggestion: String,
        editable: String,
    },
    /// The panel refused the value; its reason.
    #[error("{0}")]
    Refused(String),
    #[error(transparent)]
    Env(#[from] EnvError),
    #[error(transparent)]
    Agent(#[from] MakeAgentError),
}
