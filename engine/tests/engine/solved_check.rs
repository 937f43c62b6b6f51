//! The one solved check (`train::solved`): fresh check seeds every time, the best greedy
//! network kept, and a kept checkpoint that really solves CartPole-v1.

use rltutor_engine::train::solved::{FULL_EPISODES, QUICK_EPISODES, SolvedCheck};
use rltutor_engine::train::{Session, evaluate_from};

#[test]
fn each_check_plays_episodes_no_earlier_check_played() {
    // A random agent does not learn, so only the seeds can make two checks differ.
    let mut s = crate::support::session("CartPole-v1", "random", &[], 4);
    let env = s.env().clone_box();
    let mut check = SolvedCheck::new(Some(1));
    let first = check.run(env.as_ref(), s.agent_mut(), 4, 475.0, (1, 10));
    let second = check.run(env.as_ref(), s.agent_mut(), 4, 475.0, (2, 20));
    assert_ne!(first.quick_mean, second.quick_mean, "the same episodes twice");
    // Check k plays seeds k·(10 + 100) onwards of the `check` stream.
    let again = evaluate_from(
        env.as_ref(),
        s.agent_mut(),
        4,
        "check",
        (QUICK_EPISODES + FULL_EPISODES) as u64,
        QUICK_EPISODES,
    );
    assert_eq!(again.mean_return, second.quick_mean);
    assert!(!first.passed && first.full_mean.is_none());
    assert_eq!(check.checks_run(), 2);
}

/// DQN, seed 20, trained its whole budget without stopping: the last network has
/// forgotten (its greedy mean is far below 475), the kept one still solves CartPole-v1.
/// Plain DQN with the 64,64 network (the defaults before Double DQN and 80,80), which
/// forgets on this seed: the test is about the checkpoint, not the defaults.
#[test]
fn a_kept_checkpoint_evaluates_at_least_475_on_cartpole() {
    let settings = [
        ("stop_when_solved", "false"),
        ("double_dqn", "false"),
        ("hidden", "64,64"),
    ];
    let mut s: Session = crate::support::session("CartPole-v1", "dqn", &settings, 20);
    s.run_steps(50_000).unwrap();
    assert_eq!(
        s.metrics().total_steps,
        50_000,
        "stopping is off: the whole budget"
    );
    assert!(s.solved_check().solved().is_some(), "the checks saw it solved");
    let last = s.evaluate(100).mean_return;
    let best = s.solved_check().best().expect("a checkpoint").check;
    assert!(best.full_mean.is_some_and(|m| m >= 475.0), "{best:?}");
    assert!(s.restore_best());
    let kept = s.evaluate(100).mean_return;
    assert!(kept >= 475.0, "kept {kept}, last {last}");
    assert!(kept > last, "kept {kept}, last {last}");
}

/// With stopping on (the default) training pauses at the second pass in a row, and the
/// agent then is the kept network: nothing learns any more.
#[test]
fn stopping_pauses_learning_on_the_kept_network() {
    let mut s = crate::support::session("CartPole-v1", "dqn", &[], 1);
    s.run_steps(50_000).unwrap();
    let solved = *s.solved_check().solved().expect("seed 1 solves");
    assert!(s.stopped_solved());
    assert_eq!(solved.env_steps, s.metrics().total_steps);
    assert!(solved.passed);
    let before = s.agent().save()["q"].clone();
    s.run_steps(1000).unwrap();
    assert_eq!(s.agent().save()["q"], before, "learning is paused");
    assert!(s.evaluate(100).mean_return >= 475.0);
    // Turned off, it trains on from the kept network.
    s.set_stop_when_solved(false);
    s.run_steps(10).unwrap();
    assert_eq!(s.metrics().total_steps, solved.env_steps + 10);
}

/// A full check passes only when its mean clears the threshold by four standard errors of
/// that mean: 486 with a spread of 35 does not (A2C's seed 14053 stopped on checks like that,
/// 486.7, and then evaluated at 474.7); 494 with a spread of 42 does, and so does a perfect
/// 500 with none.
#[test]
fn a_check_passes_only_when_its_mean_clears_the_threshold_by_four_standard_errors() {
    use rltutor_engine::train::metrics::EvalResult;
    use rltutor_engine::train::solved::{STANDARD_ERRORS, passes, stop_when_solved_spec};
    assert_eq!(STANDARD_ERRORS, 4.0);
    // 100 episodes: `k` of them `low`, the rest 500.
    let check = |k: usize, low: f64| {
        let returns: Vec<f64> = (0..100).map(|i| if i < k { low } else { 500.0 }).collect();
        let lengths = returns.iter().map(|&r| r as usize).collect();
        EvalResult::from_episodes(returns, lengths, 100 - k)
    };
    let wide = check(14, 400.0); // mean 486, std 34.7: 486 − 4·3.47 = 472.1
    assert!(wide.mean_return >= 475.0 && !passes(&wide, 475.0), "{wide:?}");
    let narrow = check(2, 200.0); // mean 494, std 42: 494 − 4·4.2 = 477.2
    assert!(passes(&narrow, 475.0), "{narrow:?}");
    assert!(passes(&check(0, 0.0), 475.0));
    assert!(!passes(&check(0, 0.0), 500.1));
    // The setting's help says the margin it uses.
    assert!(
        stop_when_solved_spec()
            .doc
            .contains(&format!("by {STANDARD_ERRORS} standard errors"))
    );
}
