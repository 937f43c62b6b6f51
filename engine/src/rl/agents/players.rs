//! Trained agents compiled into rltutor, so that a lesson can show a strong player at once
//! (`load = "breakout-dqn"` in a lesson's `[page.setup.agent]`). Each is a player file
//! from `assets/` (`dqn_net::player_file`); BENCHMARKS.md gives the command that made it.

use super::{Agent, EnvInfo};

/// A built-in trained agent.
pub struct Player {
    /// What a lesson names it by.
    pub name: &'static str,
    /// The agent kind the file holds.
    pub kind: &'static str,
    /// The environment it was trained on.
    pub env: &'static str,
    /// The player file's text.
    json: &'static str,
}

pub const PLAYERS: &[Player] = &[Player {
    name: "breakout-dqn",
    kind: "dqn",
    env: "MinAtar/Breakout-v1",
    json: include_str!("../../../../assets/breakout-dqn.json"),
}];

/// The built-in player named `name`.
pub fn find(name: &str) -> Option<&'static Player> {
    PLAYERS.iter().find(|p| p.name == name)
}

/// The names a lesson may load, for error messages.
pub fn names() -> String {
    PLAYERS.iter().map(|p| p.name).collect::<Vec<_>>().join(", ")
}

impl Player {
    /// The trained agent, for `env`. The error says why it cannot be loaded there.
    pub fn load(&self, env: &EnvInfo) -> Result<Box<dyn Agent>, String> {
        if !env.id.eq_ignore_ascii_case(self.env) {
            return Err(format!(
                "`{}` was trained on {}, not on {}",
                self.name, self.env, env.id
            ));
        }
        let json: serde_json::Value =
            serde_json::from_str(self.json).map_err(|e| format!("`{}` is damaged: {e}", self.name))?;
        super::load(&json, env).map_err(|e| format!("`{}` cannot be loaded: {e}", self.name))
    }
}
