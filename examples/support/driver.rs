//! Trains an agent until a greedy evaluation says it has solved the environment: the loop
//! of `train::Session` (act, step, observe, reset at an episode's end), with a greedy
//! check every `check_every` env steps: 10 evaluation episodes first, and when their mean
//! reaches the threshold the full 100 that decide.

use rltutor::rl::agents::{Agent, Diverged, Experience};
use rltutor::rl::env::Env;
use rltutor::rl::seeding;
use rltutor::train::evaluate;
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

pub fn train_until_solved(
    env: &mut dyn Env,
    agent: &mut dyn Agent,
    seed: u64,
    limits: &Limits,
) -> Result<Outcome, Diverged> {
    let threshold = env.reward_threshold().expect("the env has a solved threshold");
    let start = Instant::now();
    let mut eval_wall = Duration::ZERO;
    let mut obs = env.reset(Some(seeding::derive_seed(seed, "env")));
    let (mut steps, mut episodes, mut last_check) = (0u64, 0usize, 0u64);
    let mut best_eval = None;
    while steps < limits.max_steps && episodes < limits.max_episodes {
        let action = agent.act(&obs);
        let step = env.step(action).expect("actions are in range");
        agent.observe(&Experience {
            obs,
            action,
            reward: step.reward,
            next_obs: step.obs,
            terminated: step.terminated,
            truncated: step.truncated,
        })?;
        steps += 1;
        obs = step.obs;
        if !step.done() {
            continue;
        }
        agent.end_episode();
        episodes += 1;
        obs = env.reset(None);
        if steps - last_check < limits.check_every {
            continue;
        }
        last_check = steps;
        let t = Instant::now();
        let quick = evaluate(env, agent, seed, 10);
        let solved = quick.mean_return >= threshold && {
            let full = evaluate(env, agent, seed, 100);
            best_eval = Some(full.mean_return);
            full.mean_return >= threshold
        };
        eval_wall += t.elapsed();
        if solved {
            return Ok(Outcome {
                solved_at: Some((steps, episodes)),
                env_steps: steps,
                episodes,
                best_eval,
                wall: start.elapsed(),
                eval_wall,
            });
        }
    }
    Ok(Outcome {
        solved_at: None,
        env_steps: steps,
        episodes,
        best_eval,
        wall: start.elapsed(),
        eval_wall,
    })
}
