//! What a session is made from: the environment, the agent, its settings and the run's
//! seed. A run's history ([`super::history`]) starts from one, as does every session.

/// What a session is made from. Same config, same numbers.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SessionConfig {
    pub env_id: String,
    pub env_args: Vec<(String, String)>,
    pub agent: String,
    /// Hyperparameters as `name=value` pairs, applied in order.
    pub settings: Vec<(String, String)>,
    pub seed: u64,
    /// A built-in trained agent ([`crate::rl::agents::players`]) to start from instead of a fresh one
    /// (a lesson's `load`); `settings` are applied to it.
    pub load: Option<String>,
}
