//! `env trace` prints MinAtar's Breakout states as the real MinAtar does
//! (tests/fixtures/minatar/breakout_traj.json), as JSON and as text.

use crate::support::fixtures::{flatten, trajectories};
use crate::support::{stdout_of, words};
use serde_json::Value;

#[test]
fn env_trace_prints_minatars_states() {
    let t = trajectories()
        .into_iter()
        .max_by_key(|t| t.actions.len())
        .unwrap();
    let actions: Vec<String> = t.actions.iter().map(|a| a.to_string()).collect();
    let side = format!("ball_start={}", t.side);
    let out = stdout_of(&[
        "env",
        "trace",
        "MinAtar/Breakout-v0",
        "--env-arg",
        "sticky=0",
        "--env-arg",
        &side,
        "--actions",
        &actions.join(","),
        "--json",
    ]);
    let lines: Vec<Value> = out.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), t.states.len());
    for (k, line) in lines.iter().enumerate() {
        assert_eq!(flatten(&line["obs"]), t.states[k], "t = {k}");
        if k > 0 {
            assert_eq!(line["reward"].as_f64(), Some(t.rewards[k - 1]));
            assert_eq!(line["terminated"].as_bool(), Some(t.terminal[k - 1]));
        }
    }
    // The text form: one line per row, each cell its four channel bits.
    let text = stdout_of(&words("env trace breakout --env-arg ball_start=1 --actions Left"));
    assert!(
        text.contains("10 rows × 10 columns × 4 channels (paddle, ball, trail, brick)"),
        "{text}"
    );
    assert!(
        text.contains("0001 0001 0001 0001 0001 0001 0001 0001 0001 0111"),
        "{text}"
    );
}
