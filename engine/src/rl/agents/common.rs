//! Pieces every neural agent uses: turning observations into network inputs, greedy
//! choices, the checks and parameter replay of a save file, and the environment's solved
//! line.

use super::{Agent, Diverged, EnvInfo, ParamEffect, Term};
use crate::rl::env::{Obs, ObservationSpace};
use crate::rl::nn::Mlp;
use crate::rl::nn::persist::mlp_from_json;
use crate::rl::params::{self, Hyperparams, ParamError};
use crate::rl::seeding::Rng;
use rand::RngExt;
use serde_json::{Value, json};

/// Turns observations into network inputs: vectors as they are (optionally scaled), state
/// indices one-hot.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ObsEncoder {
    dim: usize,
    /// `Some(scale)` for vector observations, `None` for one-hot states.
    scale: Option<Vec<f32>>,
}

impl ObsEncoder {
    pub(crate) fn new(space: &ObservationSpace, scale_obs: bool) -> Self {
        match space {
            ObservationSpace::Discrete(n) => Self { dim: *n, scale: None },
            ObservationSpace::Box { high, .. } => Self {
                dim: high.len(),
                scale: Some(
                    high.iter()
                        .map(|&h| {
                            if scale_obs && h.is_finite() && h > 0.0 {
                                (1.0 / h) as f32
                            } else {
                                1.0
                            }
                        })
                        .collect(),
                ),
            },
        }
    }

    pub(crate) fn dim(&self) -> usize {
        self.dim
    }

    /// Writes the encoding of `obs` into `out` (`dim` long).
    pub(crate) fn encode(&self, obs: &Obs, out: &mut [f32]) {
        match (obs, &self.scale) {
            (Obs::Vector(v), Some(scale)) => {
                for ((o, &x), &s) in out.iter_mut().zip(v.as_slice()).zip(scale) {
                    // Gymnasium hands CartPole's state to agents cast to f32.
                    *o = (x as f32) * s;
                }
            }
            // A board's 0/1 values as floats (MinAtar), scaled like any vector.
            (Obs::Binary(b), Some(scale)) => {
                for ((o, x), &s) in out.iter_mut().zip(b.iter()).zip(scale) {
                    *o = f32::from(u8::from(x)) * s;
                }
            }
            (Obs::Discrete(s), None) => {
                out.fill(0.0);
                if *s < out.len() {
                    out[*s] = 1.0;
                }
            }
            // An env handing the wrong kind of observation is a bug in the caller.
            _ => panic!("observation {obs:?} does not match the agent's observation space"),
        }
    }

    /// Appends the encoding of `obs` to `out`.
    pub(crate) fn push(&self, obs: &Obs, out: &mut Vec<f32>) {
        let start = out.len();
        out.resize(start + self.dim, 0.0);
        self.encode(obs, &mut out[start..]);
    }
}

/// The index of the largest value, ties broken uniformly with `rng` (if given) or towards
/// the lowest index.
pub(crate) fn argmax(values: &[f32], rng: Option<&mut Rng>) -> usize {
    let max = values.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let ties = values.iter().filter(|&&v| v == max).count();
    let pick = match rng {
        Some(rng) if ties > 1 => rng.random_range(0..ties),
        _ => 0,
    };
    values
        .iter()
        .enumerate()
        .filter(|&(_, &v)| v == max)
        .nth(pick)
        .map_or(0, |(i, _)| i)
}

/// The layer sizes of a network from `inputs` through `hidden` to `outputs`.
pub(crate) fn layer_sizes(inputs: usize, hidden: &[usize], outputs: usize) -> Vec<usize> {
    let mut sizes = vec![inputs];
    sizes.extend(hidden);
    sizes.push(outputs);
    sizes
}

/// The gradient-norm clip of a `max_grad_norm` setting (0 turns clipping off).
pub(crate) fn clip_norm(max_grad_norm: f64) -> Option<f32> {
    (max_grad_norm > 0.0).then_some(max_grad_norm as f32)
}

/// Training stopped by a number that is no longer finite; lowering the learning rate helps.
pub(crate) fn diverged(step: u64, what: &str) -> Diverged {
    Diverged {
        step,
        what: what.to_string(),
        advice: "learning_rate".to_string(),
    }
}

/// Scales to mean 0, standard deviation 1 (population std, + 1e-8 as SB3).
pub(crate) fn normalize(x: &mut [f64]) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let std = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
    for v in x {
        *v = (*v - mean) / (std + 1e-8);
    }
}

/// Checks `format`, `version` and `kind` of a saved agent.
pub(crate) fn check_header(json: &Value, kind: &str) -> Result<(), String> {
    if json["format"] != "rltutor-agent" {
        return Err("not a saved rltutor agent (`format` is not \"rltutor-agent\")".to_string());
    }
    if json["version"] != super::SAVE_VERSION {
        return Err(format!(
            "saved agent version {} is not supported (expected {})",
            json["version"],
            super::SAVE_VERSION
        ));
    }
    if json["kind"] != kind {
        return Err(format!("saved agent is `{}`, not `{kind}`", json["kind"]));
    }
    Ok(())
}

/// A saved parameter value as the text `set_param` parses.
pub(crate) fn param_text(value: &Value) -> String {
    match value {
        Value::String(s) => s.clone(),
        Value::Array(items) => items.iter().map(param_text).collect::<Vec<_>>().join(","),
        other => other.to_string(),
    }
}

/// Applies saved hyperparameters (`{"name": value}`) through `set_param`, in the order of
/// the agent's specs.
/// Hyperparameters and choice values saved under an older name, as (old, new): older
/// files still load.
const RENAMED: &[(&str, &str)] = &[("thesis_k", "log_k")];
const RENAMED_VALUES: &[(&str, &str)] = &[("thesis", "log")];

/// The text of hyperparameter `name` in a save file's `params`, read under its old name
/// too, with an old choice value given its current name.
pub(crate) fn saved_param(params: &serde_json::Map<String, Value>, name: &str) -> Option<String> {
    let old_name = RENAMED.iter().find(|(_, now)| *now == name).map(|(was, _)| *was);
    let value = params
        .get(name)
        .or_else(|| old_name.and_then(|n| params.get(n)))?;
    let text = param_text(value);
    Some(match RENAMED_VALUES.iter().find(|(was, _)| *was == text) {
        Some((_, now)) => now.to_string(),
        None => text,
    })
}

pub(crate) fn apply_saved_params(agent: &mut dyn Agent, params: &Value) -> Result<(), String> {
    let map = params.as_object().ok_or("`params` must be an object")?;
    for spec in agent.param_specs() {
        if let Some(text) = saved_param(map, spec.name) {
            agent.set_param(spec.name, &text).map_err(|e| e.to_string())?;
        }
    }
    Ok(())
}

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
/// type `$config` (made by `hyperparams!` with the constructor `for_env`), has the
/// constructors `new(env, seed)` and `with_config(env, cfg, seed)` and an inherent
/// `apply_live_params`, and finds `env_info()` and `seed` on itself or on the field named
/// after `via`. A restarting change rebuilds it with the same seed.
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
        "version": super::SAVE_VERSION,
        "kind": agent.kind(),
        "params": super::params_json(agent),
    })
}

/// A saved network that must have the shape of `like` (the one the saved hyperparameters
/// and the environment build); `what` names it in the message.
pub fn saved_mlp(json: &Value, like: &Mlp<f32>, what: &str) -> Result<Mlp<f32>, String> {
    let net = mlp_from_json(json)?;
    if net.sizes() != like.sizes() {
        return Err(format!(
            "the saved {what} has sizes {:?}, but this environment and `hidden` need {:?}",
            net.sizes(),
            like.sizes()
        ));
    }
    Ok(net)
}

/// An explanation's terms from rows of (symbol, meaning, value).
pub(crate) fn terms(rows: &[(&str, &str, f64)]) -> Vec<Term> {
    rows.iter()
        .map(|&(symbol, meaning, value)| Term::new(symbol, meaning, value))
        .collect()
}

/// A number as an update's substituted rule writes it: at most four decimals, no trailing
/// zeros, never "-0".
pub(crate) fn rule_number(x: f64) -> String {
    let text = format!("{x:.4}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" {
        "0".to_string()
    } else {
        text.to_string()
    }
}

/// Restores the fields `$field` of `$into` from the save file's section `$json` (named
/// `$section` in messages), each saved under its own name (see [`saved_field`]).
macro_rules! restore_fields {
    ($into:ident from $json:expr, $section:literal: $($field:ident),+ $(,)?) => {
        $( $into.$field = $crate::rl::agents::common::saved_field($json, $section, stringify!($field))?; )+
    };
}
pub(crate) use restore_fields;

/// Field `what` of the save file's `section`, deserialised (`section` names it in the
/// message: "rollout `obs`: ...").
pub fn saved_field<T: serde::de::DeserializeOwned>(
    json: &Value,
    section: &str,
    what: &str,
) -> Result<T, String> {
    serde_json::from_value(json[what].clone()).map_err(|e| format!("{section} `{what}`: {e}"))
}

/// A save file's counter `name` (in its `counters` object), a whole number.
pub(crate) fn saved_count(counters: &Value, name: &str) -> Result<u64, String> {
    counters[name]
        .as_u64()
        .ok_or(format!("counter `{name}` must be a whole number"))
}
