//! Save files written by the binary before the agent kit was restructured (one per agent,
//! in `tests/fixtures/saves/`) still load, save back to the same JSON, and go on training.

use rltutor::rl::agents::{self, EnvInfo, Experience};
use rltutor::rl::env::Env;
use rltutor::rl::envs;

/// Each fixture with the environment it was trained on.
const FIXTURES: &[(&str, &str)] = &[
    ("save_cp_random.json", "CartPole-v1"),
    ("save_cp_q.json", "CartPole-v0"),
    ("save_taxi_random.json", "Taxi-v3"),
    ("save_taxi_q-learning.json", "Taxi-v3"),
    ("save_taxi_sarsa.json", "Taxi-v3"),
    ("save_cp_dqn.json", "CartPole-v1"),
    ("save_cp_reinforce.json", "CartPole-v1"),
    ("save_cp_a2c.json", "CartPole-v1"),
    ("save_cp_ppo.json", "CartPole-v1"),
    ("save_cp_imitation.json", "CartPole-v1"),
];

fn fixture(name: &str) -> serde_json::Value {
    let path = format!("{}/tests/fixtures/saves/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap()
}

/// Trains `agent` for `episodes` episodes; returns every action taken.
fn train(agent: &mut dyn agents::Agent, env: &mut dyn Env, episodes: usize) -> Vec<usize> {
    let mut actions = Vec::new();
    for episode in 0..episodes {
        let mut obs = env.reset(Some(9 + episode as u64));
        loop {
            let action = agent.act(&obs);
            actions.push(action);
            let step = env.step(action).unwrap();
            let experience = Experience {
                obs: obs.clone(),
                action,
                reward: step.reward,
                next_obs: step.obs.clone(),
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

#[test]
fn every_old_save_file_loads_saves_back_the_same_and_continues() {
    for &(name, env_id) in FIXTURES {
        let saved = fixture(name);
        let mut env = envs::make(env_id, &[]).unwrap();
        let info = EnvInfo::of(env.as_ref());
        let mut agent = agents::load(&saved, &info).unwrap_or_else(|e| panic!("{name}: {e}"));
        // `run` (what the command line trained it with) is written by `rltutor run`, not the agent.
        let mut agent_part = saved.clone();
        agent_part.as_object_mut().unwrap().remove("run");
        assert_eq!(agent.save(), agent_part, "{name}: saving the loaded agent changed the file");
        let mut again = agents::load(&saved, &info).unwrap();
        let first = train(agent.as_mut(), env.as_mut(), 3);
        let second = train(again.as_mut(), env.as_mut(), 3);
        assert!(!first.is_empty(), "{name}");
        assert_eq!(first, second, "{name}: two loads of one file went different ways");
    }
}
