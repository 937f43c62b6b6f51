//! rltutor: a terminal tutor for reinforcement learning.
//!
//! Data flows one way: `rl` (the engine) knows nothing of `train`; `train` knows nothing
//! of `app`; `app` knows nothing of the terminal; `ui` only reads `App`.

pub mod app;
pub mod cli;
pub mod commands;
pub mod error;
pub mod files;
pub mod lesson;
pub mod plain;
pub mod rl;
pub mod script;
pub mod train;
pub mod tui;
pub mod ui;
