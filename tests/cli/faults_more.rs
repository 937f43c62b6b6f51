//! More faults from the fault hunt (issue 17), through the real binary: colour only where
//! it is wanted and its meaning kept in words (bug 11), `--csv` streamed (fault 4), a loaded
//! agent never silently replaced (15), saves never beside a clobbered temp file (17),
//! script metrics checked before anything runs (18), save counters that cannot wrap (20),
//! and the unclear messages (22, 24).

use crate::support::{
    assert_ok, assert_shows, edited_lesson_dir, refused, rltutor_in, run_loaded, run_script_in, text,
};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The quickest run there is.
const RANDOM_TAXI: [&str; 5] = ["run", "--env", "Taxi-v3", "--agent", "random"];

/// `rltutor ARGS` under `script(1)`, which gives it a terminal (a pty), with standard input
/// closed; `None`, and a notice that the test is skipped, where script(1) is not installed.
#[cfg(unix)]
fn on_a_terminal(args: &str) -> Option<Command> {
    if Command::new("script").arg("--version").output().is_err() {
        eprintln!("skipped: script(1) is not installed");
        return None;
    }
    let command = format!("{} {args}", env!("CARGO_BIN_EXE_rltutor"));
    let mut script = Command::new("script");
    script
        .args(["-q", "-e", "-c", &command, "/dev/null"])
        .stdin(Stdio::null());
    Some(script)
}

fn fixture_save(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/saves")
        .join(name)
}

/// `env render` with stdout a pipe: no escape code, and the taxi, passenger and
/// destination (which Gymnasium marks only by colour) said in words.
#[test]
fn render_without_a_terminal_has_no_colour_and_says_what_colour_marked() {
    let data = crate::support::temp_dir();
    let render = |extra: &[&str]| {
        let out = rltutor_in(data.path(), &[&["env", "render"][..], extra].concat());
        assert_ok(&out);
        text(&out.stdout)
    };
    let taxi = render(&["Taxi-v3", "--state", "328"]);
    assert!(!taxi.contains('\u{1b}'), "{taxi:?}");
    assert!(
        taxi.ends_with("taxi at row 3, col 1, empty; passenger waiting at Y; destination R\n"),
        "{taxi}"
    );
    for letter in ['R', 'G', 'Y', 'B'] {
        assert!(taxi.contains(letter), "{letter} kept: {taxi}");
    }
    assert_eq!(taxi, render(&["Taxi-v3", "--state", "328", "--plain"]));
    assert_eq!(taxi, render(&["Taxi-v3", "--state", "328", "--color", "never"]));
    let carrying = render(&["Taxi-v3", "--state", "17"]);
    assert!(
        carrying.ends_with("taxi at row 0, col 0, carrying the passenger; destination G\n"),
        "{carrying}"
    );
    let lake = render(&["FrozenLake-v1", "--state", "5"]);
    assert!(lake.ends_with("agent at row 1, col 1 (state 5)\n"), "{lake}");
    let coloured = render(&["Taxi-v3", "--state", "328", "--color", "always"]);
    assert!(coloured.contains("\u{1b}[43m"), "{coloured:?}");
    assert!(!coloured.contains("taxi at row"), "{coloured}");
}

/// On a terminal (a pty from `script(1)`), colour unless NO_COLOR is set and non-empty.
#[cfg(unix)]
#[test]
fn on_a_terminal_no_color_turns_colour_off() {
    if on_a_terminal("").is_none() {
        return;
    }
    let on_a_tty = |no_color: Option<&str>| {
        let mut script = on_a_terminal("env render Taxi-v3 --state 328").unwrap();
        script.env_remove("NO_COLOR");
        if let Some(value) = no_color {
            script.env("NO_COLOR", value);
        }
        let out = script.output().expect("script runs");
        assert_ok(&out);
        text(&out.stdout)
    };
    assert!(on_a_tty(None).contains("\u{1b}[43m"), "colour on a terminal");
    assert!(
        on_a_tty(Some("")).contains("\u{1b}[43m"),
        "an empty NO_COLOR is unset"
    );
    let plain = on_a_tty(Some("1"));
    assert!(!plain.contains('\u{1b}'), "{plain:?}");
    assert!(plain.contains("taxi at row 3, col 1"), "{plain}");
}

/// A run of 10^12 steps with `--csv`: the rows go to a temporary file as episodes end (not
/// into memory until the end); the file appears only when training is over, and a signal
/// stops the run without leaving the temporary file behind.
#[cfg(unix)]
#[test]
fn csv_rows_are_streamed_and_a_signal_leaves_nothing_behind() {
    let data = crate::support::temp_dir();
    let dir = crate::support::new_folder(data.path(), "out");
    let csv = dir.join("rows.csv");
    let child = Command::new(env!("CARGO_BIN_EXE_rltutor"))
        .args([
            "run",
            "--env",
            "CartPole-v1",
            "--agent",
            "random",
            "--steps",
            "1000000000000",
        ])
        .arg("--csv")
        .arg(&csv)
        .env("XDG_DATA_HOME", data.path())
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let temp_size = || {
        std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap())
            .filter(|e| e.file_name().to_string_lossy().starts_with(".rltutor-"))
            .map(|e| e.metadata().unwrap().len())
            .max()
    };
    let start = std::time::Instant::now();
    while temp_size().unwrap_or(0) < 200_000 {
        assert!(
            start.elapsed().as_secs() < 120,
            "rows reach the file while training runs"
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    assert!(!csv.exists(), "the file appears only when training ends");
    let status = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    assert_shows(&out.stderr, &["stopped by SIGTERM"]);
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "nothing left behind");
}

/// `--load` with a setting that rebuilds the agent is refused by name; a live one applies.
#[test]
fn a_loaded_agent_is_never_silently_replaced() {
    let data = crate::support::temp_dir();
    let save = fixture_save("save_cp_dqn.json");
    let out = run_loaded(data.path(), &save, &["--set", "hidden=32"]);
    refused(
        &out,
        &[
            "hidden",
            "restarts the agent",
            "save_cp_dqn.json",
            "learning_rate",
        ],
    );
    let out = run_loaded(data.path(), &save, &["--set", "learning_rate=0.001"]);
    assert_ok(&out);
}

/// `--save dir/agent.json` uses a fresh temporary name: a file called like the old fixed
/// one is neither overwritten nor removed, and nothing else is left.
#[test]
fn a_save_never_touches_a_file_named_like_a_temporary_one() {
    let data = crate::support::temp_dir();
    let dir = crate::support::new_folder(data.path(), "out");
    let bystander = dir.join("agent.tmp-rltutor");
    std::fs::write(&bystander, "mine").unwrap();
    let target = dir.join("agent.json");
    let save = ["--episodes", "1", "--save", target.to_str().unwrap()];
    let out = rltutor_in(data.path(), &[&RANDOM_TAXI[..], &save].concat());
    assert_ok(&out);
    assert_eq!(std::fs::read_to_string(&bystander).unwrap(), "mine");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2);
}

/// An unknown metric in a script is a mistake in the script: exit 2 before any line runs
/// (nothing printed, no training), naming the line and the metrics.
#[test]
fn an_unknown_metric_is_refused_before_the_script_runs() {
    let data = crate::support::temp_dir();
    let body = "lesson taxi\nprint metrics\ntrain 100000 episodes\nexpect metric happiness >= 1\n";
    let start = std::time::Instant::now();
    let out = run_script_in(data.path(), None, "happy.script", body, &[]);
    refused(
        &out,
        &[
            "happy.script:4:",
            "`happiness`",
            "mean_return_100",
            "eval_mean_return",
        ],
    );
    assert_eq!(text(&out.stdout), "", "no line ran");
    assert!(start.elapsed().as_secs() < 60);
}

/// A save whose counters were edited near the 64-bit maximum would wrap (or stop the
/// program) as training continues: refused, naming the field.
#[test]
fn save_counters_that_would_wrap_are_refused() {
    let data = crate::support::temp_dir();
    let edit = |name: &str, path: &[&str]| {
        let mut json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(fixture_save(name)).unwrap()).unwrap();
        let mut at = &mut json;
        for key in path {
            at = &mut at[*key];
        }
        *at = serde_json::json!(u64::MAX);
        let file = data.path().join(name);
        std::fs::write(&file, json.to_string()).unwrap();
        file
    };
    for (name, path, field) in [
        ("save_taxi_q-learning.json", &["episode"][..], "`episode`"),
        (
            "save_cp_dqn.json",
            &["counters", "env_steps"][..],
            "`counters.env_steps`",
        ),
    ] {
        let file = edit(name, path);
        let out = rltutor_in(
            data.path(),
            &["run", "--load", file.to_str().unwrap(), "--episodes", "1"],
        );
        refused(&out, &[field, "18446744073709551615", "damaged"]);
    }
}

/// An agent without hyperparameters says so, instead of an empty list.
#[test]
fn setting_a_hyperparameter_of_the_random_agent_says_it_has_none() {
    let data = crate::support::temp_dir();
    let out = rltutor_in(data.path(), &[&RANDOM_TAXI[..], &["--set", "alpha=0.2"]].concat());
    refused(&out, &["`alpha`", "takes no hyperparameters"]);
}

/// Settings inside the documented ranges that need gigabytes are refused at once with the
/// figure, before anything is allocated.
#[test]
fn settings_that_need_gigabytes_are_refused_with_the_figure() {
    let data = crate::support::temp_dir();
    let cartpole = |agent: &str, settings: &[&str]| {
        let run = ["run", "--env", "CartPole-v1", "--agent", agent, "--episodes", "0"];
        rltutor_in(data.path(), &[&run[..], settings].concat())
    };
    let start = std::time::Instant::now();
    let giant = [
        "--set",
        "hidden=4096,4096,4096,4096,4096,4096,4096,4096",
        "--set",
        "batch_size=4096",
    ];
    let out = cartpole("dqn", &giant);
    refused(&out, &["about 7.0 GB", "hidden", "batch_size"]);
    assert!(start.elapsed().as_secs() < 30, "refused before allocating");
    let out = cartpole("imitation", &["--set", "games=10000000", "--eval-episodes", "1"]);
    assert_ok(&out);
    assert_shows(&out.stderr, &["up to 120.0 GB"]);
}

/// A save whose `kind` was edited says which agent it holds; a non-ASCII tile is named.
#[test]
fn unclear_messages_name_the_real_mistake() {
    let data = crate::support::temp_dir();
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixture_save("save_taxi_q-learning.json")).unwrap())
            .unwrap();
    json["kind"] = serde_json::json!("dqn");
    let file = data.path().join("edited.json");
    std::fs::write(&file, json.to_string()).unwrap();
    let out = rltutor_in(
        data.path(),
        &["run", "--load", file.to_str().unwrap(), "--episodes", "0"],
    );
    refused(&out, &["a `q-learning` agent, not a `dqn` one", "`kind`"]);

    let out = rltutor_in(
        data.path(),
        &[
            "env",
            "render",
            "FrozenLake-v1",
            "--env-arg",
            "desc=SFFF,FHFH,FFFH,HFFÄ",
            "--state",
            "0",
        ],
    );
    refused(&out, &["`Ä` is not a tile"]);
}

/// One of a thing is singular in the summaries.
#[test]
fn one_episode_is_singular() {
    let data = crate::support::temp_dir();
    let out = rltutor_in(
        data.path(),
        &[&RANDOM_TAXI[..], &["--episodes", "1", "--eval-episodes", "1"]].concat(),
    );
    assert_ok(&out);
    let summary = text(&out.stdout);
    assert!(summary.contains("for 1 episode ("), "{summary}");
    assert!(summary.contains("over 1 episode:"), "{summary}");
    assert!(summary.contains("the last 1 training episode:"), "{summary}");
    assert!(!summary.contains(" 1 episodes"), "{summary}");
}

/// `--set help` and `lessons` line their columns up however long a name is: each
/// column starts at the same display column on every line.
#[test]
fn columns_line_up_for_long_names() {
    let data = crate::support::temp_dir();
    let help = text(
        &rltutor_in(
            data.path(),
            &["run", "--env", "CartPole-v1", "--agent", "ppo", "--set", "help"],
        )
        .stdout,
    );
    let rows: Vec<&str> = help
        .lines()
        .filter(|l| l.starts_with("  ") && !l.starts_with("   "))
        .collect();
    assert!(
        rows.iter().any(|r| r.starts_with("  normalize_advantage ")),
        "{help}"
    );
    let column = |row: &str, word: &str| row.find(word).map(|i| row[..i].chars().count());
    let at = column(rows[0], " default ");
    assert!(rows.iter().all(|r| column(r, " default ") == at), "{help}");

    let dir = edited_lesson_dir(data.path(), "02-mdp.toml", "long.toml", |good| {
        good.replacen("id = \"mdp\"", "id = \"a-lesson-with-a-very-long-identifier\"", 1)
            .replacen(
                "title = \"Markov decision processes\"",
                "title = \"Markov decision processes, explained at great length for γ-lovers\"",
                1,
            )
            .replacen("order = 2", "order = 99", 1)
    });
    let out = rltutor_in(data.path(), &["--lessons-dir", dir.to_str().unwrap(), "lessons"]);
    assert_ok(&out);
    let list = text(&out.stdout);
    // The first line of each lesson: its id at column 0; the mark after the padded title.
    let firsts: Vec<&str> = list
        .split("\n\n")
        .filter_map(|block| block.lines().next())
        .filter(|l| !l.starts_with(' ') && !l.starts_with("Open one"))
        .collect();
    assert!(firsts.len() >= 2, "{list}");
    let title_at = |line: &str, title_start: &str| column(line, title_start);
    let long_line = firsts.iter().find(|l| l.starts_with("a-lesson-with")).unwrap();
    let mdp_line = firsts.iter().find(|l| l.starts_with("mdp ")).unwrap();
    assert_eq!(
        title_at(long_line, " Markov"),
        title_at(mdp_line, " Markov"),
        "{list}"
    );
    let width =
        |l: &str| l.trim_end().chars().count() - l.trim_end().rsplit(' ').next().unwrap().chars().count();
    assert_eq!(width(long_line), width(mdp_line), "the marks line up: {list}");
}

/// A huge number in a lesson file is quoted as written in science, not with 301 digits.
#[test]
fn a_huge_number_is_quoted_short() {
    let data = crate::support::temp_dir();
    let dir = edited_lesson_dir(data.path(), "02-mdp.toml", "huge.toml", |good| {
        good.replacen("order = 2\n", "order = 1e300\n", 1)
    });
    let out = rltutor_in(data.path(), &["lessons", "check", dir.to_str().unwrap()]);
    refused(&out, &["huge.toml:", "order", "1e300"]);
    assert!(!text(&out.stderr).contains("0000000000"), "{}", text(&out.stderr));
}

/// A long solve (a 300x300 lake) shows that it is working on a terminal, and stays silent
/// when stderr is not one.
#[cfg(unix)]
#[test]
fn a_long_solve_shows_its_progress_on_a_terminal() {
    let mut rows = vec!["F".repeat(300); 300];
    rows[0].replace_range(0..1, "S");
    rows[299].replace_range(299..300, "G");
    let desc = format!("desc={}", rows.join(","));
    let args = [
        "solve",
        "FrozenLake-v1",
        "--env-arg",
        &desc,
        "--env-arg",
        "is_slippery=false",
        "--method",
        "value-iteration",
        "--gamma",
        "0.99",
        "--json",
    ];
    let Some(mut script) = on_a_terminal(&args.join(" ")) else {
        return;
    };
    // The line waits a second by default; a fast machine may finish sooner than that.
    let out = script
        .env("RLTUTOR_PROGRESS_AFTER_MS", "0")
        .output()
        .expect("script runs");
    assert_ok(&out);
    let shown = text(&out.stdout);
    assert!(
        shown.contains("solving: sweep"),
        "{}",
        &shown[..shown.len().min(300)]
    );
    assert!(shown.contains("\"sweeps\""), "the result follows");

    let data = crate::support::temp_dir();
    let out = rltutor_in(data.path(), &args);
    assert_ok(&out);
    assert_eq!(text(&out.stderr), "", "no progress without a terminal");
}

/// `run --lesson` takes the lesson's seed only when `--seed` is missing: `--seed 0` is a
/// seed like any other (bug 12), and the summary says which seed ran.
#[test]
fn an_explicit_seed_zero_is_kept_with_a_lesson() {
    let data = crate::support::temp_dir();
    let dir = edited_lesson_dir(data.path(), "08-taxi.toml", "taxi.toml", |taxi| {
        let seeded = taxi.replace("\nseed = 0\n", "\nseed = 7\n");
        assert_ne!(seeded, taxi, "the setup's seed line is found");
        seeded
    });
    let base = [
        "--lessons-dir",
        dir.to_str().unwrap(),
        "run",
        "--lesson",
        "taxi",
        "--episodes",
        "1",
        "--eval-episodes",
        "1",
    ];
    let run = |extra: &[&str]| {
        let out = rltutor_in(data.path(), &[&base[..], &["--json"], extra].concat());
        assert_ok(&out);
        crate::support::lines(&out).last().unwrap()["seed"]
            .as_u64()
            .unwrap()
    };
    assert_eq!(run(&[]), 7, "the lesson's seed");
    assert_eq!(run(&["--seed", "0"]), 0);
    assert_eq!(run(&["--seed", "3"]), 3);
    let out = rltutor_in(data.path(), &base);
    assert_shows(&out.stdout, &["with seed 7 "]);
}
