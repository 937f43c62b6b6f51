//! Advantage actor-critic (A2C; Mnih et al. 2016, synchronous, one environment).
//!
//! The actor is a softmax policy π(a|s); the critic estimates V(s). Every `n_steps`
//! transitions (or at an episode's end) the agent forms n-step returns
//! `R_t = r_t + γ·r_{t+1} + … + γ^k·V(s_{t+k})` — with `n_steps = 1` that is TD(0) — and
//! the advantage `A_t = R_t − V(s_t)`, the critic's TD error: how much better the step
//! went than the critic expected. One gradient step on
//!
//! `L = −mean(A_t·log π(a_t|s_t)) + vf_coef·mean((R_t − V(s_t))²) − ent_coef·mean(H(π(·|s_t)))`
//!
//! pushes up actions that beat the critic, pulls V towards the returns, and keeps the
//! policy from collapsing too early. A terminated step bootstraps from 0, a truncated one
//! (time limit) from V(s′): the pole had not fallen, the clock ran out.
//!
//! Early stopping (`stop_return`): once the mean return of the last `stop_window` training
//! episodes reaches it, learning stops and the policy is kept — the cure for the forgetting
//! that plain actor-critic shows on CartPole after it has solved it.

use super::common::{ObsEncoder, apply_saved_params, argmax, check_header};
use super::{
    Agent, AgentView, Diverged, EnvInfo, Experience, Explanation, Learned, ParamEffect, Term, TrainingBudget,
};
use crate::rl::env::{Obs, ObservationSpace};
use crate::rl::nn::Activation;
use crate::rl::nn::actor_critic::{
    AcOptim, ActorCritic, add_entropy_grad, add_log_prob_grad, entropy, policy_of, sample,
};
use crate::rl::nn::persist::{rng_from_json, rng_to_json};
use crate::rl::params::{self, ParamError, ParamKind, ParamSpec, ParamValue};
use crate::rl::seeding::{self, Rng};
use serde_json::{Value, json};
use std::collections::VecDeque;

/// Env steps between `rltutor run`'s greedy "solved?" checks, for A2C and PPO.
pub(crate) const SOLVED_CHECK_EVERY: u64 = 2000;

/// A2C's hyperparameters.
#[derive(Clone, Debug, PartialEq)]
pub struct A2cConfig {
    pub learning_rate: f64,
    pub gamma: f64,
    /// Transitions per update; 1 is TD(0).
    pub n_steps: usize,
    pub ent_coef: f64,
    pub vf_coef: f64,
    pub hidden: Vec<usize>,
    pub activation: Activation,
    /// One network with two heads instead of two networks.
    pub shared: bool,
    /// 0 turns clipping off.
    pub max_grad_norm: f64,
    pub normalize_advantage: bool,
    /// Stop learning when the recent training mean reaches this (0: never).
    pub stop_return: f64,
    pub stop_window: usize,
    /// Env steps `rltutor run` trains for by default.
    pub train_steps: u64,
}

impl A2cConfig {
    /// The defaults for an environment: CartPole's solved line as `stop_return`.
    pub fn for_env(env: &EnvInfo) -> Self {
        Self {
            learning_rate: 1e-3,
            gamma: 0.99,
            n_steps: 8,
            ent_coef: 0.0,
            vf_coef: 0.5,
            hidden: vec![64, 64],
            activation: Activation::Tanh,
            shared: false,
            max_grad_norm: 0.5,
            normalize_advantage: false,
            stop_return: solved_return(env),
            stop_window: 10,
            train_steps: 300_000,
        }
    }
}

/// The environment's solved line (CartPole-v1: 475), or 0 when it has none.
pub(crate) fn solved_return(env: &EnvInfo) -> f64 {
    crate::rl::envs::make(&env.id, &[])
        .ok()
        .and_then(|e| e.reward_threshold())
        .unwrap_or(0.0)
}

pub(crate) fn float(min: f64, max: f64, log_scale: bool) -> ParamKind {
    ParamKind::Float { min, max, log_scale }
}

pub(crate) fn spec(
    name: &'static str,
    doc: &'static str,
    kind: ParamKind,
    default: ParamValue,
    live: bool,
) -> ParamSpec {
    ParamSpec {
        name,
        doc,
        kind,
        default,
        live,
    }
}

pub(crate) fn hidden_kind() -> ParamKind {
    ParamKind::IntList {
        min: 1,
        max: 4096,
        min_len: 1,
        max_len: 8,
    }
}

pub(crate) fn int_list(v: &[usize]) -> ParamValue {
    ParamValue::IntList(v.iter().map(|&h| h as i64).collect())
}

pub fn a2c_param_specs(d: &A2cConfig) -> Vec<ParamSpec> {
    vec![
        spec(
            "learning_rate",
            "Adam's step size for the actor and the critic",
            float(1e-6, 1.0, true),
            ParamValue::Float(d.learning_rate),
            true,
        ),
        spec(
            "gamma",
            "discount factor γ in R_t = r_t + γ·R_{t+1}",
            float(0.0, 1.0, false),
            ParamValue::Float(d.gamma),
            true,
        ),
        spec(
            "n_steps",
            "transitions per update; 1 is TD(0), more is an n-step return",
            ParamKind::Int { min: 1, max: 4096 },
            ParamValue::Int(d.n_steps as i64),
            true,
        ),
        spec(
            "ent_coef",
            "weight of the entropy bonus (keeps the policy exploring)",
            float(0.0, 1.0, false),
            ParamValue::Float(d.ent_coef),
            true,
        ),
        spec(
            "vf_coef",
            "weight of the critic's loss (R_t − V(s_t))² in the total loss",
            float(0.0, 100.0, false),
            ParamValue::Float(d.vf_coef),
            true,
        ),
        spec(
            "hidden",
            "hidden layer sizes of the actor and the critic, e.g. 64,64",
            hidden_kind(),
            int_list(&d.hidden),
            false,
        ),
        spec(
            "activation",
            "non-linearity of the hidden layers",
            ParamKind::Choice(Activation::NAMES),
            ParamValue::Choice(d.activation.name().into()),
            false,
        ),
        spec(
            "shared",
            "one network with two heads (policy and value) instead of two",
            ParamKind::Bool,
            ParamValue::Bool(d.shared),
            false,
        ),
        spec(
            "max_grad_norm",
            "clip each network's gradient norm to this (0: no clipping)",
            float(0.0, 1e6, false),
            ParamValue::Float(d.max_grad_norm),
            true,
        ),
        spec(
            "normalize_advantage",
            "scale each update's advantages to mean 0, standard deviation 1",
            ParamKind::Bool,
            ParamValue::Bool(d.normalize_advantage),
            true,
        ),
        spec(
            "stop_return",
            "stop learning once the mean return of the last stop_window episodes reaches this (0: never)",
            float(0.0, 1e9, false),
            ParamValue::Float(d.stop_return),
            true,
        ),
        spec(
            "stop_window",
            "training episodes averaged for stop_return",
            ParamKind::Int { min: 1, max: 10_000 },
            ParamValue::Int(d.stop_window as i64),
            true,
        ),
        spec(
            "train_steps",
            "environment steps `rltutor run` trains for when given no --episodes/--steps",
            ParamKind::Int {
                min: 1,
                max: 1_000_000_000,
            },
            ParamValue::Int(d.train_steps as i64),
            true,
        ),
    ]
}

/// Early stopping on the recent training returns.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct EarlyStop {
    pub(crate) recent: VecDeque<f64>,
    pub(crate) episode_return: f64,
    pub(crate) stopped: bool,
}

impl EarlyStop {
    /// Adds a reward; at an episode's end, checks the window. Returns whether learning
    /// has stopped.
    pub(crate) fn record(&mut self, reward: f64, done: bool, stop_return: f64, window: usize) -> bool {
        self.episode_return += reward;
        if done {
            self.recent.push_back(self.episode_return);
            self.episode_return = 0.0;
            while self.recent.len() > window {
                self.recent.pop_front();
            }
            let mean = self.recent.iter().sum::<f64>() / self.recent.len() as f64;
            if stop_return > 0.0 && self.recent.len() == window && mean >= stop_return {
                self.stopped = true;
            }
        }
        self.stopped
    }

    pub(crate) fn to_json(&self) -> Value {
        json!({"recent": self.recent, "episode_return": self.episode_return, "stopped": self.stopped})
    }

    pub(crate) fn from_json(v: &Value) -> Result<Self, String> {
        let recent: VecDeque<f64> =
            serde_json::from_value(v["recent"].clone()).map_err(|e| format!("early stop `recent`: {e}"))?;
        Ok(Self {
            recent,
            episode_return: v["episode_return"]
                .as_f64()
                .ok_or("early stop `episode_return` must be a number")?,
            stopped: v["stopped"]
                .as_bool()
                .ok_or("early stop `stopped` must be true or false")?,
        })
    }
}

pub(crate) fn diverged(step: u64, what: &str) -> Diverged {
    Diverged {
        step,
        what: what.to_string(),
        advice: "learning_rate".to_string(),
    }
}

/// The numbers of the first transition of the last update, for the explanation.
#[derive(Clone, Debug, PartialEq)]
struct A2cTrace {
    transitions: usize,
    action: usize,
    reward: f64,
    terminated: bool,
    truncated: bool,
    value: f64,
    next_value: f64,
    td_error: f64,
    n_step_return: f64,
    advantage: f64,
    prob: f64,
    log_prob: f64,
    policy_loss: f64,
    value_loss: f64,
    entropy: f64,
}

pub struct A2cAgent {
    cfg: A2cConfig,
    seed: u64,
    n_actions: usize,
    env_id: String,
    observation_space: ObservationSpace,
    encoder: ObsEncoder,
    net: ActorCritic,
    explore_rng: Rng,

    // The segment under way: s_0..s_{k-1}, then s′ of the last transition.
    seg_obs: Vec<f32>,
    seg_actions: Vec<usize>,
    seg_rewards: Vec<f64>,
    next_obs: Vec<f32>,

    // Scratch buffers, kept to avoid allocating per update.
    inputs: Vec<f32>,
    grad_logits: Vec<f32>,
    grad_values: Vec<f32>,
    probs: Vec<f32>,
    log_probs: Vec<f32>,
    returns: Vec<f64>,
    advantages: Vec<f64>,

    early_stop: EarlyStop,
    env_steps: u64,
    updates: u64,
    // Per-episode means of the loss terms.
    episode_sums: [f64; 4],
    episode_updates: usize,
    last_report: Option<[f64; 3]>,
    last_trace: Option<A2cTrace>,
}

impl A2cAgent {
    pub fn new(env: &EnvInfo, seed: u64) -> Self {
        Self::with_config(env, A2cConfig::for_env(env), seed)
    }

    pub fn with_config(env: &EnvInfo, cfg: A2cConfig, seed: u64) -> Self {
        let encoder = ObsEncoder::new(&env.observation_space, false);
        let net = ActorCritic::new(
            encoder.dim(),
            &cfg.hidden,
            cfg.activation,
            env.n_actions,
            cfg.shared,
            Self::optim(&cfg),
            &mut seeding::stream(seed, "init"),
        );
        Self {
            seed,
            n_actions: env.n_actions,
            env_id: env.id.clone(),
            observation_space: env.observation_space.clone(),
            net,
            explore_rng: seeding::stream(seed, "explore"),
            seg_obs: Vec::new(),
            seg_actions: Vec::new(),
            seg_rewards: Vec::new(),
            next_obs: vec![0.0; encoder.dim()],
            inputs: Vec::new(),
            grad_logits: Vec::new(),
            grad_values: Vec::new(),
            probs: vec![0.0; env.n_actions],
            log_probs: vec![0.0; env.n_actions],
            returns: Vec::new(),
            advantages: Vec::new(),
            early_stop: EarlyStop::default(),
            env_steps: 0,
            updates: 0,
            episode_sums: [0.0; 4],
            episode_updates: 0,
            last_report: None,
            last_trace: None,
            encoder,
            cfg,
        }
    }

    fn optim(cfg: &A2cConfig) -> AcOptim {
        AcOptim {
            learning_rate: cfg.learning_rate as f32,
            max_grad_norm: (cfg.max_grad_norm > 0.0).then_some(cfg.max_grad_norm as f32),
        }
    }

    pub fn config(&self) -> &A2cConfig {
        &self.cfg
    }

    pub fn learning_stopped(&self) -> bool {
        self.early_stop.stopped
    }

    pub fn updates_done(&self) -> u64 {
        self.updates
    }

    /// π(·|s) and log π(·|s) into the scratch buffers (the actor alone).
    fn probabilities_at(&mut self, obs: &Obs) {
        self.inputs.resize(self.encoder.dim(), 0.0);
        self.encoder.encode(obs, &mut self.inputs);
        self.net.forward_policy(&self.inputs, 1);
        policy_of(self.net.logits(0), &mut self.probs, &mut self.log_probs);
    }

    /// π(·|s) and log π(·|s) into the scratch buffers; returns V(s).
    fn policy_at(&mut self, obs: &Obs) -> f32 {
        self.inputs.resize(self.encoder.dim(), 0.0);
        self.encoder.encode(obs, &mut self.inputs);
        self.net.forward(&self.inputs, 1);
        policy_of(self.net.logits(0), &mut self.probs, &mut self.log_probs);
        self.net.value(0)
    }

    /// One A2C update from the segment collected; `terminated` says whether its last
    /// transition ended the episode with no value beyond.
    fn update(&mut self, terminated: bool, truncated: bool) -> Result<f64, Diverged> {
        let k = self.seg_actions.len();
        let a_n = self.n_actions;
        // One forward pass over s_0..s_{k-1} and the last s′.
        self.inputs.clear();
        self.inputs.extend_from_slice(&self.seg_obs);
        self.inputs.extend_from_slice(&self.next_obs);
        self.net.forward(&self.inputs, k + 1);

        // R = V(s′) after the segment (0 if terminated), then R_t = r_t + γ·R_{t+1}.
        let gamma = self.cfg.gamma;
        let bootstrap = if terminated {
            0.0
        } else {
            f64::from(self.net.value(k))
        };
        self.returns.clear();
        self.returns.resize(k, 0.0);
        let mut r = bootstrap;
        for t in (0..k).rev() {
            r = self.seg_rewards[t] + gamma * r;
            self.returns[t] = r;
        }
        self.advantages.clear();
        self.advantages
            .extend((0..k).map(|t| self.returns[t] - f64::from(self.net.value(t))));
        if self.cfg.normalize_advantage && k > 1 {
            normalize(&mut self.advantages);
        }

        // Gradients of the mean loss, per sample.
        let inv_k = 1.0 / k as f32;
        self.grad_logits.clear();
        self.grad_logits.resize((k + 1) * a_n, 0.0);
        self.grad_values.clear();
        self.grad_values.resize(k + 1, 0.0);
        let (mut policy_loss, mut value_loss, mut entropy_sum) = (0.0, 0.0, 0.0);
        for t in 0..k {
            policy_of(self.net.logits(t), &mut self.probs, &mut self.log_probs);
            let a = self.seg_actions[t];
            let adv = self.advantages[t] as f32;
            let v = self.net.value(t);
            let err = self.returns[t] as f32 - v;
            let h = entropy(&self.probs, &self.log_probs);
            policy_loss -= f64::from(adv * self.log_probs[a]);
            value_loss += f64::from(err * err);
            entropy_sum += f64::from(h);
            let g = &mut self.grad_logits[t * a_n..(t + 1) * a_n];
            // L_π = −A·log π(a|s): ∂/∂z = −A·(onehot(a) − π).
            add_log_prob_grad(&self.probs, a, -adv * inv_k, g);
            // L_H = −ent_coef·H.
            add_entropy_grad(
                &self.probs,
                &self.log_probs,
                -(self.cfg.ent_coef as f32) * inv_k,
                g,
            );
            // L_V = vf_coef·(R − V)²: ∂/∂V = −2·vf_coef·(R − V).
            self.grad_values[t] = -2.0 * self.cfg.vf_coef as f32 * err * inv_k;
            if t == 0 {
                let next_value = if k > 1 {
                    f64::from(self.net.value(1))
                } else {
                    bootstrap
                };
                let value = f64::from(v);
                self.last_trace = Some(A2cTrace {
                    transitions: k,
                    action: a,
                    reward: self.seg_rewards[0],
                    terminated: terminated && k == 1,
                    truncated: truncated && k == 1,
                    value,
                    next_value,
                    td_error: self.seg_rewards[0] + gamma * next_value - value,
                    n_step_return: self.returns[0],
                    advantage: self.advantages[0],
                    prob: f64::from(self.probs[a]),
                    log_prob: f64::from(self.log_probs[a]),
                    policy_loss: 0.0,
                    value_loss: 0.0,
                    entropy: f64::from(h),
                });
            }
        }
        let kf = k as f64;
        let (policy_loss, value_loss, entropy_mean) = (policy_loss / kf, value_loss / kf, entropy_sum / kf);
        let loss = policy_loss + self.cfg.vf_coef * value_loss - self.cfg.ent_coef * entropy_mean;
        if !loss.is_finite() {
            return Err(diverged(
                self.env_steps,
                if loss.is_nan() {
                    "loss is NaN"
                } else {
                    "loss is infinite"
                },
            ));
        }
        if let Some(trace) = &mut self.last_trace {
            trace.policy_loss = policy_loss;
            trace.value_loss = value_loss;
        }
        self.net.backward_and_step(&self.grad_logits, &self.grad_values);
        if !self.net.is_finite() {
            return Err(diverged(self.env_steps, "a weight is no longer a finite number"));
        }
        self.updates += 1;
        self.episode_sums[0] += policy_loss;
        self.episode_sums[1] += value_loss;
        self.episode_sums[2] += entropy_mean;
        self.episode_updates += 1;
        Ok(loss)
    }

    fn rebuild(&mut self) {
        let env = EnvInfo {
            id: self.env_id.clone(),
            observation_space: self.observation_space.clone(),
            n_actions: self.n_actions,
            max_abs_reward: None,
        };
        *self = Self::with_config(&env, self.cfg.clone(), self.seed);
    }

    fn apply(&mut self, name: &str, value: ParamValue) -> ParamEffect {
        let f = value.as_f64().unwrap_or_default();
        let c = &mut self.cfg;
        match (name, value) {
            ("learning_rate", _) => c.learning_rate = f,
            ("max_grad_norm", _) => c.max_grad_norm = f,
            ("gamma", _) => c.gamma = f,
            ("n_steps", _) => c.n_steps = f as usize,
            ("ent_coef", _) => c.ent_coef = f,
            ("vf_coef", _) => c.vf_coef = f,
            ("normalize_advantage", ParamValue::Bool(b)) => c.normalize_advantage = b,
            ("stop_return", _) => c.stop_return = f,
            ("stop_window", _) => c.stop_window = f as usize,
            ("train_steps", _) => c.train_steps = f as u64,
            ("hidden", ParamValue::IntList(v)) => {
                c.hidden = v.iter().map(|&h| h as usize).collect();
                self.rebuild();
                return ParamEffect::Restart;
            }
            ("activation", ParamValue::Choice(s)) => {
                c.activation = Activation::from_name(&s).unwrap_or(Activation::Tanh);
                self.rebuild();
                return ParamEffect::Restart;
            }
            ("shared", ParamValue::Bool(b)) => {
                c.shared = b;
                self.rebuild();
                return ParamEffect::Restart;
            }
            _ => {}
        }
        self.net.set_optim(Self::optim(&self.cfg));
        ParamEffect::Live
    }

    /// Restores an agent saved by [`Agent::save`], the segment under way included.
    pub fn load(json: &Value, env: &EnvInfo) -> Result<Self, String> {
        check_header(json, "a2c")?;
        let seed = json["seed"].as_u64().ok_or("`seed` must be a whole number")?;
        let mut agent = Self::new(env, seed);
        apply_saved_params(&mut agent, &json["params"])?;
        agent.net.restore_json(&json["networks"])?;
        agent.explore_rng = rng_from_json(&json["rng"]["explore"])?;
        agent.early_stop = EarlyStop::from_json(&json["early_stop"])?;
        let seg = &json["segment"];
        let floats = |v: &Value, what: &str| -> Result<Vec<f32>, String> {
            serde_json::from_value(v.clone()).map_err(|e| format!("segment `{what}`: {e}"))
        };
        agent.seg_obs = floats(&seg["obs"], "obs")?;
        agent.seg_actions =
            serde_json::from_value(seg["actions"].clone()).map_err(|e| format!("segment `actions`: {e}"))?;
        agent.seg_rewards =
            serde_json::from_value(seg["rewards"].clone()).map_err(|e| format!("segment `rewards`: {e}"))?;
        let dim = agent.encoder.dim();
        if agent.seg_obs.len() != agent.seg_actions.len() * dim
            || agent.seg_rewards.len() != agent.seg_actions.len()
            || agent.seg_actions.iter().any(|&a| a >= agent.n_actions)
        {
            return Err("the saved segment's observations, actions and rewards do not fit together".into());
        }
        let counters = &json["counters"];
        agent.env_steps = counters["env_steps"]
            .as_u64()
            .ok_or("counter `env_steps` must be a whole number")?;
        agent.updates = counters["updates"]
            .as_u64()
            .ok_or("counter `updates` must be a whole number")?;
        Ok(agent)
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

impl Agent for A2cAgent {
    fn kind(&self) -> &'static str {
        "a2c"
    }

    fn act(&mut self, obs: &Obs) -> usize {
        self.probabilities_at(obs);
        sample(&self.probs, &mut self.explore_rng)
    }

    fn greedy_action(&mut self, obs: &Obs, rng: &mut Rng) -> usize {
        self.probabilities_at(obs);
        argmax(&self.probs, Some(rng))
    }

    fn observe(&mut self, e: &Experience) -> Result<Learned, Diverged> {
        self.env_steps += 1;
        let was_stopped = self.early_stop.stopped;
        self.early_stop
            .record(e.reward, e.done(), self.cfg.stop_return, self.cfg.stop_window);
        if was_stopped {
            return Ok(Learned::default());
        }
        let dim = self.encoder.dim();
        let start = self.seg_obs.len();
        self.seg_obs.resize(start + dim, 0.0);
        self.encoder.encode(&e.obs, &mut self.seg_obs[start..]);
        self.seg_actions.push(e.action);
        self.seg_rewards.push(e.reward);
        if self.seg_actions.len() < self.cfg.n_steps && !e.done() {
            return Ok(Learned::default());
        }
        self.encoder.encode(&e.next_obs, &mut self.next_obs);
        let result = self.update(e.terminated, e.truncated);
        self.seg_obs.clear();
        self.seg_actions.clear();
        self.seg_rewards.clear();
        let loss = result?;
        Ok(Learned {
            td_error: self.last_trace.as_ref().map(|t| t.td_error),
            loss: Some(loss),
        })
    }

    fn end_episode(&mut self) {
        if self.episode_updates > 0 {
            let n = self.episode_updates as f64;
            self.last_report = Some([
                self.episode_sums[2] / n,
                self.episode_sums[1] / n,
                self.episode_sums[0] / n,
            ]);
        }
        self.episode_sums = [0.0; 4];
        self.episode_updates = 0;
    }

    fn param_specs(&self) -> Vec<ParamSpec> {
        let env = EnvInfo {
            id: self.env_id.clone(),
            observation_space: self.observation_space.clone(),
            n_actions: self.n_actions,
            max_abs_reward: None,
        };
        a2c_param_specs(&A2cConfig::for_env(&env))
    }

    fn param_values(&self) -> Vec<(&'static str, ParamValue)> {
        let c = &self.cfg;
        vec![
            ("learning_rate", ParamValue::Float(c.learning_rate)),
            ("gamma", ParamValue::Float(c.gamma)),
            ("n_steps", ParamValue::Int(c.n_steps as i64)),
            ("ent_coef", ParamValue::Float(c.ent_coef)),
            ("vf_coef", ParamValue::Float(c.vf_coef)),
            ("hidden", int_list(&c.hidden)),
            ("activation", ParamValue::Choice(c.activation.name().to_string())),
            ("shared", ParamValue::Bool(c.shared)),
            ("max_grad_norm", ParamValue::Float(c.max_grad_norm)),
            ("normalize_advantage", ParamValue::Bool(c.normalize_advantage)),
            ("stop_return", ParamValue::Float(c.stop_return)),
            ("stop_window", ParamValue::Int(c.stop_window as i64)),
            ("train_steps", ParamValue::Int(c.train_steps as i64)),
        ]
    }

    fn set_param(&mut self, name: &str, value: &str) -> Result<ParamEffect, ParamError> {
        let specs = self.param_specs();
        let spec = params::find("a2c", &specs, name)?;
        let parsed = spec.parse(value)?;
        Ok(self.apply(spec.name, parsed))
    }

    fn inspect(&mut self, obs: &Obs) -> AgentView {
        let v = self.policy_at(obs);
        let mut scalars = vec![
            ("V(s)", f64::from(v)),
            ("entropy", f64::from(entropy(&self.probs, &self.log_probs))),
            ("updates", self.updates as f64),
        ];
        if self.early_stop.stopped {
            scalars.push(("learning_stopped", 1.0));
        }
        AgentView {
            q_values: None,
            probabilities: Some(self.probs.iter().map(|&p| f64::from(p)).collect()),
            q_table: None,
            scalars,
        }
    }

    fn explain_last_update(&self) -> Option<Explanation> {
        let t = self.last_trace.as_ref()?;
        let g = self.cfg.gamma;
        let term = |symbol: &str, meaning: &str, value: f64| Term {
            symbol: symbol.to_string(),
            meaning: meaning.to_string(),
            value,
        };
        let mut terms = vec![
            term("r", "reward of the step", t.reward),
            term("γ", "discount factor", g),
            term(
                "V(s′)",
                "the critic's value of the next state (0 if it terminated)",
                t.next_value,
            ),
            term("V(s)", "the critic's value of the state", t.value),
            term(
                "δ",
                "TD error r + γ·V(s′) − V(s): the advantage estimate",
                t.td_error,
            ),
        ];
        if t.transitions > 1 {
            terms.push(term(
                "R",
                "the n-step return from s used as the critic's target",
                t.n_step_return,
            ));
        }
        terms.extend([
            term("A", "the advantage that scales ∇log π(a|s)", t.advantage),
            term("π(a|s)", "probability of the action taken", t.prob),
            term("log π(a|s)", "its logarithm", t.log_prob),
            term("L_π", "policy loss −mean(A·log π(a|s))", t.policy_loss),
            term("L_V", "value loss mean((R − V(s))²)", t.value_loss),
            term("H", "entropy of π(·|s)", t.entropy),
        ]);
        let mut notes = vec![format!(
            "an update of {} transition(s); the first is shown, action {}",
            t.transitions, t.action
        )];
        if t.terminated {
            notes.push("terminated: no bootstrap, V(s′) = 0".to_string());
        } else if t.truncated {
            notes.push("truncated by the time limit: bootstraps from V(s′)".to_string());
        }
        if t.transitions > 1 {
            notes.push(format!(
                "n-step: A = R − V(s) with R summing {} rewards before bootstrapping",
                t.transitions
            ));
        }
        if self.cfg.normalize_advantage {
            notes.push("advantages normalised to mean 0, standard deviation 1 per update".to_string());
        }
        notes.push(if t.advantage > 0.0 {
            "A > 0: the action went better than the critic expected, it becomes more likely".to_string()
        } else {
            "A ≤ 0: the action went worse than the critic expected, it becomes less likely".to_string()
        });
        Some(Explanation {
            formula: "δ = r + γ·V(s′) − V(s);  L = −A·log π(a|s) + vf_coef·(R − V(s))² − ent_coef·H(π)"
                .to_string(),
            substituted: format!(
                "δ = {:.3} + {g}·{:.3} − {:.3} = {:.3};  −({:.3})·({:.3}) + {}·{:.3} − {}·{:.3}",
                t.reward,
                t.next_value,
                t.value,
                t.td_error,
                t.advantage,
                t.log_prob,
                self.cfg.vf_coef,
                t.value_loss,
                self.cfg.ent_coef,
                t.entropy
            ),
            terms,
            cells_read: Vec::new(),
            cell_written: None,
            notes,
        })
    }

    fn default_budget(&self) -> Option<TrainingBudget> {
        Some(TrainingBudget::Steps(self.cfg.train_steps))
    }

    /// `rltutor run` also ends the run once a greedy check says solved (every 2000 steps,
    /// at an episode's end); `stop_return` freezes the policy between checks.
    fn solved_check_every(&self) -> Option<u64> {
        Some(SOLVED_CHECK_EVERY)
    }

    fn episode_report(&self) -> Vec<(&'static str, f64)> {
        let mut report = Vec::new();
        if let Some([h, v, p]) = self.last_report {
            report.extend([("entropy", h), ("value_loss", v), ("policy_loss", p)]);
        }
        report.push(("learning", if self.early_stop.stopped { 0.0 } else { 1.0 }));
        report
    }

    fn save(&self) -> Value {
        let params = super::params_json(self);
        json!({
            "format": "rltutor-agent",
            "version": 1,
            "kind": "a2c",
            "seed": self.seed,
            "params": params,
            "networks": self.net.to_json(),
            "rng": {"explore": rng_to_json(&self.explore_rng)},
            "early_stop": self.early_stop.to_json(),
            "segment": {"obs": self.seg_obs, "actions": self.seg_actions, "rewards": self.seg_rewards},
            "counters": {"env_steps": self.env_steps, "updates": self.updates},
        })
    }
}
