//! Agents: what acts in an environment and learns from what happens.
//!
//! Every agent owns its hyperparameters (listed as [`ParamSpec`](crate::rl::params::ParamSpec)s)
//! and its own random streams, seeded when it is made, so a run is the same every time for
//! the same seed.
//!
//! The folder's files, lowest first (each imports only files above it in this list):
//! - `agent.rs`: the [`Agent`] trait and the types it speaks in (experience, views,
//!   explanations, errors); `env_info.rs`: [`EnvInfo`], what an agent is told of its
//!   environment.
//! - `kind.rs`: one row of the table ([`AgentKind`]) and an agent's defaults per environment
//!   as data ([`Tuned`]).
//! - `common.rs`: helpers the agents share; `kit.rs`: what an agent's file declares itself
//!   with ([`kit::Configured`], `configured!`, `configured_agent!`, `hyperparams!`).
//! - one file or folder per agent (below);
//! - `table.rs`: [`AGENTS`], the one table, and [`make`] and [`load`] through it; it
//!   imports every agent and no agent imports it (`players.rs`, the built-in trained
//!   players, loads through it).
//!
//! Each agent is laid out the same way, in one file or, when it grows, in a folder with a
//! file per part: its algorithm (the struct and `impl Agent`), its config (a
//! `hyperparams!` struct, with its defaults per environment as a `Tuned` table its row
//! names), its explanation (`explain_last_update`: the update with its numbers) and its
//! save (`save` and `load`, continuing exactly). `q_learning/` and `mc_td/` are folders;
//! DQN keeps its config (`dqn_config.rs`) and its networks (`dqn_net.rs`) beside the
//! algorithm (`dqn.rs`); A2C and PPO share `actor_critic.rs`. Adding an agent is its file
//! and one row of [`AGENTS`] (CONTRIBUTING.md, "Adding an agent"); the agent contract test
//! (`tests/engine/agent_contract.rs`) then checks it with nothing more written.

mod agent;
mod env_info;
mod kind;

pub use agent::{
    Agent, AgentClone, AgentView, Diverged, Experience, Explanation, FilterMaps, Learned, MakeAgentError,
    ParamEffect, SAVE_VERSION, Term, TrainingBudget,
};
pub use env_info::EnvInfo;
pub use kind::{
    AgentKind, EnvMatch, Family, Fits, LoadFn, MakeFn, Tuned, tuned_config, tuned_episodes, tuned_for,
};

mod common;
pub mod kit;
pub use kit::params_json;

pub mod a2c;
mod actor_critic;
pub mod bandit;
pub mod dqn;
mod dqn_config;
pub mod dqn_net;
pub mod imitation;
// Issue 16: Monte Carlo and TD prediction and control (Sutton & Barto ch. 5-6).
pub mod mc_td;
pub mod ppo;
pub mod q_learning;
pub mod random;
pub mod reinforce;
pub mod saved_weights;

mod table;
pub use table::{AGENT_KINDS, AGENTS, family_of, kind, load, load_from, make, make_from, short_name};

pub mod players;
