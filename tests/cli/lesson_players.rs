//! Built-in trained players: a lesson page loads one (`load = "breakout-dqn"` in its
//! `[page.setup.agent]`), `lessons check` refuses an unknown or unfitting one at its line,
//! and `run --load` says what the shipped player file is.

use crate::support::{rltutor, text};
use rltutor::lesson;
use rltutor::train::Session;
use rltutor::train::runner::RunSpec;

/// A one-page lesson around `agent` (the body of its `[setup.agent]`) on `env`.
fn lesson_with(env: &str, agent: &str) -> String {
    format!(
        r#"id = "player-test"
title = "A loaded player"
summary = "Watch a trained agent."
order = 99

[setup]
env = "{env}"

[setup.agent]
{agent}

[[page]]
title = "What you learned"
text = "Press Space."

[challenge]
description = "Why?"
hints = ["a", "b", "c"]
solution = "Because."

[challenge.goal]
kind = "answer"
answer = 1
tolerance = 0.1
"#
    )
}

fn problems(env: &str, agent: &str) -> Vec<String> {
    match lesson::parse("player.toml", &lesson_with(env, agent)) {
        Ok(_) => Vec::new(),
        Err(problems) => problems.iter().map(|p| p.to_string()).collect(),
    }
}

#[test]
fn the_pixels_page_that_loads_the_shipped_player_plays_as_it() {
    let pixels = lesson::builtin().into_iter().find(|l| l.id == "pixels").unwrap();
    let page = (0..pixels.pages.len())
        .find(|&p| {
            pixels
                .setup_at(p)
                .agent
                .as_ref()
                .is_some_and(|a| a.load.is_some())
        })
        .expect("a pixels page loads a player");
    let RunSpec::Agent(config) = pixels.setup_at(page).run_spec() else {
        panic!("an agent page");
    };
    assert_eq!(config.load.as_deref(), Some("breakout-dqn"));
    let mut session = Session::new(config).unwrap();
    // The shipped network, not a fresh one: its counters are the training run's.
    assert_eq!(session.agent().save()["counters"]["env_steps"], 150_000);
    let r = session.evaluate(40);
    assert!(r.mean_return >= 4.0, "the loaded player scores {}", r.mean_return);
}

#[test]
fn lessons_check_names_an_unknown_player_at_its_line() {
    let found = problems("MinAtar/Breakout-v1", "kind = \"dqn\"\nload = \"breakout-dqm\"");
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(found[0].starts_with("player.toml:11: "), "{found:?}");
    assert!(found[0].contains("breakout-dqm"), "{found:?}");
    assert!(found[0].contains("did you mean `breakout-dqn`"), "{found:?}");
}

#[test]
fn lessons_check_refuses_a_player_for_another_agent_or_environment() {
    let kind = problems(
        "MinAtar/Breakout-v1",
        "kind = \"random\"\nload = \"breakout-dqn\"",
    );
    assert!(kind.iter().any(|p| p.contains("is a `dqn` agent")), "{kind:?}");
    let env = problems("CartPole-v1", "kind = \"dqn\"\nload = \"breakout-dqn\"");
    assert!(
        env.iter()
            .any(|p| p.contains("trained on MinAtar/Breakout-v1, not on CartPole-v1")),
        "{env:?}"
    );
    assert!(problems("MinAtar/Breakout-v1", "kind = \"dqn\"\nload = \"breakout-dqn\"").is_empty());
}

#[test]
fn run_load_says_the_shipped_file_is_a_player_for_breakout() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/breakout-dqn.json");
    let out = rltutor(&[
        "run",
        "--load",
        path,
        "--episodes",
        "0",
        "--eval-episodes",
        "2",
        "--seed",
        "1",
    ]);
    let err = text(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("it is a player file: a network trained on MinAtar/Breakout-v1"),
        "{err}"
    );
    assert!(!err.contains("older rltutor"), "{err}");
    assert!(
        text(&out.stdout).contains("MinAtar/Breakout-v1"),
        "the environment comes from the file"
    );
}
