//! A challenge's checks: its texts, and a goal that can be graded in the lesson's last setup.

use super::super::Problem;
use super::super::locate::FieldPath;
use super::super::model::{Challenge, Goal, Lesson, PolicyPart};
use super::setup::Facts;
use crate::rl::params;

/// The metrics an `evaluate` challenge can grade.
pub const METRICS: &[&str] = &["mean_return", "success_rate", "mean_minus_std"];

pub(super) fn check_challenge(
    lesson: &Lesson,
    challenge: &Challenge,
    facts: Option<&Facts>,
    problems: &mut Vec<Problem>,
) {
    let path = FieldPath::root().key("challenge");
    let gpath = path.key("goal");
    for (name, value) in [
        ("description", &challenge.description),
        ("solution", &challenge.solution),
    ] {
        if value.trim().is_empty() {
            problems.push(Problem::new(path.key(name), "must not be empty"));
        }
    }
    for (i, hint) in challenge.hints.iter().enumerate() {
        if hint.trim().is_empty() {
            problems.push(Problem::new(path.key("hints").index(i), "an empty hint"));
        }
    }
    match &challenge.goal {
        Goal::Evaluate {
            metric,
            threshold,
            eval_episodes,
            max_train_episodes,
        } => check_evaluate(
            lesson,
            metric,
            *threshold,
            *eval_episodes,
            *max_train_episodes,
            facts,
            problems,
        ),
        Goal::Answer { answer, tolerance } => {
            if !answer.is_finite() {
                problems.push(Problem::new(
                    gpath.key("answer"),
                    format!("must be a finite number, got `{answer}`"),
                ));
            }
            if !(tolerance.is_finite() && *tolerance >= 0.0) {
                problems.push(Problem::new(
                    gpath.key("tolerance"),
                    format!("must be a number ≥ 0, got `{tolerance}`"),
                ));
            }
        }
        Goal::Policy { parts } => check_policy(lesson, parts, facts, problems),
    }
}

/// The field of the last page's setup, where the challenge is graded.
fn last_page_setup(lesson: &Lesson) -> FieldPath {
    FieldPath::root()
        .key("page")
        .index(lesson.pages.len().saturating_sub(1))
        .key("setup")
}

fn goal_path() -> FieldPath {
    FieldPath::root().key("challenge").key("goal")
}

/// A metric that exists and a threshold it can reach, sane budgets, and an agent to grade.
fn check_evaluate(
    lesson: &Lesson,
    metric: &str,
    threshold: f64,
    eval_episodes: Option<usize>,
    max_train_episodes: Option<usize>,
    facts: Option<&Facts>,
    problems: &mut Vec<Problem>,
) {
    let gpath = goal_path();
    if !METRICS.contains(&metric) {
        problems.push(Problem::new(
            gpath.key("metric"),
            format!(
                "unknown metric `{metric}`{}; metrics are: {}",
                params::did_you_mean(metric, METRICS),
                METRICS.join(", ")
            ),
        ));
    }
    if !threshold.is_finite() || (metric == "success_rate" && !(0.0..=1.0).contains(&threshold)) {
        let accepted = if metric == "success_rate" {
            "a fraction in [0, 1]"
        } else {
            "a finite number"
        };
        problems.push(Problem::new(
            gpath.key("threshold"),
            format!("threshold must be {accepted}, got `{threshold}`"),
        ));
    }
    if metric != "success_rate"
        && let Some(most) = facts.and_then(|f| f.max_return)
        && threshold > most
    {
        problems.push(Problem::new(
            gpath.key("threshold"),
            format!(
                "threshold {threshold} cannot be reached: an episode of `{}` returns at most {most}",
                lesson.challenge_setup().env
            ),
        ));
    }
    if let Some(n) = eval_episodes
        && !(1..=100_000).contains(&n)
    {
        problems.push(Problem::new(
            gpath.key("eval_episodes"),
            format!("eval_episodes must be a whole number in [1, 100000], got `{n}`"),
        ));
    }
    if let Some(n) = max_train_episodes
        && n == 0
    {
        problems.push(Problem::new(
            gpath.key("max_train_episodes"),
            "max_train_episodes must be at least 1".to_string(),
        ));
    }
    if facts.is_some_and(|f| !f.has_agent) {
        problems.push(Problem::new(
            last_page_setup(lesson),
            "an `evaluate` challenge grades an agent, but the last page's setup has none".to_string(),
        ));
    }
}

/// A planner to check, and states and actions the environment has.
fn check_policy(lesson: &Lesson, parts: &[PolicyPart], facts: Option<&Facts>, problems: &mut Vec<Problem>) {
    let gpath = goal_path();
    if parts.is_empty() {
        problems.push(Problem::new(
            gpath.key("parts"),
            "a policy challenge needs at least one part",
        ));
    }
    if let Some(f) = facts {
        if !f.has_planner {
            problems.push(Problem::new(
                last_page_setup(lesson),
                "a `policy` challenge checks a planner's policy, but the last page's setup has none"
                    .to_string(),
            ));
        }
        for (i, part) in parts.iter().enumerate() {
            let ppath = gpath.key("parts").index(i);
            if let Some(n) = f.n_states
                && part.state >= n
            {
                problems.push(Problem::new(
                    ppath.key("state"),
                    format!(
                        "state {} is out of range: the environment has states 0..{n}",
                        part.state
                    ),
                ));
            }
            if part.action >= f.n_actions {
                problems.push(Problem::new(
                    ppath.key("action"),
                    format!(
                        "action {} is out of range: the environment has actions 0..{}",
                        part.action, f.n_actions
                    ),
                ));
            }
        }
    }
}
