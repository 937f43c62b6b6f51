//! Claims: what a page says about an outcome, written beside it as `[[page.claim]]`, and
//! checked by running it. `rltutor lessons check` validates a claim (its measure, bounds,
//! seeds, settings) without running it; `rltutor lessons verify` runs every claim and reports
//! each one that does not hold as `FILE:LINE: claim: expected …, measured …`.
//!
//! A claim runs the setup in force on its page (with `set` applied, or `planner` instead),
//! once per seed and, with `across`, once at each end of an editable range. Runs are
//! independent and deterministic, so they are spread over the machine's cores.
//!
//! The measures are parsed here; [`jobs`] turns a claim into its runs, [`validate`] checks a
//! claim without running it, [`measure`] builds and measures one run, and [`verdict`] runs
//! every claim and words what it found.

mod compare;
mod jobs;
mod measure;
mod validate;
mod verdict;

pub use compare::STATISTICS;
pub use validate::check;
pub use verdict::{Task, Verdict, verify};

use super::model::{Claim, Lesson};

/// What a claim can measure. `V(S)` and `action(S)` name a state; `reward(S,A)` is the
/// environment's expected reward for action A in state S, read from its table (no run).
pub const MEASURES: &[(&str, &str)] = &[
    (
        "sweeps",
        "planner: sweeps run (until converged unless `sweeps` is given)",
    ),
    ("delta", "planner: the largest change of the last sweep"),
    (
        "changed",
        "planner: how many states' greedy actions the last sweep changed",
    ),
    ("V(S)", "planner: the value of state S"),
    ("action(S)", "planner: the greedy action in state S (its index)"),
    (
        "eval_mean_return",
        "greedy evaluation's mean return (the agent after training, or the planner's policy)",
    ),
    ("eval_success_rate", "greedy evaluation's success rate"),
    (
        "mean_return_100",
        "agent: mean return of the last 100 training episodes",
    ),
    ("mean_return", "agent: mean return of all the training episodes"),
    (
        "mean_return_over(T)",
        "agent: mean return of the training episodes that returned at least T",
    ),
    (
        "mean_return_last(N)",
        "agent: mean return of the last N training episodes (Bandit-10: the average reward of the last N pulls)",
    ),
    (
        "metric_last(N)",
        "agent: the mean of the environment's per-episode measure over the last N training episodes (Bandit-10's `optimal`: the share of pulls of a best arm)",
    ),
    (
        "episodes_to_solve",
        "agent: the first episode after which the greedy check says solved (`never` if not within `episodes`)",
    ),
    ("epsilon", "agent: ε at the end of the budget"),
    ("alpha", "agent: α at the end of the budget"),
    (
        "estimate(S)",
        "agent: its estimate of state S's value at the end of the budget (V(S); Monte Carlo control: Q(S, π(S)))",
    ),
    (
        "kept_games",
        "imitation: how many random games passed the score filter",
    ),
    (
        "reward(S,A)",
        "the expected reward of action A in state S, from the environment's table",
    ),
    (
        "prob(S,A,S2)",
        "the probability that action A in state S leads to state S2, from the environment's table",
    ),
    ("n_states", "the environment's number of states (tabular)"),
    ("n_actions", "the environment's number of actions"),
    (
        "time_limit",
        "the step at which the environment cuts an episode off",
    ),
    (
        "reward_threshold",
        "the mean return at which the environment counts as solved",
    ),
    ("check_every", "agent: env steps between the greedy solved checks"),
    (
        "check_margin",
        "standard errors by which a solved check's mean must clear the threshold",
    ),
    (
        "clip_fraction",
        "PPO: the share of ratios outside [1 − ε, 1 + ε] in the last update",
    ),
    (
        "approx_kl",
        "PPO: the approximate KL between old and new policy in the last update",
    ),
    (
        "compare",
        "the page's comparison ([page.compare]) over all its seeds: `statistic` of `arm`, minus that of `versus` if given",
    ),
    (
        "calc(EXPR)",
        "arithmetic the page works out: numbers, + - * / ^, sqrt ln log10 exp abs min max, and the page's settings by name",
    ),
];

/// A measure, parsed.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Measure {
    Sweeps,
    Delta,
    Changed,
    Value(usize),
    Action(usize),
    /// An agent's estimate of a state's value.
    Estimate(usize),
    EvalMeanReturn,
    EvalSuccessRate,
    MeanReturn100,
    MeanReturn,
    MeanReturnOver(f64),
    /// The mean return of the last N training episodes.
    MeanReturnLast(usize),
    /// The mean of the environment's per-episode measure over the last N training episodes.
    MetricLast(usize),
    EpisodesToSolve,
    Report(&'static str),
    Reward(usize, usize),
    Prob(usize, usize, usize),
    /// A fact of the environment (or the session) read without a run.
    Fact(Fact),
    /// `calc(EXPR)`: the expression is the claim's measure text, evaluated by [`calc`].
    Calc,
    /// The page's comparison (see [`compare`]).
    Compare,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Fact {
    States,
    Actions,
    TimeLimit,
    RewardThreshold,
    CheckEvery,
    CheckMargin,
}

impl Measure {
    fn parse(name: &str) -> Option<Self> {
        let arg = |prefix: &str| -> Option<Vec<usize>> {
            let inner = name.strip_prefix(prefix)?.strip_prefix('(')?.strip_suffix(')')?;
            inner.split(',').map(|n| n.trim().parse().ok()).collect()
        };
        Some(match name {
            "sweeps" => Measure::Sweeps,
            "delta" => Measure::Delta,
            "changed" => Measure::Changed,
            "eval_mean_return" => Measure::EvalMeanReturn,
            "eval_success_rate" => Measure::EvalSuccessRate,
            "mean_return_100" => Measure::MeanReturn100,
            "mean_return" => Measure::MeanReturn,
            "episodes_to_solve" => Measure::EpisodesToSolve,
            "epsilon" => Measure::Report("epsilon"),
            "alpha" => Measure::Report("alpha"),
            "kept_games" => Measure::Report("kept_games"),
            "clip_fraction" => Measure::Report("clip_fraction"),
            "approx_kl" => Measure::Report("approx_kl"),
            "n_states" => Measure::Fact(Fact::States),
            "n_actions" => Measure::Fact(Fact::Actions),
            "time_limit" => Measure::Fact(Fact::TimeLimit),
            "reward_threshold" => Measure::Fact(Fact::RewardThreshold),
            "check_every" => Measure::Fact(Fact::CheckEvery),
            "check_margin" => Measure::Fact(Fact::CheckMargin),
            "compare" => Measure::Compare,
            _ if calc_expr(name).is_some() => Measure::Calc,
            _ if name.starts_with("mean_return_over(") && name.ends_with(')') => Measure::MeanReturnOver(
                name["mean_return_over(".len()..name.len() - 1]
                    .trim()
                    .parse()
                    .ok()?,
            ),
            _ if arg("estimate").is_some_and(|v| v.len() == 1) => Measure::Estimate(arg("estimate")?[0]),
            _ if arg("mean_return_last").is_some_and(|n| n.len() == 1 && n[0] > 0) => {
                Measure::MeanReturnLast(arg("mean_return_last")?[0])
            }
            _ if arg("metric_last").is_some_and(|n| n.len() == 1 && n[0] > 0) => {
                Measure::MetricLast(arg("metric_last")?[0])
            }
            _ => match (arg("V"), arg("action"), arg("reward"), arg("prob")) {
                (Some(v), ..) if v.len() == 1 => Measure::Value(v[0]),
                (_, Some(v), ..) if v.len() == 1 => Measure::Action(v[0]),
                (_, _, Some(v), _) if v.len() == 2 => Measure::Reward(v[0], v[1]),
                (.., Some(v)) if v.len() == 3 => Measure::Prob(v[0], v[1], v[2]),
                _ => return None,
            },
        })
    }

    /// Whether it needs a planner (`Some(true)`), an agent (`Some(false)`), or either.
    fn needs_planner(self) -> Option<bool> {
        match self {
            Measure::Sweeps | Measure::Delta | Measure::Changed | Measure::Value(_) | Measure::Action(_) => {
                Some(true)
            }
            Measure::MeanReturn100
            | Measure::MeanReturn
            | Measure::MeanReturnOver(_)
            | Measure::MeanReturnLast(_)
            | Measure::MetricLast(_)
            | Measure::EpisodesToSolve
            | Measure::Estimate(_)
            | Measure::Report(_)
            | Measure::Fact(Fact::CheckEvery)
            | Measure::Compare => Some(false),
            Measure::EvalMeanReturn
            | Measure::EvalSuccessRate
            | Measure::Reward(..)
            | Measure::Prob(..)
            | Measure::Fact(_)
            | Measure::Calc => None,
        }
    }
}

/// The expression of a `calc(EXPR)` measure.
fn calc_expr(measure: &str) -> Option<&str> {
    measure.strip_prefix("calc(")?.strip_suffix(')')
}

/// The claims of a lesson: (page index, claim index, claim).
pub fn of(lesson: &Lesson) -> Vec<(usize, usize, &Claim)> {
    lesson
        .pages
        .iter()
        .enumerate()
        .flat_map(|(p, page)| {
            page.claims
                .iter()
                .enumerate()
                .map(move |(c, claim)| (p, c, claim))
        })
        .collect()
}
