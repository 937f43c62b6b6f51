//! A challenge's checks: its texts, and a goal that can be graded in the lesson's last setup.

use super::super::Problem;
use super::super::locate::FieldPath;
use super::super::model::{ChoiceOption, Goal, Lesson, PLANNER_TERM, PolicyPart};
use super::setup::Facts;
use crate::rl::params;

/// The metrics an `evaluate` challenge can grade.
pub const METRICS: &[&str] = &["mean_return", "success_rate", "mean_minus_std"];

/// The field of challenge `index` (0-based): `challenge` when the lesson has one (as a
/// `[challenge]` table or a single `[[challenge]]`), `challenge[2]` among several.
pub(super) fn challenge_path(lesson: &Lesson, index: usize) -> FieldPath {
    let path = FieldPath::root().key("challenge");
    if lesson.challenges.len() == 1 {
        path
    } else {
        path.index(index)
    }
}

pub(super) fn check_challenge(
    lesson: &Lesson,
    index: usize,
    facts: Option<&Facts>,
    problems: &mut Vec<Problem>,
) {
    let Some(challenge) = lesson.challenge(index) else {
        return;
    };
    let path = challenge_path(lesson, index);
    let gpath = &path.key("goal");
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
        goal @ (Goal::Evaluate {
            metric,
            threshold,
            eval_episodes,
            required,
            ..
        }
        | Goal::Fix {
            metric,
            threshold,
            eval_episodes,
            required,
            ..
        }) => {
            check_evaluate(
                lesson,
                gpath,
                metric,
                *threshold,
                *eval_episodes,
                goal.budget(),
                facts,
                problems,
            );
            if goal.seeds().is_some() && goal.budget().is_none() {
                problems.push(Problem::new(
                    gpath.key("seeds"),
                    "grading on seeds trains each seed for the budget: set max_train_episodes too",
                ));
            }
            check_seeds(gpath, goal.seeds(), *required, problems);
        }
        Goal::Predict {
            term,
            count,
            tolerance,
        } => check_predict(lesson, gpath, term, *count, *tolerance, facts, problems),
        Goal::Choose { options } => check_choose(gpath, options, problems),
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
        Goal::Policy { parts } => check_policy(lesson, gpath, parts, facts, problems),
    }
}

/// The field of the last page's setup, where the challenge is graded.
fn last_page_setup(lesson: &Lesson) -> FieldPath {
    FieldPath::root()
        .key("page")
        .index(lesson.pages.len().saturating_sub(1))
        .key("setup")
}

/// A metric that exists and a threshold it can reach, sane budgets, and an agent to grade.
#[allow(clippy::too_many_arguments)]
fn check_evaluate(
    lesson: &Lesson,
    gpath: &FieldPath,
    metric: &str,
    threshold: f64,
    eval_episodes: Option<usize>,
    max_train_episodes: Option<usize>,
    facts: Option<&Facts>,
    problems: &mut Vec<Problem>,
) {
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
fn check_policy(
    lesson: &Lesson,
    gpath: &FieldPath,
    parts: &[PolicyPart],
    facts: Option<&Facts>,
    problems: &mut Vec<Problem>,
) {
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

/// `seeds` in [1, 100] and `required` in [1, seeds].
fn check_seeds(
    gpath: &FieldPath,
    seeds: Option<usize>,
    required: Option<usize>,
    problems: &mut Vec<Problem>,
) {
    if let Some(n) = seeds
        && !(1..=100).contains(&n)
    {
        problems.push(Problem::new(
            gpath.key("seeds"),
            format!("seeds must be a whole number in [1, 100], got `{n}`"),
        ));
    }
    match (seeds, required) {
        (None, Some(_)) => problems.push(Problem::new(
            gpath.key("required"),
            "required counts passing seeds: set seeds too",
        )),
        (Some(n), Some(k)) if k == 0 || k > n => problems.push(Problem::new(
            gpath.key("required"),
            format!("required must be in [1, seeds = {n}], got `{k}`"),
        )),
        _ => {}
    }
}

/// A term the microscope of the challenge's setup really shows, a count ≥ 1, a tolerance ≥ 0.
fn check_predict(
    lesson: &Lesson,
    gpath: &FieldPath,
    term: &str,
    count: Option<usize>,
    tolerance: f64,
    facts: Option<&Facts>,
    problems: &mut Vec<Problem>,
) {
    if !(tolerance.is_finite() && tolerance >= 0.0) {
        problems.push(Problem::new(
            gpath.key("tolerance"),
            format!("must be a number ≥ 0, got `{tolerance}`"),
        ));
    }
    if let Some(n) = count
        && !(1..=20).contains(&n)
    {
        problems.push(Problem::new(
            gpath.key("count"),
            format!("count must be a whole number in [1, 20], got `{n}`"),
        ));
    }
    let Some(f) = facts else { return };
    if f.has_planner {
        if term != PLANNER_TERM {
            problems.push(Problem::new(
                gpath.key("term"),
                format!("a planner's microscope predicts `{PLANNER_TERM}` (the value the next sweep writes), got `{term}`"),
            ));
        }
        return;
    }
    if f.agent_failed {
        return;
    }
    match microscope_terms(lesson) {
        Some(terms) if !terms.iter().any(|t| t == term) => {
            let names: Vec<&str> = terms.iter().map(String::as_str).collect();
            problems.push(Problem::new(
                gpath.key("term"),
                format!(
                    "the microscope of `{}` has no term `{term}`{}; its terms are: {}",
                    lesson
                        .challenge_setup()
                        .agent
                        .as_ref()
                        .map_or("random", |a| a.kind.as_str()),
                    params::did_you_mean(term, &names),
                    names.join(", ")
                ),
            ));
        }
        Some(_) => {}
        None => problems.push(Problem::new(
            last_page_setup(lesson),
            "a `predict` challenge needs an agent whose microscope explains its updates (none in 5000 steps)",
        )),
    }
}

/// The symbols of the first update the challenge's agent explains (it trains up to 5000
/// steps to make one); `None` if it explains none.
pub fn microscope_terms(lesson: &Lesson) -> Option<Vec<String>> {
    let setup = lesson.challenge_setup();
    let mut session = crate::train::Session::new(setup.fresh_agent_session(setup.seed)?).ok()?;
    for _ in 0..5000 {
        if session.step().is_err() {
            return None;
        }
        if let Some(e) = session.agent().explain_last_update() {
            return Some(e.terms.into_iter().map(|t| t.symbol).collect());
        }
    }
    None
}

/// At least two options, exactly one right, and no empty text.
fn check_choose(gpath: &FieldPath, options: &[ChoiceOption], problems: &mut Vec<Problem>) {
    if options.len() < 2 {
        problems.push(Problem::new(
            gpath.key("options"),
            format!("a choose goal needs at least 2 options, got {}", options.len()),
        ));
    }
    let right = options.iter().filter(|o| o.correct).count();
    if right != 1 && !options.is_empty() {
        problems.push(Problem::new(
            gpath.key("options"),
            format!("exactly one option must have correct = true, got {right}"),
        ));
    }
    for (i, o) in options.iter().enumerate() {
        for (name, value) in [("text", &o.text), ("why", &o.why)] {
            if value.trim().is_empty() {
                problems.push(Problem::new(
                    gpath.key("options").index(i).key(name),
                    "must not be empty",
                ));
            }
        }
    }
}
