//! Monte Carlo control: estimate `Q` from episodes and make the policy greedy in it.
//!
//! ```text
//! At the end of each episode, for t = T−1 … 0:
//!     G ← γ·G + R_{t+1}
//!     unless (S_t, A_t) appears among (S_0, A_0) … (S_{t−1}, A_{t−1}):
//!         N(S_t,A_t) ← N + 1;  Q(S_t,A_t) ← Q + α_t·[G − Q(S_t,A_t)]
//!         π(S_t) ← argmax_a Q(S_t, a)
//! ```
//!
//! `mc-es` (§5.3, Monte Carlo ES) explores by its starts: the environment starts episodes in
//! every state (Blackjack's `exploring_starts=true`), the first action of every episode is
//! uniformly random, and every later action is π's, greedy. On Blackjack π starts as "stick on
//! 20 or 21", as in Example 5.3. `mc-control` (§5.4, on-policy first-visit MC control for
//! ε-soft policies) needs no special starts: it acts ε-greedily in Q, ties broken at random.
//! `α_t` is `1/N` (the sample average) when `alpha` is 0.

use super::explain::{ValueUpdate, q_explanation, waiting};
use super::{
    EpisodeLearner, Visit, check_estimate, first_visits, is_blackjack, specs_without, state_of, step_size,
    stick20,
};
use crate::rl::agents::kit::{Configured, load_fresh, save_header, saved_field, set_configured};
use crate::rl::agents::{
    Agent, AgentView, Diverged, EnvInfo, EnvMatch, Experience, Explanation, Learned, ParamEffect,
    TrainingBudget, Tuned, tuned_config, tuned_episodes,
};
use crate::rl::env::Obs;
use crate::rl::params::{self, Hyperparams, ParamError, ParamSpec, ParamValue, float};
use crate::rl::seeding::{self, Rng, rng_from_json, rng_to_json};
use rand::RngExt;

crate::hyperparams! {
    /// Monte Carlo control's settings.
    pub struct ControlConfig;
    defaults: fn generic(env);
    specs: d;
    alpha: f64 = 0.0, float(0.0, 1.0), true,
        "step size α: 0 averages the returns (1/N(s,a), the book's algorithms); a constant α weights recent episodes more";
    gamma: f64 = 1.0, float(0.0, 1.0), true, "discount factor γ (the book's episodic tasks use 1)";
    epsilon: f64 = 0.1, float(0.0, 1.0), true,
        "mc-control: the chance of a uniformly random action (the policy is ε-soft, §5.4)";
    initial_q: f64 = 0.0, float(-1e6, 1e6), false, "the value every Q(s,a) starts at";
}

/// The control agents' defaults per environment: 100,000 episodes on Blackjack, 1,000
/// elsewhere; the generic settings everywhere.
pub const CONTROL_TUNED: &[Tuned] = &[Tuned {
    env: EnvMatch::Id("Blackjack-v1"),
    settings: &[],
    episodes: Some(100_000),
}];

impl ControlConfig {
    /// The defaults for an environment: the generic ones with [`CONTROL_TUNED`]'s row.
    pub fn for_env(env: &EnvInfo) -> Self {
        tuned_config(Self::generic(env), CONTROL_TUNED, env)
    }
}

/// Monte Carlo control; `EXPLORING_STARTS` picks Monte Carlo ES (`mc-es`) or ε-soft
/// (`mc-control`).
#[derive(Clone, Debug)]
pub struct McControl<const EXPLORING_STARTS: bool> {
    cfg: ControlConfig,
    info: EnvInfo,
    seed: u64,
    q: Vec<f64>,
    counts: Vec<u64>,
    /// π(s): the greedy action where s was updated, the starting policy elsewhere.
    policy: Vec<usize>,
    episode: Vec<Visit>,
    seen: Vec<bool>,
    rng: Rng,
    episodes: u64,
    last: Option<(ValueUpdate, usize, (usize, usize))>,
}

/// Monte Carlo ES (§5.3).
pub type McEs = McControl<true>;
/// On-policy first-visit Monte Carlo control with an ε-soft policy (§5.4).
pub type McEpsilonSoft = McControl<false>;

impl<const ES: bool> McControl<ES> {
    pub fn new(env: &EnvInfo, seed: u64) -> Self {
        Self::with_config(env, ControlConfig::for_env(env), seed)
    }

    pub fn with_config(env: &EnvInfo, cfg: ControlConfig, seed: u64) -> Self {
        let n = env.observation_space.n_states().unwrap_or(1);
        let a = env.n_actions.max(1);
        let policy = (0..n)
            .map(|s| if is_blackjack(env) { stick20(s) } else { 0 })
            .collect();
        Self {
            q: vec![cfg.initial_q; n * a],
            counts: vec![0; n * a],
            policy,
            episode: Vec::new(),
            seen: vec![false; n * a],
            rng: seeding::stream(seed, "explore"),
            episodes: 0,
            last: None,
            info: env.clone(),
            seed,
            cfg,
        }
    }

    fn env_info(&self) -> EnvInfo {
        self.info.clone()
    }

    fn apply_live_params(&mut self) {}

    pub fn q_table(&self) -> &[f64] {
        &self.q
    }

    /// π(s) for every state.
    pub fn policy(&self) -> &[usize] {
        &self.policy
    }

    fn row(&self, s: usize) -> &[f64] {
        let a = self.info.n_actions;
        &self.q[s * a..(s + 1) * a]
    }

    /// The best action by Q in `s`, ties to the lowest (π's rule), or at random with `rng`.
    fn argmax(&self, s: usize, rng: Option<&mut Rng>) -> usize {
        argmax(self.row(s), rng)
    }
}

impl<const ES: bool> EpisodeLearner for McControl<ES> {
    fn episode_mut(&mut self) -> &mut Vec<Visit> {
        &mut self.episode
    }

    /// The backward pass over a finished episode (module documentation).
    fn learn_from_episode(&mut self) -> Result<(), Diverged> {
        let a_count = self.info.n_actions;
        let pairs = self.episode.iter().map(|v| v.state * a_count + v.action);
        let first = first_visits(pairs, &mut self.seen);
        let mut g = 0.0;
        let mut updated = 0;
        for (t, visit) in self.episode.iter().enumerate().rev() {
            g = self.cfg.gamma * g + visit.reward;
            if !first[t] {
                continue;
            }
            let (s, cell) = (visit.state, visit.state * a_count + visit.action);
            self.counts[cell] += 1;
            let alpha = step_size(self.cfg.alpha, self.counts[cell]);
            let old = self.q[cell];
            self.q[cell] = old + alpha * (g - old);
            check_estimate("Q", self.q[cell], &self.counts)?;
            let before = self.policy[s];
            self.policy[s] = self.argmax(s, None);
            updated += 1;
            let update = ValueUpdate {
                state: s,
                old,
                new: self.q[cell],
                alpha,
                target: g,
                reward: visit.reward,
                next_value: None,
                gamma: self.cfg.gamma,
                count: self.counts[cell],
                steps: self.episode.len(),
                updated,
                terminated: true,
            };
            self.last = Some((update, visit.action, (before, self.policy[s])));
        }
        Ok(())
    }
}

/// The index of the largest value, ties to the lowest, or at random with `rng`.
fn argmax(row: &[f64], rng: Option<&mut Rng>) -> usize {
    let best = row.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let ties: Vec<usize> = (0..row.len()).filter(|&a| row[a] == best).collect();
    match rng {
        Some(rng) if ties.len() > 1 => ties[rng.random_range(0..ties.len())],
        _ => ties[0],
    }
}

impl<const ES: bool> McControl<ES>
where
    Self: Agent + Configured,
{
    pub fn load(json: &serde_json::Value, env: &EnvInfo) -> Result<Self, String> {
        let mut agent: Self = load_fresh(json, env)?;
        let q: Vec<f64> = saved_field(json, "agent", "q")?;
        let counts: Vec<u64> = saved_field(json, "agent", "counts")?;
        let policy: Vec<usize> = saved_field(json, "agent", "policy")?;
        let fits =
            q.len() == agent.q.len() && counts.len() == agent.q.len() && policy.len() == agent.policy.len();
        if !fits || q.iter().any(|x| !x.is_finite()) || policy.iter().any(|&a| a >= env.n_actions) {
            return Err("its tables do not fit this environment".to_string());
        }
        (agent.q, agent.counts, agent.policy) = (q, counts, policy);
        agent.episode = saved_field(json, "agent", "episode")?;
        agent.episodes = saved_field(json, "agent", "episodes")?;
        agent.rng = rng_from_json(&json["rng"])?;
        Ok(agent)
    }
}

crate::configured!(McControl<true>, ControlConfig, "mc-es");
crate::configured!(McControl<false>, ControlConfig, "mc-control");

impl<const ES: bool> Agent for McControl<ES>
where
    Self: Configured<Config = ControlConfig>,
{
    fn kind(&self) -> &'static str {
        Self::KIND
    }

    fn act(&mut self, obs: &Obs) -> usize {
        let s = state_of(obs);
        if ES {
            // The exploring start: the first action of an episode is uniformly random.
            if self.episode.is_empty() {
                self.rng.random_range(0..self.info.n_actions)
            } else {
                self.policy[s]
            }
        } else if self.rng.random::<f64>() < self.cfg.epsilon {
            self.rng.random_range(0..self.info.n_actions)
        } else {
            let a = self.info.n_actions;
            argmax(&self.q[s * a..(s + 1) * a], Some(&mut self.rng))
        }
    }

    fn greedy_action(&mut self, obs: &Obs, rng: &mut Rng) -> usize {
        let s = state_of(obs);
        if ES {
            self.policy[s]
        } else {
            self.argmax(s, Some(rng))
        }
    }

    fn observe(&mut self, e: &Experience) -> Result<Learned, Diverged> {
        self.observe_step(e)
    }

    fn end_episode(&mut self) {
        self.episodes += 1;
        self.episode.clear();
    }

    fn param_specs(&self) -> Vec<ParamSpec> {
        // Monte Carlo ES explores by its starts alone.
        let skip: &[&str] = if ES { &["epsilon"] } else { &[] };
        specs_without(self.defaults().specs(), skip)
    }

    fn param_values(&self) -> Vec<(&'static str, ParamValue)> {
        let names: Vec<&str> = self.param_specs().iter().map(|s| s.name).collect();
        let mut values = self.cfg.values();
        values.retain(|(n, _)| names.contains(n));
        values
    }

    fn set_param(&mut self, name: &str, value: &str) -> Result<ParamEffect, ParamError> {
        params::find(Self::KIND, &self.param_specs(), name)?;
        set_configured(self, name, value)
    }

    fn inspect(&mut self, obs: &Obs) -> AgentView {
        let s = state_of(obs);
        let a = self.info.n_actions;
        let state_values = (0..self.policy.len())
            .map(|s| self.row(s)[self.policy[s]])
            .collect();
        let probabilities = (0..a)
            .map(|b| {
                let greedy = f64::from(u8::from(b == self.policy[s]));
                if ES {
                    greedy
                } else {
                    self.cfg.epsilon / a as f64 + (1.0 - self.cfg.epsilon) * greedy
                }
            })
            .collect();
        let mut scalars = vec![("episodes", self.episodes as f64)];
        if !ES {
            scalars.push(("epsilon", self.cfg.epsilon));
        }
        AgentView {
            q_values: Some(self.row(s).to_vec()),
            probabilities: Some(probabilities),
            q_table: Some(self.q.clone()),
            state_values: Some(state_values),
            scalars,
        }
    }

    fn explain_last_update(&self) -> Option<Explanation> {
        let last = self.last.as_ref();
        if !self.episode.is_empty() {
            return Some(waiting(self.episode.len(), last.map(|(u, _, _)| u)));
        }
        last.map(|(u, action, improved)| q_explanation(u, *action, self.cfg.alpha, *improved))
    }

    fn default_budget(&self) -> Option<TrainingBudget> {
        Some(TrainingBudget::Episodes(tuned_episodes(
            CONTROL_TUNED,
            &self.info,
            1_000,
        )))
    }

    fn save(&self) -> serde_json::Value {
        let mut json = save_header(self);
        json["seed"] = self.seed.into();
        json["q"] = serde_json::json!(self.q);
        json["counts"] = serde_json::json!(self.counts);
        json["policy"] = serde_json::json!(self.policy);
        json["episode"] = serde_json::json!(self.episode);
        json["episodes"] = self.episodes.into();
        json["rng"] = rng_to_json(&self.rng);
        json
    }
}
