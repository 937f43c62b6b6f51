//! The environments and the registry that makes them by id (Gymnasium's ids, matched
//! case-insensitively, with short aliases) plus `K=V` arguments: [`registry`] holds the
//! table, [`tabular_env`] the one implementation every tabular environment shares.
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
pub mod cartpole;
pub mod dice;
pub mod frozen_lake;
pub mod grid;
pub mod gridworld;
pub mod minatar_breakout;
pub mod registry;
pub mod tabular_env;
pub mod taxi;

pub use registry::{Args, EnvArg, EnvEntry, entries, find, make, tabular_ids};
pub use tabular_env::{TabularEnv, TabularWorld};

use crate::rl::env::{Env, EnvError};
use crate::rl::seeding::Rng;
use rand::SeedableRng;

/// The error for an action out of range, kept out of line so that the step functions
/// stay small enough to inline into the caller's loop.
#[cold]
#[inline(never)]
fn refuse_action(env: &dyn Env, action: usize) -> EnvError {
    match crate::rl::env::check_action(env, action) {
        Err(e) => e,
        Ok(()) => unreachable!("refuse_action is only called for an action out of range"),
    }
}

/// Gymnasium's `reset(seed=...)`: a seed starts the environment's stream afresh; without
/// one the stream continues.
fn reseed(rng: &mut Rng, seed: Option<u64>) {
    if let Some(seed) = seed {
        *rng = Rng::seed_from_u64(seed);
    }
}

/// The first line (FrozenLake, CartPole, the dice) or the last (Taxi) of a text rendering,
/// as Gymnasium's toy-text environments write it: the last action in parentheses, or an
/// empty line.
pub fn last_action_line(names: &[&str], last_action: Option<usize>) -> String {
    match last_action {
        Some(a) => format!("  ({})\n", names[a]),
        None => "\n".to_string(),
    }
}

/// Gymnasium's `utils.colorize`: `\x1b[CODEm` + text + `\x1b[0m`.
pub fn colorize(text: &str, code: &str) -> String {
    format!("\x1b[{code}m{text}\x1b[0m")
}
