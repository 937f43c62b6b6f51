//! PPO and A2C (and the baseline's settings) through `rltutor run`: the defaults solve
//! CartPole-v1, bad settings are refused with exit code 2, `--set help` lists them.

use crate::support::{lines, rltutor};

#[test]
fn ppo_with_no_budget_given_solves_cartpole_and_stops_early() {
    let out = rltutor(&[
        "run",
        "--env",
        "CartPole-v1",
        "--agent",
        "ppo",
        "--seed",
        "3",
        "--json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let summary = lines(&out).pop().unwrap();
    assert_eq!(summary["solved"], true, "{summary}");
    assert!(summary["eval"]["mean_return"].as_f64().unwrap() >= 475.0);
    assert!(
        summary["env_steps"].as_u64().unwrap() < 200_000,
        "the greedy check ends the run"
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
        assert!(text.contains(name) && text.contains("stop_when_solved"), "{text}");
    }
}
