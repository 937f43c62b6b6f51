//! The random agent: uniform actions, learns nothing. The baseline every lesson starts from.

use super::{Agent, AgentView, Diverged, EnvInfo, Experience, Learned, ParamEffect};
use crate::rl::env::Obs;
use crate::rl::params::{self, ParamError, ParamSpec, ParamValue};
use crate::rl::seeding::{self, Rng};
use rand::RngExt;

#[derive(Clone)]
pub struct RandomAgent {
    n_actions: usize,
    rng: Rng,
}

impl RandomAgent {
    pub fn new(env: &EnvInfo, seed: u64) -> Self {
        Self {
            n_actions: env.n_actions,
            rng: seeding::stream(seed, "explore"),
        }
    }
}

impl RandomAgent {
    /// Restores an agent written by [`Agent::save`], random stream included.
    pub fn load(json: &serde_json::Value, env: &EnvInfo) -> Result<Self, String> {
        Ok(Self {
            n_actions: env.n_actions,
            rng: seeding::rng_from_json(&json["rng"])?,
        })
    }
}

impl Agent for RandomAgent {
    fn kind(&self) -> &'static str {
        "random"
    }

    fn act(&mut self, _obs: &Obs) -> usize {
        self.rng.random_range(0..self.n_actions)
    }

    fn greedy_action(&mut self, _obs: &Obs, rng: &mut Rng) -> usize {
        rng.random_range(0..self.n_actions)
    }

    fn observe(&mut self, _experience: &Experience) -> Result<Learned, Diverged> {
        Ok(Learned::default())
    }

    fn param_specs(&self) -> Vec<ParamSpec> {
        Vec::new()
    }

    fn param_values(&self) -> Vec<(&'static str, ParamValue)> {
        Vec::new()
    }

    fn set_param(&mut self, name: &str, _value: &str) -> Result<ParamEffect, ParamError> {
        params::find("random", &[], name).map(|_| ParamEffect::Live)
    }

    fn inspect(&mut self, _obs: &Obs) -> AgentView {
        AgentView {
            probabilities: Some(vec![1.0 / self.n_actions as f64; self.n_actions]),
            ..AgentView::default()
        }
    }

    fn save(&self) -> serde_json::Value {
        serde_json::json!({
            "format": "rltutor-agent",
            "version": super::SAVE_VERSION,
            "kind": "random",
            "rng": seeding::rng_to_json(&self.rng),
        })
    }
}
