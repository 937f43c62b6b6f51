//! A mistake in a lesson file, and why lessons could not be loaded or found.

use super::locate::FieldPath;
use std::fmt;
use std::path::PathBuf;

/// One mistake in a lesson file.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The file, as given to [`parse`] (empty for a lesson checked without its text).
    pub file: String,
    /// 1-based line, when the field could be found in the text.
    pub line: Option<usize>,
    /// Where in the lesson, e.g. `page[3].setup.agent.settings.alpha`.
    pub field: FieldPath,
    pub message: String,
}

impl Problem {
    pub fn new(field: FieldPath, message: impl Into<String>) -> Self {
        Self {
            file: String::new(),
            line: None,
            field,
            message: message.into(),
        }
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.file.is_empty(), self.line) {
            (false, Some(line)) => write!(f, "{}:{line}: ", self.file)?,
            (false, None) => write!(f, "{}: ", self.file)?,
            (true, Some(line)) => write!(f, "line {line}: ")?,
            (true, None) => {}
        }
        write!(f, "{}: {}", self.field, self.message)
    }
}

/// Why lessons could not be loaded or found. The message is the one paragraph shown with
/// exit code 2.
#[derive(Debug, thiserror::Error)]
pub enum LessonError {
    #[error("unknown lesson `{id}`{suggestion}; the lessons are: {known}")]
    Unknown {
        id: String,
        suggestion: String,
        known: String,
    },
    #[error("{}", invalid_message(.0))]
    Invalid(Vec<Problem>),
    #[error("cannot read lessons from `{}`: {source}", .path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

pub(super) fn invalid_message(problems: &[Problem]) -> String {
    let n = problems.len();
    let mut out = format!(
        "{n} problem{} in lesson files (fix {} and run `rltutor lessons check`):",
        if n == 1 { "" } else { "s" },
        if n == 1 { "it" } else { "them" }
    );
    for p in problems {
        out.push_str("\n  ");
        out.push_str(&p.to_string());
    }
    out
}
