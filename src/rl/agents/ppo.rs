//! Proximal policy optimisation (PPO-clip; Schulman et al. 2017), as Stable-Baselines3
//! computes it, with one environment.
//!
//! 1. Collect a rollout of `n_steps` transitions with the current policy, keeping
//!    `log π_old(a|s)` and `V_old(s)`.
//! 2. Advantages by GAE(λ): `δ_t = r_t + γ·V(s_{t+1}) − V(s_t)`,
//!    `A_t = δ_t + γλ·A_{t+1}` (reset at episode ends); targets `R_t = A_t + V_old(s_t)`.
//!    A terminated step bootstraps from 0, a truncated one (time limit) from `V(s′)`.
//! 3. `n_epochs` passes over the rollout in shuffled minibatches of `batch_size`, each a
//!    gradient step on
//!    `L = −mean(min(ρ·A, clip(ρ, 1−ε, 1+ε)·A)) + vf_coef·mean((R − V(s))²) − ent_coef·mean(H)`
//!    with the probability ratio `ρ = π(a|s)/π_old(a|s)`. Clipping takes away the incentive
//!    to move ρ beyond `1 ± clip_range`, so one rollout cannot push the policy far.
//! 4. Optionally stop the epochs early when the approximate KL divergence between the old
//!    and the new policy exceeds `1.5·target_kl`.
//!
//! Early stopping of learning (`stop_return`), as in A2C: once the mean return of the last
//! `stop_window` training episodes reaches it, the policy is kept as it is.

use super::a2c::{
    EarlyStop, SOLVED_CHECK_EVERY, diverged, float, hidden_kind, int_list, normalize, solved_return, spec,
};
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
use rand::RngExt;
use serde_json::{Value, json};

/// PPO's hyperparameters.
#[derive(Clone, Debug, PartialEq)]
pub struct PpoConfig {
    pub learning_rate: f64,
    pub gamma: f64,
    pub gae_lambda: f64,
    pub n_steps: usize,
    pub batch_size: usize,
    pub n_epochs: usize,
    pub clip_range: f64,
    pub ent_coef: f64,
    pub vf_coef: f64,
    /// 0: no early stop of the epochs.
    pub target_kl: f64,
    pub hidden: Vec<usize>,
    pub activation: Activation,
    pub shared: bool,
    pub max_grad_norm: f64,
    pub normalize_advantage: bool,
    pub stop_return: f64,
    pub stop_window: usize,
    pub train_steps: u64,
}

impl PpoConfig {
    /// The defaults: close to the RL Zoo's CartPole-v1 settings (γ 0.98, λ 0.8, 20 epochs,
    /// learning rate 1e-3), with 256-step rollouts from one environment instead of 8×32.
    pub fn for_env(env: &EnvInfo) -> Self {
        Self {
            learning_rate: 1e-3,
            gamma: 0.98,
            gae_lambda: 0.8,
            n_steps: 256,
            batch_size: 64,
            n_epochs: 10,
            clip_range: 0.2,
            ent_coef: 0.0,
            vf_coef: 0.5,
            target_kl: 0.0,
            hidden: vec![64, 64],
            activation: Activation::Tanh,
            shared: false,
            max_grad_norm: 0.5,
            normalize_advantage: true,
            stop_return: solved_return(env),
            stop_window: 10,
            train_steps: 200_000,
        }
    }
}

pub fn ppo_param_specs(d: &PpoConfig) -> Vec<ParamSpec> {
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
            "discount factor γ",
            float(0.0, 1.0, false),
            ParamValue::Float(d.gamma),
            true,
        ),
        spec(
            "gae_lambda",
            "λ of GAE(λ): 0 is the one-step TD error, 1 the Monte-Carlo advantage",
            float(0.0, 1.0, false),
            ParamValue::Float(d.gae_lambda),
            true,
        ),
        spec(
            "n_steps",
            "transitions per rollout before the policy is updated",
            ParamKind::Int { min: 1, max: 1 << 20 },
            ParamValue::Int(d.n_steps as i64),
            true,
        ),
        spec(
            "batch_size",
            "minibatch size of the gradient steps",
            ParamKind::Int { min: 1, max: 1 << 20 },
            ParamValue::Int(d.batch_size as i64),
            true,
        ),
        spec(
            "n_epochs",
            "passes over each rollout",
            ParamKind::Int { min: 1, max: 1000 },
            ParamValue::Int(d.n_epochs as i64),
            true,
        ),
        spec(
            "clip_range",
            "ε: the ratio π/π_old is clipped to [1−ε, 1+ε] in the surrogate",
            float(0.0, 10.0, false),
            ParamValue::Float(d.clip_range),
            true,
        ),
        spec(
            "ent_coef",
            "weight of the entropy bonus",
            float(0.0, 1.0, false),
            ParamValue::Float(d.ent_coef),
            true,
        ),
        spec(
            "vf_coef",
            "weight of the value loss (R − V(s))²",
            float(0.0, 100.0, false),
            ParamValue::Float(d.vf_coef),
            true,
        ),
        spec(
            "target_kl",
            "stop a rollout's epochs when the approximate KL exceeds 1.5× this (0: never)",
            float(0.0, 10.0, false),
            ParamValue::Float(d.target_kl),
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
            "scale each minibatch's advantages to mean 0, standard deviation 1",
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

/// One sampled transition of the last gradient step, for the explanation.
#[derive(Clone, Debug, PartialEq)]
struct PpoTrace {
    action: usize,
    advantage: f64,
    old_log_prob: f64,
    new_log_prob: f64,
    ratio: f64,
    clipped: bool,
    surrogate: f64,
    value: f64,
    target: f64,
    epoch: usize,
    approx_kl: f64,
    clip_fraction: f64,
    stopped_early: bool,
}

pub struct PpoAgent {
    cfg: PpoConfig,
    seed: u64,
    n_actions: usize,
    env_id: String,
    observation_space: ObservationSpace,
    encoder: ObsEncoder,
    net: ActorCritic,
    explore_rng: Rng,
    minibatch_rng: Rng,

    // The rollout under way.
    obs: Vec<f32>,
    actions: Vec<usize>,
    rewards: Vec<f64>,
    terminated: Vec<bool>,
    /// Whether step t ended an episode (terminated or truncated).
    done: Vec<bool>,
    /// For truncated steps, the encoded s′ to bootstrap from (in step order).
    truncated_next: Vec<(usize, Vec<f32>)>,
    last_next_obs: Vec<f32>,

    // Computed at the update.
    old_log_probs: Vec<f32>,
    old_values: Vec<f32>,
    advantages: Vec<f64>,
    targets: Vec<f64>,

    // Scratch.
    inputs: Vec<f32>,
    order: Vec<usize>,
    mb_adv: Vec<f64>,
    grad_logits: Vec<f32>,
    grad_values: Vec<f32>,
    probs: Vec<f32>,
    log_probs: Vec<f32>,

    early_stop: EarlyStop,
    env_steps: u64,
    updates: u64,
    /// (entropy, value loss, policy loss, approx KL, clip fraction) of the last update.
    last_report: Option<[f64; 5]>,
    last_trace: Option<PpoTrace>,
}

impl PpoAgent {
    pub fn new(env: &EnvInfo, seed: u64) -> Self {
        Self::with_config(env, PpoConfig::for_env(env), seed)
    }

    pub fn with_config(env: &EnvInfo, cfg: PpoConfig, seed: u64) -> Self {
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
            minibatch_rng: seeding::stream(seed, "minibatch"),
            obs: Vec::new(),
            actions: Vec::new(),
            rewards: Vec::new(),
            terminated: Vec::new(),
            done: Vec::new(),
            truncated_next: Vec::new(),
            last_next_obs: vec![0.0; encoder.dim()],
            old_log_probs: Vec::new(),
            old_values: Vec::new(),
            advantages: Vec::new(),
            targets: Vec::new(),
            inputs: Vec::new(),
            order: Vec::new(),
            mb_adv: Vec::new(),
            grad_logits: Vec::new(),
            grad_values: Vec::new(),
            probs: vec![0.0; env.n_actions],
            log_probs: vec![0.0; env.n_actions],
            early_stop: EarlyStop::default(),
            env_steps: 0,
            updates: 0,
            last_report: None,
            last_trace: None,
            encoder,
            cfg,
        }
    }

    fn optim(cfg: &PpoConfig) -> AcOptim {
        AcOptim {
            learning_rate: cfg.learning_rate as f32,
            max_grad_norm: (cfg.max_grad_norm > 0.0).then_some(cfg.max_grad_norm as f32),
        }
    }

    pub fn config(&self) -> &PpoConfig {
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

    /// The value of one encoded state.
    fn value_of(&mut self, encoded: &[f32]) -> f64 {
        self.net.forward(encoded, 1);
        f64::from(self.net.value(0))
    }

    /// log π_old and V_old of the rollout, then GAE(λ) advantages and value targets.
    fn compute_advantages(&mut self) {
        let n = self.actions.len();
        self.net.forward(&self.obs, n);
        self.old_log_probs.clear();
        self.old_values.clear();
        for t in 0..n {
            policy_of(self.net.logits(t), &mut self.probs, &mut self.log_probs);
            self.old_log_probs.push(self.log_probs[self.actions[t]]);
            self.old_values.push(self.net.value(t));
        }
        // V(s′) after the rollout's last step, and after each truncated step.
        let last_next = self.last_next_obs.clone();
        let after_last = if self.done[n - 1] {
            0.0
        } else {
            self.value_of(&last_next)
        };
        let truncated: Vec<(usize, f64)> = std::mem::take(&mut self.truncated_next)
            .into_iter()
            .map(|(t, s)| (t, self.value_of(&s)))
            .collect();
        let (gamma, lambda) = (self.cfg.gamma, self.cfg.gae_lambda);
        self.advantages.clear();
        self.advantages.resize(n, 0.0);
        let mut gae = 0.0;
        for t in (0..n).rev() {
            let next_value = if self.terminated[t] {
                0.0
            } else if self.done[t] {
                truncated.iter().find(|(i, _)| *i == t).map_or(0.0, |&(_, v)| v)
            } else if t + 1 < n {
                f64::from(self.old_values[t + 1])
            } else {
                after_last
            };
            let delta = self.rewards[t] + gamma * next_value - f64::from(self.old_values[t]);
            // An episode end cuts the sum: A_t does not see past it.
            let carry = if self.done[t] { 0.0 } else { gamma * lambda * gae };
            gae = delta + carry;
            self.advantages[t] = gae;
        }
        self.targets.clear();
        self.targets
            .extend((0..n).map(|t| self.advantages[t] + f64::from(self.old_values[t])));
    }

    /// The PPO update on a full rollout.
    fn update(&mut self) -> Result<f64, Diverged> {
        self.compute_advantages();
        let n = self.actions.len();
        let dim = self.encoder.dim();
        let a_n = self.n_actions;
        let eps = self.cfg.clip_range;
        let batch_size = self.cfg.batch_size.min(n);
        let (mut sum_policy, mut sum_value, mut sum_entropy, mut steps) = (0.0, 0.0, 0.0, 0usize);
        let (mut kl_sum, mut clipped_count, mut kl_count) = (0.0, 0usize, 0usize);
        let mut stopped_early = false;
        let mut last_loss = 0.0;
        let mut last_kl = 0.0;
        'epochs: for epoch in 0..self.cfg.n_epochs {
            // A fresh random order of the rollout every epoch (Fisher–Yates).
            self.order.clear();
            self.order.extend(0..n);
            for i in (1..n).rev() {
                let j = self.minibatch_rng.random_range(0..=i);
                self.order.swap(i, j);
            }
            let mut start = 0;
            while start < n {
                let end = (start + batch_size).min(n);
                let b = end - start;
                self.inputs.clear();
                for &i in &self.order[start..end] {
                    self.inputs.extend_from_slice(&self.obs[i * dim..(i + 1) * dim]);
                }
                self.mb_adv.clear();
                self.mb_adv
                    .extend(self.order[start..end].iter().map(|&i| self.advantages[i]));
                if self.cfg.normalize_advantage && b > 1 {
                    normalize(&mut self.mb_adv);
                }
                self.net.forward(&self.inputs, b);
                self.grad_logits.clear();
                self.grad_logits.resize(b * a_n, 0.0);
                self.grad_values.clear();
                self.grad_values.resize(b, 0.0);
                let inv_b = 1.0 / b as f32;
                let (mut policy_loss, mut value_loss, mut entropy_sum) = (0.0, 0.0, 0.0);
                let (mut mb_kl, mut mb_clipped) = (0.0, 0usize);
                for j in 0..b {
                    let i = self.order[start + j];
                    let a = self.actions[i];
                    policy_of(self.net.logits(j), &mut self.probs, &mut self.log_probs);
                    let log_ratio = f64::from(self.log_probs[a] - self.old_log_probs[i]);
                    let ratio = log_ratio.exp();
                    let adv = self.mb_adv[j];
                    let unclipped = ratio * adv;
                    let clipped = ratio.clamp(1.0 - eps, 1.0 + eps) * adv;
                    // The clipped term is the minimum (and flat in θ) when clipping engages.
                    let clip_engaged = clipped < unclipped;
                    policy_loss -= unclipped.min(clipped);
                    mb_kl += (ratio - 1.0) - log_ratio;
                    mb_clipped += usize::from((ratio - 1.0).abs() > eps);
                    let v = self.net.value(j);
                    let err = self.targets[i] as f32 - v;
                    value_loss += f64::from(err * err);
                    let h = entropy(&self.probs, &self.log_probs);
                    entropy_sum += f64::from(h);
                    let g = &mut self.grad_logits[j * a_n..(j + 1) * a_n];
                    if !clip_engaged {
                        // ∂(−ρ·A)/∂z = −A·ρ·∂log π(a|s)/∂z.
                        add_log_prob_grad(&self.probs, a, -(adv * ratio) as f32 * inv_b, g);
                    }
                    add_entropy_grad(
                        &self.probs,
                        &self.log_probs,
                        -(self.cfg.ent_coef as f32) * inv_b,
                        g,
                    );
                    self.grad_values[j] = -2.0 * self.cfg.vf_coef as f32 * err * inv_b;
                    if j == 0 {
                        self.last_trace = Some(PpoTrace {
                            action: a,
                            advantage: adv,
                            old_log_prob: f64::from(self.old_log_probs[i]),
                            new_log_prob: f64::from(self.log_probs[a]),
                            ratio,
                            clipped: clip_engaged,
                            surrogate: unclipped.min(clipped),
                            value: f64::from(v),
                            target: self.targets[i],
                            epoch,
                            approx_kl: 0.0,
                            clip_fraction: 0.0,
                            stopped_early: false,
                        });
                    }
                }
                let bf = b as f64;
                let approx_kl = mb_kl / bf;
                kl_sum += mb_kl;
                kl_count += b;
                clipped_count += mb_clipped;
                last_kl = approx_kl;
                // As SB3: check the KL of this minibatch before stepping on it.
                if self.cfg.target_kl > 0.0 && approx_kl > 1.5 * self.cfg.target_kl {
                    stopped_early = true;
                    break 'epochs;
                }
                let (p, v, h) = (policy_loss / bf, value_loss / bf, entropy_sum / bf);
                let loss = p + self.cfg.vf_coef * v - self.cfg.ent_coef * h;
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
                self.net.backward_and_step(&self.grad_logits, &self.grad_values);
                if !self.net.is_finite() {
                    return Err(diverged(self.env_steps, "a weight is no longer a finite number"));
                }
                sum_policy += p;
                sum_value += v;
                sum_entropy += h;
                steps += 1;
                last_loss = loss;
                start = end;
            }
        }
        let kl_count = kl_count.max(1) as f64;
        if let Some(t) = &mut self.last_trace {
            t.approx_kl = last_kl;
            t.clip_fraction = clipped_count as f64 / kl_count;
            t.stopped_early = stopped_early;
        }
        if steps > 0 {
            let s = steps as f64;
            self.last_report = Some([
                sum_entropy / s,
                sum_value / s,
                sum_policy / s,
                kl_sum / kl_count,
                clipped_count as f64 / kl_count,
            ]);
        }
        self.updates += 1;
        Ok(last_loss)
    }

    fn clear_rollout(&mut self) {
        self.obs.clear();
        self.actions.clear();
        self.rewards.clear();
        self.terminated.clear();
        self.done.clear();
        self.truncated_next.clear();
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
            ("gae_lambda", _) => c.gae_lambda = f,
            ("n_steps", _) => c.n_steps = f as usize,
            ("batch_size", _) => c.batch_size = f as usize,
            ("n_epochs", _) => c.n_epochs = f as usize,
            ("clip_range", _) => c.clip_range = f,
            ("ent_coef", _) => c.ent_coef = f,
            ("vf_coef", _) => c.vf_coef = f,
            ("target_kl", _) => c.target_kl = f,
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

    /// Restores an agent saved by [`Agent::save`], the rollout under way included.
    pub fn load(json: &Value, env: &EnvInfo) -> Result<Self, String> {
        check_header(json, "ppo")?;
        let seed = json["seed"].as_u64().ok_or("`seed` must be a whole number")?;
        let mut agent = Self::new(env, seed);
        apply_saved_params(&mut agent, &json["params"])?;
        agent.net.restore_json(&json["networks"])?;
        agent.explore_rng = rng_from_json(&json["rng"]["explore"])?;
        agent.minibatch_rng = rng_from_json(&json["rng"]["minibatch"])?;
        agent.early_stop = EarlyStop::from_json(&json["early_stop"])?;
        let r = &json["rollout"];
        fn field<T: serde::de::DeserializeOwned>(v: &Value, what: &str) -> Result<T, String> {
            serde_json::from_value(v[what].clone()).map_err(|e| format!("rollout `{what}`: {e}"))
        }
        agent.obs = field(r, "obs")?;
        agent.actions = field(r, "actions")?;
        agent.rewards = field(r, "rewards")?;
        agent.terminated = field(r, "terminated")?;
        agent.done = field(r, "done")?;
        agent.truncated_next = field(r, "truncated_next")?;
        let (n, dim) = (agent.actions.len(), agent.encoder.dim());
        if agent.obs.len() != n * dim
            || agent.rewards.len() != n
            || agent.terminated.len() != n
            || agent.done.len() != n
            || agent.actions.iter().any(|&a| a >= agent.n_actions)
            || agent
                .truncated_next
                .iter()
                .any(|(t, s)| *t >= n || s.len() != dim)
        {
            return Err("the saved rollout's fields do not fit together".to_string());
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

/// A number for a substituted formula: negative ones in parentheses.
fn signed(x: f64) -> String {
    if x < 0.0 {
        format!("({x:.4})")
    } else {
        format!("{x:.4}")
    }
}

impl Agent for PpoAgent {
    fn kind(&self) -> &'static str {
        "ppo"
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
        let start = self.obs.len();
        self.obs.resize(start + dim, 0.0);
        self.encoder.encode(&e.obs, &mut self.obs[start..]);
        self.actions.push(e.action);
        self.rewards.push(e.reward);
        self.terminated.push(e.terminated);
        self.done.push(e.done());
        if e.truncated && !e.terminated {
            let mut next = vec![0.0; dim];
            self.encoder.encode(&e.next_obs, &mut next);
            self.truncated_next.push((self.actions.len() - 1, next));
        }
        if self.actions.len() < self.cfg.n_steps {
            return Ok(Learned::default());
        }
        self.encoder.encode(&e.next_obs, &mut self.last_next_obs);
        let result = self.update();
        self.clear_rollout();
        let loss = result?;
        Ok(Learned {
            td_error: None,
            loss: Some(loss),
        })
    }

    fn param_specs(&self) -> Vec<ParamSpec> {
        let env = EnvInfo {
            id: self.env_id.clone(),
            observation_space: self.observation_space.clone(),
            n_actions: self.n_actions,
            max_abs_reward: None,
        };
        ppo_param_specs(&PpoConfig::for_env(&env))
    }

    fn param_values(&self) -> Vec<(&'static str, ParamValue)> {
        let c = &self.cfg;
        vec![
            ("learning_rate", ParamValue::Float(c.learning_rate)),
            ("gamma", ParamValue::Float(c.gamma)),
            ("gae_lambda", ParamValue::Float(c.gae_lambda)),
            ("n_steps", ParamValue::Int(c.n_steps as i64)),
            ("batch_size", ParamValue::Int(c.batch_size as i64)),
            ("n_epochs", ParamValue::Int(c.n_epochs as i64)),
            ("clip_range", ParamValue::Float(c.clip_range)),
            ("ent_coef", ParamValue::Float(c.ent_coef)),
            ("vf_coef", ParamValue::Float(c.vf_coef)),
            ("target_kl", ParamValue::Float(c.target_kl)),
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
        let spec = params::find("ppo", &specs, name)?;
        let parsed = spec.parse(value)?;
        Ok(self.apply(spec.name, parsed))
    }

    fn inspect(&mut self, obs: &Obs) -> AgentView {
        let v = self.policy_at(obs);
        let mut scalars = vec![
            ("V(s)", f64::from(v)),
            ("entropy", f64::from(entropy(&self.probs, &self.log_probs))),
            ("rollout", self.actions.len() as f64),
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
        let eps = self.cfg.clip_range;
        let term = |symbol: &str, meaning: &str, value: f64| Term {
            symbol: symbol.to_string(),
            meaning: meaning.to_string(),
            value,
        };
        let terms = vec![
            term(
                "A",
                "the GAE advantage of the sampled transition (normalised in its minibatch)",
                t.advantage,
            ),
            term(
                "log π_old(a|s)",
                "log-probability when the rollout was collected",
                t.old_log_prob,
            ),
            term("log π(a|s)", "log-probability now", t.new_log_prob),
            term("ρ", "the ratio π(a|s)/π_old(a|s)", t.ratio),
            term("ε", "clip_range", eps),
            term(
                "min(ρA, clip(ρ)A)",
                "the clipped surrogate of this transition",
                t.surrogate,
            ),
            term("V(s)", "the critic's value", t.value),
            term("R", "the value target A + V_old(s)", t.target),
            term(
                "KL",
                "approximate KL of the last minibatch, mean((ρ−1) − log ρ)",
                t.approx_kl,
            ),
            term(
                "clip fraction",
                "share of transitions with |ρ − 1| > ε in the update",
                t.clip_fraction,
            ),
        ];
        let mut notes = vec![format!(
            "epoch {} of {}; one transition (action {}) of the last minibatch shown",
            t.epoch + 1,
            self.cfg.n_epochs,
            t.action
        )];
        notes.push(if t.clipped {
            format!(
                "clipping engaged: ρ = {:.3} is outside [{:.2}, {:.2}] in the advantage's direction, so this transition adds no policy gradient",
                t.ratio,
                1.0 - eps,
                1.0 + eps
            )
        } else {
            "clipping not engaged: the gradient of ρ·A flows".to_string()
        });
        if t.stopped_early {
            notes.push(format!(
                "the epochs stopped early: approximate KL exceeded 1.5 × target_kl = {}",
                1.5 * self.cfg.target_kl
            ));
        }
        let clipped_ratio = t.ratio.clamp(1.0 - eps, 1.0 + eps);
        Some(Explanation {
            formula: "ρ = π(a|s)/π_old(a|s);  L_clip = −min(ρ·A, clip(ρ, 1−ε, 1+ε)·A)".to_string(),
            substituted: format!(
                "ρ = exp({} − {}) = {:.4};  −min({:.4}·{}, {:.4}·{}) = {:.4}",
                signed(t.new_log_prob),
                signed(t.old_log_prob),
                t.ratio,
                t.ratio,
                signed(t.advantage),
                clipped_ratio,
                signed(t.advantage),
                -t.surrogate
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
        if let Some([h, v, p, kl, cf]) = self.last_report {
            report.extend([
                ("entropy", h),
                ("value_loss", v),
                ("policy_loss", p),
                ("approx_kl", kl),
                ("clip_fraction", cf),
            ]);
        }
        report.push(("learning", if self.early_stop.stopped { 0.0 } else { 1.0 }));
        report
    }

    fn save(&self) -> Value {
        let params = super::params_json(self);
        json!({
            "format": "rltutor-agent",
            "version": 1,
            "kind": "ppo",
            "seed": self.seed,
            "params": params,
            "networks": self.net.to_json(),
            "rng": {
                "explore": rng_to_json(&self.explore_rng),
                "minibatch": rng_to_json(&self.minibatch_rng),
            },
            "early_stop": self.early_stop.to_json(),
            "rollout": {
                "obs": self.obs,
                "actions": self.actions,
                "rewards": self.rewards,
                "terminated": self.terminated,
                "done": self.done,
                "truncated_next": self.truncated_next,
            },
            "counters": {"env_steps": self.env_steps, "updates": self.updates},
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cartpole() -> EnvInfo {
        EnvInfo::of(crate::rl::envs::make("CartPole-v1", &[]).unwrap().as_ref())
    }

    /// GAE(λ) on a hand-made rollout — a truncated step at t = 1, a terminated one at t = 3,
    /// the rollout cut mid-episode after t = 4 — against the textbook recursion written out.
    #[test]
    fn gae_bootstraps_truncated_steps_and_cuts_at_episode_ends() {
        let mut agent = PpoAgent::new(&cartpole(), 3);
        let states: Vec<[f32; 4]> = (0..5)
            .map(|t| [0.01 * t as f32, -0.02, 0.03 * t as f32, 0.1])
            .collect();
        let truncated_next = [0.2f32, 0.1, -0.05, 0.0];
        let last_next = [0.04f32, 0.0, 0.02, -0.1];
        for (t, s) in states.iter().enumerate() {
            agent.obs.extend_from_slice(s);
            agent.actions.push(t % 2);
            agent.rewards.push(1.0);
            agent.terminated.push(t == 3);
            agent.done.push(t == 1 || t == 3);
        }
        agent.truncated_next.push((1, truncated_next.to_vec()));
        agent.last_next_obs.copy_from_slice(&last_next);
        agent.compute_advantages();

        let v: Vec<f64> = states.iter().map(|s| agent.value_of(s)).collect();
        let v_trunc = agent.value_of(&truncated_next);
        let v_last = agent.value_of(&last_next);
        let (g, l) = (agent.cfg.gamma, agent.cfg.gae_lambda);
        let d4 = 1.0 + g * v_last - v[4];
        let d3 = 1.0 - v[3];
        let d2 = 1.0 + g * v[3] - v[2];
        let d1 = 1.0 + g * v_trunc - v[1];
        let d0 = 1.0 + g * v[1] - v[0];
        let a4 = d4;
        let a3 = d3;
        let a2 = d2 + g * l * a3;
        let a1 = d1;
        let a0 = d0 + g * l * a1;
        for (t, want) in [a0, a1, a2, a3, a4].into_iter().enumerate() {
            assert!(
                (agent.advantages[t] - want).abs() < 1e-5,
                "t={t}: {} vs {want}",
                agent.advantages[t]
            );
            assert!((agent.targets[t] - (want + v[t])).abs() < 1e-5);
        }
    }
}
