//! The greedy evaluation of sessions, challenges and the solved checks: episodes on seeds
//! of their own, on a copy of the environment, never counted as training.

use super::metrics::EvalResult;
use crate::rl::agents::Agent;
use crate::rl::env::{Env, Step};
use crate::rl::seeding;

/// The greedy evaluation used by sessions and challenges: `n` episodes, episode `i` reset
/// with seed `derive(seed, "eval") + i`, ties broken from the `eval-ties` stream.
pub fn evaluate(env: &dyn Env, agent: &mut dyn Agent, seed: u64, n: usize) -> EvalResult {
    evaluate_on(env, agent, seed, "eval", n)
}

/// A greedy evaluation on the named stream of seeds (`eval` for reported evaluations,
/// `check` for the checks that decide when to stop, so a run is not stopped and graded on
/// the same episodes).
pub fn evaluate_on(env: &dyn Env, agent: &mut dyn Agent, seed: u64, stream: &str, n: usize) -> EvalResult {
    evaluate_from(env, agent, seed, stream, 0, n)
}

/// The longest greedy episode an evaluation runs when the environment has no time limit.
pub const EVAL_STEP_CAP: usize = 10_000;

/// [`evaluate_on`] from the stream's `first` seed on: episode `i` resets with
/// `derive(seed, stream) + first + i` (the solved checks take fresh seeds this way).
pub fn evaluate_from(
    env: &dyn Env,
    agent: &mut dyn Agent,
    seed: u64,
    stream: &str,
    first: u64,
    n: usize,
) -> EvalResult {
    let mut env = env.clone_box();
    let base = seeding::derive_seed(seed, stream).wrapping_add(first);
    let mut ties = seeding::stream(seed, &format!("{stream}-ties"));
    let mut returns = Vec::with_capacity(n);
    let mut lengths = Vec::with_capacity(n);
    let mut successes = 0;
    for i in 0..n {
        let mut obs = env.reset(Some(base.wrapping_add(i as u64)));
        let (mut ret, mut len) = (0.0, 0);
        loop {
            let action = agent.greedy_action(&obs, &mut ties);
            let step = env.step(action).expect("agents act in range");
            ret += step.reward;
            len += 1;
            obs = step.obs;
            if step.done() {
                successes += usize::from(env.is_success(&step));
                break;
            }
            // Without a time limit a greedy policy can loop for ever; stop it. The cut is a
            // time limit like Gymnasium's TimeLimit (truncated), so success is judged the
            // same way: a CartPole episode that outlasts the cap succeeded, as its return says.
            if env.max_episode_steps().is_none() && len >= EVAL_STEP_CAP {
                let cut = Step {
                    truncated: true,
                    ..step
                };
                successes += usize::from(env.is_success(&cut));
                break;
            }
        }
        returns.push(ret);
        lengths.push(len);
    }
    EvalResult::from_episodes(returns, lengths, successes)
}
