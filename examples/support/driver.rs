//! Trains an agent in a `train::Session` until a greedy evaluation says it has solved the
//! environment: every `check_every` env steps (at an episode's end) 10 evaluation episodes
//! first, and when their mean reaches the threshold the full 100 that decide.
//! (Shared by the timing example and the learning tests, which read different fields.)
#![allow(dead_code)]

use rltutor_engine::rl::agents::Diverged;
use rltutor_engine::train::{Session, SessionConfig};
use std::time::{Duration, Instant};

#[derive(Clone, Debug)]
pub struct Outcome {
    /// Env steps and episodes when the 100-episode greedy mean first reached the threshold.
    pub solved_at: Option<(u64, usize)>,
    pub env_steps: u64,
    pub episodes: usize,
    /// The last full (100-episode) evaluation's mean, if one ran.
    pub best_eval: Option<f64>,
    pub wall: Duration,
    /// Of `wall`, the time spent in greedy evaluations.
    pub eval_wall: Duration,
}

pub struct Limits {
    pub max_steps: u64,
    pub max_episodes: usize,
    pub check_every: u64,
}

/// What counts as solved: the greedy evaluation (Gymnasium's threshold over 100 episodes),
/// or, as in PyTorch's REINFORCE example, the training running reward
/// (`R ← 0.05·return + 0.95·R`, starting at 10) passing the threshold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Criterion {
    Greedy,
    RunningReward,
}

pub fn train_until_solved(
    config: SessionConfig,
    limits: &Limits,
    criterion: Criterion,
) -> Result<Outcome, Diverged> {
    let start = Instant::now();
    let mut session = Session::new(config).unwrap_or_else(|e| panic!("{e}"));
    let threshold = session
        .env()
        .reward_threshold()
        .expect("the env has a solved threshold");
    let mut eval_wall = Duration::ZERO;
    let mut last_check = 0u64;
    let mut best_eval = None;
    let mut running_reward = 10.0;
    let done = |session: &Session, solved: bool, best_eval, eval_wall| Outcome {
        solved_at: solved.then(|| (session.metrics().total_steps, session.metrics().episode_count())),
        env_steps: session.metrics().total_steps,
        episodes: session.metrics().episode_count(),
        best_eval,
        wall: start.elapsed(),
        eval_wall,
    };
    while session.metrics().total_steps < limits.max_steps
        && session.metrics().episode_count() < limits.max_episodes
    {
        let event = session.step()?;
        let Some((ret, _)) = event.episode_end else {
            continue;
        };
        if criterion == Criterion::RunningReward {
            running_reward = 0.05 * ret + 0.95 * running_reward;
            if running_reward > threshold {
                return Ok(done(&session, true, best_eval, eval_wall));
            }
            continue;
        }
        let steps = session.metrics().total_steps;
        if steps - last_check < limits.check_every {
            continue;
        }
        last_check = steps;
        let t = Instant::now();
        let solved = session.evaluate(10).mean_return >= threshold && {
            let full = session.evaluate(100).mean_return;
            best_eval = Some(full);
            full >= threshold
        };
        eval_wall += t.elapsed();
        if solved {
            return Ok(done(&session, true, best_eval, eval_wall));
        }
    }
    Ok(done(&session, false, best_eval, eval_wall))
}
