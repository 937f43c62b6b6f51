//! MinAtar's Breakout against the real MinAtar (tests/fixtures/minatar/breakout_traj.json,
//! recorded with MinAtar 1.0.15, `sticky_action_prob=0`): every state, reward and terminal
//! flag of every recorded trajectory, through the library and through `env trace`; the
//! minimal action set, sticky actions, the start side and reading states back.

use crate::support::fixtures::{Trajectory, trajectories};
use crate::support::pairs;
use rand::RngExt;
use rltutor_engine::rl::env::{BinaryObs, Env, Obs};
use rltutor_engine::rl::envs::make;
use rltutor_engine::rl::envs::minatar_breakout::{Breakout, OBS_LEN, obs_index};
use rltutor_engine::rl::seeding;

fn breakout(version: &str, side: usize) -> Box<dyn Env> {
    let id = format!("MinAtar/Breakout-{version}");
    let side = side.to_string();
    make(&id, &pairs(&[("sticky", "0"), ("ball_start", &side)])).unwrap()
}

fn vector(obs: &Obs) -> Vec<f64> {
    obs.as_binary().expect("a binary observation").to_f64()
}

/// Plays a trajectory (`map` turns MinAtar's action into the env's) and checks each step.
fn replay(env: &mut dyn Env, t: &Trajectory, map: impl Fn(usize) -> usize) {
    let what = |k: usize| format!("trajectory {} step {k}", t.index);
    assert_eq!(vector(&env.reset(Some(t.index))), t.states[0], "{}", what(0));
    for (k, &a) in t.actions.iter().enumerate() {
        let step = env.step(map(a)).unwrap();
        assert_eq!(vector(&step.obs), t.states[k + 1], "{}: state", what(k + 1));
        assert_eq!(step.reward, t.rewards[k], "{}: reward", what(k + 1));
        assert_eq!(step.terminated, t.terminal[k], "{}: terminal", what(k + 1));
        assert!(!step.truncated, "{}", what(k + 1));
    }
}

#[test]
fn every_reference_trajectory_is_reproduced_with_the_full_action_set() {
    let all = trajectories();
    let steps: usize = all.iter().map(|t| t.actions.len()).sum();
    let (rewards, ends) = (
        all.iter().flat_map(|t| &t.rewards).sum::<f64>(),
        all.iter().filter(|t| t.terminal.last() == Some(&true)).count(),
    );
    // The fixture exercises bricks and endings, not only empty moves.
    assert!(
        steps > 200 && rewards >= 10.0 && ends >= 5,
        "{steps} {rewards} {ends}"
    );
    for t in &all {
        replay(breakout("v0", t.side).as_mut(), t, |a| a);
    }
}

/// `-v1` is the minimal set n, l, r: MinAtar's u, d, f do nothing in Breakout, so they
/// replay as `Noop`.
#[test]
fn the_minimal_action_set_reproduces_them_too() {
    for t in &trajectories() {
        let to_minimal = |a: usize| match a {
            1 => 1,
            3 => 2,
            _ => 0,
        };
        replay(breakout("v1", t.side).as_mut(), t, to_minimal);
    }
    let env = breakout("v1", 0);
    assert_eq!(env.action_names(), &["Noop", "Left", "Right"]);
    assert_eq!(breakout("v0", 0).n_actions(), 6);
}

/// Every recorded state read back with `set_state` (direction from the trail) steps to the
/// recorded next state.
#[test]
fn states_read_back_step_as_minatar() {
    let mut env = breakout("v0", 0);
    let mut checked = 0;
    for t in &trajectories() {
        for (k, &a) in t.actions.iter().enumerate() {
            let state = BinaryObs::from_values(&t.states[k]).unwrap();
            env.set_state(Obs::Binary(state)).unwrap();
            assert_eq!(vector(&env.state()), t.states[k]);
            if t.terminal.get(k.wrapping_sub(1)) == Some(&true) {
                continue;
            }
            let step = env.step(a).unwrap();
            let here = format!("trajectory {} step {k}", t.index);
            assert_eq!(vector(&step.obs), t.states[k + 1], "{here}");
            assert_eq!(step.reward, t.rewards[k], "{here}");
            checked += 1;
        }
    }
    assert!(checked > 200);
}

#[test]
fn bad_states_and_arguments_are_refused_with_what_is_accepted() {
    let env = breakout("v1", 0);
    for bad in ["1,2,3", "3,5,4,4", "3,10,2,4", "x"] {
        let err = env.parse_state(bad).unwrap_err().to_string();
        assert!(
            err.contains(bad) && err.contains("ball_x,ball_y,ball_dir,paddle"),
            "{err}"
        );
    }
    let mut two_balls = vector(&env.state());
    two_balls[obs_index(6, 6, 1)] = 1.0;
    let err = breakout("v1", 0)
        .set_state(Obs::Binary(BinaryObs::from_values(&two_balls).unwrap()))
        .unwrap_err();
    assert!(err.to_string().contains("the ball must be one cell"), "{err}");
    for (key, value, expected) in [("sticky", "1.5", "[0, 1]"), ("ball_start", "2", "random")] {
        let err = make("breakout", &pairs(&[(key, value)]))
            .err()
            .unwrap()
            .to_string();
        assert!(err.contains(value) && err.contains(expected), "{err}");
    }
}

/// A sticky step repeats the previous executed action. With the chosen action uniform
/// over Left/Right, a step executes something else than chosen with probability P/2; with
/// P = 1 the paddle never leaves its column (the previous action starts as Noop).
#[test]
fn sticky_actions_repeat_the_previous_action() {
    let mismatch_rate = |p: f64| {
        let mut env = Breakout::new(false, p, None);
        env.reset(Some(3));
        let mut choices = seeding::stream(9, "choices");
        let (mut counted, mut mismatched) = (0, 0);
        for _ in 0..20_000 {
            let paddle = env.ball_and_paddle().3;
            let chosen = if choices.random::<bool>() { 1 } else { 2 };
            let step = env.step(chosen).unwrap();
            let moved = env.ball_and_paddle().3 as i64 - paddle as i64;
            if (1..9).contains(&paddle) && !step.terminated {
                counted += 1;
                let wanted = if chosen == 1 { -1 } else { 1 };
                if moved != wanted {
                    mismatched += 1;
                }
            }
            if step.terminated {
                env.reset(None);
            }
        }
        mismatched as f64 / counted as f64
    };
    assert_eq!(mismatch_rate(0.0), 0.0);
    let rate = mismatch_rate(0.4);
    assert!((rate - 0.2).abs() < 0.02, "{rate}");
    let mut stuck = Breakout::new(false, 1.0, Some(0));
    for _ in 0..5 {
        stuck.step(1).unwrap();
    }
    assert_eq!(stuck.ball_and_paddle().3, 4);
}

#[test]
fn the_start_side_is_drawn_per_seed_or_fixed() {
    let side = |env: &mut dyn Env, seed| vector(&env.reset(Some(seed)))[obs_index(3, 0, 1)] == 1.0;
    let mut random = make("breakout", &[]).unwrap();
    let left = (0..200).filter(|&s| side(random.as_mut(), s)).count();
    assert!((70..130).contains(&left), "{left} of 200 starts on the left");
    assert_eq!(
        (0..20).map(|s| side(random.as_mut(), s)).collect::<Vec<_>>(),
        (0..20).map(|s| side(random.as_mut(), s)).collect::<Vec<_>>()
    );
    let mut fixed = breakout("v1", 1);
    assert!((0..20).all(|s| !side(fixed.as_mut(), s)));
    assert_eq!(random.max_episode_steps(), None);
    assert_eq!(random.reward_threshold(), None);
}

/// A board observation is bits, so an `Obs` (and every step of every environment) stays
/// as small as CartPole's four floats make it.
#[test]
fn a_board_observation_stays_small() {
    assert!(std::mem::size_of::<Obs>() <= 80, "{}", std::mem::size_of::<Obs>());
    let values: Vec<f64> = (0..OBS_LEN).map(|i| f64::from(u8::from(i % 7 == 0))).collect();
    let bits = BinaryObs::from_values(&values).unwrap();
    assert_eq!(bits.len(), OBS_LEN);
    assert_eq!(bits.to_f64(), values);
    assert!(BinaryObs::from_values(&[0.0, 0.5]).is_none());
}

/// `trail=false` (the pixels lesson's broken setup) leaves channel 2 empty and changes
/// nothing else: the same seed and actions give the same paddle, ball, bricks and rewards.
/// A board without its trail cannot be set as a state: it does not say where the ball goes.
#[test]
fn without_the_trail_channel_only_the_trail_is_gone() {
    let args = |trail: &str| pairs(&[("sticky", "0.1"), ("trail", trail)]);
    let mut with = make("MinAtar/Breakout-v1", &args("true")).unwrap();
    let mut without = make("MinAtar/Breakout-v1", &args("false")).unwrap();
    let mut rng = seeding::stream(7, "actions");
    let (mut a, mut b) = (vector(&with.reset(Some(3))), vector(&without.reset(Some(3))));
    for step in 0..300 {
        for cell in 0..OBS_LEN / 4 {
            let k = cell * 4;
            assert_eq!(b[k + 2], 0.0, "step {step}: the trail channel is empty");
            for channel in [0, 1, 3] {
                assert_eq!(
                    a[k + channel],
                    b[k + channel],
                    "step {step}, cell {cell}, channel {channel}"
                );
            }
        }
        assert_eq!(
            a.iter().skip(2).step_by(4).sum::<f64>(),
            1.0,
            "the trail is one cell"
        );
        let action = rng.random_range(0..3);
        let (s, t) = (with.step(action).unwrap(), without.step(action).unwrap());
        assert_eq!((s.reward, s.terminated), (t.reward, t.terminated), "step {step}");
        (a, b) = if s.terminated {
            (vector(&with.reset(None)), vector(&without.reset(None)))
        } else {
            (vector(&s.obs), vector(&t.obs))
        };
    }
    let err = without
        .set_state(Obs::Binary(BinaryObs::from_values(&b).unwrap()))
        .unwrap_err();
    assert!(
        err.to_string()
            .contains("with trail=false a board does not say where the ball goes"),
        "{err}"
    );
    let err = make("breakout", &pairs(&[("trail", "maybe")]))
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("maybe") && err.contains("true or false"), "{err}");
}
