//! The supervised baseline through `rltutor run`: its default budget and what it reports.

use std::process::Command;

fn rltutor(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rltutor"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn lines(out: &std::process::Output) -> Vec<serde_json::Value> {
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("JSON lines"))
        .collect()
}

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
