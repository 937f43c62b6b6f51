//! What `env` and `solve` need of an environment's transition table.

use crate::error::Failure;

/// The environment's transition table, or a refusal: `env` has none (`why` it would be
/// needed), and the environments that have one.
pub(super) fn transition_table<'a>(
    env: &'a dyn crate::rl::env::Env,
    why: &str,
) -> Result<&'a crate::rl::tabular::TabularModel, Failure> {
    env.tabular().ok_or_else(|| {
        Failure::bad(format!(
            "`{}` has no transition table{why}: {}",
            env.id(),
            crate::rl::envs::tabular_ids().join(", ")
        ))
    })
}
