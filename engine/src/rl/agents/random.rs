//! The random agent: uniform actions, learns nothing. The baseline every lesson starts from.

use super::{Agent, AgentView, Diverged, EnvInfo, Experience, Learned, ParamEffect};
use crate::rl::env::Obs;
use crate::rl::params::{self, ParamError, ParamSpec, ParamValue};
use crate::rl::seeding::{self, Rng};
use rand::RngExt;

#[derive(Clone)]
pub struct RandomAgent {
    n_actions: usize,
    /// The action count of each state when the states differ (MaxBias).
    legal: Option<Vec<usize>>,
    rng: Rng,
}

impl RandomAgent {
    pub fn new(env: &EnvInfo, seed: u64) -> Self {
        Self {
            n_actions: env.n_actions,
            legal: env.legal_actions.clone(),
            rng: seeding::stream(seed, "explore"),
        }
    }

    /// How many actions the observed state allows.
    fn legal_in(&self, obs: &Obs) -> usize {
        match (&self.legal, obs) {
            (Some(k), Obs::Discrete(s)) => k.get(*s).copied().unwrap_or(self.n_actions),
            _ => self.n_actions,
        }
    }
}

impl RandomAgent {
    /// Restores an agent written by [`Agent::save`], random stream included.
    pub fn load(json: &serde_json::Value, env: &EnvInfo) -> Result<Self, String> {
        Ok(Self {
            n_actions: env.n_actions,
            legal: env.legal_actions.clone(),
            rng: seeding::rng_from_json(&json["rng"])?,
        })
    }
}

impl Agent for RandomAgent {
    fn kind(&self) -> &'static str {
        "random"
    }

    fn act(&mut self, obs: &Obs) -> usize {
        self.rng.random_range(0..self.legal_in(obs))
    }

    fn greedy_action(&mut self, obs: &Obs, rng: &mut Rng) -> usize {
        rng.random_range(0..self.legal_in(obs))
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

    fn inspect(&mut self, obs: &Obs) -> AgentView {
        let legal = self.legal_in(obs);
        AgentView {
            probabilities: Some(vec![1.0 / legal as f64; legal]),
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
