//! Agents: what acts in an environment and learns from what happens.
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

pub mod a2c;
mod actor_critic;
pub mod bandit;
mod common;

/// The agent kit: what an agent's file uses to declare its hyperparameters once and get
/// its `kind`, `param_specs`, `param_values`, `set_param`, the start of its `load` and
/// the header of its `save` from them (CONTRIBUTING.md, "Adding an agent").
pub mod kit {
    pub use super::common::{Configured, load_fresh, save_header, saved_field, saved_mlp, set_configured};
    pub use crate::{configured, configured_agent, hyperparams};
    /// The save files' JSON, for the macros.
    pub use serde_json;
}
pub mod dqn;
pub mod dqn_net;
pub mod imitation;
// Issue 16: Monte Carlo and TD prediction and control (Sutton & Barto ch. 5-6).
pub mod mc_td;
pub mod players;
pub mod ppo;
pub mod q_learning;
pub mod random;
pub mod reinforce;
pub mod saved_weights;

/// An agent's hyperparameters as a JSON object `{name: value}`, for its save file.
pub fn params_json(agent: &dyn Agent) -> serde_json::Value {
    let params: serde_json::Map<String, serde_json::Value> = agent
        .param_values()
        .into_iter()
        .map(|(name, value)| (name.to_string(), value.to_json()))
        .collect();
    serde_json::Value::Object(params)
}

/// One kind of agent: its id, what it is, and how to make or restore one.
#[derive(Clone, Copy)]
pub struct AgentKind {
    /// The id `run --agent` and lesson files use.
    pub id: &'static str,
    /// One line: what it is.
    pub summary: &'static str,
    make: MakeFn,
    load: LoadFn,
}

/// Makes an agent with its defaults for an environment, seeded.
type MakeFn = fn(&EnvInfo, u64) -> Result<Box<dyn Agent>, MakeAgentError>;
/// Restores an agent from its save file (already checked and migrated to the current version).
type LoadFn = fn(&serde_json::Value, &EnvInfo) -> Result<Box<dyn Agent>, String>;

fn boxed<A: Agent + 'static, E>(agent: Result<A, E>) -> Result<Box<dyn Agent>, E> {
    agent.map(|a| Box::new(a) as Box<dyn Agent>)
}

fn make_configured<A: Agent + kit::Configured + 'static>(
    env: &EnvInfo,
    seed: u64,
) -> Result<Box<dyn Agent>, MakeAgentError> {
    Ok(Box::new(A::fresh(env, seed)))
}

fn load_configured<A: Agent + kit::Configured + 'static>(
    json: &serde_json::Value,
    env: &EnvInfo,
) -> Result<Box<dyn Agent>, String> {
    boxed(A::load_saved(json, env))
}

impl AgentKind {
    /// The row of an agent built with the kit ([`kit::Configured`]): its id is its `KIND`,
    /// it is made with its defaults and restored by its `load`.
    pub const fn configured<A: Agent + kit::Configured + 'static>(summary: &'static str) -> Self {
        Self {
            id: A::KIND,
            summary,
            make: make_configured::<A>,
            load: load_configured::<A>,
        }
    }
}

/// The row of an agent whose type makes itself with `make(env, seed)` and restores itself
/// with `load(json, env)` (the Monte Carlo and TD agents).
macro_rules! inherent_row {
    ($id:literal, $summary:literal, $agent:ty) => {
        AgentKind {
            id: $id,
            summary: $summary,
            make: |env, seed| boxed(<$agent>::make(env, seed)),
            load: |json, env| boxed(<$agent>::load(json, env)),
        }
    };
}

/// Every agent `run --agent` and lessons accept, in the order they are listed.
pub const AGENTS: &[AgentKind] = &[
    AgentKind {
        id: "random",
        summary: "uniformly random actions; learns nothing",
        make: |env, seed| boxed(Ok(random::RandomAgent::new(env, seed))),
        load: |json, env| boxed(random::RandomAgent::load(json, env)),
    },
    AgentKind {
        id: "q-learning",
        summary: "tabular Q-learning with ε-greedy exploration",
        make: |env, seed| boxed(q_learning::TabularQ::new(q_learning::Rule::QLearning, env, seed)),
        load: |json, env| boxed(q_learning::TabularQ::load(q_learning::Rule::QLearning, json, env)),
    },
    AgentKind {
        id: "sarsa",
        summary: "tabular SARSA with ε-greedy exploration",
        make: |env, seed| boxed(q_learning::TabularQ::new(q_learning::Rule::Sarsa, env, seed)),
        load: |json, env| boxed(q_learning::TabularQ::load(q_learning::Rule::Sarsa, json, env)),
    },
    // Issue 16 (bandits, cliff walking): Expected SARSA, Double Q-learning, the bandit agent.
    AgentKind {
        id: "expected-sarsa",
        summary: "tabular Expected SARSA: the next state's value under the ε-greedy policy",
        make: |env, seed| {
            boxed(q_learning::TabularQ::new(
                q_learning::Rule::ExpectedSarsa,
                env,
                seed,
            ))
        },
        load: |json, env| {
            boxed(q_learning::TabularQ::load(
                q_learning::Rule::ExpectedSarsa,
                json,
                env,
            ))
        },
    },
    AgentKind {
        id: "double-q-learning",
        summary: "tabular Double Q-learning: two tables, each valued by the other (no maximisation bias)",
        make: |env, seed| boxed(q_learning::TabularQ::new(q_learning::Rule::DoubleQ, env, seed)),
        load: |json, env| boxed(q_learning::TabularQ::load(q_learning::Rule::DoubleQ, json, env)),
    },
    AgentKind::configured::<bandit::BanditAgent>(
        "the bandit methods of Sutton & Barto ch. 2: ε-greedy, optimistic, UCB, gradient (--set method=…)",
    ),
    // (end of issue 16's bandits block)
    AgentKind::configured::<dqn::DqnAgent>("deep Q-learning with a replay buffer and a target network"),
    AgentKind::configured::<reinforce::ReinforceAgent>("Monte-Carlo policy gradient, one update per episode"),
    AgentKind::configured::<a2c::A2cAgent>("advantage actor-critic on n-step returns"),
    AgentKind::configured::<ppo::PpoAgent>(
        "proximal policy optimisation with GAE(λ) and a clipped surrogate",
    ),
    AgentKind::configured::<imitation::ImitationAgent>(
        "a classifier trained on the lucky games of a random player",
    ),
    // Issue 16: Monte Carlo and TD (Sutton & Barto chapters 5 and 6), discrete states only.
    inherent_row!(
        "mc-prediction",
        "Monte Carlo prediction of a fixed policy's V, first-visit or every-visit (S&B §5.1)",
        mc_td::prediction::McPrediction
    ),
    inherent_row!(
        "td0",
        "TD(0) prediction of a fixed policy's V (S&B §6.1)",
        mc_td::prediction::Td0
    ),
    inherent_row!(
        "mc-es",
        "Monte Carlo control with exploring starts (S&B §5.3)",
        mc_td::control::McEs
    ),
    inherent_row!(
        "mc-control",
        "on-policy first-visit Monte Carlo control, ε-soft (S&B §5.4)",
        mc_td::control::McEpsilonSoft
    ),
];

/// The ids of [`AGENTS`], in order.
pub const AGENT_KINDS: &[&str] = &{
    let mut ids = [""; AGENTS.len()];
    let mut i = 0;
    while i < AGENTS.len() {
        ids[i] = AGENTS[i].id;
        i += 1;
    }
    ids
};

/// The kind with this id (case-insensitive).
pub fn kind(id: &str) -> Option<&'static AgentKind> {
    AGENTS.iter().find(|k| k.id.eq_ignore_ascii_case(id))
}

/// Everything an agent needs to know about the environment to be built.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvInfo {
    pub id: String,
    pub observation_space: crate::rl::env::ObservationSpace,
    pub n_actions: usize,
    /// The largest |reward| the environment gives, for divergence checks (None: unknown).
    pub max_abs_reward: Option<f64>,
    /// `(rows, columns, channels)` when observations are images ([`Env::image_shape`](crate::rl::env::Env::image_shape)).
    pub image: Option<(usize, usize, usize)>,
    /// How many actions each state allows when the states differ
    /// ([`Env::legal_actions`](crate::rl::env::Env::legal_actions)); `None`: all of them.
    pub legal_actions: Option<Vec<usize>>,
}

impl EnvInfo {
    /// What an agent keeps of its environment to rebuild itself: the spaces, no id.
    pub fn spaces(
        observation_space: &crate::rl::env::ObservationSpace,
        n_actions: usize,
        max_abs_reward: Option<f64>,
    ) -> Self {
        Self {
            id: String::new(),
            observation_space: observation_space.clone(),
            n_actions,
            max_abs_reward,
            image: None,
            legal_actions: None,
        }
    }

    /// The same, with observations that are images of `image` (rows, columns, channels).
    pub fn with_image(self, image: Option<(usize, usize, usize)>) -> Self {
        Self { image, ..self }
    }

    /// How many actions `state` allows (they are `0..legal_in(state)`).
    pub fn legal_in(&self, state: usize) -> usize {
        self.legal_actions
            .as_ref()
            .and_then(|k| k.get(state).copied())
            .unwrap_or(self.n_actions)
    }

    pub fn of(env: &dyn crate::rl::env::Env) -> Self {
        let max_abs_reward = env.tabular().map(|m| {
            (0..m.n_states())
                .flat_map(|s| (0..m.n_actions()).map(move |a| (s, a)))
                .flat_map(|(s, a)| m.outcomes(s, a).iter().map(|t| t.reward.abs()))
                .fold(0.0, f64::max)
        });
        Self {
            id: env.id().to_string(),
            observation_space: env.observation_space(),
            n_actions: env.n_actions(),
            max_abs_reward: max_abs_reward.or(Some(1.0)),
            image: env.image_shape(),
            legal_actions: env.legal_actions().map(<[usize]>::to_vec),
        }
    }
}

/// Why an agent could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MakeAgentError {
    #[error("unknown agent `{kind}`{suggestion}; agents are: {}", AGENT_KINDS.join(", "))]
    UnknownAgent { kind: String, suggestion: String },
    #[error(transparent)]
    Param(#[from] ParamError),
    #[error("agent `{kind}` cannot run on `{env}`: {why}")]
    Unsupported { kind: String, env: String, why: String },
}

/// The agents that choose, maximise and average over the legal actions of each state, the
/// only ones that may run where states differ in their actions (MaxBias).
pub const LEGAL_ACTION_AGENTS: &[&str] = &[
    "random",
    "q-learning",
    "sarsa",
    "expected-sarsa",
    "double-q-learning",
];

/// Refuses an agent that would take any action anywhere on an environment whose states
/// allow different actions.
fn check_legal_actions(kind: &str, env: &EnvInfo) -> Result<(), MakeAgentError> {
    if env.legal_actions.is_none() || LEGAL_ACTION_AGENTS.iter().any(|k| k.eq_ignore_ascii_case(kind)) {
        return Ok(());
    }
    Err(MakeAgentError::Unsupported {
        kind: kind.to_string(),
        env: env.id.clone(),
        why: format!(
            "its states allow different actions, and only {} keep to each state's own",
            LEGAL_ACTION_AGENTS.join(", ")
        ),
    })
}

/// Makes an agent by id, applies `settings` (`name=value` pairs, validated), and seeds
/// its streams from `seed`.
pub fn make(
    kind: &str,
    env: &EnvInfo,
    settings: &[(String, String)],
    seed: u64,
) -> Result<Box<dyn Agent>, MakeAgentError> {
    make_from(AGENTS, kind, env, settings, seed)
}

/// [`make`] from another table than [`AGENTS`] (a test's, with a toy agent's row).
pub fn make_from(
    table: &[AgentKind],
    kind: &str,
    env: &EnvInfo,
    settings: &[(String, String)],
    seed: u64,
) -> Result<Box<dyn Agent>, MakeAgentError> {
    let Some(agent_kind) = table.iter().find(|k| k.id.eq_ignore_ascii_case(kind)) else {
        return Err(MakeAgentError::UnknownAgent {
            kind: kind.to_string(),
            suggestion: crate::rl::params::did_you_mean(kind, AGENT_KINDS),
        });
    };
    check_legal_actions(agent_kind.id, env)?;
    let mut agent = (agent_kind.make)(env, seed)?;
    for (name, value) in settings {
        agent.set_param(name, value)?;
    }
    Ok(agent)
}

/// The version of the save files [`Agent::save`] writes. Version 1 wrote random-stream
/// states in a hand-made form (hex seed, numbers as strings); version 2 writes them in
/// rand_chacha's serde form.
pub const SAVE_VERSION: u64 = 2;

/// A version-1 save file in the current form: its random-stream states rewritten.
fn migrate_v1(json: &serde_json::Value) -> Result<serde_json::Value, String> {
    let mut json = json.clone();
    let rng = &mut json["rng"];
    // Tabular and random agents saved one stream as `rng`, neural ones named streams.
    if rng.get("seed").is_some() {
        *rng = crate::rl::seeding::rng_json_from_v1(rng)?;
    } else if let Some(streams) = rng.as_object_mut() {
        for (name, state) in streams.iter_mut() {
            *state = crate::rl::seeding::rng_json_from_v1(state).map_err(|e| format!("`rng.{name}`: {e}"))?;
        }
    }
    json["version"] = SAVE_VERSION.into();
    Ok(json)
}

/// Restores an agent saved with [`Agent::save`] for the environment `env`, dispatching on
/// its `kind`. The loaded agent acts and continues exactly as the saved one would have
/// (tables, counters, hyperparameters and random-stream positions are all restored).
/// The error says what is wrong with the file.
pub fn load(json: &serde_json::Value, env: &EnvInfo) -> Result<Box<dyn Agent>, String> {
    load_from(AGENTS, json, env)
}

/// [`load`] from another table than [`AGENTS`].
pub fn load_from(
    table: &[AgentKind],
    json: &serde_json::Value,
    env: &EnvInfo,
) -> Result<Box<dyn Agent>, String> {
    if json["format"] != "rltutor-agent" {
        return Err("it is not an rltutor agent file (no `\"format\": \"rltutor-agent\"`)".to_string());
    }
    let migrated;
    let json = match json["version"].as_u64() {
        Some(SAVE_VERSION) => json,
        Some(1) => {
            migrated = migrate_v1(json)?;
            &migrated
        }
        _ => {
            return Err(format!(
                "it has format version {}, and this rltutor reads versions 1 and {SAVE_VERSION}",
                json["version"]
            ));
        }
    };
    let kind = json["kind"].as_str().ok_or("it names no agent `kind`")?;
    saved_weights::refuse_unusable(json)?;
    let agent_kind = table.iter().find(|k| k.id == kind).ok_or_else(|| {
        format!(
            "it holds a `{kind}` agent, which this rltutor cannot load; loadable agents: {}",
            AGENT_KINDS.join(", ")
        )
    })?;
    check_legal_actions(agent_kind.id, env).map_err(|e| e.to_string())?;
    (agent_kind.load)(json, env)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn envs() -> Vec<EnvInfo> {
        ["CartPole-v1", "Taxi-v3"]
            .iter()
            .map(|id| EnvInfo::of(crate::rl::envs::make(id, &[]).unwrap().as_ref()))
            .collect()
    }

    /// Every declared hyperparameter takes its own default back (so its kind fits its
    /// type), and the values come in the specs' order.
    #[test]
    fn every_hyperparameter_takes_its_default() {
        for env in envs() {
            for kind in AGENTS {
                let Ok(mut agent) = make(kind.id, &env, &[], 1) else {
                    continue;
                };
                let specs = agent.param_specs();
                let names: Vec<&str> = agent.param_values().iter().map(|(n, _)| *n).collect();
                assert_eq!(
                    names,
                    specs.iter().map(|s| s.name).collect::<Vec<_>>(),
                    "{}",
                    kind.id
                );
                for spec in &specs {
                    agent
                        .set_param(spec.name, &spec.default.to_string())
                        .unwrap_or_else(|e| panic!("{} {}: {e}", kind.id, spec.name));
                    let value = agent.param_values().into_iter().find(|(n, _)| *n == spec.name);
                    assert_eq!(
                        value.map(|(_, v)| v),
                        Some(spec.default.clone()),
                        "{} {}",
                        kind.id,
                        spec.name
                    );
                }
            }
        }
    }

    #[test]
    fn the_table_names_each_agent_once_and_makes_it() {
        for (i, kind) in AGENTS.iter().enumerate() {
            assert_eq!(AGENT_KINDS[i], kind.id);
            // Each makes on CartPole or, if it needs discrete states, on Taxi.
            let made = envs().iter().find_map(|env| make(kind.id, env, &[], 0).ok());
            assert_eq!(made.map(|a| a.kind()), Some(kind.id));
        }
        let mut ids = AGENT_KINDS.to_vec();
        ids.dedup();
        assert_eq!(ids.len(), AGENTS.len());
    }
}
