//! Where the student is: the screen, the overlay over it, and the lesson screen's focus.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Screen {
    Menu,
    Lesson,
    /// `rltutor play ENV`: play mode without a lesson.
    Play,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Overlay {
    Help,
    /// The last update (or planner backup) with its numbers.
    Microscope,
    Challenge,
    Hints,
}

/// Where the lesson screen's keys go.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Focus {
    Text,
    Params,
}
