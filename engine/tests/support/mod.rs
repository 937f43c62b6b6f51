//! Helpers shared by the engine's tests and the tutor's (whose `tests/support` includes
//! this file): building a training session, checking an agent's settings and save files,
//! numeric gradients, and reading JSON.
#![allow(dead_code)] // each binary uses a different subset

pub mod fixtures;

use rltutor_engine::train::{Session, SessionConfig};

/// A JSON value as a Rust one (`Vec<f64>` of a list of numbers), or a panic naming it.
pub fn of_json<T: serde::de::DeserializeOwned>(value: &serde_json::Value) -> T {
    serde_json::from_value(value.clone()).unwrap_or_else(|e| panic!("{e}: {value}"))
}

/// Asserts that `error`'s message names every one of `needles`.
#[track_caller]
pub fn assert_mentions(error: impl ToString, needles: &[&str]) {
    let text = error.to_string();
    for needle in needles {
        assert!(text.contains(needle), "`{needle}` is not named in: {text}");
    }
}

/// The session's agent saved (as JSON text) and loaded again on a fresh `env`; checked to
/// evaluate like the original (`episodes` greedy episodes seeded `eval_seed`) and then, fed
/// the session's next `steps` experiences, to act like it. Returns the loaded agent, for
/// the caller to compare what it kept.
pub fn assert_reloads_exactly(
    s: &mut Session,
    env: &str,
    (eval_seed, episodes): (u64, usize),
    steps: usize,
) -> Box<dyn rltutor_engine::rl::agents::Agent> {
    let text = serde_json::to_string(&s.agent().save()).unwrap();
    let env = rltutor_engine::rl::envs::make(env, &[]).unwrap();
    let info = rltutor_engine::rl::agents::EnvInfo::of(env.as_ref());
    let mut loaded = rltutor_engine::rl::agents::load(&serde_json::from_str(&text).unwrap(), &info).unwrap();
    let a = rltutor_engine::train::evaluate(env.as_ref(), s.agent_mut(), eval_seed, episodes);
    let b = rltutor_engine::train::evaluate(env.as_ref(), loaded.as_mut(), eval_seed, episodes);
    assert_eq!(a.returns, b.returns);
    for _ in 0..steps {
        let e = s.step().unwrap().experience;
        assert_eq!(loaded.act(&e.obs), e.action);
        loaded.observe(&e).unwrap();
    }
    loaded
}

/// `(name, value)` pairs as the owned strings a `SessionConfig` takes.
pub fn pairs(items: &[(&str, &str)]) -> Vec<(String, String)> {
    items
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

/// A training session of `agent` on `env` with `settings`, seeded with `seed`.
pub fn session(env: &str, agent: &str, settings: &[(&str, &str)], seed: u64) -> Session {
    Session::new(SessionConfig {
        load: None,
        env_id: env.to_string(),
        env_args: Vec::new(),
        agent: agent.to_string(),
        settings: pairs(settings),
        seed,
    })
    .unwrap_or_else(|e| panic!("{agent} on {env}: {e}"))
}

/// Whether the session has stopped learning: its solved check found the agent solved.
pub fn learning_stopped(s: &Session) -> bool {
    s.stopped_solved()
}

/// The info of a one-dimensional test environment ("a line"): observations in [−1, 1],
/// two actions, rewards of at most 1.
pub fn line_info() -> rltutor_engine::rl::agents::EnvInfo {
    rltutor_engine::rl::agents::EnvInfo {
        id: "test-line".to_string(),
        observation_space: rltutor_engine::rl::env::ObservationSpace::Box {
            low: vec![-1.0],
            high: vec![1.0],
        },
        n_actions: 2,
        max_abs_reward: Some(1.0),
        image: None,
        legal_actions: None,
    }
}

/// Sets each `(name, value)` on `agent`, panicking with the error if one is refused.
pub fn set_all(agent: &mut dyn rltutor_engine::rl::agents::Agent, settings: &[(&str, &str)]) {
    for (name, value) in settings {
        agent
            .set_param(name, value)
            .unwrap_or_else(|e| panic!("{name} = {value}: {e}"));
    }
}

/// Asserts that an agent's hyperparameters agree with themselves: its values are listed in
/// the order of its specs, every spec has a doc line, and every default parses back to itself.
#[track_caller]
pub fn assert_specs_agree(agent: &dyn rltutor_engine::rl::agents::Agent) {
    let specs = agent.param_specs();
    let names: Vec<&str> = specs.iter().map(|s| s.name).collect();
    let values: Vec<&str> = agent.param_values().iter().map(|(n, _)| *n).collect();
    assert_eq!(names, values);
    for spec in &specs {
        assert!(!spec.doc.is_empty(), "{} has no doc line", spec.name);
        assert_eq!(
            spec.parse(&spec.default.to_string()).as_ref(),
            Ok(&spec.default),
            "{}",
            spec.name
        );
    }
}

/// The names in the last episode's report (`entropy`, `loss`, ...).
pub fn last_report_names(s: &Session) -> Vec<&'static str> {
    s.metrics()
        .recent()
        .last()
        .expect("an episode has ended")
        .report
        .iter()
        .map(|r| r.0)
        .collect()
}

/// The words of a command line, split at white space: `rltutor(&words("env list --json"))`
/// keeps a command on one line (for arguments that contain no spaces).
pub fn words(line: &str) -> Vec<&str> {
    line.split_whitespace().collect()
}

/// Whether `a` and `b` agree to `tol`, relative to their size (absolute near zero).
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

/// Central differences with step `h`: `(f(p + h·e_i) − f(p − h·e_i)) / 2h` for every `i`.
pub fn central_differences(p: &[f64], h: f64, mut f: impl FnMut(&[f64]) -> f64) -> Vec<f64> {
    let mut probe = p.to_vec();
    (0..p.len())
        .map(|i| {
            probe[i] = p[i] + h;
            let up = f(&probe);
            probe[i] = p[i] - h;
            let down = f(&probe);
            probe[i] = p[i];
            (up - down) / (2.0 * h)
        })
        .collect()
}

/// Every analytic gradient [`close`] to its numeric one; `what` names them in a failure.
pub fn assert_gradients(what: &str, analytic: &[f64], numeric: &[f64], tol: f64) {
    assert_eq!(
        analytic.len(),
        numeric.len(),
        "{what}: as many gradients as parameters"
    );
    for (i, (a, n)) in analytic.iter().zip(numeric).enumerate() {
        assert!(close(*a, *n, tol), "{what} {i}: analytic {a}, numeric {n}");
    }
}

/// Plays `episodes` episodes of `agent` learning on `env` (episode `i` reset with seed
/// `9 + i`), calling `end_episode` after each; returns every action taken.
pub fn play_episodes(
    agent: &mut dyn rltutor_engine::rl::agents::Agent,
    env: &mut dyn rltutor_engine::rl::env::Env,
    episodes: usize,
) -> Vec<usize> {
    let mut actions = Vec::new();
    for episode in 0..episodes {
        let mut obs = env.reset(Some(9 + episode as u64));
        loop {
            let action = agent.act(&obs);
            actions.push(action);
            let step = env.step(action).unwrap();
            let experience = rltutor_engine::rl::agents::Experience {
                obs,
                action,
                reward: step.reward,
                next_obs: step.obs,
                terminated: step.terminated,
                truncated: step.truncated,
            };
            agent.observe(&experience).unwrap();
            obs = step.obs;
            if step.terminated || step.truncated {
                agent.end_episode();
                break;
            }
        }
    }
    actions
}
