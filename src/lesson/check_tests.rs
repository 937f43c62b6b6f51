//! The lesson checker's tests, through `parse` (which runs the checker): in a file of their
//! own so that no file of the checker takes a name from `load.rs`, which takes the checker.

mod checker {
    /// The problems of the lesson file `name` holding `text`, as printed.
    pub(crate) fn problems_of(name: &str, text: &str) -> Vec<String> {
        match crate::lesson::parse(name, text) {
            Ok(_) => Vec::new(),
            Err(found) => found.iter().map(|p| p.to_string()).collect(),
        }
    }

    /// Asserts that one of the problems of `name` holding `text` says `expected`.
    pub(crate) fn assert_found_in(name: &str, text: &str, expected: &str) {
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
        let found: Vec<String> = crate::lesson::parse("t.toml", text)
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

/// The teaching checks (`check/teach.rs`).
mod teach {
    use super::checker::{assert_found_in, problems_of};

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
