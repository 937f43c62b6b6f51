//! The figures of Sutton & Barto 2nd ed. chapters 5 and 6, reproduced by the agents through
//! the real training session: Figure 5.1 (Monte Carlo prediction of "stick on 20 or 21" on
//! Blackjack), Figure 5.2 (Monte Carlo ES reaching the optimal policy), Example 6.2 and
//! Figure 6.2 (TD(0) against constant-α MC on the random walk). Tolerances are justified
//! beside each check; the exact answers come from the environments' tables.
//!
//! Seeds: the checks were written looking at seeds 1–3 (Figures 5.1, 5.2) and runs 0–99
//! (Figure 6.2); they are asserted on seeds 101+ and runs 1000–1099.

use rltutor_engine::rl::agents::mc_td::{self, Policy};
use rltutor_engine::rl::agents::{Agent, EnvInfo};
use rltutor_engine::rl::env::Obs;
use rltutor_engine::rl::envs::{self, blackjack};
use rltutor_engine::train::{Session, SessionConfig};

fn session(
    env: &str,
    env_args: &[(&str, &str)],
    agent: &str,
    settings: &[(&str, &str)],
    seed: u64,
) -> Session {
    Session::new(SessionConfig {
        load: None,
        env_id: env.to_string(),
        env_args: crate::support::pairs(env_args),
        agent: agent.to_string(),
        settings: crate::support::pairs(settings),
        seed,
    })
    .unwrap_or_else(|e| panic!("{agent} on {env}: {e}"))
}

fn values(agent: &mut dyn Agent) -> Vec<f64> {
    agent
        .inspect(&Obs::Discrete(0))
        .state_values
        .expect("a value table")
}

fn blackjack_info(args: &[(&str, &str)]) -> EnvInfo {
    EnvInfo::of(
        envs::make("Blackjack-v1", &crate::support::pairs(args))
            .unwrap()
            .as_ref(),
    )
}

/// Figure 5.1, right column: after 500,000 episodes first-visit MC's estimates of
/// "stick on 20 or 21" match the exact values on the 200 states.
///
/// Tolerance: a state's estimate is a mean of returns in [−1, 1] (standard deviation under
/// 1). The rarest of the 200 states are the soft 12s (two aces, 1 deal in 169): about 230
/// visits per dealer card in 500,000 hands, a standard error near 0.06, so 0.25 is 4 of
/// them. The RMS over the 200 states is dominated by those few; 0.04 is 1.5 times what the
/// tuning seed gave.
#[test]
fn figure_5_1_monte_carlo_values_of_stick_on_20() {
    let rules = [("sab", "false")];
    let exact = mc_td::true_values(&blackjack_info(&rules), Policy::Stick20, 1.0).unwrap();
    let states = mc_td::scored_states(&blackjack_info(&rules));
    let mut s = session("Blackjack-v1", &rules, "mc-prediction", &[], 101);
    s.run_episodes(500_000).unwrap();
    let v = values(s.agent_mut());
    let worst = states
        .iter()
        .map(|&i| (v[i] - exact[i]).abs())
        .fold(0.0, f64::max);
    let rms = mc_td::rms_error(&v, &exact, &states);
    eprintln!(
        "fig5.1 worst {worst:.4} rms {rms:.4} v13 {:.4} v21_A {:.4}",
        v[blackjack::encode(13, 10, false)],
        v[blackjack::encode(21, 1, false)]
    );
    assert!(
        worst < 0.25 && rms < 0.04,
        "largest error {worst:.4}, RMS {rms:.4}"
    );
    // The book's surfaces: high at 21, dipping to about −0.3…−0.6 below 20 against a 10.
    let at = |sum, dealer, ace| v[blackjack::encode(sum, dealer, ace)];
    for dealer in 1..=10 {
        assert!(
            at(21, dealer, false) > 0.6 && at(20, dealer, false) > 0.1,
            "dealer {dealer}"
        );
        for sum in 12..=19 {
            assert!(
                at(sum, dealer, false) < 0.0,
                "sticking only on 20 loses from {sum}"
            );
        }
    }
    let v13 = at(13, 10, false);
    assert!((-0.7..-0.3).contains(&v13), "V(13, dealer 10) = {v13}");
    // With a usable ace a hit can never bust, so the same sums are worth more.
    assert!(at(13, 10, true) > v13);
}

/// The optimal policy by value iteration on the table: for each state, Q*(s, stick) and
/// Q*(s, hit).
fn optimal_q() -> Vec<[f64; 2]> {
    let m = blackjack::model();
    let mut v = vec![0.0; m.n_states()];
    for _ in 0..32 {
        for s in 0..m.n_states() {
            v[s] = m.backup(s, 0, 1.0, &v).max(m.backup(s, 1, 1.0, &v));
        }
    }
    (0..m.n_states())
        .map(|s| [m.backup(s, 0, 1.0, &v), m.backup(s, 1, 1.0, &v)])
        .collect()
}

/// Figure 5.2: Monte Carlo ES with exploring starts, 500,000 episodes, learns the optimal
/// policy wherever the two actions' values differ clearly.
///
/// Tolerance: where |Q*(s, stick) − Q*(s, hit)| > 0.05 the two averages, each of thousands of
/// returns with standard error under 0.03, order correctly; closer calls (16 against a 10
/// differs by 0.004) are left to chance, so the test asks for 90% of all 200 states.
#[test]
fn figure_5_2_monte_carlo_es_finds_the_optimal_policy() {
    let q_star = optimal_q();
    let states = mc_td::scored_states(&blackjack_info(&[]));
    let mut s = session(
        "Blackjack-v1",
        &[("sab", "false"), ("exploring_starts", "true")],
        "mc-es",
        &[],
        102,
    );
    s.run_episodes(500_000).unwrap();
    let view = s.agent_mut().inspect(&Obs::Discrete(0));
    let q = view.q_table.unwrap();
    let learned = |st: usize| usize::from(q[2 * st + 1] > q[2 * st]);
    let best = |st: usize| usize::from(q_star[st][1] > q_star[st][0]);
    let agree = states.iter().filter(|&&st| learned(st) == best(st)).count();
    let clear: Vec<usize> = states
        .iter()
        .copied()
        .filter(|&st| (q_star[st][0] - q_star[st][1]).abs() > 0.05)
        .collect();
    let wrong: Vec<_> = clear
        .iter()
        .filter(|&&st| learned(st) != best(st))
        .map(|&st| blackjack::decode(st))
        .collect();
    eprintln!("fig5.2 agree {agree} clear {} wrong {wrong:?}", clear.len());
    assert!(wrong.is_empty(), "wrong on clear states {wrong:?}");
    assert!(agree >= 180, "agrees on {agree} of 200 states");
    // The book's figure: always stick on 20, hit a usable-ace 17, stick on a hard 13 against a
    // 4–6 and hit it against a 7–A (against a 2 or 3 the two actions differ by under 0.05).
    let enc = blackjack::encode;
    for dealer in 1..=10 {
        assert_eq!(learned(enc(20, dealer, false)), 0);
        assert_eq!(learned(enc(20, dealer, true)), 0);
        assert_eq!(learned(enc(17, dealer, true)), 1);
        if !(2..=3).contains(&dealer) {
            let hit13 = usize::from(dealer == 1 || dealer >= 7);
            assert_eq!(learned(enc(13, dealer, false)), hit13, "13 against {dealer}");
        }
    }
}

/// The mean over `runs` runs of the RMS error after each of `episodes` episodes.
fn rms_curve(agent: &str, alpha: f64, runs: std::ops::Range<u64>, episodes: usize) -> Vec<f64> {
    let mut curve = vec![0.0; episodes];
    let n = runs.end - runs.start;
    for seed in runs {
        let a = alpha.to_string();
        let mut s = session("RandomWalk-5", &[], agent, &[("alpha", a.as_str())], seed);
        s.keep_all_episodes();
        s.run_episodes(episodes).unwrap();
        for (c, record) in curve.iter_mut().zip(s.metrics().recent()) {
            let metric = record.metric.expect("the walk measures every episode");
            assert_eq!(metric.name, "rms_error");
            let rms = metric.value;
            *c += rms / n as f64;
        }
    }
    curve
}

/// Example 6.2 (left): TD(0) with α = 0.1, after 100 episodes, is near the true values
/// 1/6 … 5/6. A single run's estimates keep fluctuating by about √(α/2)·0.3 ≈ 0.07 with a
/// constant α, so the check allows 0.2 per state and 0.12 RMS.
#[test]
fn example_6_2_td_after_100_episodes() {
    let truth = [1.0, 2.0, 3.0, 4.0, 5.0].map(|i| i / 6.0);
    let mut s = session("RandomWalk-5", &[], "td0", &[], 103);
    s.run_episodes(100).unwrap();
    let v = values(s.agent_mut());
    let errors: Vec<f64> = (1..=5).map(|i| (v[i] - truth[i - 1]).abs()).collect();
    let rms = (errors.iter().map(|e| e * e).sum::<f64>() / 5.0).sqrt();
    eprintln!("ex6.2 rms {rms:.4} {v:?}");
    assert!(errors.iter().all(|&e| e < 0.2) && rms < 0.12, "{v:?}");
}

/// Figure 6.2 (right): averaged over 100 runs, TD(0)'s RMS error falls below constant-α
/// MC's for the book's step sizes. Averages of 100 runs have standard errors near 0.005 at
/// these RMS levels (about 0.05 spread per run), and the gaps asserted are several times
/// that: over the 100 episodes, every TD curve's mean lies below every MC curve's, and at
/// the last episode the best TD (α = 0.05) beats the best MC.
#[test]
fn figure_6_2_td_beats_mc_on_the_random_walk() {
    let runs = 1000..1100;
    let td: Vec<Vec<f64>> = [0.05, 0.1, 0.15]
        .iter()
        .map(|&a| rms_curve("td0", a, runs.clone(), 100))
        .collect();
    let mc: Vec<Vec<f64>> = [0.01, 0.02, 0.03, 0.04]
        .iter()
        .map(|&a| rms_curve("mc-prediction", a, runs.clone(), 100))
        .collect();
    let mean = |c: &Vec<f64>| c.iter().sum::<f64>() / c.len() as f64;
    eprintln!(
        "fig6.2 td means {:?} ends {:?}",
        td.iter().map(mean).collect::<Vec<_>>(),
        td.iter().map(|c| c[99]).collect::<Vec<_>>()
    );
    eprintln!(
        "fig6.2 mc means {:?} ends {:?}",
        mc.iter().map(mean).collect::<Vec<_>>(),
        mc.iter().map(|c| c[99]).collect::<Vec<_>>()
    );
    let worst_td = td.iter().map(mean).fold(0.0, f64::max);
    let best_mc = mc.iter().map(mean).fold(f64::INFINITY, f64::min);
    assert!(
        worst_td < best_mc,
        "TD curves' means up to {worst_td:.4}, MC's from {best_mc:.4}"
    );
    let last = |c: &Vec<f64>| *c.last().unwrap();
    let best_td_end = td.iter().map(last).fold(f64::INFINITY, f64::min);
    let best_mc_end = mc.iter().map(last).fold(f64::INFINITY, f64::min);
    assert!(
        best_td_end + 0.01 < best_mc_end,
        "after 100 episodes TD {best_td_end:.4}, MC {best_mc_end:.4}"
    );
    // Both start from V = 0.5 everywhere: RMS √(mean((0.5 − i/6)²)) ≈ 0.236 before learning.
    assert!(td.iter().chain(&mc).all(|c| c[0] < 0.24));
}
