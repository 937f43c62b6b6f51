//! Save files written by the binary before the agent kit was restructured (one per agent,
//! in `tests/fixtures/saves/`, format version 1) still load, save back the same state in
//! the current version, and go on training exactly as a load of the new file does.

use crate::support::play_episodes;
use rltutor_engine::rl::agents::{self, EnvInfo};
use rltutor_engine::rl::envs;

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
    crate::support::fixtures::json(&format!("saves/{name}"))
}

/// `json` without the fields named.
fn without(json: &serde_json::Value, fields: &[&str]) -> serde_json::Value {
    let mut json = json.clone();
    for field in fields {
        json.as_object_mut().unwrap().remove(*field);
    }
    json
}

/// `json` without the agents' own early stops, which the session's one solved check
/// replaced (issue 12): a re-save leaves their settings and state out.
fn without_early_stops(json: &serde_json::Value) -> serde_json::Value {
    let mut json = without(json, &["early_stop"]);
    for (section, fields) in [
        (
            "params",
            &["early_stop", "early_stop_window", "stop_return", "stop_window"][..],
        ),
        ("counters", &["learning_stopped", "recent_returns"][..]),
    ] {
        if json.get(section).is_some_and(|v| v.is_object()) {
            json[section] = without(&json[section], fields);
        }
    }
    json
}

/// The old file's parameters under today's names: the `thesis` schedule is `log` now, and
/// its `thesis_k` is `log_k` (the old names still load).
fn with_current_names(json: &serde_json::Value) -> serde_json::Value {
    let mut json = json.clone();
    if let Some(params) = json.get_mut("params").and_then(|p| p.as_object_mut()) {
        if let Some(k) = params.remove("thesis_k") {
            params.insert("log_k".into(), k);
        }
        for value in params.values_mut() {
            if value == "thesis" {
                *value = "log".into();
            }
        }
    }
    json
}

#[test]
fn every_old_save_file_loads_saves_back_the_same_and_continues() {
    for &(name, env_id) in FIXTURES {
        let saved = fixture(name);
        assert_eq!(saved["version"], 1, "{name}");
        let mut env = envs::make(env_id, &[]).unwrap();
        let info = EnvInfo::of(env.as_ref());
        let mut agent = agents::load(&saved, &info).unwrap_or_else(|e| panic!("{name}: {e}"));
        let resaved = agent.save();
        assert_eq!(resaved["version"], agents::SAVE_VERSION, "{name}");
        // `run` (what the command line trained it with) is written by `rltutor run`, not
        // the agent; the random-stream states changed form with the version; DQN's replay
        // buffer was not saved then (the loaded agent's is empty).
        // REINFORCE counts collapsed episodes since version 2 (none in an old file).
        let mut resaved_old_fields = without(&resaved, &["version", "rng", "replay"]);
        if resaved_old_fields["counters"].is_object() {
            resaved_old_fields["counters"] =
                without(&resaved_old_fields["counters"], &["collapsed_episodes"]);
        }
        assert_eq!(
            resaved_old_fields,
            with_current_names(&without(&without_early_stops(&saved), &["version", "rng", "run"])),
            "{name}: saving the loaded agent changed its state"
        );
        let mut from_new_file = agents::load(&resaved, &info).unwrap();
        assert_eq!(from_new_file.save(), resaved, "{name}");
        let first = play_episodes(agent.as_mut(), env.as_mut(), 3);
        let second = play_episodes(from_new_file.as_mut(), env.as_mut(), 3);
        assert!(!first.is_empty(), "{name}");
        assert_eq!(
            first, second,
            "{name}: the old file and its re-save went different ways"
        );
    }
}

#[test]
fn a_damaged_random_stream_names_the_field() {
    let mut saved = fixture("save_cp_dqn.json");
    saved["rng"]["replay"]["word_pos"] = "lots".into();
    let info = EnvInfo::of(envs::make("CartPole-v1", &[]).unwrap().as_ref());
    let err = agents::load(&saved, &info).err().unwrap();
    assert!(
        err.contains("`rng.replay`") && err.contains("`word_pos`"),
        "{err}"
    );
}
