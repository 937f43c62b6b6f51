//! `rltutor run (--lesson L | --env E --agent A) [--episodes N | --steps N] ...`: trains an
//! agent headless, then evaluates it greedily on evaluation seeds of its own.
//!
//! With `--json`, one line per finished episode
//! `{"type":"episode","episode":n,"return":…,"length":…,"success":…,"mean_abs_td_error":…,
//! "moving_average_100":…, …what the agent reports (epsilon, alpha, loss…)}` and a final
//! `{"type":"summary","episodes":…,"env_steps":…,"wall_s":…,"eval":{"episodes":…,
//! "mean_return":…,"std_return":…,"success_rate":…},"solved":…, "stopped_at":{"episode":…,
//! "env_steps":…,"check_mean":…,"check_episodes":…}|null, "best":{…the same fields},
//! "last":{"episode":…,"eval":{…}}}` (`stopped_at`, `best` only for agents the session
//! checks; `last` when the budget ran out and the best network kept is an earlier one).
//! `eval` is always of the kept network. `solved` is whether the
//! greedy evaluation's mean return reached the environment's reward threshold (`null`
//! without a threshold or an evaluation). Without `--json`: a progress bar on a terminal
//! and a short summary.
//!
//! Without `--episodes`/`--steps` the agent's default budget for the environment is used
//! (q-learning/sarsa: Taxi 3,000 episodes, FrozenLake 4x4 30,000, FrozenLake 8x8 60,000,
//! CartPole 300, others 1,000), else 500 episodes.

mod output;
mod setup;
mod train;

pub use train::{parse_budget, run, train_headless};
