//! A2C learns CartPole-v1 with its defaults; with n_steps = 1 its advantage is the
//! critic's TD error, shown term by term; a saved agent continues exactly.

use crate::support::{assert_reloads_exactly, last_report_names, learning_stopped};

use rltutor_engine::rl::agents::{self, EnvInfo, Experience};
use rltutor_engine::rl::envs;
use rltutor_engine::train::Session;

fn session(seed: u64, settings: &[(&str, &str)]) -> Session {
    crate::support::session("CartPole-v1", "a2c", settings, seed)
}

#[test]
fn a2c_solves_cartpole_with_its_defaults() {
    let mut s = session(0, &[]);
    while !learning_stopped(&s) && s.metrics().total_steps < 300_000 {
        s.step().unwrap();
    }
    assert!(
        learning_stopped(&s),
        "no early stop within the default budget (100k steps)"
    );
    let eval = s.evaluate(100);
    assert!(eval.mean_return >= 475.0, "greedy mean {}", eval.mean_return);
    let report = last_report_names(&s);
    for key in ["entropy", "value_loss", "policy_loss"] {
        assert!(report.contains(&key), "{key} missing from {report:?}");
    }
    // Once stopped it learns no more: the weights stay put.
    let before = s.agent().save()["networks"].clone();
    s.run_steps(600).unwrap();
    assert_eq!(before, s.agent().save()["networks"]);
}

#[test]
fn td0_advantage_is_the_critics_td_error() {
    let mut s = session(1, &[("n_steps", "1")]);
    s.run_steps(50).unwrap();
    let obs = s.obs();
    let view = s.agent_mut().inspect(&obs);
    let probs = view.probabilities.unwrap();
    assert!((probs.iter().sum::<f64>() - 1.0).abs() < 1e-5);
    assert!(view.scalars.iter().any(|(k, _)| *k == "V(s)"));

    // One more step, then read the explanation of exactly that update.
    let step = s.step().unwrap();
    let e = s.agent().explain_last_update().unwrap();
    let term = |sym: &str| e.terms.iter().find(|t| t.symbol == sym).map(|t| t.value).unwrap();
    let (r, g, v_next, v, delta) = (term("r"), term("γ"), term("V(s′)"), term("V(s)"), term("δ"));
    assert_eq!(r, step.experience.reward);
    assert!((delta - (r + g * v_next - v)).abs() < 1e-9);
    assert!((term("A") - delta).abs() < 1e-5, "TD(0): A = δ");
    assert!((term("log π(a|s)") - term("π(a|s)").ln()).abs() < 1e-4);
    assert_eq!(step.td_error, Some(delta));
}

#[test]
fn a_terminal_step_does_not_bootstrap() {
    let env = envs::make("CartPole-v1", &[]).unwrap();
    let info = EnvInfo::of(env.as_ref());
    let mut agent = agents::make("a2c", &info, &[("n_steps".into(), "1".into())], 2).unwrap();
    let obs = rltutor_engine::rl::env::Obs::vector(&[0.0, 0.0, 0.21, 0.0]);
    let next = rltutor_engine::rl::env::Obs::vector(&[0.0, 0.0, 0.22, 0.0]);
    let e = Experience {
        obs,
        action: 1,
        reward: 1.0,
        next_obs: next,
        terminated: true,
        truncated: false,
    };
    agent.observe(&e).unwrap();
    let x = agent.explain_last_update().unwrap();
    let term = |sym: &str| x.terms.iter().find(|t| t.symbol == sym).map(|t| t.value).unwrap();
    assert_eq!(term("V(s′)"), 0.0);
    assert!((term("δ") - (1.0 - term("V(s)"))).abs() < 1e-9);
    assert!(x.notes.iter().any(|n| n.contains("terminated")));
}

#[test]
fn a_saved_a2c_agent_continues_exactly() {
    let mut s = session(3, &[("shared", "true"), ("ent_coef", "0.01")]);
    s.run_steps(503).unwrap(); // mid-segment
    let loaded = assert_reloads_exactly(&mut s, "CartPole-v1", (4, 3), 100);
    assert_eq!(s.agent().save(), loaded.save());
}

#[test]
fn changing_hidden_restarts_and_bad_values_are_refused() {
    let mut s = session(0, &[]);
    s.run_steps(10).unwrap();
    assert_eq!(
        s.set_param("hidden", "32").unwrap(),
        rltutor_engine::rl::agents::ParamEffect::Restart
    );
    assert_eq!(s.metrics().total_steps, 0);
    assert_eq!(
        s.set_param("ent_coef", "0.02").unwrap(),
        rltutor_engine::rl::agents::ParamEffect::Live
    );
    let err = s.set_param("n_steps", "0").unwrap_err().to_string();
    assert!(err.contains("n_steps") && err.contains('0'), "{err}");
}

#[test]
fn a_non_finite_loss_is_reported_as_divergence() {
    let env = envs::make("CartPole-v1", &[]).unwrap();
    let info = EnvInfo::of(env.as_ref());
    let obs = rltutor_engine::rl::env::Obs::vector(&[0.0, 0.0, 0.01, 0.0]);
    let e = Experience {
        obs,
        action: 0,
        reward: f64::NAN,
        next_obs: obs,
        terminated: false,
        truncated: false,
    };
    for kind in ["a2c", "ppo"] {
        let mut agent = agents::make(kind, &info, &[("n_steps".into(), "1".into())], 0).unwrap();
        let err = agent.observe(&e).unwrap_err();
        assert!(err.what.contains("NaN"), "{kind}: {err}");
        assert_eq!(err.advice, "learning_rate");
    }
}
