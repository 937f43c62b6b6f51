//! The metrics a script names: those `print metrics` prints, the agent's numbers
//! `expect metric` reads whatever the screen's width, and the names `expect metric NAME`
//! accepts, known before a script runs: a misspelt metric is a mistake in the script (exit 2
//! at once), not a failed expectation after minutes of training.

use crate::rl::agents::{self, EnvInfo};
use crate::rl::envs;
use crate::train::snapshot::Snapshot;
use std::collections::BTreeSet;

/// The metrics `print metrics` prints, in this order (`null` when there is none yet).
pub const METRICS: &[&str] = &[
    "episodes",
    "steps",
    "mean_return_100",
    "success_rate_100",
    "epsilon",
    "eval_mean_return",
    "eval_success_rate",
    "sweeps",
    "delta",
    "challenge_passed",
    "solved_at",
    "best_check_episode",
    "best_check_mean",
];

/// `Q(s,a)` as two numbers.
fn q_cell(name: &str) -> Option<(usize, usize)> {
    let inner = name.strip_prefix("Q(")?.strip_suffix(')')?;
    let (s, a) = inner.split_once(',')?;
    Some((s.trim().parse().ok()?, a.trim().parse().ok()?))
}

/// Whether `name` is one of the agent's numbers [`metric`] reads.
pub(super) fn is_metric(name: &str) -> bool {
    name == "episode_length" || q_cell(name).is_some()
}

/// The agent's numbers on the snapshot: `Q(s,a)` from a tabular agent's Q-table,
/// `episode_length` (the last finished episode's).
pub(super) fn metric(snapshot: &Snapshot, name: &str) -> Option<f64> {
    if name == "episode_length" {
        return snapshot.lengths.last().copied();
    }
    let (s, a) = q_cell(name)?;
    let n_actions = snapshot.action_names.len();
    if a >= n_actions {
        return None;
    }
    snapshot.view.q_table.as_ref()?.get(s * n_actions + a).copied()
}

/// What the training snapshot answers besides [`METRICS`] (`Snapshot::metric`), and the
/// script's own `page`.
const MORE: &[&str] = &[
    "page",
    "total_steps",
    "episode_step",
    "episode_return",
    "mean_return",
    "success_rate",
    "last_return",
    "last_length",
    "loss",
    "seed",
    "gamma",
    "theta",
    // A tabular agent's √(mean (Q − Q*)²) against value iteration's Q* (train::ground_truth).
    "q_error_rms",
    crate::train::solved::STOP_WHEN_SOLVED,
];

/// Every name an agent answers to on some environment: its hyperparameters and the numbers
/// it shows of itself (`replay_size`, `entropy`, ...), found by making each agent on each
/// environment it accepts.
fn agent_names() -> BTreeSet<&'static str> {
    let mut names = BTreeSet::new();
    for entry in envs::entries() {
        let Ok(mut env) = entry.make(&[]) else { continue };
        let info = EnvInfo::of(env.as_ref());
        let obs = env.reset(Some(0));
        for kind in agents::AGENT_KINDS {
            if let Ok(mut agent) = agents::make(kind, &info, &[], 0) {
                names.extend(agent.param_specs().iter().map(|s| s.name));
                names.extend(agent.inspect(&obs).scalars.iter().map(|(k, _)| *k));
            }
        }
    }
    names
}

/// `V(s)` with a state number: a planner page's value of state `s`.
fn is_state_value(name: &str) -> bool {
    name.strip_prefix("V(")
        .and_then(|r| r.strip_suffix(')'))
        .is_some_and(|s| s.trim().parse::<usize>().is_ok())
}

/// `None` when `expect metric NAME` can ever have a value, else the message naming what is
/// accepted.
pub fn unknown(name: &str) -> Option<String> {
    if METRICS.contains(&name) || MORE.contains(&name) || is_state_value(name) || is_metric(name) {
        return None;
    }
    let from_agents = agent_names();
    if from_agents.contains(name) {
        return None;
    }
    let candidates: Vec<&str> = METRICS
        .iter()
        .chain(MORE)
        .copied()
        .chain(from_agents.iter().copied())
        .collect();
    Some(format!(
        "unknown metric `{name}`{}; the metrics are: {}, {}, V(s) on planner pages, and the agents' hyperparameters and numbers by name: {}",
        crate::rl::params::did_you_mean(name, &candidates),
        METRICS.join(", "),
        MORE.join(", "),
        from_agents.into_iter().collect::<Vec<_>>().join(", ")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_names_pass_and_others_are_named() {
        for name in [
            "episodes",
            "page",
            "V(3)",
            "alpha",
            "replay_size",
            "stop_when_solved",
        ] {
            assert_eq!(unknown(name), None, "{name}");
        }
        let why = unknown("happiness").expect("unknown");
        assert!(
            why.contains("`happiness`") && why.contains("mean_return_100"),
            "{why}"
        );
        assert!(
            unknown("mean_retrun_100")
                .unwrap()
                .contains("did you mean `mean_return_100`")
        );
        assert!(unknown("V(x)").is_some());
    }
}
