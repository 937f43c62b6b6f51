//! Deep Q-learning (Mnih et al. 2015), shaped like Stable-Baselines3's `DQN`: an online
//! Q-network trained on minibatches from a replay buffer towards targets computed with a
//! separate, slowly updated target network; ε-greedy exploration with a schedule.
//!
//! The defaults start from the RL Zoo's CartPole-v1 settings (learning rate 2.3e-3, batch 64,
//! buffer 100k, 1000 warm-up steps, γ 0.99, target copied every 10 steps, 128 gradient steps
//! every 256 env steps, ε from 1 to 0.04) with a smaller 80,80 network instead of the zoo's
//! 256,256 (several times faster), ε falling over the first 5000 steps instead of the zoo's
//! 8000 (16% of 50k), and Double DQN (van Hasselt et al. 2016): the online network picks the
//! next action, the target network values it. Measured over 100 tuning seeds (1000–1099)
//! with the two-checks-in-a-row solved check: plain DQN with 64,64 solved 96, Double DQN
//! with 64,64 98, with 80,80 100 at about 1.6× the CPU time of 64,64, with 128,128 100 at
//! about 2.7×; a learning rate of 1e-3 solved only 92. BENCHMARKS.md,
//! "Defaults over seeds", has these and the fresh-seed figures.
//!
//! On images (MinAtar's boards) the Q-network is convolutional ([`super::dqn_net`]) and the
//! defaults are MinAtar's DQN baseline instead ([`MINATAR_BASELINE`], in `dqn_config.rs`).

use super::common::{ObsEncoder, argmax, clip_norm, saved_count};
pub use super::dqn_config::{DqnConfig, EpsilonSchedule, MINATAR_BASELINE, TUNED};
use super::dqn_net::{QNet, QWorkspace};
use super::kit::{configured, configured_agent, load_fresh, save_header};
use super::{Agent, AgentView, Diverged, EnvInfo, Experience, Explanation, FilterMaps, Learned, Term};
use crate::rl::env::{Obs, ObservationSpace};
use crate::rl::nn::persist::{adam_from_json, adam_to_json};
use crate::rl::nn::{Adam, Loss, Optimizer};
use crate::rl::replay::ReplayBuffer;
use crate::rl::seeding::{self, Rng};
use crate::rl::seeding::{rng_from_json, rng_to_json};
use rand::RngExt;
use serde_json::{Value, json};

/// The numbers of one sampled transition in the last gradient step, for the explanation.
#[derive(Clone, Debug, PartialEq)]
struct SampleTrace {
    action: usize,
    reward: f64,
    terminated: bool,
    q_taken: f64,
    next_value: f64,
    target: f64,
    loss: f64,
}

/// A DQN agent.
#[derive(Clone)]
pub struct DqnAgent {
    cfg: DqnConfig,
    seed: u64,
    n_actions: usize,
    observation_space: ObservationSpace,
    encoder: ObsEncoder,
    /// The largest |reward| the env can give (from its description, raised by what is seen).
    max_abs_reward: f64,

    /// `(rows, columns, channels)` when observations are images (a convolutional Q-network).
    image: Option<(usize, usize, usize)>,
    q: QNet,
    q_target: QNet,
    optimizer: Adam<f32>,
    replay: ReplayBuffer,
    explore_rng: Rng,
    replay_rng: Rng,

    // Preallocated buffers: nothing is allocated per step.
    ws_act: QWorkspace,
    ws_online: QWorkspace,
    ws_target: QWorkspace,
    ws_next_online: QWorkspace,
    indices: Vec<usize>,
    predictions: Vec<f32>,
    targets: Vec<f32>,
    loss_grad: Vec<f32>,
    obs_buf: Vec<f32>,
    next_obs_buf: Vec<f32>,

    // Counters.
    env_steps: u64,
    gradient_steps_done: u64,
    epsilon_now: f64,
    last_loss: Option<f64>,
    last_trace: Option<SampleTrace>,
    episode_loss: (f64, usize),
    episode_max_q: (f64, usize),
    last_episode_loss: Option<f64>,
    last_episode_max_q: Option<f64>,
}

impl DqnAgent {
    pub fn new(env: &EnvInfo, seed: u64) -> Self {
        Self::with_config(env, DqnConfig::for_env(env), seed)
    }

    pub fn with_config(env: &EnvInfo, cfg: DqnConfig, seed: u64) -> Self {
        let encoder = ObsEncoder::new(&env.observation_space, cfg.scale_obs);
        let init = &mut seeding::stream(seed, "init");
        let q = QNet::new(
            encoder.dim(),
            env.image,
            &cfg.hidden,
            cfg.activation,
            env.n_actions,
            init,
        );
        let q_target = q.clone();
        let optimizer = Adam::new(
            q.as_params(),
            cfg.learning_rate as f32,
            clip_norm(cfg.max_grad_norm),
        );
        let batch = cfg.batch_size;
        Self {
            ws_act: q.workspace(1),
            ws_online: q.workspace(batch),
            ws_target: q.workspace(batch),
            ws_next_online: q.workspace(batch),
            indices: vec![0; batch],
            predictions: vec![0.0; batch],
            targets: vec![0.0; batch],
            loss_grad: vec![0.0; batch],
            obs_buf: vec![0.0; encoder.dim()],
            next_obs_buf: vec![0.0; encoder.dim()],
            replay: ReplayBuffer::new(cfg.buffer_size, encoder.dim()),
            explore_rng: seeding::stream(seed, "explore"),
            replay_rng: seeding::stream(seed, "replay"),
            image: env.image,
            q,
            q_target,
            optimizer,
            n_actions: env.n_actions,
            observation_space: env.observation_space.clone(),
            encoder,
            max_abs_reward: env.max_abs_reward.unwrap_or(1.0).max(1e-9),
            seed,
            env_steps: 0,
            gradient_steps_done: 0,
            epsilon_now: cfg.epsilon,
            last_loss: None,
            last_trace: None,
            episode_loss: (0.0, 0),
            episode_max_q: (0.0, 0),
            last_episode_loss: None,
            last_episode_max_q: None,
            cfg,
        }
    }

    pub fn config(&self) -> &DqnConfig {
        &self.cfg
    }

    /// The online Q-network.
    pub fn network(&self) -> &QNet {
        &self.q
    }

    /// What convolution filter `filter` responds to on `obs`: its activation (after ReLU)
    /// at every position of the board, `out_rows × out_cols` row-major (8×8 on MinAtar's
    /// 10×10). `None` for an MLP or a filter that does not exist.
    pub fn filter_activation(&mut self, obs: &Obs, filter: usize) -> Option<Vec<f32>> {
        Some(Agent::filter_maps(self, obs)?.map(filter)?.to_vec())
    }

    /// The current exploration rate.
    pub fn epsilon(&self) -> f64 {
        self.epsilon_now
    }

    pub fn gradient_steps_done(&self) -> u64 {
        self.gradient_steps_done
    }

    /// One gradient step on a minibatch sampled from the replay buffer (what `observe` runs
    /// `gradient_steps` times every `train_freq` steps); returns its loss. Errors when the
    /// buffer is empty or training diverges.
    pub fn gradient_step(&mut self) -> Result<f64, Diverged> {
        if self.replay.is_empty() {
            return Err(self.diverged("nothing to learn from yet: the replay buffer is empty".to_string()));
        }
        self.train_step()
    }

    /// ε after `steps` env steps under the current schedule.
    fn epsilon_at(&self, steps: u64) -> f64 {
        let c = &self.cfg;
        match c.epsilon_schedule {
            EpsilonSchedule::Linear => {
                let progress = (steps as f64 / c.exploration_steps as f64).min(1.0);
                c.epsilon + progress * (c.epsilon_min - c.epsilon)
            }
            EpsilonSchedule::Exponential => {
                (c.epsilon * c.epsilon_decay.powf(steps as f64)).max(c.epsilon_min)
            }
        }
    }

    /// The Q-values of one observation, into `ws_act`.
    fn q_values_into_ws(&mut self, obs: &Obs) {
        let input = self.ws_act.input_mut();
        self.encoder.encode(obs, input.as_mut_slice());
        self.q.forward(&mut self.ws_act);
    }

    fn q_values(&mut self, obs: &Obs) -> Vec<f64> {
        self.q_values_into_ws(obs);
        self.ws_act.output().iter().map(|&q| f64::from(q)).collect()
    }

    fn resize_batch(&mut self) {
        let batch = self.cfg.batch_size;
        if self.ws_online.batch() != batch {
            self.ws_online = self.q.workspace(batch);
            self.ws_target = self.q.workspace(batch);
            self.ws_next_online = self.q.workspace(batch);
            self.indices = vec![0; batch];
            self.predictions = vec![0.0; batch];
            self.targets = vec![0.0; batch];
            self.loss_grad = vec![0.0; batch];
        }
    }

    fn diverged(&self, what: String) -> Diverged {
        Diverged {
            step: self.env_steps,
            what,
            advice: "learning_rate".to_string(),
        }
    }

    /// One gradient step on a minibatch, as SB3's `DQN.train()`. Returns the loss.
    fn train_step(&mut self) -> Result<f64, Diverged> {
        self.resize_batch();
        let batch = self.cfg.batch_size;
        let gamma = self.cfg.gamma as f32;
        self.replay
            .sample_indices(&mut self.replay_rng, &mut self.indices);
        for (j, &i) in self.indices.iter().enumerate() {
            let t = self.replay.get(i);
            self.ws_online.input_mut().column_mut(j).copy_from_slice(t.obs);
            self.ws_target
                .input_mut()
                .column_mut(j)
                .copy_from_slice(t.next_obs);
        }

        // 1. Compute the target: y = r if s′ is terminal, else r + γ·max_a′ Q_target(s′, a′).
        //    (A time-limit truncation is not terminal: its target still bootstraps.)
        self.q_target.forward(&mut self.ws_target);
        if self.cfg.double_dqn {
            // Double DQN: the online network chooses a′, the target network values it.
            self.ws_next_online.input_mut().copy_from(self.ws_target.input());
            self.q.forward(&mut self.ws_next_online);
        }
        let mut first_next_value = 0.0;
        for (j, &i) in self.indices.iter().enumerate() {
            let t = self.replay.get(i);
            let next_q = self.ws_target.output().column(j);
            let next_value = if self.cfg.double_dqn {
                let online = self.ws_next_online.output().column(j);
                next_q[argmax(online.as_slice(), None)]
            } else {
                next_q.max()
            };
            self.targets[j] = if t.terminated {
                t.reward
            } else {
                t.reward + gamma * next_value
            };
            if j == 0 {
                first_next_value = f64::from(next_value);
            }
        }

        // 2. Current estimate: Q(s, a) of the action that was taken.
        self.q.forward(&mut self.ws_online);
        for (j, &i) in self.indices.iter().enumerate() {
            self.predictions[j] = self.ws_online.output()[(self.replay.get(i).action, j)];
        }

        // 3. The loss between Q(s, a) and y; only the taken action's output gets a gradient.
        let loss = self
            .cfg
            .loss
            .mean_with_grad(&self.predictions, &self.targets, &mut self.loss_grad);
        let grad_output = self.ws_online.grad_output_mut();
        grad_output.fill(0.0);
        for (j, &i) in self.indices.iter().enumerate() {
            grad_output[(self.replay.get(i).action, j)] = self.loss_grad[j];
        }
        self.check_divergence(loss)?;

        // Keep the first sample's numbers for the update microscope.
        let t = self.replay.get(self.indices[0]);
        let q_taken = f64::from(self.predictions[0]);
        let target = f64::from(self.targets[0]);
        self.last_trace = Some(SampleTrace {
            action: t.action,
            reward: f64::from(t.reward),
            terminated: t.terminated,
            q_taken,
            next_value: first_next_value,
            target,
            loss: f64::from(self.cfg.loss.value(self.predictions[0] - self.targets[0])),
        });

        // 4. Optimise: backpropagate and take one Adam step (gradient norm clipped).
        self.q.backward(&mut self.ws_online);
        self.optimizer.step(self.q.params_mut());
        self.gradient_steps_done += 1;
        if self.gradient_steps_done.is_multiple_of(64) && !self.q.is_finite() {
            return Err(self.diverged("a network weight is no longer a finite number".to_string()));
        }
        debug_assert_eq!(self.predictions.len(), batch);
        Ok(f64::from(loss))
    }

    fn check_divergence(&self, loss: f32) -> Result<(), Diverged> {
        if loss.is_nan() {
            return Err(self.diverged("loss is NaN".to_string()));
        }
        if loss.is_infinite() {
            return Err(self.diverged("loss is infinite".to_string()));
        }
        let bound = 100.0 * self.max_abs_reward / (1.0 - self.cfg.gamma).max(1e-4);
        let max_q = self
            .ws_online
            .output()
            .iter()
            .chain(self.ws_target.output().iter())
            .fold(0.0f32, |m, &q| {
                if q.is_finite() {
                    m.max(q.abs())
                } else {
                    f32::INFINITY
                }
            });
        if f64::from(max_q) > bound {
            return Err(self.diverged(format!(
                "|Q| reached {max_q:.3e}, beyond 100·max|r|/(1−γ) = {bound:.3e}"
            )));
        }
        Ok(())
    }

    fn update_target(&mut self) {
        self.q_target.blend_params_from(&self.q, self.cfg.tau as f32);
    }

    /// Puts a live change into effect where a copy of the value is held.
    fn apply_live_params(&mut self) {
        self.optimizer.set_learning_rate(self.cfg.learning_rate as f32);
        self.optimizer.max_grad_norm = clip_norm(self.cfg.max_grad_norm);
        self.epsilon_now = self.epsilon_at(self.env_steps);
    }

    /// What the agent knows of its environment, to rebuild itself.
    fn env_info(&self) -> EnvInfo {
        EnvInfo::spaces(&self.observation_space, self.n_actions, Some(self.max_abs_reward))
            .with_image(self.image)
    }

    /// Restores an agent saved by [`Agent::save`], so that it acts and evaluates exactly as
    /// the saved one did. The replay buffer is not saved: a loaded agent that goes on
    /// training refills it first (for `learning_starts` steps) before its next update.
    pub fn load(json: &Value, env: &EnvInfo) -> Result<Self, String> {
        let mut agent: Self = load_fresh(json, env)?;
        agent.q = QNet::from_json(&json["q"], &agent.q, "network")?;
        // A shipped player (`save_player`) holds neither: it starts them afresh.
        agent.q_target = if json["q_target"].is_null() {
            agent.q.clone()
        } else {
            QNet::from_json(&json["q_target"], &agent.q, "target network")?
        };
        if !json["optimizer"].is_null() {
            adam_from_json(&mut agent.optimizer, &json["optimizer"])?;
        }
        agent.explore_rng = rng_from_json(&json["rng"]["explore"])?;
        agent.replay_rng = rng_from_json(&json["rng"]["replay"])?;
        // Files before the buffer was saved continue with an empty one (and so not exactly).
        if !json["replay"].is_null() {
            let replay = ReplayBuffer::from_json(&json["replay"])?;
            if replay.capacity() != agent.cfg.buffer_size || replay.obs_dim() != agent.encoder.dim() {
                return Err(format!(
                    "`replay` holds {} slots of {} numbers, but `buffer_size` is {} and the environment's observations need {}",
                    replay.capacity(),
                    replay.obs_dim(),
                    agent.cfg.buffer_size,
                    agent.encoder.dim()
                ));
            }
            agent.replay = replay;
        }
        let counters = &json["counters"];
        agent.env_steps = saved_count(counters, "env_steps")?;
        agent.gradient_steps_done = saved_count(counters, "gradient_steps")?;
        agent.max_abs_reward = counters["max_abs_reward"]
            .as_f64()
            .unwrap_or(agent.max_abs_reward);
        agent.last_loss = counters["last_loss"].as_f64();
        agent.epsilon_now = agent.epsilon_at(agent.env_steps);
        Ok(agent)
    }
}

configured!(DqnAgent, DqnConfig, "dqn");

impl Agent for DqnAgent {
    configured_agent!();

    fn default_budget(&self) -> Option<super::TrainingBudget> {
        Some(super::TrainingBudget::Steps(50_000))
    }

    fn solved_check_every(&self) -> Option<u64> {
        Some(1000)
    }

    fn act(&mut self, obs: &Obs) -> usize {
        // Q-values are computed on every step (also when exploring) for the mean max-Q chart.
        self.q_values_into_ws(obs);
        let q = self.ws_act.output().as_slice();
        let max_q = q.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        self.episode_max_q.0 += f64::from(max_q);
        self.episode_max_q.1 += 1;
        if self.explore_rng.random::<f64>() < self.epsilon_now {
            self.explore_rng.random_range(0..self.n_actions)
        } else {
            argmax(q, None)
        }
    }

    fn greedy_action(&mut self, obs: &Obs, rng: &mut Rng) -> usize {
        self.q_values_into_ws(obs);
        argmax(self.ws_act.output().as_slice(), Some(rng))
    }

    fn observe(&mut self, e: &Experience) -> Result<Learned, Diverged> {
        self.encoder.encode(&e.obs, &mut self.obs_buf);
        self.encoder.encode(&e.next_obs, &mut self.next_obs_buf);
        self.replay.push(
            &self.obs_buf,
            e.action,
            e.reward as f32,
            &self.next_obs_buf,
            e.terminated,
        );
        self.max_abs_reward = self.max_abs_reward.max(e.reward.abs());
        self.env_steps += 1;
        self.epsilon_now = self.epsilon_at(self.env_steps);

        if self.env_steps.is_multiple_of(self.cfg.target_update) {
            self.update_target();
        }
        // Counted like SB3: training needs more than `learning_starts` transitions collected.
        // (A loaded agent, whose buffer starts empty, collects afresh first.)
        let collected = self.replay.len() as u64;
        let starts = self.cfg.learning_starts;
        let warm =
            self.env_steps > starts && (collected > starts || self.replay.len() == self.replay.capacity());
        if !warm || !self.env_steps.is_multiple_of(self.cfg.train_freq) {
            return Ok(Learned::default());
        }
        let mut loss_sum = 0.0;
        for _ in 0..self.cfg.gradient_steps {
            loss_sum += self.train_step()?;
        }
        let loss = loss_sum / self.cfg.gradient_steps as f64;
        self.last_loss = Some(loss);
        self.episode_loss.0 += loss;
        self.episode_loss.1 += 1;
        let td_error = self.last_trace.as_ref().map(|t| t.target - t.q_taken);
        Ok(Learned {
            td_error,
            loss: Some(loss),
        })
    }

    fn end_episode(&mut self) {
        let mean = |(sum, n): (f64, usize)| (n > 0).then(|| sum / n as f64);
        self.last_episode_loss = mean(self.episode_loss).or(self.last_loss);
        self.last_episode_max_q = mean(self.episode_max_q);
        self.episode_loss = (0.0, 0);
        self.episode_max_q = (0.0, 0);
    }

    fn inspect(&mut self, obs: &Obs) -> AgentView {
        let q = self.q_values(obs);
        let q32: Vec<f32> = q.iter().map(|&x| x as f32).collect();
        let best = argmax(&q32, None);
        let n = self.n_actions as f64;
        let eps = self.epsilon_now;
        let probabilities = (0..self.n_actions)
            .map(|a| eps / n + if a == best { 1.0 - eps } else { 0.0 })
            .collect();
        let mut scalars = vec![("epsilon", eps)];
        if let Some(loss) = self.last_loss {
            scalars.push(("loss", loss));
        }
        scalars.push(("gradient_steps", self.gradient_steps_done as f64));
        scalars.push(("replay_size", self.replay.len() as f64));
        AgentView {
            q_values: Some(q),
            probabilities: Some(probabilities),
            q_table: None,
            scalars,
            state_values: None,
        }
    }

    fn filter_maps(&mut self, obs: &Obs) -> Option<FilterMaps> {
        self.q.conv()?;
        self.q_values_into_ws(obs);
        self.q.filter_maps(&self.ws_act)
    }

    fn explain_last_update(&self) -> Option<Explanation> {
        let t = self.last_trace.as_ref()?;
        let gamma = self.cfg.gamma;
        let loss_name = match self.cfg.loss {
            Loss::Huber => "Huber",
            Loss::Mse => "MSE",
        };
        let td = t.target - t.q_taken;
        let term = Term::new;
        let mut notes = vec![format!(
            "only the taken action's output Q(s,{}) is trained; the other outputs get no gradient",
            t.action
        )];
        // The next state's value in the target: Double DQN lets the online network pick a′.
        let (next, next_meaning) = if self.cfg.double_dqn {
            (
                "Q_target(s′, argmax_a′ Q(s′,a′))",
                "target network's value of the online network's best next action",
            )
        } else {
            (
                "max_a′ Q_target(s′,a′)",
                "target network's value of the next state",
            )
        };
        let (formula, substituted) = if t.terminated {
            notes.push("terminal: no bootstrap, the target is the reward alone".to_string());
            (
                format!("y = r;  loss = {loss_name}(Q(s,a) − y)"),
                format!(
                    "y = {:.4};  loss = {loss_name}({:.4} − {:.4}) = {:.4}",
                    t.reward, t.q_taken, t.target, t.loss
                ),
            )
        } else {
            (
                format!("y = r + γ·{next};  loss = {loss_name}(Q(s,a) − y)"),
                format!(
                    "y = {:.4} + {gamma}·{:.4} = {:.4};  loss = {loss_name}({:.4} − {:.4}) = {:.4}",
                    t.reward, t.next_value, t.target, t.q_taken, t.target, t.loss
                ),
            )
        };
        notes.push(format!(
            "one of {} sampled transitions; the step used their mean loss",
            self.cfg.batch_size
        ));
        Some(Explanation {
            formula,
            terms: vec![
                term("r", "reward", t.reward),
                term("γ", "discount factor", gamma),
                term(next, next_meaning, t.next_value),
                term("y", "target", t.target),
                term("Q(s,a)", "online network's value of the taken action", t.q_taken),
                term("δ", "TD error y − Q(s,a)", td),
                term("loss", "this transition's loss", t.loss),
            ],
            substituted,
            notes,
            // A network reads and writes no table cells.
            ..Explanation::default()
        })
    }

    fn episode_report(&self) -> Vec<(&'static str, f64)> {
        let mut report = vec![("epsilon", self.epsilon_now)];
        if let Some(loss) = self.last_episode_loss {
            report.push(("loss", loss));
        }
        if let Some(q) = self.last_episode_max_q {
            report.push(("mean_max_q", q));
        }
        report
    }

    fn save(&self) -> Value {
        let mut json = save_header(self);
        json["seed"] = json!(self.seed);
        json["q"] = self.q.to_json();
        json["q_target"] = self.q_target.to_json();
        json["optimizer"] = adam_to_json(&self.optimizer);
        // A board's replay (100k transitions of 2 × 400 numbers) would make a file of
        // gigabytes: an image agent saves without it and refills it when it goes on training.
        if self.image.is_none() {
            json["replay"] = self.replay.to_json();
        }
        json["rng"] = json!({
            "explore": rng_to_json(&self.explore_rng),
            "replay": rng_to_json(&self.replay_rng),
        });
        json["counters"] = json!({
            "env_steps": self.env_steps,
            "gradient_steps": self.gradient_steps_done,
            "max_abs_reward": self.max_abs_reward,
            "last_loss": self.last_loss,
        });
        json
    }
}
