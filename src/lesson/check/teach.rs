//! The mistakes a teacher's lesson makes that load but cannot work (issue 19): braces that
//! look like a placeholder but show as literal text (`{v(8)}`, an unclosed `{epsilon`), an
//! agent's numbers on a planner page (shown as "–"), a planner method spelt other than its
//! name, a policy part on a state where every action does the same (a wall or a terminal
//! state: the part can never hold), a starting value outside the page's editable range,
//! and an `evaluate` goal without a training budget.

use super::super::locate::FieldPath;
use super::super::model::{Goal, Lesson, Setup};
use super::super::{Problem, text};
use crate::rl::planning::Method;
use crate::train::runner::RunSpec;

/// The placeholders a planner's run has a value for; the rest of [`text::PLACEHOLDERS`] only
/// an agent's run has, and on a planner page they show as "–".
const PLANNER_HAS: &[&str] = &["gamma", "delta", "sweeps", "theta", "seed"];

pub fn check(lesson: &Lesson, problems: &mut Vec<Problem>) {
    let root = FieldPath::root();
    for (i, page) in lesson.pages.iter().enumerate() {
        let path = root.key("page").index(i).key("text");
        let planner = lesson.setup_at(i).planner.is_some();
        for why in brace_mistakes(&page.text, planner) {
            problems.push(Problem::new(path.clone(), why));
        }
    }
    let setups = std::iter::once((root.key("setup"), &lesson.setup)).chain(
        lesson.pages.iter().enumerate().filter_map(|(i, p)| {
            p.setup
                .as_ref()
                .map(|s| (root.key("page").index(i).key("setup"), s))
        }),
    );
    for (path, setup) in setups {
        if let Some(planner) = &setup.planner
            && let Some(method) = Method::parse(&planner.method).filter(|m| m.name() != planner.method)
        {
            problems.push(Problem::new(
                path.key("planner").key("method"),
                format!(
                    "write `{method}`: `{}` is read as it, but the name is `{method}`",
                    planner.method
                ),
            ));
        }
        starts_outside_range(setup, &path, problems);
    }
    for (i, challenge) in lesson.challenges.iter().enumerate() {
        let path = root.key("challenge").index(i).key("goal");
        match &challenge.goal {
            Goal::Evaluate {
                max_train_episodes: None,
                ..
            } => problems.push(Problem::new(
                path.key("max_train_episodes"),
                "an evaluate goal needs a training budget (max_train_episodes): without one, training longer always passes and the grade says nothing about the settings",
            )),
            Goal::Policy { parts } => {
                for (j, part) in parts.iter().enumerate() {
                    if let Some(why) = fixed_state(lesson.challenge_setup(), part.state) {
                        problems.push(Problem::new(path.key("parts").index(j).key("state"), why));
                    }
                }
            }
            _ => {}
        }
    }
}

/// What is wrong with the text's braces that are not placeholders but look like one.
fn brace_mistakes(page: &str, planner: bool) -> Vec<String> {
    let mut out = Vec::new();
    for name in text::placeholders(page) {
        if planner && text::PLACEHOLDERS.contains(&name) && !PLANNER_HAS.contains(&name) {
            out.push(format!(
                "placeholder `{{{name}}}` has no value on a page whose setup runs a planner (it would show as \"–\")"
            ));
        }
    }
    let mut rest = page;
    while let Some(at) = rest.find('{') {
        let tail = &rest[at..];
        if let Some(after) = tail.strip_prefix("{{") {
            rest = after;
            continue;
        }
        let word: String = tail[1..]
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '(' | ')'))
            .collect();
        let after = tail[1 + word.len()..].chars().next();
        let is_placeholder = matches!(text::pieces(tail).first(), Some(text::Piece::Placeholder(_)));
        if !is_placeholder && word.starts_with(|c: char| c.is_ascii_alphabetic()) {
            let fixed = word.to_ascii_lowercase().replacen("v(", "V(", 1);
            let known = text::PLACEHOLDERS.contains(&fixed.as_str()) || text::is_state_value(&fixed);
            if after == Some('}') && known {
                out.push(format!(
                    "`{{{word}}}` is not a placeholder and shows as written (did you mean `{{{fixed}}}`?)"
                ));
            } else if after != Some('}') && known {
                out.push(format!(
                    "`{{{word}` has no closing `}}` and shows as written: write `{{{fixed}}}` (or `{{{{` for a literal brace)"
                ));
            }
        }
        rest = &tail[1..];
    }
    out
}

/// A value the page starts with outside the range it lets the student edit in.
fn starts_outside_range(setup: &Setup, path: &FieldPath, problems: &mut Vec<Problem>) {
    let RunSpec::Agent(config) = setup.run_spec() else {
        return;
    };
    let Ok(session) = crate::train::Session::new(config) else {
        return; // the setup's own checks report why
    };
    let values = session.param_values();
    for (k, e) in setup.editable.iter().enumerate() {
        let Some(x) = values
            .iter()
            .find(|(n, _)| *n == e.name)
            .and_then(|(_, v)| v.as_f64())
        else {
            continue;
        };
        if e.min.is_some_and(|m| x < m) || e.max.is_some_and(|m| x > m) {
            let given = setup
                .agent
                .as_ref()
                .is_some_and(|a| a.settings.contains_key(&e.name));
            problems.push(Problem::new(
                path.key("editable").index(k),
                format!(
                    "`{}` starts at {} ({}), outside its editable range {}–{}: set it in the range in [setup.agent.settings], or widen the range",
                    e.name,
                    crate::plain::format_number(x),
                    if given { "the page's setting" } else { "the agent's default" },
                    e.min.map_or("…".to_string(), crate::plain::format_number),
                    e.max.map_or("…".to_string(), crate::plain::format_number),
                ),
            ));
        }
    }
}

/// Why a policy part on `state` can never hold: every action there has the same outcomes
/// (a wall or a terminal state), so no setting makes the greedy policy choose one of them.
fn fixed_state(setup: &Setup, state: usize) -> Option<String> {
    let env = crate::rl::envs::make(&setup.env, &setup.env_arg_pairs()).ok()?;
    let model = env.tabular()?;
    if state >= model.n_states() || model.n_actions() < 2 {
        return None; // reported by the goal's own checks
    }
    let first = model.outcomes(state, 0);
    (1..model.n_actions())
        .all(|a| model.outcomes(state, a) == first)
        .then(|| {
            format!(
                "state {state} is a wall or a terminal state: every action does the same there, so the greedy policy never prefers one and this part can never hold"
            )
        })
}
