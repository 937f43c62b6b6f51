//! Value iteration on Gymnasium's own transition tables (copied into tests/fixtures) against
//! `planning_optimal.json`: the two solved problems to 1e-9 with the same sweep count, and
//! the four problems its README only describes (sweep counts and E[V*] from its table).

use crate::support::fixtures::{frozenlake, gymnasium as fixture, model_from_p};
use crate::support::of_json;
use rltutor_engine::rl::planning::{Method, Planner, Policy};
use rltutor_engine::rl::tabular::TabularModel;

fn taxi() -> TabularModel {
    let data = fixture("taxi_v3_P.json");
    let p = data["initial_state_prob"].as_f64().unwrap();
    let initial = data["initial_states"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| (s.as_u64().unwrap() as usize, p))
        .collect();
    model_from_p(&data["P"], initial)
}

/// Value iteration to theta 1e-10: (sweeps to delta < 1e-8, report at theta).
fn value_iteration(model: &TabularModel, gamma: f64) -> (usize, rltutor_engine::rl::planning::SweepReport) {
    let mut planner = Planner::new(Method::ValueIteration, gamma, 1e-10, Policy::Uniform);
    let mut below_1e8 = None;
    loop {
        let report = planner.sweep(model);
        if report.delta < 1e-8 && below_1e8.is_none() {
            below_1e8 = Some(report.sweep);
        }
        if report.done {
            return (below_1e8.unwrap(), report);
        }
        assert!(report.sweep < 100_000);
    }
}

fn expected_return(model: &TabularModel, values: &[f64]) -> f64 {
    model
        .initial_distribution()
        .iter()
        .map(|&(s, p)| p * values[s])
        .sum()
}

fn check_full(problem: &str, model: &TabularModel) {
    let reference = fixture("planning_optimal.json");
    let r = &reference["problems"][problem];
    let gamma = r["gamma"].as_f64().unwrap();
    let (sweeps_1e8, report) = value_iteration(model, gamma);
    assert_eq!(
        report.sweep as u64,
        r["sweeps_to_max_delta_lt_theta"].as_u64().unwrap()
    );
    assert_eq!(
        sweeps_1e8 as u64,
        r["sweeps_to_max_delta_lt_1e-8"].as_u64().unwrap()
    );
    let values: Vec<f64> = of_json(&r["V"]);
    for (s, (got, want)) in report.values.iter().zip(&values).enumerate() {
        assert!(
            (got - want).abs() < 1e-9,
            "{problem}: V({s}) = {got}, reference {want}"
        );
    }
    let policy: Vec<usize> = of_json(&r["greedy_policy"]);
    assert_eq!(report.policy, policy, "{problem}: greedy policy");
    let e = r["expected_return_from_initial_distribution"].as_f64().unwrap();
    assert!((expected_return(model, &report.values) - e).abs() < 1e-9);
}

/// The README's table: (sweeps < 1e-8, sweeps < 1e-10, E[V*] from the start).
fn check_described(model: &TabularModel, gamma: f64, sweeps: (usize, usize), expected: f64) {
    let (sweeps_1e8, report) = value_iteration(model, gamma);
    assert_eq!((sweeps_1e8, report.sweep), sweeps);
    let got = expected_return(model, &report.values);
    assert!((got - expected).abs() < 1e-9, "E[V*] = {got}, README {expected}");
}

#[test]
fn frozenlake_4x4_slippery_gamma_099_matches_the_reference() {
    check_full("frozenlake_4x4_slippery_gamma0.99", &frozenlake("4x4_slippery"));
}

#[test]
fn taxi_gamma_099_matches_the_reference() {
    check_full("taxi_gamma0.99", &taxi());
}

#[test]
fn frozenlake_4x4_slippery_gamma_09_matches_the_readme() {
    check_described(&frozenlake("4x4_slippery"), 0.9, (112, 145), 0.06889090420332258);
}

#[test]
fn frozenlake_8x8_slippery_gamma_099_matches_the_readme() {
    check_described(&frozenlake("8x8_slippery"), 0.99, (516, 662), 0.4146403605185652);
}

#[test]
fn frozenlake_4x4_deterministic_gamma_09_matches_the_readme() {
    check_described(&frozenlake("4x4_deterministic"), 0.9, (7, 7), 0.9f64.powi(5));
}

#[test]
fn taxi_gamma_09_matches_the_readme_and_keeps_the_policy() {
    let model = taxi();
    check_described(&model, 0.9, (19, 19), -1.2633230990396564);
    // "same policy as γ=0.99"
    let reference = fixture("planning_optimal.json");
    let policy: Vec<usize> = of_json(&reference["problems"]["taxi_gamma0.99"]["greedy_policy"]);
    let (_, report) = value_iteration(&model, 0.9);
    assert_eq!(report.policy, policy);
}

#[test]
fn policy_iteration_finds_the_same_policy_on_frozenlake() {
    let model = frozenlake("4x4_slippery");
    let (_, vi) = value_iteration(&model, 0.99);
    let mut pi = Planner::new(Method::PolicyIteration, 0.99, 1e-10, Policy::Uniform);
    let report = pi.run(&model, 1_000_000).unwrap();
    assert_eq!(report.policy, vi.policy);
    for (a, b) in report.values.iter().zip(&vi.values) {
        assert!((a - b).abs() < 1e-7);
    }
}
