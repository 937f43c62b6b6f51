//! The screen: a pure function of the [`App`](crate::app::App). [`draw`] picks the screen
//! and the overlay; each view draws its own region. Panels fold down to 80x24; below that
//! a message asks for a larger terminal.

mod agent_view;
mod challenge;
mod charts;
mod compare;
mod env_view;
mod filter_view;
mod glossary;
mod layout;
mod lesson;
mod mc_td_view;
mod menu;
mod overlays;
mod play;
mod reflow;
mod screen;
mod scroll;
pub mod theme;
mod truth_view;
mod widgets;

pub use layout::{MIN_HEIGHT, MIN_WIDTH};
pub use screen::{draw, theme};
pub use theme::Theme;
