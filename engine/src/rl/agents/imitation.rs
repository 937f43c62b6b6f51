//! The supervised-learning baseline of the course notes: play random games, keep the ones
//! that went well, and train a classifier to map a state to the action the lucky random
//! player took there. Then act greedily with the classifier.
//!
//! It learns inside the session, so the charts show both phases: the first `games`
//! training episodes are played with uniformly random actions (the data), and at the end of
//! the last of them the classifier — an MLP with a softmax output — is trained with
//! cross-entropy for `epochs` passes over the kept (state, action) pairs, in shuffled
//! minibatches. Every later episode is played greedily by the classifier, which no longer
//! learns. It imitates players that were only lucky, so it stops well short of the
//! solved line: there is no reward signal past the threshold to climb.

use super::common::{ObsEncoder, argmax, layer_sizes, restore_fields, saved_field, saved_mlp};
use super::kit::{configured, configured_agent, load_fresh, save_header};
use super::{Agent, AgentView, Diverged, EnvInfo, Experience, Explanation, Learned, Term, TrainingBudget};
use crate::rl::env::{Obs, ObservationSpace};
use crate::rl::nn::actor_critic::{add_log_prob_grad, policy_of};
use crate::rl::nn::persist::{adam_from_json, adam_to_json, mlp_to_json};
use crate::rl::nn::{Activation, Adam, Mlp, Optimizer, Workspace};
use crate::rl::params::{ParamKind, float, hidden_sizes, hyperparams, int, log_float};
use crate::rl::seeding::{self, Rng};
use crate::rl::seeding::{rng_from_json, rng_to_json};
use rand::RngExt;
use serde_json::{Value, json};
use std::collections::BTreeMap;

hyperparams! {
    /// The baseline's hyperparameters.
    pub struct ImitationConfig;
    defaults: fn for_env(env);
    specs: d;
    games: usize = 10_000, int(1, 10_000_000), false,
        "random games played to collect data (the first training episodes)";
    score_threshold: f64 = 50.0, float(-1e9, 1e9), true,
        "keep a random game's (state, action) pairs only if its return reaches this";
    epochs: usize = 5, int(1, 1000), true, "passes of the classifier over the kept pairs";
    hidden: Vec<usize> = vec![128, 128], hidden_sizes(), false, "hidden layer sizes of the classifier, e.g. 128,128";
    activation: Activation = Activation::Relu, ParamKind::Choice(Activation::NAMES), false,
        "non-linearity of the hidden layers";
    learning_rate: f64 = 1e-3, log_float(1e-6, 1.0), true, "Adam's step size for the classifier";
    batch_size: usize = 64, int(1, 65_536), true, "minibatch size of the classifier's training";
    play_episodes: usize = 100, int(0, 10_000_000), true,
        "greedy episodes `rltutor run` plays after training when given no --episodes/--steps";
}

/// What the training of the classifier did.
#[derive(Clone, Debug, PartialEq)]
struct TrainReport {
    games: usize,
    kept_games: usize,
    samples: usize,
    kept_mean_return: f64,
    first_epoch_loss: f64,
    last_epoch_loss: f64,
    train_accuracy: f64,
}

#[derive(Clone)]
pub struct ImitationAgent {
    cfg: ImitationConfig,
    seed: u64,
    n_actions: usize,
    observation_space: ObservationSpace,
    encoder: ObsEncoder,
    net: Mlp<f32>,
    optimizer: Adam<f32>,
    explore_rng: Rng,
    shuffle_rng: Rng,
    ws_act: Workspace<f32>,
    ws_train: BTreeMap<usize, Workspace<f32>>,
    probs: Vec<f32>,
    log_probs: Vec<f32>,

    // Data collection.
    episode_obs: Vec<f32>,
    episode_actions: Vec<usize>,
    episode_return: f64,
    games_played: usize,
    kept_obs: Vec<f32>,
    kept_actions: Vec<usize>,
    kept_games: usize,
    kept_return_sum: f64,

    trained: Option<TrainReport>,
}

impl ImitationAgent {
    pub fn new(env: &EnvInfo, seed: u64) -> Self {
        Self::with_config(env, ImitationConfig::for_env(env), seed)
    }

    pub fn with_config(env: &EnvInfo, cfg: ImitationConfig, seed: u64) -> Self {
        let encoder = ObsEncoder::new(&env.observation_space, false);
        let sizes = layer_sizes(encoder.dim(), &cfg.hidden, env.n_actions);
        let net = Mlp::new(&sizes, cfg.activation, &mut seeding::stream(seed, "init"));
        Self {
            seed,
            n_actions: env.n_actions,
            observation_space: env.observation_space.clone(),
            optimizer: Adam::new(&net, cfg.learning_rate as f32, None),
            ws_act: net.workspace(1),
            ws_train: BTreeMap::new(),
            net,
            explore_rng: seeding::stream(seed, "explore"),
            shuffle_rng: seeding::stream(seed, "minibatch"),
            probs: vec![0.0; env.n_actions],
            log_probs: vec![0.0; env.n_actions],
            episode_obs: Vec::new(),
            episode_actions: Vec::new(),
            episode_return: 0.0,
            games_played: 0,
            kept_obs: Vec::new(),
            kept_actions: Vec::new(),
            kept_games: 0,
            kept_return_sum: 0.0,
            trained: None,
            encoder,
            cfg,
        }
    }

    pub fn config(&self) -> &ImitationConfig {
        &self.cfg
    }

    /// Whether the classifier has been trained (the data phase is over).
    pub fn is_trained(&self) -> bool {
        self.trained.is_some()
    }

    /// Games kept so far (or used for training).
    pub fn kept_games(&self) -> usize {
        self.kept_games
    }

    fn classify(&mut self, obs: &Obs) {
        self.encoder.encode(obs, self.ws_act.input_mut().as_mut_slice());
        self.net.forward(&mut self.ws_act);
        policy_of(
            self.ws_act.output().as_slice(),
            &mut self.probs,
            &mut self.log_probs,
        );
    }

    /// Cross-entropy training on the kept pairs; returns the last epoch's mean loss.
    fn train_classifier(&mut self) -> Result<f64, Diverged> {
        let n = self.kept_actions.len();
        let dim = self.encoder.dim();
        let a_n = self.n_actions;
        let mut report = TrainReport {
            games: self.games_played,
            kept_games: self.kept_games,
            samples: n,
            kept_mean_return: if self.kept_games > 0 {
                self.kept_return_sum / self.kept_games as f64
            } else {
                0.0
            },
            first_epoch_loss: 0.0,
            last_epoch_loss: 0.0,
            train_accuracy: 0.0,
        };
        if n == 0 {
            // No game reached the threshold: nothing to imitate; the classifier stays as
            // initialised (the explanation says so).
            self.trained = Some(report);
            return Ok(0.0);
        }
        let batch_size = self.cfg.batch_size.min(n);
        let mut order: Vec<usize> = (0..n).collect();
        let mut grads = vec![0.0f32; a_n];
        for epoch in 0..self.cfg.epochs {
            for i in (1..n).rev() {
                let j = self.shuffle_rng.random_range(0..=i);
                order.swap(i, j);
            }
            let (mut loss_sum, mut correct) = (0.0, 0usize);
            for chunk in order.chunks(batch_size) {
                let b = chunk.len();
                let net = &self.net;
                let ws = self.ws_train.entry(b).or_insert_with(|| net.workspace(b));
                {
                    let input = ws.input_mut().as_mut_slice();
                    for (j, &i) in chunk.iter().enumerate() {
                        input[j * dim..(j + 1) * dim].copy_from_slice(&self.kept_obs[i * dim..(i + 1) * dim]);
                    }
                }
                self.net.forward(ws);
                ws.grad_output.fill(0.0);
                for (j, &i) in chunk.iter().enumerate() {
                    let a = self.kept_actions[i];
                    let logits = &ws.output().as_slice()[j * a_n..(j + 1) * a_n];
                    policy_of(logits, &mut self.probs, &mut self.log_probs);
                    loss_sum -= f64::from(self.log_probs[a]);
                    correct += usize::from(argmax(&self.probs, None) == a);
                    // L = −log p(a|s): ∂L/∂z = p − onehot(a), averaged over the minibatch.
                    grads.fill(0.0);
                    add_log_prob_grad(&self.probs, a, -1.0 / b as f32, &mut grads);
                    ws.grad_output.as_mut_slice()[j * a_n..(j + 1) * a_n].copy_from_slice(&grads);
                }
                self.net.backward(ws);
                self.optimizer.step(&mut self.net);
            }
            let mean_loss = loss_sum / n as f64;
            if !mean_loss.is_finite() || !self.net.is_finite() {
                return Err(Diverged {
                    step: self.games_played as u64,
                    what: "the classifier's loss is no longer a finite number".to_string(),
                    advice: "learning_rate".to_string(),
                });
            }
            if epoch == 0 {
                report.first_epoch_loss = mean_loss;
            }
            report.last_epoch_loss = mean_loss;
            report.train_accuracy = correct as f64 / n as f64;
        }
        let loss = report.last_epoch_loss;
        self.trained = Some(report);
        // The data has served; drop it.
        self.kept_obs = Vec::new();
        self.kept_actions = Vec::new();
        Ok(loss)
    }

    /// Puts a live change into effect where a copy of the value is held.
    fn apply_live_params(&mut self) {
        self.optimizer.set_learning_rate(self.cfg.learning_rate as f32);
    }

    /// What the agent knows of its environment, to rebuild itself.
    fn env_info(&self) -> EnvInfo {
        EnvInfo::spaces(&self.observation_space, self.n_actions, None)
    }

    pub fn load(json: &Value, env: &EnvInfo) -> Result<Self, String> {
        let mut agent: Self = load_fresh(json, env)?;
        agent.net = saved_mlp(&json["network"], &agent.net, "classifier")?;
        adam_from_json(&mut agent.optimizer, &json["optimizer"])?;
        agent.explore_rng = rng_from_json(&json["rng"]["explore"])?;
        agent.shuffle_rng = rng_from_json(&json["rng"]["minibatch"])?;
        let d = &json["data"];
        restore_fields!(agent from d, "data":
            episode_obs, episode_actions, episode_return, games_played,
            kept_obs, kept_actions, kept_games, kept_return_sum,
        );
        let dim = agent.encoder.dim();
        if agent.kept_obs.len() != agent.kept_actions.len() * dim
            || agent.episode_obs.len() != agent.episode_actions.len() * dim
            || agent
                .kept_actions
                .iter()
                .chain(&agent.episode_actions)
                .any(|&a| a >= agent.n_actions)
        {
            return Err("the saved data's observations and actions do not fit together".to_string());
        }
        let t = &json["trained"];
        if !t.is_null() {
            agent.trained = Some(TrainReport {
                games: saved_field(t, "data", "games")?,
                kept_games: saved_field(t, "data", "kept_games")?,
                samples: saved_field(t, "data", "samples")?,
                kept_mean_return: saved_field(t, "data", "kept_mean_return")?,
                first_epoch_loss: saved_field(t, "data", "first_epoch_loss")?,
                last_epoch_loss: saved_field(t, "data", "last_epoch_loss")?,
                train_accuracy: saved_field(t, "data", "train_accuracy")?,
            });
        }
        Ok(agent)
    }
}

configured!(ImitationAgent, ImitationConfig, "imitation");

impl Agent for ImitationAgent {
    configured_agent!();

    fn act(&mut self, obs: &Obs) -> usize {
        if self.trained.is_none() {
            return self.explore_rng.random_range(0..self.n_actions);
        }
        self.classify(obs);
        argmax(&self.probs, None)
    }

    fn greedy_action(&mut self, obs: &Obs, rng: &mut Rng) -> usize {
        self.classify(obs);
        argmax(&self.probs, Some(rng))
    }

    fn observe(&mut self, e: &Experience) -> Result<Learned, Diverged> {
        if self.trained.is_some() {
            return Ok(Learned::default());
        }
        let dim = self.encoder.dim();
        let start = self.episode_obs.len();
        self.episode_obs.resize(start + dim, 0.0);
        self.encoder.encode(&e.obs, &mut self.episode_obs[start..]);
        self.episode_actions.push(e.action);
        self.episode_return += e.reward;
        if !e.done() {
            return Ok(Learned::default());
        }
        self.games_played += 1;
        if self.episode_return >= self.cfg.score_threshold {
            self.kept_obs.extend_from_slice(&self.episode_obs);
            self.kept_actions.extend_from_slice(&self.episode_actions);
            self.kept_games += 1;
            self.kept_return_sum += self.episode_return;
        }
        self.episode_obs.clear();
        self.episode_actions.clear();
        self.episode_return = 0.0;
        if self.games_played < self.cfg.games {
            return Ok(Learned::default());
        }
        let loss = self.train_classifier()?;
        Ok(Learned {
            td_error: None,
            loss: Some(loss),
        })
    }

    fn inspect(&mut self, obs: &Obs) -> AgentView {
        self.classify(obs);
        AgentView {
            q_values: None,
            probabilities: Some(self.probs.iter().map(|&p| f64::from(p)).collect()),
            q_table: None,
            scalars: vec![
                ("games_played", self.games_played as f64),
                ("kept_games", self.kept_games as f64),
                ("trained", if self.trained.is_some() { 1.0 } else { 0.0 }),
            ],
            state_values: None,
        }
    }

    fn explain_last_update(&self) -> Option<Explanation> {
        let t = self.trained.as_ref()?;
        let term = Term::new;
        let mut notes = vec![
            format!(
                "{} of {} random games reached a return of {} and were kept",
                t.kept_games, t.games, self.cfg.score_threshold
            ),
            "the label is the action the random player took: the classifier copies luck, not skill"
                .to_string(),
        ];
        if t.samples == 0 {
            notes.push(
                "no game reached the threshold: nothing was learned; lower score_threshold".to_string(),
            );
        }
        Some(Explanation {
            formula: "L = −mean over kept (s, a) of log p_θ(a|s)   (cross-entropy)".to_string(),
            substituted: format!(
                "{} pairs, {} epochs: L {:.4} → {:.4}, training accuracy {:.1}%",
                t.samples,
                self.cfg.epochs,
                t.first_epoch_loss,
                t.last_epoch_loss,
                100.0 * t.train_accuracy
            ),
            terms: vec![
                term("games", "random games played", t.games as f64),
                term(
                    "kept",
                    "games whose return reached score_threshold",
                    t.kept_games as f64,
                ),
                term(
                    "mean kept return",
                    "the average return of the kept games",
                    t.kept_mean_return,
                ),
                term("pairs", "(state, action) training pairs", t.samples as f64),
                term(
                    "L_first",
                    "mean cross-entropy in the first epoch",
                    t.first_epoch_loss,
                ),
                term(
                    "L_last",
                    "mean cross-entropy in the last epoch",
                    t.last_epoch_loss,
                ),
                term(
                    "accuracy",
                    "share of training pairs the classifier gets right",
                    t.train_accuracy,
                ),
            ],
            notes,
            // A network reads and writes no table cells.
            ..Explanation::default()
        })
    }

    fn default_budget(&self) -> Option<TrainingBudget> {
        Some(TrainingBudget::Episodes(self.cfg.games + self.cfg.play_episodes))
    }

    fn episode_report(&self) -> Vec<(&'static str, f64)> {
        let mut report = vec![("kept_games", self.kept_games as f64)];
        if let Some(t) = &self.trained {
            report.push(("loss", t.last_epoch_loss));
            report.push(("train_accuracy", t.train_accuracy));
        }
        report
    }

    fn save(&self) -> Value {
        let mut json = save_header(self);
        json["seed"] = json!(self.seed);
        json["network"] = mlp_to_json(&self.net);
        json["optimizer"] = adam_to_json(&self.optimizer);
        json["rng"] =
            json!({"explore": rng_to_json(&self.explore_rng), "minibatch": rng_to_json(&self.shuffle_rng)});
        json["data"] = json!({
                "episode_obs": self.episode_obs,
                "episode_actions": self.episode_actions,
                "episode_return": self.episode_return,
                "games_played": self.games_played,
                "kept_obs": self.kept_obs,
                "kept_actions": self.kept_actions,
                "kept_games": self.kept_games,
                "kept_return_sum": self.kept_return_sum,
        });
        json["trained"] = json!(self.trained.as_ref().map(|t| json!({
                "games": t.games,
                "kept_games": t.kept_games,
                "samples": t.samples,
                "kept_mean_return": t.kept_mean_return,
                "first_epoch_loss": t.first_epoch_loss,
                "last_epoch_loss": t.last_epoch_loss,
                "train_accuracy": t.train_accuracy,
        })));
        json
    }
}
