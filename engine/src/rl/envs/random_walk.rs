//! The random walk of Sutton & Barto 2nd ed., Example 6.2 (and its 19-state version of
//! Example 7.1).
//!
//! ## Description
//! A row of states between two ends: `0 A B C D E 1`. Every episode starts in the middle
//! (C) and moves one state left or right per step until it leaves by an end. The book's walk
//! is a Markov reward process, left and right with equal chance: here the walker chooses, so
//! the book's process is this walk under the uniformly random policy (what the prediction
//! agents follow on it), and play mode lets a student walk it.
//!
//! ## Actions
//! `Discrete(2)`: 0 Left, 1 Right.
//!
//! ## Observations
//! `Discrete(states + 2)`: 0 the left end, 1..=states the letters A, B, …, states + 1 the
//! right end.
//!
//! ## Rewards
//! +1 for leaving by the right end. Leaving by the left end gives 0 on the 5-state walk
//! (Example 6.2) and −1 on the 19-state one (Example 7.1: "a reward of −1 on the left"). All
//! other steps 0. With γ = 1, the true values under the random policy lie on a straight line
//! between the ends' rewards: 1/6, 2/6, …, 5/6 for A–E ([`true_values`]).
//!
//! ## Starting state
//! The middle state (C; J on the 19-state walk).
//!
//! ## Episode end
//! Terminated on reaching an end (the ends are absorbing, `[1.0, s, 0, true]`). No time limit.
//!
//! ## Arguments
//! `states` (5 or 19), `max_episode_steps`.

use super::args::Args;
use super::common::{colorize, last_action_line};
use super::tabular_env::{TabularEnv, TabularWorld, parse_state_index};
use crate::rl::env::{EnvError, EpisodeMetric, Frame, LearnedValues, Obs, WalkFrame};
use crate::rl::tabular::{TabularModel, Transition};

pub const ACTION_NAMES: &[&str] = &["Left", "Right"];
pub const LEFT: usize = 0;
pub const RIGHT: usize = 1;

/// The walk; see the module documentation.
pub type RandomWalk = TabularEnv<Walk>;

/// The row of states and what its ends pay.
#[derive(Clone, Debug, PartialEq)]
pub struct Walk {
    /// The non-terminal states (5 or 19).
    pub states: usize,
    pub left_reward: f64,
    pub right_reward: f64,
}

impl Walk {
    /// The book's walks: 5 states with 0 on the left, 19 with −1.
    pub fn book(states: usize) -> Self {
        Self {
            states,
            left_reward: if states == 5 { 0.0 } else { -1.0 },
            right_reward: 1.0,
        }
    }

    /// The right end's index.
    pub fn right_end(&self) -> usize {
        self.states + 1
    }

    /// A state's name: its letter, or `0`/`1` style the end's reward.
    pub fn state_name(&self, s: usize) -> String {
        match s {
            0 => format_reward(self.left_reward),
            s if s == self.right_end() => format_reward(self.right_reward),
            s => char::from(b'A' + (s - 1) as u8).to_string(),
        }
    }

    fn table(&self) -> TabularModel {
        let t = Transition::new;
        let end = self.right_end();
        let p = (0..=end)
            .map(|s| {
                if s == 0 || s == end {
                    return vec![vec![t(1.0, s, 0.0, true)]; 2];
                }
                let to = |next: usize| {
                    if next == 0 {
                        t(1.0, next, self.left_reward, true)
                    } else if next == end {
                        t(1.0, next, self.right_reward, true)
                    } else {
                        t(1.0, next, 0.0, false)
                    }
                };
                vec![vec![to(s - 1)], vec![to(s + 1)]]
            })
            .collect();
        TabularModel::new(p, vec![(end / 2, 1.0)])
    }
}

fn format_reward(r: f64) -> String {
    if r > 0.0 { format!("+{r}") } else { format!("{r}") }
}

/// The true values under the random policy with γ = 1, every state (ends 0): the chance of
/// leaving right from state `i` is `i / (states + 1)` (gambler's ruin), so
/// `V(i) = left + (right − left) · i / (states + 1)`.
pub fn true_values(walk: &Walk) -> Vec<f64> {
    let end = walk.right_end();
    (0..=end)
        .map(|i| {
            if i == 0 || i == end {
                0.0
            } else {
                walk.left_reward + (walk.right_reward - walk.left_reward) * i as f64 / end as f64
            }
        })
        .collect()
}

/// `RandomWalk-5` with `states=5` or `states=19`.
pub fn from_args(args: &Args) -> Result<RandomWalk, EnvError> {
    let text = args.text("states");
    match text.trim() {
        "5" => Ok(RandomWalk::new(Walk::book(5))),
        "19" => Ok(RandomWalk::new(Walk::book(19))),
        _ => Err(EnvError::BadArg {
            key: "states".into(),
            value: text.to_string(),
            expected: "5 (Example 6.2) or 19 (Example 7.1)".into(),
        }),
    }
}

impl RandomWalk {
    pub fn new(walk: Walk) -> Self {
        let table = walk.table();
        TabularEnv::from_table(walk, table)
    }
}

impl TabularWorld for Walk {
    const ACTION_NAMES: &'static [&'static str] = ACTION_NAMES;

    fn id(&self) -> &'static str {
        "RandomWalk-5"
    }

    fn frame(&self, state: usize, last_action: Option<usize>) -> Frame {
        Frame::Walk(WalkFrame {
            names: (0..=self.right_end()).map(|s| self.state_name(s)).collect(),
            agent: state,
            last_action,
        })
    }

    /// The last action line, then the row with the walker's state on a red background:
    /// `0 A B [C] D E +1`.
    fn ansi(&self, state: usize, last_action: Option<usize>) -> String {
        let mut out = last_action_line(ACTION_NAMES, last_action);
        let cells: Vec<String> = (0..=self.right_end())
            .map(|s| {
                let name = self.state_name(s);
                if s == state { colorize(&name, "41") } else { name }
            })
            .collect();
        out.push_str(&cells.join(" "));
        out.push('\n');
        out
    }

    /// `rms_error`: the root-mean-square error over A–E (or A–S) of the learner's V against
    /// [`true_values`], the measure of Figure 6.2 (for learners that keep state values).
    fn episode_metric(&self, learned: &mut LearnedValues<'_>) -> Option<EpisodeMetric> {
        let estimates = learned(&Obs::Discrete(self.right_end() / 2))?;
        let truth = true_values(self);
        if estimates.len() != truth.len() {
            return None;
        }
        let squares: f64 = (1..=self.states).map(|s| (estimates[s] - truth[s]).powi(2)).sum();
        Some(EpisodeMetric {
            name: "rms_error",
            value: (squares / self.states as f64).sqrt(),
        })
    }

    /// An index, or a letter (`C`, case-insensitive).
    fn parse_state(&self, text: &str, n_states: usize) -> Result<usize, EnvError> {
        let t = text.trim();
        let letter = (1..=self.states).find(|&s| self.state_name(s).eq_ignore_ascii_case(t));
        match letter {
            Some(s) => Ok(s),
            None => parse_state_index(self.id(), text, n_states),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::env::Env;

    /// Policy evaluation of the random policy on the table gives the closed form.
    #[test]
    fn the_true_values_are_the_tables() {
        for states in [5, 19] {
            let walk = Walk::book(states);
            let env = RandomWalk::new(walk.clone());
            let m = env.tabular().unwrap();
            let mut v = vec![0.0; m.n_states()];
            for _ in 0..5000 {
                for s in 0..m.n_states() {
                    v[s] = 0.5 * m.backup(s, LEFT, 1.0, &v) + 0.5 * m.backup(s, RIGHT, 1.0, &v);
                }
            }
            for (got, want) in v.iter().zip(true_values(&walk)) {
                assert!((got - want).abs() < 1e-9, "{states}: {got} vs {want}");
            }
        }
        let five = true_values(&Walk::book(5));
        assert!((five[1] - 1.0 / 6.0).abs() < 1e-12 && (five[5] - 5.0 / 6.0).abs() < 1e-12);
    }
}
