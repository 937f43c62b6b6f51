//! DQN: the Bellman target, hyperparameter validation, divergence, save/load, and a
//! learning test on CartPole-v1.

use crate::driver;
use crate::support::{assert_mentions, assert_specs_agree, line_info, set_all};

use rltutor_engine::rl::agents::dqn::DqnAgent;
use rltutor_engine::rl::agents::{self, Agent, EnvInfo, Experience, ParamEffect};
use rltutor_engine::rl::env::Obs;
use rltutor_engine::rl::envs;
use rltutor_engine::rl::params::ParamError;
use rltutor_engine::train::{Session, SessionConfig, evaluate};

fn cartpole_session(agent: &str, settings: &[(&str, &str)], seed: u64) -> Session {
    crate::support::session("CartPole-v1", agent, settings, seed)
}

/// An agent that trains on its single stored transition at every step, with the target
/// network refreshed just before (so Q_target is the online network as it was).
fn one_step_learner() -> DqnAgent {
    let mut agent = DqnAgent::new(&line_info(), 3);
    set_all(
        &mut agent,
        &[
            ("learning_starts", "0"),
            ("train_freq", "1"),
            ("gradient_steps", "1"),
            ("batch_size", "1"),
            ("buffer_size", "1"),
            ("target_update", "1"),
            ("hidden", "8"),
            // Plain DQN's target, max_a′ Q_target(s′,a′) (Double DQN has its own test).
            ("double_dqn", "false"),
        ],
    );
    agent
}

fn experience(
    obs: f64,
    action: usize,
    reward: f64,
    next: f64,
    terminated: bool,
    truncated: bool,
) -> Experience {
    Experience {
        obs: Obs::vector(&[obs]),
        action,
        reward,
        next_obs: Obs::vector(&[next]),
        terminated,
        truncated,
    }
}

fn term(explanation: &rltutor_engine::rl::agents::Explanation, symbol: &str) -> f64 {
    explanation
        .terms
        .iter()
        .find(|t| t.symbol == symbol)
        .unwrap()
        .value
}

#[test]
fn terminal_targets_are_the_reward_and_truncated_ones_bootstrap() {
    let mut agent = one_step_learner();
    agent.observe(&experience(0.5, 1, 1.0, 0.7, true, false)).unwrap();
    let e = agent.explain_last_update().expect("it trained");
    assert_eq!(term(&e, "y"), 1.0);
    assert!(e.notes.iter().any(|n| n.contains("terminal")), "{:?}", e.notes);
    assert!(
        e.notes.iter().any(|n| n.contains("only the taken action")),
        "{:?}",
        e.notes
    );

    // Truncated by a time limit: y = r + γ·max_a′ Q_target(s′, a′).
    let next = Obs::vector(&[-0.3]);
    let q_next = agent.inspect(&next).q_values.unwrap();
    agent
        .observe(&experience(0.2, 0, 1.0, -0.3, false, true))
        .unwrap();
    let e = agent.explain_last_update().unwrap();
    let expected = 1.0 + 0.99 * q_next.iter().copied().fold(f64::MIN, f64::max);
    assert!(
        (term(&e, "y") - expected).abs() < 1e-5,
        "{} vs {expected}",
        term(&e, "y")
    );
    assert!((term(&e, "δ") - (term(&e, "y") - term(&e, "Q(s,a)"))).abs() < 1e-9);
    assert!(e.formula.contains("max_a′ Q_target"), "{}", e.formula);
    assert!(!e.substituted.is_empty());
}

#[test]
fn a_gradient_step_moves_q_of_the_taken_action_towards_the_target() {
    let mut agent = one_step_learner();
    agent.set_param("learning_rate", "0.01").unwrap();
    let obs = Obs::vector(&[0.4]);
    let mut gaps = Vec::new();
    for _ in 0..200 {
        agent.observe(&experience(0.4, 1, 1.0, 0.4, true, false)).unwrap();
        gaps.push((agent.inspect(&obs).q_values.unwrap()[1] - 1.0).abs());
    }
    assert!(gaps[199] < 0.02 && gaps[199] < gaps[0], "{:?}", &gaps[..5]);
}

#[test]
fn hyperparameters_are_validated_with_clear_messages() {
    let mut agent = DqnAgent::new(&line_info(), 0);
    assert_specs_agree(&agent);
    assert_eq!(agent.set_param("learning_rate", "10"), Ok(ParamEffect::Live));
    let err = agent.set_param("learning_rate", "11").unwrap_err();
    assert_eq!(
        err.to_string(),
        "learning_rate must be a number in [0.000001, 10], got `11`"
    );
    assert!(matches!(
        agent.set_param("learning_rte", "1"),
        Err(ParamError::Unknown { .. })
    ));
    assert_mentions(
        agent.set_param("learning_rte", "1").unwrap_err(),
        &["did you mean `learning_rate`"],
    );
    assert!(agent.set_param("hidden", "64,0").is_err());
    assert_mentions(
        agent.set_param("loss", "l1").unwrap_err(),
        &["one of: huber, mse"],
    );
    assert_eq!(agent.set_param("hidden", "32,16"), Ok(ParamEffect::Restart));
    assert_eq!(agent.network().sizes(), vec![1, 32, 16, 2]);
    assert_eq!(agent.set_param("double_dqn", "true"), Ok(ParamEffect::Live));
}

#[test]
fn a_huge_learning_rate_diverges_with_advice() {
    let mut session = cartpole_session(
        "dqn",
        &[("learning_rate", "10"), ("loss", "mse"), ("max_grad_norm", "0")],
        0,
    );
    let err = session.run_steps(30_000).expect_err("lr 10 should blow up");
    let message = err.to_string();
    assert!(message.starts_with("diverged at step "), "{message}");
    assert!(message.ends_with("try a smaller learning_rate"), "{message}");
}

#[test]
fn a_saved_agent_loads_and_evaluates_exactly_like_the_original() {
    let mut session = cartpole_session("dqn", &[("learning_starts", "500")], 2);
    session.run_steps(3000).unwrap();
    let saved = session.agent().save();
    assert_eq!(saved["format"], "rltutor-agent");
    assert_eq!(saved["version"], agents::SAVE_VERSION);
    assert_eq!(saved["kind"], "dqn");
    let text = serde_json::to_string(&saved).unwrap();
    let env = envs::make("CartPole-v1", &[]).unwrap();
    let info = EnvInfo::of(env.as_ref());
    let mut loaded = agents::load(&serde_json::from_str(&text).unwrap(), &info).unwrap();
    assert_eq!(loaded.param_values(), session.agent().param_values());

    let original = session.evaluate(20);
    let again = evaluate(env.as_ref(), loaded.as_mut(), 2, 20);
    assert_eq!(original.returns, again.returns);
    // The exploration stream continues where it was.
    let obs = session.obs();
    let a: Vec<usize> = (0..50).map(|_| session.agent_mut().act(&obs)).collect();
    let b: Vec<usize> = (0..50).map(|_| loaded.act(&obs)).collect();
    assert_eq!(a, b);
    let (before, after) = (session.agent_mut().inspect(&obs), loaded.inspect(&obs));
    assert_eq!(before.q_values, after.q_values);
    assert_eq!(before.probabilities, after.probabilities);
    // The replay buffer is saved with it, so training continues from the same buffer.
    let size = |v: &rltutor_engine::rl::agents::AgentView| {
        v.scalars.iter().find(|(n, _)| *n == "replay_size").unwrap().1
    };
    assert_eq!(size(&after), size(&before));
    assert!(size(&after) > 0.0);
}

#[test]
fn loading_refuses_other_kinds_and_versions() {
    let info = line_info();
    let mut saved = DqnAgent::new(&info, 0).save();
    saved["version"] = 3.into();
    assert!(agents::load(&saved, &info).err().unwrap().contains("version 3"));
    saved["version"] = agents::SAVE_VERSION.into();
    saved["kind"] = "dqm".into();
    assert!(agents::load(&saved, &info).err().unwrap().contains("`dqm`"));
}

#[test]
fn dqn_solves_cartpole_v1_with_its_defaults() {
    let config = SessionConfig {
        load: None,
        env_id: "CartPole-v1".to_string(),
        env_args: Vec::new(),
        agent: "dqn".to_string(),
        settings: Vec::new(),
        seed: 1,
    };
    let limits = driver::Limits {
        max_steps: 50_000,
        max_episodes: usize::MAX,
        check_every: 1000,
    };
    let outcome = driver::train_until_solved(config, &limits, driver::Criterion::Greedy).unwrap();
    assert!(outcome.solved_at.is_some(), "{outcome:?}");
}

#[test]
fn episode_reports_and_inspection_show_epsilon_loss_and_q() {
    let mut session = cartpole_session("dqn", &[], 4);
    session.run_steps(2000).unwrap();
    let last = session.metrics().last().unwrap();
    let names: Vec<&str> = last.report.iter().map(|(n, _)| *n).collect();
    assert_eq!(names, ["epsilon", "loss", "mean_max_q"]);
    let obs = session.obs();
    let view = session.agent_mut().inspect(&obs);
    assert_eq!(view.q_values.unwrap().len(), 2);
    let p = view.probabilities.unwrap();
    assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    assert!(view.scalars.iter().any(|(n, _)| *n == "epsilon"));
    assert!(view.scalars.iter().any(|(n, _)| *n == "loss"));
}

fn epsilon_of(agent: &mut DqnAgent) -> f64 {
    let view = agent.inspect(&Obs::vector(&[0.0]));
    view.scalars.iter().find(|(n, _)| *n == "epsilon").unwrap().1
}

#[test]
fn epsilon_follows_its_linear_or_exponential_schedule() {
    let mut agent = DqnAgent::new(&line_info(), 0);
    set_all(
        &mut agent,
        &[
            ("learning_starts", "100000"),
            ("exploration_steps", "100"),
            ("epsilon_min", "0.1"),
        ],
    );
    assert_eq!(epsilon_of(&mut agent), 1.0);
    for _ in 0..50 {
        agent
            .observe(&experience(0.0, 0, 0.0, 0.0, false, false))
            .unwrap();
    }
    assert!((epsilon_of(&mut agent) - 0.55).abs() < 1e-12);
    for _ in 0..150 {
        agent
            .observe(&experience(0.0, 0, 0.0, 0.0, false, false))
            .unwrap();
    }
    assert!((epsilon_of(&mut agent) - 0.1).abs() < 1e-12);

    let mut agent = DqnAgent::new(&line_info(), 0);
    set_all(
        &mut agent,
        &[
            ("learning_starts", "100000"),
            ("epsilon_schedule", "exponential"),
            ("epsilon_decay", "0.9"),
        ],
    );
    for _ in 0..10 {
        agent
            .observe(&experience(0.0, 0, 0.0, 0.0, false, false))
            .unwrap();
    }
    assert!((epsilon_of(&mut agent) - 0.9f64.powi(10)).abs() < 1e-12);
    for _ in 0..100 {
        agent
            .observe(&experience(0.0, 0, 0.0, 0.0, false, false))
            .unwrap();
    }
    assert_eq!(epsilon_of(&mut agent), 0.04);
}

#[test]
fn double_dqn_and_soft_updates_train_and_explain() {
    let mut agent = one_step_learner();
    agent.set_param("double_dqn", "true").unwrap();
    agent.set_param("tau", "0.5").unwrap();
    for k in 0..20 {
        agent
            .observe(&experience(0.1 * k as f64, k % 2, 1.0, 0.2, false, false))
            .unwrap();
    }
    let e = agent.explain_last_update().unwrap();
    assert!(e.formula.contains("argmax"), "{}", e.formula);
    assert!(agent.network().is_finite());
}
