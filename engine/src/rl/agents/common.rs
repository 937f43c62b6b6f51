//! Pieces the agents share: turning observations into network inputs, greedy choices,
//! the numbers of an explanation, and reading a save file back (its header, its
//! hyperparameters, its fields). What an agent's file declares itself with is the kit
//! (`kit.rs`).

use super::{Agent, Diverged, SAVE_VERSION, Term};
use crate::rl::env::{Obs, ObservationSpace};
use crate::rl::nn::Mlp;
use crate::rl::nn::persist::mlp_from_json;
use crate::rl::seeding::Rng;
use rand::RngExt;
use serde_json::Value;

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

/// Scales to mean 0, standard deviation 1: the population std (divided by n), + 1e-8.
/// SB3 and PyTorch's REINFORCE example divide by torch's `std()`, the corrected one
/// (n − 1): the two differ by the factor √(n/(n − 1)), under 1 % once n > 50.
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
    if json["version"] != SAVE_VERSION {
        return Err(format!(
            "saved agent version {} is not supported (expected {})",
            json["version"], SAVE_VERSION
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
