//! The environments and the registry that makes them by id (Gymnasium's ids, matched
//! case-insensitively, with short aliases) plus `K=V` arguments.

use crate::rl::env::{Env, EnvError};

/// What `rltutor env list` shows of an environment.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvEntry {
    pub id: &'static str,
    pub aliases: &'static [&'static str],
    pub summary: &'static str,
    /// `(name, accepted values / meaning, default)`.
    pub args: &'static [(&'static str, &'static str, &'static str)],
}

/// Every registered environment, in the order `env list` shows them.
pub fn entries() -> &'static [EnvEntry] {
    &[]
}

/// Makes an environment from its id and `K=V` arguments, wrapped in its time limit.
pub fn make(id: &str, _args: &[(String, String)]) -> Result<Box<dyn Env>, EnvError> {
    let known: Vec<&str> = entries().iter().map(|e| e.id).collect();
    Err(EnvError::UnknownEnv {
        id: id.to_string(),
        suggestion: crate::rl::params::did_you_mean(id, &known),
        known: known.join(", "),
    })
}
