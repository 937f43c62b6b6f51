//! Saving and restoring a tabular agent: its hyperparameters, table, counters and stream.

use super::{Rule, SHAPE_PARAMS, TabularQ};
use crate::rl::agents::common::saved_param;
use crate::rl::agents::{Agent, EnvInfo};
use crate::rl::seeding::{rng_from_json, rng_to_json};

impl TabularQ {
    /// Restores an agent saved by [`Agent::save`].
    pub fn load(rule: Rule, json: &serde_json::Value, env: &EnvInfo) -> Result<Self, String> {
        let mut agent = Self::new(rule, env, 0).map_err(|e| e.to_string())?;
        let saved_env = json["env"]["id"].as_str().unwrap_or_default();
        if !saved_env.eq_ignore_ascii_case(&env.id) {
            return Err(format!(
                "the file holds a {} agent trained on `{saved_env}`, not `{}`",
                rule.kind(),
                env.id
            ));
        }
        let params = json["params"].as_object().ok_or("it has no `params` object")?;
        let specs = agent.specs();
        // Shape parameters first, so the table is sized before it is filled.
        for name in SHAPE_PARAMS.into_iter().chain(specs.iter().map(|s| s.name)) {
            if let Some(text) = saved_param(params, name) {
                agent.set_param(name, &text).map_err(|e| e.to_string())?;
            }
        }
        let q = json["q"].as_array().ok_or("it has no `q` table")?;
        if q.len() != agent.q.len() {
            return Err(format!(
                "its Q table has {} entries; this environment and its settings need {}",
                q.len(),
                agent.q.len()
            ));
        }
        for (cell, value) in agent.q.iter_mut().zip(q) {
            *cell = value
                .as_f64()
                .filter(|v| v.is_finite())
                .ok_or("its Q table holds something that is not a finite number")?;
        }
        if rule == Rule::DoubleQ {
            let tables = json["double"].as_array().filter(|t| t.len() == 2);
            let tables = tables.ok_or("it has no `double` pair of Q tables")?;
            for (mine, saved) in agent.double.iter_mut().zip(tables) {
                let saved = saved.as_array().filter(|t| t.len() == mine.len());
                let saved = saved.ok_or("its `double` tables are not the size of its `q` table")?;
                for (cell, value) in mine.iter_mut().zip(saved) {
                    *cell = value
                        .as_f64()
                        .filter(|v| v.is_finite())
                        .ok_or("its `double` tables hold something that is not a finite number")?;
                }
            }
        }
        agent.episode = json["episode"].as_u64().ok_or("it has no `episode` count")?;
        agent.steps = json["steps"].as_u64().ok_or("it has no `steps` count")?;
        agent.rng = rng_from_json(&json["rng"])?;
        agent.pending = match &json["pending"] {
            serde_json::Value::Null => None,
            p => {
                let s = p[0].as_u64().ok_or("bad `pending`")? as usize;
                let a = p[1].as_u64().ok_or("bad `pending`")? as usize;
                if s >= agent.n_states() || a >= agent.n_actions {
                    return Err("`pending` is out of range".to_string());
                }
                Some((s, a))
            }
        };
        agent.refresh_schedules();
        Ok(agent)
    }

    /// What [`Agent::save`] writes.
    pub(super) fn save_json(&self) -> serde_json::Value {
        let params: serde_json::Map<String, serde_json::Value> = self
            .values()
            .into_iter()
            .map(|(name, value)| (name.to_string(), value.to_json()))
            .collect();
        let mut json = serde_json::json!({
            "format": "rltutor-agent",
            "version": crate::rl::agents::SAVE_VERSION,
            "kind": self.rule.kind(),
            "env": {"id": self.env_id, "n_states": self.n_states(), "n_actions": self.n_actions},
            "params": params,
            "q": self.q,
            "episode": self.episode,
            "steps": self.steps,
            "rng": rng_to_json(&self.rng),
            "pending": self.pending.map(|(s, a)| serde_json::json!([s, a])),
        });
        if self.rule == Rule::DoubleQ {
            json["double"] = serde_json::json!(self.double);
        }
        json
    }
}
