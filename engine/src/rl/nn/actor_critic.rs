//! An actor-critic pair for A2C and PPO: a softmax policy (the actor, `n_actions` logits)
//! and a state-value estimate `V(s)` (the critic).
//!
//! Either two separate MLPs, each with its own Adam, or one shared MLP with two heads —
//! `n_actions + 1` outputs, the first `n_actions` the logits, the last `V(s)` — so the
//! hidden layers are trained by both losses. The caller computes `∂loss/∂logits` and
//! `∂loss/∂V` itself (the losses are the algorithm's business) and hands them to
//! [`ActorCritic::backward_and_step`]. Also: the categorical distribution's helpers
//! (sampling, entropy and its gradient) both algorithms use.

use super::persist::{adam_from_json, adam_to_json, mlp_from_json, mlp_to_json};
use super::softmax::{log_softmax, softmax};
use super::{Activation, Adam, Mlp, Optimizer, Workspace};
use crate::rl::seeding::Rng;
use rand::RngExt;
use serde_json::{Value, json};
use std::collections::BTreeMap;

/// The networks' optimizer settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AcOptim {
    pub learning_rate: f32,
    /// Clip each network's global gradient norm to this (None: no clipping).
    pub max_grad_norm: Option<f32>,
}

#[derive(Clone)]
pub struct ActorCritic {
    n_actions: usize,
    /// The policy network; with `shared`, the two-headed network (`n_actions + 1` outputs).
    actor: Mlp<f32>,
    actor_opt: Adam<f32>,
    /// The value network (`None` when shared).
    critic: Option<(Mlp<f32>, Adam<f32>)>,
    /// Buffers by batch size, allocated once each: (actor, critic).
    workspaces: BTreeMap<usize, (Workspace<f32>, Option<Workspace<f32>>)>,
    /// The batch size of the last forward pass (its workspace holds the outputs).
    current: usize,
}

impl ActorCritic {
    /// `hidden` sizes for both networks; initialised from `rng`, actor first.
    pub fn new(
        inputs: usize,
        hidden: &[usize],
        activation: Activation,
        n_actions: usize,
        shared: bool,
        optim: AcOptim,
        rng: &mut Rng,
    ) -> Self {
        let sizes = |outputs: usize| {
            let mut s = vec![inputs];
            s.extend(hidden);
            s.push(outputs);
            s
        };
        let actor = Mlp::new(&sizes(n_actions + usize::from(shared)), activation, rng);
        let critic = (!shared).then(|| {
            let critic = Mlp::new(&sizes(1), activation, rng);
            let opt = Adam::new(&critic, optim.learning_rate, optim.max_grad_norm);
            (critic, opt)
        });
        Self {
            n_actions,
            actor_opt: Adam::new(&actor, optim.learning_rate, optim.max_grad_norm),
            actor,
            critic,
            workspaces: BTreeMap::new(),
            current: 0,
        }
    }

    pub fn shared(&self) -> bool {
        self.critic.is_none()
    }

    pub fn n_actions(&self) -> usize {
        self.n_actions
    }

    pub fn n_inputs(&self) -> usize {
        self.actor.n_inputs()
    }

    pub fn set_optim(&mut self, optim: AcOptim) {
        self.actor_opt.set_learning_rate(optim.learning_rate);
        self.actor_opt.max_grad_norm = optim.max_grad_norm;
        if let Some((_, opt)) = &mut self.critic {
            opt.set_learning_rate(optim.learning_rate);
            opt.max_grad_norm = optim.max_grad_norm;
        }
    }

    /// The forward pass of `batch` encoded observations (`inputs` values each, one after
    /// the other). Read the results with [`logits`](Self::logits) and [`value`](Self::value).
    pub fn forward(&mut self, inputs: &[f32], batch: usize) {
        self.forward_parts(inputs, batch, true);
    }

    /// The forward pass of the policy only (acting needs no value): [`value`](Self::value)
    /// must not be read after it.
    pub fn forward_policy(&mut self, inputs: &[f32], batch: usize) {
        self.forward_parts(inputs, batch, false);
    }

    fn forward_parts(&mut self, inputs: &[f32], batch: usize, with_critic: bool) {
        assert_eq!(
            inputs.len(),
            batch * self.n_inputs(),
            "inputs do not fill the batch"
        );
        let (actor, critic) = (&self.actor, &self.critic);
        let (ws_a, ws_c) = self.workspaces.entry(batch).or_insert_with(|| {
            (
                actor.workspace(batch),
                critic.as_ref().map(|(c, _)| c.workspace(batch)),
            )
        });
        ws_a.input_mut().as_mut_slice().copy_from_slice(inputs);
        self.actor.forward(ws_a);
        if let (true, Some((critic, _)), Some(ws_c)) = (with_critic, &self.critic, ws_c) {
            ws_c.input_mut().as_mut_slice().copy_from_slice(inputs);
            critic.forward(ws_c);
        }
        self.current = batch;
    }

    /// The logits of sample `j` of the last forward pass.
    pub fn logits(&self, j: usize) -> &[f32] {
        let (ws_a, _) = &self.workspaces[&self.current];
        let rows = ws_a.output().nrows();
        &ws_a.output().as_slice()[j * rows..j * rows + self.n_actions]
    }

    /// `V(s_j)` of the last forward pass.
    pub fn value(&self, j: usize) -> f32 {
        let (ws_a, ws_c) = &self.workspaces[&self.current];
        match ws_c {
            Some(ws_c) => ws_c.output()[(0, j)],
            None => ws_a.output()[(self.n_actions, j)],
        }
    }

    /// Back-propagates the last forward pass from `grad_logits` (`n_actions` per sample)
    /// and `grad_values` (one per sample), then takes one optimizer step on each network.
    pub fn backward_and_step(&mut self, grad_logits: &[f32], grad_values: &[f32]) {
        let batch = self.current;
        let a = self.n_actions;
        assert_eq!(grad_logits.len(), batch * a);
        assert_eq!(grad_values.len(), batch);
        let (ws_a, ws_c) = self
            .workspaces
            .get_mut(&batch)
            .expect("backward follows a forward pass");
        match (&mut self.critic, ws_c) {
            (Some((critic, opt)), Some(ws_c)) => {
                ws_a.grad_output.as_mut_slice().copy_from_slice(grad_logits);
                ws_c.grad_output.as_mut_slice().copy_from_slice(grad_values);
                critic.backward(ws_c);
                opt.step(critic);
            }
            _ => {
                let rows = a + 1;
                let out = ws_a.grad_output.as_mut_slice();
                for j in 0..batch {
                    out[j * rows..j * rows + a].copy_from_slice(&grad_logits[j * a..(j + 1) * a]);
                    out[j * rows + a] = grad_values[j];
                }
            }
        }
        self.actor.backward(ws_a);
        self.actor_opt.step(&mut self.actor);
    }

    /// Whether every weight is a finite number.
    pub fn is_finite(&self) -> bool {
        self.actor.is_finite() && self.critic.as_ref().is_none_or(|(c, _)| c.is_finite())
    }

    pub fn to_json(&self) -> Value {
        json!({
            "actor": mlp_to_json(&self.actor),
            "actor_optimizer": adam_to_json(&self.actor_opt),
            "critic": self.critic.as_ref().map(|(c, _)| mlp_to_json(c)),
            "critic_optimizer": self.critic.as_ref().map(|(_, o)| adam_to_json(o)),
        })
    }

    /// Restores weights and optimizer state into networks built with the same shape.
    pub fn restore_json(&mut self, value: &Value) -> Result<(), String> {
        let actor = mlp_from_json(&value["actor"])?;
        if actor.sizes() != self.actor.sizes() || actor.activation != self.actor.activation {
            return Err(format!(
                "the saved network has sizes {:?}, but the saved hyperparameters need {:?}",
                actor.sizes(),
                self.actor.sizes()
            ));
        }
        self.actor = actor;
        adam_from_json(&mut self.actor_opt, &value["actor_optimizer"])?;
        if let Some((critic, opt)) = &mut self.critic {
            let saved = mlp_from_json(&value["critic"])?;
            if saved.sizes() != critic.sizes() {
                return Err(format!(
                    "the saved value network has sizes {:?}, expected {:?}",
                    saved.sizes(),
                    critic.sizes()
                ));
            }
            *critic = saved;
            adam_from_json(opt, &value["critic_optimizer"])?;
        }
        self.workspaces.clear();
        Ok(())
    }
}

/// π = softmax(logits) into `probs` and log π into `log_probs`.
pub fn policy_of(logits: &[f32], probs: &mut [f32], log_probs: &mut [f32]) {
    softmax(logits, probs);
    log_softmax(logits, log_probs);
}

/// Samples `a ~ π` by inverting the cumulative distribution with one uniform draw.
pub fn sample(probs: &[f32], rng: &mut Rng) -> usize {
    let u: f32 = rng.random();
    let mut cumulative = 0.0;
    for (a, &p) in probs.iter().enumerate() {
        cumulative += p;
        if u < cumulative {
            return a;
        }
    }
    probs.len() - 1
}

/// `H(π) = −Σ_a π(a)·log π(a)`.
pub fn entropy(probs: &[f32], log_probs: &[f32]) -> f32 {
    -probs.iter().zip(log_probs).map(|(&p, &l)| p * l).sum::<f32>()
}

/// Adds `scale·∂H/∂z` to `grad_logits`, where `∂H/∂z_i = −π_i·(log π_i + H)`.
pub fn add_entropy_grad(probs: &[f32], log_probs: &[f32], scale: f32, grad_logits: &mut [f32]) {
    let h = entropy(probs, log_probs);
    for ((g, &p), &l) in grad_logits.iter_mut().zip(probs).zip(log_probs) {
        *g += scale * (-p * (l + h));
    }
}

/// Adds `scale·∂log π(a)/∂z` to `grad_logits`, where `∂log π(a)/∂z_i = onehot(a)_i − π_i`.
pub fn add_log_prob_grad(probs: &[f32], action: usize, scale: f32, grad_logits: &mut [f32]) {
    for (i, (g, &p)) in grad_logits.iter_mut().zip(probs).enumerate() {
        let onehot = if i == action { 1.0 } else { 0.0 };
        *g += scale * (onehot - p);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::seeding;

    /// f(z) for the finite-difference checks, in f64.
    fn entropy_of(z: &[f64]) -> f64 {
        let m = z.iter().copied().fold(f64::MIN, f64::max);
        let s: f64 = z.iter().map(|x| (x - m).exp()).sum();
        -z.iter()
            .map(|x| {
                let lp = x - m - s.ln();
                lp.exp() * lp
            })
            .sum::<f64>()
    }

    #[test]
    fn entropy_gradient_matches_finite_differences() {
        let z = [0.3f32, -1.2, 0.8];
        let (mut p, mut lp) = ([0.0; 3], [0.0; 3]);
        policy_of(&z, &mut p, &mut lp);
        let mut g = [0.0f32; 3];
        add_entropy_grad(&p, &lp, 1.0, &mut g);
        for i in 0..3 {
            let zf: Vec<f64> = z.iter().map(|&x| f64::from(x)).collect();
            let (mut up, mut down) = (zf.clone(), zf.clone());
            up[i] += 1e-6;
            down[i] -= 1e-6;
            let numeric = (entropy_of(&up) - entropy_of(&down)) / 2e-6;
            assert!(
                (numeric - f64::from(g[i])).abs() < 1e-4,
                "{i}: {numeric} vs {}",
                g[i]
            );
        }
        assert!((f64::from(entropy(&p, &lp)) - entropy_of(&[0.3, -1.2, 0.8])).abs() < 1e-5);
    }

    #[test]
    fn log_prob_gradient_is_onehot_minus_pi() {
        let p = [0.25f32, 0.75];
        let mut g = [0.0f32; 2];
        add_log_prob_grad(&p, 1, 2.0, &mut g);
        assert_eq!(g, [-0.5, 0.5]);
    }

    #[test]
    fn shared_and_separate_nets_learn_a_value_target() {
        for shared in [false, true] {
            let mut rng = seeding::stream(1, "init");
            let optim = AcOptim {
                learning_rate: 1e-2,
                max_grad_norm: None,
            };
            let mut net = ActorCritic::new(2, &[16], Activation::Tanh, 2, shared, optim, &mut rng);
            let inputs = [1.0f32, 0.0, 0.0, 1.0];
            let targets = [2.0f32, -1.0];
            for _ in 0..500 {
                net.forward(&inputs, 2);
                let gv: Vec<f32> = (0..2).map(|j| net.value(j) - targets[j]).collect();
                net.backward_and_step(&[0.0; 4], &gv);
            }
            net.forward(&inputs, 2);
            assert!(
                (net.value(0) - 2.0).abs() < 0.05,
                "shared {shared}: {}",
                net.value(0)
            );
            assert!(
                (net.value(1) + 1.0).abs() < 0.05,
                "shared {shared}: {}",
                net.value(1)
            );
            assert!(net.is_finite());
            let saved = net.to_json();
            let mut other = ActorCritic::new(2, &[16], Activation::Tanh, 2, shared, optim, &mut rng);
            other.restore_json(&saved).unwrap();
            other.forward(&inputs, 2);
            assert_eq!(other.value(0), net.value(0));
            assert_eq!(other.logits(1), net.logits(1));
        }
    }

    #[test]
    fn sampling_follows_the_probabilities() {
        let mut rng = seeding::stream(2, "explore");
        let n = 20_000;
        let ones = (0..n).filter(|_| sample(&[0.2, 0.8], &mut rng) == 1).count();
        let share = ones as f64 / n as f64;
        assert!((share - 0.8).abs() < 0.02, "{share}");
    }
}
