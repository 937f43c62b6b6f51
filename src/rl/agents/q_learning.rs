//! Tabular Q-learning and SARSA with ε-greedy exploration.
//!
//! Both keep a table `Q[s][a]` and move one cell per step toward a target:
//!
//! ```text
//! Q-learning:  Q(s,a) ← Q(s,a) + α·[r + γ·max_a' Q(s',a') − Q(s,a)]
//! SARSA:       Q(s,a) ← Q(s,a) + α·[r + γ·Q(s',a') − Q(s,a)]     (a' = the next action taken)
//! ```
//!
//! A terminated step has no future (`r` alone is the target); a truncated one (time limit)
//! still bootstraps. Continuous observations (CartPole) are bucketed by a
//! [`Discretizer`] first. ε and α follow a [`Schedule`] over finished episodes.
//!
//! The defaults depend on the environment (see [`TabularParams::for_env`]) so that
//! `--agent q-learning` with no `--set` learns each of the course's environments.

use super::common::param_text;
use super::{
    Agent, AgentView, Diverged, EnvInfo, Experience, Explanation, Learned, MakeAgentError, ParamEffect, Term,
    TrainingBudget,
};
use crate::rl::discretize::{self, Discretizer};
use crate::rl::env::{Obs, ObservationSpace};
use crate::rl::params::{
    self, Hyperparams, ParamError, ParamKind, ParamSpec, ParamValue, float, hyperparams, int, log_float,
};
use crate::rl::schedule::{Schedule, ScheduleKind};
use crate::rl::seeding::{self, Rng};
use crate::rl::seeding::{rng_from_json, rng_to_json};
use rand::RngExt;

/// Which target the update uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// Off-policy: the best next action's value.
    QLearning,
    /// On-policy: the value of the next action actually taken.
    Sarsa,
}

impl Rule {
    pub fn kind(self) -> &'static str {
        match self {
            Rule::QLearning => "q-learning",
            Rule::Sarsa => "sarsa",
        }
    }
}

hyperparams! {
    /// Every hyperparameter, with the values it starts from on environments that are not
    /// tuned for (see [`TabularParams::for_env`]).
    pub struct TabularParams;
    defaults: fn generic(env);
    specs: d;
    alpha: f64 = 0.1, float(0.0, 1.0), true,
        "learning rate α: how far an update moves Q(s,a) toward its target (the start value when alpha_schedule decays; default by env: Taxi 0.5, FrozenLake 0.1, CartPole 1 on the thesis schedule, others 0.1)";
    alpha_schedule: ScheduleKind = ScheduleKind::Constant, ParamKind::Choice(ScheduleKind::NAMES), true,
        "how α changes per episode: constant, linear (to alpha_min over decay_episodes), exponential (×alpha_decay), thesis (max(alpha_min, min(1, 1 − log10((episode+1)/thesis_k))))";
    alpha_min: f64 = 0.01, float(0.0, 1.0), true, "the floor α decays to";
    alpha_decay: f64 = 0.999, float(0.0, 1.0), true, "exponential α schedule: the factor per episode";
    gamma: f64 = 0.99, float(0.0, 1.0), true,
        "discount factor γ: how much a reward one step later counts (default 0.99; CartPole 1)";
    epsilon: f64 = 1.0, float(0.0, 1.0), true,
        "exploration rate ε: the chance of a uniformly random action (the start value when epsilon_schedule decays; CartPole's thesis schedule starts at 1)";
    epsilon_schedule: ScheduleKind = ScheduleKind::Exponential, ParamKind::Choice(ScheduleKind::NAMES), true,
        "how ε changes per episode: constant, linear (to epsilon_min over decay_episodes), exponential (×epsilon_decay), thesis (max(epsilon_min, min(1, 1 − log10((episode+1)/thesis_k))))";
    epsilon_min: f64 = 0.05, float(0.0, 1.0), true,
        "the floor ε decays to (default by env: Taxi and FrozenLake 0.01, CartPole 0.1, others 0.05)";
    epsilon_decay: f64 = 0.995, float(0.0, 1.0), true, "exponential ε schedule: the factor per episode";
    decay_episodes: i64 = 800, int(1, 1_000_000_000), true,
        "linear schedules: episodes from the start value to the floor (default 800; FrozenLake 4/5 of its budget, for its linear α)";
    thesis_k: f64 = 25.0, log_float(1e-3, 1e9), true,
        "thesis schedules: the divisor k (the value stays 1 until episode k/10 − 1 and reaches 0 at episode 10k)";
    initial_q: f64 = 0.0, float(-1e6, 1e6), false,
        "the value every Q(s,a) starts at (optimism above the true values drives exploration)";
    buckets: Vec<i64> = Vec::new(),
        ParamKind::IntList { min: 1, max: 1000, min_len: d.buckets.len(), max_len: d.buckets.len() }, false,
        "buckets per observation dimension, comma-separated (CartPole default 1,1,6,12: x and x_dot ignored)";
    bounds: Vec<f64> = Vec::new(),
        ParamKind::FloatList { min_len: d.bounds.len(), max_len: 2 * d.bounds.len() }, false,
        "the bucketed range per dimension: ±b each, or low,high pairs (CartPole default 2.4,0.5,12°,50°/s in radians)";
}

/// The hyperparameters that shape the table of continuous observations; environments with
/// discrete states have none.
const SHAPE_PARAMS: [&str; 2] = ["buckets", "bounds"];

/// Whether a FrozenLake map is the 8x8 one (or larger), which needs longer schedules.
fn is_big_lake(env: &EnvInfo) -> bool {
    env.id.to_ascii_lowercase().contains("8x8") || env.observation_space.n_states().is_some_and(|n| n > 16)
}

/// Episodes `run` trains for when given no `--episodes`/`--steps` (see
/// [`TabularParams::for_env`]).
pub fn default_episodes(env: &EnvInfo) -> usize {
    let id = env.id.to_ascii_lowercase();
    if id.starts_with("taxi") {
        3_000
    } else if id.starts_with("frozenlake") {
        if is_big_lake(env) { 60_000 } else { 30_000 }
    } else if matches!(env.observation_space, ObservationSpace::Box { .. }) {
        300
    } else {
        1_000
    }
}

impl TabularParams {
    /// The defaults for an environment. Tuned so that the defaults pass the learning
    /// targets in `tests/tabular_learning.rs`:
    /// ε decays exponentially per episode (`ε ← max(ε_min, ε·epsilon_decay)`) except on
    /// CartPole:
    /// - Taxi-v3: α 0.5 constant, γ 0.99, ε 1 → 0.01 by ×0.998 (0.01 after ~2,300
    ///   episodes); 3,000 episodes.
    /// - FrozenLake-v1: γ 0.99, α linear 0.1 → 0.005 over 24,000 episodes, ε 1 → 0.01 by
    ///   ×0.9998; 30,000 episodes (8x8 maps: ×0.9999, α over 48,000, 60,000 episodes). The
    ///   slippery lake's returns are noisy: α must end small for the greedy policy to settle.
    /// - CartPole (bucketed): the thesis's settings: buckets 1,1,6,12, γ 1, α and ε on the
    ///   thesis schedule (k 25) down to 0.1; 300 episodes.
    /// - Anything else (grid worlds, the dice game): α 0.1 constant, γ 0.99, ε 1 → 0.05
    ///   by ×0.995; 1,000 episodes.
    pub fn for_env(env: &EnvInfo) -> Self {
        let id = env.id.to_ascii_lowercase();
        let generic = Self::generic(env);
        if id.starts_with("taxi") {
            Self {
                alpha: 0.5,
                epsilon_min: 0.01,
                epsilon_decay: 0.998,
                ..generic
            }
        } else if id.starts_with("frozenlake") {
            Self {
                alpha: 0.1,
                alpha_schedule: ScheduleKind::Linear,
                alpha_min: 0.005,
                epsilon_min: 0.01,
                epsilon_decay: if is_big_lake(env) { 0.9999 } else { 0.9998 },
                decay_episodes: (default_episodes(env) * 4 / 5) as i64,
                ..generic
            }
        } else if let ObservationSpace::Box { low, .. } = &env.observation_space {
            let dims = low.len();
            let (buckets, bounds) = if id.starts_with("cartpole") && dims == 4 {
                (
                    discretize::CARTPOLE_BUCKETS.iter().map(|&b| b as i64).collect(),
                    discretize::cartpole_bounds().iter().map(|&(_, hi)| hi).collect(),
                )
            } else {
                (vec![6; dims], vec![1.0; dims])
            };
            Self {
                alpha: 1.0,
                alpha_schedule: ScheduleKind::Thesis,
                alpha_min: 0.1,
                gamma: 1.0,
                epsilon_schedule: ScheduleKind::Thesis,
                epsilon_min: 0.1,
                buckets,
                bounds,
                ..generic
            }
        } else {
            generic
        }
    }
}

/// The numbers of the last update, kept raw (building text every step would be slow).
#[derive(Clone, Copy, Debug, PartialEq)]
struct LastUpdate {
    state: usize,
    action: usize,
    reward: f64,
    next_state: usize,
    /// SARSA: the next action; Q-learning: the best next action.
    next_action: Option<usize>,
    next_value: f64,
    old_q: f64,
    new_q: f64,
    alpha: f64,
    gamma: f64,
    terminated: bool,
    truncated: bool,
}

/// Q-learning or SARSA on a table.
#[derive(Clone)]
pub struct TabularQ {
    rule: Rule,
    env_id: String,
    n_actions: usize,
    /// The observation dimension for continuous environments (0: discrete).
    obs_dims: usize,
    discretizer: Option<Discretizer>,
    /// The values `--set help` shows as defaults (chosen by the environment).
    defaults: TabularParams,
    hp: TabularParams,
    /// Episodes `run` trains for by default.
    episodes: usize,
    q: Vec<f64>,
    episode: u64,
    steps: u64,
    epsilon_now: f64,
    alpha_now: f64,
    rng: Rng,
    /// SARSA: the action already chosen for the next state.
    pending: Option<(usize, usize)>,
    max_abs_reward: f64,
    last: Option<LastUpdate>,
    ties: Vec<usize>,
}

impl TabularQ {
    pub fn new(rule: Rule, env: &EnvInfo, seed: u64) -> Result<Self, MakeAgentError> {
        let obs_dims = match &env.observation_space {
            ObservationSpace::Discrete(_) => 0,
            ObservationSpace::Box { low, .. } => low.len(),
        };
        if env.n_actions == 0 {
            return Err(MakeAgentError::Unsupported {
                kind: rule.kind().to_string(),
                env: env.id.clone(),
                why: "it has no actions".to_string(),
            });
        }
        let hp = TabularParams::for_env(env);
        let mut agent = Self {
            rule,
            env_id: env.id.clone(),
            n_actions: env.n_actions,
            obs_dims,
            discretizer: None,
            defaults: hp.clone(),
            hp,
            episodes: default_episodes(env),
            q: Vec::new(),
            episode: 0,
            steps: 0,
            epsilon_now: 0.0,
            alpha_now: 0.0,
            rng: seeding::stream(seed, "explore"),
            pending: None,
            max_abs_reward: env.max_abs_reward.unwrap_or(1.0).max(1e-12),
            last: None,
            ties: Vec::with_capacity(env.n_actions),
        };
        let n_states = match &env.observation_space {
            ObservationSpace::Discrete(n) => *n,
            ObservationSpace::Box { .. } => {
                agent
                    .rebuild_discretizer()
                    .map_err(|why| MakeAgentError::Unsupported {
                        kind: rule.kind().to_string(),
                        env: env.id.clone(),
                        why,
                    })?;
                agent.discretizer.as_ref().map_or(1, Discretizer::n_states)
            }
        };
        agent.q = vec![agent.hp.initial_q; n_states * agent.n_actions];
        agent.refresh_schedules();
        Ok(agent)
    }

    fn rebuild_discretizer(&mut self) -> Result<(), String> {
        let bounds = Discretizer::parse_bounds(&self.hp.bounds, self.obs_dims)?;
        let buckets = self.hp.buckets.iter().map(|&b| b as usize).collect();
        self.discretizer = Some(Discretizer::new(buckets, bounds)?);
        Ok(())
    }

    pub fn rule(&self) -> Rule {
        self.rule
    }

    pub fn n_states(&self) -> usize {
        self.q.len() / self.n_actions
    }

    pub fn q_table(&self) -> &[f64] {
        &self.q
    }

    pub fn epsilon(&self) -> f64 {
        self.epsilon_now
    }

    pub fn alpha(&self) -> f64 {
        self.alpha_now
    }

    fn epsilon_schedule(&self) -> Schedule {
        let h = &self.hp;
        schedule(
            h.epsilon_schedule,
            h.epsilon,
            h.epsilon_min,
            h.epsilon_decay,
            h.decay_episodes,
            h.thesis_k,
        )
    }

    fn alpha_schedule(&self) -> Schedule {
        let h = &self.hp;
        schedule(
            h.alpha_schedule,
            h.alpha,
            h.alpha_min,
            h.alpha_decay,
            h.decay_episodes,
            h.thesis_k,
        )
    }

    fn refresh_schedules(&mut self) {
        self.epsilon_now = self.epsilon_schedule().value(self.episode);
        self.alpha_now = self.alpha_schedule().value(self.episode);
    }

    /// The table row of an observation.
    pub fn state_of(&self, obs: &Obs) -> usize {
        match (obs, &self.discretizer) {
            (Obs::Discrete(s), _) => *s,
            (Obs::Vector(v), Some(d)) => d.index(v.as_slice()),
            (Obs::Vector(_), None) | (Obs::Binary(_), _) => 0,
        }
    }

    fn row(&self, state: usize) -> &[f64] {
        &self.q[state * self.n_actions..(state + 1) * self.n_actions]
    }

    fn max_q(&self, state: usize) -> (usize, f64) {
        let row = self.row(state);
        let mut best = 0;
        for (a, &v) in row.iter().enumerate() {
            if v > row[best] {
                best = a;
            }
        }
        (best, row[best])
    }

    /// A greedy action, exact ties broken uniformly from `rng`.
    fn greedy_from(q: &[f64], ties: &mut Vec<usize>, rng: &mut Rng) -> usize {
        let best = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        ties.clear();
        ties.extend((0..q.len()).filter(|&a| q[a] == best));
        match ties.len() {
            0 => 0,
            1 => ties[0],
            n => ties[rng.random_range(0..n)],
        }
    }

    fn epsilon_greedy(&mut self, state: usize) -> usize {
        if self.rng.random::<f64>() < self.epsilon_now {
            self.rng.random_range(0..self.n_actions)
        } else {
            let row = &self.q[state * self.n_actions..(state + 1) * self.n_actions];
            Self::greedy_from(row, &mut self.ties, &mut self.rng)
        }
    }

    /// `π(a|s)` of the ε-greedy policy (ties share the greedy mass).
    pub fn action_probabilities(&self, state: usize) -> Vec<f64> {
        let row = self.row(state);
        let best = row.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let n_best = row.iter().filter(|&&v| v == best).count().max(1) as f64;
        let explore = self.epsilon_now / self.n_actions as f64;
        row.iter()
            .map(|&v| {
                explore
                    + if v == best {
                        (1.0 - self.epsilon_now) / n_best
                    } else {
                        0.0
                    }
            })
            .collect()
    }

    fn divergence_bound(&self) -> f64 {
        if self.hp.gamma < 1.0 {
            100.0 * self.max_abs_reward / (1.0 - self.hp.gamma)
        } else {
            1e12 * self.max_abs_reward
        }
    }

    /// Whether the agent takes hyperparameter `name` (the shape ones only on continuous
    /// observations).
    fn takes(&self, name: &str) -> bool {
        self.obs_dims > 0 || !SHAPE_PARAMS.contains(&name)
    }

    fn specs(&self) -> Vec<ParamSpec> {
        let mut specs = self.defaults.specs();
        specs.retain(|s| self.takes(s.name));
        specs
    }

    fn values(&self) -> Vec<(&'static str, ParamValue)> {
        let mut values = self.hp.values();
        values.retain(|(name, _)| self.takes(name));
        values
    }

    /// Puts a changed hyperparameter into effect: the schedules for live ones; a new table
    /// (and for the shape ones, a new discretizer) otherwise. A shape the discretizer
    /// refuses is undone.
    fn apply(&mut self, name: &str, live: bool, before: TabularParams) -> Result<ParamEffect, ParamError> {
        if live {
            self.refresh_schedules();
            return Ok(ParamEffect::Live);
        }
        if SHAPE_PARAMS.contains(&name)
            && let Err(why) = self.rebuild_discretizer()
        {
            let text = self
                .hp
                .values()
                .into_iter()
                .find(|(n, _)| *n == name)
                .map(|(_, v)| v.to_string())
                .unwrap_or_default();
            self.hp = before;
            self.rebuild_discretizer().ok();
            return Err(ParamError::Invalid {
                name: name.to_string(),
                value: text,
                expected: why,
            });
        }
        self.reset_table();
        Ok(ParamEffect::Restart)
    }

    fn reset_table(&mut self) {
        let n_states = self
            .discretizer
            .as_ref()
            .map_or(self.n_states(), Discretizer::n_states);
        self.q = vec![self.hp.initial_q; n_states * self.n_actions];
        self.pending = None;
        self.last = None;
    }

    /// Restores an agent saved by [`Agent::save`].
    pub fn load(rule: Rule, json: &serde_json::Value, env: &EnvInfo) -> Result<Self, String> {
        let mut agent = Self::new(rule, env, 0).map_err(|e| e.to_string())?;
        let saved_env = json["env"]["id"].as_str().unwrap_or_default();
        if !saved_env.eq_ignore_ascii_case(&env.id) {
            return Err(format!(
                "the file holds a {} agent trained on `{saved_env}`, not `{}`",
                rule.kind(),
                env.id
            ));
        }
        let params = json["params"].as_object().ok_or("it has no `params` object")?;
        let specs = agent.specs();
        // Shape parameters first, so the table is sized before it is filled.
        for name in SHAPE_PARAMS.into_iter().chain(specs.iter().map(|s| s.name)) {
            if let Some(value) = params.get(name) {
                agent
                    .set_param(name, &param_text(value))
                    .map_err(|e| e.to_string())?;
            }
        }
        let q = json["q"].as_array().ok_or("it has no `q` table")?;
        if q.len() != agent.q.len() {
            return Err(format!(
                "its Q table has {} entries; this environment and its settings need {}",
                q.len(),
                agent.q.len()
            ));
        }
        for (cell, value) in agent.q.iter_mut().zip(q) {
            *cell = value
                .as_f64()
                .filter(|v| v.is_finite())
                .ok_or("its Q table holds something that is not a finite number")?;
        }
        agent.episode = json["episode"].as_u64().ok_or("it has no `episode` count")?;
        agent.steps = json["steps"].as_u64().ok_or("it has no `steps` count")?;
        agent.rng = rng_from_json(&json["rng"])?;
        agent.pending = match &json["pending"] {
            serde_json::Value::Null => None,
            p => {
                let s = p[0].as_u64().ok_or("bad `pending`")? as usize;
                let a = p[1].as_u64().ok_or("bad `pending`")? as usize;
                if s >= agent.n_states() || a >= agent.n_actions {
                    return Err("`pending` is out of range".to_string());
                }
                Some((s, a))
            }
        };
        agent.refresh_schedules();
        Ok(agent)
    }
}

/// Builds a schedule from the agent's hyperparameters.
fn schedule(kind: ScheduleKind, start: f64, min: f64, decay: f64, episodes: i64, k: f64) -> Schedule {
    match kind {
        ScheduleKind::Constant => Schedule::constant(start),
        ScheduleKind::Linear => Schedule::linear(start, min, episodes as f64),
        ScheduleKind::Exponential => Schedule::exponential(start, min, decay),
        ScheduleKind::Thesis => Schedule::thesis(min, k),
    }
}

impl Agent for TabularQ {
    fn kind(&self) -> &'static str {
        self.rule.kind()
    }

    fn act(&mut self, obs: &Obs) -> usize {
        let state = self.state_of(obs);
        if let Some((s, a)) = self.pending.take()
            && s == state
        {
            return a;
        }
        self.epsilon_greedy(state)
    }

    fn greedy_action(&mut self, obs: &Obs, rng: &mut Rng) -> usize {
        let state = self.state_of(obs);
        let row = &self.q[state * self.n_actions..(state + 1) * self.n_actions];
        Self::greedy_from(row, &mut self.ties, rng)
    }

    fn observe(&mut self, e: &Experience) -> Result<Learned, Diverged> {
        let s = self.state_of(&e.obs);
        let s_next = self.state_of(&e.next_obs);
        let (next_action, next_value) = if e.terminated {
            (None, 0.0)
        } else {
            match self.rule {
                Rule::QLearning => {
                    let (a, v) = self.max_q(s_next);
                    (Some(a), v)
                }
                Rule::Sarsa => {
                    let a = self.epsilon_greedy(s_next);
                    (Some(a), self.q[s_next * self.n_actions + a])
                }
            }
        };
        // SARSA acts with the a' it learned from, unless the episode ends here.
        self.pending = match (self.rule, next_action) {
            (Rule::Sarsa, Some(a)) if !e.done() => Some((s_next, a)),
            _ => None,
        };
        let cell = s * self.n_actions + e.action;
        let old_q = self.q[cell];
        let target = e.reward + self.hp.gamma * next_value;
        let td_error = target - old_q;
        let new_q = old_q + self.alpha_now * td_error;
        self.q[cell] = new_q;
        self.steps += 1;
        self.last = Some(LastUpdate {
            state: s,
            action: e.action,
            reward: e.reward,
            next_state: s_next,
            next_action,
            next_value,
            old_q,
            new_q,
            alpha: self.alpha_now,
            gamma: self.hp.gamma,
            terminated: e.terminated,
            truncated: e.truncated,
        });
        if !new_q.is_finite() || new_q.abs() > self.divergence_bound() {
            // Starting the table beyond what the rewards allow is the cause, not α.
            let advice = if old_q.abs() > self.divergence_bound()
                && self.hp.initial_q.abs() > self.divergence_bound()
            {
                "initial_q"
            } else {
                "alpha"
            };
            return Err(Diverged {
                step: self.steps,
                what: format!(
                    "|Q| reached {:.3e}, beyond {:.3e} (100·max|r|/(1−γ))",
                    new_q.abs(),
                    self.divergence_bound()
                ),
                advice: advice.to_string(),
            });
        }
        Ok(Learned {
            td_error: Some(td_error),
            loss: None,
        })
    }

    fn end_episode(&mut self) {
        self.episode += 1;
        self.pending = None;
        self.refresh_schedules();
    }

    fn param_specs(&self) -> Vec<ParamSpec> {
        self.specs()
    }

    fn param_values(&self) -> Vec<(&'static str, ParamValue)> {
        self.values()
    }

    fn set_param(&mut self, name: &str, value: &str) -> Result<ParamEffect, ParamError> {
        let specs = self.specs();
        let kind = self.rule.kind();
        if name == "bounds"
            && let ParamValue::FloatList(b) = params::find(kind, &specs, name)?.parse(value)?
            && let Err(expected) = Discretizer::parse_bounds(&b, self.obs_dims)
        {
            return Err(ParamError::Invalid {
                name: name.to_string(),
                value: value.to_string(),
                expected,
            });
        }
        let before = self.hp.clone();
        let live = params::set_in(kind, &mut self.hp, &specs, name, value)?;
        self.apply(name, live, before)
    }

    fn inspect(&mut self, obs: &Obs) -> AgentView {
        let state = self.state_of(obs);
        AgentView {
            q_values: Some(self.row(state).to_vec()),
            probabilities: Some(self.action_probabilities(state)),
            q_table: Some(self.q.clone()),
            scalars: vec![
                ("epsilon", self.epsilon_now),
                ("alpha", self.alpha_now),
                ("gamma", self.hp.gamma),
            ],
        }
    }

    fn explain_last_update(&self) -> Option<Explanation> {
        let u = self.last?;
        let target = u.reward + u.gamma * u.next_value;
        let (formula, next_symbol, next_meaning) = match self.rule {
            Rule::QLearning => (
                "Q(s,a) ← Q(s,a) + α·[r + γ·max_a' Q(s',a') − Q(s,a)]",
                "max_a' Q(s',a')",
                "the best value in the next state",
            ),
            Rule::Sarsa => (
                "Q(s,a) ← Q(s,a) + α·[r + γ·Q(s',a') − Q(s,a)]",
                "Q(s',a')",
                "the value of the next action the agent will take",
            ),
        };
        let term = |symbol: &str, meaning: &str, value: f64| Term {
            symbol: symbol.to_string(),
            meaning: meaning.to_string(),
            value,
        };
        let mut terms = vec![
            term("s", "the state", u.state as f64),
            term("a", "the action taken", u.action as f64),
            term("Q(s,a)", "the old estimate", u.old_q),
            term("α", "the learning rate", u.alpha),
            term("r", "the reward", u.reward),
            term("γ", "the discount", u.gamma),
            term("s'", "the next state", u.next_state as f64),
        ];
        if let (Rule::Sarsa, Some(a)) = (self.rule, u.next_action) {
            terms.push(term("a'", "the next action (ε-greedy)", a as f64));
        }
        terms.push(term(next_symbol, next_meaning, u.next_value));
        terms.push(term("r + γ·…", "the target", target));
        terms.push(term("δ", "the TD error: target − Q(s,a)", target - u.old_q));
        terms.push(term("Q(s,a)'", "the new estimate", u.new_q));
        let mut cells_read = vec![(u.state, u.action)];
        if !u.terminated {
            match self.rule {
                Rule::QLearning => cells_read.extend((0..self.n_actions).map(|a| (u.next_state, a))),
                Rule::Sarsa => cells_read.extend(u.next_action.map(|a| (u.next_state, a))),
            }
        }
        let mut notes = Vec::new();
        if u.terminated {
            notes.push("terminal: no bootstrap, the target is r alone".to_string());
        } else if u.truncated {
            notes.push(
                "truncated by the time limit: s' is not terminal, so the target still bootstraps".to_string(),
            );
        }
        let fmt = |x: f64| {
            let text = format!("{x:.4}");
            let text = text.trim_end_matches('0').trim_end_matches('.');
            if text == "-0" {
                "0".to_string()
            } else {
                text.to_string()
            }
        };
        let substituted = format!(
            "{} ← {} + {}·[{} + {}·{} − {}]",
            fmt(u.new_q),
            fmt(u.old_q),
            fmt(u.alpha),
            fmt(u.reward),
            fmt(u.gamma),
            fmt(u.next_value),
            fmt(u.old_q)
        );
        Some(Explanation {
            formula: formula.to_string(),
            terms,
            substituted,
            cells_read,
            cell_written: Some((u.state, u.action)),
            notes,
        })
    }

    fn episode_report(&self) -> Vec<(&'static str, f64)> {
        vec![("epsilon", self.epsilon_now), ("alpha", self.alpha_now)]
    }

    fn default_budget(&self) -> Option<TrainingBudget> {
        Some(TrainingBudget::Episodes(self.episodes))
    }

    fn save(&self) -> serde_json::Value {
        let params: serde_json::Map<String, serde_json::Value> = self
            .values()
            .into_iter()
            .map(|(name, value)| (name.to_string(), value.to_json()))
            .collect();
        serde_json::json!({
            "format": "rltutor-agent",
            "version": super::SAVE_VERSION,
            "kind": self.rule.kind(),
            "env": {"id": self.env_id, "n_states": self.n_states(), "n_actions": self.n_actions},
            "params": params,
            "q": self.q,
            "episode": self.episode,
            "steps": self.steps,
            "rng": rng_to_json(&self.rng),
            "pending": self.pending.map(|(s, a)| serde_json::json!([s, a])),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn info(n_states: usize, n_actions: usize) -> EnvInfo {
        EnvInfo {
            id: "Test-v0".to_string(),
            observation_space: ObservationSpace::Discrete(n_states),
            n_actions,
            max_abs_reward: Some(1.0),
        }
    }

    fn step(s: usize, a: usize, r: f64, s2: usize, terminated: bool) -> Experience {
        Experience {
            obs: Obs::Discrete(s),
            action: a,
            reward: r,
            next_obs: Obs::Discrete(s2),
            terminated,
            truncated: false,
        }
    }

    #[test]
    fn q_learning_update_has_its_numbers() {
        let mut agent = TabularQ::new(Rule::QLearning, &info(3, 2), 1).unwrap();
        agent.set_param("alpha", "0.5").unwrap();
        agent.set_param("gamma", "0.9").unwrap();
        agent.q[2 * 2 + 1] = 2.0; // Q(2,1) = 2
        let learned = agent.observe(&step(0, 1, 1.0, 2, false)).unwrap();
        // target 1 + 0.9·2 = 2.8; δ = 2.8; Q(0,1) = 1.4
        assert!((learned.td_error.unwrap() - 2.8).abs() < 1e-12);
        assert!((agent.q[1] - 1.4).abs() < 1e-12);
        let e = agent.explain_last_update().unwrap();
        assert_eq!(e.cell_written, Some((0, 1)));
        assert_eq!(e.cells_read, vec![(0, 1), (2, 0), (2, 1)]);
        assert_eq!(e.substituted, "1.4 ← 0 + 0.5·[1 + 0.9·2 − 0]");
        assert!(e.formula.contains("max_a'"));
    }

    #[test]
    fn terminated_steps_do_not_bootstrap() {
        let mut agent = TabularQ::new(Rule::QLearning, &info(2, 2), 1).unwrap();
        agent.set_param("alpha", "1").unwrap();
        agent.q[2] = 100.0;
        agent.observe(&step(0, 0, 1.0, 1, true)).unwrap();
        assert_eq!(agent.q[0], 1.0);
        let e = agent.explain_last_update().unwrap();
        assert_eq!(e.cells_read, vec![(0, 0)]);
        assert!(e.notes[0].contains("terminal"));
    }

    #[test]
    fn sarsa_learns_from_the_action_it_then_takes() {
        let mut agent = TabularQ::new(Rule::Sarsa, &info(3, 2), 4).unwrap();
        agent.set_param("alpha", "1").unwrap();
        agent.set_param("gamma", "1").unwrap();
        agent.set_param("epsilon", "1").unwrap();
        agent.set_param("epsilon_schedule", "constant").unwrap();
        agent.q[2 * 2] = 5.0;
        agent.q[2 * 2 + 1] = -5.0;
        agent.observe(&step(0, 0, 0.0, 2, false)).unwrap();
        let u = agent.last.unwrap();
        let a_next = u.next_action.unwrap();
        assert_eq!(agent.q[0], agent.q[2 * 2 + a_next]);
        assert_eq!(agent.act(&Obs::Discrete(2)), a_next);
    }

    #[test]
    fn all_zero_greedy_ties_are_broken_at_random() {
        let mut agent = TabularQ::new(Rule::QLearning, &info(1, 4), 9).unwrap();
        agent.set_param("epsilon", "0").unwrap();
        agent.set_param("epsilon_schedule", "constant").unwrap();
        let mut seen = [false; 4];
        for _ in 0..200 {
            seen[agent.act(&Obs::Discrete(0))] = true;
        }
        assert_eq!(seen, [true; 4]);
        agent.q[2] = 1.0;
        assert!((0..50).all(|_| agent.act(&Obs::Discrete(0)) == 2));
        assert_eq!(agent.action_probabilities(0), vec![0.0, 0.0, 1.0, 0.0]);
    }

    #[test]
    fn epsilon_greedy_probabilities_share_the_greedy_mass() {
        let mut agent = TabularQ::new(Rule::QLearning, &info(1, 4), 9).unwrap();
        agent.set_param("epsilon", "0.4").unwrap();
        agent.set_param("epsilon_schedule", "constant").unwrap();
        agent.q[1] = 1.0;
        agent.q[3] = 1.0;
        let p = agent.action_probabilities(0);
        assert_eq!(p, vec![0.1, 0.4, 0.1, 0.4]);
    }

    #[test]
    fn bad_values_name_the_value_and_the_range() {
        let mut agent = TabularQ::new(Rule::QLearning, &info(2, 2), 1).unwrap();
        let e = agent.set_param("gamma", "1.5").unwrap_err();
        assert_eq!(e.to_string(), "gamma must be a number in [0, 1], got `1.5`");
        let e = agent.set_param("gama", "0.5").unwrap_err().to_string();
        assert!(e.contains("did you mean `gamma`"), "{e}");
    }

    #[test]
    fn saved_agents_continue_exactly() {
        let mut agent = TabularQ::new(Rule::Sarsa, &info(4, 3), 7).unwrap();
        for i in 0..50 {
            let s = i % 4;
            let a = agent.act(&Obs::Discrete(s));
            agent
                .observe(&step(s, a, (i % 3) as f64 - 1.0, (s + 1) % 4, i % 7 == 0))
                .unwrap();
            if i % 7 == 0 {
                agent.end_episode();
            }
        }
        let saved = agent.save();
        let text = serde_json::to_string(&saved).unwrap();
        let mut loaded =
            TabularQ::load(Rule::Sarsa, &serde_json::from_str(&text).unwrap(), &info(4, 3)).unwrap();
        assert_eq!(loaded.q, agent.q);
        for i in 0..100 {
            let s = i % 4;
            let (a, b) = (agent.act(&Obs::Discrete(s)), loaded.act(&Obs::Discrete(s)));
            assert_eq!(a, b);
            let e = step(s, a, 1.0, (s + 3) % 4, i % 5 == 0);
            assert_eq!(agent.observe(&e), loaded.observe(&e));
        }
        assert_eq!(agent.save(), loaded.save());
    }

    #[test]
    fn continuous_observations_are_bucketed() {
        let env = EnvInfo {
            id: "CartPole-v0".to_string(),
            observation_space: ObservationSpace::Box {
                low: vec![-4.8, f64::NEG_INFINITY, -0.42, f64::NEG_INFINITY],
                high: vec![4.8, f64::INFINITY, 0.42, f64::INFINITY],
            },
            n_actions: 2,
            max_abs_reward: Some(1.0),
        };
        let mut agent = TabularQ::new(Rule::QLearning, &env, 0).unwrap();
        assert_eq!(agent.n_states(), 72);
        agent.set_param("buckets", "1,1,3,3").unwrap();
        assert_eq!(agent.n_states(), 9);
        assert!(agent.set_param("bounds", "1,2,3").is_err());
        assert_eq!(agent.state_of(&Obs::vector(&[0.0, 0.0, 0.0, 0.0])), 4);
    }
}
