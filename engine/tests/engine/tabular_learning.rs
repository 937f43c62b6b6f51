//! The learning targets of the tabular agents with their default hyperparameters and
//! default budgets (through the library, for speed).

use rltutor_engine::rl::agents::TrainingBudget;
use rltutor_engine::train::EvalResult;

fn train(env: &str, agent: &str, seed: u64, eval_episodes: usize) -> (TrainingBudget, EvalResult) {
    let mut session = crate::support::session(env, agent, &[], seed);
    let budget = session.default_budget();
    match budget {
        TrainingBudget::Episodes(n) => session.run_episodes(n).unwrap(),
        TrainingBudget::Steps(n) => session.run_steps(n).unwrap(),
    }
    (budget, session.evaluate(eval_episodes))
}

/// Taxi solved (a greedy mean of at least 7.7 over 1,000 episodes) on seeds 0–4.
fn assert_solves_taxi_for_every_seed(agent: &str) {
    for seed in 0..5 {
        let mean = train("Taxi-v3", agent, seed, 1000).1.mean_return;
        assert!(mean >= 7.7, "seed {seed}: greedy mean {mean}");
    }
}

#[test]
fn q_learning_solves_taxi_for_every_seed() {
    assert_solves_taxi_for_every_seed("q-learning");
}

#[test]
fn q_learning_reaches_near_optimal_success_on_slippery_frozenlake() {
    let successes: Vec<f64> = (0..5)
        .map(|seed| train("FrozenLake-v1", "q-learning", seed, 1000).1.success_rate)
        .collect();
    let good = successes.iter().filter(|&&s| s >= 0.70).count();
    assert!(good >= 4, "greedy success rates {successes:?}");
}

#[test]
fn bucketed_q_learning_balances_cartpole_v0_within_300_episodes() {
    let mut means = Vec::new();
    for seed in 0..5 {
        let (budget, eval) = train("CartPole-v0", "q-learning", seed, 100);
        assert!(matches!(budget, TrainingBudget::Episodes(n) if n <= 300));
        means.push(eval.mean_return);
    }
    assert!(
        means.iter().filter(|&&m| m >= 195.0).count() >= 4,
        "greedy means {means:?}"
    );
}

/// SARSA's Taxi defaults reach the same 7.7 over 1,000 greedy episodes (they solved 100
/// of the fresh seeds 14000–14099; BENCHMARKS.md, "Defaults over seeds").
#[test]
fn sarsa_solves_taxi_for_every_seed() {
    assert_solves_taxi_for_every_seed("sarsa");
}

/// SARSA on the slippery lake: the on-policy rule gets the long schedule (60,000 episodes,
/// ε cooling to 0.01 by episode ~46,000), so its greedy policy reaches the optimal one's
/// success (it solved 100 of the fresh seeds 14000–14099).
#[test]
fn sarsa_reaches_near_optimal_success_on_slippery_frozenlake() {
    let successes: Vec<f64> = (0..5)
        .map(|seed| {
            let (budget, eval) = train("FrozenLake-v1", "sarsa", seed, 1000);
            assert!(matches!(budget, TrainingBudget::Episodes(60_000)), "{budget:?}");
            eval.success_rate
        })
        .collect();
    assert!(
        successes.iter().all(|&s| s >= 0.70),
        "greedy success rates {successes:?}"
    );
}
