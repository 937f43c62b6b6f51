//! CliffWalking-v1 against Gymnasium 1.4.0 (tests/fixtures/gymnasium/cliffwalking_v1.json:
//! the table and three renders), the bandit testbed's statistics (S&B §2.3), and the bandit
//! agent's and the new tabular rules' updates worked by hand.

use crate::support::fixtures::gymnasium as fixture;
use rltutor_engine::rl::agents::{self, EnvInfo, Experience};
use rltutor_engine::rl::env::{Env, Obs};
use rltutor_engine::rl::envs::{self, bandit::Bandit, cliff_walking::CliffWalking};
use rltutor_engine::train::metrics::episode_metric;

fn pairs(items: &[(&str, &str)]) -> Vec<(String, String)> {
    crate::support::pairs(items)
}

#[test]
fn cliff_table_is_gymnasiums_entry_for_entry() {
    let want = fixture("cliffwalking_v1.json");
    let env = envs::make("CliffWalking-v1", &[]).unwrap();
    let model = env.tabular().unwrap();
    assert_eq!((model.n_states(), model.n_actions()), (48, 4));
    let p = want["P"].as_object().unwrap();
    assert_eq!(p.len(), 48);
    for s in 0..48 {
        for a in 0..4 {
            let entries = p[&s.to_string()][&a.to_string()].as_array().unwrap();
            let ours = model.outcomes(s, a);
            assert_eq!(ours.len(), entries.len(), "P[{s}][{a}]");
            for (o, w) in ours.iter().zip(entries) {
                assert_eq!(o.prob, w[0].as_f64().unwrap(), "P[{s}][{a}]");
                assert_eq!(o.next as u64, w[1].as_u64().unwrap(), "P[{s}][{a}]");
                assert_eq!(o.reward, w[2].as_f64().unwrap(), "P[{s}][{a}]");
                assert_eq!(o.terminated, w[3].as_bool().unwrap(), "P[{s}][{a}]");
            }
        }
    }
}

#[test]
fn cliff_renders_and_resets_as_gymnasium() {
    let want = fixture("cliffwalking_v1.json");
    let mut env = envs::make("CliffWalking-v1", &[]).unwrap();
    assert_eq!(env.reset(Some(7)), Obs::Discrete(36));
    assert_eq!(env.action_names(), ["Up", "Right", "Down", "Left"]);
    for render in want["renders"].as_array().unwrap() {
        let state = render["state"].as_u64().unwrap() as usize;
        env.set_state(Obs::Discrete(state)).unwrap();
        assert_eq!(env.ansi(), render["ansi"].as_str().unwrap(), "state {state}");
    }
    // Into the cliff: −100, back to the start, the episode goes on.
    env.reset(Some(0));
    let step = env.step(1).unwrap();
    assert_eq!(
        (step.obs, step.reward, step.terminated),
        (Obs::Discrete(36), -100.0, false)
    );
    // Down from above the goal: −1 and terminated.
    env.set_state(Obs::Discrete(35)).unwrap();
    let step = env.step(2).unwrap();
    assert_eq!(
        (step.obs, step.reward, step.terminated),
        (Obs::Discrete(47), -1.0, true)
    );
    assert!(env.is_success(&step));
    assert_eq!(env.max_episode_steps(), None);
}

/// Gymnasium's slippery rule: the moves `(a−1) mod 4, a, (a+1) mod 4`, each `1/3`.
#[test]
fn slippery_cliff_spreads_each_move_over_three_directions() {
    let env = CliffWalking::cliff("CliffWalking-v1", true);
    let model = env.tabular().unwrap();
    // From state 13 (row 1, col 1), Up: Left (12), Up (1), Right (14).
    let next: Vec<usize> = model.outcomes(13, 0).iter().map(|t| t.next).collect();
    assert_eq!(next, [12, 1, 14]);
    assert!(model.outcomes(13, 0).iter().all(|t| t.prob == 1.0 / 3.0));
    // From the start, Right slips Up (24) or Down (stays, 36), or falls (36, −100).
    let right: Vec<(usize, f64)> = model.outcomes(36, 1).iter().map(|t| (t.next, t.reward)).collect();
    assert_eq!(right, [(24, -1.0), (36, -100.0), (36, -1.0)]);
    let slippery = envs::make("CliffWalkingSlippery-v1", &[]).unwrap();
    assert_eq!(slippery.tabular().unwrap().outcomes(13, 0).len(), 3);
}

#[test]
fn the_testbed_draws_q_star_per_seed_and_rewards_around_it() {
    let mut env = Bandit::new(10, true, 0.0);
    env.reset(Some(3));
    let q = env.q_star().to_vec();
    // Later resets keep the problem (a greedy evaluation plays the same machine).
    env.reset(Some(99));
    assert_eq!(env.q_star(), q.as_slice());
    let mut other = Bandit::new(10, true, 0.0);
    other.reset(Some(4));
    assert_ne!(other.q_star(), q.as_slice());
    // Rewards of arm 2 average q*(2) with variance 1.
    let n = 20_000;
    let rewards: Vec<f64> = (0..n)
        .map(|_| {
            env.reset(None);
            env.step(2).unwrap().reward
        })
        .collect();
    let mean = rewards.iter().sum::<f64>() / n as f64;
    let var = rewards.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / n as f64;
    assert!((mean - q[2]).abs() < 0.03, "{mean} vs {}", q[2]);
    assert!((var - 1.0).abs() < 0.05, "{var}");
    // q* over many problems: mean 0 (or `mean`), variance 1.
    let draws: Vec<f64> = (0..2000)
        .flat_map(|seed| {
            let mut b = Bandit::new(10, true, 4.0);
            b.reset(Some(seed));
            b.q_star().to_vec()
        })
        .collect();
    let m = draws.iter().sum::<f64>() / draws.len() as f64;
    let v = draws.iter().map(|x| (x - m).powi(2)).sum::<f64>() / draws.len() as f64;
    assert!((m - 4.0).abs() < 0.03 && (v - 1.0).abs() < 0.05, "{m} {v}");
}

#[test]
fn the_drifting_testbed_starts_level_and_walks() {
    let mut env = envs::make("Bandit-10", &pairs(&[("stationary", "false"), ("arms", "5")])).unwrap();
    assert_eq!(env.n_actions(), 5);
    env.reset(Some(1));
    let mut agent = agents::make("random", &EnvInfo::of(env.as_ref()), &[], 1).unwrap();
    let step = env.step(0).unwrap();
    assert!(step.terminated, "one pull is one episode");
    let metric = episode_metric(env.as_ref(), agent.as_mut()).unwrap();
    // All arms start equal, so every arm is a best one.
    assert_eq!((metric.name, metric.value), ("optimal", 1.0));
    for bad in [
        ("arms", "1"),
        ("arms", "21"),
        ("arms", "x"),
        ("stationary", "maybe"),
    ] {
        let err = envs::make("Bandit-10", &pairs(&[bad])).err().unwrap().to_string();
        assert!(err.contains(bad.1), "{err}");
    }
}

fn bandit_agent(settings: &[(&str, &str)]) -> Box<dyn agents::Agent> {
    let env = envs::make("Bandit-10", &pairs(&[("arms", "2")])).unwrap();
    agents::make("bandit", &EnvInfo::of(env.as_ref()), &pairs(settings), 0).unwrap()
}

fn pull(action: usize, reward: f64) -> Experience {
    Experience {
        obs: Obs::Discrete(0),
        action,
        reward,
        next_obs: Obs::Discrete(0),
        terminated: true,
        truncated: false,
    }
}

/// The gradient bandit on two arms, by hand (S&B eq. 2.12): H = (0, 0), π = (½, ½). Pull
/// arm 0, reward 1, first pull so R̄ = R = 1: nothing moves. Then arm 1, reward 3, R̄ = 1:
/// H(1) += 0.1·(3 − 1)·(1 − ½) = 0.1, H(0) −= 0.1·2·½ = −0.1.
#[test]
fn gradient_bandit_update_worked_by_hand_on_two_arms() {
    let mut agent = bandit_agent(&[("method", "gradient"), ("alpha", "0.1")]);
    agent.observe(&pull(0, 1.0)).unwrap();
    assert_eq!(agent.inspect(&Obs::Discrete(0)).q_values.unwrap(), [0.0, 0.0]);
    agent.observe(&pull(1, 3.0)).unwrap();
    let h = agent.inspect(&Obs::Discrete(0)).q_values.unwrap();
    assert!((h[0] + 0.1).abs() < 1e-12 && (h[1] - 0.1).abs() < 1e-12, "{h:?}");
    let pi = agent.inspect(&Obs::Discrete(0)).probabilities.unwrap();
    let want = 1.0 / (1.0 + (-0.2f64).exp());
    assert!((pi[1] - want).abs() < 1e-12, "{pi:?}");
    let e = agent.explain_last_update().unwrap();
    assert!(
        e.formula.contains("(1 − π(A))") && e.substituted.starts_with("0.1 ← 0 + 0.1·(3 − 1)·(1 − 0.5)"),
        "{}",
        e.substituted
    );
}

#[test]
fn sample_averages_and_constant_steps_by_hand() {
    let mut averages = bandit_agent(&[]);
    for r in [1.0, 2.0, 6.0] {
        averages.observe(&pull(1, r)).unwrap();
    }
    assert_eq!(averages.inspect(&Obs::Discrete(0)).q_values.unwrap()[1], 3.0);
    let mut constant = bandit_agent(&[("sample_average", "false"), ("alpha", "0.5"), ("initial", "5")]);
    constant.observe(&pull(0, 1.0)).unwrap();
    assert_eq!(constant.inspect(&Obs::Discrete(0)).q_values.unwrap(), [3.0, 5.0]);
    // UCB tries each arm once before comparing bounds.
    let mut ucb = bandit_agent(&[("method", "ucb")]);
    let first = ucb.act(&Obs::Discrete(0));
    ucb.observe(&pull(first, 10.0)).unwrap();
    assert_eq!(ucb.act(&Obs::Discrete(0)), 1 - first);
    // Saved and loaded, it continues exactly.
    let json = constant.save();
    let env = envs::make("Bandit-10", &pairs(&[("arms", "2")])).unwrap();
    let loaded = agents::load(&json, &EnvInfo::of(env.as_ref())).unwrap();
    assert_eq!(loaded.save(), json);
}

/// Expected SARSA's target is the next state's value under ε-greedy; Double Q updates one
/// of its two tables toward the other's value of its own best action.
#[test]
fn expected_sarsa_and_double_q_targets() {
    let env = envs::make("CliffWalking-v1", &[]).unwrap();
    let info = EnvInfo::of(env.as_ref());
    let step = |s: usize, a: usize, r: f64, next: usize| Experience {
        obs: Obs::Discrete(s),
        action: a,
        reward: r,
        next_obs: Obs::Discrete(next),
        terminated: false,
        truncated: false,
    };
    let mut expected = agents::make("expected-sarsa", &info, &[], 0).unwrap();
    // Q(24, Right) after one update from 0 with α = 0.5, γ = 1: 0 + 0.5·(−1 + Σπ·Q(25,·) − 0) = −0.5.
    expected.observe(&step(24, 1, -1.0, 25)).unwrap();
    // Now from 12 Down into 24, whose ε-greedy values: three at 0 (greedy, share 0.9) and
    // Right at −0.5 with ε/4 = 0.025: Σ π·Q = 0.025·(−0.5) = −0.0125.
    expected.observe(&step(12, 2, -1.0, 24)).unwrap();
    let q = expected.inspect(&Obs::Discrete(12)).q_values.unwrap();
    assert!((q[2] - 0.5 * (-1.0 - 0.0125)).abs() < 1e-12, "{q:?}");
    let mut double = agents::make("double-q-learning", &info, &[], 0).unwrap();
    double.observe(&step(24, 1, -1.0, 25)).unwrap();
    // One table moved to −0.5, the other stayed at 0: the table acted on is their mean.
    let q = double.inspect(&Obs::Discrete(24)).q_values.unwrap();
    assert_eq!(q[1], -0.25);
    let e = double.explain_last_update().unwrap();
    assert!(
        e.formula.starts_with("Q1(s,a)") || e.formula.starts_with("Q2(s,a)"),
        "{}",
        e.formula
    );
    let json = double.save();
    assert_eq!(agents::load(&json, &info).unwrap().save(), json);
}
