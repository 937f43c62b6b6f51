//! The lesson scripts in `tests/scripts/` run through the real binary (`rltutor script`),
//! each with a data directory of its own so that nothing touches the user's progress; and
//! the script mode's contract: byte-identical output run to run, the same numbers as
//! `rltutor run`, exit 2 naming FILE:LINE for a bad line, exit 1 for a failed `expect`.

use crate::support::script_to_last_page;
use std::path::{Path, PathBuf};
use std::process::Output;

fn scripts_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scripts")
}

/// `rltutor ARGS` with a data directory (and home) of its own, removed afterwards.
fn rltutor(args: &[&str]) -> Output {
    let home = crate::support::temp_dir();
    crate::support::command_in(home.path())
        .args(args)
        .env_remove("NO_COLOR")
        .output()
        .expect("run rltutor")
}

/// The script `text` as `NAME.script` in a folder that lives as long as the guard.
fn script_file(name: &str, text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = crate::support::temp_dir();
    let path = dir.path().join(format!("{name}.script"));
    std::fs::write(&path, text).expect("write a script");
    (dir, path)
}

/// Runs the script `text` (with `extra` arguments): where it was, and what it printed.
fn run_script_text(name: &str, text: &str, extra: &[&str]) -> (PathBuf, Output) {
    let (_dir, path) = script_file(name, text);
    let mut args = vec!["script", path.to_str().expect("utf-8 path")];
    args.extend_from_slice(extra);
    let out = rltutor(&args);
    (path, out)
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn lesson_scripts() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(scripts_dir())
        .expect("tests/scripts exists")
        .map(|e| e.expect("a folder entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "script"))
        .collect();
    files.sort();
    files
}

/// Every script passes, and prints the same bytes when run again.
#[test]
fn every_lesson_script_passes() {
    let files = lesson_scripts();
    assert!(!files.is_empty(), "no scripts in tests/scripts");
    // Two at a time: the scripts are independent processes.
    let failures: Vec<String> = std::thread::scope(|scope| {
        let handles: Vec<_> = files
            .chunks(files.len().div_ceil(2))
            .map(|chunk| {
                scope.spawn(move || {
                    chunk
                        .iter()
                        .filter_map(|file| {
                            let path = file.to_str().expect("utf-8 path");
                            let out = rltutor(&["script", path]);
                            if !out.status.success() {
                                return Some(format!(
                                    "{} exited {:?}:\n{}",
                                    file.display(),
                                    out.status.code(),
                                    stderr(&out)
                                ));
                            }
                            // Virtual time: a second run prints the very same bytes.
                            let again = rltutor(&["script", path]);
                            (again.stdout != out.stdout).then(|| {
                                format!("{} printed different output on a second run", file.display())
                            })
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("a script runner thread"))
            .collect()
    });
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn every_lesson_has_a_script() {
    let have: Vec<String> = lesson_scripts()
        .iter()
        .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .collect();
    let missing: Vec<String> = rltutor::lesson::builtin()
        .into_iter()
        .map(|l| l.id)
        .filter(|id| !have.contains(id))
        .collect();
    assert!(
        missing.is_empty(),
        "lessons without a script in tests/scripts/: {missing:?}"
    );
    // And a second one showing that the untouched defaults, trained, do not pass.
    let no_failing: Vec<String> = rltutor::lesson::builtin()
        .into_iter()
        .map(|l| l.id)
        .filter(|id| !have.contains(&format!("{id}.defaults-fail")))
        .collect();
    assert!(
        no_failing.is_empty(),
        "lessons without a NAME.defaults-fail script in tests/scripts/: {no_failing:?}"
    );
}

#[test]
fn a_script_prints_the_same_bytes_every_run() {
    let file = scripts_dir().join("taxi.script");
    let file = file.to_str().expect("utf-8 path");
    let first = rltutor(&["script", file]);
    let second = rltutor(&["script", file]);
    assert!(first.status.success(), "{}", stderr(&first));
    assert!(stdout(&first).contains("--- snapshot challenge-passed ---"));
    assert_eq!(first.stdout, second.stdout);
}

/// Reads `print metrics` lines.
fn metrics_lines(out: &Output) -> Vec<serde_json::Value> {
    stdout(out)
        .lines()
        .filter(|l| l.starts_with("{\"lesson\""))
        .map(|l| serde_json::from_str(l).expect("a JSON metrics line"))
        .collect()
}

/// Two JSON numbers (`1` and `1.0` alike) as exactly the same f64.
#[track_caller]
fn assert_same(ours: &serde_json::Value, theirs: &serde_json::Value, what: &str) {
    let (a, b) = (ours.as_f64(), theirs.as_f64());
    assert!(a.is_some() && a == b, "{what}: script {ours}, run {theirs}");
}

fn run_summary(args: &[&str]) -> serde_json::Value {
    let out = rltutor(args);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    let last = text.lines().last().expect("a summary line");
    serde_json::from_str(last).expect("JSON")
}

#[test]
fn a_script_reaches_the_numbers_of_rltutor_run() {
    // Taxi, Q-learning, by episodes, with a seed and a live edit made in the panel; then
    // FrozenLake (slippery, page 7) by steps. `run` gets the page's settings as --set.
    let cases = [
        (
            "taxi",
            5,
            "seed 3\nset alpha 0.2\ntrain 1500 episodes\neval 100\n",
            "3",
            "alpha=0.2",
            ["--episodes", "1500"],
            "100",
        ),
        (
            "frozen-lake",
            7,
            "train 20000 steps\neval 500\n",
            "0",
            "",
            ["--steps", "20000"],
            "500",
        ),
    ];
    for (id, page, commands, seed, edit, budget, eval) in cases {
        let lesson = rltutor::lesson::builtin()
            .into_iter()
            .find(|l| l.id == id)
            .expect("a built-in lesson");
        let setup = lesson.setup_at(page - 1).clone();
        let agent = setup.agent.as_ref().expect("an agent page").kind.clone();
        let mut text = format!("lesson {id}\n");
        text.push_str(&"key right\n".repeat(page - 1));
        text.push_str(&format!(
            "expect screen \"Page {page}/\"\n{commands}print metrics\n"
        ));
        let (_, out) = run_script_text(id, &text, &[]);
        assert!(out.status.success(), "{id}: {}", stderr(&out));
        let script = &metrics_lines(&out)[0];

        let mut args: Vec<String> = ["run", "--env", &setup.env, "--agent", &agent, "--seed", seed]
            .iter()
            .map(|s| s.to_string())
            .collect();
        for (k, v) in setup.env_arg_pairs() {
            args.extend(["--env-arg".to_string(), format!("{k}={v}")]);
        }
        for (k, v) in setup
            .agent
            .as_ref()
            .map(|a| a.setting_pairs())
            .unwrap_or_default()
        {
            args.extend(["--set".to_string(), format!("{k}={v}")]);
        }
        if !edit.is_empty() {
            args.extend(["--set".to_string(), edit.to_string()]);
        }
        args.extend(budget.iter().map(|s| s.to_string()));
        args.extend(["--eval-episodes", eval, "--json"].iter().map(|s| s.to_string()));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let run = run_summary(&args);
        for (ours, theirs) in [
            ("episodes", &run["episodes"]),
            ("steps", &run["env_steps"]),
            ("mean_return_100", &run["mean_return_100"]),
            ("eval_mean_return", &run["eval"]["mean_return"]),
            ("eval_success_rate", &run["eval"]["success_rate"]),
        ] {
            assert_same(&script[ours], theirs, &format!("{id}: {ours}"));
        }
        if id == "frozen-lake" {
            assert_eq!(script["steps"], 20000);
        }
    }
}

/// Every lesson whose challenge is graded by a greedy evaluation (`evaluate`, `fix`): its challenge setup
/// trained by `rltutor run --lesson ID` and by a script on the lesson's last page gives
/// the same numbers. (Short budgets for the slow agents: the lesson scripts pass the
/// challenges themselves.)
#[test]
fn a_lesson_script_reaches_the_numbers_of_run_lesson() {
    use rltutor::lesson::Goal;
    let mut compared = Vec::new();
    for lesson in rltutor::lesson::builtin() {
        let (Some(Goal::Evaluate { eval_episodes, .. }) | Some(Goal::Fix { eval_episodes, .. })) = lesson
            .challenges
            .iter()
            .map(|c| &c.goal)
            .find(|g| g.budget().is_some())
        else {
            continue;
        };
        let id = lesson.id.as_str();
        // The budgets: a script's `train` on the challenge's page stops there.
        let (episodes, eval) = match id {
            "taxi" => (3000, 100),
            "frozen-lake" => (5000, eval_episodes.unwrap_or(100)),
            // Its broken page's policy collapses at episode 78 of seed 0 (training stops).
            "policy-gradient" => (60, 10),
            // Enough for DQN to pass its `learning_starts` and take gradient steps.
            _ => (80, 10),
        };
        let pages = lesson.pages.len();
        let text = script_to_last_page(id, pages)
            + &format!("train {episodes} episodes\neval {eval}\nprint metrics\n");
        let (_, out) = run_script_text(id, &text, &[]);
        assert!(out.status.success(), "{id}: {}", stderr(&out));
        let script = &metrics_lines(&out)[0];
        let run = run_summary(&[
            "run",
            "--lesson",
            id,
            "--episodes",
            &episodes.to_string(),
            "--eval-episodes",
            &eval.to_string(),
            "--json",
        ]);
        // Both stop the same way; at the end of its budget `run` grades the best network the
        // checks kept, and reports the last one (the one the tutor still holds) beside it.
        let eval = if run["last"].is_object() {
            &run["last"]["eval"]
        } else {
            &run["eval"]
        };
        for (ours, theirs) in [
            ("episodes", &run["episodes"]),
            ("steps", &run["env_steps"]),
            ("mean_return_100", &run["mean_return_100"]),
            ("eval_mean_return", &eval["mean_return"]),
            ("eval_success_rate", &eval["success_rate"]),
        ] {
            assert_same(&script[ours], theirs, &format!("{id}: {ours}"));
        }
        compared.push(lesson.id.clone());
    }
    assert!(
        compared.iter().any(|id| id == "taxi") && compared.iter().any(|id| id == "frozen-lake"),
        "{compared:?}"
    );
}

/// The tutor (through a script) and `rltutor run` train with the one solved check: on the
/// cartpole-dqn challenge page (DQN, seed 1) both stop at the same episode and step, keep
/// the same network (the same check mean), and that network evaluates the same.
#[test]
fn the_tutor_and_run_stop_at_the_same_episode_with_the_same_kept_network() {
    let id = "cartpole-dqn";
    let lesson = rltutor::lesson::builtin()
        .into_iter()
        .find(|l| l.id == id)
        .unwrap();
    let pages = lesson.pages.len();
    let text = script_to_last_page(id, pages)
        + "train 2000 episodes\nexpect screen \"solved at episode\"\nexpect screen \"learning paused\"\neval 100\nprint metrics\n";
    let (_, out) = run_script_text(id, &text, &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    let script = &metrics_lines(&out)[0];
    assert_eq!(script["status"], "solved", "{script}");
    let run = run_summary(&["run", "--lesson", id, "--json"]);
    assert_eq!(run["stopped_when_solved"], true, "{run}");
    for (ours, theirs) in [
        ("solved_at", &run["stopped_at"]["episode"]),
        ("episodes", &run["episodes"]),
        ("steps", &run["env_steps"]),
        ("best_check_episode", &run["best"]["episode"]),
        ("best_check_mean", &run["best"]["check_mean"]),
        ("eval_mean_return", &run["eval"]["mean_return"]),
    ] {
        assert_same(&script[ours], theirs, ours);
    }
    assert!(run["eval"]["mean_return"].as_f64().unwrap() >= 475.0, "{run}");
}

/// Runs the script `text`, which exits 2 naming `FILE:LINE:` and `needle`; its error output.
fn refused_at(name: &str, text: &str, line: usize, needle: &str) -> String {
    let (path, out) = run_script_text(name, text, &[]);
    assert_eq!(out.status.code(), Some(2), "{text}");
    let err = stderr(&out);
    assert!(
        err.contains(&format!("{}:{line}:", path.display())) && err.contains(needle),
        "{text}: {err}"
    );
    err
}

#[test]
fn a_malformed_line_exits_2_naming_the_line_and_the_commands() {
    let (path, out) = run_script_text("bad", "# fine\nlesson taxi\n\ntrian 5 episodes\n", &[]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(err.contains(&format!("{}:4:", path.display())), "{err}");
    assert!(
        err.contains("`trian`") && err.contains("did you mean `train`"),
        "{err}"
    );
    assert!(
        err.contains("The commands are:") && err.contains("expect metric NAME OP VALUE"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    // Nothing ran: the bad line is found before the first line runs.
    assert!(out.stdout.is_empty());

    for (text, needle) in [
        ("key nope\n", "unknown key `nope`"),
        ("expect metric episodes ~ 3\n", "unknown comparison `~`"),
        ("lesson taxo\n", "unknown lesson `taxo` (did you mean `taxi`?)"),
        ("set alpha\n", "set PARAM VALUE"),
        ("size 10by10\n", "bad size `10by10`"),
    ] {
        refused_at("bad", text, 1, needle);
    }
}

#[test]
fn a_line_that_cannot_run_exits_2_naming_the_line() {
    for (text, line, needle) in [
        (
            "lesson taxi\nkey right\nkey right\nkey right\nkey right\nset lambda 3\n",
            6,
            "`lambda` is not in this page's hyperparameter panel; it has: alpha, gamma, epsilon",
        ),
        (
            "lesson taxi\nkey right\nkey right\nkey right\nkey right\nset alpha 7\n",
            6,
            "the panel refused `alpha 7`",
        ),
        ("lesson taxi\nsweep 3\n", 2, "use `train N steps|episodes`"),
        ("train 3 steps\n", 1, "needs an open lesson"),
        ("key q\nmenu\n", 2, "the tutor quit at line 1"),
    ] {
        let err = refused_at("cannot", text, line, needle);
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn a_failed_expect_exits_1_with_expected_actual_and_the_screen() {
    let (path, out) = run_script_text(
        "fails",
        "lesson taxi\ntrain 10 episodes\nexpect metric episodes >= 11\n",
        &[],
    );
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(err.contains(&format!("{}:3:", path.display())), "{err}");
    assert!(
        err.contains("expected metric episodes >= 11, but episodes is 10"),
        "{err}"
    );
    assert!(
        err.contains("the screen (100x30):") && err.contains("Page 1/9"),
        "{err}"
    );

    let (path, out) = run_script_text("fails", "menu\nexpect screen \"no such words\"\n", &[]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(
        err.contains(&format!("{}:2:", path.display())) && err.contains("\"no such words\""),
        "{err}"
    );
    assert!(err.contains("Lessons"), "{err}");

    let (_, out) = run_script_text("fails", "menu\nexpect no screen \"Lessons\"\n", &[]);
    assert_eq!(out.status.code(), Some(1));

    let (_, out) = run_script_text("fails", "lesson taxi\nexpect metric eval_mean_return > 0\n", &[]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("has no value on this page now"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn bad_arguments_exit_2() {
    let (_, out) = run_script_text("ok", "menu\n", &["--size", "wide"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("--size: bad size `wide`"),
        "{}",
        stderr(&out)
    );
    let (_, out) = run_script_text("ok", "menu\n", &["--size", "0x0"]);
    assert_eq!(out.status.code(), Some(2));
    let out = rltutor(&["script", "/no/such/file.script"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("/no/such/file.script"), "{}", stderr(&out));
}

#[test]
fn size_and_out_shape_the_snapshots() {
    let out_dir = crate::support::temp_dir();
    let dir = out_dir.path();
    let (_, out) = run_script_text(
        "sizes",
        "snapshot big\nsize 60x20\nsnapshot small\n",
        &["--size", "120x40", "--out", dir.to_str().expect("utf-8 path")],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(out.stdout.is_empty(), "snapshots go to --out, not stdout");
    let big = std::fs::read_to_string(dir.join("big.txt")).expect("big.txt");
    let small = std::fs::read_to_string(dir.join("small.txt")).expect("small.txt");
    assert_eq!(big.lines().count(), 40);
    assert!(big.lines().all(|l| l.chars().count() <= 120));
    assert!(big.contains("Lessons"));
    assert_eq!(small.lines().count(), 20);
    assert!(small.contains("Please enlarge the terminal"), "{small}");

    // Without --out they print between marked lines.
    let (_, out) = run_script_text("sizes", "snapshot menu\nprint metrics\n", &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.starts_with("--- snapshot menu ---\n"), "{text}");
    assert!(text.contains("--- end snapshot menu ---\n"), "{text}");
    assert!(
        text.ends_with(
            "\"challenge_passed\":null,\"solved_at\":null,\"best_check_episode\":null,\"best_check_mean\":null}\n"
        ),
        "{text}"
    );
}

#[test]
fn the_example_in_the_docs_runs() {
    let docs = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/scripts.md"))
        .expect("docs/scripts.md");
    let example = docs
        .split("```\n")
        .nth(1)
        .expect("a fenced example in docs/scripts.md");
    let (_, out) = run_script_text("docs-example", example, &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stdout(&out).contains("--- snapshot passed ---"));
}

#[test]
fn ascii_applies_to_the_scripted_screen() {
    let (_dir, path) = script_file(
        "ascii",
        "lesson taxi\nkey pagedown pagedown pagedown pagedown\ntrain 30 episodes\nkey n\nsnapshot s\n",
    );
    let out = rltutor(&["--ascii", "script", path.to_str().expect("utf-8 path")]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("Update microscope"), "{text}");
    let odd: Vec<char> = text.chars().filter(|c| !c.is_ascii()).collect();
    assert!(
        odd.is_empty(),
        "non-ASCII characters with --ascii: {odd:?}\n{text}"
    );
}

/// A run that trained before a challenge with a smaller budget was chosen (the pixels
/// lesson's third challenge allows 1 episode) says it is over that budget, on the status
/// line and in the challenge window, and `r` brings it back within it.
#[test]
fn a_run_past_its_challenges_budget_says_so_and_r_resets_it() {
    let text = "size 100x30\nlesson pixels\nkey pagedown pagedown pagedown pagedown pagedown\n\
        train 3 episodes\nkey c\nkey right right\n\
        expect screen \"each trained 1 episode with your settings\"\n\
        expect screen \"Trained so far: episode 3 / 1, over the budget: r resets the agent.\"\n\
        key esc\nexpect screen \"episode 3 / 1 over budget\"\n\
        key r\nexpect no screen \"over budget\"\nexpect screen \"episode 0 / 1\"\n";
    let (_, out) = run_script_text("over-budget", text, &[]);
    assert!(out.status.success(), "{}\n{}", stderr(&out), stdout(&out));
}
