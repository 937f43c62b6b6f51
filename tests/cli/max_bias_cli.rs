//! MaxBias on the command line: `env` and `run` refuse an action its state does not allow
//! and an agent that does not keep to each state's actions, with exit code 2; `run --json`
//! writes Figure 6.5's measure.

use crate::env_errors::refused;

#[test]
fn env_trace_refuses_an_action_that_a_does_not_allow() {
    refused(
        &["env", "trace", "MaxBias", "--actions", "2"],
        &["action 2 is not legal in state A", "0 Left, 1 Right"],
    );
    // B allows all ten: the same action after Left is fine.
    let out = crate::support::rltutor(&[
        "env",
        "trace",
        "MaxBias",
        "--seed",
        "1",
        "--actions",
        "Left,B9",
        "--json",
    ]);
    assert!(out.status.success(), "{}", crate::support::text(&out.stderr));
    let steps = crate::support::lines(&out);
    assert_eq!(steps.len(), 3);
    assert_eq!(steps[2]["terminated"], true);
    refused(
        &[
            "env",
            "trace",
            "MaxBias",
            "--env-arg",
            "actions=21",
            "--actions",
            "0",
        ],
        &["`21` for `actions`", "from 1 to 20"],
    );
}

#[test]
fn run_refuses_agents_that_ignore_the_legal_actions() {
    for agent in ["dqn", "mc-control", "bandit"] {
        refused(
            &["run", "--env", "MaxBias", "--agent", agent, "--episodes", "5"],
            &[agent, "its states allow different actions", "q-learning"],
        );
    }
}

#[test]
fn run_json_writes_whether_the_first_action_went_left() {
    let out = crate::support::rltutor(&[
        "run",
        "--env",
        "MaxBias",
        "--agent",
        "q-learning",
        "--episodes",
        "20",
        "--seed",
        "4",
        "--json",
    ]);
    assert!(out.status.success(), "{}", crate::support::text(&out.stderr));
    let episodes: Vec<_> = crate::support::lines(&out)
        .into_iter()
        .filter(|l| l["type"] == "episode")
        .collect();
    assert_eq!(episodes.len(), 20);
    for e in &episodes {
        let left = e["left"].as_f64().unwrap();
        // Left is two steps (A, then B); Right ends at once.
        assert_eq!(left == 1.0, e["length"] == 2, "{e}");
    }
}
