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

#[cfg(test)]
mod tests {
    /// The problems of the lesson file `name` holding `text`, as printed.
    pub(super) fn problems_of(name: &str, text: &str) -> Vec<String> {
        match super::super::parse(name, text) {
            Ok(_) => Vec::new(),
            Err(found) => found.iter().map(|p| p.to_string()).collect(),
        }
    }

    /// Asserts that one of the problems of `name` holding `text` says `expected`.
    pub(super) fn assert_found_in(name: &str, text: &str, expected: &str) {
        let found = problems_of(name, text);
        assert!(
            found.iter().any(|p| p.contains(expected)),
            "expected {expected:?} in {found:#?}"
        );
    }

    /// A lesson made of a header, `body` and one page.
    fn lesson(body: &str) -> String {
        format!(
            "id = \"t\"\ntitle = \"t\"\nsummary = \"s\"\norder = 1\n{body}\n[[page]]\ntitle = \"p\"\ntext = \"t\"\n"
        )
    }

    /// The problems of a lesson made of a header, `body` and one page.
    fn problems(body: &str) -> Vec<String> {
        problems_of("t.toml", &lesson(body))
    }

    fn assert_one(body: &str, expected: &str) {
        assert_found_in("t.toml", &lesson(body), expected);
    }

    #[test]
    fn a_valid_setup_has_no_problems() {
        let body = "[setup]\nenv = \"GridWorld-4x3\"\neditable = [{ name = \"env.noise\", min = 0.0, max = 0.5 }, { name = \"gamma\" }]\n[setup.planner]\nmethod = \"value-iteration\"\ngamma = 1.0\n";
        assert_eq!(problems(body), Vec::<String>::new());
    }

    #[test]
    fn environments_and_their_arguments_are_checked() {
        assert_one(
            "[setup]\nenv = \"FrozenLak-v1\"\n",
            "t.toml:6: setup.env: unknown environment `FrozenLak-v1`",
        );
        assert_one(
            "[setup]\nenv = \"FrozenLake-v1\"\nenv_args = { slippery = true }\n",
            "t.toml:7: setup.env_args.slippery:",
        );
        assert_one(
            "[setup]\nenv = \"GridWorld-4x3\"\neditable = [{ name = \"env.noise\", min = 0.0, max = 1.5 }]\n",
            "t.toml:7: setup.editable[1].max:",
        );
        assert_one(
            "[setup]\nenv = \"GridWorld-4x3\"\neditable = [{ name = \"env.nois\" }]\n",
            "setup.editable[1].name: `GridWorld-4x3` has no argument `nois` (did you mean `noise`?)",
        );
    }

    #[test]
    fn planners_are_checked() {
        assert_one(
            "[setup]\nenv = \"GridWorld-4x4\"\n[setup.planner]\nmethod = \"value-iteraton\"\ngamma = 1.0\n",
            "setup.planner.method: unknown planner method `value-iteraton` (did you mean `value-iteration`?)",
        );
        assert_one(
            "[setup]\nenv = \"GridWorld-4x4\"\n[setup.planner]\nmethod = \"value-iteration\"\ngamma = 1.5\n",
            "t.toml:9: setup.planner.gamma: gamma must be a number in [0, 1], got `1.5`",
        );
        assert_one(
            "[setup]\nenv = \"CartPole-v1\"\n[setup.planner]\nmethod = \"value-iteration\"\ngamma = 0.9\n",
            "setup.env: a planner needs a transition table",
        );
        assert_one(
            "[setup]\nenv = \"GridWorld-4x4\"\n[setup.planner]\nmethod = \"value-iteration\"\ngamma = 0.9\npolicy = \"uniform\"\n",
            "setup.planner.policy: `policy` is only for method = \"policy-evaluation\"",
        );
        assert_one(
            "[setup]\nenv = \"GridWorld-4x4\"\n[setup.agent]\nkind = \"random\"\n[setup.planner]\nmethod = \"value-iteration\"\ngamma = 0.9\n",
            "not both",
        );
    }

    #[test]
    fn agents_and_editable_settings_are_checked() {
        assert_one(
            "[setup]\nenv = \"Taxi-v3\"\n[setup.agent]\nkind = \"q-lerning\"\n",
            "t.toml:8: setup.agent.kind: unknown agent `q-lerning` (did you mean `q-learning`?)",
        );
        assert_one(
            "[setup]\nenv = \"Taxi-v3\"\n[setup.agent]\nkind = \"q-learning\"\nsettings = { epsilon_schedule = \"sometimes\" }\n",
            "setup.agent.settings.epsilon_schedule: epsilon_schedule must be one of: constant",
        );
        assert_one(
            "[setup]\nenv = \"Taxi-v3\"\neditable = [{ name = \"alpha\", min = 0.5, max = 0.1 }]\n[setup.agent]\nkind = \"q-learning\"\n",
            "setup.editable[1].min: min (0.5) is above max (0.1)",
        );
        assert_one(
            "[setup]\nenv = \"Taxi-v3\"\neditable = [{ name = \"epsilon_schedule\", min = 0.0 }]\n[setup.agent]\nkind = \"q-learning\"\n",
            "so it takes no min/max",
        );
        assert_one(
            "[setup]\nenv = \"Taxi-v3\"\neditable = [{ name = \"theta\" }]\n[setup.agent]\nkind = \"q-learning\"\n",
            "setup.editable[1].name: `theta` is not a setting of this setup",
        );
    }

    #[test]
    fn challenges_are_checked() {
        let setup = "[setup]\nenv = \"CartPole-v1\"\n[setup.agent]\nkind = \"random\"\n";
        assert_one(
            &format!(
                "{setup}[challenge]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\nkind = \"evaluate\"\nmetric = \"mean_return\"\nthreshold = 600\n"
            ),
            "challenge.goal.threshold: threshold 600 cannot be reached: an episode of `CartPole-v1` returns at most 500",
        );
        assert_one(
            &format!(
                "{setup}[challenge]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\nkind = \"evaluate\"\nmetric = \"succes_rate\"\nthreshold = 0.5\n"
            ),
            "unknown metric `succes_rate` (did you mean `success_rate`?)",
        );
        assert_one(
            &format!(
                "{setup}[challenge]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\nkind = \"evaluate\"\nmetric = \"success_rate\"\nthreshold = 70\n"
            ),
            "threshold must be a fraction in [0, 1], got `70`",
        );
        assert_one(
            &format!(
                "{setup}[challenge]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\nkind = \"answer\"\nanswer = 0.6\ntolerance = -1\n"
            ),
            "challenge.goal.tolerance: must be a number ≥ 0",
        );
        assert_one(
            &format!(
                "{setup}[challenge]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\nkind = \"evalute\"\n"
            ),
            "(did you mean `evaluate`?)",
        );
        let taxi = "[setup]\nenv = \"Taxi-v3\"\n[setup.agent]\nkind = \"q-learning\"\n";
        let head = "[challenge]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\n";
        assert_one(
            &format!("{taxi}{head}kind = \"predict\"\nterm = \"Q(s,a)\\\"\"\ntolerance = 0.01\n"),
            "challenge.goal.term: the microscope of `q-learning` has no term `Q(s,a)\"`",
        );
        assert_one(
            &format!("{taxi}{head}kind = \"predict\"\nterm = \"Q(s,a)'\"\ncount = 0\ntolerance = 0.01\n"),
            "challenge.goal.count: count must be a whole number in [1, 20], got `0`",
        );
        assert_one(
            &format!(
                "{taxi}{head}kind = \"fix\"\nmetric = \"mean_return\"\nthreshold = 7\nmax_train_episodes = 100\nseeds = 3\nrequired = 4\n"
            ),
            "challenge.goal.required: required must be in [1, seeds = 3], got `4`",
        );
        assert_one(
            &format!("{taxi}{head}kind = \"evaluate\"\nmetric = \"mean_return\"\nthreshold = 7\nseeds = 3\n"),
            "challenge.goal.seeds: grading on seeds trains each seed for the budget",
        );
        assert_one(
            &format!(
                "{taxi}{head}kind = \"choose\"\noptions = [{{ text = \"a\", why = \"w\" }}, {{ text = \"b\", why = \"w\" }}]\n"
            ),
            "challenge.goal.options: exactly one option must have correct = true, got 0",
        );
        let grid =
            "[setup]\nenv = \"GridWorld-4x3\"\n[setup.planner]\nmethod = \"value-iteration\"\ngamma = 1.0\n";
        assert_one(
            &format!(
                "{grid}[challenge]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\nkind = \"policy\"\nparts = [{{ description = \"x\", state = 12, action = 4 }}]\n"
            ),
            "challenge.goal.parts[1].state: state 12 is out of range: the environment has states 0..12",
        );
        assert_one(
            &format!(
                "{setup}[challenge]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\nkind = \"policy\"\nparts = [{{ description = \"x\", state = 0, action = 0 }}]\n"
            ),
            "a `policy` challenge checks a planner's policy",
        );
    }

    #[test]
    fn placeholders_must_be_known_on_their_page() {
        let found = problems("[setup]\nenv = \"Taxi-v3\"\n[setup.agent]\nkind = \"random\"\n");
        assert!(found.is_empty(), "{found:?}");
        let text = "id = \"t\"\ntitle = \"t\"\nsummary = \"s\"\norder = 1\n[setup]\nenv = \"Taxi-v3\"\n[setup.agent]\nkind = \"q-learning\"\n[[page]]\ntitle = \"p\"\ntext = \"\"\"\nα = {alpha}, decay {epsilon_decay}\n{env.max_episode_steps} {V(3)}\nbatch {batch_size}\"\"\"\n";
        let found: Vec<String> = super::super::parse("t.toml", text)
            .unwrap_err()
            .iter()
            .map(|p| p.to_string())
            .collect();
        assert_eq!(found.len(), 2, "{found:?}");
        assert!(
            found[0].starts_with("t.toml:13: page[1].text: unknown placeholder `{V(3)}`: a state's value V(S) is shown on a page whose setup has a planner"),
            "{found:?}"
        );
        assert!(
            found[1].starts_with("t.toml:14: page[1].text: unknown placeholder `{batch_size}`"),
            "{found:?}"
        );
    }

    /// Issue 17, fault 19: a planner's numbers on a page without one, and a state the
    /// environment does not have, are refused.
    #[test]
    fn planner_numbers_need_a_planner_and_a_real_state() {
        assert_one(
            "[setup]\nenv = \"Taxi-v3\"\n[setup.agent]\nkind = \"q-learning\"\n[[page]]\ntitle = \"q\"\ntext = \"delta {delta}\"\n",
            "page[1].text: unknown placeholder `{delta}`: only a page whose setup has a planner shows it",
        );
        assert_one(
            "[setup]\nenv = \"FrozenLake-v1\"\n[setup.planner]\nmethod = \"value-iteration\"\ngamma = 0.9\n[[page]]\ntitle = \"q\"\ntext = \"{V(15)} {V(99)}\"\n",
            "page[1].text: unknown placeholder `{V(99)}`: the environment has states 0..16",
        );
        let ok = problems(
            "[setup]\nenv = \"FrozenLake-v1\"\n[setup.planner]\nmethod = \"value-iteration\"\ngamma = 0.9\n[[page]]\ntitle = \"q\"\ntext = \"{V(15)} {delta} {sweeps}\"\n",
        );
        assert!(ok.is_empty(), "{ok:?}");
    }

    /// Issue 17, fault 19: thresholds above the most an episode can return are refused,
    /// with the bound taken from the environment's rewards (FrozenLake's is 1, not 100).
    #[test]
    fn thresholds_are_bounded_by_the_rewards() {
        let head = "[challenge]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\nkind = \"evaluate\"\nmetric = \"mean_return\"\nmax_train_episodes = 500\n";
        let lake = "[setup]\nenv = \"FrozenLake-v1\"\n[setup.agent]\nkind = \"q-learning\"\n";
        for threshold in ["1.5", "50", "100"] {
            assert_one(
                &format!("{lake}{head}threshold = {threshold}\n"),
                &format!(
                    "threshold {threshold} cannot be reached: an episode of `FrozenLake-v1` returns at most 1"
                ),
            );
        }
        assert!(problems(&format!("{lake}{head}threshold = 0.7\n")).is_empty());
        let taxi = "[setup]\nenv = \"Taxi-v3\"\n[setup.agent]\nkind = \"q-learning\"\n";
        assert_one(
            &format!("{taxi}{head}threshold = 19\n"),
            "threshold 19 cannot be reached",
        );
        assert!(problems(&format!("{taxi}{head}threshold = 8\n")).is_empty());
    }

    /// Issue 17, fault 7: γ = 1 with a positive living reward never converges.
    #[test]
    fn a_planner_that_never_converges_is_refused() {
        let grid = |reward: &str| {
            format!(
                "[setup]\nenv = \"GridWorld-4x3\"\nenv_args = {{ living_reward = {reward} }}\n[setup.planner]\nmethod = \"value-iteration\"\ngamma = 1.0\n"
            )
        };
        assert_one(
            &grid("1.0"),
            "setup.planner.gamma: with gamma = 1 the states of `GridWorld-4x3` can collect positive reward forever",
        );
        assert!(problems(&grid("-0.04")).is_empty());
        let discounted = grid("1.0").replace("gamma = 1.0", "gamma = 0.9");
        assert!(problems(&discounted).is_empty());
    }

    /// Issue 17, bug 13: every mistake of a file at once: unknown keys, wrong types (each
    /// found after a stand-in for the one before) and the checks that need the whole lesson.
    #[test]
    fn every_mistake_of_a_file_is_reported_at_once() {
        let found = problems(
            "[setup]\nenv = \"FrozenLak-v1\"\nseed = \"zero\"\nsed = 3\n[[page]]\ntitle = 5\ntext = \"x\"\n[challenge]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\nkind = \"answer\"\nanswer = 1\ntolerance = \"small\"\n",
        );
        for expected in [
            "setup.sed: unknown key",
            "setup.seed:",
            "page[1].title:",
            "challenge.goal: invalid type: string \"small\"",
            "setup.env: unknown environment `FrozenLak-v1`",
        ] {
            assert!(
                found.iter().any(|p| p.contains(expected)),
                "{expected:?} in {found:#?}"
            );
        }
    }
}
