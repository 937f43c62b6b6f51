//! The `Agent` trait and the types it speaks in: what an agent is to the rest of the
//! program, apart from the table of agents (`table.rs`) that makes and loads them.
//!
//! Every agent owns its hyperparameters (listed as [`ParamSpec`]s) and its own random
//! streams, seeded when it is made, so a run is the same every time for the same seed.

use crate::rl::env::Obs;
use crate::rl::params::{ParamError, ParamSpec, ParamValue};
use crate::rl::seeding::Rng;

/// One step of experience: `(s, a, r, s', terminated, truncated)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Experience {
    pub obs: Obs,
    pub action: usize,
    pub reward: f64,
    pub next_obs: Obs,
    pub terminated: bool,
    pub truncated: bool,
}

impl Experience {
    pub fn done(&self) -> bool {
        self.terminated || self.truncated
    }
}

/// What one `observe` learned, for metrics and charts.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Learned {
    /// The TD error of the update, where the agent has one.
    pub td_error: Option<f64>,
    /// The loss of a gradient step, where one was taken.
    pub loss: Option<f64>,
}

/// Training stopped because the numbers blew up (NaN, infinity, or values far beyond what
/// the rewards allow).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("diverged at step {step}: {what} — try a smaller {advice}")]
pub struct Diverged {
    pub step: u64,
    /// e.g. "loss is NaN", "|Q| reached 3.1e9, beyond 100·max|r|/(1−γ) = 1e4".
    pub what: String,
    /// The hyperparameter to lower, e.g. "learning_rate".
    pub advice: String,
}

/// One term of an update explanation: a symbol, what it stands for, and its value.
#[derive(Clone, Debug, PartialEq)]
pub struct Term {
    pub symbol: String,
    pub meaning: String,
    pub value: f64,
}

impl Term {
    pub fn new(symbol: &str, meaning: &str, value: f64) -> Self {
        Self {
            symbol: symbol.to_string(),
            meaning: meaning.to_string(),
            value,
        }
    }
}

/// The last learning step with its numbers, for the tutor's "update microscope".
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Explanation {
    /// The update rule in Unicode, e.g. `Q(s,a) ← Q(s,a) + α·[r + γ·max_a' Q(s',a') − Q(s,a)]`.
    pub formula: String,
    /// The symbols' values in the order they appear.
    pub terms: Vec<Term>,
    /// The same rule with the numbers substituted, e.g. `0.12 ← 0.10 + 0.1·[0 + 0.99·0.2 − 0.10]`.
    pub substituted: String,
    /// `(state, action)` cells the update read (tabular agents).
    pub cells_read: Vec<(usize, usize)>,
    /// The `(state, action)` cell the update wrote (tabular agents).
    pub cell_written: Option<(usize, usize)>,
    /// Remarks worth showing, e.g. "terminal: no bootstrap", "only the taken action's output is trained".
    pub notes: Vec<String>,
}

/// What the filters of a convolutional Q-network's first layer respond to on one board:
/// each filter's activation (after ReLU) at every position it is tried (8×8 on MinAtar's
/// 10×10 board; position `(r, c)` reads the 3×3 cells from `(r, c)` to `(r + 2, c + 2)`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FilterMaps {
    pub filters: usize,
    pub rows: usize,
    pub cols: usize,
    /// Filter by filter, each `rows × cols` row-major.
    pub values: Vec<f32>,
}

impl FilterMaps {
    /// Filter `filter`'s map, `rows × cols` row-major; `None` past the last filter.
    pub fn map(&self, filter: usize) -> Option<&[f32]> {
        let len = self.rows * self.cols;
        (filter < self.filters).then(|| &self.values[filter * len..(filter + 1) * len])
    }
}

/// What the agent shows of itself for a given observation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AgentView {
    /// Q-values (or action preferences) of the observed state, one per action.
    pub q_values: Option<Vec<f64>>,
    /// Action probabilities of the observed state (policy-gradient agents, ε-greedy).
    pub probabilities: Option<Vec<f64>>,
    /// The whole Q-table, row-major `n_states × n_actions` (tabular agents).
    pub q_table: Option<Vec<f64>>,
    /// Scalars worth showing: `("epsilon", 0.3)`, `("loss", 0.02)`, `("alpha", 0.1)`.
    pub scalars: Vec<(&'static str, f64)>,
    /// The estimated value of every state, `V(s)` (the prediction agents; Monte Carlo
    /// control shows `Q(s, π(s))`).
    pub state_values: Option<Vec<f64>>,
}

/// What changing a hyperparameter did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamEffect {
    /// Took effect at once; learning continues.
    Live,
    /// Needs the agent rebuilt (e.g. the network's hidden sizes): learning restarts.
    Restart,
}

/// A training length.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrainingBudget {
    Episodes(usize),
    Steps(u64),
}

/// A copy of a boxed agent: what lets a training session keep its best network so far
/// (a checkpoint) while training goes on. Every `Clone` agent has it.
pub trait AgentClone {
    fn clone_agent(&self) -> Box<dyn Agent>;
}

impl<T: Agent + Clone + 'static> AgentClone for T {
    fn clone_agent(&self) -> Box<dyn Agent> {
        Box::new(self.clone())
    }
}

impl Clone for Box<dyn Agent> {
    fn clone(&self) -> Self {
        self.clone_agent()
    }
}

/// An agent that acts and learns.
pub trait Agent: Send + AgentClone {
    /// The agent's id on the command line (`q-learning`, `dqn`).
    fn kind(&self) -> &'static str;

    /// The action to take while training (may explore), from the agent's own stream.
    fn act(&mut self, obs: &Obs) -> usize;

    /// The greedy action, ties broken with `rng` (the evaluator's stream). It must not
    /// learn or advance the agent's own streams.
    fn greedy_action(&mut self, obs: &Obs, rng: &mut Rng) -> usize;

    /// Learns from one step of experience.
    fn observe(&mut self, experience: &Experience) -> Result<Learned, Diverged>;

    /// Called when an episode ends (schedules advance here).
    fn end_episode(&mut self) {}

    /// The hyperparameters this agent takes.
    fn param_specs(&self) -> Vec<ParamSpec>;

    /// The current value of every hyperparameter, in `param_specs` order.
    fn param_values(&self) -> Vec<(&'static str, ParamValue)>;

    /// Changes a hyperparameter (validated against its spec).
    fn set_param(&mut self, name: &str, value: &str) -> Result<ParamEffect, ParamError>;

    /// What the agent shows for an observation (Q-values, probabilities, the table).
    fn inspect(&mut self, obs: &Obs) -> AgentView;

    /// The last update with its numbers, if it has learned anything yet.
    fn explain_last_update(&self) -> Option<Explanation> {
        None
    }

    /// What each convolution filter responds to on `obs` (agents whose network reads an
    /// image); `None` for every other agent.
    fn filter_maps(&mut self, _obs: &Obs) -> Option<FilterMaps> {
        None
    }

    /// How long `rltutor run` trains this agent when given no `--episodes`/`--steps`
    /// (chosen for the environment it was made for); `None`: the caller decides.
    fn default_budget(&self) -> Option<TrainingBudget> {
        None
    }

    /// How often (in env steps) `rltutor run` should check, with a greedy evaluation of its
    /// own seeds, whether the agent has solved the environment, and stop training once it
    /// has: a cure for the catastrophic forgetting of neural agents, which can
    /// reach the threshold and then lose it again. `None` (tabular agents): train the
    /// whole budget.
    fn solved_check_every(&self) -> Option<u64> {
        None
    }

    /// Per-episode numbers for `run --json` and the charts (`epsilon`, `loss`, ...).
    fn episode_report(&self) -> Vec<(&'static str, f64)> {
        Vec::new()
    }

    /// Everything needed to continue exactly where it is: hyperparameters, tables or
    /// weights, counters, random-stream state (versioned JSON).
    fn save(&self) -> serde_json::Value;
}

/// Why an agent could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MakeAgentError {
    /// `agents` lists the known ids (the table's, which this file cannot name).
    #[error("unknown agent `{kind}`{suggestion}; agents are: {agents}")]
    UnknownAgent {
        kind: String,
        suggestion: String,
        agents: String,
    },
    #[error(transparent)]
    Param(#[from] ParamError),
    #[error("agent `{kind}` cannot run on `{env}`: {why}")]
    Unsupported { kind: String, env: String, why: String },
}

/// The version of the save files [`Agent::save`] writes. Version 1 wrote random-stream
/// states in a hand-made form (hex seed, numbers as strings); version 2 writes them in
/// rand_chacha's serde form.
pub const SAVE_VERSION: u64 = 2;
