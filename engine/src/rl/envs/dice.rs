//! The dice game, the course notes' first MDP.
//!
//! ## Description
//! Each round you either quit, and take 5, or stay, take 3 and roll a die: on a 1 or a 2 the
//! game ends, otherwise you play another round. Is staying worth it?
//!
//! ## Actions
//! `Discrete(2)`: 0 stay, 1 quit.
//!
//! ## Observations
//! `Discrete(2)`: 0 in the game, 1 the game has ended.
//!
//! ## Rewards
//! stay: +3; quit: +5.
//!
//! ## Starting state
//! In the game (state 0).
//!
//! ## Episode end
//! Terminated when the die shows 1 or 2 after a stay (probability 2/6), or on quitting.
//! The end state is absorbing (`[1.0, 1, 0, true]`). No time limit unless
//! `max_episode_steps` is given.
//!
//! ## Arguments
//! `max_episode_steps`.
//!
//! ## Transition table
//! `P[0][stay]` lists one entry per die face 1..6, each with probability 1/6 (faces 1 and 2
//! end the game), so the face rolled is the entry drawn and the game can show it.

use super::common::last_action_line;
use super::tabular_env::{TabularEnv, TabularWorld, parse_state_index};
use crate::rl::env::{DiceFrame, EnvError, Frame};
use crate::rl::tabular::{TabularModel, Transition};

pub const ACTION_NAMES: &[&str] = &["stay", "quit"];
pub const STATE_NAMES: &[&str] = &["in", "end"];

pub const IN: usize = 0;
pub const END: usize = 1;
pub const STAY: usize = 0;
pub const QUIT: usize = 1;

fn build_table() -> TabularModel {
    let t = Transition::new;
    let stay: Vec<Transition> = (1..=6)
        .map(|face| {
            if face <= 2 {
                t(1.0 / 6.0, END, 3.0, true)
            } else {
                t(1.0 / 6.0, IN, 3.0, false)
            }
        })
        .collect();
    let absorbing = vec![t(1.0, END, 0.0, true)];
    TabularModel::new(
        vec![
            vec![stay, vec![t(1.0, END, 5.0, true)]],
            vec![absorbing.clone(), absorbing],
        ],
        vec![(IN, 1.0)],
    )
}

/// The dice game; see the module documentation.
pub type DiceGame = TabularEnv<Die>;

/// The die, which remembers its last roll for the frame and the text.
#[derive(Clone, Debug, Default)]
pub struct Die {
    last_roll: Option<u8>,
}

impl Default for DiceGame {
    fn default() -> Self {
        Self::new()
    }
}

impl DiceGame {
    pub fn new() -> Self {
        TabularEnv::from_table(Die::default(), build_table())
    }

    /// The die's last roll, 1..=6, if the last step was a stay in the game.
    pub fn last_roll(&self) -> Option<u8> {
        self.world().last_roll
    }
}

impl TabularWorld for Die {
    const ACTION_NAMES: &'static [&'static str] = ACTION_NAMES;
    const DRAWS_FOR_CERTAIN_OUTCOMES: bool = true;

    fn id(&self) -> &'static str {
        "DiceGame"
    }

    /// A stay in the game rolls the die: the entry drawn is the face (see the table).
    fn after_step(&mut self, from: usize, action: usize, entry: usize) {
        self.last_roll = (from == IN && action == STAY).then_some(entry as u8 + 1);
    }

    fn on_new_episode(&mut self) {
        self.last_roll = None;
    }

    fn frame(&self, state: usize, last_action: Option<usize>) -> Frame {
        Frame::Dice(DiceFrame {
            state,
            last_roll: self.last_roll,
            last_action,
        })
    }

    fn ansi(&self, state: usize, last_action: Option<usize>) -> String {
        let mut out = last_action_line(ACTION_NAMES, last_action);
        if let Some(roll) = self.last_roll {
            let verdict = if roll <= 2 { "the game ends" } else { "play on" };
            out.push_str(&format!("rolled a {roll}: {verdict}\n"));
        }
        out.push_str(if state == IN {
            "in the game: stay (+3, then roll) or quit (+5)?\n"
        } else {
            "the game has ended\n"
        });
        out
    }

    /// `0`/`1`, or the state names `in`/`end`.
    fn parse_state(&self, text: &str, n_states: usize) -> Result<usize, EnvError> {
        match STATE_NAMES
            .iter()
            .position(|n| n.eq_ignore_ascii_case(text.trim()))
        {
            Some(s) => Ok(s),
            None => parse_state_index(self.id(), text, n_states),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::env::Env;

    #[test]
    fn the_roll_decides_the_end() {
        let mut game = DiceGame::new();
        for seed in 0..50 {
            game.reset(Some(seed));
            let step = game.step(STAY).unwrap();
            let roll = game.last_roll().unwrap();
            assert!((1..=6).contains(&roll));
            assert_eq!(step.terminated, roll <= 2);
            assert_eq!(step.reward, 3.0);
        }
    }

    #[test]
    fn staying_is_worth_nine_in_expectation() {
        // V(in) = max(5, 3 + 4/6 V(in)) = 9 with gamma = 1.
        let game = DiceGame::new();
        let m = game.tabular().unwrap();
        let mut v = [0.0, 0.0];
        for _ in 0..200 {
            v[IN] = m.backup(IN, STAY, 1.0, &v).max(m.backup(IN, QUIT, 1.0, &v));
        }
        assert!((v[IN] - 9.0).abs() < 1e-9, "{}", v[IN]);
    }
}
