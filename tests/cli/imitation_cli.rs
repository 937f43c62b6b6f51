//! The supervised baseline through `rltutor run`: its default budget and what it reports.

use crate::support::{lines, rltutor};

#[test]
fn imitation_runs_its_games_then_plays_and_reports_its_score() {
    let out = rltutor(&[
        "run",
        "--env",
        "CartPole-v1",
        "--agent",
        "imitation",
        "--seed",
        "0",
        "--set",
        "games=300",
        "--set",
        "play_episodes=20",
        "--json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let lines = lines(&out);
    let summary = lines.last().unwrap();
    assert_eq!(summary["type"], "summary");
    assert_eq!(
        summary["episodes"], 320,
        "the default budget: games + play_episodes"
    );
    assert!(summary["eval"]["mean_return"].as_f64().unwrap() > 0.0);
    let last_episode = &lines[lines.len() - 2];
    assert!(
        last_episode["train_accuracy"].as_f64().is_some(),
        "{last_episode}"
    );
}
