//! Bad input to `rltutor env ...`: exit code 2, a message naming the bad value and what is
//! accepted, nothing on stdout, and never a panic.

use crate::support::words;

/// Runs the binary and expects a bad-input failure whose message contains every `needle`.
pub(crate) fn refused(args: &[&str], needles: &[&str]) {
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

/// [`refused`] for each `(command line, needles)`.
fn refused_all(cases: &[(&str, &[&str])]) {
    for (line, needles) in cases {
        refused(&words(line), needles);
    }
}

#[test]
#[rustfmt::skip] // a table: one case a line
fn unknown_environment_suggests_the_nearest() {
    refused_all(&[
        ("env table Taxi-v2", &["`Taxi-v2`", "did you mean `Taxi-v3`", "FrozenLake-v1"]),
        ("env render FrozenLak --state 0", &["did you mean `FrozenLake-v1`"]),
        ("env trace pong --actions 0", &["`pong`", "CartPole-v1"]),
    ]);
}

#[test]
#[rustfmt::skip] // a table: one case a line
fn unknown_env_argument_lists_the_accepted_ones() {
    refused_all(&[
        ("env table FrozenLake-v1 --env-arg slippery=true",
         &["`slippery`", "did you mean `is_slippery`", "map_name, is_slippery, desc, max_episode_steps"]),
        ("env table Taxi-v3 --env-arg noise=0.1", &["`noise`", "max_episode_steps"]),
        ("env table Taxi-v3 --env-arg noise", &["`noise`", "KEY=VALUE"]),
    ]);
}

#[test]
#[rustfmt::skip] // a table: one case a line
fn malformed_env_argument_values_are_named() {
    refused_all(&[
        ("env table FrozenLake-v1 --env-arg is_slippery=maybe", &["`maybe`", "is_slippery", "true or false"]),
        ("env table GridWorld-4x3 --env-arg noise=1.5", &["`1.5`", "noise", "[0, 1)"]),
        ("env table GridWorld-4x3 --env-arg noise=1", &["`1`", "[0, 1)"]),
        ("env table GridWorld-4x3 --env-arg living_reward=lots", &["`lots`", "a number"]),
        ("env table FrozenLake-v1 --env-arg map_name=5x5", &["`5x5`", "4x4 or 8x8"]),
        ("env table FrozenLake-v1 --env-arg desc=SFX,FFG", &["`SFX,FFG`", "`X`"]),
        ("env table FrozenLake-v1 --env-arg desc=SFF,FG", &["same length"]),
        ("env table FrozenLake-v1 --env-arg desc=SFF,FFF", &["no G"]),
        ("env table FrozenLake-v1 --env-arg desc=SFS,FFG", &["one S"]),
        ("env table Taxi-v3 --env-arg max_episode_steps=0", &["`0`", "whole number >= 1"]),
    ]);
}

#[test]
#[rustfmt::skip] // a table: one case a line
fn action_out_of_range_is_refused() {
    refused_all(&[
        ("env trace Taxi-v3 --actions 0,6", &["action 6", "0..6", "5 Dropoff"]),
        ("env trace CartPole-v1 --actions 2", &["action 2", "0 Left, 1 Right"]),
        ("env trace FrozenLake-v1 --actions left,jump", &["`jump`", "0 Left"]),
        ("env trace Taxi-v3 --actions=-1", &["`-1`"]),
        ("env render Taxi-v3 --state 0 --last-action 7", &["action 7"]),
    ]);
}

#[test]
#[rustfmt::skip] // a table: one case a line
fn malformed_state_is_refused() {
    refused_all(&[
        ("env trace Taxi-v3 --state 500 --actions 0", &["`500`", "0..500"]),
        ("env render FrozenLake-v1 --state two", &["`two`", "0..16"]),
        ("env trace CartPole-v1 --state 0,0,0 --actions 0", &["`0,0,0`", "x,x_dot,theta,theta_dot"]),
        ("env trace CartPole-v1 --state 0,0,nan,0 --actions 0", &["`0,0,nan,0`"]),
        ("env render GridWorld-4x3 --state 5", &["`5`", "wall"]),
    ]);
}

#[test]
fn continuous_environments_have_no_table() {
    refused(
        &words("env table CartPole-v1 --json"),
        &["`CartPole-v1`", "no transition table", "Taxi-v3"],
    );
}
