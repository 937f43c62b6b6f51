//! Blackjack-v1 against statistics recorded from Gymnasium 1.4.0, its exact table against
//! both, and the random walk's rules.
//!
//! Gymnasium draws cards with numpy's generator, so seeds cannot match: the test compares
//! the mean return of two fixed policies over many hands. The recording
//! (`tests/fixtures/gymnasium/blackjack_v1_stats.json`, method in tests/fixtures/README.md):
//! 1,000,000 hands per rule set and policy with `gym.make("Blackjack-v1", **rules)`, the
//! policy "stick on 20 or 21" and a uniformly random one, and each mean's standard error
//! (sample standard deviation / √n, about 0.0009). Here the same number of hands is played;
//! the difference of two independent means has standard error √(se₁² + se₂²) ≈ 0.0013, and
//! the tolerance is 4 of those (a false alarm about once in 16,000 runs; a rule wrong by one
//! card's worth moves the mean by far more, e.g. natural's 1.5 moves it by +0.02).

use crate::support::{assert_mentions, fixtures};
use rand::RngExt;
use rltutor_engine::rl::env::{Env, Obs};
use rltutor_engine::rl::envs::{self, blackjack, random_walk};
use rltutor_engine::rl::seeding::{self};

fn args(items: &[(&str, &str)]) -> Vec<(String, String)> {
    crate::support::pairs(items)
}

/// The mean return and its standard error of `hands` hands of `policy` (`stick20` or
/// `random`).
fn mean_return(env: &mut dyn Env, policy: &str, hands: usize, seed: u64) -> (f64, f64) {
    let mut rng = seeding::stream(seed, "policy");
    env.reset(Some(seed));
    let (mut sum, mut sum_sq) = (0.0, 0.0);
    for _ in 0..hands {
        let mut obs = env.reset(None);
        let mut ret = 0.0;
        loop {
            let s = obs.as_discrete().unwrap();
            let action = match policy {
                "stick20" => usize::from(blackjack::decode(s).0 < 20),
                _ => rng.random_range(0..2),
            };
            let step = env.step(action).unwrap();
            ret += step.reward;
            obs = step.obs;
            if step.done() {
                break;
            }
        }
        sum += ret;
        sum_sq += ret * ret;
    }
    let n = hands as f64;
    let mean = sum / n;
    let var = (sum_sq - n * mean * mean) / (n - 1.0);
    (mean, (var / n).sqrt())
}

/// The recorded rule sets, as `--env-arg`s.
const RULES: [(&str, &[(&str, &str)]); 3] = [
    ("sab=True,natural=False", &[("sab", "true")]),
    ("sab=False,natural=False", &[("sab", "false")]),
    ("sab=False,natural=True", &[("sab", "false"), ("natural", "true")]),
];

#[test]
fn blackjack_matches_gymnasiums_mean_returns() {
    let recorded = fixtures::gymnasium("blackjack_v1_stats.json");
    for (key, rules) in RULES {
        for policy in ["stick20", "random"] {
            let want = &recorded[format!("{key}/{policy}")];
            let (g_mean, g_se) = (want["mean"].as_f64().unwrap(), want["se"].as_f64().unwrap());
            let hands = want["hands"].as_u64().unwrap() as usize;
            let mut env = envs::make("Blackjack-v1", &args(rules)).unwrap();
            let (mean, se) = mean_return(env.as_mut(), policy, hands, 11);
            let tolerance = 4.0 * (g_se * g_se + se * se).sqrt();
            assert!(
                (mean - g_mean).abs() < tolerance,
                "{key} {policy}: {mean:.4} here, {g_mean:.4} in Gymnasium (tolerance {tolerance:.4})"
            );
        }
    }
}

/// The exact expected return from the deal, by policy evaluation on the table, lies within
/// 4 standard errors of Gymnasium's recorded mean (default rules: the table's).
#[test]
fn the_exact_table_agrees_with_gymnasium() {
    let recorded = fixtures::gymnasium("blackjack_v1_stats.json");
    let env = envs::make("Blackjack-v1", &args(&[("sab", "false")])).unwrap();
    assert!(
        envs::make("Blackjack-v1", &[]).unwrap().tabular().is_none(),
        "sab's rewards are not Markov"
    );
    let model = env.tabular().unwrap();
    let info = rltutor_engine::rl::agents::EnvInfo::of(env.as_ref());
    for (policy, name) in [
        (rltutor_engine::rl::agents::mc_td::Policy::Stick20, "stick20"),
        (rltutor_engine::rl::agents::mc_td::Policy::Random, "random"),
    ] {
        let v = rltutor_engine::rl::agents::mc_td::true_values(&info, policy, 1.0).unwrap();
        let exact: f64 = model.initial_distribution().iter().map(|&(s, p)| p * v[s]).sum();
        let want = &recorded[format!("sab=False,natural=False/{name}")];
        let (g_mean, g_se) = (want["mean"].as_f64().unwrap(), want["se"].as_f64().unwrap());
        assert!(
            (exact - g_mean).abs() < 4.0 * g_se,
            "{name}: exact {exact:.5}, Gymnasium {g_mean:.5} ± {g_se:.5}"
        );
    }
    let total: f64 = model.initial_distribution().iter().map(|&(_, p)| p).sum();
    assert!((total - 1.0).abs() < 1e-12);
}

#[test]
fn blackjack_plays_by_the_rules() {
    let mut env = envs::make("Blackjack-v1", &[]).unwrap();
    for seed in 0..2000 {
        let obs = env.reset(Some(seed));
        let (sum, dealer, _) = blackjack::decode(obs.as_discrete().unwrap());
        assert!(
            (4..=21).contains(&sum) && (1..=10).contains(&dealer),
            "{sum} {dealer}"
        );
        // Hit until bust: every hit is 0 until the bust's −1, which terminates.
        loop {
            let step = env.step(blackjack::HIT).unwrap();
            let (sum, d, _) = blackjack::decode(step.obs.as_discrete().unwrap());
            assert_eq!(d, dealer);
            if sum > 21 {
                assert_eq!((step.reward, step.terminated), (-1.0, true));
                break;
            }
            assert_eq!((step.reward, step.terminated), (0.0, false));
        }
        assert!(
            env.step(blackjack::HIT).is_err(),
            "a finished hand refuses to step"
        );
    }
    // Setting a state deals that sum; a 21 stuck on never loses.
    let s = env.parse_state("21,10,0").unwrap();
    for seed in 0..200 {
        env.reset(Some(seed));
        env.set_state(s).unwrap();
        assert_eq!(env.state(), s);
        assert!(env.step(blackjack::STICK).unwrap().reward >= 0.0);
    }
    for bad in ["22,10,0", "11,10,1", "13,11,0", "13,10,2", "x", "704"] {
        assert!(env.parse_state(bad).is_err(), "{bad}");
    }
    assert!(
        env.set_state(Obs::Discrete(blackjack::encode(25, 3, false)))
            .is_err()
    );
}

/// Exploring starts cover the 200 states of Figure 5.1 evenly.
#[test]
fn exploring_starts_cover_every_state() {
    let mut env = envs::make("Blackjack-v1", &args(&[("exploring_starts", "true")])).unwrap();
    let mut counts = std::collections::HashMap::new();
    env.reset(Some(3));
    for _ in 0..40_000 {
        let s = env.reset(None).as_discrete().unwrap();
        let (sum, dealer, _) = blackjack::decode(s);
        assert!((12..=21).contains(&sum) && (1..=10).contains(&dealer));
        *counts.entry(s).or_insert(0) += 1;
    }
    assert_eq!(counts.len(), 200);
    // 200 expected per state; 5 standard deviations (√200 ≈ 14) either side.
    assert!(counts.values().all(|&c| (130..=270).contains(&c)), "{counts:?}");
}

#[test]
fn the_walks_are_the_books() {
    let mut five = envs::make("RandomWalk-5", &[]).unwrap();
    assert_eq!(five.reset(Some(0)), Obs::Discrete(3), "starts at C");
    assert_eq!(five.parse_state("c").unwrap(), Obs::Discrete(3));
    // Right three times from C: D, E, then the +1 end.
    let rewards: Vec<(f64, bool)> = (0..3)
        .map(|_| five.step(random_walk::RIGHT).unwrap())
        .map(|s| (s.reward, s.terminated))
        .collect();
    assert_eq!(rewards, [(0.0, false), (0.0, false), (1.0, true)]);
    five.reset(None);
    let left: Vec<f64> = (0..3)
        .map(|_| five.step(random_walk::LEFT).unwrap().reward)
        .collect();
    assert_eq!(left, [0.0, 0.0, 0.0], "0 on the left of Example 6.2");
    let mut nineteen = envs::make("RandomWalk-5", &args(&[("states", "19")])).unwrap();
    assert_eq!(
        nineteen.reset(Some(0)),
        Obs::Discrete(10),
        "starts in the middle, J"
    );
    let last = (0..10)
        .map(|_| nineteen.step(random_walk::LEFT).unwrap())
        .last()
        .unwrap();
    assert_eq!(
        (last.reward, last.terminated),
        (-1.0, true),
        "−1 on the left of Example 7.1"
    );
    assert_mentions(
        envs::make("RandomWalk-5", &args(&[("states", "7")]))
            .err()
            .unwrap(),
        &["`7`", "5", "19"],
    );
    assert!(strip(&five.ansi()).contains("0 A B C D E +1"), "{}", five.ansi());
}

fn strip(text: &str) -> String {
    rltutor_engine::rl::env::strip_ansi(text)
}
