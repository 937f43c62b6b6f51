//! The environments and the registry that makes them by id (Gymnasium's ids, matched
//! case-insensitively, with short aliases) plus `K=V` arguments: [`registry`] holds the
//! table, [`args`] the arguments every constructor reads, [`tabular_env`] the one
//! implementation every tabular environment shares and [`common`] what the others share.
//!
//! Every environment made here is wrapped in [`crate::rl::env::TimeLimit`], which also refuses to step an
//! episode that has ended. Every environment accepts `max_episode_steps=N` (or `none`) on
//! top of its own arguments.

// Issue 16 (Monte Carlo, TD): Blackjack and the random walk.
pub mod blackjack;
pub mod random_walk;

// Issue 16 (bandits, cliff walking): the bandit testbed, CliffWalking.
pub mod bandit;
pub mod cliff_walking;
pub mod max_bias;
// (end of issue 16's bandits block)
pub mod args;
pub mod cartpole;
pub mod common;
pub mod dice;
pub mod frozen_lake;
pub mod grid;
pub mod gridworld;
pub mod minatar_breakout;
pub mod registry;
pub mod tabular_env;
pub mod taxi;

pub use args::{Args, EnvArg};
pub use common::{colorize, last_action_line};
pub use registry::{EnvEntry, entries, find, make, tabular_ids};
pub use tabular_env::{TabularEnv, TabularWorld};
