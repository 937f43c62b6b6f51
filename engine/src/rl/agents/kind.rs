//! One row of the agent table: everything the rest of the program asks about a kind of
//! agent, and the agent's defaults per environment as data (read by its own config
//! constructor, so this file imports no agent).

use super::{Agent, EnvInfo, MakeAgentError};
use crate::rl::env::ObservationSpace;
use crate::rl::params::{self, Hyperparams};

/// Makes an agent with its defaults for an environment, seeded.
pub type MakeFn = fn(&EnvInfo, u64) -> Result<Box<dyn Agent>, MakeAgentError>;
/// Restores an agent from its save file (already checked and migrated to the current version).
pub type LoadFn = fn(&serde_json::Value, &EnvInfo) -> Result<Box<dyn Agent>, String>;

/// One kind of agent: its id, what it is, where it runs, how it is tuned and how to make or
/// restore one. Every row of [`AGENTS`](super::AGENTS) is written this one way.
#[derive(Clone, Copy)]
pub struct AgentKind {
    /// The id `run --agent` and lesson files use.
    pub id: &'static str,
    /// One line: what it is.
    pub summary: &'static str,
    /// A shorter name for narrow columns (the tutor's comparison); `None`: the id.
    pub short: Option<&'static str>,
    /// The families the tutor's comparison view offers it in, each with its place there.
    pub families: &'static [(Family, u8)],
    /// Whether it chooses, maximises and averages over each state's own legal actions: only
    /// such agents may run where states differ in their actions (MaxBias).
    pub legal_actions: bool,
    /// The environments it can be made for (`make` refuses the others).
    pub fits: Fits,
    /// Its defaults on particular environments, the first matching row winning; elsewhere
    /// its generic ones.
    pub tuned: &'static [Tuned],
    pub make: MakeFn,
    pub load: LoadFn,
}

impl AgentKind {
    /// The name for narrow columns: [`short`](Self::short), else the id.
    pub fn short_name(&self) -> &'static str {
        self.short.unwrap_or(self.id)
    }
}

/// A group of agents that learn the same kind of problem, compared side by side in the
/// tutor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// Tables of action values learned step by step.
    Tabular,
    /// Neural networks.
    Neural,
}

/// The environments an agent can be made for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fits {
    /// Any (the agent may still refuse a shape it cannot handle, saying why).
    Any,
    /// Only discrete states with at least one action: it learns a table of values.
    DiscreteStates,
}

impl Fits {
    /// Refuses an environment outside these, naming the agent `kind` and why.
    pub fn check(self, kind: &str, env: &EnvInfo) -> Result<(), MakeAgentError> {
        let fits = match self {
            Fits::Any => true,
            Fits::DiscreteStates => {
                matches!(env.observation_space, ObservationSpace::Discrete(_)) && env.n_actions > 0
            }
        };
        if fits {
            return Ok(());
        }
        Err(MakeAgentError::Unsupported {
            kind: kind.to_string(),
            env: env.id.clone(),
            why: "it learns a table of values and needs discrete states and actions (e.g. Blackjack-v1, RandomWalk-5, FrozenLake-v1)".to_string(),
        })
    }
}

/// An agent's defaults on some environments: the settings (as `--set` writes them) that
/// replace its generic ones there, and the episodes `run` trains for there when given no
/// budget.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tuned {
    pub env: EnvMatch,
    pub settings: &'static [(&'static str, &'static str)],
    /// `None`: the agent's generic budget.
    pub episodes: Option<usize>,
}

/// Which environments a [`Tuned`] row is for. Ids compare in any case.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EnvMatch {
    /// The environment with this id.
    Id(&'static str),
    /// Every environment whose id starts with this: all versions and variants of one
    /// (`"CliffWalking"`: CliffWalking-v1 and CliffWalkingSlippery-v1).
    IdStart(&'static str),
    /// Those of `IdStart(id_start)` with more than `states` states (a larger map).
    Larger { id_start: &'static str, states: usize },
    /// Every environment with continuous (vector) observations.
    Continuous,
    /// Every environment whose observations are images.
    Images,
}

impl EnvMatch {
    pub fn matches(self, env: &EnvInfo) -> bool {
        let starts = |prefix: &str| {
            env.id
                .get(..prefix.len())
                .is_some_and(|head| head.eq_ignore_ascii_case(prefix))
        };
        match self {
            EnvMatch::Id(id) => env.id.eq_ignore_ascii_case(id),
            EnvMatch::IdStart(prefix) => starts(prefix),
            EnvMatch::Larger { id_start, states } => {
                starts(id_start) && env.observation_space.n_states().is_some_and(|n| n > states)
            }
            EnvMatch::Continuous => matches!(env.observation_space, ObservationSpace::Box { .. }),
            EnvMatch::Images => env.image.is_some(),
        }
    }
}

/// The first row of `table` for `env`.
pub fn tuned_for<'a>(table: &'a [Tuned], env: &EnvInfo) -> Option<&'a Tuned> {
    table.iter().find(|row| row.env.matches(env))
}

/// `generic` with the settings of `table`'s row for `env` applied, each parsed and checked
/// by its spec as `--set` would be.
pub fn tuned_config<C: Hyperparams>(generic: C, table: &[Tuned], env: &EnvInfo) -> C {
    let mut config = generic;
    if let Some(row) = tuned_for(table, env) {
        let specs = config.specs();
        for (name, text) in row.settings {
            params::set_in("tuned", &mut config, &specs, name, text)
                .unwrap_or_else(|e| panic!("the tuned default {name}={text} on {}: {e}", env.id));
        }
    }
    config
}

/// The episodes of `table`'s row for `env`, else `generic`.
pub fn tuned_episodes(table: &[Tuned], env: &EnvInfo, generic: usize) -> usize {
    tuned_for(table, env)
        .and_then(|row| row.episodes)
        .unwrap_or(generic)
}
