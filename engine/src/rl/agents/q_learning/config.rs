//! The tabular agents' hyperparameters and their defaults per environment: the tables
//! [`OFF_POLICY_TUNED`] and [`ON_POLICY_TUNED`], which the agents' rows name too.

use super::rule::Rule;
use crate::rl::agents::{EnvInfo, EnvMatch, Tuned, tuned_config, tuned_episodes};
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

/// The defaults on each of the course's environments, chosen so that `run` with no `--set`
/// learns it on at least 99 of 100 seeds (BENCHMARKS.md, "Defaults over seeds", has the
/// measurements behind each number). ε decays exponentially per episode
/// (`ε ← max(ε_min, ε·epsilon_decay)`) except on CartPole. Q-learning's and Double
/// Q-learning's are [`OFF_POLICY_TUNED`], SARSA's and Expected SARSA's [`ON_POLICY_TUNED`];
/// anything else (grid worlds, the dice game) keeps the generic α 0.1 constant, γ 0.99,
/// ε 1 → 0.05 by ×0.995 for 1,000 episodes.
///
/// Taxi-v3, Q-learning: α 1 constant (Taxi is deterministic, so one update with α = 1 puts
/// Q(s,a) at its target, r + γ·max Q(s′,·)), γ 0.99, ε 1 → 0.01 by ×0.9995 (0.01 after
/// ~9,200 episodes); 10,000 episodes. On the evaluation seeds tried this greedy policy
/// scores what 40,000 episodes reach: the 1,000-episode target of 7.7 sits within the
/// sampling noise of the optimum on some seeds (BENCHMARKS.md).
const TAXI_OFF_POLICY: Tuned = Tuned {
    env: EnvMatch::IdStart("Taxi"),
    settings: &[
        ("alpha", "1"),
        ("epsilon_min", "0.01"),
        ("epsilon_decay", "0.9995"),
    ],
    episodes: Some(10_000),
};

/// Taxi-v3, SARSA and Expected SARSA: α linear 0.3 → 0.01 and ε linear 1 → 0, both over
/// their 15,000 episodes. SARSA learns the values of the ε-greedy policy it follows and
/// converges to the optimal policy only as ε → 0 (GLIE; Sutton & Barto 2nd ed., §6.4): with
/// ε stopping at 0.01 its greedy policy stayed ~0.03 per episode below the optimum. The
/// slow, linear cooling keeps exploring long enough for the values of the early, random
/// policy to be replaced everywhere, and the small final α averages its sampled next
/// actions (§6.5).
const TAXI_ON_POLICY: Tuned = Tuned {
    env: EnvMatch::IdStart("Taxi"),
    settings: &[
        ("alpha", "0.3"),
        ("alpha_schedule", "linear"),
        ("alpha_min", "0.01"),
        // All of the budget.
        ("decay_episodes", "15000"),
        ("epsilon_schedule", "linear"),
        ("epsilon_min", "0"),
    ],
    episodes: Some(15_000),
};

/// FrozenLake-v1: γ 0.99, α linear 0.1 → 0.005 over 4/5 of the budget, ε 1 → 0.01 by
/// ×0.9998; 30,000 episodes. The slippery lake's returns are noisy: α must end small for
/// the greedy policy to settle.
const LAKE: Tuned = Tuned {
    env: EnvMatch::IdStart("FrozenLake"),
    settings: &[
        ("alpha", "0.1"),
        ("alpha_schedule", "linear"),
        ("alpha_min", "0.005"),
        ("epsilon_min", "0.01"),
        ("epsilon_decay", "0.9998"),
        // 4/5 of the budget.
        ("decay_episodes", "24000"),
    ],
    episodes: Some(30_000),
};

/// The long, slowly cooling lake: ε ×0.9999, α over 48,000 episodes (4/5 of the budget),
/// 60,000 episodes. For the 8x8 map (and larger), and for SARSA and Expected SARSA on every
/// map: an on-policy learner needs the longer cooling to find the optimal policy's values
/// (with 30,000 its greedy policy was ~0.01 below the optimum).
const SLOW_LAKE: &[(&str, &str)] = &[
    ("alpha", "0.1"),
    ("alpha_schedule", "linear"),
    ("alpha_min", "0.005"),
    ("epsilon_min", "0.01"),
    ("epsilon_decay", "0.9999"),
    ("decay_episodes", "48000"),
];

/// FrozenLake's 8x8 map, or any map of more than 4x4's 16 states.
const BIG_LAKE: Tuned = Tuned {
    env: EnvMatch::Larger {
        id_start: "FrozenLake",
        states: 16,
    },
    settings: SLOW_LAKE,
    episodes: Some(60_000),
};

/// Every FrozenLake map, the long cooling (the on-policy rules).
const EVERY_LAKE_SLOWLY: Tuned = Tuned {
    env: EnvMatch::IdStart("FrozenLake"),
    settings: SLOW_LAKE,
    episodes: Some(60_000),
};

/// CliffWalking: Figure 6.4's setting (Sutton & Barto 2nd ed., Example 6.6): ε 0.1
/// constant, α 0.5, γ 1 (undiscounted, as the book's episodic task); 500 episodes.
const CLIFF: Tuned = Tuned {
    env: EnvMatch::IdStart("CliffWalking"),
    settings: &[
        ("alpha", "0.5"),
        ("gamma", "1"),
        ("epsilon", "0.1"),
        ("epsilon_schedule", "constant"),
    ],
    episodes: Some(500),
};

/// MaxBias: Figure 6.5's setting (Example 6.7): ε 0.1 constant, α 0.1, γ 1; 300 episodes.
const MAX_BIAS: Tuned = Tuned {
    env: EnvMatch::Id("MaxBias"),
    settings: &[
        ("alpha", "0.1"),
        ("gamma", "1"),
        ("epsilon", "0.1"),
        ("epsilon_schedule", "constant"),
    ],
    episodes: Some(300),
};

/// CartPole (bucketed, [`continuous_shape`]), and any other continuous observations: the
/// classic bucketed Q-learner's settings — α and ε on the log schedule (k 25), α down to
/// 0.1; 300 episodes — with γ 0.999 instead of its 1, so Q(s,a) is a discounted return
/// bounded by 1/(1−γ) = 1000 even though the time limit's last step bootstraps (γ 0.99
/// solved fewer seeds within 300 episodes), and ε down to 0 (by episode 250) instead of its
/// 0.1: the buckets alias states, so the table's values depend on which states the
/// behaviour policy visits, and the last episodes train on the greedy policy's own (0.1
/// left 2–4 seeds in 100 short of 195).
const CONTINUOUS: Tuned = Tuned {
    env: EnvMatch::Continuous,
    settings: &[
        ("alpha", "1"),
        ("alpha_schedule", "log"),
        ("alpha_min", "0.1"),
        ("gamma", "0.999"),
        ("epsilon_schedule", "log"),
        ("epsilon_min", "0"),
    ],
    episodes: Some(300),
};

/// Q-learning's and Double Q-learning's defaults per environment (see [`TAXI_OFF_POLICY`]).
pub const OFF_POLICY_TUNED: &[Tuned] = &[TAXI_OFF_POLICY, BIG_LAKE, LAKE, CLIFF, MAX_BIAS, CONTINUOUS];

/// SARSA's and Expected SARSA's: they learn the values of the ε-greedy policy they follow,
/// so that their greedy policy is the optimal one only once ε has fallen to (near) 0, and
/// they need the slower schedules on Taxi and FrozenLake.
pub const ON_POLICY_TUNED: &[Tuned] = &[TAXI_ON_POLICY, EVERY_LAKE_SLOWLY, CLIFF, MAX_BIAS, CONTINUOUS];

/// The defaults table of `rule`.
fn tuned(rule: Rule) -> &'static [Tuned] {
    match rule {
        Rule::QLearning | Rule::DoubleQ => OFF_POLICY_TUNED,
        Rule::Sarsa | Rule::ExpectedSarsa => ON_POLICY_TUNED,
    }
}

/// Episodes `run` trains for when given no `--episodes`/`--steps`: its row's, else 1,000.
pub fn default_episodes(rule: Rule, env: &EnvInfo) -> usize {
    tuned_episodes(tuned(rule), env, 1_000)
}

/// The table's shape on continuous observations, which is the observation's and not a
/// setting to tune: `discretize`'s classic CartPole buckets and bounds on CartPole's four
/// dimensions, 6 buckets of ±1 on each dimension of anything else; `None` on discrete
/// states.
fn continuous_shape(env: &EnvInfo) -> Option<(Vec<i64>, Vec<f64>)> {
    let ObservationSpace::Box { low, .. } = &env.observation_space else {
        return None;
    };
    let dims = low.len();
    Some(
        if env.id.to_ascii_lowercase().starts_with("cartpole") && dims == 4 {
            (
                discretize::CARTPOLE_BUCKETS.iter().map(|&b| b as i64).collect(),
                discretize::cartpole_bounds().iter().map(|&(_, hi)| hi).collect(),
            )
        } else {
            (vec![6; dims], vec![1.0; dims])
        },
    )
}

impl TabularParams {
    /// The defaults for an environment: the generic ones, shaped for continuous
    /// observations ([`continuous_shape`]), with the rule's row for it applied
    /// ([`OFF_POLICY_TUNED`], [`ON_POLICY_TUNED`]).
    pub fn for_env(rule: Rule, env: &EnvInfo) -> Self {
        let mut generic = Self::generic(env);
        if let Some((buckets, bounds)) = continuous_shape(env) {
            (generic.buckets, generic.bounds) = (buckets, bounds);
        }
        tuned_config(generic, tuned(rule), env)
    }
}
