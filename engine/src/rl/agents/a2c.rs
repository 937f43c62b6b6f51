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
//! Plain actor-critic can forget CartPole after it has solved it; the training session's
//! solved check (`train::solved`) stops learning then and keeps the best policy.

use super::actor_critic::{AcCore, actor_critic_config, actor_critic_hyperparams, actor_critic_methods};
use super::common::{normalize, saved_field, terms};
use super::kit::{load_fresh, save_header};
use super::{Agent, AgentView, Diverged, EnvInfo, Experience, Explanation, Learned, Term};
use crate::rl::env::Obs;
use crate::rl::nn::actor_critic::{add_entropy_grad, add_log_prob_grad, entropy, policy_of};
use crate::rl::params::{float, int, log_float};
use serde_json::{Value, json};

actor_critic_hyperparams! {
    /// A2C's hyperparameters. The entropy bonus is on (0.01, the β of Mnih et al. 2016):
    /// without it 96 of 100 fresh seeds solved CartPole within 100k steps; the failures
    /// reached 340–455 and never held 475. An update every 5 transitions (Mnih et al.'s
    /// t_max = 5, SB3's n_steps) solved 299 of 300 tuning seeds where 8 solved 296
    /// (BENCHMARKS.md, "Defaults over seeds").
    pub struct A2cConfig;
    normalize_advantage: false, "scale each update's advantages to mean 0, standard deviation 1";
    learning_rate: f64 = 1e-3, log_float(1e-6, 1.0), true, "Adam's step size for the actor and the critic";
    gamma: f64 = 0.99, float(0.0, 1.0), true, "discount factor γ in R_t = r_t + γ·R_{t+1}";
    n_steps: usize = 5, int(1, 4096), true, "transitions per update; 1 is TD(0), more is an n-step return";
    ent_coef: f64 = 0.01, float(0.0, 1.0), true,
        "weight of the entropy bonus (keeps the policy exploring); default 0.01, Mnih et al. 2016's β (SB3's A2C uses 0)";
    vf_coef: f64 = 0.5, float(0.0, 100.0), true, "weight of the critic's loss (R_t − V(s_t))² in the total loss";
}

actor_critic_config!(A2cAgent, A2cConfig, "a2c");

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

#[derive(Clone)]
pub struct A2cAgent {
    cfg: A2cConfig,
    core: AcCore,

    // The segment under way: s_0..s_{k-1}, then s′ of the last transition.
    seg_obs: Vec<f32>,
    seg_actions: Vec<usize>,
    seg_rewards: Vec<f64>,
    next_obs: Vec<f32>,
    returns: Vec<f64>,
    advantages: Vec<f64>,

    // Per-episode means of the loss terms.
    episode_sums: [f64; 4],
    episode_updates: usize,
    last_report: Option<[f64; 3]>,
    last_trace: Option<A2cTrace>,
}

impl A2cAgent {
    pub fn with_config(env: &EnvInfo, cfg: A2cConfig, seed: u64) -> Self {
        let core = AcCore::new(env, &cfg.nets(), seed);
        Self {
            seg_obs: Vec::new(),
            seg_actions: Vec::new(),
            seg_rewards: Vec::new(),
            next_obs: vec![0.0; core.encoder.dim()],
            returns: Vec::new(),
            advantages: Vec::new(),
            episode_sums: [0.0; 4],
            episode_updates: 0,
            last_report: None,
            last_trace: None,
            core,
            cfg,
        }
    }

    /// One A2C update from the segment collected; `terminated` says whether its last
    /// transition ended the episode with no value beyond.
    fn update(&mut self, terminated: bool, truncated: bool) -> Result<f64, Diverged> {
        let k = self.seg_actions.len();
        let a_n = self.core.n_actions;
        let c = &mut self.core;
        // One forward pass over s_0..s_{k-1} and the last s′.
        c.inputs.clear();
        c.inputs.extend_from_slice(&self.seg_obs);
        c.inputs.extend_from_slice(&self.next_obs);
        c.net.forward(&c.inputs, k + 1);

        // R = V(s′) after the segment (0 if terminated), then R_t = r_t + γ·R_{t+1}.
        let gamma = self.cfg.gamma;
        let bootstrap = if terminated {
            0.0
        } else {
            f64::from(c.net.value(k))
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
            .extend((0..k).map(|t| self.returns[t] - f64::from(c.net.value(t))));
        if self.cfg.normalize_advantage && k > 1 {
            normalize(&mut self.advantages);
        }

        // Gradients of the mean loss, per sample.
        let inv_k = 1.0 / k as f32;
        c.clear_grads(k + 1);
        let (mut policy_loss, mut value_loss, mut entropy_sum) = (0.0, 0.0, 0.0);
        for t in 0..k {
            policy_of(c.net.logits(t), &mut c.probs, &mut c.log_probs);
            let a = self.seg_actions[t];
            let adv = self.advantages[t] as f32;
            let v = c.net.value(t);
            let err = self.returns[t] as f32 - v;
            let h = entropy(&c.probs, &c.log_probs);
            policy_loss -= f64::from(adv * c.log_probs[a]);
            value_loss += f64::from(err * err);
            entropy_sum += f64::from(h);
            let g = &mut c.grad_logits[t * a_n..(t + 1) * a_n];
            // L_π = −A·log π(a|s): ∂/∂z = −A·(onehot(a) − π).
            add_log_prob_grad(&c.probs, a, -adv * inv_k, g);
            // L_H = −ent_coef·H.
            add_entropy_grad(&c.probs, &c.log_probs, -(self.cfg.ent_coef as f32) * inv_k, g);
            // L_V = vf_coef·(R − V)²: ∂/∂V = −2·vf_coef·(R − V).
            c.grad_values[t] = -2.0 * self.cfg.vf_coef as f32 * err * inv_k;
            if t == 0 {
                let next_value = if k > 1 {
                    f64::from(c.net.value(1))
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
                    prob: f64::from(c.probs[a]),
                    log_prob: f64::from(c.log_probs[a]),
                    policy_loss: 0.0,
                    value_loss: 0.0,
                    entropy: f64::from(h),
                });
            }
        }
        let kf = k as f64;
        let (policy_loss, value_loss, entropy_mean) = (policy_loss / kf, value_loss / kf, entropy_sum / kf);
        let loss = policy_loss + self.cfg.vf_coef * value_loss - self.cfg.ent_coef * entropy_mean;
        c.check_loss(loss)?;
        if let Some(trace) = &mut self.last_trace {
            trace.policy_loss = policy_loss;
            trace.value_loss = value_loss;
        }
        c.step()?;
        c.updates += 1;
        self.episode_sums[0] += policy_loss;
        self.episode_sums[1] += value_loss;
        self.episode_sums[2] += entropy_mean;
        self.episode_updates += 1;
        Ok(loss)
    }

    /// Restores an agent saved by [`Agent::save`], the segment under way included.
    pub fn load(json: &Value, env: &EnvInfo) -> Result<Self, String> {
        let mut agent: Self = load_fresh(json, env)?;
        agent.core.restore(json)?;
        let seg = &json["segment"];
        agent.seg_obs = saved_field(seg, "segment", "obs")?;
        agent.seg_actions = saved_field(seg, "segment", "actions")?;
        agent.seg_rewards = saved_field(seg, "segment", "rewards")?;
        let dim = agent.core.encoder.dim();
        if agent.seg_obs.len() != agent.seg_actions.len() * dim
            || agent.seg_rewards.len() != agent.seg_actions.len()
            || agent.seg_actions.iter().any(|&a| a >= agent.core.n_actions)
        {
            return Err("the saved segment's observations, actions and rewards do not fit together".into());
        }
        Ok(agent)
    }
}

impl Agent for A2cAgent {
    actor_critic_methods!();

    fn observe(&mut self, e: &Experience) -> Result<Learned, Diverged> {
        self.core.env_steps += 1;
        self.core.encoder.push(&e.obs, &mut self.seg_obs);
        self.seg_actions.push(e.action);
        self.seg_rewards.push(e.reward);
        if self.seg_actions.len() < self.cfg.n_steps && !e.done() {
            return Ok(Learned::default());
        }
        self.core.encoder.encode(&e.next_obs, &mut self.next_obs);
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

    fn inspect(&mut self, obs: &Obs) -> AgentView {
        self.core.inspect(obs, &[])
    }

    fn explain_last_update(&self) -> Option<Explanation> {
        let t = self.last_trace.as_ref()?;
        let g = self.cfg.gamma;
        let mut rows = terms(&[
            ("r", "reward of the step", t.reward),
            ("γ", "discount factor", g),
            (
                "V(s′)",
                "the critic's value of the next state (0 if it terminated)",
                t.next_value,
            ),
            ("V(s)", "the critic's value of the state", t.value),
            (
                "δ",
                "TD error r + γ·V(s′) − V(s): the advantage estimate",
                t.td_error,
            ),
        ]);
        if t.transitions > 1 {
            rows.push(Term::new(
                "R",
                "the n-step return from s used as the critic's target",
                t.n_step_return,
            ));
        }
        rows.extend(terms(&[
            ("A", "the advantage that scales ∇log π(a|s)", t.advantage),
            ("π(a|s)", "probability of the action taken", t.prob),
            ("log π(a|s)", "its logarithm", t.log_prob),
            ("L_π", "policy loss −mean(A·log π(a|s))", t.policy_loss),
            ("L_V", "value loss mean((R − V(s))²)", t.value_loss),
            ("H", "entropy of π(·|s)", t.entropy),
        ]));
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
            terms: rows,
            notes,
            // A network reads and writes no table cells.
            ..Explanation::default()
        })
    }

    fn episode_report(&self) -> Vec<(&'static str, f64)> {
        let mut report = Vec::new();
        if let Some([h, v, p]) = self.last_report {
            report.extend([("entropy", h), ("value_loss", v), ("policy_loss", p)]);
        }
        report
    }

    fn save(&self) -> Value {
        let mut json = save_header(self);
        json["segment"] =
            json!({"obs": self.seg_obs, "actions": self.seg_actions, "rewards": self.seg_rewards});
        self.core.save_into(&mut json, &[]);
        json
    }
}
