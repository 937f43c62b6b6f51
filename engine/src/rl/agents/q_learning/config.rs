//! The tabular agents' hyperparameters and their defaults per environment.

use super::Rule;
use crate::rl::agents::EnvInfo;
use crate::rl::discretize;
use crate::rl::env::ObservationSpace;
use crate::rl::params::{ParamKind, float, hyperparams, int, log_float};
use crate::rl::schedule::ScheduleKind;

hyperparams! {
    /// Every hyperparameter, with the values it starts from on environments that are not
    /// tuned for (see [`TabularParams::for_env`]).
    pub struct TabularParams;
    defaults: fn generic(env);
    specs: d;
    alpha: f64 = 0.1, float(0.0, 1.0), true,
        "learning rate α: how far an update moves Q(s,a) toward its target (the start value when alpha_schedule decays; default by env: Taxi 1 (SARSA 0.3, falling to 0.01), FrozenLake 0.1, CartPole 1 on the log schedule, others 0.1)";
    alpha_schedule: ScheduleKind = ScheduleKind::Constant, ParamKind::Choice(ScheduleKind::NAMES), true,
        "how α changes per episode: constant, linear (to alpha_min over decay_episodes), exponential (×alpha_decay), log (max(alpha_min, min(1, 1 − log10((episode+1)/log_k))))";
    alpha_min: f64 = 0.01, float(0.0, 1.0), true, "the floor α decays to";
    alpha_decay: f64 = 0.999, float(0.0, 1.0), true, "exponential α schedule: the factor per episode";
    gamma: f64 = 0.99, float(0.0, 1.0), true,
        "discount factor γ: how much a reward one step later counts (default 0.99; CartPole 0.999)";
    epsilon: f64 = 1.0, float(0.0, 1.0), true,
        "exploration rate ε: the chance of a uniformly random action (the start value when epsilon_schedule decays; CartPole's log schedule starts at 1)";
    epsilon_schedule: ScheduleKind = ScheduleKind::Exponential, ParamKind::Choice(ScheduleKind::NAMES), true,
        "how ε changes per episode: constant, linear (to epsilon_min over decay_episodes), exponential (×epsilon_decay), log (max(epsilon_min, min(1, 1 − log10((episode+1)/log_k))))";
    epsilon_min: f64 = 0.05, float(0.0, 1.0), true,
        "the floor ε decays to (default by env: Taxi and FrozenLake 0.01, SARSA on Taxi 0, CartPole 0, others 0.05)";
    epsilon_decay: f64 = 0.995, float(0.0, 1.0), true, "exponential ε schedule: the factor per episode";
    decay_episodes: i64 = 800, int(1, 1_000_000_000), true,
        "linear schedules: episodes from the start value to the floor (default 800; FrozenLake 4/5 of its budget for its linear α, SARSA on Taxi all of it for its linear α and ε)";
    log_k: f64 = 25.0, log_float(1e-3, 1e9), true,
        "log schedules: the divisor k (the value stays 1 until episode k/10 − 1 and reaches 0 at episode 10k)";
    initial_q: f64 = 0.0, float(-1e6, 1e6), false,
        "the value every Q(s,a) starts at (optimism above the true values drives exploration)";
    buckets: Vec<i64> = Vec::new(),
        ParamKind::IntList { min: 1, max: 1000, min_len: d.buckets.len(), max_len: d.buckets.len() }, false,
        "buckets per observation dimension, comma-separated (CartPole default 1,1,6,12: x and x_dot ignored)";
    bounds: Vec<f64> = Vec::new(),
        ParamKind::FloatList { min_len: d.bounds.len(), max_len: 2 * d.bounds.len() }, false,
        "the bucketed range per dimension: ±b each, or low,high pairs (CartPole default 2.4,0.5,12°,50°/s in radians)";
}

/// The hyperparameters that shape the table of continuous observations; environments with
/// discrete states have none.
pub(super) const SHAPE_PARAMS: [&str; 2] = ["buckets", "bounds"];

/// Whether a FrozenLake map is the 8x8 one (or larger), which needs longer schedules.
fn is_big_lake(env: &EnvInfo) -> bool {
    env.id.to_ascii_lowercase().contains("8x8") || env.observation_space.n_states().is_some_and(|n| n > 16)
}

/// Whether the rule learns the values of the ε-greedy policy it follows (SARSA, Expected
/// SARSA), so that its greedy policy is the optimal one only once ε has fallen to (near) 0.
fn is_on_policy(rule: Rule) -> bool {
    matches!(rule, Rule::Sarsa | Rule::ExpectedSarsa)
}

/// Whether FrozenLake needs the long, slowly cooling schedule: on the big maps, and for the
/// on-policy rules on every map.
fn slow_lake(rule: Rule, env: &EnvInfo) -> bool {
    is_big_lake(env) || is_on_policy(rule)
}

/// CliffWalking's budget: Figure 6.4's 500 episodes.
pub const CLIFF_EPISODES: usize = 500;

/// MaxBias's budget: Figure 6.5's 300 episodes.
pub const MAX_BIAS_EPISODES: usize = 300;

/// Episodes `run` trains for when given no `--episodes`/`--steps` (see
/// [`TabularParams::for_env`]).
pub fn default_episodes(rule: Rule, env: &EnvInfo) -> usize {
    let id = env.id.to_ascii_lowercase();
    if id.starts_with("taxi") {
        match rule {
            Rule::QLearning | Rule::DoubleQ => 10_000,
            Rule::Sarsa | Rule::ExpectedSarsa => 15_000,
        }
    } else if id.starts_with("frozenlake") {
        if slow_lake(rule, env) { 60_000 } else { 30_000 }
    } else if id.starts_with("cliffwalking") {
        CLIFF_EPISODES
    } else if id == "maxbias" {
        MAX_BIAS_EPISODES
    } else if matches!(env.observation_space, ObservationSpace::Box { .. }) {
        300
    } else {
        1_000
    }
}

impl TabularParams {
    /// The defaults for an environment, chosen so that `run` with no `--set` learns each of
    /// the course's environments on at least 99 of 100 seeds (BENCHMARKS.md, "Defaults
    /// over seeds", has the measurements behind each number). ε decays exponentially per
    /// episode (`ε ← max(ε_min, ε·epsilon_decay)`) except on CartPole:
    /// - Taxi-v3, Q-learning: α 1 constant (Taxi is deterministic, so one update with α = 1
    ///   puts Q(s,a) at its target, r + γ·max Q(s′,·)), γ 0.99, ε 1 → 0.01 by ×0.9995 (0.01
    ///   after ~9,200 episodes); 10,000 episodes. On the evaluation seeds tried this greedy
    ///   policy scores what 40,000 episodes reach: the 1,000-episode target of 7.7 sits
    ///   within the sampling noise of the optimum on some seeds (BENCHMARKS.md).
    /// - Taxi-v3, SARSA and Expected SARSA: α linear 0.3 → 0.01 and ε linear 1 → 0, both
    ///   over their 15,000 episodes. SARSA learns the values of the ε-greedy policy it
    ///   follows and converges to the optimal policy only as ε → 0 (GLIE; Sutton & Barto
    ///   2nd ed., §6.4): with ε stopping at 0.01 its greedy policy stayed ~0.03 per episode
    ///   below the optimum. The slow, linear cooling keeps exploring long enough for the
    ///   values of the early, random policy to be replaced everywhere, and the small final
    ///   α averages its sampled next actions (§6.5).
    /// - FrozenLake-v1: γ 0.99, α linear 0.1 → 0.005 over 24,000 episodes, ε 1 → 0.01 by
    ///   ×0.9998; 30,000 episodes. 8x8 maps, and SARSA and Expected SARSA on every map:
    ///   ε ×0.9999, α over 48,000, 60,000 episodes. The slippery lake's returns are noisy: α
    ///   must end small for the greedy policy to settle, and an on-policy learner needs the
    ///   longer cooling to find the optimal policy's values (with 30,000 its greedy policy
    ///   was ~0.01 below the optimum).
    /// - CartPole (bucketed): the classic bucketed Q-learner's settings — buckets 1,1,6,12,
    ///   α and ε on the log schedule (k 25), α down to 0.1; 300 episodes — with γ 0.999
    ///   instead of its 1, so Q(s,a) is a discounted return bounded by 1/(1−γ) = 1000 even
    ///   though the time limit's last step bootstraps (γ 0.99 solved fewer seeds within 300
    ///   episodes), and ε down to 0 (by episode 250) instead of its 0.1: the buckets alias
    ///   states, so the table's values depend on which states the behaviour policy visits,
    ///   and the last episodes train on the greedy policy's own (0.1 left 2–4 seeds in 100
    ///   short of 195).
    /// - CliffWalking: Figure 6.4's setting (Sutton & Barto 2nd ed., Example 6.6): ε 0.1
    ///   constant, α 0.5, γ 1 (undiscounted, as the book's episodic task); 500 episodes.
    /// - MaxBias: Figure 6.5's setting (Example 6.7): ε 0.1 constant, α 0.1, γ 1; 300
    ///   episodes.
    /// - Anything else (grid worlds, the dice game): α 0.1 constant, γ 0.99, ε 1 → 0.05
    ///   by ×0.995; 1,000 episodes.
    pub fn for_env(rule: Rule, env: &EnvInfo) -> Self {
        let id = env.id.to_ascii_lowercase();
        let generic = Self::generic(env);
        if id.starts_with("taxi") {
            let taxi = Self {
                epsilon_min: 0.01,
                ..generic
            };
            match rule {
                Rule::QLearning | Rule::DoubleQ => Self {
                    alpha: 1.0,
                    epsilon_decay: 0.9995,
                    ..taxi
                },
                Rule::Sarsa | Rule::ExpectedSarsa => Self {
                    alpha: 0.3,
                    alpha_schedule: ScheduleKind::Linear,
                    alpha_min: 0.01,
                    decay_episodes: default_episodes(rule, env) as i64,
                    epsilon_schedule: ScheduleKind::Linear,
                    epsilon_min: 0.0,
                    ..taxi
                },
            }
        } else if id.starts_with("frozenlake") {
            Self {
                alpha: 0.1,
                alpha_schedule: ScheduleKind::Linear,
                alpha_min: 0.005,
                epsilon_min: 0.01,
                epsilon_decay: if slow_lake(rule, env) { 0.9999 } else { 0.9998 },
                decay_episodes: (default_episodes(rule, env) * 4 / 5) as i64,
                ..generic
            }
        } else if id.starts_with("cliffwalking") {
            Self {
                alpha: 0.5,
                gamma: 1.0,
                epsilon: 0.1,
                epsilon_schedule: ScheduleKind::Constant,
                ..generic
            }
        } else if id == "maxbias" {
            Self {
                alpha: 0.1,
                gamma: 1.0,
                epsilon: 0.1,
                epsilon_schedule: ScheduleKind::Constant,
                ..generic
            }
        } else if let ObservationSpace::Box { low, .. } = &env.observation_space {
            let dims = low.len();
            let (buckets, bounds) = if id.starts_with("cartpole") && dims == 4 {
                (
                    discretize::CARTPOLE_BUCKETS.iter().map(|&b| b as i64).collect(),
                    discretize::cartpole_bounds().iter().map(|&(_, hi)| hi).collect(),
                )
            } else {
                (vec![6; dims], vec![1.0; dims])
            };
            Self {
                alpha: 1.0,
                alpha_schedule: ScheduleKind::Log,
                alpha_min: 0.1,
                gamma: 0.999,
                epsilon_schedule: ScheduleKind::Log,
                epsilon_min: 0.0,
                buckets,
                bounds,
                ..generic
            }
        } else {
            generic
        }
    }
}
