//! The memory a fresh agent's settings need, estimated before anything is allocated (by
//! `rltutor run` and by the tutor's hyperparameter panel): the
//! settings' ranges allow networks (eight layers of 4096 units), batches (4096) and buffers
//! that together need gigabytes, and an allocation that fails aborts the program with no
//! message. A run that would need more than [`LIMIT`] is refused with the figure and what
//! to lower; data that only luck fills (imitation's kept games) gets a note instead.

use crate::rl::agents::{self, EnvInfo};
use crate::rl::env::ObservationSpace;
use crate::rl::params::ParamValue;

/// The most a run may need: 4 GiB. The course's settings need a few megabytes.
pub const LIMIT: u64 = 4 << 30;

/// Networks hold 32-bit numbers.
const NUMBER: u64 = 4;

/// `x` bytes as "3.2 GB" (or "12 MB" below a tenth of a gigabyte).
fn gb(bytes: u64) -> String {
    if bytes < 100_000_000 {
        format!("{:.0} MB", bytes as f64 / 1e6)
    } else {
        format!("{:.1} GB", bytes as f64 / 1e9)
    }
}

/// The settings that decide the size: the agent's defaults, with `settings` applied.
struct Sizes {
    hidden: Vec<u64>,
    batch_size: u64,
    buffer_size: u64,
    n_steps: u64,
    games: u64,
}

impl Sizes {
    fn of(kind: &str, info: &EnvInfo, settings: &[(String, String)]) -> Option<Self> {
        // The defaults are small: making the agent with them costs nothing.
        let agent = agents::make(kind, info, &[], 0).ok()?;
        let specs = agent.param_specs();
        let mut values = agent.param_values();
        for (name, text) in settings {
            if let (Some(spec), Some(slot)) = (
                specs.iter().find(|s| s.name == name.as_str()),
                values.iter_mut().find(|(n, _)| *n == name.as_str()),
            ) && let Ok(value) = spec.parse(text)
            {
                slot.1 = value;
            }
        }
        let int = |name: &str| {
            values
                .iter()
                .find(|(n, _)| *n == name)
                .and_then(|(_, v)| v.as_f64())
                .map_or(0, |x| x.max(0.0) as u64)
        };
        let hidden = values
            .iter()
            .find_map(|(n, v)| match (n, v) {
                (&"hidden", ParamValue::IntList(sizes)) => {
                    Some(sizes.iter().map(|&s| s.max(0) as u64).collect())
                }
                _ => None,
            })
            .unwrap_or_default();
        Some(Self {
            hidden,
            batch_size: int("batch_size"),
            buffer_size: int("buffer_size"),
            n_steps: int("n_steps"),
            games: int("games"),
        })
    }
}

/// What the run needs, by part, in bytes: `(what, bytes)`.
fn parts(sizes: &Sizes, info: &EnvInfo) -> Vec<(String, u64)> {
    let inputs = match &info.observation_space {
        ObservationSpace::Discrete(n) => *n as u64,
        ObservationSpace::Box { low, .. } => low.len() as u64,
    };
    let mut parts = Vec::new();
    if !sizes.hidden.is_empty() {
        let mut layers = vec![inputs];
        layers.extend(&sizes.hidden);
        layers.push(info.n_actions as u64);
        let weights: u64 = layers.windows(2).map(|w| w[0] * w[1] + w[1]).sum();
        let units: u64 = layers.iter().sum();
        // Two networks (online and target, or actor and critic), each with its gradient
        // and Adam's two moments.
        parts.push((
            format!(
                "networks of {} weights (hidden {}), with their gradients and Adam's moments",
                weights,
                sizes
                    .hidden
                    .iter()
                    .map(u64::to_string)
                    .collect::<Vec<_>>()
                    .join(",")
            ),
            2 * 4 * weights * NUMBER,
        ));
        // Each row of a batch (or a whole rollout) keeps every layer's inputs, outputs and
        // gradients, in both networks.
        let rows = sizes.batch_size.max(sizes.n_steps);
        if rows > 0 {
            parts.push((
                format!("a batch of {rows} rows through every layer"),
                2 * 3 * rows * units * NUMBER,
            ));
        }
    }
    if sizes.buffer_size > 0 {
        parts.push((
            format!("a replay buffer of {} transitions", sizes.buffer_size),
            sizes.buffer_size * (2 * inputs + 3) * NUMBER,
        ));
    }
    parts
}

/// Refuses a fresh `kind` agent whose settings need more than [`LIMIT`]; returns a note
/// when the data it keeps could grow past it (every game kept, each to the time limit).
/// `max_episode_steps` is the environment's time limit.
pub fn check(
    kind: &str,
    info: &EnvInfo,
    settings: &[(String, String)],
    max_episode_steps: Option<usize>,
) -> Result<Option<String>, String> {
    let Some(sizes) = Sizes::of(kind, info, settings) else {
        return Ok(None);
    };
    let parts = parts(&sizes, info);
    let total: u64 = parts.iter().map(|(_, b)| b).sum();
    if total > LIMIT {
        let listed: Vec<String> = parts
            .iter()
            .map(|(what, b)| format!("{} for {what}", gb(*b)))
            .collect();
        return Err(format!(
            "these settings of `{kind}` need about {} of memory ({}), more than the {} a run may take; lower hidden, batch_size{} or buffer_size",
            gb(total),
            listed.join("; "),
            gb(LIMIT),
            if sizes.n_steps > 0 { ", n_steps" } else { "" }
        ));
    }
    if let Some(note) = batch_note(kind, &sizes) {
        return Ok(Some(note));
    }
    let inputs = match &info.observation_space {
        ObservationSpace::Discrete(_) => 1,
        ObservationSpace::Box { low, .. } => low.len() as u64,
    };
    // Without a time limit a game has no longest length, so there is no bound to state.
    let Some(longest) = max_episode_steps else {
        return Ok(None);
    };
    let worst = sizes
        .games
        .saturating_mul(longest as u64)
        .saturating_mul(inputs * NUMBER + 8);
    Ok((sizes.games > 0 && worst > LIMIT).then(|| {
        format!(
            "`{kind}` keeps the (state, action) pairs of every game that reaches score_threshold: if most of its {} games do, that is up to {} of memory; fewer games keep it small",
            sizes.games,
            gb(worst)
        )
    }))
}

/// Issue 17, fault 23: a batch larger than the replay buffer is sampled with replacement
/// from fewer transitions than it has rows, so every batch repeats transitions.
fn batch_note(kind: &str, sizes: &Sizes) -> Option<String> {
    (sizes.buffer_size > 0 && sizes.batch_size > sizes.buffer_size).then(|| {
        format!(
            "`{kind}`'s batch_size {} is larger than its buffer_size {}: every batch draws the same few transitions again and again (sampled with replacement); lower batch_size or raise buffer_size",
            sizes.batch_size, sizes.buffer_size
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn info(id: &str) -> EnvInfo {
        EnvInfo::of(crate::rl::envs::make(id, &[]).unwrap().as_ref())
    }

    use crate::rl::envs::registry::tests::pairs as set;

    #[test]
    fn a_batch_larger_than_the_buffer_gets_a_note() {
        let info = info("CartPole-v1");
        let small = set(&[("batch_size", "256"), ("buffer_size", "100")]);
        let note = check("dqn", &info, &small, Some(500)).unwrap().expect("a note");
        assert!(
            note.contains("batch_size 256 is larger than its buffer_size 100"),
            "{note}"
        );
        let fine = set(&[("batch_size", "64"), ("buffer_size", "100")]);
        assert_eq!(check("dqn", &info, &fine, Some(500)), Ok(None));
    }

    #[test]
    fn every_default_fits_and_the_giants_are_refused() {
        for env in ["CartPole-v1", "Taxi-v3", "MinAtar/Breakout-v1"] {
            let info = info(env);
            for kind in agents::AGENT_KINDS {
                let limit = crate::rl::envs::make(env, &[]).unwrap().max_episode_steps();
                assert!(
                    matches!(check(kind, &info, &[], limit), Ok(None)),
                    "{kind} on {env}"
                );
            }
        }
        let giant = set(&[
            ("hidden", "4096,4096,4096,4096,4096,4096,4096,4096"),
            ("batch_size", "4096"),
        ]);
        let Err(why) = check("dqn", &info("CartPole-v1"), &giant, Some(500)) else {
            panic!("refused")
        };
        assert!(why.contains("need about 7.") && why.contains("hidden"), "{why}");
        let note = check(
            "imitation",
            &info("CartPole-v1"),
            &set(&[("games", "10000000")]),
            Some(500),
        );
        assert!(note.unwrap().unwrap().contains("10000000 games"));
    }
}
