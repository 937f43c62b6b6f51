//! Tabular Q-learning, SARSA, Expected SARSA and Double Q-learning with ε-greedy
//! exploration (Sutton & Barto 2nd ed., §6.4–6.7).
//!
//! Each keeps a table `Q[s][a]` and moves one cell per step toward a target:
//!
//! ```text
//! Q-learning:      Q(s,a) ← Q(s,a) + α·[r + γ·max_a' Q(s',a') − Q(s,a)]
//! SARSA:           Q(s,a) ← Q(s,a) + α·[r + γ·Q(s',a') − Q(s,a)]     (a' = the next action taken)
//! Expected SARSA:  Q(s,a) ← Q(s,a) + α·[r + γ·Σ_a' π(a'|s')·Q(s',a') − Q(s,a)]
//! Double Q:        with probability ½, Q1(s,a) ← Q1(s,a) + α·[r + γ·Q2(s', argmax_a' Q1(s',a')) − Q1(s,a)],
//!                  else the same with Q1 and Q2 swapped (§6.7); it acts on Q1 + Q2
//! ```
//!
//! Double Q-learning's table `Q` is the mean of its two, (Q1 + Q2)/2, kept up to date after
//! every update: acting ε-greedily on it is acting on Q1 + Q2, as the book's algorithm does.
//!
//! A terminated step has no future (`r` alone is the target); a truncated one (time limit)
//! still bootstraps. Continuous observations (CartPole) are bucketed by a
//! [`Discretizer`] first. ε and α follow a [`Schedule`] over finished episodes.
//!
//! The defaults depend on the environment (see [`TabularParams::for_env`] and the tables
//! in `config.rs`) so that `--agent q-learning` with no `--set` learns each of the course's
//! environments.
//!
//! The files: the algorithm here, `rule.rs` (which target), `config.rs` (hyperparameters and
//! defaults per environment), `explain.rs` (the last update with its numbers), `save.rs`.

use super::{
    Agent, AgentView, Diverged, EnvInfo, Experience, Explanation, Learned, MakeAgentError, ParamEffect,
    TrainingBudget,
};
use crate::rl::discretize::Discretizer;
use crate::rl::env::{Obs, ObservationSpace};
use crate::rl::params::{self, Hyperparams, ParamError, ParamSpec, ParamValue};
use crate::rl::schedule::{Schedule, ScheduleKind};
use crate::rl::seeding::{self, Rng};
use rand::RngExt;

mod config;
mod explain;
mod rule;
mod save;
#[cfg(test)]
mod tests;

use config::SHAPE_PARAMS;
pub use config::{OFF_POLICY_TUNED, ON_POLICY_TUNED, TabularParams, default_episodes};
pub use rule::Rule;

/// The numbers of the last update, kept raw (building text every step would be slow).
#[derive(Clone, Copy, Debug, PartialEq)]
struct LastUpdate {
    state: usize,
    action: usize,
    reward: f64,
    next_state: usize,
    /// SARSA: the next action; Q-learning: the best next action; Double Q: the best next
    /// action of the table updated.
    next_action: Option<usize>,
    /// Double Q: which table was updated (1 or 2).
    table: Option<u8>,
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
    /// How many actions each state allows when the states differ (MaxBias): the choice,
    /// the max and the expectation range over `0..legal_in(s)` only.
    legal: Option<Vec<usize>>,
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
    /// Double Q-learning's two tables (`q` is their mean); empty for the other rules.
    double: [Vec<f64>; 2],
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
        let hp = TabularParams::for_env(rule, env);
        let mut agent = Self {
            rule,
            env_id: env.id.clone(),
            n_actions: env.n_actions,
            legal: env.legal_actions.clone(),
            obs_dims,
            discretizer: None,
            defaults: hp.clone(),
            hp,
            episodes: default_episodes(rule, env),
            q: Vec::new(),
            episode: 0,
            steps: 0,
            epsilon_now: 0.0,
            alpha_now: 0.0,
            rng: seeding::stream(seed, "explore"),
            pending: None,
            double: [Vec::new(), Vec::new()],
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
        agent.reset_table();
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

    /// The ε and α schedules the hyperparameters describe (they share `decay_episodes` and
    /// `log_k`).
    fn schedules(&self) -> (Schedule, Schedule) {
        let h = &self.hp;
        let of = |kind, start, min, decay| schedule(kind, start, min, decay, h.decay_episodes, h.log_k);
        (
            of(h.epsilon_schedule, h.epsilon, h.epsilon_min, h.epsilon_decay),
            of(h.alpha_schedule, h.alpha, h.alpha_min, h.alpha_decay),
        )
    }

    fn refresh_schedules(&mut self) {
        let (epsilon, alpha) = self.schedules();
        self.epsilon_now = epsilon.value(self.episode);
        self.alpha_now = alpha.value(self.episode);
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

    /// How many actions `state` allows (its legal actions are `0..legal_in(state)`).
    fn legal_in(&self, state: usize) -> usize {
        self.legal
            .as_ref()
            .and_then(|k| k.get(state).copied())
            .unwrap_or(self.n_actions)
    }

    /// The values of the actions `state` allows.
    fn legal_row(&self, state: usize) -> &[f64] {
        &self.row(state)[..self.legal_in(state)]
    }

    fn max_q(&self, state: usize) -> (usize, f64) {
        let row = self.legal_row(state);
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
        let legal = self.legal_in(state);
        if self.rng.random::<f64>() < self.epsilon_now {
            self.rng.random_range(0..legal)
        } else {
            let row = &self.q[state * self.n_actions..state * self.n_actions + legal];
            Self::greedy_from(row, &mut self.ties, &mut self.rng)
        }
    }

    /// `π(a|s)` of the ε-greedy policy (ties share the greedy mass), one per action: 0 for
    /// an action the state does not allow.
    pub fn action_probabilities(&self, state: usize) -> Vec<f64> {
        let row = self.legal_row(state);
        let best = row.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let n_best = row.iter().filter(|&&v| v == best).count().max(1) as f64;
        let explore = self.epsilon_now / row.len() as f64;
        let mut probs: Vec<f64> = row
            .iter()
            .map(|&v| {
                explore
                    + if v == best {
                        (1.0 - self.epsilon_now) / n_best
                    } else {
                        0.0
                    }
            })
            .collect();
        probs.resize(self.n_actions, 0.0);
        probs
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
        if self.rule == Rule::DoubleQ {
            self.double = [self.q.clone(), self.q.clone()];
        }
        self.pending = None;
        self.last = None;
    }

    /// Double Q-learning's two tables.
    pub fn double_tables(&self) -> Option<&[Vec<f64>; 2]> {
        (self.rule == Rule::DoubleQ).then_some(&self.double)
    }

    /// `Σ_a' π(a'|s')·Q(s',a')` under the ε-greedy policy: Expected SARSA's next value.
    fn expected_q(&self, state: usize) -> f64 {
        let probs = self.action_probabilities(state);
        self.row(state).iter().zip(probs).map(|(q, p)| q * p).sum()
    }

    /// Double Q-learning's target side: a fair coin picks the table to update (0 or 1);
    /// its best next action is valued by the other table. Returns the table, the action and
    /// that value.
    fn double_target(&mut self, s_next: usize, terminated: bool) -> (usize, Option<usize>, f64) {
        let table = usize::from(self.rng.random::<bool>());
        if terminated {
            return (table, None, 0.0);
        }
        let row = |t: usize| &self.double[t][s_next * self.n_actions..(s_next + 1) * self.n_actions];
        let mine = row(table);
        let legal = self.legal_in(s_next);
        let best = (0..legal).fold(0, |b, a| if mine[a] > mine[b] { a } else { b });
        (table, Some(best), row(1 - table)[best])
    }
}

/// Builds a schedule from the agent's hyperparameters.
fn schedule(kind: ScheduleKind, start: f64, min: f64, decay: f64, episodes: i64, k: f64) -> Schedule {
    match kind {
        ScheduleKind::Constant => Schedule::constant(start),
        ScheduleKind::Linear => Schedule::linear(start, min, episodes as f64),
        ScheduleKind::Exponential => Schedule::exponential(start, min, decay),
        ScheduleKind::Log => Schedule::log(min, k),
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
        let row = &self.q[state * self.n_actions..state * self.n_actions + self.legal_in(state)];
        Self::greedy_from(row, &mut self.ties, rng)
    }

    fn observe(&mut self, e: &Experience) -> Result<Learned, Diverged> {
        let s = self.state_of(&e.obs);
        let s_next = self.state_of(&e.next_obs);
        let mut table = None;
        let (next_action, next_value) = match self.rule {
            Rule::DoubleQ => {
                let (t, a, v) = self.double_target(s_next, e.terminated);
                table = Some(t);
                (a, v)
            }
            _ if e.terminated => (None, 0.0),
            Rule::QLearning => {
                let (a, v) = self.max_q(s_next);
                (Some(a), v)
            }
            Rule::Sarsa => {
                let a = self.epsilon_greedy(s_next);
                (Some(a), self.q[s_next * self.n_actions + a])
            }
            Rule::ExpectedSarsa => (None, self.expected_q(s_next)),
        };
        // SARSA acts with the a' it learned from, unless the episode ends here.
        self.pending = match (self.rule, next_action) {
            (Rule::Sarsa, Some(a)) if !e.done() => Some((s_next, a)),
            _ => None,
        };
        let cell = s * self.n_actions + e.action;
        let updated = match table {
            Some(t) => &mut self.double[t],
            None => &mut self.q,
        };
        let old_q = updated[cell];
        let target = e.reward + self.hp.gamma * next_value;
        let td_error = target - old_q;
        let new_q = old_q + self.alpha_now * td_error;
        updated[cell] = new_q;
        if table.is_some() {
            self.q[cell] = (self.double[0][cell] + self.double[1][cell]) / 2.0;
        }
        self.steps += 1;
        self.last = Some(LastUpdate {
            state: s,
            action: e.action,
            reward: e.reward,
            next_state: s_next,
            next_action,
            table: table.map(|t| t as u8 + 1),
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
        // The state's own actions only (MaxBias's A shows Left and Right, not B's).
        let legal = self.legal_in(state);
        let mut probabilities = self.action_probabilities(state);
        probabilities.truncate(legal);
        AgentView {
            q_values: Some(self.legal_row(state).to_vec()),
            probabilities: Some(probabilities),
            q_table: Some(self.q.clone()),
            scalars: vec![
                ("epsilon", self.epsilon_now),
                ("alpha", self.alpha_now),
                ("gamma", self.hp.gamma),
            ],
            state_values: None,
        }
    }

    fn explain_last_update(&self) -> Option<Explanation> {
        self.explanation()
    }

    fn episode_report(&self) -> Vec<(&'static str, f64)> {
        vec![("epsilon", self.epsilon_now), ("alpha", self.alpha_now)]
    }

    fn default_budget(&self) -> Option<TrainingBudget> {
        Some(TrainingBudget::Episodes(self.episodes))
    }

    fn save(&self) -> serde_json::Value {
        self.save_json()
    }
}
