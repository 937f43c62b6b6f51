//! `rltutor run` end to end: JSON lines, determinism, save/load, bad input.

use crate::support::words;
use crate::support::{lines, rltutor};

use serde_json::Value;

/// The raw output bytes with the wall-clock value blanked (the only field that may differ).
fn without_wall(out: &std::process::Output) -> String {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout.clone()).unwrap();
    let start = text.find("\"wall_s\":").expect("a summary with wall_s") + "\"wall_s\":".len();
    let end = start + text[start..].find(',').unwrap();
    format!("{}{}", &text[..start], &text[end..])
}

#[test]
fn json_lines_have_the_contracted_shape() {
    let out = rltutor(&words(
        "run --env Taxi-v3 --agent q-learning --episodes 30 --seed 3 --json --eval-episodes 10",
    ));
    let lines = lines(&out);
    assert_eq!(lines.len(), 31);
    for (i, line) in lines[..30].iter().enumerate() {
        assert_eq!(line["type"], "episode");
        assert_eq!(line["episode"], i + 1);
        assert!(line["return"].is_number() && line["length"].is_u64());
        assert!(line["epsilon"].is_number() && line["alpha"].is_number());
        assert!(line["mean_abs_td_error"].is_number() && line["moving_average_100"].is_number());
    }
    let summary = &lines[30];
    assert_eq!(summary["type"], "summary");
    assert_eq!(summary["episodes"], 30);
    let steps: u64 = lines[..30].iter().map(|l| l["length"].as_u64().unwrap()).sum();
    assert_eq!(summary["env_steps"], steps);
    assert!(summary["wall_s"].is_number());
    assert_eq!(summary["eval"]["episodes"], 10);
    for key in ["mean_return", "std_return", "success_rate"] {
        assert!(summary["eval"][key].is_number(), "{key}");
    }
    assert!(summary["solved"].is_boolean());
    // The text of the first line starts with the type, as DESIGN.md writes it.
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("{\"type\":\"episode\",\"episode\":1,"));
}

#[test]
fn same_seed_same_bytes_different_seed_different_numbers() {
    let args = |seed: &'static str| {
        [
            "run",
            "--env",
            "FrozenLake-v1",
            "--agent",
            "sarsa",
            "--episodes",
            "300",
            "--seed",
            seed,
            "--json",
        ]
    };
    let a = without_wall(&rltutor(&args("5")));
    let b = without_wall(&rltutor(&args("5")));
    let c = without_wall(&rltutor(&args("6")));
    assert_eq!(a, b);
    assert_ne!(a, c);
}

#[test]
fn steps_budget_counts_environment_steps() {
    let out = rltutor(&words(
        "run --env CartPole-v1 --agent q-learning --steps 1000 --json --eval-episodes 0",
    ));
    let lines = lines(&out);
    let summary = lines.last().unwrap();
    assert_eq!(summary["env_steps"], 1000);
    assert!(summary["eval"].is_null());
}

/// Trains with `train --save FILE`, then runs `load --load FILE`: the trained run's final
/// evaluation and the loaded run's lines.
fn train_then_load(train: &str, load: &str) -> (Value, Vec<Value>) {
    let dir = crate::support::temp_dir();
    let file = dir.path().join("agent.json");
    let file = file.to_str().unwrap();
    let trained = lines(&rltutor(&[&words(train)[..], &["--save", file]].concat()));
    let loaded = lines(&rltutor(&[&words(load)[..], &["--load", file]].concat()));
    (trained.last().unwrap()["eval"].clone(), loaded)
}

#[test]
fn saved_agents_evaluate_identically_after_loading() {
    let (trained, loaded) = train_then_load(
        "run --env Taxi-v3 --agent q-learning --episodes 400 --seed 11 --json",
        "run --episodes 0 --seed 11 --json",
    );
    assert_eq!(loaded.len(), 1);
    assert_eq!(trained, loaded[0]["eval"]);
    assert_eq!(loaded[0]["episodes"], 0);
    // The same for SARSA on the bucketed CartPole.
    let (trained, loaded) = train_then_load(
        "run --env CartPole-v0 --agent sarsa --episodes 50 --json --set buckets=1,2,6,12",
        "run --env CartPole-v0 --episodes 0 --json",
    );
    assert_eq!(trained, loaded[0]["eval"]);
}

#[test]
fn set_help_lists_the_hyperparameters() {
    let out = rltutor(&words("run --env Taxi-v3 --agent q-learning --set help"));
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for name in [
        "alpha",
        "gamma",
        "epsilon",
        "epsilon_min",
        "epsilon_schedule",
        "initial_q",
    ] {
        assert!(text.contains(name), "{name} missing: {text}");
    }
    assert!(text.contains("a number in [0, 1]"));
    let out = rltutor(&words("run --env CartPole-v0 --agent q-learning --set help"));
    assert!(String::from_utf8_lossy(&out.stdout).contains("buckets"));
}

#[test]
fn human_summary_without_json() {
    let out = rltutor(&words("run --env Taxi-v3 --agent q-learning --episodes 20"));
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("Greedy evaluation over 100 episodes"), "{text}");
}

#[test]
fn lessons_train_their_challenge_setup() {
    let out = rltutor(&words("run --lesson taxi --episodes 50 --json --eval-episodes 5"));
    let lines = lines(&out);
    let summary = lines.last().unwrap();
    assert_eq!(summary["env"], "Taxi-v3");
    assert_eq!(summary["agent"], "q-learning");
    assert_eq!(summary["episodes"], 50);
    // The lesson's settings apply: α = 0.1 shows in the episode lines.
    assert_eq!(lines[0]["alpha"], 0.1);
}

#[test]
fn csv_has_a_row_per_episode() {
    let file_dir = crate::support::temp_dir();
    let file = file_dir.path().join("metrics.csv");
    let out = rltutor(&[
        "run",
        "--env",
        "GridWorld-4x4",
        "--agent",
        "q-learning",
        "--episodes",
        "25",
        "--csv",
        file.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let text = std::fs::read_to_string(&file).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows.len(), 26);
    assert_eq!(
        rows[0],
        "episode,return,length,success,mean_abs_td_error,mean_loss,moving_average_100,epsilon,alpha"
    );
    assert!(rows[25].starts_with("25,"));
}

#[test]
fn divergence_prints_the_report_and_exits_1() {
    let out = rltutor(&words(
        "run --env FrozenLake-v1 --agent q-learning --set initial_q=1000000 --json",
    ));
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let summary: Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    assert!(summary["diverged"].as_str().unwrap().contains("initial_q"));
    assert!(String::from_utf8_lossy(&out.stderr).contains("diverged"));
}

fn assert_bad_input(args: &[&str], needles: &[&str]) {
    let out = rltutor(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    for needle in needles {
        assert!(err.contains(needle), "{args:?}: `{needle}` not in: {err}");
    }
    assert!(!err.contains("panicked"));
}

#[test]
fn bad_input_is_refused_with_exit_code_2() {
    let base = ["run", "--env", "Taxi-v3", "--agent", "q-learning"];
    let with = |extra: &[&'static str]| {
        base.iter()
            .copied()
            .chain(extra.iter().copied())
            .collect::<Vec<_>>()
    };
    assert_bad_input(
        &with(&["--set", "gamma=1.5"]),
        &["gamma must be a number in [0, 1], got `1.5`"],
    );
    assert_bad_input(
        &with(&["--set", "gama=0.5"]),
        &["did you mean `gamma`", "alpha, "],
    );
    assert_bad_input(&with(&["--set", "gamma"]), &["KEY=VALUE"]);
    assert_bad_input(&with(&["--episodes", "-3"]), &["--episodes", "`-3`"]);
    assert_bad_input(&with(&["--steps", "lots"]), &["--steps", "`lots`"]);
    assert_bad_input(
        &["run", "--env", "Taxi-v3", "--agent", "q-lerning"],
        &[
            "q-lerning",
            "did you mean `q-learning`",
            "random, q-learning, sarsa",
        ],
    );
    assert_bad_input(&["run", "--env", "Taxi-v3"], &["--agent"]);
    assert_bad_input(&["run", "--lesson", "taxy"], &["taxy", "did you mean `taxi`"]);

    let damaged_dir = crate::support::temp_dir();
    let damaged = damaged_dir.path().join("damaged.json");
    std::fs::write(
        &damaged,
        "{\"format\": \"rltutor-agent\", \"version\": 1, \"kind\": \"q-lea",
    )
    .unwrap();
    assert_bad_input(
        &["run", "--env", "Taxi-v3", "--load", damaged.to_str().unwrap()],
        &["damaged"],
    );
    assert_bad_input(
        &["run", "--env", "Taxi-v3", "--load", "/nonexistent/agent.json"],
        &["/nonexistent/agent.json"],
    );

    // A file for another environment, and a file whose table was cut short.
    let file_dir = crate::support::temp_dir();
    let file = file_dir.path().join("fl.json");
    let file_s = file.to_str().unwrap();
    lines(&rltutor(&[
        "run",
        "--env",
        "FrozenLake-v1",
        "--agent",
        "q-learning",
        "--episodes",
        "5",
        "--json",
        "--save",
        file_s,
    ]));
    assert_bad_input(&["run", "--env", "Taxi-v3", "--load", file_s], &["FrozenLake-v1"]);
    let mut saved: Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    saved["q"].as_array_mut().unwrap().pop();
    std::fs::write(&file, saved.to_string()).unwrap();
    assert_bad_input(&["run", "--load", file_s], &["Q table"]);
}
