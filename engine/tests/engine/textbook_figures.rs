//! The textbook's figures reproduced from many runs (`train::figures`, the comparison
//! engine's runs), checked against Sutton & Barto (2nd ed., 2018). Seeds from 10,000: the
//! settings are the book's, not tuned; the ranges were looked at on seeds 0–999 first.
//!
//! Tolerances: a bandit figure's "after 1,000 steps" value is read here as the mean over
//! steps 901–1,000 and over the runs; between runs it varies by about 0.5 (the best arm's
//! q* varies), so its standard error over 1,000–2,000 runs is about 0.015 (0.01 for a
//! fraction), and the ranges below allow that several times over plus the width of a line
//! read off the book's plots.

use rltutor_engine::train::compare::{Control, Plan, train_runs};
use rltutor_engine::train::figures::{ArmMeans, figures};

const FIRST_SEED: u64 = 10_000;

/// The figure's per-arm means over `runs` runs per arm.
fn reproduce(id: &str, runs: u64) -> Vec<ArmMeans> {
    let figure = figures(runs, FIRST_SEED)
        .into_iter()
        .find(|f| f.id == id)
        .expect("a figure with that id");
    let plan: &Plan = &figure.plan;
    let indices: Vec<usize> = (0..plan.total_runs()).collect();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let results = train_runs(plan, &indices, threads, &Control::default())
        .unwrap()
        .unwrap();
    rltutor_engine::train::figures::arm_means(plan, &results)
}

/// Steps 901–1,000.
fn at_end(series: &[f64]) -> f64 {
    ArmMeans::between(series, 901, 1000)
}

fn within(what: &str, value: f64, low: f64, high: f64) {
    assert!(
        (low..=high).contains(&value),
        "{what}: {value:.3} is outside [{low}, {high}]"
    );
}

/// Figure 2.2: ε = 0.1 ends near 1.35–1.4 average reward and 80% optimal; greedy near 1
/// and a third optimal; ε = 0.01 between them (and still climbing).
#[test]
fn figure_2_2_epsilon_greedy_on_the_testbed() {
    let arms = reproduce("2.2", 2000);
    let (greedy, small, big) = (&arms[0], &arms[1], &arms[2]);
    within("ε=0.1 average reward", at_end(&big.returns), 1.30, 1.45);
    within("ε=0.01 average reward", at_end(&small.returns), 1.20, 1.37);
    within("greedy average reward", at_end(&greedy.returns), 0.90, 1.10);
    within("ε=0.1 % optimal", at_end(&big.metric), 0.75, 0.85);
    within("ε=0.01 % optimal", at_end(&small.metric), 0.48, 0.65);
    within("greedy % optimal", at_end(&greedy.metric), 0.28, 0.42);
    // Greedy starts faster (it exploits from the first pulls) and is overtaken.
    assert!(ArmMeans::between(&greedy.returns, 1, 20) >= ArmMeans::between(&big.returns, 1, 20) - 0.05);
}

/// Figure 2.3: optimistic greedy (Q1 = 5) explores every arm in its first pulls, so it
/// starts worse, then ends above realistic ε-greedy in % optimal action.
#[test]
fn figure_2_3_optimistic_initial_values() {
    let arms = reproduce("2.3", 1000);
    let (optimistic, realistic) = (&arms[0], &arms[1]);
    let early = |a: &ArmMeans| ArmMeans::between(&a.metric, 1, 10);
    assert!(
        early(optimistic) < early(realistic),
        "{} vs {}",
        early(optimistic),
        early(realistic)
    );
    // In its first ten pulls it tries each of the ten arms once (all look worse than 5 once pulled).
    within("optimistic % optimal, steps 1–10", early(optimistic), 0.08, 0.12);
    let gap = at_end(&optimistic.metric) - at_end(&realistic.metric);
    within("optimistic % optimal", at_end(&optimistic.metric), 0.80, 0.92);
    assert!(gap >= 0.04, "optimistic ends only {gap:.3} above realistic");
}

/// Figure 2.4: UCB (c = 2) ends above ε-greedy (ε = 0.1) in average reward, with the
/// spike at step 11 (Exercise 2.8): after trying each arm once it pulls the best-looking.
#[test]
fn figure_2_4_upper_confidence_bound() {
    let arms = reproduce("2.4", 1000);
    let (ucb, greedy) = (&arms[0], &arms[1]);
    within("UCB average reward", at_end(&ucb.returns), 1.40, 1.58);
    assert!(at_end(&ucb.returns) >= at_end(&greedy.returns) + 0.05);
    let spike = ucb.returns[10];
    assert!(
        spike > ucb.returns[9] + 0.5 && spike > ucb.returns[12],
        "step 11: {spike:.3}"
    );
}

/// Figure 2.5: with q* around +4, the gradient bandit with the baseline finds the best arm
/// far more often than without (about 80% vs 50% at α = 0.1, 70% vs 30% at α = 0.4).
#[test]
fn figure_2_5_gradient_bandit_baseline() {
    let arms = reproduce("2.5", 1000);
    let end: Vec<f64> = arms.iter().map(|a| at_end(&a.metric)).collect();
    within("α=0.1 with baseline", end[0], 0.75, 0.90);
    within("α=0.4 with baseline", end[1], 0.62, 0.80);
    within("α=0.1 without", end[2], 0.40, 0.60);
    within("α=0.4 without", end[3], 0.18, 0.35);
    assert!(end[0] > end[2] + 0.2 && end[1] > end[3] + 0.2, "{end:?}");
}

/// Figure 6.4: with ε = 0.1, SARSA's online sum of rewards per episode ends near −25 and
/// Q-learning's near −50 (Q-learning walks the edge and falls off when it explores).
#[test]
fn figure_6_4_sarsa_above_q_learning_online() {
    let arms = reproduce("6.4", 100);
    let tail = |a: &ArmMeans| ArmMeans::between(&a.returns, 401, 500);
    let (sarsa, q, expected) = (tail(&arms[0]), tail(&arms[1]), tail(&arms[2]));
    within("SARSA, episodes 401–500", sarsa, -35.0, -18.0);
    within("Q-learning, episodes 401–500", q, -62.0, -40.0);
    assert!(sarsa > q + 10.0, "SARSA {sarsa:.1} vs Q-learning {q:.1}");
    // Expected SARSA (§6.6) does at least as well as SARSA online.
    assert!(
        expected >= sarsa - 2.0,
        "Expected SARSA {expected:.1} vs SARSA {sarsa:.1}"
    );
}

/// The greedy path from the start after 500 episodes (at most 50 steps): its states.
fn greedy_path(agent: &str, seed: u64) -> Vec<usize> {
    let mut session = crate::support::session("CliffWalking-v1", agent, &[], seed);
    session.run_episodes(500).unwrap();
    let mut env = session.env().clone_box();
    let mut rng = rltutor_engine::rl::seeding::stream(seed, "ties");
    let mut obs = env.reset(Some(0));
    let mut path = vec![36];
    for _ in 0..50 {
        let step = env
            .step(session.agent_mut().greedy_action(&obs, &mut rng))
            .unwrap();
        obs = step.obs;
        path.push(obs.as_discrete().unwrap());
        if step.terminated {
            break;
        }
    }
    path
}

/// Figure 6.4's paths: Q-learning's greedy path is the optimal one along the cliff's edge
/// (13 steps on row 2); SARSA's keeps away from the edge (the safe path, longer).
#[test]
fn figure_6_4_paths_optimal_and_safe() {
    let seeds = FIRST_SEED..FIRST_SEED + 20;
    let edge = |path: &[usize]| path.iter().filter(|&&s| (24..36).contains(&s)).count();
    let optimal = seeds
        .clone()
        .filter(|&seed| {
            let path = greedy_path("q-learning", seed);
            path.len() == 14 && path.last() == Some(&47) && edge(&path) == 12
        })
        .count();
    assert!(
        optimal >= 18,
        "Q-learning's greedy path is the edge in {optimal} of 20 runs"
    );
    let safe = seeds
        .filter(|&seed| {
            let path = greedy_path("sarsa", seed);
            path.last() == Some(&47) && edge(&path) <= 2 && path.len() > 14
        })
        .count();
    assert!(
        safe >= 15,
        "SARSA's greedy path is a safe one in {safe} of 20 runs"
    );
}

/// Figure 6.5 (Example 6.7): the share of runs whose first action from A went left, per
/// episode, Q-learning against Double Q-learning over 2,000 runs each.
///
/// Q-learning's target from A is max_b Q(B, b): B's untried actions sit at 0 and the tried
/// ones scatter around −0.1, so the max is above the truth and Q(A, Left) rises above
/// Q(A, Right) = 0; the greedy choice goes left on almost every run until B's estimates
/// settle (the peak is near the ε-greedy cap of 95 %), then declines. Double Q-learning
/// values B's best action with the other table and stays near the optimal 5 % after its
/// start from the coin toss of equal values (50 %). An independent Python simulation of the
/// book's algorithm (1,000 runs) gave the same shape: a peak of 0.95 near episode 18,
/// 0.12 over episodes 251–300 for Q-learning, 0.07 for Double Q. The book's plot peaks
/// lower (about 75 %); what it shares with ours, and what is asserted, is the shape.
///
/// Tolerances, set on seeds 0–1,999 (which measured 0.495 and 0.495 at episode 1; 0.930
/// and 0.313 over episodes 11–30; 0.124 and 0.069 over 251–300; a peak of 0.955) and
/// checked here on seeds 10,000–11,999: a fraction over 2,000 runs has a standard error of
/// at most 0.011 per episode and less over a window of episodes (the runs of a window are
/// correlated, so not √20 less), so each range is about five standard errors wide.
#[test]
fn figure_6_5_double_q_removes_the_maximisation_bias() {
    let arms = reproduce("6.5", 2000);
    let (q, double) = (&arms[0].metric, &arms[1].metric);
    assert_eq!((q.len(), double.len()), (300, 300), "one measure per episode");
    let window = |m: &[f64], from, to| ArmMeans::between(m, from, to);
    // Both start from equal values: a coin toss between Left and Right.
    within("Q-learning, episode 1", q[0], 0.45, 0.55);
    within("Double Q, episode 1", double[0], 0.45, 0.55);
    // Q-learning's peak: episodes 11–30 go left far above the optimal 5 %, Double Q's
    // already falling.
    within("Q-learning, episodes 11–30", window(q, 11, 30), 0.88, 0.95);
    within("Double Q, episodes 11–30", window(double, 11, 30), 0.26, 0.37);
    // The end: Double Q near 5 %, Q-learning still above it.
    within("Q-learning, episodes 251–300", window(q, 251, 300), 0.10, 0.15);
    within(
        "Double Q, episodes 251–300",
        window(double, 251, 300),
        0.055,
        0.085,
    );
    let qmax = q.iter().copied().fold(0.0, f64::max);
    within("Q-learning's peak", qmax, 0.92, 0.98);
    assert!(
        (0..300).all(|e| q[e] >= double[e] - 0.03),
        "Q-learning goes left at least as often as Double Q in every episode"
    );
}
