//! Bad input to `rltutor env ...`: exit code 2, a message naming the bad value and what is
//! accepted, nothing on stdout, and never a panic.

/// Runs the binary and expects a bad-input failure whose message contains every `needle`.
fn refused(args: &[&str], needles: &[&str]) {
    let out = crate::support::command().args(args).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "rltutor {args:?}: {stderr}");
    assert!(
        out.stdout.is_empty(),
        "rltutor {args:?} printed {:?}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(
        !stderr.contains("panicked"),
        "rltutor {args:?} panicked: {stderr}"
    );
    for needle in needles {
        assert!(
            stderr.contains(needle),
            "rltutor {args:?}: {stderr:?} does not mention {needle:?}"
        );
    }
}

#[test]
fn unknown_environment_suggests_the_nearest() {
    refused(
        &["env", "table", "Taxi-v2"],
        &["`Taxi-v2`", "did you mean `Taxi-v3`", "FrozenLake-v1"],
    );
    refused(
        &["env", "render", "FrozenLak", "--state", "0"],
        &["did you mean `FrozenLake-v1`"],
    );
    refused(
        &["env", "trace", "pong", "--actions", "0"],
        &["`pong`", "CartPole-v1"],
    );
}

#[test]
fn unknown_env_argument_lists_the_accepted_ones() {
    refused(
        &["env", "table", "FrozenLake-v1", "--env-arg", "slippery=true"],
        &[
            "`slippery`",
            "did you mean `is_slippery`",
            "map_name, is_slippery, desc, max_episode_steps",
        ],
    );
    refused(
        &["env", "table", "Taxi-v3", "--env-arg", "noise=0.1"],
        &["`noise`", "max_episode_steps"],
    );
    refused(
        &["env", "table", "Taxi-v3", "--env-arg", "noise"],
        &["`noise`", "KEY=VALUE"],
    );
}

#[test]
fn malformed_env_argument_values_are_named() {
    refused(
        &["env", "table", "FrozenLake-v1", "--env-arg", "is_slippery=maybe"],
        &["`maybe`", "is_slippery", "true or false"],
    );
    refused(
        &["env", "table", "GridWorld-4x3", "--env-arg", "noise=1.5"],
        &["`1.5`", "noise", "[0, 1)"],
    );
    refused(
        &["env", "table", "GridWorld-4x3", "--env-arg", "noise=1"],
        &["`1`", "[0, 1)"],
    );
    refused(
        &["env", "table", "GridWorld-4x3", "--env-arg", "living_reward=lots"],
        &["`lots`", "a number"],
    );
    refused(
        &["env", "table", "FrozenLake-v1", "--env-arg", "map_name=5x5"],
        &["`5x5`", "4x4 or 8x8"],
    );
    refused(
        &["env", "table", "FrozenLake-v1", "--env-arg", "desc=SFX,FFG"],
        &["`SFX,FFG`", "`X`"],
    );
    refused(
        &["env", "table", "FrozenLake-v1", "--env-arg", "desc=SFF,FG"],
        &["same length"],
    );
    refused(
        &["env", "table", "FrozenLake-v1", "--env-arg", "desc=SFF,FFF"],
        &["no G"],
    );
    refused(
        &["env", "table", "FrozenLake-v1", "--env-arg", "desc=SFS,FFG"],
        &["one S"],
    );
    refused(
        &["env", "table", "Taxi-v3", "--env-arg", "max_episode_steps=0"],
        &["`0`", "whole number >= 1"],
    );
}

#[test]
fn action_out_of_range_is_refused() {
    refused(
        &["env", "trace", "Taxi-v3", "--actions", "0,6"],
        &["action 6", "0..6", "5 Dropoff"],
    );
    refused(
        &["env", "trace", "CartPole-v1", "--actions", "2"],
        &["action 2", "0 Left, 1 Right"],
    );
    refused(
        &["env", "trace", "FrozenLake-v1", "--actions", "left,jump"],
        &["`jump`", "0 Left"],
    );
    refused(&["env", "trace", "Taxi-v3", "--actions=-1"], &["`-1`"]);
    refused(
        &["env", "render", "Taxi-v3", "--state", "0", "--last-action", "7"],
        &["action 7"],
    );
}

#[test]
fn malformed_state_is_refused() {
    refused(
        &["env", "trace", "Taxi-v3", "--state", "500", "--actions", "0"],
        &["`500`", "0..500"],
    );
    refused(
        &["env", "render", "FrozenLake-v1", "--state", "two"],
        &["`two`", "0..16"],
    );
    refused(
        &[
            "env",
            "trace",
            "CartPole-v1",
            "--state",
            "0,0,0",
            "--actions",
            "0",
        ],
        &["`0,0,0`", "x,x_dot,theta,theta_dot"],
    );
    refused(
        &[
            "env",
            "trace",
            "CartPole-v1",
            "--state",
            "0,0,nan,0",
            "--actions",
            "0",
        ],
        &["`0,0,nan,0`"],
    );
    refused(
        &["env", "render", "GridWorld-4x3", "--state", "5"],
        &["`5`", "wall"],
    );
}

#[test]
fn continuous_environments_have_no_table() {
    refused(
        &["env", "table", "CartPole-v1", "--json"],
        &["`CartPole-v1`", "no transition table", "Taxi-v3"],
    );
}
