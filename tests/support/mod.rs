//! Helpers shared by the three test binaries (`engine`, `cli`, `tutor`): running the real
//! binary, reading its JSON lines, building a training session, and temporary folders that
//! are removed when the test ends.
#![allow(dead_code)] // each binary uses a different subset

use rltutor::train::{Session, SessionConfig};
use std::process::{Command, Output};

/// A `Command` for the `rltutor` binary under test.
pub fn command() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rltutor"))
}

/// Runs `rltutor ARGS` and returns what it printed and its exit status.
pub fn rltutor(args: &[&str]) -> Output {
    command().args(args).output().expect("the rltutor binary runs")
}

/// Runs `rltutor ARGS`, which must succeed, and returns its standard output.
pub fn stdout_of(args: &[&str]) -> String {
    let out = rltutor(args);
    assert!(
        out.status.success(),
        "rltutor {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

/// The JSON lines a successful run printed.
pub fn lines(out: &Output) -> Vec<serde_json::Value> {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

/// Standard output or error as text.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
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

/// A temporary folder, removed when the returned guard is dropped.
pub fn temp_dir() -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix("rltutor-test-")
        .tempdir()
        .expect("a temporary folder")
}

/// The info of a one-dimensional test environment ("a line"): observations in [−1, 1],
/// two actions, rewards of at most 1.
pub fn line_info() -> rltutor::rl::agents::EnvInfo {
    rltutor::rl::agents::EnvInfo {
        id: "test-line".to_string(),
        observation_space: rltutor::rl::env::ObservationSpace::Box {
            low: vec![-1.0],
            high: vec![1.0],
        },
        n_actions: 2,
        max_abs_reward: Some(1.0),
    }
}

/// Sets each `(name, value)` on `agent`, panicking with the error if one is refused.
pub fn set_all(agent: &mut dyn rltutor::rl::agents::Agent, settings: &[(&str, &str)]) {
    for (name, value) in settings {
        agent
            .set_param(name, value)
            .unwrap_or_else(|e| panic!("{name} = {value}: {e}"));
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
