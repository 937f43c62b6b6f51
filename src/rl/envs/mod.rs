//! The environments and the registry that makes them by id (Gymnasium's ids, matched
//! case-insensitively, with short aliases) plus `K=V` arguments.
//!
//! Every environment made here is wrapped in [`TimeLimit`], which also refuses to step an
//! episode that has ended. Every environment accepts `max_episode_steps=N` (or `none`) on
//! top of its own arguments.

pub mod cartpole;
pub mod dice;
pub mod frozen_lake;
pub mod gridworld;
mod tabular_core;
pub mod taxi;

pub use tabular_core::TabularCore;

use crate::rl::env::{Env, EnvError, TimeLimit};
use crate::rl::params::did_you_mean;

/// What `rltutor env list` shows of an environment.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvEntry {
    pub id: &'static str,
    pub aliases: &'static [&'static str],
    pub summary: &'static str,
    /// `(name, accepted values / meaning, default)`.
    pub args: &'static [(&'static str, &'static str, &'static str)],
}

const MAX_STEPS_ARG: (&str, &str, &str) = (
    "max_episode_steps",
    "a whole number >= 1, or `none`: cut episodes off after this many steps",
    "the registered limit",
);

static ENTRIES: &[EnvEntry] = &[
    EnvEntry {
        id: "CartPole-v1",
        aliases: &["cartpole"],
        summary: "balance a pole on a cart; 500-step limit, solved at a mean return of 475",
        args: &[(MAX_STEPS_ARG.0, MAX_STEPS_ARG.1, "500")],
    },
    EnvEntry {
        id: "CartPole-v0",
        aliases: &[],
        summary: "CartPole with a 200-step limit, solved at 195",
        args: &[(MAX_STEPS_ARG.0, MAX_STEPS_ARG.1, "200")],
    },
    EnvEntry {
        id: "FrozenLake-v1",
        aliases: &["frozenlake"],
        summary: "cross a frozen lake from S to G without falling into a hole H; 100-step limit",
        args: &[
            ("map_name", "4x4 or 8x8", "4x4"),
            (
                "is_slippery",
                "true or false: move as intended only 1/3 of the time",
                "true",
            ),
            (
                "desc",
                "a custom map, rows separated by commas (e.g. SFFF,FHFH,FFFH,HFFG): S, F, H, G only, one S, at least one G",
                "none",
            ),
            (MAX_STEPS_ARG.0, MAX_STEPS_ARG.1, "100"),
        ],
    },
    EnvEntry {
        id: "FrozenLake8x8-v1",
        aliases: &[],
        summary: "FrozenLake on the 8x8 map, slippery, 200-step limit",
        args: &[
            ("is_slippery", "true or false", "true"),
            (MAX_STEPS_ARG.0, MAX_STEPS_ARG.1, "200"),
        ],
    },
    EnvEntry {
        id: "Taxi-v3",
        aliases: &["taxi"],
        summary: "pick up a passenger and drop them at their destination; 500 states, 6 actions, 200-step limit",
        args: &[(MAX_STEPS_ARG.0, MAX_STEPS_ARG.1, "200")],
    },
    EnvEntry {
        id: "GridWorld-4x3",
        aliases: &["gridworld"],
        summary: "the Russell-Norvig 4x3 world: +1 and -1 exits, a wall, noisy moves; 100-step limit",
        args: &[
            (
                "living_reward",
                "a number: the reward of every step from a non-terminal cell",
                "-0.04",
            ),
            (
                "noise",
                "a number in [0, 1): the chance of slipping to one of the two perpendicular directions",
                "0.2",
            ),
            (MAX_STEPS_ARG.0, MAX_STEPS_ARG.1, "100"),
        ],
    },
    EnvEntry {
        id: "GridWorld-4x4",
        aliases: &[],
        summary: "the Sutton-Barto 4x4 world (Example 4.1): terminal corners, -1 per step, deterministic; 100-step limit",
        args: &[(MAX_STEPS_ARG.0, MAX_STEPS_ARG.1, "100")],
    },
    EnvEntry {
        id: "DiceGame",
        aliases: &["dice"],
        summary: "stay (+3, then a die: 1 or 2 ends the game) or quit (+5, the game ends); no step limit",
        args: &[(MAX_STEPS_ARG.0, MAX_STEPS_ARG.1, "none")],
    },
];

/// Every registered environment, in the order `env list` shows them.
pub fn entries() -> &'static [EnvEntry] {
    ENTRIES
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
    let entry = find(id)?;
    let args = Args::new(entry, args)?;
    let max_steps = |registered: Option<usize>| args.max_episode_steps(registered);
    let env: Box<dyn Env> = match entry.id {
        "CartPole-v1" => Box::new(TimeLimit::new(cartpole::CartPole::v1(), max_steps(Some(500))?)),
        "CartPole-v0" => Box::new(TimeLimit::new(cartpole::CartPole::v0(), max_steps(Some(200))?)),
        "FrozenLake-v1" => {
            let desc = args.get("desc");
            let map_name = args.get("map_name");
            let rows: Vec<String> = match (desc, map_name) {
                (Some(_), Some(_)) => {
                    return Err(EnvError::BadArg {
                        key: "desc".into(),
                        value: desc.unwrap_or_default().into(),
                        expected: "either desc or map_name, not both".into(),
                    });
                }
                (Some(text), None) => frozen_lake::parse_desc(text)?,
                (None, name) => frozen_lake::named_map(name.unwrap_or("4x4"))?,
            };
            let slippery = args.bool("is_slippery", true)?;
            let lake = frozen_lake::FrozenLake::new("FrozenLake-v1", &rows, slippery);
            Box::new(TimeLimit::new(lake, max_steps(Some(100))?))
        }
        "FrozenLake8x8-v1" => {
            let rows = frozen_lake::named_map("8x8")?;
            let slippery = args.bool("is_slippery", true)?;
            let lake = frozen_lake::FrozenLake::new("FrozenLake8x8-v1", &rows, slippery);
            Box::new(TimeLimit::new(lake, max_steps(Some(200))?))
        }
        "Taxi-v3" => Box::new(TimeLimit::new(taxi::Taxi::new(), max_steps(Some(200))?)),
        "GridWorld-4x3" => {
            let living_reward = args.float(
                "living_reward",
                -0.04,
                f64::NEG_INFINITY,
                f64::INFINITY,
                "a number",
            )?;
            let noise = args.float("noise", 0.2, 0.0, 1.0, "a number in [0, 1)")?;
            if noise >= 1.0 {
                return Err(EnvError::BadArg {
                    key: "noise".into(),
                    value: args.get("noise").unwrap_or_default().into(),
                    expected: "a number in [0, 1)".into(),
                });
            }
            let world = gridworld::GridWorld::russell_norvig(living_reward, noise);
            Box::new(TimeLimit::new(world, max_steps(Some(100))?))
        }
        "GridWorld-4x4" => Box::new(TimeLimit::new(
            gridworld::GridWorld::sutton_barto(),
            max_steps(Some(100))?,
        )),
        "DiceGame" => Box::new(TimeLimit::new(dice::DiceGame::new(), max_steps(None)?)),
        other => unreachable!("registered environment {other} has no constructor"),
    };
    Ok(env)
}

/// The error for an action out of range, kept out of line so that the step functions
/// stay small enough to inline into the caller's loop.
#[cold]
#[inline(never)]
fn refuse_action(env: &dyn Env, action: usize) -> EnvError {
    match crate::rl::env::check_action(env, action) {
        Err(e) => e,
        Ok(()) => unreachable!("refuse_action is only called for an action out of range"),
    }
}

/// The `K=V` arguments of one `make` call, checked against the entry's accepted names.
struct Args<'a> {
    pairs: &'a [(String, String)],
}

impl<'a> Args<'a> {
    fn new(entry: &EnvEntry, pairs: &'a [(String, String)]) -> Result<Self, EnvError> {
        let names: Vec<&str> = entry.args.iter().map(|a| a.0).collect();
        for (i, (key, value)) in pairs.iter().enumerate() {
            if !names.contains(&key.as_str()) {
                return Err(EnvError::UnknownArg {
                    env: entry.id.to_string(),
                    key: key.clone(),
                    suggestion: did_you_mean(key, &names),
                    accepted: names.join(", "),
                });
            }
            if pairs[..i].iter().any(|(k, _)| k == key) {
                return Err(EnvError::BadArg {
                    key: key.clone(),
                    value: value.clone(),
                    expected: "each argument given once".into(),
                });
            }
        }
        Ok(Self { pairs })
    }

    fn get(&self, key: &str) -> Option<&'a str> {
        self.pairs.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    fn bad(key: &str, value: &str, expected: &str) -> EnvError {
        EnvError::BadArg {
            key: key.to_string(),
            value: value.to_string(),
            expected: expected.to_string(),
        }
    }

    fn bool(&self, key: &str, default: bool) -> Result<bool, EnvError> {
        match self.get(key) {
            None => Ok(default),
            Some(v) if v.eq_ignore_ascii_case("true") => Ok(true),
            Some(v) if v.eq_ignore_ascii_case("false") => Ok(false),
            Some(v) => Err(Self::bad(key, v, "true or false")),
        }
    }

    /// A finite number in `[min, max]`.
    fn float(&self, key: &str, default: f64, min: f64, max: f64, expected: &str) -> Result<f64, EnvError> {
        match self.get(key) {
            None => Ok(default),
            Some(v) => match v.parse::<f64>() {
                Ok(x) if x.is_finite() && x >= min && x <= max => Ok(x),
                _ => Err(Self::bad(key, v, expected)),
            },
        }
    }

    fn max_episode_steps(&self, registered: Option<usize>) -> Result<Option<usize>, EnvError> {
        let key = MAX_STEPS_ARG.0;
        match self.get(key) {
            None => Ok(registered),
            Some(v) if v.eq_ignore_ascii_case("none") => Ok(None),
            Some(v) => match v.parse::<usize>() {
                Ok(n) if n >= 1 => Ok(Some(n)),
                _ => Err(Self::bad(key, v, "a whole number >= 1, or `none`")),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pairs(items: &[(&str, &str)]) -> Vec<(String, String)> {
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
}
