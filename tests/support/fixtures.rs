//! The recorded reference data in `tests/fixtures`: JSON files, and Gymnasium's transition
//! tables as models. The planning benchmark reads it too (`benches/planning.rs`).
#![allow(dead_code)] // each user reads a different subset

use rltutor::rl::tabular::{TabularModel, Transition};
use serde_json::Value;
use std::path::PathBuf;

/// `tests/fixtures/REL`.
pub fn path(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(rel)
}

/// The built-in lessons and the test lessons of `tests/fixtures/lessons`.
pub fn lessons() -> Vec<rltutor::lesson::Lesson> {
    rltutor::lesson::load_all(Some(&path("lessons"))).expect("test lessons load")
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
