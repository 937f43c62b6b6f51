//! Lessons as data: the file model, loading and validation, and saved progress.

pub mod model;

pub use model::{AgentSetup, Challenge, Editable, Goal, Lesson, Page, PlannerSetup, PolicyPart, Setup};
