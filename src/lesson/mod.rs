//! Lessons as data: the file model, loading and validation, and saved progress.
//!
//! The built-in lessons are `lessons/NN-id.toml`, embedded in the binary; `--lessons-dir DIR`
//! adds a teacher's own (the same id replaces a built-in one). A file with a mistake is
//! refused with every problem reported as `FILE:LINE: field: what is wrong`.

mod builtin;
pub mod calc;
mod check;
#[cfg(test)]
mod check_tests;
pub mod claims;
pub mod compare;
pub mod course;
mod load;
pub mod locate;
pub mod model;
pub mod passes;
mod problem;
pub mod progress;
pub mod text;

pub use builtin::{builtin, builtin_files};
pub use check::validate;
pub use course::load_all;
pub use load::{check_path, find, lesson_files, lesson_files_with, parse};
pub use locate::FieldPath;
pub use model::{
    AgentSetup, Challenge, ChoiceOption, Claim, ComparePreset, Editable, Goal, Lesson, PLANNER_TERM, Page,
    PlannerSetup, PolicyPart, SeedGrading, Setup, value_text,
};
pub use problem::{LessonError, Problem};
pub use text::{PLACEHOLDERS, placeholders, render};
