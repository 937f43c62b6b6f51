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

#[cfg(test)]
mod tests {
    use super::super::tests::{assert_found_in, problems_of};

    /// The problems of `x.toml` holding `text`, as printed.
    fn problems(text: &str) -> Vec<String> {
        problems_of("x.toml", text)
    }

    fn assert_found(text: &str, expected: &str) {
        assert_found_in("x.toml", text, expected);
    }

    /// Each lesson text reports its problem.
    fn assert_each_found(cases: &[(String, &str)]) {
        for (text, expected) in cases {
            assert_found(text, expected);
        }
    }

    fn assert_clean(text: &str) {
        assert_eq!(problems(text), Vec::<String>::new());
    }

    const AGENT: &str = "id = \"a\"\ntitle = \"t\"\nsummary = \"s\"\norder = 1\n[setup]\nenv = \"FrozenLake-v1\"\nEDITABLE\n[setup.agent]\nkind = \"q-learning\"\n[[page]]\ntitle = \"p\"\ntext = \"TEXT\"\n";
    const PLANNER: &str = "id = \"p\"\ntitle = \"t\"\nsummary = \"s\"\norder = 1\n[setup]\nenv = \"GridWorld-4x3\"\n[setup.planner]\nmethod = \"METHOD\"\ngamma = 0.9\n[[page]]\ntitle = \"p\"\ntext = \"TEXT\"\n";

    fn agent(text: &str, editable: &str) -> String {
        AGENT.replace("TEXT", text).replace("EDITABLE", editable)
    }

    fn planner(text: &str, method: &str) -> String {
        PLANNER.replace("TEXT", text).replace("METHOD", method)
    }

    #[test]
    fn a_syntax_error_and_a_missing_id_say_where_and_what() {
        assert_found(
            "id = \"x\"\ntitle = \"t\" \"u\"\n",
            "x.toml:2: (file): unexpected key or value",
        );
        assert_found("id = \"x\"\ntitle = \"t\" \"u\"\n", "a `key = value` per line");
        let no_id = AGENT
            .replace("id = \"a\"\n", "")
            .replace("TEXT", "t")
            .replace("EDITABLE", "");
        assert_found(&no_id, "x.toml:1: (file): missing field `id`");
    }

    #[test]
    fn braces_that_show_as_literal_text_are_reported() {
        assert_each_found(&[
            (
                agent("ε is {Epsilon}", ""),
                "x.toml:12: page[1].text: `{Epsilon}` is not a placeholder and shows as written (did you mean `{epsilon}`?)",
            ),
            (
                planner("value {v(8)}", "value-iteration"),
                "`{v(8)}` is not a placeholder and shows as written (did you mean `{V(8)}`?)",
            ),
            (
                agent("ε is {epsilon and more", ""),
                "`{epsilon` has no closing `}` and shows as written: write `{epsilon}`",
            ),
        ]);
        // Literal braces that are no placeholder's shape stay allowed.
        assert_clean(&agent("S = {0, 1}; {{epsilon}} is literal; {a, b}", ""));
    }

    #[test]
    fn agent_numbers_on_a_planner_page_are_reported() {
        assert_each_found(&[
            (
                planner("α is {alpha}, {episodes} episodes", "value-iteration"),
                "placeholder `{alpha}` has no value on a page whose setup runs a planner",
            ),
            (
                planner("{episodes}", "value-iteration"),
                "placeholder `{episodes}` has no value",
            ),
        ]);
        assert_clean(&planner(
            "γ {gamma}, sweeps {sweeps}, V {V(0)}",
            "value-iteration",
        ));
    }

    #[test]
    fn a_method_spelt_otherwise_is_reported() {
        assert_found(
            &planner("t", "value_iteration"),
            "x.toml:8: setup.planner.method: write `value-iteration`: `value_iteration` is read as it",
        );
        assert_found(&planner("t", "VI"), "write `value-iteration`");
    }

    #[test]
    fn a_start_outside_the_editable_range_is_reported() {
        let e = "editable = [{ name = \"decay_episodes\", min = 100, max = 10000 }]";
        assert_found(
            &agent("t", e),
            "setup.editable[1]: `decay_episodes` starts at 24000 (the agent's default), outside its editable range 100–10000",
        );
        let within = agent("t", e).replace(
            "kind = \"q-learning\"",
            "kind = \"q-learning\"\nsettings = { decay_episodes = 5000 }",
        );
        assert_clean(&within);
    }

    #[test]
    fn an_evaluate_goal_needs_a_budget_and_policy_parts_a_state_that_can_choose() {
        let goal = "\n[[challenge]]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\nkind = \"evaluate\"\nmetric = \"success_rate\"\nthreshold = 0.5\n";
        assert_found(
            &(agent("t", "") + goal),
            "challenge[1].goal.max_train_episodes: an evaluate goal needs a training budget",
        );
        let with_budget = agent("t", "") + goal + "max_train_episodes = 500\n";
        assert_clean(&with_budget);
        // GridWorld-4x3: state 5 is the wall, 3 the +1 exit; 0 can choose.
        let policy = "\n[[challenge]]\ndescription = \"d\"\nsolution = \"s\"\n[challenge.goal]\nkind = \"policy\"\nparts = [{ description = \"a\", state = 5, action = 1 }, { description = \"b\", state = 3, action = 1 }, { description = \"c\", state = 0, action = 1 }]\n";
        let found = problems(&(planner("t", "value-iteration") + policy));
        let fixed: Vec<&String> = found
            .iter()
            .filter(|p| p.contains("is a wall or a terminal state"))
            .collect();
        assert_eq!(fixed.len(), 2, "{found:#?}");
        assert!(
            fixed[0].contains("parts[1].state: state 5") && fixed[1].contains("parts[2].state: state 3"),
            "{fixed:#?}"
        );
    }
}
