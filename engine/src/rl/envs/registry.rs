//! The registration table, as Gymnasium's `register` calls: one row per environment with
//! everything the tutor knows of it before making it. [`find`], [`make`], [`entries`],
//! `env list`, the reward threshold and the time limit all read it.
//!
//! Adding an environment is its file and one row of [`ENTRIES`].

use super::args::{Args, EnvArg, Registration, accepted};
use super::{
    bandit, blackjack, cartpole, cliff_walking, dice, frozen_lake, gridworld, max_bias, minatar_breakout,
    random_walk, taxi,
};
use crate::rl::env::{Env, EnvError, SuccessRule};
use crate::rl::params::did_you_mean;

/// One registered environment.
#[derive(Clone, Copy, Debug)]
pub struct EnvEntry {
    pub id: &'static str,
    pub aliases: &'static [&'static str],
    /// One line for `env list`.
    pub summary: &'static str,
    /// The environment's own arguments; every entry also accepts `max_episode_steps`
    /// ([`EnvEntry::args`] lists them all).
    pub own_args: &'static [EnvArg],
    /// The time limit (`None`: unlimited), unless `max_episode_steps=` overrides it.
    pub max_episode_steps: Option<usize>,
    /// The mean return at which the environment counts as solved.
    pub reward_threshold: Option<f64>,
    pub success: SuccessRule,
    /// Builds the environment from checked arguments, finishing with [`Args::limited`].
    pub make: fn(&Args) -> Result<Box<dyn Env>, EnvError>,
}

impl EnvEntry {
    /// Every accepted argument in `env list` order: the environment's own, then
    /// `max_episode_steps` with the registered limit as its default.
    pub fn args(&self) -> Vec<EnvArg> {
        accepted(self.own_args, self.max_episode_steps)
    }

    /// Makes the environment from `K=V` arguments, wrapped in its time limit.
    pub fn make(&self, args: &[(String, String)]) -> Result<Box<dyn Env>, EnvError> {
        (self.make)(&Args::new(self.registration(), self.own_args, args)?)
    }

    /// What [`Args`] needs of this row to hand the environment out.
    fn registration(&self) -> Registration {
        Registration {
            id: self.id,
            max_episode_steps: self.max_episode_steps,
            reward_threshold: self.reward_threshold,
            success: self.success,
        }
    }
}

/// The registered environments, in the order `env list` shows them.
pub static ENTRIES: &[EnvEntry] = &[
    EnvEntry {
        id: "CartPole-v1",
        aliases: &["cartpole"],
        summary: "balance a pole on a cart; 500-step limit, solved at a mean return of 475",
        own_args: &[],
        max_episode_steps: Some(500),
        reward_threshold: Some(475.0),
        success: SuccessRule::LastsToTheLimit,
        make: |args| args.limited(cartpole::CartPole::v1()),
    },
    EnvEntry {
        id: "CartPole-v0",
        aliases: &[],
        summary: "CartPole with a 200-step limit, solved at 195",
        own_args: &[],
        max_episode_steps: Some(200),
        reward_threshold: Some(195.0),
        success: SuccessRule::LastsToTheLimit,
        make: |args| args.limited(cartpole::CartPole::v0()),
    },
    EnvEntry {
        id: "FrozenLake-v1",
        aliases: &["frozenlake"],
        summary: "cross a frozen lake from S to G without falling into a hole H; 100-step limit",
        own_args: &[
            EnvArg::new("map_name", "4x4 or 8x8", "4x4"),
            EnvArg::new(
                "is_slippery",
                "true or false: move as intended only 1/3 of the time",
                "true",
            ),
            EnvArg::new(
                "desc",
                "a custom map, rows separated by commas (e.g. SFFF,FHFH,FFFH,HFFG): S, F, H, G only, one S, at least one G",
                "none",
            ),
        ],
        max_episode_steps: Some(100),
        // Gymnasium's registration, whatever the map.
        reward_threshold: Some(0.70),
        success: SuccessRule::EndsWithAReward,
        make: |args| args.limited(frozen_lake::from_args(args)?),
    },
    EnvEntry {
        id: "FrozenLake8x8-v1",
        aliases: &[],
        summary: "FrozenLake on the 8x8 map, slippery, 200-step limit",
        own_args: &[EnvArg::new("is_slippery", "true or false", "true")],
        max_episode_steps: Some(200),
        reward_threshold: Some(0.85),
        success: SuccessRule::EndsWithAReward,
        make: |args| args.limited(frozen_lake::eight_by_eight_from_args(args)?),
    },
    EnvEntry {
        id: "Taxi-v3",
        aliases: &["taxi"],
        summary: "pick up a passenger and drop them at their destination; 500 states, 6 actions, 200-step limit",
        own_args: &[],
        max_episode_steps: Some(200),
        // Gymnasium registers Taxi-v3 with `reward_threshold=8` (next to a comment "optimum =
        // 8.46"), but the exact optimal mean return from the start distribution is 7.93, so 8
        // is reached only by evaluation noise and an optimal agent would be told it failed.
        // We call Taxi solved at 7.5, the lessons' challenge, a little below the optimum.
        reward_threshold: Some(7.5),
        success: SuccessRule::EndsWithAReward,
        make: |args| args.limited(taxi::Taxi::new()),
    },
    EnvEntry {
        id: "GridWorld-4x3",
        aliases: &["gridworld"],
        summary: "the Russell-Norvig 4x3 world: +1 and -1 exits, a wall, noisy moves; 100-step limit",
        own_args: &[
            EnvArg::new(
                "living_reward",
                "a number: the reward of every step from a non-terminal cell",
                "-0.04",
            ),
            EnvArg::new(
                "noise",
                "a number in [0, 1): the chance of slipping to one of the two perpendicular directions",
                "0.2",
            ),
        ],
        max_episode_steps: Some(100),
        reward_threshold: None,
        success: SuccessRule::EndsWithAReward,
        make: |args| args.limited(gridworld::russell_norvig_from_args(args)?),
    },
    EnvEntry {
        id: "GridWorld-4x4",
        aliases: &[],
        summary: "the Sutton-Barto 4x4 world (Example 4.1): terminal corners, -1 per step, deterministic; 100-step limit",
        own_args: &[],
        max_episode_steps: Some(100),
        reward_threshold: None,
        success: SuccessRule::EndsWithAReward,
        make: |args| args.limited(gridworld::GridWorld::sutton_barto()),
    },
    EnvEntry {
        id: "DiceGame",
        aliases: &["dice"],
        summary: "stay (+3, then a die: 1 or 2 ends the game) or quit (+5, the game ends); no step limit",
        own_args: &[],
        max_episode_steps: None,
        reward_threshold: None,
        success: SuccessRule::EndsWithAReward,
        make: |args| args.limited(dice::DiceGame::new()),
    },
    EnvEntry {
        id: "MinAtar/Breakout-v1",
        aliases: &["breakout", "minatar-breakout"],
        summary: "MinAtar's Breakout: a 10x10 board of 4 binary channels, paddle Noop/Left/Right, +1 a brick; no step limit",
        own_args: BREAKOUT_ARGS,
        // minatar/gym.py registers no step limit and no reward threshold.
        max_episode_steps: None,
        reward_threshold: None,
        // An episode only ever ends by missing the ball (reward 0): none is a success.
        success: SuccessRule::EndsWithAReward,
        make: |args| args.limited(minatar_breakout::Breakout::from_args(args, false)?),
    },
    EnvEntry {
        id: "MinAtar/Breakout-v0",
        aliases: &[],
        summary: "MinAtar's Breakout with the full action set n, l, u, r, d, f; no step limit",
        own_args: BREAKOUT_ARGS,
        max_episode_steps: None,
        reward_threshold: None,
        success: SuccessRule::EndsWithAReward,
        make: |args| args.limited(minatar_breakout::Breakout::from_args(args, true)?),
    },
    // Issue 16 (bandits, cliff walking): Sutton & Barto's bandit testbed, Example 6.6's
    // cliff and Example 6.7's maximisation bias.
    EnvEntry {
        id: "Bandit-10",
        aliases: &["bandit", "testbed"],
        summary: "Sutton & Barto's 10-armed testbed (section 2.3): one pull per episode, q* drawn per seed; no step limit",
        own_args: &[
            EnvArg::new("arms", "a whole number from 2 to 20: how many arms", "10"),
            EnvArg::new(
                "stationary",
                "true, or false: the true values start equal and drift by N(0, 0.01²) each pull (Exercise 2.5)",
                "true",
            ),
            EnvArg::new(
                "mean",
                "a number from -100 to 100: the mean of the true values (4 in Figure 2.5)",
                "0",
            ),
        ],
        max_episode_steps: None,
        reward_threshold: None,
        success: SuccessRule::TookABestAction,
        make: |args| args.limited(bandit::Bandit::from_args(args)?),
    },
    EnvEntry {
        id: "CliffWalking-v1",
        aliases: &["cliff", "cliffwalking"],
        summary: "walk from S to the goal along a cliff (S&B Example 6.6): -1 a step, -100 and back to S off the cliff; no step limit",
        own_args: &[EnvArg::new(
            "is_slippery",
            "true or false: move as intended, or to either side, each with probability 1/3",
            "false",
        )],
        max_episode_steps: None,
        reward_threshold: None,
        success: SuccessRule::ReachesTheGoal,
        make: |args| args.limited(cliff_walking::from_args(args)?),
    },
    EnvEntry {
        id: "CliffWalkingSlippery-v1",
        aliases: &[],
        summary: "CliffWalking with is_slippery=true; no step limit",
        own_args: &[EnvArg::new("is_slippery", "true or false", "true")],
        max_episode_steps: None,
        reward_threshold: None,
        success: SuccessRule::ReachesTheGoal,
        make: |args| args.limited(cliff_walking::from_args(args)?),
    },
    EnvEntry {
        id: "MaxBias",
        aliases: &["max-bias", "maxbias-v0"],
        summary: "S&B Example 6.7: from A, right ends (0), left goes to B whose actions pay N(-0.1, 1); no step limit",
        own_args: &[EnvArg::new(
            "actions",
            "a whole number from 1 to 20: how many actions B has (the book says only 'many'; 10 is the usual choice)",
            "10",
        )],
        max_episode_steps: None,
        reward_threshold: None,
        success: SuccessRule::TookABestAction,
        make: |args| args.limited(max_bias::MaxBias::from_args(args)?),
    },
    // (end of issue 16's bandits block)
    // Issue 16, Monte Carlo and TD (Sutton & Barto chapters 5 and 6).
    EnvEntry {
        id: "Blackjack-v1",
        aliases: &["blackjack"],
        summary: "hit or stick against the dealer, infinite deck (S&B Example 5.1); no step limit",
        own_args: &[
            EnvArg::new(
                "natural",
                "true or false: a win holding a natural (an ace and a 10) pays 1.5",
                "false",
            ),
            EnvArg::new(
                "sab",
                "true or false: Sutton & Barto's rules, a natural wins unless the dealer has one too (overrides natural; Gymnasium registers Blackjack-v1 with true)",
                "true",
            ),
            EnvArg::new(
                "exploring_starts",
                "true or false: start uniformly in one of the 200 states sum 12-21 x dealer A-10 x usable ace (S&B Example 5.3)",
                "false",
            ),
        ],
        max_episode_steps: None,
        reward_threshold: None,
        success: SuccessRule::EndsWithAReward,
        make: |args| args.limited(blackjack::Blackjack::from_args(args)?),
    },
    EnvEntry {
        id: "RandomWalk-5",
        aliases: &["randomwalk", "random-walk"],
        summary: "walk left or right from C until an end, +1 on the right (S&B Example 6.2); no step limit",
        own_args: &[EnvArg::new(
            "states",
            "5 (Example 6.2: A-E, 0 on the left) or 19 (Example 7.1: -1 on the left)",
            "5",
        )],
        max_episode_steps: None,
        reward_threshold: None,
        success: SuccessRule::EndsWithAReward,
        make: |args| args.limited(random_walk::from_args(args)?),
    },
];

/// Breakout's own arguments (both versions).
const BREAKOUT_ARGS: &[EnvArg] = &[
    EnvArg::new(
        "sticky",
        "a probability in [0, 1]: the chance that a step repeats the previous action (MinAtar's sticky_action_prob)",
        "0.1",
    ),
    EnvArg::new(
        "ball_start",
        "0 (column 0, moving down-right), 1 (column 9, moving down-left) or random",
        "random",
    ),
    EnvArg::new(
        "trail",
        "true or false: false leaves the trail channel empty (one board no longer shows where the ball goes)",
        "true",
    ),
];

/// Every registered environment, in the order `env list` shows them.
pub fn entries() -> &'static [EnvEntry] {
    ENTRIES
}

/// The ids of the registered environments that have a transition table (the ones
/// dynamic programming and `env table` work on).
pub fn tabular_ids() -> Vec<&'static str> {
    ENTRIES
        .iter()
        .filter(|e| e.make(&[]).is_ok_and(|env| env.tabular().is_some()))
        .map(|e| e.id)
        .collect()
}

/// Finds an entry by id or alias, case-insensitively.
pub fn find(id: &str) -> Result<&'static EnvEntry, EnvError> {
    let wanted = id.trim();
    ENTRIES
        .iter()
        .find(|e| {
            e.id.eq_ignore_ascii_case(wanted) || e.aliases.iter().any(|a| a.eq_ignore_ascii_case(wanted))
        })
        .ok_or_else(|| {
            let ids: Vec<&str> = ENTRIES.iter().map(|e| e.id).collect();
            let aliases: Vec<&str> = ENTRIES.iter().flat_map(|e| e.aliases.iter().copied()).collect();
            let mut suggestion = did_you_mean(wanted, &ids);
            if suggestion.is_empty() {
                suggestion = did_you_mean(wanted, &aliases);
            }
            EnvError::UnknownEnv {
                id: id.to_string(),
                suggestion,
                known: ids.join(", "),
            }
        })
}

/// Makes an environment from its id and `K=V` arguments, wrapped in its time limit.
pub fn make(id: &str, args: &[(String, String)]) -> Result<Box<dyn Env>, EnvError> {
    find(id)?.make(args)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// `(name, value)` pairs as the owned strings `make` and the agents take (the other
    /// modules' tests use it too).
    pub(crate) fn pairs(items: &[(&str, &str)]) -> Vec<(String, String)> {
        items
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    }

    #[test]
    fn ids_and_aliases_match_case_insensitively() {
        for (id, want) in [
            ("taxi", "Taxi-v3"),
            ("TAXI-V3", "Taxi-v3"),
            ("cartpole", "CartPole-v1"),
            ("frozenlake", "FrozenLake-v1"),
            ("gridworld", "GridWorld-4x3"),
            ("dicegame", "DiceGame"),
        ] {
            assert_eq!(make(id, &[]).unwrap().id(), want);
        }
    }

    #[test]
    fn unknown_id_suggests_the_nearest() {
        let err = make("CartPol-v1", &[]).err().unwrap();
        assert!(err.to_string().contains("did you mean `CartPole-v1`"), "{err}");
    }

    #[test]
    fn bad_args_name_the_value() {
        let err = make("FrozenLake-v1", &pairs(&[("is_slippery", "maybe")]))
            .err()
            .unwrap();
        assert!(err.to_string().contains("`maybe`") && err.to_string().contains("true or false"));
        let err = make("GridWorld-4x3", &pairs(&[("noise", "1")])).err().unwrap();
        assert!(err.to_string().contains("[0, 1)"), "{err}");
        let err = make("Taxi-v3", &pairs(&[("is_slippery", "true")])).err().unwrap();
        assert!(err.to_string().contains("max_episode_steps"), "{err}");
    }

    #[test]
    fn time_limits_follow_the_registration() {
        let limit = |id: &str, args: &[(&str, &str)]| make(id, &pairs(args)).unwrap().max_episode_steps();
        assert_eq!(limit("CartPole-v1", &[]), Some(500));
        assert_eq!(limit("CartPole-v0", &[]), Some(200));
        assert_eq!(limit("FrozenLake-v1", &[("map_name", "8x8")]), Some(100));
        assert_eq!(limit("FrozenLake8x8-v1", &[]), Some(200));
        assert_eq!(limit("Taxi-v3", &[("max_episode_steps", "7")]), Some(7));
        assert_eq!(limit("DiceGame", &[]), None);
    }

    /// Each row's facts reach the environment it makes, and its summary states the same
    /// time limit.
    #[test]
    fn every_row_makes_what_it_registers() {
        for entry in entries() {
            let env = make(entry.id, &[]).unwrap();
            assert_eq!(env.id(), entry.id);
            assert_eq!(env.max_episode_steps(), entry.max_episode_steps, "{}", entry.id);
            assert_eq!(env.reward_threshold(), entry.reward_threshold, "{}", entry.id);
            let limit = match entry.max_episode_steps {
                Some(n) => format!("{n}-step limit"),
                None => "no step limit".to_string(),
            };
            assert!(entry.summary.contains(&limit), "{}: {}", entry.id, entry.summary);
        }
    }

    #[test]
    fn the_success_rule_is_the_registrations() {
        let end = |reward, terminated, truncated| crate::rl::env::Step {
            obs: crate::rl::env::Obs::Discrete(0),
            reward,
            terminated,
            truncated,
        };
        let cartpole = make("CartPole-v1", &[]).unwrap();
        assert!(cartpole.is_success(&end(1.0, false, true)));
        assert!(!cartpole.is_success(&end(1.0, true, false)));
        let taxi = make("Taxi-v3", &[]).unwrap();
        assert!(taxi.is_success(&end(20.0, true, false)));
        assert!(!taxi.is_success(&end(-1.0, false, true)));
    }

    /// On Bandit-10 and MaxBias a success is the best choice, whatever the reward: a
    /// positive pull of a poor arm is no success, nor is Left from A.
    #[test]
    fn the_best_action_is_the_success_where_one_choice_is_the_point() {
        let mut bandit = make("Bandit-10", &[]).unwrap();
        let mut rewarded_misses = 0;
        for seed in 0..20 {
            for arm in 0..10 {
                bandit.reset(Some(seed));
                let step = bandit.step(arm).unwrap();
                let best = bandit.took_a_best_action().expect("a pull is a choice");
                assert_eq!(bandit.is_success(&step), best, "seed {seed}, arm {arm}");
                rewarded_misses += usize::from(!best && step.reward > 0.0);
            }
        }
        assert!(rewarded_misses > 0, "some poor arm pays a positive reward once");
        let mut max_bias = make("MaxBias", &[]).unwrap();
        for (action, success) in [(1, true), (0, false)] {
            max_bias.reset(Some(0));
            let mut step = max_bias.step(action).unwrap();
            while !step.done() {
                step = max_bias.step(0).unwrap();
            }
            assert_eq!(max_bias.is_success(&step), success, "first action {action}");
        }
    }
}
