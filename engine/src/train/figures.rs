//! The textbook's figures as comparison plans (Sutton & Barto, 2nd ed., 2018): each is arms
//! × seeds of exact `rltutor run` sessions for [`super::compare::train_runs`], and
//! [`arm_means`] averages each arm's runs episode by episode — on Bandit-10 one episode is
//! one pull, so those are the book's per-step curves.
//!
//! - Figure 2.2: greedy vs ε = 0.01 vs ε = 0.1, sample averages (average reward, % optimal).
//! - Figure 2.3: optimistic greedy (Q₁ = 5, ε = 0) vs realistic ε-greedy (Q₁ = 0, ε = 0.1), α = 0.1.
//! - Figure 2.4: UCB (c = 2) vs ε-greedy (ε = 0.1).
//! - Figure 2.5: the gradient bandit with and without baseline, α = 0.1 and 0.4, q* mean +4.
//! - Figure 6.4: SARSA vs Q-learning on CliffWalking, ε = 0.1, α = 0.5 (their defaults there),
//!   500 episodes; Expected SARSA beside them (§6.6).
//! - Figure 6.5: Q-learning vs Double Q-learning on MaxBias (Example 6.7), ε = 0.1,
//!   α = 0.1, γ = 1, 300 episodes; the measure is whether the first action from A went left.

use super::compare::{Arm, Budget, Plan, RunResult, Varied};

/// One figure: its id (`2.2`), what it shows, and its plan.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    pub id: &'static str,
    pub caption: &'static str,
    pub plan: Plan,
}

/// The pulls of a bandit figure's run (the book's 1,000 steps).
pub const BANDIT_STEPS: usize = 1000;
/// The episodes of a CliffWalking run (Figure 6.4's 500).
pub const CLIFF_EPISODES: usize = 500;

/// The episodes of a MaxBias run (Figure 6.5's 300).
pub const MAX_BIAS_EPISODES: usize = 300;

/// Figure 6.5's settings, written out so that the figure does not hang on the defaults.
const FIGURE_6_5: &[(&str, &str)] = &[
    ("epsilon", "0.1"),
    ("epsilon_schedule", "constant"),
    ("alpha", "0.1"),
    ("gamma", "1"),
];

/// An arm of a figure: its label, its agent and its settings.
type ArmSpec<'a> = (&'a str, &'a str, &'a [(&'a str, &'a str)]);

fn pairs(items: &[(&str, &str)]) -> Vec<(String, String)> {
    items
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

/// A plan whose arms are named settings of one agent (or agents), on seeds `first..first+runs`.
fn plan(
    env: &str,
    env_args: &[(&str, &str)],
    arms: &[ArmSpec],
    runs: u64,
    first: u64,
    episodes: usize,
) -> Plan {
    Plan {
        env: env.to_string(),
        env_args: pairs(env_args),
        varied: Varied::Param {
            name: "setting".to_string(),
            values: arms.iter().map(|(label, _, _)| label.to_string()).collect(),
        },
        arms: arms
            .iter()
            .map(|(label, agent, settings)| Arm {
                label: label.to_string(),
                agent: agent.to_string(),
                settings: pairs(settings),
            })
            .collect(),
        seeds: (first..first + runs).collect(),
        budget: Some(Budget::Episodes(episodes)),
        eval_episodes: 0,
    }
}

/// Every figure, with `runs` runs per arm on the seeds from `first` (the book averages
/// 2,000 runs of each bandit method; 100 runs of the cliff draw Figure 6.4's curves).
pub fn figures(runs: u64, first: u64) -> Vec<Figure> {
    let mut all = bandit_figures(runs, first);
    all.extend(td_control_figures(runs, first));
    all
}

/// Chapter 2's bandit figures (2.2–2.5), each over the 10-armed testbed.
fn bandit_figures(runs: u64, first: u64) -> Vec<Figure> {
    let bandit = |arms: &[ArmSpec], env_args: &[(&str, &str)]| {
        plan("Bandit-10", env_args, arms, runs, first, BANDIT_STEPS)
    };
    vec![
        Figure {
            id: "2.2",
            caption: "ε-greedy on the 10-armed testbed: greedy, ε = 0.01, ε = 0.1 (sample averages)",
            plan: bandit(
                &[
                    ("greedy", "bandit", &[("epsilon", "0")]),
                    ("epsilon=0.01", "bandit", &[("epsilon", "0.01")]),
                    ("epsilon=0.1", "bandit", &[("epsilon", "0.1")]),
                ],
                &[],
            ),
        },
        Figure {
            id: "2.3",
            caption: "optimistic greedy (Q1 = 5, ε = 0) vs realistic ε-greedy (Q1 = 0, ε = 0.1), α = 0.1",
            plan: bandit(
                &[
                    (
                        "optimistic",
                        "bandit",
                        &[("sample_average", "false"), ("initial", "5"), ("epsilon", "0")],
                    ),
                    (
                        "realistic",
                        "bandit",
                        &[("sample_average", "false"), ("initial", "0"), ("epsilon", "0.1")],
                    ),
                ],
                &[],
            ),
        },
        Figure {
            id: "2.4",
            caption: "UCB (c = 2) vs ε-greedy (ε = 0.1)",
            plan: bandit(
                &[
                    ("ucb c=2", "bandit", &[("method", "ucb"), ("c", "2")]),
                    ("epsilon=0.1", "bandit", &[("epsilon", "0.1")]),
                ],
                &[],
            ),
        },
        Figure {
            id: "2.5",
            caption: "the gradient bandit with and without baseline, q* mean +4",
            plan: bandit(
                &[
                    (
                        "alpha=0.1 baseline",
                        "bandit",
                        &[("method", "gradient"), ("alpha", "0.1")],
                    ),
                    (
                        "alpha=0.4 baseline",
                        "bandit",
                        &[("method", "gradient"), ("alpha", "0.4")],
                    ),
                    (
                        "alpha=0.1 none",
                        "bandit",
                        &[("method", "gradient"), ("alpha", "0.1"), ("baseline", "false")],
                    ),
                    (
                        "alpha=0.4 none",
                        "bandit",
                        &[("method", "gradient"), ("alpha", "0.4"), ("baseline", "false")],
                    ),
                ],
                &[("mean", "4")],
            ),
        },
    ]
}

/// Chapter 6's control figures: the cliff (6.4) and maximisation bias (6.5).
fn td_control_figures(runs: u64, first: u64) -> Vec<Figure> {
    vec![
        Figure {
            id: "6.4",
            caption: "SARSA vs Q-learning (and Expected SARSA) on the cliff, ε = 0.1, α = 0.5",
            plan: plan(
                "CliffWalking-v1",
                &[],
                &[
                    ("sarsa", "sarsa", &[]),
                    ("q-learning", "q-learning", &[]),
                    ("expected-sarsa", "expected-sarsa", &[]),
                ],
                runs,
                first,
                CLIFF_EPISODES,
            ),
        },
        Figure {
            id: "6.5",
            caption: "Q-learning vs Double Q-learning on MaxBias: % left actions from A, ε = 0.1, α = 0.1",
            plan: plan(
                "MaxBias",
                &[],
                &[
                    ("q-learning", "q-learning", FIGURE_6_5),
                    ("double-q-learning", "double-q-learning", FIGURE_6_5),
                ],
                runs,
                first,
                MAX_BIAS_EPISODES,
            ),
        },
    ]
}

/// One arm's runs averaged episode by episode.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmMeans {
    pub label: String,
    /// The mean return of episode `i` over the arm's runs.
    pub returns: Vec<f64>,
    /// The mean of the environment's measure of episode `i` (empty without one).
    pub metric: Vec<f64>,
}

impl ArmMeans {
    /// The mean of `series` over episodes `from..=to` (1-based).
    pub fn between(series: &[f64], from: usize, to: usize) -> f64 {
        let slice = &series[from - 1..to];
        slice.iter().sum::<f64>() / slice.len() as f64
    }
}

/// Each arm's per-episode means over its runs (every run of an arm trains the same
/// number of episodes here: no solved stop on these environments).
pub fn arm_means(plan: &Plan, runs: &[RunResult]) -> Vec<ArmMeans> {
    let mean_of = |series: Vec<&[f64]>| -> Vec<f64> {
        let len = series.iter().map(|s| s.len()).min().unwrap_or(0);
        (0..len)
            .map(|i| series.iter().map(|s| s[i]).sum::<f64>() / series.len() as f64)
            .collect()
    };
    plan.arms
        .iter()
        .enumerate()
        .map(|(i, arm)| {
            let mine: Vec<&RunResult> = runs.iter().filter(|r| r.arm == i).collect();
            ArmMeans {
                label: arm.label.clone(),
                returns: mean_of(mine.iter().map(|r| r.returns.as_slice()).collect()),
                metric: mean_of(
                    mine.iter()
                        .filter_map(|r| r.metric.as_ref().map(|m| m.values.as_slice()))
                        .collect(),
                ),
            }
        })
        .collect()
}
