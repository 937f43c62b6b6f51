//! MaxBias (Sutton & Barto 2nd ed., Example 6.7): its table, its legal actions per state,
//! B's rewards, and the tabular agents acting, maximising and averaging over the legal
//! actions only. Figure 6.5 itself is in `textbook_figures.rs`.

use rltutor_engine::rl::agents::{self, EnvInfo};
use rltutor_engine::rl::env::{Env, EnvError, Obs};
use rltutor_engine::rl::envs::{self, max_bias};
use rltutor_engine::train::ground_truth::q_star;
use rltutor_engine::train::metrics::episode_metric;

fn make(actions: &str) -> Box<dyn Env> {
    envs::make("MaxBias", &crate::support::pairs(&[("actions", actions)])).unwrap()
}

#[test]
fn a_allows_two_actions_and_b_its_k() {
    let env = make("10");
    assert_eq!(env.n_actions(), 10);
    assert_eq!(env.legal_actions(), Some(&[10, 10, 2, 10][..]));
    assert_eq!(&env.action_names()[..3], &["Left", "Right", "B2"]);
    let one = make("1");
    assert_eq!(
        (one.n_actions(), one.legal_actions()),
        (2, Some(&[2, 1, 2, 2][..]))
    );
    // Q* from the table of expected rewards: right is optimal from A.
    let q = q_star(env.tabular().unwrap(), 1.0).unwrap();
    let at = |s: usize, a: usize| q[s * 10 + a];
    assert_eq!(at(max_bias::A, max_bias::RIGHT), 0.0);
    assert!((at(max_bias::A, max_bias::LEFT) + 0.1).abs() < 1e-12);
    assert!((0..10).all(|b| (at(max_bias::B, b) + 0.1).abs() < 1e-12));
}

#[test]
fn an_illegal_action_is_refused_with_the_legal_ones_named() {
    let mut env = make("10");
    env.reset(Some(0));
    let err = env.step(2).unwrap_err();
    assert!(
        matches!(err, EnvError::IllegalAction { action: 2, .. }),
        "{err:?}"
    );
    let text = err.to_string();
    assert!(
        text.contains("state A") && text.contains("0 Left, 1 Right"),
        "{text}"
    );
    // Refused: nothing moved, and the episode goes on.
    assert_eq!(env.state(), Obs::Discrete(max_bias::A));
    let step = env.step(max_bias::LEFT).unwrap();
    assert_eq!(
        (step.obs, step.reward, step.terminated),
        (Obs::Discrete(max_bias::B), 0.0, false)
    );
    let step = env.step(9).unwrap();
    assert!(step.terminated && step.obs == Obs::Discrete(max_bias::LEFT_END));
    // Out of every state's range: the usual refusal.
    env.reset(None);
    assert!(matches!(env.step(10), Err(EnvError::InvalidAction { .. })));
}

#[test]
fn every_other_environment_allows_every_action_everywhere() {
    for entry in envs::entries().iter().filter(|e| e.id != "MaxBias") {
        let env = envs::make(entry.id, &[]).unwrap();
        assert_eq!(env.legal_actions(), None, "{}", entry.id);
        assert_eq!(EnvInfo::of(env.as_ref()).legal_actions, None, "{}", entry.id);
    }
}

/// B's rewards are N(−0.1, 1): over 40,000 draws the mean's standard error is 0.005 and
/// the variance's about 0.007; the bounds are 4 of each.
#[test]
fn b_pays_normal_rewards_around_minus_a_tenth() {
    let mut env = make("10");
    env.reset(Some(7));
    let n = 40_000;
    let rewards: Vec<f64> = (0..n)
        .map(|i| {
            env.reset(None);
            env.step(max_bias::LEFT).unwrap();
            env.step(i % 10).unwrap().reward
        })
        .collect();
    let mean = rewards.iter().sum::<f64>() / n as f64;
    let var = rewards.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    assert!((mean + 0.1).abs() < 0.02, "mean {mean}");
    assert!((var - 1.0).abs() < 0.03, "variance {var}");
}

/// The measure: 1 when the first action from A went left.
#[test]
fn the_measure_is_whether_the_first_action_from_a_went_left() {
    let mut env = make("10");
    let mut agent = agents::make("random", &EnvInfo::of(env.as_ref()), &[], 0).unwrap();
    env.reset(Some(1));
    assert_eq!(
        episode_metric(env.as_ref(), agent.as_mut()),
        None,
        "no action yet"
    );
    env.step(max_bias::LEFT).unwrap();
    env.step(3).unwrap();
    let left = episode_metric(env.as_ref(), agent.as_mut()).unwrap();
    assert_eq!((left.name, left.value), ("left", 1.0));
    env.reset(None);
    env.step(max_bias::RIGHT).unwrap();
    assert_eq!(episode_metric(env.as_ref(), agent.as_mut()).unwrap().value, 0.0);
}

/// Each tabular agent trains 300 episodes without one illegal action (a refused step
/// would fail `play_episodes`' unwrap), its greedy choice in A is Left or Right, and it
/// shows only those two there.
#[test]
fn the_tabular_agents_act_and_learn_over_the_legal_actions_only() {
    for kind in [
        "q-learning",
        "sarsa",
        "expected-sarsa",
        "double-q-learning",
        "random",
    ] {
        let mut env = make("10");
        let mut agent = agents::make(kind, &EnvInfo::of(env.as_ref()), &[], 3).unwrap();
        let actions = crate::support::play_episodes(agent.as_mut(), env.as_mut(), 300);
        assert!(actions.iter().any(|&a| a >= 2), "{kind} never acted in B");
        let mut rng = rltutor_engine::rl::seeding::stream(3, "greedy");
        let a = Obs::Discrete(max_bias::A);
        assert!((0..100).all(|_| agent.greedy_action(&a, &mut rng) < 2), "{kind}");
        let view = agent.inspect(&a);
        let probs = view.probabilities.unwrap();
        assert_eq!(probs.len(), 2, "{kind}: {probs:?}");
        assert!(view.q_values.is_none_or(|q| q.len() == 2), "{kind}");
        assert!(
            (probs.iter().sum::<f64>() - 1.0).abs() < 1e-12,
            "{kind}: {probs:?}"
        );
        if kind != "random" {
            // ε = 0.1 over two actions: the worse one keeps 0.05.
            assert!(
                probs.iter().any(|&p| (p - 0.05).abs() < 1e-12),
                "{kind}: {probs:?}"
            );
        }
    }
}
