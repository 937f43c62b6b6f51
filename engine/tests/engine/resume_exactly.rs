//! Save, load, continue — exactly: N episodes, a save file (agent and run, through JSON
//! text), a load, M more episodes give the same episodes and the same final agent as N + M
//! episodes uninterrupted, for every agent.

use rltutor_engine::rl::agents::{self, EnvInfo};
use rltutor_engine::train::Session;

/// The returns and lengths of the episodes `from..` of a session, and its agent's save.
fn tail(session: &Session, from: usize) -> (Vec<(f64, usize)>, serde_json::Value) {
    let episodes = session.metrics().recent()[from..]
        .iter()
        .map(|e| (e.ret, e.length))
        .collect();
    (episodes, session.agent().save())
}

fn continues_exactly(env: &str, agent: &str, settings: &[(&str, &str)], n: usize, m: usize, seed: u64) {
    let mut whole = crate::support::session(env, agent, settings, seed);
    whole.keep_all_episodes();
    whole.run_episodes(n + m).unwrap();

    let mut first = crate::support::session(env, agent, settings, seed);
    first.run_episodes(n).unwrap();
    let file = serde_json::json!({"agent": first.agent().save(), "run": first.run_state()});
    let file: serde_json::Value = serde_json::from_str(&serde_json::to_string(&file).unwrap()).unwrap();
    let info = EnvInfo::of(first.env());
    let loaded = agents::load(&file["agent"], &info).unwrap_or_else(|e| panic!("{agent}: {e}"));
    // A different seed for the second session: everything that matters comes from the file.
    let config = rltutor_engine::train::SessionConfig {
        seed: seed + 1000,
        ..first.config().clone()
    };
    let mut second = Session::with_agent(config, loaded).unwrap();
    second.keep_all_episodes();
    assert_eq!(second.resume(&file["run"]), Ok(None), "{agent}");
    second.run_episodes(m).unwrap();

    let (want, want_agent) = tail(&whole, n);
    let (got, got_agent) = tail(&second, 0);
    assert_eq!(got, want, "{agent} on {env}: the episodes after the load differ");
    assert_eq!(
        got_agent, want_agent,
        "{agent} on {env}: the agents differ at the end"
    );
}

#[test]
fn every_neural_agent_continues_exactly_on_cartpole() {
    // Settings that make each agent learn (and its streams and buffers matter) within
    // these few episodes: DQN trains from step 50, PPO updates every 64 steps, imitation
    // plays few games.
    let quick: &[(&str, &[(&str, &str)])] = &[
        (
            "dqn",
            &[
                ("learning_starts", "50"),
                ("train_freq", "4"),
                ("gradient_steps", "2"),
                ("target_update", "30"),
            ],
        ),
        ("reinforce", &[]),
        ("a2c", &[]),
        (
            "ppo",
            &[("n_steps", "64"), ("batch_size", "16"), ("n_epochs", "2")],
        ),
        (
            "imitation",
            &[
                ("games", "300"),
                ("score_threshold", "30"),
                ("play_episodes", "5"),
            ],
        ),
        ("random", &[]),
    ];
    for (agent, settings) in quick {
        continues_exactly("CartPole-v1", agent, settings, 12, 12, 3);
    }
}

#[test]
fn tabular_agents_continue_exactly() {
    for agent in ["q-learning", "sarsa"] {
        continues_exactly("Taxi-v3", agent, &[], 40, 40, 5);
        continues_exactly("FrozenLake-v1", agent, &[], 60, 60, 5);
        continues_exactly("CartPole-v0", agent, &[], 20, 20, 5);
    }
}

/// A file from before the run's state was saved continues with a fresh environment stream
/// and says so.
#[test]
fn a_file_without_the_environment_stream_says_so() {
    let mut session = crate::support::session("Taxi-v3", "q-learning", &[], 1);
    let note = session
        .resume(&serde_json::json!({"env": "Taxi-v3", "seed": 1}))
        .unwrap();
    assert!(note.unwrap().contains("no environment stream"));
    let bad = session.resume(&serde_json::json!({"env_rng": {"seed": 3}, "obs": 4, "episode_length": 0}));
    assert!(bad.unwrap_err().contains("run.env_rng"));
}

/// Success agrees with the return: on CartPole an episode succeeds when it lasts to the
/// time limit, also when the pole falls on that last step (terminated and truncated).
#[test]
fn cartpole_success_is_lasting_to_the_limit() {
    use rltutor_engine::rl::env::{Obs, Step};
    let env = rltutor_engine::rl::envs::make("CartPole-v1", &[]).unwrap();
    let last = |terminated, truncated| Step {
        obs: Obs::vector(&[0.0; 4]),
        reward: 1.0,
        terminated,
        truncated,
    };
    assert!(env.is_success(&last(false, true)));
    assert!(
        env.is_success(&last(true, true)),
        "fell on the 500th step: full return"
    );
    assert!(!env.is_success(&last(true, false)));
    let mut session = crate::support::session("CartPole-v1", "random", &[], 2);
    let eval = session.evaluate(50);
    let full = eval.returns.iter().filter(|&&r| r >= 500.0).count();
    assert_eq!(eval.success_rate, full as f64 / 50.0);
}
