//! The scripted headless mode: `rltutor script FILE [--size WxH] [--out DIR]` drives the
//! real tutor — the same [`App`](crate::app::App), keymap, `update` and `ui::draw` a student
//! sees — from a file of commands, with training on the inline trainer in virtual time.
//! Nothing on screen depends on the clock, so a script prints the same bytes every run.
//!
//! The language (see `docs/scripts.md`): one command per line, blank lines and `#`
//! comments ignored; [`command::COMMANDS`] lists them. Exit codes: 2 for a line that is not
//! a command or asks for something impossible (naming `FILE:LINE`), 1 for an `expect` that
//! does not hold (naming `FILE:LINE`, the expected and actual values, and the screen).

pub mod command;
pub mod exec;
mod metrics;
pub mod parse;
mod run;
pub mod screen;
mod teach;

pub use exec::{Executor, Stop};
pub use run::{DEFAULT_SIZE, check, run, run_text};
