//! The tutor's state and its one `update`. Keys become [`Action`]s (see [`keymap`]);
//! [`update`] applies them; the UI (`crate::ui`) only reads the [`App`]. Nothing here
//! knows the terminal, so the tests and the script mode drive exactly what a student sees.

mod action;
mod challenge;
mod challenge_state;
pub mod compare;
mod comparing;
mod driver;
mod editor;
mod error;
pub mod grading;
pub mod key;
pub mod keymap;
mod lifecycle;
mod page_text;
pub mod params;
pub mod play;
pub mod predict;
mod predict_challenge;
mod progress_link;
mod records;
mod screen;
mod scroll_limit;
mod seed_grading;
mod state;
mod update;

pub use crate::lesson::Goal;
pub use crate::plain::{count, format_number};
pub use action::Action;
pub use challenge_state::ChallengeState;
pub use driver::Driver;
pub use error::AppError;
pub use key::Key;
pub use page_text::fill_placeholders;
pub use progress_link::ProgressLink;
pub use screen::{Focus, Overlay, Screen};
pub use scroll_limit::ScrollLimit;
pub use state::{App, LessonState, run_spec};
pub use update::update;
