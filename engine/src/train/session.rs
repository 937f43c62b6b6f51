//! A training session: an environment, an agent and the run's seed, stepped
//! deterministically, with per-episode metrics and greedy evaluation on seeds of its own.
//! The tutor's worker thread, the script mode and `rltutor run` all drive this one type.

use super::config::SessionConfig;
use super::evaluate::evaluate;
use super::metrics::{self, EpisodeRecord, EvalResult, Metrics};
use super::solved::{self, CheckResult, SolvedCheck};
use super::{ground_truth, history};
use crate::rl::agents::{
    self, Agent, Diverged, EnvInfo, Experience, MakeAgentError, ParamEffect, TrainingBudget,
};
use crate::rl::env::{Env, EnvError, Obs, Step};
use crate::rl::envs;
use crate::rl::params::{ParamError, ParamSpec, ParamValue};
use crate::rl::seeding;

/// Episodes to train an agent that names no default budget of its own.
pub const DEFAULT_EPISODES: usize = 500;

/// Why a session could not be made or changed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SessionError {
    #[error(transparent)]
    Env(#[from] EnvError),
    #[error(transparent)]
    Agent(#[from] MakeAgentError),
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A built-in player that does not exist or does not fit the environment.
    #[error("{0}")]
    Player(String),
}

/// What one call to [`Session::step`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepEvent {
    pub experience: Experience,
    pub td_error: Option<f64>,
    pub loss: Option<f64>,
    /// Set when this step ended an episode: its record.
    pub episode_end: Option<(f64, usize)>,
    /// The solved check that ran after this step's episode ended, if one was due.
    pub check: Option<CheckResult>,
}

/// A session in progress. The `pub(super)` fields are read by the files that extend it
/// from beside it: a save file's run state (`resume.rs`) and replaying a history
/// (`replay.rs`).
pub struct Session {
    config: SessionConfig,
    pub(super) env: Box<dyn Env>,
    agent: Box<dyn Agent>,
    pub(super) obs: Obs,
    episode_return: f64,
    pub(super) episode_length: usize,
    episode_td_sum: f64,
    episode_td_count: usize,
    episode_loss_sum: f64,
    episode_loss_count: usize,
    metrics: Metrics,
    diverged: Option<Diverged>,
    last_step: Option<Step>,
    solved: SolvedCheck,
    /// Q* and the error series, when asked for ([`Session::track_ground_truth`]).
    truth: Option<ground_truth::GroundTruth>,
    /// The config the agent was made with, and the live edits since ([`history`]).
    pub(super) started: SessionConfig,
    pub(super) edits: Vec<history::Edit>,
}

/// The built-in player `name` (an agent of kind `kind`) for `env`, with `settings` applied.
pub fn load_player(
    name: &str,
    kind: &str,
    env: &EnvInfo,
    settings: &[(String, String)],
) -> Result<Box<dyn Agent>, SessionError> {
    let player = agents::players::find(name).ok_or_else(|| {
        SessionError::Player(format!(
            "no built-in player `{name}`; players: {}",
            agents::players::names()
        ))
    })?;
    if player.kind != kind {
        return Err(SessionError::Player(format!(
            "`{name}` is a `{}` agent, not a `{kind}` one",
            player.kind
        )));
    }
    let mut agent = player.load(env).map_err(SessionError::Player)?;
    for (k, v) in settings {
        agent.set_param(k, v)?;
    }
    Ok(agent)
}

impl Session {
    /// `config.settings` may hold the session's own [`solved::STOP_WHEN_SOLVED`]; the
    /// rest go to the agent.
    pub fn new(config: SessionConfig) -> Result<Self, SessionError> {
        let env = envs::make(&config.env_id, &config.env_args)?;
        let (agent_settings, _) = solved::split_settings(&config.settings)?;
        let info = EnvInfo::of(env.as_ref());
        let agent = match &config.load {
            None => agents::make(&config.agent, &info, &agent_settings, config.seed)?,
            Some(name) => load_player(name, &config.agent, &info, &agent_settings)?,
        };
        Self::from_parts(config, env, agent)
    }

    /// A session around an agent made elsewhere (e.g. loaded with [`agents::load`]);
    /// the environment is made from the config and seeded as in [`Session::new`].
    /// `config.settings` should be what was applied to the agent, so that
    /// [`Session::reset_agent`] rebuilds a comparable one.
    pub fn with_agent(config: SessionConfig, agent: Box<dyn Agent>) -> Result<Self, SessionError> {
        let env = envs::make(&config.env_id, &config.env_args)?;
        Self::from_parts(config, env, agent)
    }

    fn from_parts(
        config: SessionConfig,
        mut env: Box<dyn Env>,
        agent: Box<dyn Agent>,
    ) -> Result<Self, SessionError> {
        let (_, stop) = solved::split_settings(&config.settings)?;
        // Gymnasium's habit: seed the first reset, then let the env's stream run on.
        let obs = env.reset(Some(seeding::derive_seed(config.seed, "env")));
        // Checks need a threshold to check against, and an agent that names how often.
        let every = env.reward_threshold().and_then(|_| agent.solved_check_every());
        let mut solved = SolvedCheck::new(every);
        solved.stop_when_solved = stop.unwrap_or(true);
        Ok(Self {
            started: config.clone(),
            edits: Vec::new(),
            config,
            env,
            agent,
            obs,
            episode_return: 0.0,
            episode_length: 0,
            episode_td_sum: 0.0,
            episode_td_count: 0,
            episode_loss_sum: 0.0,
            episode_loss_count: 0,
            metrics: Metrics::default(),
            diverged: None,
            last_step: None,
            solved,
            truth: None,
        })
    }

    /// How long `rltutor run` trains when not told: the agent's own default for this
    /// environment, else 500 episodes.
    pub fn default_budget(&self) -> TrainingBudget {
        self.agent
            .default_budget()
            .unwrap_or(TrainingBudget::Episodes(DEFAULT_EPISODES))
    }

    pub fn config(&self) -> &SessionConfig {
        &self.config
    }

    pub fn env(&self) -> &dyn Env {
        self.env.as_ref()
    }

    pub fn agent(&self) -> &dyn Agent {
        self.agent.as_ref()
    }

    pub fn agent_mut(&mut self) -> &mut dyn Agent {
        self.agent.as_mut()
    }

    /// Keep every episode's record from now on (by default only the latest
    /// [`metrics::KEPT_EPISODES`] are kept, so that memory stays bounded).
    pub fn keep_all_episodes(&mut self) {
        self.metrics.keep_all();
    }

    pub fn metrics(&self) -> &Metrics {
        &self.metrics
    }

    /// The observation the agent will act on next.
    pub fn obs(&self) -> Obs {
        self.obs
    }

    pub fn last_step(&self) -> Option<&Step> {
        self.last_step.as_ref()
    }

    /// Set once training has diverged; the session refuses to step after that.
    pub fn diverged(&self) -> Option<&Diverged> {
        self.diverged.as_ref()
    }

    /// Steps taken in the episode under way.
    pub fn episode_length(&self) -> usize {
        self.episode_length
    }

    pub fn episode_return(&self) -> f64 {
        self.episode_return
    }

    /// One environment step: act, step, learn; at an episode's end record it and reset.
    pub fn step(&mut self) -> Result<StepEvent, Diverged> {
        if let Some(d) = &self.diverged {
            return Err(d.clone());
        }
        let action = self.agent.act(&self.obs);
        if let Some(truth) = &mut self.truth {
            truth.visit(&self.obs);
        }
        let step = self
            .env
            .step(action)
            .expect("the session resets after every episode and agents act in range");
        let experience = Experience {
            obs: self.obs,
            action,
            reward: step.reward,
            next_obs: step.obs,
            terminated: step.terminated,
            truncated: step.truncated,
        };
        let learned = match self.agent.observe(&experience) {
            Ok(learned) => learned,
            Err(d) => {
                self.diverged = Some(d.clone());
                return Err(d);
            }
        };
        self.metrics.total_steps += 1;
        self.episode_return += step.reward;
        self.episode_length += 1;
        if let Some(td) = learned.td_error {
            self.episode_td_sum += td.abs();
            self.episode_td_count += 1;
        }
        if let Some(loss) = learned.loss {
            self.episode_loss_sum += loss;
            self.episode_loss_count += 1;
        }
        self.last_step = Some(step);
        self.obs = step.obs;
        let mut episode_end = None;
        let mut check = None;
        if step.done() {
            episode_end = Some((self.episode_return, self.episode_length));
            self.finish_episode(&step);
            check = self.check_if_due();
        }
        Ok(StepEvent {
            experience,
            td_error: learned.td_error,
            loss: learned.loss,
            episode_end,
            check,
        })
    }

    fn finish_episode(&mut self, last: &Step) {
        self.agent.end_episode();
        let mean = |sum: f64, n: usize| (n > 0).then(|| sum / n as f64);
        let record = EpisodeRecord {
            episode: self.metrics.episode_count() + 1,
            ret: self.episode_return,
            length: self.episode_length,
            success: self.env.is_success(last),
            mean_abs_td_error: mean(self.episode_td_sum, self.episode_td_count),
            mean_loss: mean(self.episode_loss_sum, self.episode_loss_count),
            report: self.agent.episode_report(),
            metric: metrics::episode_metric(self.env.as_ref(), self.agent.as_mut()),
        };
        self.metrics.push(record);
        self.record_ground_truth();
        self.episode_return = 0.0;
        self.episode_length = 0;
        self.episode_td_sum = 0.0;
        self.episode_td_count = 0;
        self.episode_loss_sum = 0.0;
        self.episode_loss_count = 0;
        self.obs = self.env.reset(None);
    }

    /// The solved check, when one is due after an episode's end. When it completes the
    /// passes that stop training, the best network found is put back in the agent's place,
    /// so what stops (and what `g`, play and `--save` see) is the kept network.
    fn check_if_due(&mut self) -> Option<CheckResult> {
        let threshold = self.env.reward_threshold()?;
        let steps = self.metrics.total_steps;
        if !self.solved.due(steps) || self.solved.solved().is_some() && self.solved.stop_when_solved {
            return None;
        }
        let at = (self.metrics.episode_count(), steps);
        let result = self.solved.run(
            self.env.as_ref(),
            self.agent.as_mut(),
            self.config.seed,
            threshold,
            at,
        );
        if self.solved.stops() {
            self.restore_best();
        }
        Some(result)
    }

    /// The solved check's state: the last check, the best network, whether it has stopped.
    pub fn solved_check(&self) -> &SolvedCheck {
        &self.solved
    }

    /// Whether learning has stopped because the agent is solved (and stopping is on).
    pub fn stopped_solved(&self) -> bool {
        self.solved.stops()
    }

    /// Stop learning once solved (the default), or train on (checks and the checkpoint
    /// continue).
    pub fn set_stop_when_solved(&mut self, on: bool) {
        self.solved.stop_when_solved = on;
    }

    /// Whether a run that has ended is graded on the best network the checks kept rather
    /// than on the last one: it spent its budget (did not stop solved), did not diverge,
    /// and a check ran. `rltutor run` and `rltutor compare` both grade this way.
    pub fn graded_on_best(&self) -> bool {
        !self.stopped_solved() && self.diverged.is_none() && self.solved.best().is_some()
    }

    /// Puts the best network the checks found in the agent's place (nothing happens
    /// before the first check). Returns whether it did.
    pub fn restore_best(&mut self) -> bool {
        match self.solved.best() {
            Some(best) => {
                self.agent = best.agent.clone();
                true
            }
            None => false,
        }
    }

    /// Runs up to `n` environment steps: fewer if training diverges or the agent is found
    /// solved (and stopping is on).
    pub fn run_steps(&mut self, n: u64) -> Result<(), Diverged> {
        for _ in 0..n {
            if self.stopped_solved() {
                break;
            }
            self.step()?;
        }
        Ok(())
    }

    /// Runs until `n` more episodes have finished, or the agent is found solved.
    pub fn run_episodes(&mut self, n: usize) -> Result<(), Diverged> {
        let target = self.metrics.episode_count() + n;
        while self.metrics.episode_count() < target && !self.stopped_solved() {
            self.step()?;
        }
        Ok(())
    }

    /// Greedy evaluation over `n` episodes on the evaluation seeds (episode `i` resets with
    /// seed `derive(seed, "eval") + i`), on a copy of the environment. Never counts as
    /// training and does not disturb the training streams.
    pub fn evaluate(&mut self, n: usize) -> EvalResult {
        evaluate(self.env.as_ref(), self.agent.as_mut(), self.config.seed, n)
    }

    /// The agent's hyperparameters, and `stop_when_solved` when the session runs checks.
    pub fn param_specs(&self) -> Vec<ParamSpec> {
        let mut specs = self.agent.param_specs();
        if self.solved.every().is_some() {
            specs.push(solved::stop_when_solved_spec());
        }
        specs
    }

    /// The current values, in [`Session::param_specs`] order.
    pub fn param_values(&self) -> Vec<(&'static str, ParamValue)> {
        let mut values = self.agent.param_values();
        if self.solved.every().is_some() {
            values.push((
                solved::STOP_WHEN_SOLVED,
                ParamValue::Bool(self.solved.stop_when_solved),
            ));
        }
        values
    }

    /// Changes a hyperparameter; when the agent must be rebuilt for it, restarts the agent
    /// (and says so).
    pub fn set_param(&mut self, name: &str, value: &str) -> Result<ParamEffect, SessionError> {
        let effect = match solved::split_settings(&[(name.to_string(), value.to_string())])? {
            (_, Some(on)) if self.solved.every().is_some() => {
                self.solved.stop_when_solved = on;
                ParamEffect::Live
            }
            _ => self.agent.set_param(name, value)?,
        };
        self.config.settings.retain(|(k, _)| k != name);
        self.config.settings.push((name.to_string(), value.to_string()));
        if effect == ParamEffect::Restart {
            self.reset_agent()?;
        } else {
            self.edits.push(history::Edit {
                name: name.to_string(),
                value: value.to_string(),
                step: self.metrics.total_steps,
                episode: self.metrics.episode_count(),
            });
        }
        Ok(effect)
    }

    /// A fresh agent with the current settings, a fresh episode, cleared metrics (and a
    /// fresh ground truth, if one was tracked).
    pub fn reset_agent(&mut self) -> Result<(), SessionError> {
        let tracked = self.truth.is_some();
        let fresh = Session::new(self.config.clone())?;
        *self = fresh;
        if tracked {
            self.track_ground_truth();
        }
        Ok(())
    }

    /// The agent's γ, if it has one.
    fn gamma(&self) -> Option<f64> {
        let values = self.agent.param_values();
        values
            .iter()
            .find(|(k, _)| *k == "gamma")
            .and_then(|(_, v)| v.as_f64())
    }

    /// From now on, keep Q* of the environment's table (at the agent's γ), visit counts and
    /// the RMS error |Q − Q*| at every episode's end. Only a tabular agent on an
    /// environment with a table has one; for others this does nothing.
    pub fn track_ground_truth(&mut self) {
        let has_table = self.agent.inspect(&self.obs).q_table.is_some();
        self.truth = match (self.env.tabular(), self.gamma()) {
            (Some(model), Some(gamma)) if has_table => Some(ground_truth::GroundTruth::new(model, gamma)),
            _ => None,
        };
        // The first point: the table before any learning.
        let episode = self.metrics.episode_count();
        let obs = self.obs;
        if let (Some(q), Some(truth)) = (self.agent.inspect(&obs).q_table, self.truth.as_mut()) {
            truth.record(episode, &q);
        }
    }

    pub fn ground_truth(&self) -> Option<&ground_truth::GroundTruth> {
        self.truth.as_ref()
    }

    /// The error after the episode just finished; a γ changed since Q* was computed gets
    /// a new Q* (and a new series).
    fn record_ground_truth(&mut self) {
        let Some(truth) = &self.truth else {
            return;
        };
        if self.gamma() != Some(truth.gamma) {
            self.track_ground_truth();
        }
        let episode = self.metrics.episode_count();
        let obs = self.obs;
        if let (Some(q), Some(truth)) = (self.agent.inspect(&obs).q_table, self.truth.as_mut()) {
            truth.record(episode, &q);
        }
    }
}
