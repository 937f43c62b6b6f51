//! What A2C and PPO share: a softmax actor and a value critic over one encoded
//! observation, acting by sampling π(·|s), the divergence checks of an update, and the
//! parts of the tutor's view and the save file that do not depend on the loss. Each algorithm keeps only its rollout and its update.

use super::common::{ObsEncoder, argmax, clip_norm, diverged, saved_count};
use super::{AgentView, Diverged, EnvInfo};
use crate::rl::env::{Obs, ObservationSpace};
use crate::rl::nn::Activation;
use crate::rl::nn::actor_critic::{AcOptim, ActorCritic, entropy, policy_of, sample};
use crate::rl::seeding::{self, Rng};
use crate::rl::seeding::{rng_from_json, rng_to_json};
use serde_json::{Value, json};

/// Env steps between `rltutor run`'s greedy "solved?" checks, for A2C and PPO.
pub(crate) const SOLVED_CHECK_EVERY: u64 = 2000;

/// The shape and optimiser settings of the two networks.
pub(crate) struct NetSettings<'a> {
    pub(crate) hidden: &'a [usize],
    pub(crate) activation: Activation,
    pub(crate) shared: bool,
    pub(crate) learning_rate: f64,
    pub(crate) max_grad_norm: f64,
}

impl NetSettings<'_> {
    pub(crate) fn optim(&self) -> AcOptim {
        AcOptim {
            learning_rate: self.learning_rate as f32,
            max_grad_norm: clip_norm(self.max_grad_norm),
        }
    }
}

/// The actor, the critic and the bookkeeping around them.
#[derive(Clone)]
pub(crate) struct AcCore {
    pub(crate) seed: u64,
    pub(crate) n_actions: usize,
    env_id: String,
    observation_space: ObservationSpace,
    pub(crate) encoder: ObsEncoder,
    pub(crate) net: ActorCritic,
    pub(crate) explore_rng: Rng,

    // Scratch buffers, kept to avoid allocating per step.
    pub(crate) inputs: Vec<f32>,
    pub(crate) probs: Vec<f32>,
    pub(crate) log_probs: Vec<f32>,
    pub(crate) grad_logits: Vec<f32>,
    pub(crate) grad_values: Vec<f32>,

    pub(crate) env_steps: u64,
    pub(crate) updates: u64,
}

impl AcCore {
    pub(crate) fn new(env: &EnvInfo, net: &NetSettings, seed: u64) -> Self {
        let encoder = ObsEncoder::new(&env.observation_space, false);
        let ac = ActorCritic::new(
            encoder.dim(),
            net.hidden,
            net.activation,
            env.n_actions,
            net.shared,
            net.optim(),
            &mut seeding::stream(seed, "init"),
        );
        Self {
            seed,
            n_actions: env.n_actions,
            env_id: env.id.clone(),
            observation_space: env.observation_space.clone(),
            net: ac,
            explore_rng: seeding::stream(seed, "explore"),
            inputs: Vec::new(),
            probs: vec![0.0; env.n_actions],
            log_probs: vec![0.0; env.n_actions],
            grad_logits: Vec::new(),
            grad_values: Vec::new(),
            env_steps: 0,
            updates: 0,
            encoder,
        }
    }

    /// The environment the agent was made for, to rebuild it or list its defaults.
    pub(crate) fn env_info(&self) -> EnvInfo {
        EnvInfo {
            id: self.env_id.clone(),
            observation_space: self.observation_space.clone(),
            n_actions: self.n_actions,
            max_abs_reward: None,
            image: None,
            legal_actions: None,
        }
    }

    /// π(·|s) and log π(·|s) into the scratch buffers (the actor alone).
    pub(crate) fn probabilities_at(&mut self, obs: &Obs) {
        self.inputs.resize(self.encoder.dim(), 0.0);
        self.encoder.encode(obs, &mut self.inputs);
        self.net.forward_policy(&self.inputs, 1);
        policy_of(self.net.logits(0), &mut self.probs, &mut self.log_probs);
    }

    /// π(·|s) and log π(·|s) into the scratch buffers; returns V(s).
    pub(crate) fn policy_at(&mut self, obs: &Obs) -> f32 {
        self.inputs.resize(self.encoder.dim(), 0.0);
        self.encoder.encode(obs, &mut self.inputs);
        self.net.forward(&self.inputs, 1);
        policy_of(self.net.logits(0), &mut self.probs, &mut self.log_probs);
        self.net.value(0)
    }

    /// `a ~ π(·|s)` from the agent's exploration stream.
    pub(crate) fn act(&mut self, obs: &Obs) -> usize {
        self.probabilities_at(obs);
        sample(&self.probs, &mut self.explore_rng)
    }

    /// The most probable action, ties broken with the evaluator's `rng`.
    pub(crate) fn greedy_action(&mut self, obs: &Obs, rng: &mut Rng) -> usize {
        self.probabilities_at(obs);
        argmax(&self.probs, Some(rng))
    }

    /// Zeroed gradient buffers for a batch of `batch` forward passes.
    pub(crate) fn clear_grads(&mut self, batch: usize) {
        self.grad_logits.clear();
        self.grad_logits.resize(batch * self.n_actions, 0.0);
        self.grad_values.clear();
        self.grad_values.resize(batch, 0.0);
    }

    /// Fails when the loss is not a number.
    pub(crate) fn check_loss(&self, loss: f64) -> Result<(), Diverged> {
        if loss.is_finite() {
            return Ok(());
        }
        let what = if loss.is_nan() {
            "loss is NaN"
        } else {
            "loss is infinite"
        };
        Err(diverged(self.env_steps, what))
    }

    /// One optimiser step on the gradients in the buffers; fails when a weight is no
    /// longer finite.
    pub(crate) fn step(&mut self) -> Result<(), Diverged> {
        self.net.backward_and_step(&self.grad_logits, &self.grad_values);
        if !self.net.is_finite() {
            return Err(diverged(self.env_steps, "a weight is no longer a finite number"));
        }
        Ok(())
    }

    /// V(s), the entropy of π(·|s), `extra` numbers, the update count, and whether learning
    /// has stopped.
    pub(crate) fn inspect(&mut self, obs: &Obs, extra: &[(&'static str, f64)]) -> AgentView {
        let v = self.policy_at(obs);
        let mut scalars = vec![
            ("V(s)", f64::from(v)),
            ("entropy", f64::from(entropy(&self.probs, &self.log_probs))),
        ];
        scalars.extend_from_slice(extra);
        scalars.push(("updates", self.updates as f64));
        AgentView {
            q_values: None,
            probabilities: Some(self.probs.iter().map(|&p| f64::from(p)).collect()),
            q_table: None,
            scalars,
            state_values: None,
        }
    }

    /// The save file's fields common to both algorithms; `rngs` are the algorithm's own
    /// streams besides exploration.
    pub(crate) fn save_into(&self, json: &mut Value, rngs: &[(&str, &Rng)]) {
        let mut rng = serde_json::Map::new();
        rng.insert("explore".to_string(), rng_to_json(&self.explore_rng));
        for (name, r) in rngs {
            rng.insert(name.to_string(), rng_to_json(r));
        }
        json["seed"] = json!(self.seed);
        json["networks"] = self.net.to_json();
        json["rng"] = Value::Object(rng);
        json["counters"] = json!({"env_steps": self.env_steps, "updates": self.updates});
    }

    /// Restores what [`AcCore::save_into`] wrote.
    pub(crate) fn restore(&mut self, json: &Value) -> Result<(), String> {
        self.net.restore_json(&json["networks"])?;
        self.explore_rng = rng_from_json(&json["rng"]["explore"])?;
        let counters = &json["counters"];
        self.env_steps = saved_count(counters, "env_steps")?;
        self.updates = saved_count(counters, "updates")?;
        Ok(())
    }
}

/// An actor-critic agent's hyperparameters (`hyperparams!` with the constructor `for_env`):
/// the algorithm's own, then the ones A2C and PPO share — the two networks' shape, the
/// gradient clip, whether advantages are normalised (its default and doc given first, as
/// they differ) and the `train_steps` budget.
macro_rules! actor_critic_hyperparams {
    (
        $(#[$meta:meta])*
        pub struct $name:ident;
        normalize_advantage: $normalize:expr, $normalize_doc:literal;
        $($own:tt)*
    ) => {
        $crate::hyperparams! {
            $(#[$meta])*
            pub struct $name;
            defaults: fn for_env(env);
            specs: d;
            $($own)*
            hidden: Vec<usize> = vec![64, 64], $crate::rl::params::hidden_sizes(), false,
                "hidden layer sizes of the actor and the critic, e.g. 64,64";
            activation: $crate::rl::nn::Activation = $crate::rl::nn::Activation::Tanh,
                $crate::rl::params::ParamKind::Choice($crate::rl::nn::Activation::NAMES), false,
                "non-linearity of the hidden layers";
            shared: bool = false, $crate::rl::params::ParamKind::Bool, false,
                "one network with two heads (policy and value) instead of two";
            max_grad_norm: f64 = 0.5, $crate::rl::params::float(0.0, 1e6), true,
                "clip each network's gradient norm to this (0: no clipping)";
            normalize_advantage: bool = $normalize, $crate::rl::params::ParamKind::Bool, true, $normalize_doc;
            train_steps: u64 = 100_000, $crate::rl::params::int(1, 1_000_000_000), true,
                "environment steps `rltutor run` trains for when given no --episodes/--steps";
        }
    };
}
pub(crate) use actor_critic_hyperparams;

/// What an actor-critic agent (a struct with `cfg: $config` and `core: AcCore`, and a
/// `with_config` constructor) derives from its config: the network settings, the
/// constructor `new` with the defaults, the accessors `config` and `updates_done`, and its
/// [`Configured`](super::kit::Configured) impl. A live change reaches the optimisers.
macro_rules! actor_critic_config {
    ($agent:ty, $config:ident, $kind:literal) => {
        impl $config {
            fn nets(&self) -> $crate::rl::agents::actor_critic::NetSettings<'_> {
                $crate::rl::agents::actor_critic::NetSettings {
                    hidden: &self.hidden,
                    activation: self.activation,
                    shared: self.shared,
                    learning_rate: self.learning_rate,
                    max_grad_norm: self.max_grad_norm,
                }
            }
        }

        impl $agent {
            pub fn new(env: &$crate::rl::agents::EnvInfo, seed: u64) -> Self {
                Self::with_config(env, $config::for_env(env), seed)
            }

            pub fn config(&self) -> &$config {
                &self.cfg
            }

            /// Gradient updates so far.
            pub fn updates_done(&self) -> u64 {
                self.core.updates
            }

            fn apply_live_params(&mut self) {
                self.core.net.set_optim(self.cfg.nets().optim());
            }
        }

        $crate::rl::agents::kit::configured!($agent, $config, $kind, via core);
    };
}
pub(crate) use actor_critic_config;

/// The `Agent` methods A2C and PPO share, inside their `impl Agent`: the configured ones,
/// acting through the core, the `train_steps` budget and the solved check's interval.
macro_rules! actor_critic_methods {
    () => {
        $crate::rl::agents::kit::configured_agent!();

        fn act(&mut self, obs: &$crate::rl::env::Obs) -> usize {
            self.core.act(obs)
        }

        fn greedy_action(&mut self, obs: &$crate::rl::env::Obs, rng: &mut $crate::rl::seeding::Rng) -> usize {
            self.core.greedy_action(obs, rng)
        }

        fn default_budget(&self) -> Option<$crate::rl::agents::TrainingBudget> {
            Some($crate::rl::agents::TrainingBudget::Steps(
                self.cfg.train_steps,
            ))
        }

        /// The session's solved check runs every 2000 steps (at an episode's end).
        fn solved_check_every(&self) -> Option<u64> {
            Some($crate::rl::agents::actor_critic::SOLVED_CHECK_EVERY)
        }
    };
}
pub(crate) use actor_critic_methods;
