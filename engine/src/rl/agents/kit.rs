//! The agent kit: what an agent's file uses to declare its hyperparameters once and get
//! its `kind`, `param_specs`, `param_values`, `set_param`, the start of its `load`, the
//! header of its `save` and its table row's `make` and `load` from them (CONTRIBUTING.md,
//! "Adding an agent"). An agent written outside the crate (a test's toy) uses it too.

use super::common::{apply_saved_params, check_header};
use super::{Agent, EnvInfo, MakeAgentError, ParamEffect, SAVE_VERSION};
use crate::rl::params::{self, Hyperparams, ParamError};
use serde_json::{Value, json};

pub use super::common::{saved_field, saved_mlp};
pub use crate::hyperparams;
/// The save files' JSON, for the macros (a crate using them need not name serde_json).
pub use serde_json;

/// An agent whose hyperparameters are one [`hyperparams!`](crate::rl::params::hyperparams)
/// struct. Its `kind`, `param_specs`, `param_values` and `set_param` follow from this
/// ([`configured_agent!`] writes them into its `impl Agent`), and so does the start of its
/// `load` ([`load_fresh`]).
pub trait Configured: Sized {
    type Config: Hyperparams;
    /// The agent's id (`dqn`): its `kind`, and the name messages use.
    const KIND: &'static str;
    fn config(&self) -> &Self::Config;
    fn config_mut(&mut self) -> &mut Self::Config;
    /// The defaults for the environment the agent was made for (`--set help` lists them).
    fn defaults(&self) -> Self::Config;
    /// Puts a live change into effect where other parts hold a copy of a value (an
    /// optimiser's learning rate, the current ε).
    fn apply_live(&mut self) {}
    /// Builds the agent afresh after a change that needs it (a network's shape).
    fn rebuild(&mut self);
    /// A new agent with its defaults for `env`, seeded.
    fn fresh(env: &EnvInfo, seed: u64) -> Self;
    /// Restores an agent from its save file (header and version already checked).
    fn load_saved(json: &Value, env: &EnvInfo) -> Result<Self, String>;
}

/// The [`Configured`] impl of an agent that keeps its hyperparameters in a field `cfg` of
/// type `$config` (a `hyperparams!` struct with a constructor `for_env`: the macro's own,
/// or one applying the agent's [`Tuned`](super::Tuned) table), has the constructors
/// `new(env, seed)` and `with_config(env, cfg, seed)` and an inherent `apply_live_params`,
/// and finds `env_info()` and `seed` on itself or on the field named after `via`. A
/// restarting change rebuilds it with the same seed.
///
/// A macro, not a generic impl: it reads the agent's own field `cfg` (or `via` another)
/// and calls its inherent constructors, which no trait bound can name without making every
/// agent write the same seven one-line methods by hand.
#[macro_export]
macro_rules! configured {
    ($agent:ty, $config:ident, $kind:literal $(, via $field:ident)?) => {
        impl $crate::rl::agents::kit::Configured for $agent {
            type Config = $config;
            const KIND: &'static str = $kind;

            fn config(&self) -> &$config {
                &self.cfg
            }

            fn config_mut(&mut self) -> &mut $config {
                &mut self.cfg
            }

            fn defaults(&self) -> $config {
                $config::for_env(&self$(.$field)?.env_info())
            }

            fn apply_live(&mut self) {
                self.apply_live_params();
            }

            fn rebuild(&mut self) {
                *self = Self::with_config(&self$(.$field)?.env_info(), self.cfg.clone(), self$(.$field)?.seed);
            }

            fn fresh(env: &$crate::rl::agents::EnvInfo, seed: u64) -> Self {
                Self::new(env, seed)
            }

            fn load_saved(
                json: &$crate::rl::agents::kit::serde_json::Value,
                env: &$crate::rl::agents::EnvInfo,
            ) -> Result<Self, String> {
                Self::load(json, env)
            }
        }
    };
}
pub use crate::configured;

/// `set_param` of a [`Configured`] agent: parse and check against the spec, store, then
/// put it into effect live or rebuild.
pub fn set_configured<A: Configured>(
    agent: &mut A,
    name: &str,
    value: &str,
) -> Result<ParamEffect, ParamError> {
    let specs = agent.defaults().specs();
    if params::set_in(A::KIND, agent.config_mut(), &specs, name, value)? {
        agent.apply_live();
        Ok(ParamEffect::Live)
    } else {
        agent.rebuild();
        Ok(ParamEffect::Restart)
    }
}

/// The `Agent` methods that follow from [`Configured`]: `kind`, `param_specs`,
/// `param_values`, `set_param`. Used inside `impl Agent for X`.
///
/// A macro, not default methods: `Agent` cannot default them from `Configured` (not every
/// agent is one: the random and tabular agents write their own), and a blanket
/// `impl<A: Configured> Agent for A` would leave nothing for the agent's own methods.
#[macro_export]
macro_rules! configured_agent {
    () => {
        fn kind(&self) -> &'static str {
            <Self as $crate::rl::agents::kit::Configured>::KIND
        }

        fn param_specs(&self) -> Vec<$crate::rl::params::ParamSpec> {
            $crate::rl::params::Hyperparams::specs(&$crate::rl::agents::kit::Configured::defaults(self))
        }

        fn param_values(&self) -> Vec<(&'static str, $crate::rl::params::ParamValue)> {
            $crate::rl::params::Hyperparams::values($crate::rl::agents::kit::Configured::config(self))
        }

        fn set_param(
            &mut self,
            name: &str,
            value: &str,
        ) -> Result<$crate::rl::agents::ParamEffect, $crate::rl::params::ParamError> {
            $crate::rl::agents::kit::set_configured(self, name, value)
        }
    };
}
pub use crate::configured_agent;

/// The start of every neural agent's `load`: the header checked, a fresh agent of the
/// saved seed with the saved hyperparameters applied. The caller then restores weights,
/// optimiser state, streams and counters.
pub fn load_fresh<A: Agent + Configured>(json: &Value, env: &EnvInfo) -> Result<A, String> {
    check_header(json, A::KIND)?;
    let seed = json["seed"].as_u64().ok_or("`seed` must be a whole number")?;
    let mut agent = A::fresh(env, seed);
    apply_saved_params(&mut agent, &json["params"])?;
    Ok(agent)
}

/// The fields every save file starts with: format, version, kind and hyperparameters.
pub fn save_header(agent: &dyn Agent) -> Value {
    json!({
        "format": "rltutor-agent",
        "version": SAVE_VERSION,
        "kind": agent.kind(),
        "params": params_json(agent),
    })
}

/// An agent's hyperparameters as a JSON object `{name: value}`, for its save file.
pub fn params_json(agent: &dyn Agent) -> serde_json::Value {
    let params: serde_json::Map<String, serde_json::Value> = agent
        .param_values()
        .into_iter()
        .map(|(name, value)| (name.to_string(), value.to_json()))
        .collect();
    serde_json::Value::Object(params)
}

/// A table row's `make` for a [`Configured`] agent: one with its defaults for `env`, seeded.
pub fn make_configured<A: Agent + Configured + 'static>(
    env: &EnvInfo,
    seed: u64,
) -> Result<Box<dyn Agent>, MakeAgentError> {
    Ok(Box::new(A::fresh(env, seed)))
}

/// A table row's `load` for a [`Configured`] agent: its own `load`, boxed.
pub fn load_configured<A: Agent + Configured + 'static>(
    json: &Value,
    env: &EnvInfo,
) -> Result<Box<dyn Agent>, String> {
    A::load_saved(json, env).map(|agent| Box::new(agent) as Box<dyn Agent>)
}
