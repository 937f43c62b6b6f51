//! `rltutor solve` end to end: textbook answers and Gymnasium's tables.

use crate::support::words;
use crate::support::{of_json, rltutor};
use serde_json::Value;

fn solve_json(args: &[&str]) -> (Vec<f64>, Vec<usize>, u64) {
    let mut all = vec!["solve"];
    all.extend_from_slice(args);
    all.push("--json");
    let out = rltutor(&all);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let values = of_json(&v["values"]);
    let policy = of_json(&v["policy"]);
    (values, policy, v["sweeps"].as_u64().unwrap())
}

fn assert_close(got: &[f64], want: &[f64], tolerance: f64) {
    assert_eq!(got.len(), want.len());
    for (s, (g, w)) in got.iter().zip(want).enumerate() {
        assert!((g - w).abs() <= tolerance, "state {s}: got {g}, want {w}");
    }
}

/// Russell & Norvig's Figure 17.3 utilities (γ = 1, living reward −0.04, noise 0.2);
/// terminal and wall cells are 0 in our convention.
const RUSSELL_NORVIG: [f64; 12] = [
    0.812, 0.868, 0.918, 0.0, //
    0.762, 0.0, 0.660, 0.0, //
    0.705, 0.655, 0.611, 0.388,
];

#[test]
fn value_iteration_gives_the_russell_norvig_utilities() {
    let (values, policy, _) = solve_json(&["GridWorld-4x3", "--method", "value-iteration", "--gamma", "1"]);
    assert_close(&values, &RUSSELL_NORVIG, 0.0005);
    // The book's policy: right along the top, up the left column, left along the bottom
    // from (2,1)..(2,3), up at (1,2). Actions: 0 Left, 1 Down, 2 Right, 3 Up.
    for (s, a) in [
        (0, 2),
        (1, 2),
        (2, 2),
        (4, 3),
        (6, 3),
        (8, 3),
        (9, 0),
        (10, 0),
        (11, 0),
    ] {
        assert_eq!(policy[s], a, "state {s}");
    }
}

#[test]
fn policy_iteration_gives_the_same_utilities() {
    let (vi_values, vi_policy, _) =
        solve_json(&["GridWorld-4x3", "--method", "value-iteration", "--gamma", "1"]);
    let (values, policy, _) = solve_json(&["GridWorld-4x3", "--method", "policy-iteration", "--gamma", "1"]);
    assert_close(&values, &RUSSELL_NORVIG, 0.0005);
    assert_close(&values, &vi_values, 1e-6);
    let interior: Vec<usize> = (0..12).filter(|s| ![3, 5, 7].contains(s)).collect();
    for s in interior {
        assert_eq!(policy[s], vi_policy[s], "state {s}");
    }
}

#[test]
fn uniform_policy_evaluation_gives_sutton_barto_figure_4_1() {
    let (values, _, sweeps) = solve_json(&words(
        "GridWorld-4x4 --method policy-evaluation --policy uniform --gamma 1",
    ));
    let want = [
        0.0, -14.0, -20.0, -22.0, //
        -14.0, -18.0, -20.0, -20.0, //
        -20.0, -20.0, -18.0, -14.0, //
        -22.0, -20.0, -14.0, 0.0,
    ];
    assert_close(&values, &want, 1e-6);
    assert!(sweeps > 100);
}

#[test]
fn dice_game_stays_at_gamma_one_and_quits_below_three_fifths() {
    // V(in) under "stay" solves V = 3 + γ·(2/3)·V, so V = 3/(1 − 2γ/3); quitting gives 5.
    // They are equal at γ = 0.6.
    let (values, policy, _) = solve_json(&["DiceGame", "--method", "value-iteration", "--gamma", "1"]);
    assert!((values[0] - 9.0).abs() < 1e-8, "V(in) = {}", values[0]);
    assert_eq!(policy[0], 0, "stay");
    for (gamma, action, value) in [("0.59", 1, 5.0), ("0.61", 0, 3.0 / (1.0 - 2.0 * 0.61 / 3.0))] {
        for method in ["value-iteration", "policy-iteration"] {
            let (values, policy, _) = solve_json(&["DiceGame", "--method", method, "--gamma", gamma]);
            assert_eq!(policy[0], action, "γ = {gamma}, {method}");
            assert!(
                (values[0] - value).abs() < 1e-6,
                "γ = {gamma}: V(in) = {}",
                values[0]
            );
        }
    }
}

fn reference(problem: &str) -> Value {
    crate::support::fixtures::gymnasium("planning_optimal.json")["problems"][problem].clone()
}

fn check_against_reference(env: &str, problem: &str) {
    let r = reference(problem);
    let (values, policy, sweeps) = solve_json(&[env, "--method", "value-iteration", "--gamma", "0.99"]);
    let want: Vec<f64> = of_json(&r["V"]);
    assert_close(&values, &want, 1e-9);
    assert_eq!(sweeps, r["sweeps_to_max_delta_lt_theta"].as_u64().unwrap());
    let want_policy: Vec<usize> = of_json(&r["greedy_policy"]);
    assert_eq!(policy, want_policy);
}

#[test]
fn frozenlake_matches_the_gymnasium_reference() {
    check_against_reference("FrozenLake-v1", "frozenlake_4x4_slippery_gamma0.99");
}

#[test]
fn taxi_matches_the_gymnasium_reference() {
    check_against_reference("Taxi-v3", "taxi_gamma0.99");
}

#[test]
fn frozenlake_8x8_sweep_count_matches_the_readme() {
    let (_, _, sweeps) = solve_json(&words(
        "FrozenLake-v1 --env-arg map_name=8x8 --method value-iteration --gamma 0.99",
    ));
    assert_eq!(sweeps, 662);
    let (values, _, sweeps) = solve_json(&words(
        "FrozenLake-v1 --env-arg is_slippery=false --method vi --gamma 0.9",
    ));
    assert_eq!(sweeps, 7);
    assert!((values[0] - 0.9f64.powi(5)).abs() < 1e-12);
}

#[test]
fn human_output_draws_the_grid() {
    let out = rltutor(&words("solve GridWorld-4x3 --method value-iteration --gamma 1"));
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("0.812") && text.contains("wall") && text.contains("→"),
        "{text}"
    );
}

fn assert_bad_input(args: &[&str], needle: &str) {
    let out = rltutor(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(needle), "{args:?}: {err}");
    assert!(!err.contains("panicked"));
}

#[test]
fn bad_input_is_refused_with_exit_code_2() {
    assert_bad_input(
        &words("solve CartPole-v1 --method value-iteration --gamma 0.9"),
        "no transition table",
    );
    assert_bad_input(
        &["solve", "Taxi-v3", "--method", "value-iteraton", "--gamma", "0.9"],
        "did you mean `value-iteration`",
    );
    assert_bad_input(
        &words("solve Taxi-v3 --method value-iteration --gamma 1.5"),
        "gamma must be a number in [0, 1], got `1.5`",
    );
    assert_bad_input(
        &words("solve Taxi-v3 --method value-iteration --gamma 0.9 --theta 0"),
        "theta must be",
    );
    assert_bad_input(
        &words("solve Taxi-v3 --method policy-evaluation --policy greedy --gamma 0.9"),
        "unknown policy `greedy`",
    );
    assert_bad_input(
        &words("solve Taxy-v3 --method value-iteration --gamma 0.9"),
        "Taxy-v3",
    );
}
