//! Issue 17, fault 23: a save file whose weights are absurd. A weight past 1e6 (no training
//! here produces one) loads with a warning naming the network, the layer and the value; a
//! weight that cannot be used (infinite: a number past f32's range; NaN, which only the
//! encoded convolutional weights can hold) is refused with exit 2, naming where it is.
//! (Only `run --load` loads a saved agent: the tutor and scripts start theirs fresh.)

use crate::support::{run_loaded, text};
use std::path::{Path, PathBuf};

/// The fixture `name` with `edit` applied, written into `dir`.
fn edited_save(dir: &Path, name: &str, edit: impl FnOnce(&mut serde_json::Value)) -> PathBuf {
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/saves")
        .join(name);
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixture).unwrap()).unwrap();
    edit(&mut json);
    let path = dir.join(name);
    std::fs::write(&path, json.to_string()).unwrap();
    path
}

#[test]
fn absurd_saved_weights_load_with_a_warning_naming_the_layer_and_value() {
    let data = crate::support::temp_dir();
    // DQN's online network, its second layer (64 → 64): after layer 1's (4 + 1) × 64.
    let save = edited_save(data.path(), "save_cp_dqn.json", |j| {
        j["q"]["params"][5 * 64 + 7] = serde_json::json!(3.5e9);
    });
    let out = run_loaded(data.path(), &save, &[]);
    let err = text(&out.stderr);
    assert!(out.status.success(), "a warning, not a refusal: {err}");
    for part in ["warning:", "network `q`", "layer 2 (64 → 64)", "3.5e9", "1e6"] {
        assert!(err.contains(part), "`{part}` in: {err}");
    }
    assert!(
        !err.contains("q_target"),
        "the untouched network is not named: {err}"
    );
    // Nested networks are named by their place in the file.
    let save = edited_save(data.path(), "save_cp_a2c.json", |j| {
        j["networks"]["critic"]["params"][0] = serde_json::json!(-2e7);
    });
    let out = run_loaded(data.path(), &save, &[]);
    let err = text(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("network `networks.critic`") && err.contains("layer 1 (4 → 64)") && err.contains("-2e7"),
        "{err}"
    );
    // An ordinary save: no warning.
    let plain = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/saves/save_cp_dqn.json");
    let out = run_loaded(data.path(), &plain, &[]);
    assert!(out.status.success() && !text(&out.stderr).contains("warning"));
}

#[test]
fn unusable_saved_weights_are_refused_with_exit_2() {
    let data = crate::support::temp_dir();
    // 1e39 is past f32's range: loaded, it would be infinite.
    let save = edited_save(data.path(), "save_cp_reinforce.json", |j| {
        let n = j["policy"]["params"].as_array().unwrap().len();
        j["policy"]["params"][n - 1] = serde_json::json!(1e39);
    });
    let out = run_loaded(data.path(), &save, &[]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    for part in [
        "network `policy`",
        "layer 2 (128 → 2)",
        "inf",
        "cannot be used",
        "save_cp_reinforce.json",
    ] {
        assert!(err.contains(part), "`{part}` in: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}
