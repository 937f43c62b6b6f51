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

use super::TabularCore;
use crate::rl::env::{DiceFrame, Env, EnvError, Frame, Obs, ObservationSpace, Step, check_action};
use crate::rl::tabular::{TabularModel, Transition};

pub const ACTION_NAMES: &[&str] = &["stay", "quit"];
pub const STATE_NAMES: &[&str] = &["in", "end"];

pub const IN: usize = 0;
pub const END: usize = 1;
pub const STAY: usize = 0;
pub const QUIT: usize = 1;

fn build_table() -> TabularModel {
    let t = |prob, next, reward, terminated| Transition {
        prob,
        next,
        reward,
        terminated,
    };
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
#[derive(Clone, Debug)]
pub struct DiceGame {
    core: TabularCore,
    last_roll: Option<u8>,
}

impl Default for DiceGame {
    fn default() -> Self {
        Self::new()
    }
}

impl DiceGame {
    pub fn new() -> Self {
        Self {
            core: TabularCore::new(build_table()),
            last_roll: None,
        }
    }

    /// The die's last roll, 1..=6, if the last step was a stay in the game.
    pub fn last_roll(&self) -> Option<u8> {
        self.last_roll
    }
}

impl Env for DiceGame {
    fn id(&self) -> &str {
        "DiceGame"
    }

    fn reset(&mut self, seed: Option<u64>) -> Obs {
        self.last_roll = None;
        Obs::Discrete(self.core.reset(seed))
    }

    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        check_action(self, action)?;
        let from = self.core.state;
        let (entry, t) = self.core.step_indexed(action);
        self.last_roll = (from == IN && action == STAY).then_some(entry as u8 + 1);
        Ok(Step {
            obs: Obs::Discrete(t.next),
            reward: t.reward,
            terminated: t.terminated,
            truncated: false,
        })
    }

    fn n_actions(&self) -> usize {
        2
    }

    fn action_names(&self) -> &'static [&'static str] {
        ACTION_NAMES
    }

    fn observation_space(&self) -> ObservationSpace {
        ObservationSpace::Discrete(2)
    }

    fn state(&self) -> Obs {
        Obs::Discrete(self.core.state)
    }

    fn set_state(&mut self, state: Obs) -> Result<(), EnvError> {
        self.core.state = self.core.check_state("DiceGame", state)?;
        self.core.last_action = None;
        self.last_roll = None;
        Ok(())
    }

    fn set_last_action(&mut self, action: Option<usize>) {
        self.core.last_action = action.filter(|a| *a < 2);
    }

    /// `0`/`1`, or the state names `in`/`end`.
    fn parse_state(&self, text: &str) -> Result<Obs, EnvError> {
        match STATE_NAMES
            .iter()
            .position(|n| n.eq_ignore_ascii_case(text.trim()))
        {
            Some(s) => Ok(Obs::Discrete(s)),
            None => self.core.parse_state("DiceGame", text),
        }
    }

    fn frame(&self) -> Frame {
        Frame::Dice(DiceFrame {
            state: self.core.state,
            last_roll: self.last_roll,
            last_action: self.core.last_action,
        })
    }

    fn ansi(&self) -> String {
        let mut out = String::new();
        match self.core.last_action {
            Some(a) => out.push_str(&format!("  ({})\n", ACTION_NAMES[a])),
            None => out.push('\n'),
        }
        if let Some(roll) = self.last_roll {
            let verdict = if roll <= 2 { "the game ends" } else { "play on" };
            out.push_str(&format!("rolled a {roll}: {verdict}\n"));
        }
        out.push_str(if self.core.state == IN {
            "in the game: stay (+3, then roll) or quit (+5)?\n"
        } else {
            "the game has ended\n"
        });
        out
    }

    fn tabular(&self) -> Option<&TabularModel> {
        Some(&self.core.model)
    }

    fn clone_box(&self) -> Box<dyn Env> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
