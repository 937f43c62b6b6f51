//! The checks a lesson file must pass beyond its types: the environment, agent and planner
//! exist, every setting is in range, editable settings name real ones, challenge thresholds
//! make sense, placeholders are known. Each problem names its field; [`super::parse`] adds
//! the file and line.

mod challenge;
pub mod keys;
mod setup;
mod teach;

use super::locate::FieldPath;
use super::model::Lesson;
use super::{Problem, text};
use crate::rl::params;
use challenge::check_challenge;
use setup::{Facts, check_setup};

/// Checks a lesson. An empty list means it is valid.
pub fn validate(lesson: &Lesson) -> Vec<Problem> {
    let root = FieldPath::root();
    let mut problems = check_header(lesson);
    // The facts of each setup in order: the lesson's, then each page's own.
    let mut facts = vec![check_setup(&lesson.setup, &root.key("setup"), &mut problems)];
    for (i, page) in lesson.pages.iter().enumerate() {
        let path = root.key("page").index(i);
        if page.title.trim().is_empty() {
            problems.push(Problem::new(path.key("title"), "must not be empty"));
        }
        if page.text.trim().is_empty() {
            problems.push(Problem::new(path.key("text"), "must not be empty"));
        }
        if let Some(setup) = &page.setup {
            facts.push(check_setup(setup, &path.key("setup"), &mut problems));
        }
        if let Some(preset) = &page.compare {
            check_compare(lesson.setup_at(i), preset, &path.key("compare"), &mut problems);
        }
    }

    check_placeholders(lesson, &facts, &mut problems);
    teach::check(lesson, &mut problems);
    for (p, c, claim) in super::claims::of(lesson) {
        let path = root.key("page").index(p).key("claim").index(c);
        let compare = lesson.pages[p].compare.as_ref();
        super::claims::check(lesson.setup_at(p), compare, claim, &path, &mut problems);
    }
    if !lesson.challenges.is_empty() {
        let setup_facts = check_setup(lesson.challenge_setup(), &FieldPath::root(), &mut Vec::new());
        for i in 0..lesson.challenges.len() {
            check_challenge(lesson, i, setup_facts.as_ref(), &mut problems);
        }
    }
    problems
}

/// A page's `[page.compare]`: it compares agents on the page's environment, and every arm
/// can be made (an unknown hyperparameter, agent or value is named).
fn check_compare(
    setup: &super::Setup,
    preset: &super::ComparePreset,
    path: &FieldPath,
    problems: &mut Vec<Problem>,
) {
    let crate::train::runner::RunSpec::Agent(base) = setup.run_spec() else {
        problems.push(Problem::new(
            path.clone(),
            "a comparison trains agents over seeds; this page runs a planner",
        ));
        return;
    };
    if preset.seeds == Some(0) {
        problems.push(Problem::new(path.key("seeds"), "must be at least 1"));
        return;
    }
    if let Err(e) = preset.plan(&base) {
        let field = if preset.vary.is_none() {
            "agents"
        } else if e.starts_with("unknown hyperparameter") || preset.values.is_empty() {
            "vary"
        } else {
            "values"
        };
        problems.push(Problem::new(path.key(field), e));
    }
}

/// The lesson's own fields: its id, title and summary, and that it has pages.
fn check_header(lesson: &Lesson) -> Vec<Problem> {
    let root = FieldPath::root();
    let mut problems = Vec::new();
    let mut push = |field: FieldPath, message: String| problems.push(Problem::new(field, message));

    if lesson.id.is_empty()
        || !lesson
            .id
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
    {
        push(
            root.key("id"),
            format!(
                "`{}` is not a lesson id: use lowercase letters, digits and `-` (e.g. `frozen-lake`)",
                lesson.id
            ),
        );
    }
    for (name, value) in [("title", &lesson.title), ("summary", &lesson.summary)] {
        if value.trim().is_empty() {
            push(root.key(name), "must not be empty".to_string());
        }
    }
    if lesson.pages.is_empty() {
        push(
            root.key("page"),
            "a lesson needs at least one page (`[[page]]` with `title` and `text`)".to_string(),
        );
    }
    problems
}

/// Placeholders: the live numbers, plus the hyperparameters and environment arguments
/// (`env.NAME`) of the setup in force on that page — what the screen can show there.
/// `facts` holds one entry per setup, the lesson's first.
fn check_placeholders(lesson: &Lesson, facts: &[Option<Facts>], problems: &mut Vec<Problem>) {
    let root = FieldPath::root();
    let mut in_force = 0;
    for (i, page) in lesson.pages.iter().enumerate() {
        if page.setup.is_some() {
            in_force += 1;
        }
        let mut settings: Vec<String> = Vec::new();
        let page_facts = facts.get(in_force).and_then(Option::as_ref);
        if page_facts.is_none_or(|f| f.agent_failed) {
            // The setup's environment or agent is already reported as wrong.
            continue;
        }
        if let Some(f) = page_facts {
            settings.extend(f.params.iter().map(|s| s.name.to_string()));
            settings.extend(f.env_args.iter().map(|a| format!("env.{a}")));
        }
        settings.retain(|s| !text::PLACEHOLDERS.contains(&s.as_str()));
        let path = root.key("page").index(i).key("text");
        for name in text::placeholders(&page.text) {
            if let Some(why) = page_facts.and_then(|f| not_shown_here(name, f)) {
                problems.push(Problem::new(
                    path.clone(),
                    format!("unknown placeholder `{{{name}}}`: {why}"),
                ));
                continue;
            }
            let known = text::PLACEHOLDERS.contains(&name) || settings.iter().any(|k| k == name);
            if !known && !text::is_state_value(name) {
                let mut refs: Vec<&str> = text::PLACEHOLDERS.to_vec();
                refs.extend(settings.iter().map(String::as_str));
                problems.push(Problem::new(
                    path.clone(),
                    format!(
                        "unknown placeholder `{{{name}}}`{}; a page can show {}, V(STATE){}{} (write `{{{{` for a literal brace)",
                        params::did_you_mean(name, &refs),
                        text::PLACEHOLDERS.join(", "),
                        if settings.is_empty() { "" } else { ", and this page's settings: " },
                        settings.join(", ")
                    ),
                ));
            }
        }
    }
}

/// Why a known placeholder has no value on a page with these facts: a planner's numbers
/// without a planner, a state the environment does not have.
fn not_shown_here(name: &str, facts: &Facts) -> Option<String> {
    /// The numbers only a planner has (`gamma` is also an agent's hyperparameter).
    const PLANNER_ONLY: &[&str] = &["delta", "sweeps", "theta"];
    if PLANNER_ONLY.contains(&name) && !facts.has_planner {
        return Some("only a page whose setup has a planner shows it".to_string());
    }
    if text::is_state_value(name) {
        if !facts.has_planner {
            return Some("a state's value V(S) is shown on a page whose setup has a planner".to_string());
        }
        let state: usize = name[2..name.len() - 1].parse().unwrap_or(usize::MAX);
        if let Some(n) = facts.n_states
            && state >= n
        {
            return Some(format!("the environment has states 0..{n}"));
        }
    }
    None
}
