//! Proximal policy optimisation (PPO-clip; Schulman et al. 2017), with one environment,
//! following Stable-Baselines3's algorithm (GAE, minibatch epochs, the KL early stop) but
//! not all of its choices: Adam's ε is 1e-8 (SB3: 1e-5), the layers start with PyTorch's
//! default initialisation (SB3: orthogonal, gains √2, 0.01 and 1), and advantages are
//! normalised with the population standard deviation (SB3: torch's corrected `std()`).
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
//! Stopping once solved, and keeping the best policy, is the training session's
//! (`train::solved`), as for every agent.

use super::actor_critic::{AcCore, actor_critic_config, actor_critic_hyperparams, actor_critic_methods};
use super::common::{normalize, restore_fields, terms};
use super::kit::{load_fresh, save_header};
use super::{Agent, AgentView, Diverged, EnvInfo, Experience, Explanation, Learned};
use crate::rl::env::Obs;
use crate::rl::nn::actor_critic::{add_entropy_grad, add_log_prob_grad, entropy, policy_of};
use crate::rl::params::{float, int, log_float};
use crate::rl::seeding::rng_from_json;
use crate::rl::seeding::{self, Rng};
use rand::RngExt;
use serde_json::{Value, json};

actor_critic_hyperparams! {
    /// PPO's hyperparameters: close to the RL Zoo's CartPole-v1 settings (γ 0.98, λ 0.8,
    /// learning rate 1e-3), with 256-step rollouts from one environment instead of 8×32.
    pub struct PpoConfig;
    normalize_advantage: true, "scale each minibatch's advantages to mean 0, standard deviation 1";
    learning_rate: f64 = 1e-3, log_float(1e-6, 1.0), true, "Adam's step size for the actor and the critic";
    gamma: f64 = 0.98, float(0.0, 1.0), true, "discount factor γ";
    gae_lambda: f64 = 0.8, float(0.0, 1.0), true,
        "λ of GAE(λ): 0 is the one-step TD error, 1 the Monte-Carlo advantage";
    n_steps: usize = 256, int(1, 1 << 20), true, "transitions per rollout before the policy is updated";
    batch_size: usize = 64, int(1, 1 << 20), true, "minibatch size of the gradient steps";
    n_epochs: usize = 10, int(1, 1000), true, "passes over each rollout";
    clip_range: f64 = 0.2, float(0.0, 10.0), true, "ε: the ratio π/π_old is clipped to [1−ε, 1+ε] in the surrogate";
    ent_coef: f64 = 0.0, float(0.0, 1.0), true, "weight of the entropy bonus";
    vf_coef: f64 = 0.5, float(0.0, 100.0), true, "weight of the value loss (R − V(s))²";
    target_kl: f64 = 0.0, float(0.0, 10.0), true,
        "stop a rollout's epochs when the approximate KL exceeds 1.5× this (0: never)";
}

actor_critic_config!(PpoAgent, PpoConfig, "ppo");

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

/// The sums over one minibatch of the loss terms and the clipping statistics.
struct MinibatchSums {
    policy_loss: f64,
    value_loss: f64,
    entropy_sum: f64,
    /// Σ (ρ − 1) − log ρ, the approximate KL times the batch size.
    kl_sum: f64,
    /// Samples with |ρ − 1| > ε.
    clipped: usize,
}

#[derive(Clone)]
pub struct PpoAgent {
    cfg: PpoConfig,
    core: AcCore,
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
    order: Vec<usize>,
    mb_adv: Vec<f64>,

    /// (entropy, value loss, policy loss, approx KL, clip fraction) of the last update.
    last_report: Option<[f64; 5]>,
    last_trace: Option<PpoTrace>,
}

impl PpoAgent {
    pub fn with_config(env: &EnvInfo, cfg: PpoConfig, seed: u64) -> Self {
        let core = AcCore::new(env, &cfg.nets(), seed);
        Self {
            minibatch_rng: seeding::stream(seed, "minibatch"),
            obs: Vec::new(),
            actions: Vec::new(),
            rewards: Vec::new(),
            terminated: Vec::new(),
            done: Vec::new(),
            truncated_next: Vec::new(),
            last_next_obs: vec![0.0; core.encoder.dim()],
            old_log_probs: Vec::new(),
            old_values: Vec::new(),
            advantages: Vec::new(),
            targets: Vec::new(),
            order: Vec::new(),
            mb_adv: Vec::new(),
            last_report: None,
            last_trace: None,
            core,
            cfg,
        }
    }

    /// The value of one encoded state.
    fn value_of(&mut self, encoded: &[f32]) -> f64 {
        self.core.net.forward(encoded, 1);
        f64::from(self.core.net.value(0))
    }

    /// log π_old and V_old of the rollout, then GAE(λ) advantages and value targets.
    fn compute_advantages(&mut self) {
        let n = self.actions.len();
        self.core.net.forward(&self.obs, n);
        self.old_log_probs.clear();
        self.old_values.clear();
        for t in 0..n {
            policy_of(
                self.core.net.logits(t),
                &mut self.core.probs,
                &mut self.core.log_probs,
            );
            self.old_log_probs.push(self.core.log_probs[self.actions[t]]);
            self.old_values.push(self.core.net.value(t));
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

    /// The PPO update on a full rollout: `n_epochs` passes in shuffled minibatches, each a
    /// gradient step on the clipped surrogate, stopping early when the policy moved too far.
    fn update(&mut self) -> Result<f64, Diverged> {
        self.compute_advantages();
        let n = self.actions.len();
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
                let mb = self.minibatch_gradients(start..end, epoch);
                let bf = b as f64;
                let approx_kl = mb.kl_sum / bf;
                kl_sum += mb.kl_sum;
                kl_count += b;
                clipped_count += mb.clipped;
                last_kl = approx_kl;
                // As SB3: check the KL of this minibatch before stepping on it.
                if self.cfg.target_kl > 0.0 && approx_kl > 1.5 * self.cfg.target_kl {
                    stopped_early = true;
                    break 'epochs;
                }
                let (p, v, h) = (mb.policy_loss / bf, mb.value_loss / bf, mb.entropy_sum / bf);
                let loss = p + self.cfg.vf_coef * v - self.cfg.ent_coef * h;
                self.core.check_loss(loss)?;
                self.core.step()?;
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
        self.core.updates += 1;
        Ok(last_loss)
    }

    /// The gradients of the loss on the minibatch `self.order[batch]` into the core's
    /// buffers, with the sums of its terms; the first sample's numbers go to the trace.
    fn minibatch_gradients(&mut self, batch: std::ops::Range<usize>, epoch: usize) -> MinibatchSums {
        let (start, end) = (batch.start, batch.end);
        let b = end - start;
        let dim = self.core.encoder.dim();
        let a_n = self.core.n_actions;
        let eps = self.cfg.clip_range;
        self.core.inputs.clear();
        for &i in &self.order[start..end] {
            self.core
                .inputs
                .extend_from_slice(&self.obs[i * dim..(i + 1) * dim]);
        }
        self.mb_adv.clear();
        self.mb_adv
            .extend(self.order[start..end].iter().map(|&i| self.advantages[i]));
        if self.cfg.normalize_advantage && b > 1 {
            normalize(&mut self.mb_adv);
        }
        self.core.net.forward(&self.core.inputs, b);
        self.core.clear_grads(b);
        let inv_b = 1.0 / b as f32;
        let (mut policy_loss, mut value_loss, mut entropy_sum) = (0.0, 0.0, 0.0);
        let (mut mb_kl, mut mb_clipped) = (0.0, 0usize);
        for j in 0..b {
            let i = self.order[start + j];
            let a = self.actions[i];
            policy_of(
                self.core.net.logits(j),
                &mut self.core.probs,
                &mut self.core.log_probs,
            );
            let log_ratio = f64::from(self.core.log_probs[a] - self.old_log_probs[i]);
            let ratio = log_ratio.exp();
            let adv = self.mb_adv[j];
            let unclipped = ratio * adv;
            let clipped = ratio.clamp(1.0 - eps, 1.0 + eps) * adv;
            // The clipped term is the minimum (and flat in θ) when clipping engages.
            let clip_engaged = clipped < unclipped;
            policy_loss -= unclipped.min(clipped);
            mb_kl += (ratio - 1.0) - log_ratio;
            mb_clipped += usize::from((ratio - 1.0).abs() > eps);
            let v = self.core.net.value(j);
            let err = self.targets[i] as f32 - v;
            value_loss += f64::from(err * err);
            let h = entropy(&self.core.probs, &self.core.log_probs);
            entropy_sum += f64::from(h);
            let g = &mut self.core.grad_logits[j * a_n..(j + 1) * a_n];
            if !clip_engaged {
                // ∂(−ρ·A)/∂z = −A·ρ·∂log π(a|s)/∂z.
                add_log_prob_grad(&self.core.probs, a, -(adv * ratio) as f32 * inv_b, g);
            }
            add_entropy_grad(
                &self.core.probs,
                &self.core.log_probs,
                -(self.cfg.ent_coef as f32) * inv_b,
                g,
            );
            self.core.grad_values[j] = -2.0 * self.cfg.vf_coef as f32 * err * inv_b;
            if j == 0 {
                self.last_trace = Some(PpoTrace {
                    action: a,
                    advantage: adv,
                    old_log_prob: f64::from(self.old_log_probs[i]),
                    new_log_prob: f64::from(self.core.log_probs[a]),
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
        MinibatchSums {
            policy_loss,
            value_loss,
            entropy_sum,
            kl_sum: mb_kl,
            clipped: mb_clipped,
        }
    }

    fn clear_rollout(&mut self) {
        self.obs.clear();
        self.actions.clear();
        self.rewards.clear();
        self.terminated.clear();
        self.done.clear();
        self.truncated_next.clear();
    }

    /// Restores an agent saved by [`Agent::save`], the rollout under way included.
    pub fn load(json: &Value, env: &EnvInfo) -> Result<Self, String> {
        let mut agent: Self = load_fresh(json, env)?;
        agent.core.restore(json)?;
        agent.minibatch_rng = rng_from_json(&json["rng"]["minibatch"])?;
        let r = &json["rollout"];
        restore_fields!(agent from r, "rollout": obs, actions, rewards, terminated, done, truncated_next);
        let (n, dim) = (agent.actions.len(), agent.core.encoder.dim());
        if agent.obs.len() != n * dim
            || agent.rewards.len() != n
            || agent.terminated.len() != n
            || agent.done.len() != n
            || agent.actions.iter().any(|&a| a >= agent.core.n_actions)
            || agent
                .truncated_next
                .iter()
                .any(|(t, s)| *t >= n || s.len() != dim)
        {
            return Err("the saved rollout's fields do not fit together".to_string());
        }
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
    actor_critic_methods!();

    fn observe(&mut self, e: &Experience) -> Result<Learned, Diverged> {
        self.core.env_steps += 1;
        let encoder = &self.core.encoder;
        encoder.push(&e.obs, &mut self.obs);
        self.actions.push(e.action);
        self.rewards.push(e.reward);
        self.terminated.push(e.terminated);
        self.done.push(e.done());
        if e.truncated && !e.terminated {
            let mut next = Vec::new();
            encoder.push(&e.next_obs, &mut next);
            self.truncated_next.push((self.actions.len() - 1, next));
        }
        if self.actions.len() < self.cfg.n_steps {
            return Ok(Learned::default());
        }
        encoder.encode(&e.next_obs, &mut self.last_next_obs);
        let result = self.update();
        self.clear_rollout();
        let loss = result?;
        Ok(Learned {
            td_error: None,
            loss: Some(loss),
        })
    }

    fn inspect(&mut self, obs: &Obs) -> AgentView {
        let rollout = self.actions.len() as f64;
        self.core.inspect(obs, &[("rollout", rollout)])
    }

    fn explain_last_update(&self) -> Option<Explanation> {
        let t = self.last_trace.as_ref()?;
        let eps = self.cfg.clip_range;
        let terms = terms(&[
            (
                "A",
                "the GAE advantage of the sampled transition (normalised in its minibatch)",
                t.advantage,
            ),
            (
                "log π_old(a|s)",
                "log-probability when the rollout was collected",
                t.old_log_prob,
            ),
            ("log π(a|s)", "log-probability now", t.new_log_prob),
            ("ρ", "the ratio π(a|s)/π_old(a|s)", t.ratio),
            ("ε", "clip_range", eps),
            (
                "min(ρA, clip(ρ)A)",
                "the clipped surrogate of this transition",
                t.surrogate,
            ),
            ("V(s)", "the critic's value", t.value),
            ("R", "the value target A + V_old(s)", t.target),
            (
                "KL",
                "approximate KL of the last minibatch, mean((ρ−1) − log ρ)",
                t.approx_kl,
            ),
            (
                "clip fraction",
                "share of transitions with |ρ − 1| > ε in the update",
                t.clip_fraction,
            ),
        ]);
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
            notes,
            // A network reads and writes no table cells.
            ..Explanation::default()
        })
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
        report
    }

    fn save(&self) -> Value {
        let mut json = save_header(self);
        json["rollout"] = json!({
            "obs": self.obs,
            "actions": self.actions,
            "rewards": self.rewards,
            "terminated": self.terminated,
            "done": self.done,
            "truncated_next": self.truncated_next,
        });
        self.core
            .save_into(&mut json, &[("minibatch", &self.minibatch_rng)]);
        json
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
