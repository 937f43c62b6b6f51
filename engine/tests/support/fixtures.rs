//! The recorded reference data in the workspace's `tests/fixtures` (one folder for both
//! crates' tests): JSON files, and Gymnasium's transition tables as models. The planning
//! benchmark reads it too (`benches/planning.rs`).
#![allow(dead_code)] // each user reads a different subset

use rltutor_engine::rl::envs::minatar_breakout::OBS_LEN;
use rltutor_engine::rl::tabular::{TabularModel, Transition};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// `tests/fixtures/REL` of the workspace. This file is compiled into the engine's tests
/// (manifest `engine/`) and the tutor's (manifest at the root), so the folder is found from
/// either.
pub fn path(rel: &str) -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let root = if manifest.join("tests/fixtures").is_dir() {
        manifest
    } else {
        manifest
            .parent()
            .expect("the engine's manifest is inside the workspace")
    };
    root.join("tests/fixtures").join(rel)
}

/// The JSON file `tests/fixtures/REL`.
pub fn json(rel: &str) -> Value {
    let path = path(rel);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A file of `tests/fixtures/gymnasium`, recorded from Gymnasium itself.
pub fn gymnasium(name: &str) -> Value {
    json(&format!("gymnasium/{name}"))
}

/// One entry of Gymnasium's `P[s][a]`: `(prob, next, reward, terminated)`.
type Entry = (f64, usize, f64, bool);

/// A model from Gymnasium's `P` as JSON: `P[s][a] = [[prob, next, reward, terminated], ...]`.
pub fn model_from_p(p: &Value, initial: Vec<(usize, f64)>) -> TabularModel {
    let p: Vec<Vec<Vec<Entry>>> =
        serde_json::from_value(p.clone()).expect("P as [[[prob, next, reward, terminated]]]");
    let table = p
        .into_iter()
        .map(|actions| {
            actions
                .into_iter()
                .map(|entries| {
                    entries
                        .into_iter()
                        .map(|(prob, next, reward, terminated)| {
                            Transition::new(prob, next, reward, terminated)
                        })
                        .collect()
                })
                .collect()
        })
        .collect();
    TabularModel::new(table, initial)
}

/// One of the FrozenLake tables Gymnasium printed (`4x4_slippery`, `8x8_slippery`, ...).
pub fn frozenlake(table: &str) -> TabularModel {
    let data = gymnasium("frozenlake_P.json");
    model_from_p(&data["tables"][table]["P"], vec![(0, 1.0)])
}

/// One trajectory of MinAtar 1.0.15's Breakout (`minatar/breakout_traj.json`, recorded with
/// `sticky_action_prob=0`).
pub struct Trajectory {
    pub index: u64,
    /// 0: the ball starts in column 0, 1: in column 9.
    pub side: usize,
    /// MinAtar's full action indices.
    pub actions: Vec<usize>,
    pub rewards: Vec<f64>,
    pub terminal: Vec<bool>,
    /// Flattened rows × columns × channels, from the reset on.
    pub states: Vec<Vec<f64>>,
}

pub fn flatten(state: &Value) -> Vec<f64> {
    let mut out = Vec::with_capacity(OBS_LEN);
    for row in state.as_array().unwrap() {
        for cell in row.as_array().unwrap() {
            for v in cell.as_array().unwrap() {
                out.push(v.as_f64().unwrap());
            }
        }
    }
    assert_eq!(out.len(), OBS_LEN);
    out
}

pub fn trajectories() -> Vec<Trajectory> {
    let data = json("minatar/breakout_traj.json");
    let list: Vec<Trajectory> = data["trajectories"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| {
            let start = (t["start"]["ball_x"].as_u64(), t["start"]["ball_dir"].as_u64());
            let side = match start {
                (Some(0), Some(2)) => 0,
                (Some(9), Some(3)) => 1,
                other => panic!("unexpected start {other:?}"),
            };
            let nums = |k: &str| -> Vec<f64> {
                t[k].as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
                    .collect()
            };
            Trajectory {
                index: t["index"].as_u64().unwrap(),
                side,
                actions: nums("actions").iter().map(|&a| a as usize).collect(),
                rewards: nums("rewards"),
                terminal: t["terminal"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_bool().unwrap())
                    .collect(),
                states: t["states"].as_array().unwrap().iter().map(flatten).collect(),
            }
        })
        .collect();
    assert!(list.len() >= 10, "the fixture holds {} trajectories", list.len());
    list
}
