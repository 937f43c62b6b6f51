//! What the environments share beyond the table: the refusal of an action out of range,
//! reseeding on reset, and the text conventions of Gymnasium's toy-text renderings.

use crate::rl::env::{Env, EnvError};
use crate::rl::seeding::Rng;
use rand::SeedableRng;

/// The error for an action out of range, kept out of line so that the step functions
/// stay small enough to inline into the caller's loop.
#[cold]
#[inline(never)]
pub(super) fn refuse_action(env: &dyn Env, action: usize) -> EnvError {
    match crate::rl::env::check_action(env, action) {
        Err(e) => e,
        Ok(()) => unreachable!("refuse_action is only called for an action out of range"),
    }
}

/// Gymnasium's `reset(seed=...)`: a seed starts the environment's stream afresh; without
/// one the stream continues.
pub(super) fn reseed(rng: &mut Rng, seed: Option<u64>) {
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
