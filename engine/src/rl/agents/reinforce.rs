//! REINFORCE (Williams 1992): a softmax policy network, updated once per episode with the
//! Monte-Carlo policy gradient `∇J ≈ Σ_t Ĝ_t·∇ log π(a_t|s_t)`, written like PyTorch's
//! `examples/reinforcement_learning/reinforce.py`: discounted returns, normalised to mean 0
//! and standard deviation 1, the episode's losses summed, one Adam step. An optional
//! learned baseline (a value network) subtracts `V(s_t)` from the return.

use super::common::{ObsEncoder, argmax, clip_norm, diverged, layer_sizes, saved_count, saved_mlp};
use super::kit::{configured, configured_agent, load_fresh, save_header};
use super::{Agent, AgentView, Diverged, EnvInfo, Experience, Explanation, Learned, Term};
use crate::rl::env::{Obs, ObservationSpace};
use crate::rl::nn::persist::{adam_from_json, adam_to_json, mlp_to_json};
use crate::rl::nn::softmax::{policy_gradient_loss, softmax};
use crate::rl::nn::{Activation, Adam, Loss, Mlp, Optimizer, Workspace};
use crate::rl::params::{ParamKind, float, hidden_sizes, hyperparams, log_float};
use crate::rl::seeding::{self, Rng};
use crate::rl::seeding::{rng_from_json, rng_to_json};
use rand::RngExt;
use serde_json::{Value, json};
use std::collections::BTreeMap;

hyperparams! {
    /// REINFORCE's hyperparameters.
    pub struct ReinforceConfig;
    defaults: fn for_env(env);
    specs: d;
    learning_rate: f64 = 1e-2, log_float(1e-6, 10.0), true, "Adam's step size for the policy network";
    gamma: f64 = 0.99, float(0.0, 1.0), true, "discount factor γ in the returns G_t = r_t + γ·G_{t+1}";
    hidden: Vec<usize> = vec![128], hidden_sizes(), false,
        "hidden layer sizes of the policy (and value) network, e.g. 128 (changing it restarts)";
    activation: Activation = Activation::Relu, ParamKind::Choice(Activation::NAMES), false,
        "non-linearity of the hidden layers (changing it restarts)";
    normalize_returns: bool = true, ParamKind::Bool, true, "scale each episode's returns to mean 0, standard deviation 1";
    baseline: bool = true, ParamKind::Bool, true, "subtract a learned value V(s_t) from the return (less variance)";
    value_learning_rate: f64 = 1e-2, log_float(1e-6, 10.0), true, "Adam's step size for the baseline's value network";
    max_grad_norm: f64 = 0.0, float(0.0, 1e6), true, "clip the gradient's global norm to this (0: no clipping)";
}

/// The numbers of one step of the last update, for the explanation.
#[derive(Clone, Debug, PartialEq)]
struct StepTrace {
    t: usize,
    episode_length: usize,
    action: usize,
    ret: f64,
    weight: f64,
    baseline: Option<f64>,
    log_prob: f64,
    loss: f64,
    /// The episode ended by its time limit, not by failing.
    truncated: bool,
    /// V(s_T), the stand-in for the rewards the time limit cut off, if used.
    bootstrap: Option<f64>,
    /// Steps whose returns were weighted (the rest were cut short by the time limit).
    counted: usize,
}

/// Episodes in a row of one action at every step before the policy counts as collapsed.
const COLLAPSE_EPISODES: u64 = 20;
/// Mean entropy per step (nats) below which a policy counts as sure of its action
/// (π(a|s) above about 0.9999 for two actions).
const COLLAPSE_ENTROPY: f64 = 1e-3;

#[derive(Clone)]
pub struct ReinforceAgent {
    cfg: ReinforceConfig,
    seed: u64,
    n_actions: usize,
    observation_space: ObservationSpace,
    encoder: ObsEncoder,
    policy: Mlp<f32>,
    optimizer: Adam<f32>,
    value: Mlp<f32>,
    value_optimizer: Adam<f32>,
    explore_rng: Rng,

    ws_act: Workspace<f32>,
    /// Workspaces for whole episodes, by batch size (powers of two): allocated once each.
    ws_episode: BTreeMap<usize, (Workspace<f32>, Workspace<f32>)>,
    probs: Vec<f32>,
    grad_logits: Vec<f32>,

    // The episode under way.
    episode_obs: Vec<f32>,
    episode_actions: Vec<usize>,
    episode_rewards: Vec<f64>,
    episode_entropy: f64,
    /// Steps of the episode under way whose action `act` chose (and whose entropy it added).
    episode_acted: usize,
    /// Episodes in a row whose every action was the same, chosen with almost no entropy.
    collapsed_episodes: u64,
    /// The episode under way ended by its time limit; its last state, encoded.
    episode_truncated: bool,
    final_obs: Vec<f32>,
    ws_value_act: Workspace<f32>,
    returns: Vec<f64>,
    weights: Vec<f64>,

    episodes_learned: u64,
    env_steps: u64,
    last_loss: Option<f64>,
    last_entropy: Option<f64>,
    last_trace: Option<StepTrace>,
}

impl ReinforceAgent {
    pub fn new(env: &EnvInfo, seed: u64) -> Self {
        Self::with_config(env, ReinforceConfig::for_env(env), seed)
    }

    pub fn with_config(env: &EnvInfo, cfg: ReinforceConfig, seed: u64) -> Self {
        let encoder = ObsEncoder::new(&env.observation_space, false);
        let mut init = seeding::stream(seed, "init");
        let sizes = |outputs: usize| layer_sizes(encoder.dim(), &cfg.hidden, outputs);
        let policy = Mlp::new(&sizes(env.n_actions), cfg.activation, &mut init);
        let value = Mlp::new(&sizes(1), cfg.activation, &mut init);
        let clip = clip_norm(cfg.max_grad_norm);
        Self {
            optimizer: Adam::new(&policy, cfg.learning_rate as f32, clip),
            value_optimizer: Adam::new(&value, cfg.value_learning_rate as f32, clip),
            ws_act: policy.workspace(1),
            ws_value_act: value.workspace(1),
            final_obs: vec![0.0; encoder.dim()],
            episode_truncated: false,
            ws_episode: BTreeMap::new(),
            probs: vec![0.0; env.n_actions],
            grad_logits: vec![0.0; env.n_actions],
            policy,
            value,
            explore_rng: seeding::stream(seed, "explore"),
            n_actions: env.n_actions,
            observation_space: env.observation_space.clone(),
            encoder,
            seed,
            episode_obs: Vec::new(),
            episode_actions: Vec::new(),
            episode_rewards: Vec::new(),
            episode_entropy: 0.0,
            episode_acted: 0,
            collapsed_episodes: 0,
            returns: Vec::new(),
            weights: Vec::new(),
            episodes_learned: 0,
            env_steps: 0,
            last_loss: None,
            last_entropy: None,
            last_trace: None,
            cfg,
        }
    }

    pub fn config(&self) -> &ReinforceConfig {
        &self.cfg
    }

    pub fn policy(&self) -> &Mlp<f32> {
        &self.policy
    }

    /// π(·|s) into `self.probs`.
    fn action_probabilities(&mut self, obs: &Obs) {
        self.encoder.encode(obs, self.ws_act.input_mut().as_mut_slice());
        self.policy.forward(&mut self.ws_act);
        softmax(self.ws_act.output().as_slice(), &mut self.probs);
    }

    fn entropy(probs: &[f32]) -> f64 {
        -probs
            .iter()
            .filter(|&&p| p > 0.0)
            .map(|&p| f64::from(p) * f64::from(p).ln())
            .sum::<f64>()
    }

    /// The update at an episode's end: returns, weights, one value step (with the
    /// baseline) and one policy step.
    fn learn_from_episode(&mut self) -> Result<f64, Diverged> {
        let n = self.episode_actions.len();
        let bootstrap = self.bootstrap_value();
        let counted = self.compute_returns(bootstrap);
        let batch = n.next_power_of_two().max(16);
        // Taken out of the map for the update, so the steps below can borrow `self`.
        let (mut ws_p, mut ws_v) = self
            .ws_episode
            .remove(&batch)
            .unwrap_or_else(|| (self.policy.workspace(batch), self.value.workspace(batch)));
        ws_p.input_mut().fill(0.0);
        ws_p.input_mut().as_mut_slice()[..n * self.encoder.dim()].copy_from_slice(&self.episode_obs);
        self.weights.clear();
        self.weights.extend_from_slice(&self.returns);
        self.weights[counted..].fill(0.0);
        let baseline_of_first = if self.cfg.baseline {
            Some(self.baseline_step(&ws_p, &mut ws_v, counted))
        } else {
            None
        };
        let loss = self.policy_step(&mut ws_p, baseline_of_first);
        if let Some(trace) = &mut self.last_trace {
            trace.bootstrap = bootstrap;
            trace.counted = counted;
        }
        self.ws_episode.insert(batch, (ws_p, ws_v));
        if !loss.is_finite() {
            let what = format!("loss is {}", if loss.is_nan() { "NaN" } else { "infinite" });
            return Err(diverged(self.env_steps, &what));
        }
        if !self.policy.is_finite() {
            return Err(diverged(
                self.env_steps,
                "a policy weight is no longer a finite number",
            ));
        }
        self.episodes_learned += 1;
        Ok(loss)
    }

    /// A policy that has become sure of one action everywhere learns no more: the gradient
    /// of log π(a|s) is onehot(a) − π, about 0 when π(a|s) ≈ 1, so a collapse (typically
    /// from a learning rate so large that one step saturates the softmax) is reported like
    /// a divergence instead of training on in silence. Counted only over episodes whose
    /// every action `act` chose, on environments with more than one action.
    fn check_collapse(&mut self, mean_entropy: f64) -> Result<(), Diverged> {
        let first = self.episode_actions[0];
        let collapsed = self.n_actions > 1
            && self.episode_acted == self.episode_actions.len()
            && mean_entropy < COLLAPSE_ENTROPY
            && self.episode_actions.iter().all(|&a| a == first);
        self.collapsed_episodes = if collapsed { self.collapsed_episodes + 1 } else { 0 };
        if self.collapsed_episodes < COLLAPSE_EPISODES {
            return Ok(());
        }
        Err(Diverged {
            step: self.env_steps,
            what: format!(
                "the policy collapsed: it took action {first} at every step of the last {COLLAPSE_EPISODES} episodes, \
                 with entropy {mean_entropy:.1e} per step, and a softmax that sure has almost no gradient left"
            ),
            advice: "learning_rate".to_string(),
        })
    }

    /// V(s_T) of the state a time limit cut the episode at, when the baseline learns
    /// returns in their own units (not normalised per episode) and so can stand in for the
    /// rewards the limit cut off (Pardo et al. 2018, "Time Limits in Reinforcement
    /// Learning"; SB3 and CleanRL bootstrap the same way).
    fn bootstrap_value(&mut self) -> Option<f64> {
        if !(self.episode_truncated && self.cfg.baseline && !self.cfg.normalize_returns) {
            return None;
        }
        self.ws_value_act
            .input_mut()
            .as_mut_slice()
            .copy_from_slice(&self.final_obs);
        self.value.forward(&mut self.ws_value_act);
        Some(f64::from(self.ws_value_act.output()[(0, 0)]))
    }

    /// The returns `G_t = r_t + γ·G_{t+1}` into `self.returns`, from `G_T = bootstrap`
    /// (0 when the episode terminated or nothing stands in for the cut-off rewards), then
    /// normalised if asked. Returns how many leading steps count: all of them, except in an
    /// episode a time limit cut with no bootstrap, where the last ⌈1/(1−γ)⌉ steps' returns
    /// are mostly cut off, not low, so they get no weight (scoring them as a failure would
    /// punish the best episodes' endings).
    fn compute_returns(&mut self, bootstrap: Option<f64>) -> usize {
        let n = self.episode_actions.len();
        self.returns.clear();
        self.returns.resize(n, 0.0);
        let mut g = bootstrap.unwrap_or(0.0);
        for t in (0..n).rev() {
            g = self.episode_rewards[t] + self.cfg.gamma * g;
            self.returns[t] = g;
        }
        let counted = if self.episode_truncated && bootstrap.is_none() {
            let horizon = if self.cfg.gamma < 1.0 {
                (1.0 / (1.0 - self.cfg.gamma)).ceil() as usize
            } else {
                n
            };
            n.saturating_sub(horizon)
        } else {
            n
        };
        if self.cfg.normalize_returns && counted > 0 {
            // As the PyTorch example: (G − mean) / (std + ε), std with Bessel's correction.
            let returns = &mut self.returns[..counted];
            let mean = returns.iter().sum::<f64>() / counted as f64;
            let var = if counted > 1 {
                returns.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (counted - 1) as f64
            } else {
                0.0
            };
            let std = var.sqrt() + f64::from(f32::EPSILON);
            for r in returns {
                *r = (*r - mean) / std;
            }
        }
        counted
    }

    /// The baseline: subtracts V(s_t) from the first `counted` weights, then one step of
    /// V towards those returns by mean squared error. Returns V(s_0), for the explanation.
    fn baseline_step(&mut self, ws_p: &Workspace<f32>, ws_v: &mut Workspace<f32>, counted: usize) -> f64 {
        ws_v.input_mut().copy_from(ws_p.input());
        self.value.forward(ws_v);
        ws_v.grad_output.fill(0.0);
        let first = f64::from(ws_v.output()[(0, 0)]);
        for t in 0..counted {
            let v = f64::from(ws_v.output()[(0, t)]);
            self.weights[t] -= v;
            ws_v.grad_output[(0, t)] = Loss::Mse.derivative((v - self.returns[t]) as f32) / counted as f32;
        }
        if counted > 0 {
            self.value.backward(ws_v);
            self.value_optimizer.step(&mut self.value);
        }
        first
    }

    /// The policy step: loss `L = −Σ_t w_t·log π(a_t|s_t)`, whose gradient
    /// `∂L/∂logits_t = −w_t·(onehot(a_t) − π_t)`, then one Adam step. Returns `L`.
    fn policy_step(&mut self, ws_p: &mut Workspace<f32>, baseline_of_first: Option<f64>) -> f64 {
        let n = self.episode_actions.len();
        self.policy.forward(ws_p);
        ws_p.grad_output.fill(0.0);
        let mut loss = 0.0;
        for t in 0..n {
            let logits = ws_p.output().column(t);
            let w = self.weights[t] as f32;
            let step_loss = policy_gradient_loss(
                logits.as_slice(),
                self.episode_actions[t],
                w,
                &mut self.probs,
                &mut self.grad_logits,
            );
            if t == 0 {
                self.last_trace = Some(StepTrace {
                    t,
                    episode_length: n,
                    action: self.episode_actions[t],
                    ret: self.returns[t],
                    weight: self.weights[t],
                    baseline: baseline_of_first,
                    log_prob: if w != 0.0 {
                        f64::from(-step_loss / w)
                    } else {
                        f64::NAN
                    },
                    loss: f64::from(step_loss),
                    truncated: self.episode_truncated,
                    bootstrap: None,
                    counted: n,
                });
            }
            loss += f64::from(step_loss);
            ws_p.grad_output.column_mut(t).copy_from_slice(&self.grad_logits);
        }
        if loss.is_finite() {
            self.policy.backward(ws_p);
            self.optimizer.step(&mut self.policy);
        }
        loss
    }

    /// The optimisers hold copies of the learning rates and the clip.
    fn apply_live_params(&mut self) {
        let clip = clip_norm(self.cfg.max_grad_norm);
        self.optimizer.set_learning_rate(self.cfg.learning_rate as f32);
        self.value_optimizer
            .set_learning_rate(self.cfg.value_learning_rate as f32);
        self.optimizer.max_grad_norm = clip;
        self.value_optimizer.max_grad_norm = clip;
    }

    /// What the agent knows of its environment, to rebuild itself.
    fn env_info(&self) -> EnvInfo {
        EnvInfo::spaces(&self.observation_space, self.n_actions, None)
    }

    /// Restores an agent saved by [`Agent::save`] (between episodes: a half-finished
    /// episode's steps are not saved).
    pub fn load(json: &Value, env: &EnvInfo) -> Result<Self, String> {
        let mut agent: Self = load_fresh(json, env)?;
        agent.policy = saved_mlp(&json["policy"], &agent.policy, "policy")?;
        agent.value = saved_mlp(&json["value"], &agent.value, "value network")?;
        adam_from_json(&mut agent.optimizer, &json["optimizer"])?;
        adam_from_json(&mut agent.value_optimizer, &json["value_optimizer"])?;
        agent.explore_rng = rng_from_json(&json["rng"]["explore"])?;
        let counters = &json["counters"];
        agent.env_steps = saved_count(counters, "env_steps")?;
        agent.episodes_learned = saved_count(counters, "episodes_learned")?;
        // Files from before the collapse check have no count: none so far.
        agent.collapsed_episodes = counters["collapsed_episodes"].as_u64().unwrap_or(0);
        Ok(agent)
    }
}

configured!(ReinforceAgent, ReinforceConfig, "reinforce");

impl Agent for ReinforceAgent {
    configured_agent!();

    fn default_budget(&self) -> Option<super::TrainingBudget> {
        Some(super::TrainingBudget::Episodes(1_000))
    }

    fn solved_check_every(&self) -> Option<u64> {
        Some(2000)
    }

    fn act(&mut self, obs: &Obs) -> usize {
        self.action_probabilities(obs);
        self.episode_entropy += Self::entropy(&self.probs);
        self.episode_acted += 1;
        // Sample a ~ π(·|s) by inverting the cumulative distribution.
        let u: f32 = self.explore_rng.random();
        let mut cumulative = 0.0;
        for (a, &p) in self.probs.iter().enumerate() {
            cumulative += p;
            if u < cumulative {
                return a;
            }
        }
        self.n_actions - 1
    }

    fn greedy_action(&mut self, obs: &Obs, rng: &mut Rng) -> usize {
        self.action_probabilities(obs);
        argmax(&self.probs, Some(rng))
    }

    fn observe(&mut self, e: &Experience) -> Result<Learned, Diverged> {
        let dim = self.encoder.dim();
        let start = self.episode_obs.len();
        self.episode_obs.resize(start + dim, 0.0);
        self.encoder.encode(&e.obs, &mut self.episode_obs[start..]);
        self.episode_actions.push(e.action);
        self.episode_rewards.push(e.reward);
        self.env_steps += 1;
        if !e.done() {
            return Ok(Learned::default());
        }
        self.episode_truncated = e.truncated && !e.terminated;
        if self.episode_truncated {
            self.encoder.encode(&e.next_obs, &mut self.final_obs);
        }
        // Monte Carlo: learning waits for the episode's end, when every return is known.
        let steps = self.episode_actions.len();
        let mean_entropy = self.episode_entropy / steps as f64;
        let result = self
            .learn_from_episode()
            .and_then(|loss| self.check_collapse(mean_entropy).map(|()| loss));
        self.last_entropy = Some(mean_entropy);
        self.episode_entropy = 0.0;
        self.episode_acted = 0;
        self.episode_obs.clear();
        self.episode_actions.clear();
        self.episode_rewards.clear();
        let loss = result?;
        self.last_loss = Some(loss);
        Ok(Learned {
            td_error: None,
            loss: Some(loss),
        })
    }

    fn inspect(&mut self, obs: &Obs) -> AgentView {
        self.action_probabilities(obs);
        let probabilities: Vec<f64> = self.probs.iter().map(|&p| f64::from(p)).collect();
        let mut scalars = vec![("entropy", Self::entropy(&self.probs))];
        if let Some(loss) = self.last_loss {
            scalars.push(("loss", loss));
        }
        scalars.push(("episodes_learned", self.episodes_learned as f64));
        AgentView {
            q_values: None,
            probabilities: Some(probabilities),
            q_table: None,
            scalars,
            state_values: None,
        }
    }

    fn explain_last_update(&self) -> Option<Explanation> {
        let t = self.last_trace.as_ref()?;
        let term = Term::new;
        let weight_symbol = if t.baseline.is_some() {
            "Ĝ_t − V(s_t)"
        } else {
            "Ĝ_t"
        };
        let mut terms = vec![
            term("t", "the step of the episode shown", t.t as f64),
            term(
                "Ĝ_t",
                if self.cfg.normalize_returns {
                    "return from step t, normalised"
                } else {
                    "return from step t"
                },
                t.ret,
            ),
        ];
        if let Some(b) = t.baseline {
            terms.push(term("V(s_t)", "the baseline's value of s_t", b));
        }
        if let Some(v) = t.bootstrap {
            terms.push(term(
                "V(s_T)",
                "the value of the state the time limit cut the episode at",
                v,
            ));
        }
        terms.extend([
            term("log π(a|s)", "log-probability of the action taken", t.log_prob),
            term(
                "scale",
                "the gradient's scale: ∇_θ log π(a|s) is multiplied by this",
                t.weight,
            ),
            term("loss_t", "−scale·log π(a|s)", t.loss),
        ]);
        let mut notes = vec![
            format!(
                "the update waited for the episode's end ({} steps): Monte Carlo needs the whole return",
                t.episode_length
            ),
            format!(
                "a positive scale makes action {} more likely in s_t, a negative one less likely",
                t.action
            ),
        ];
        if self.cfg.normalize_returns {
            notes.push("returns are normalised per episode to mean 0, standard deviation 1".to_string());
        }
        if t.truncated {
            notes.push(match t.bootstrap {
                Some(v) => format!(
                    "the episode ended by its time limit, not by failing: V(s_T) = {v:.4} stands in for the rewards it cut off"
                ),
                None => format!(
                    "the episode ended by its time limit, not by failing: its last {} steps, whose returns it cut short, get no weight",
                    t.episode_length - t.counted
                ),
            });
        }
        Some(Explanation {
            formula: format!("θ ← θ + α·Σ_t ({weight_symbol})·∇_θ log π(a_t|s_t)"),
            substituted: format!(
                "step {}: ({:.4})·∇_θ log π({}|s) with log π = {:.4}; loss_t = {:.4}",
                t.t, t.weight, t.action, t.log_prob, t.loss
            ),
            terms,
            notes,
            // A network reads and writes no table cells.
            ..Explanation::default()
        })
    }

    fn episode_report(&self) -> Vec<(&'static str, f64)> {
        let mut report = Vec::new();
        if let Some(h) = self.last_entropy {
            report.push(("entropy", h));
        }
        if let Some(loss) = self.last_loss {
            report.push(("loss", loss));
        }
        report
    }

    fn save(&self) -> Value {
        let mut json = save_header(self);
        json["seed"] = json!(self.seed);
        json["policy"] = mlp_to_json(&self.policy);
        json["value"] = mlp_to_json(&self.value);
        json["optimizer"] = adam_to_json(&self.optimizer);
        json["value_optimizer"] = adam_to_json(&self.value_optimizer);
        json["rng"] = json!({"explore": rng_to_json(&self.explore_rng)});
        json["counters"] = json!({
            "env_steps": self.env_steps,
            "episodes_learned": self.episodes_learned,
            "collapsed_episodes": self.collapsed_episodes,
        });
        json
    }
}
