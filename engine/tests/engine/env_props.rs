//! Properties every environment keeps: well-formed tables, resets from the start
//! distribution, determinism under a seed, and no stepping past the end of an episode.

use proptest::prelude::*;
use rltutor_engine::rl::env::{Env, EnvError, Obs};
use rltutor_engine::rl::envs;
use rltutor_engine::rl::tabular::TabularModel;

fn args(pairs: &[(&str, &str)]) -> Vec<(String, String)> {
    pairs
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

/// Every registered configuration worth telling apart.
fn configurations() -> Vec<(&'static str, Vec<(String, String)>)> {
    vec![
        ("CartPole-v1", vec![]),
        ("CartPole-v0", vec![]),
        ("FrozenLake-v1", args(&[("map_name", "4x4")])),
        (
            "FrozenLake-v1",
            args(&[("map_name", "4x4"), ("is_slippery", "false")]),
        ),
        ("FrozenLake-v1", args(&[("map_name", "8x8")])),
        (
            "FrozenLake-v1",
            args(&[("map_name", "8x8"), ("is_slippery", "false")]),
        ),
        ("FrozenLake-v1", args(&[("desc", "SFH,FFG")])),
        ("FrozenLake8x8-v1", vec![]),
        ("Taxi-v3", vec![]),
        ("GridWorld-4x3", vec![]),
        ("GridWorld-4x3", args(&[("noise", "0")])),
        (
            "GridWorld-4x3",
            args(&[("noise", "0.5"), ("living_reward", "-1")]),
        ),
        ("GridWorld-4x4", vec![]),
        ("DiceGame", vec![]),
    ]
}

fn make(index: usize) -> Box<dyn Env> {
    let configs = configurations();
    let (id, args) = &configs[index % configs.len()];
    envs::make(id, args).unwrap()
}

fn assert_well_formed(model: &TabularModel, what: &str) {
    let n = model.n_states();
    for s in 0..n {
        for a in 0..model.n_actions() {
            let outcomes = model.outcomes(s, a);
            assert!(!outcomes.is_empty(), "{what}: P[{s}][{a}] is empty");
            let total: f64 = outcomes.iter().map(|t| t.prob).sum();
            assert!((total - 1.0).abs() < 1e-12, "{what}: P[{s}][{a}] sums to {total}");
            for t in outcomes {
                assert!(
                    t.prob >= 0.0 && t.next < n && t.reward.is_finite(),
                    "{what}: P[{s}][{a}] has {t:?}"
                );
            }
        }
    }
    let start: f64 = model.initial_distribution().iter().map(|(_, p)| p).sum();
    assert!(
        (start - 1.0).abs() < 1e-12,
        "{what}: start distribution sums to {start}"
    );
    assert!(
        model
            .initial_distribution()
            .iter()
            .all(|&(s, p)| s < n && p > 0.0)
    );
}

#[test]
fn every_table_is_a_distribution_over_valid_states() {
    let mut tabular = 0;
    for (index, (id, args)) in configurations().iter().enumerate() {
        let env = make(index);
        if let Some(model) = env.tabular() {
            assert_well_formed(model, &format!("{id} {args:?}"));
            assert_eq!(model.n_actions(), env.n_actions());
            assert_eq!(Some(model.n_states()), env.observation_space().n_states());
            tabular += 1;
        }
    }
    assert_eq!(tabular, 12);
}

/// A random valid FrozenLake map: tiles F/H, one S and one G on distinct cells.
fn lake_map() -> impl Strategy<Value = String> {
    (1usize..6, 2usize..6)
        .prop_flat_map(|(nrow, ncol)| {
            let n = nrow * ncol;
            (
                Just(ncol),
                proptest::collection::vec(prop::bool::weighted(0.3), n),
                0..n,
                0..n - 1,
            )
        })
        .prop_map(|(ncol, holes, start, goal)| {
            let goal = if goal >= start { goal + 1 } else { goal };
            let tiles: Vec<char> = holes
                .iter()
                .enumerate()
                .map(|(i, &hole)| match i {
                    i if i == start => 'S',
                    i if i == goal => 'G',
                    _ if hole => 'H',
                    _ => 'F',
                })
                .collect();
            tiles
                .chunks(ncol)
                .map(|row| row.iter().collect::<String>())
                .collect::<Vec<_>>()
                .join(",")
        })
}

fn run_episode(env: &mut dyn Env, seed: u64, actions: &[usize]) -> Vec<(Obs, f64, bool, bool)> {
    let mut out = vec![(env.reset(Some(seed)), 0.0, false, false)];
    for &a in actions.iter().cycle().take(10_000) {
        let step = env.step(a % env.n_actions()).unwrap();
        out.push((step.obs, step.reward, step.terminated, step.truncated));
        if step.done() {
            break;
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn custom_lakes_have_well_formed_tables(desc in lake_map(), slippery in any::<bool>()) {
        let env = envs::make("FrozenLake-v1", &args(&[("desc", &desc), ("is_slippery", &slippery.to_string())])).unwrap();
        assert_well_formed(env.tabular().unwrap(), &desc);
    }

    #[test]
    fn noisy_grid_worlds_have_well_formed_tables(noise in 0.0f64..1.0, living in -2.0f64..2.0) {
        let env = envs::make("GridWorld-4x3", &args(&[("noise", &noise.to_string()), ("living_reward", &living.to_string())])).unwrap();
        assert_well_formed(env.tabular().unwrap(), &format!("noise {noise}"));
    }

    #[test]
    fn resets_come_from_the_start_distribution(index in 0usize..14, seed in any::<u64>()) {
        let mut env = make(index);
        for k in 0..5 {
            let obs = env.reset(if k == 0 { Some(seed) } else { None });
            match (env.tabular(), obs) {
                (Some(model), Obs::Discrete(s)) => {
                    prop_assert!(model.initial_distribution().iter().any(|&(start, _)| start == s), "{} reset to {s}", env.id());
                }
                (None, Obs::Vector(v)) => {
                    prop_assert_eq!(v.as_slice().len(), 4);
                    prop_assert!(v.as_slice().iter().all(|x| (-0.05..0.05).contains(x)), "{:?}", v);
                }
                other => prop_assert!(false, "unexpected {other:?}"),
            }
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_trajectory(
        index in 0usize..14,
        seed in any::<u64>(),
        actions in proptest::collection::vec(0usize..6, 1..60),
    ) {
        let mut first = make(index);
        let mut second = make(index);
        // Stepping the second one first must not matter: the seed resets the stream.
        run_episode(second.as_mut(), seed.wrapping_add(1), &actions);
        let a = run_episode(first.as_mut(), seed, &actions);
        let b = run_episode(second.as_mut(), seed, &actions);
        prop_assert_eq!(a, b);
    }

    #[test]
    fn stepping_after_the_end_is_an_error(index in 0usize..14, seed in any::<u64>(), actions in proptest::collection::vec(0usize..6, 1..20)) {
        let mut env = make(index);
        env.reset(Some(seed));
        let mut ended = false;
        for &a in actions.iter().cycle().take(100_000) {
            if env.step(a % env.n_actions()).unwrap().done() {
                ended = true;
                break;
            }
        }
        prop_assert!(ended, "{} never ended", env.id());
        prop_assert_eq!(env.step(0), Err(EnvError::EpisodeOver));
        // Until a reset.
        env.reset(None);
        prop_assert!(env.step(0).is_ok());
    }

    #[test]
    fn set_state_clears_the_last_action(index in 0usize..14, action in 0usize..6) {
        let mut env = make(index);
        let start = env.reset(Some(3));
        env.set_last_action(Some(action % env.n_actions()));
        env.set_state(start).unwrap();
        let cleared = env.ansi();
        env.set_last_action(None);
        prop_assert_eq!(cleared, env.ansi());
    }
}
