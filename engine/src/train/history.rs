//! What a training run did, so that it can be done again: the settings it started from,
//! the live edits made while it trained (each at the step it was made) and how far it
//! trained. A session is deterministic, so replaying a history gives the same agent, the
//! same evaluation and the same next update — `progress verify` re-checks a student's
//! pass this way.

use super::config::SessionConfig;
use serde::{Deserialize, Serialize};

/// One live edit: `name = value` applied after `step` steps (`episode` episodes) of training.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Edit {
    pub name: String,
    pub value: String,
    pub step: u64,
    pub episode: usize,
}

/// A run since its agent was last made fresh (a rebuild, a reset, or an edit that restarts
/// the agent): its starting settings and seed, the live edits since, and its length.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunHistory {
    pub env_args: Vec<(String, String)>,
    /// The settings the agent was made with, in the order they were applied.
    pub settings: Vec<(String, String)>,
    pub seed: u64,
    /// The built-in player the agent started as ([`SessionConfig::load`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load: Option<String>,
    #[serde(default)]
    pub edits: Vec<Edit>,
    /// Steps and episodes trained.
    pub steps: u64,
    pub episodes: usize,
}

impl RunHistory {
    /// The session the run started as, for the environment and agent given.
    pub fn start(&self, env_id: &str, agent: &str) -> SessionConfig {
        SessionConfig {
            load: self.load.clone(),
            env_id: env_id.to_string(),
            env_args: self.env_args.clone(),
            agent: agent.to_string(),
            settings: self.settings.clone(),
            seed: self.seed,
        }
    }

    /// Each setting as it stood at the end of the run: the start's, then each edit's.
    pub fn final_settings(&self) -> Vec<(String, String)> {
        let mut settings = self.settings.clone();
        for e in &self.edits {
            settings.retain(|(k, _)| *k != e.name);
            settings.push((e.name.clone(), e.value.clone()));
        }
        settings
    }
}

/// Why a history cannot be replayed: it is not one a run could have made.
pub type ReplayError = String;
