//! The actor-critic agents and the supervised baseline through `rltutor run`: default
//! budgets, the JSON lines they report, and bad settings refused with exit code 2.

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

#[test]
fn bad_actor_critic_settings_exit_with_code_2_and_say_what_is_accepted() {
    for (agent, setting, names) in [
        ("ppo", "clip_range=wide", "clip_range"),
        ("a2c", "n_step=5", "n_steps"),
        ("imitation", "epochs=0", "epochs"),
    ] {
        let out = rltutor(&["run", "--env", "CartPole-v1", "--agent", agent, "--set", setting]);
        assert_eq!(out.status.code(), Some(2), "{agent} {setting}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(names), "{agent} {setting}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn ppo_and_a2c_list_their_hyperparameters() {
    for (agent, name) in [("ppo", "gae_lambda"), ("a2c", "vf_coef")] {
        let out = rltutor(&["run", "--env", "CartPole-v1", "--agent", agent, "--set", "help"]);
        assert!(out.status.success());
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(text.contains(name) && text.contains("stop_return"), "{text}");
    }
}
