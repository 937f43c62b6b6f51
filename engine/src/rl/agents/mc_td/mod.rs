//! Learning values from sampled experience, Sutton & Barto 2nd ed. chapters 5 and 6:
//! Monte Carlo prediction (first-visit and every-visit, §5.1), TD(0) prediction (§6.1),
//! Monte Carlo control with exploring starts (§5.3) and on-policy first-visit ε-soft
//! control (§5.4).
//!
//! They work on environments with discrete states. The prediction agents estimate `V` of a
//! fixed policy ([`Policy`]): Blackjack's "stick on 20 or 21" (Example 5.1) or the uniformly
//! random one (the random walk of Example 6.2); the control agents estimate `Q` and improve
//! their policy from it. Their rows refuse environments without discrete states
//! ([`Fits::DiscreteStates`](crate::rl::agents::Fits::DiscreteStates)).
//!
//! The files: this one what all four share, `prediction.rs` and `control.rs` the agents
//! (algorithm, config and defaults per environment, save), `explain.rs` their updates with
//! their numbers.

pub mod control;
mod explain;
pub mod prediction;

pub use control::CONTROL_TUNED;
pub use prediction::PREDICTION_TUNED;

use super::{Diverged, EnvInfo, Experience, Learned};
use crate::rl::env::Obs;
use crate::rl::envs::{blackjack, random_walk};
use crate::rl::params::ParamSpec;
use crate::rl::seeding::Rng;
use rand::RngExt;

crate::rl::params::named_choices! {
    /// The policy a prediction agent follows and evaluates.
    pub enum Policy {
        /// Every action equally likely.
        Random = "random",
        /// Blackjack: stick on 20 or 21, hit otherwise (Example 5.1).
        Stick20 = "stick20",
    }
}

impl Policy {
    /// The action in `state`.
    pub fn action(self, state: usize, n_actions: usize, rng: &mut Rng) -> usize {
        match self {
            Self::Random => rng.random_range(0..n_actions),
            Self::Stick20 => stick20(state),
        }
    }
}

/// Blackjack's Example 5.1 policy: stick on a sum of 20 or 21.
pub fn stick20(state: usize) -> usize {
    if blackjack::decode(state).0 >= 20 {
        blackjack::STICK
    } else {
        blackjack::HIT
    }
}

crate::rl::params::named_choices! {
    /// Whether `visits` counts every occurrence of a state in an episode or only the first.
    pub enum Visits {
        First = "first",
        Every = "every",
    }
}

/// Blackjack, whose own policy, states and exact values the agents know (their defaults
/// per environment are the `Tuned` tables, not these tests).
pub fn is_blackjack(env: &EnvInfo) -> bool {
    env.id.eq_ignore_ascii_case("Blackjack-v1")
}

/// The random walk of Example 6.2, whose end states are terminal and whose true values
/// are known.
fn is_walk(env: &EnvInfo) -> bool {
    env.id.eq_ignore_ascii_case("RandomWalk-5")
}

/// A state's table row (0 for an observation of the wrong kind: the agents refuse
/// continuous environments when made).
fn state_of(obs: &Obs) -> usize {
    obs.as_discrete().unwrap_or(0)
}

/// The states whose errors a figure averages: the walk's letters (Example 6.2), Blackjack's
/// 200 states of Figure 5.1 (sum 12–21, dealer A–10, usable ace or not).
pub fn scored_states(env: &EnvInfo) -> Vec<usize> {
    if is_blackjack(env) {
        let mut states = Vec::with_capacity(200);
        for usable in [false, true] {
            for sum in 12..=21 {
                states.extend((1..=10).map(|dealer| blackjack::encode(sum, dealer, usable)));
            }
        }
        states
    } else {
        let n = env.observation_space.n_states().unwrap_or(0);
        (1..n.saturating_sub(1)).collect()
    }
}

/// The exact values of `policy` with discount `gamma` where they are known: the random
/// walk's closed form (random policy, γ = 1) and Blackjack's by policy evaluation on its
/// table (default rules). `None` elsewhere.
pub fn true_values(env: &EnvInfo, policy: Policy, gamma: f64) -> Option<Vec<f64>> {
    if is_walk(env) && policy == Policy::Random && gamma == 1.0 {
        let states = env.observation_space.n_states()? - 2;
        return Some(random_walk::true_values(&random_walk::Walk::book(states)));
    }
    if !is_blackjack(env) {
        return None;
    }
    let model = blackjack::model();
    let mut v = vec![0.0; model.n_states()];
    // Every hit raises the sum, so a hand lasts at most 21 steps: 32 sweeps are exact.
    for _ in 0..32 {
        for s in 0..model.n_states() {
            v[s] = match policy {
                Policy::Stick20 => model.backup(s, stick20(s), gamma, &v),
                Policy::Random => 0.5 * model.backup(s, 0, gamma, &v) + 0.5 * model.backup(s, 1, gamma, &v),
            };
        }
    }
    Some(v)
}

/// The root-mean-square error of `estimates` against `truth` over `states`.
pub fn rms_error(estimates: &[f64], truth: &[f64], states: &[usize]) -> f64 {
    let sum: f64 = states.iter().map(|&s| (estimates[s] - truth[s]).powi(2)).sum();
    (sum / states.len().max(1) as f64).sqrt()
}

/// One step of an episode as Monte Carlo keeps it: `S_t`, `A_t`, `R_{t+1}`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Visit {
    pub state: usize,
    pub action: usize,
    pub reward: f64,
}

impl Visit {
    pub fn of(e: &Experience) -> Self {
        Self {
            state: state_of(&e.obs),
            action: e.action,
            reward: e.reward,
        }
    }
}

/// A Monte Carlo agent: it stores an episode's steps and learns from them when it ends,
/// because the return G_t is known only then.
trait EpisodeLearner {
    fn episode_mut(&mut self) -> &mut Vec<Visit>;
    /// The backward pass over the finished episode.
    fn learn_from_episode(&mut self) -> Result<(), Diverged>;

    /// `Agent::observe`: store the step; at the episode's end learn from it and start afresh.
    fn observe_step(&mut self, e: &Experience) -> Result<Learned, Diverged> {
        self.episode_mut().push(Visit::of(e));
        if !e.done() {
            return Ok(Learned::default());
        }
        let result = self.learn_from_episode();
        self.episode_mut().clear();
        result.map(|()| Learned::default())
    }
}

/// For each step of an episode, whether it is the first visit of its key (a state, or a
/// state-action pair) in the episode: `seen` is scratch space as long as the key range,
/// all `false` on entry and on exit.
fn first_visits(keys: impl Iterator<Item = usize> + Clone, seen: &mut [bool]) -> Vec<bool> {
    let first = keys
        .clone()
        .map(|k| !std::mem::replace(&mut seen[k], true))
        .collect();
    for k in keys {
        seen[k] = false;
    }
    first
}

/// The specs without those the agent does not take.
fn specs_without(mut specs: Vec<ParamSpec>, skip: &[&str]) -> Vec<ParamSpec> {
    specs.retain(|s| !skip.contains(&s.name));
    specs
}

/// An estimate (`V` or `Q`, named by `table`) that is still finite and sane; else training
/// has diverged after `counts`' updates, and lowering `alpha` helps.
fn check_estimate(table: &str, value: f64, counts: &[u64]) -> Result<(), Diverged> {
    if value.is_finite() && value.abs() < 1e12 {
        Ok(())
    } else {
        Err(Diverged {
            step: counts.iter().sum(),
            what: format!("{table} reached {value:e}"),
            advice: "alpha".to_string(),
        })
    }
}

/// The step size of an update: `1/N` (a sample average) when `alpha` is 0, else `alpha`.
fn step_size(alpha: f64, count: u64) -> f64 {
    if alpha > 0.0 { alpha } else { 1.0 / count as f64 }
}
