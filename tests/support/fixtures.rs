//! The recorded reference data in `tests/fixtures` (the engine's readers, shared) and the
//! test lessons.
#![allow(dead_code)] // each user reads a different subset

pub use super::engine::fixtures::*;

/// The built-in lessons and the test lessons of `tests/fixtures/lessons`.
pub fn lessons() -> Vec<rltutor::lesson::Lesson> {
    rltutor::lesson::load_all(Some(&path("lessons"))).expect("test lessons load")
}
