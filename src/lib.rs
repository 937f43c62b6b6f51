//! rltutor: a terminal tutor for reinforcement learning.
//!
//! It is built on the engine crate (`engine/`, `rltutor_engine`), re-exported here as `rl`
//! and `train` so that the tutor's modules and tests name it as before.
//!
//! Data flows one way: `rl` (the engine) knows nothing of `train`; `train` knows nothing
//! of `app`; `app` knows nothing of the terminal; `ui` only reads `App`. The engine crate's
//! manifest has no terminal or command-line dependency, so the compiler holds the first two.

pub mod app;
pub mod cli;
pub mod commands;
pub mod error;
pub mod files;
pub mod lesson;
pub mod plain;
pub mod script;
pub mod tui;
pub mod ui;

pub use rltutor_engine::{configured, configured_agent, hyperparams, rl, train};
