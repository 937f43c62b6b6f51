//! The engine's tests: environments against Gymnasium, the network library's maths,
//! planners against the textbooks, and every agent learning. One binary, so the crate is
//! linked once (see CONTRIBUTING.md).

#[path = "../support/mod.rs"]
mod support;

#[path = "../../../examples/support/driver.rs"]
mod driver;

mod a2c_cartpole;
mod agent_contract;
mod agent_faults;
mod cliff_and_bandit;
mod compare_runs;
mod conv;
mod dqn_agent;
mod env_contract;
mod env_props;
mod env_registration;
mod episode_metric;
mod eval_cap;
mod ground_truth;
mod imitation_cartpole;
mod layering;
mod max_bias;
mod mc_td_envs;
mod mc_td_figures;
mod minatar;
mod minatar_dqn;
mod nn_maths;
mod planning_reference;
mod ppo_cartpole;
mod reinforce_agent;
mod resume_exactly;
mod saved_agents;
mod solved_check;
mod tabular_learning;
mod textbook_figures;
mod toy_agent;
