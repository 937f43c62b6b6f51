//! `rltutor env list|trace|render` through the real binary: what they print, in which
//! shape, and that a seeded trace repeats across runs.

use crate::support::stdout_of as rltutor;
use crate::support::words;

use serde_json::Value;

#[test]
fn list_shows_every_environment_with_its_arguments() {
    let out = rltutor(&["env", "list"]);
    for id in [
        "CartPole-v1",
        "CartPole-v0",
        "FrozenLake-v1",
        "FrozenLake8x8-v1",
        "Taxi-v3",
        "GridWorld-4x3",
        "GridWorld-4x4",
        "DiceGame",
    ] {
        assert!(
            out.lines().any(|l| l.starts_with(id)),
            "{id} missing from:\n{out}"
        );
    }
    for arg in [
        "is_slippery=",
        "map_name=",
        "desc=",
        "living_reward=",
        "noise=",
        "max_episode_steps=",
    ] {
        assert!(out.contains(arg), "{arg} missing");
    }
}

#[test]
fn trace_json_has_the_contract_shape() {
    let out = rltutor(&words("env trace taxi --seed 7 --actions 0,1,Pickup --json"));
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 4);
    assert!(lines[0].starts_with("{\"t\":0,\"obs\":"), "{}", lines[0]);
    assert!(
        lines[1].starts_with("{\"t\":1,\"action\":0,\"obs\":"),
        "{}",
        lines[1]
    );
    let last: Value = serde_json::from_str(lines[3]).unwrap();
    assert_eq!(last["action"], 4);
    assert_eq!(last["truncated"], false);
    // A seeded trace repeats exactly, and another seed starts elsewhere at least once.
    assert_eq!(
        out,
        rltutor(&words("env trace taxi --seed 7 --actions 0,1,Pickup --json"))
    );
    let starts: std::collections::HashSet<String> = (0..5)
        .map(|seed| {
            rltutor(&[
                "env",
                "trace",
                "taxi",
                "--seed",
                &seed.to_string(),
                "--actions",
                "0",
                "--json",
            ])
        })
        .map(|o| o.lines().next().unwrap().to_string())
        .collect();
    assert!(starts.len() > 1);
}

#[test]
fn trace_stops_at_the_end_of_the_episode() {
    let out = rltutor(&["env", "trace", "DiceGame", "--actions", "1,0,0", "--json"]);
    assert_eq!(out.lines().count(), 2, "{out}");
    let step: Value = serde_json::from_str(out.lines().nth(1).unwrap()).unwrap();
    assert_eq!(
        (step["reward"].as_f64(), step["terminated"].as_bool()),
        (Some(5.0), Some(true))
    );
    let limited = rltutor(&words(
        "env trace FrozenLake-v1 --env-arg max_episode_steps=2 --actions 0,0,0 --json",
    ));
    let last: Value = serde_json::from_str(limited.lines().last().unwrap()).unwrap();
    assert_eq!(
        (last["t"].as_u64(), last["truncated"].as_bool()),
        (Some(2), Some(true))
    );
}

#[test]
fn trace_without_json_is_a_table() {
    let out = rltutor(&words(
        "env trace FrozenLake-v1 --env-arg is_slippery=false --actions 2,2,1",
    ));
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines[0].contains("action") && lines[0].contains("reward") && lines[0].contains("obs"));
    assert!(lines[1].trim_end().ends_with('0'));
    assert!(
        lines[3].contains("2 Right") && lines[3].trim_end().ends_with('2'),
        "{out}"
    );
    assert!(
        lines[4].contains("1 Down") && lines[4].trim_end().ends_with('6'),
        "{out}"
    );
}

#[test]
fn render_draws_the_other_environments() {
    let cart = rltutor(&words(
        "env render CartPole-v1 --state -1.2,0,0.15,0 --last-action 0",
    ));
    assert!(cart.starts_with("  (Left)\n"), "{cart}");
    assert!(
        cart.contains("x -1.2000") && cart.contains("theta +0.1500") && cart.contains('/'),
        "{cart}"
    );
    let grid = rltutor(&["env", "render", "GridWorld-4x3", "--state", "8", "--plain"]);
    assert_eq!(grid, "\n...+\n.#.-\nS...\nagent at row 2, col 0 (state 8)\n");
    let dice = rltutor(&words("env render DiceGame --state end --last-action quit"));
    assert_eq!(dice, "  (quit)\nthe game has ended\n");
}
