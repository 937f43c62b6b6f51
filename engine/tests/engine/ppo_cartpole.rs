//! PPO learns CartPole-v1 with its defaults, explains its clipped update, and a saved
//! agent evaluates and continues exactly like the one it was saved from.

use crate::support::{assert_mentions, assert_reloads_exactly, last_report_names, learning_stopped};

use rltutor_engine::rl::agents::{self, EnvInfo, TrainingBudget};
use rltutor_engine::rl::envs;
use rltutor_engine::train::Session;

fn session(seed: u64, settings: &[(&str, &str)]) -> Session {
    crate::support::session("CartPole-v1", "ppo", settings, seed)
}

#[test]
fn ppo_solves_cartpole_with_its_defaults() {
    let mut s = session(0, &[]);
    assert!(matches!(s.default_budget(), TrainingBudget::Steps(_)));
    while !learning_stopped(&s) && s.metrics().total_steps < 60_000 {
        s.step().unwrap();
    }
    assert!(learning_stopped(&s), "no early stop within 60k steps");
    let eval = s.evaluate(100);
    assert!(eval.mean_return >= 475.0, "greedy mean {}", eval.mean_return);

    // The microscope: the ratio, the clip range and whether clipping engaged.
    let e = s.agent().explain_last_update().expect("PPO has updated");
    let term = |sym: &str| e.terms.iter().find(|t| t.symbol == sym).map(|t| t.value).unwrap();
    let ratio = term("ρ");
    let lp = term("log π(a|s)");
    let lp_old = term("log π_old(a|s)");
    assert!((ratio - (lp - lp_old).exp()).abs() < 1e-4);
    assert!(e.notes.iter().any(|n| n.contains("clipping")));
    let report = last_report_names(&s);
    for key in [
        "entropy",
        "value_loss",
        "policy_loss",
        "approx_kl",
        "clip_fraction",
    ] {
        assert!(report.contains(&key), "{key} missing from {report:?}");
    }
}

#[test]
fn a_saved_ppo_agent_evaluates_and_continues_like_the_original() {
    let mut s = session(5, &[("n_steps", "128"), ("shared", "true")]);
    s.run_steps(1_000).unwrap();
    let params = s.agent().param_values();
    // Continue through a rollout boundary: the loaded agent, fed the same experience,
    // acts the same and ends with the same weights.
    let loaded = assert_reloads_exactly(&mut s, "CartPole-v1", (9, 5), 300);
    assert_eq!(loaded.kind(), "ppo");
    assert_eq!(loaded.param_values(), params);
    assert_eq!(s.agent().save()["networks"], loaded.save()["networks"]);
}

#[test]
fn bad_ppo_settings_are_refused_with_the_accepted_range() {
    let env = envs::make("CartPole-v1", &[]).unwrap();
    let info = EnvInfo::of(env.as_ref());
    assert_mentions(
        agents::make("ppo", &info, &[("clip_range".into(), "-0.1".into())], 0)
            .err()
            .unwrap(),
        &["clip_range", "-0.1", "[0"],
    );
    assert_mentions(
        agents::make("ppo", &info, &[("gae_lamda".into(), "0.9".into())], 0)
            .err()
            .unwrap(),
        &["gae_lambda"],
    );
}

#[test]
fn a_tiny_target_kl_stops_the_epochs_early() {
    let mut s = session(0, &[("target_kl", "0.000001")]);
    s.run_steps(256).unwrap();
    let e = s.agent().explain_last_update().expect("one rollout, one update");
    assert!(
        e.notes.iter().any(|n| n.contains("stopped early")),
        "{:?}",
        e.notes
    );
    let epoch_note = &e.notes[0];
    assert!(epoch_note.starts_with("epoch 1 of 10"), "{epoch_note}");
}
