//! The agent contract, checked on every row of the agent table: each agent is made on an
//! environment it fits, acts and learns, is saved and loaded and continues exactly, refuses
//! bad settings with a message naming them, and starts from its row's tuned defaults
//! wherever one applies. A new agent is checked here with nothing more written.

use rltutor_engine::rl::agents::{self, AGENTS, Agent, AgentKind, EnvInfo, Experience, TrainingBudget};
use rltutor_engine::rl::env::{Env, Obs};
use rltutor_engine::rl::envs;
use rltutor_engine::rl::params::{ParamKind, ParamSpec};

/// The environments an agent is tried on, in order: the first it can be made for is its.
const ENVS: &[&str] = &[
    "CartPole-v1",
    "Taxi-v3",
    "FrozenLake-v1",
    "Blackjack-v1",
    "Bandit-10",
    "RandomWalk-5",
];

/// Env steps before the save, and after it (the original and the loaded agent side by side).
const STEPS: usize = 1_500;
const MORE_STEPS: usize = 300;

#[test]
fn every_agent_in_the_table_keeps_the_contract() {
    let registered: Vec<EnvInfo> = envs::entries()
        .iter()
        .map(|entry| EnvInfo::of(envs::make(entry.id, &[]).unwrap().as_ref()))
        .collect();
    for kind in AGENTS {
        let (mut env, info) = env_for(kind);
        let mut agent = agents::make(kind.id, &info, &[], 7).unwrap();
        assert_eq!(agent.kind(), kind.id, "the row's id is the agent's kind");

        let mut obs = env.reset(Some(1));
        let mut episode = 1;
        drive(agent.as_mut(), None, env.as_mut(), &mut obs, &mut episode, STEPS);
        while !drive(agent.as_mut(), None, env.as_mut(), &mut obs, &mut episode, 1) {}

        // Saved between episodes (what `Agent::save` promises to continue from exactly) as
        // text and loaded, it continues exactly as the original.
        let text = serde_json::to_string(&agent.save()).unwrap();
        let mut loaded = agents::load(&serde_json::from_str(&text).unwrap(), &info)
            .unwrap_or_else(|e| panic!("{} does not load its own save: {e}", kind.id));
        assert_eq!(loaded.kind(), kind.id);
        assert_eq!(loaded.param_values(), agent.param_values(), "{}", kind.id);
        let what = format!("{} on {}", kind.id, info.id);
        drive(
            agent.as_mut(),
            Some(loaded.as_mut()),
            env.as_mut(),
            &mut obs,
            &mut episode,
            MORE_STEPS,
        );
        assert_eq!(
            agent.save(),
            loaded.save(),
            "{what}: the saves part after the same experience"
        );

        refuses_bad_settings(kind, &info, agent.as_mut());
        starts_from_its_tuned_defaults(kind, &registered);
    }
}

/// The first of [`ENVS`] the agent can be made for.
fn env_for(kind: &AgentKind) -> (Box<dyn Env>, EnvInfo) {
    ENVS.iter()
        .map(|id| envs::make(id, &[]).unwrap())
        .map(|env| {
            let info = EnvInfo::of(env.as_ref());
            (env, info)
        })
        .find(|(_, info)| agents::make(kind.id, info, &[], 0).is_ok())
        .unwrap_or_else(|| panic!("`{}` can be made for none of {ENVS:?}", kind.id))
}

/// `steps` env steps of `agent` learning from its own actions; `twin`, when given, is asked
/// for its action on every observation (it must choose the same) and learns the same.
/// Returns whether the last step ended an episode.
fn drive(
    agent: &mut dyn Agent,
    mut twin: Option<&mut dyn Agent>,
    env: &mut dyn Env,
    obs: &mut Obs,
    episode: &mut u64,
    steps: usize,
) -> bool {
    let mut ended = false;
    for step in 0..steps {
        let action = agent.act(obs);
        if let Some(twin) = twin.as_deref_mut() {
            assert_eq!(
                twin.act(obs),
                action,
                "{}: the loaded agent acts otherwise at step {step}",
                agent.kind()
            );
        }
        let next = env.step(action).unwrap();
        let experience = Experience {
            obs: *obs,
            action,
            reward: next.reward,
            next_obs: next.obs,
            terminated: next.terminated,
            truncated: next.truncated,
        };
        let learned = agent.observe(&experience).map_err(|e| e.to_string());
        if let Some(twin) = twin.as_deref_mut() {
            assert_eq!(twin.observe(&experience).map_err(|e| e.to_string()), learned);
        }
        learned.unwrap_or_else(|e| panic!("{}: {e}", agent.kind()));
        *obs = next.obs;
        ended = next.terminated || next.truncated;
        if ended {
            agent.end_episode();
            if let Some(twin) = twin.as_deref_mut() {
                twin.end_episode();
            }
            *episode += 1;
            *obs = env.reset(Some(*episode));
        }
    }
    ended
}

/// An unknown name, and a value out of range for its first numeric hyperparameter: both
/// refused, through `make` and by `set_param`, with a message naming them; a refused value
/// changes nothing.
fn refuses_bad_settings(kind: &AgentKind, info: &EnvInfo, agent: &mut dyn Agent) {
    let pairs = |name: &str, value: &str| vec![(name.to_string(), value.to_string())];
    let err = agents::make(kind.id, info, &pairs("no_such_setting", "1"), 0)
        .err()
        .unwrap_or_else(|| panic!("{} takes an unknown setting", kind.id))
        .to_string();
    assert!(err.contains("no_such_setting"), "{}: {err}", kind.id);
    assert!(agent.set_param("no_such_setting", "1").is_err(), "{}", kind.id);

    // (An agent without numeric hyperparameters, the random one, has no range to leave.)
    let Some((spec, bad)) = agent.param_specs().iter().find_map(out_of_range) else {
        return;
    };
    let err = agents::make(kind.id, info, &pairs(spec.name, &bad), 0)
        .err()
        .unwrap_or_else(|| panic!("{} takes {}={bad}", kind.id, spec.name))
        .to_string();
    assert!(
        err.contains(spec.name) && err.contains(&bad),
        "{}: {err}",
        kind.id
    );
    let before = agent.param_values();
    let err = agent.set_param(spec.name, &bad).unwrap_err().to_string();
    assert!(err.contains(&bad), "{}: {err}", kind.id);
    assert_eq!(
        agent.param_values(),
        before,
        "{}: a refused value changed it",
        kind.id
    );
}

/// A numeric hyperparameter and a value above its range.
fn out_of_range(spec: &ParamSpec) -> Option<(ParamSpec, String)> {
    let bad = match spec.kind {
        ParamKind::Float { max, .. } => (max.abs() * 2.0 + 1.0).to_string(),
        ParamKind::Int { max, .. } => (i128::from(max) + 1).to_string(),
        _ => return None,
    };
    Some((spec.clone(), bad))
}

/// Made for every registered environment one of its row's tuned defaults applies to (the
/// first that matches), the agent holds that row's settings and budget; and every tuned
/// row applies to some registered environment.
fn starts_from_its_tuned_defaults(kind: &AgentKind, registered: &[EnvInfo]) {
    let mut reached = vec![false; kind.tuned.len()];
    for info in registered {
        let Some(tuned) = agents::tuned_for(kind.tuned, info) else {
            continue;
        };
        let Ok(agent) = agents::make(kind.id, info, &[], 0) else {
            continue;
        };
        reached[kind.tuned.iter().position(|t| std::ptr::eq(t, tuned)).unwrap()] = true;
        let specs = agent.param_specs();
        let values = agent.param_values();
        for (name, text) in tuned.settings {
            let spec = specs.iter().find(|s| s.name == *name).unwrap();
            let value = values.iter().find(|(n, _)| n == name).map(|(_, v)| v);
            assert_eq!(
                value,
                Some(&spec.parse(text).unwrap()),
                "{} on {}: {name}",
                kind.id,
                info.id
            );
        }
        if let Some(episodes) = tuned.episodes {
            assert_eq!(
                agent.default_budget(),
                Some(TrainingBudget::Episodes(episodes)),
                "{} on {}",
                kind.id,
                info.id
            );
        }
    }
    for (tuned, reached) in kind.tuned.iter().zip(reached) {
        assert!(reached, "{}: no registered environment gets {tuned:?}", kind.id);
    }
}
