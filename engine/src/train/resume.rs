//! What a save file keeps of a run beside the agent, so `run --load` continues exactly: the
//! environment's random stream and the observation the next episode starts from. (The
//! agent keeps its own networks, optimiser, replay buffer, streams and counters.)

use super::session::Session;
use crate::rl::env::Obs;
use crate::rl::seeding::{rng_from_json, rng_to_json};
use serde_json::{Value, json};

impl Session {
    /// The run's own state for a save file's `"run"` object: `env_rng` (the environment's
    /// stream, `null` for an environment that draws nothing), `obs` (where the episode
    /// under way stands) and `episode_length` (its steps so far; a run continues exactly
    /// only from 0, an episode's start, which is where `run --episodes` stops).
    pub fn run_state(&self) -> Value {
        json!({
            "env_rng": self.env.rng().map(rng_to_json),
            "obs": self.obs.to_json(),
            "episode_length": self.episode_length,
        })
    }

    /// Continues the run a save file's `"run"` object describes: the environment's stream
    /// and the next episode's start. Returns a remark when it cannot continue exactly (a
    /// file without the stream, from an older rltutor, or saved mid-episode): the
    /// environment then keeps the fresh stream this session seeded. Errors on a damaged
    /// `"run"` object.
    pub fn resume(&mut self, run: &Value) -> Result<Option<String>, String> {
        if run["player"] == true {
            return Ok(Some(format!(
                "it is a player file: a network trained on {}, its weights rounded to bfloat16, without its optimizer, replay buffer or run; it acts as trained, training on starts a fresh optimizer and an empty buffer, and the environment starts from --seed",
                run["env"].as_str().unwrap_or("its environment")
            )));
        }
        if run.get("env_rng").is_none() {
            return Ok(Some(
                "the file holds no environment stream (an older rltutor wrote it): the environment starts a fresh one from --seed".to_string(),
            ));
        }
        if run["episode_length"].as_u64() != Some(0) {
            return Ok(Some(format!(
                "the file was saved {} steps into an episode: the environment starts a fresh episode from --seed",
                run["episode_length"]
            )));
        }
        let obs = match &run["obs"] {
            Value::Number(n) => n.as_u64().map(|s| Obs::Discrete(s as usize)),
            Value::Array(items) => items
                .iter()
                .map(Value::as_f64)
                .collect::<Option<Vec<f64>>>()
                .map(|v| Obs::vector(&v)),
            _ => None,
        }
        .ok_or_else(|| {
            format!(
                "`run.obs` must be a state number or a list of numbers, got {}",
                run["obs"]
            )
        })?;
        self.env.set_state(obs).map_err(|e| format!("`run.obs`: {e}"))?;
        if !run["env_rng"].is_null() {
            let rng = rng_from_json(&run["env_rng"]).map_err(|e| format!("`run.env_rng`: {e}"))?;
            self.env.set_rng(rng);
        }
        self.obs = obs;
        Ok(None)
    }
}
