//! FrozenLake, as Gymnasium's `toy_text/frozen_lake.py`.
//!
//! ## Description
//! Cross a frozen lake from the start `S` to the goal `G` walking on frozen tiles `F`
//! without falling into a hole `H`. On slippery ice the agent moves in the intended
//! direction only 1/3 of the time, and otherwise to one of the two perpendicular directions.
//!
//! ## Actions
//! `Discrete(4)`: 0 Left, 1 Down, 2 Right, 3 Up.
//!
//! ## Observations
//! `Discrete(nrow * ncol)`: the agent's cell, `state = row * ncol + col` (row 0 on top).
//!
//! ## Rewards
//! 1 for entering `G`, 0 otherwise.
//!
//! ## Starting state
//! The `S` cell.
//!
//! ## Episode end
//! Terminated on entering `H` or `G` (both are absorbing in the table: `[1.0, s, 0, true]`
//! for every action). Truncated by the time limit: 100 steps for `FrozenLake-v1` (also with
//! the 8x8 map), 200 for `FrozenLake8x8-v1`.
//!
//! ## Arguments
//! `map_name` (`4x4` or `8x8`), `is_slippery` (default true), `desc` (custom rows, e.g.
//! `SFFF,FHFH,FFFH,HFFG`), `max_episode_steps`.
//!
//! ## Transition table
//! Slippery: for action `a`, the directions `[(a−1) mod 4, a, (a+1) mod 4]` in this order,
//! with probabilities `(1 − 1/3)/2`, `1/3`, `(1 − 1/3)/2` (the outer two are one ulp above
//! 1/3, and the three sum to exactly 1). Entries that land on the same cell are kept apart,
//! as Gymnasium lists them. Not slippery: one entry with probability 1.

use super::TabularCore;
use super::tabular_core::colorize;
use crate::rl::env::{Cell, Env, EnvError, Frame, GridFrame, Obs, ObservationSpace, Step};
use crate::rl::tabular::{TabularModel, Transition};

pub const ACTION_NAMES: &[&str] = &["Left", "Down", "Right", "Up"];

/// Gymnasium's `MAPS`.
pub const MAP_4X4: &[&str] = &["SFFF", "FHFH", "FFFH", "HFFG"];
pub const MAP_8X8: &[&str] = &[
    "SFFFFFFF", "FFFFFFFF", "FFFHFFFF", "FFFFFHFF", "FFFHFFFF", "FHHFFFHF", "FHFFHFHF", "FFFHFFFG",
];

/// The rows of a named map.
pub fn named_map(name: &str) -> Result<Vec<String>, EnvError> {
    let rows = match name.trim().to_ascii_lowercase().as_str() {
        "4x4" => MAP_4X4,
        "8x8" => MAP_8X8,
        _ => {
            return Err(EnvError::BadArg {
                key: "map_name".into(),
                value: name.into(),
                expected: "4x4 or 8x8".into(),
            });
        }
    };
    Ok(rows.iter().map(|r| r.to_string()).collect())
}

/// Parses and validates a custom map: comma-separated rows of equal length, only `S`, `F`,
/// `H`, `G`, exactly one `S` and at least one `G`.
pub fn parse_desc(text: &str) -> Result<Vec<String>, EnvError> {
    let bad = |why: &str| EnvError::BadArg {
        key: "desc".into(),
        value: text.into(),
        expected: format!(
            "rows of S, F, H, G separated by commas, all of the same length, with exactly one S and at least one G ({why})"
        ),
    };
    let rows: Vec<String> = text.split(',').map(|r| r.trim().to_ascii_uppercase()).collect();
    if rows.iter().any(|r| r.is_empty()) {
        return Err(bad("found an empty row"));
    }
    let ncol = rows[0].len();
    if rows.iter().any(|r| r.len() != ncol) {
        return Err(bad("the rows differ in length"));
    }
    if let Some(c) = rows.iter().flat_map(|r| r.chars()).find(|c| !"SFHG".contains(*c)) {
        return Err(bad(&format!("`{c}` is not a tile")));
    }
    let count = |tile: char| rows.iter().flat_map(|r| r.chars()).filter(|c| *c == tile).count();
    if count('S') != 1 {
        return Err(bad(&format!("found {} S", count('S'))));
    }
    if count('G') == 0 {
        return Err(bad("found no G"));
    }
    Ok(rows)
}

/// FrozenLake; see the module documentation.
#[derive(Clone, Debug)]
pub struct FrozenLake {
    id: &'static str,
    desc: Vec<Vec<u8>>,
    nrow: usize,
    ncol: usize,
    core: TabularCore,
}

impl FrozenLake {
    /// A lake on validated rows (see [`parse_desc`], [`named_map`]).
    pub fn new(id: &'static str, rows: &[String], is_slippery: bool) -> Self {
        let desc: Vec<Vec<u8>> = rows.iter().map(|r| r.as_bytes().to_vec()).collect();
        let model = build_table(&desc, is_slippery);
        Self {
            id,
            nrow: desc.len(),
            ncol: desc[0].len(),
            desc,
            core: TabularCore::new(model),
        }
    }

    pub fn nrow(&self) -> usize {
        self.nrow
    }

    pub fn ncol(&self) -> usize {
        self.ncol
    }
}

/// Where a move from `(row, col)` leads; off the grid leaves the agent in place.
fn inc(nrow: usize, ncol: usize, row: usize, col: usize, action: usize) -> (usize, usize) {
    match action {
        0 => (row, col.saturating_sub(1)),
        1 => ((row + 1).min(nrow - 1), col),
        2 => (row, (col + 1).min(ncol - 1)),
        _ => (row.saturating_sub(1), col),
    }
}

/// Gymnasium's `P` for a map, entry for entry.
#[allow(clippy::needless_range_loop, reason = "the loops of Gymnasium's construction")]
fn build_table(desc: &[Vec<u8>], is_slippery: bool) -> TabularModel {
    let (nrow, ncol) = (desc.len(), desc[0].len());
    let success_rate = 1.0 / 3.0;
    let fail_rate = (1.0 - success_rate) / 2.0;
    let outcome = |row: usize, col: usize, action: usize, prob: f64| {
        let (r, c) = inc(nrow, ncol, row, col, action);
        let letter = desc[r][c];
        Transition {
            prob,
            next: r * ncol + c,
            reward: if letter == b'G' { 1.0 } else { 0.0 },
            terminated: letter == b'G' || letter == b'H',
        }
    };
    let mut p = Vec::with_capacity(nrow * ncol);
    for row in 0..nrow {
        for col in 0..ncol {
            let s = row * ncol + col;
            let letter = desc[row][col];
            let actions = (0..4)
                .map(|a| {
                    if letter == b'G' || letter == b'H' {
                        vec![Transition {
                            prob: 1.0,
                            next: s,
                            reward: 0.0,
                            terminated: true,
                        }]
                    } else if is_slippery {
                        [(a + 3) % 4, a, (a + 1) % 4]
                            .into_iter()
                            .map(|b| outcome(row, col, b, if b == a { success_rate } else { fail_rate }))
                            .collect()
                    } else {
                        vec![outcome(row, col, a, 1.0)]
                    }
                })
                .collect();
            p.push(actions);
        }
    }
    // Gymnasium spreads the start over every `S` cell; a valid map has exactly one.
    let starts: Vec<usize> = (0..nrow * ncol)
        .filter(|&s| desc[s / ncol][s % ncol] == b'S')
        .collect();
    let initial = starts.iter().map(|&s| (s, 1.0 / starts.len() as f64)).collect();
    TabularModel::new(p, initial)
}

impl Env for FrozenLake {
    fn id(&self) -> &str {
        self.id
    }

    fn reset(&mut self, seed: Option<u64>) -> Obs {
        Obs::Discrete(self.core.reset(seed))
    }

    #[inline]
    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        if action >= 4 {
            return Err(super::refuse_action(self, action));
        }
        let t = self.core.step(action);
        Ok(Step {
            obs: Obs::Discrete(t.next),
            reward: t.reward,
            terminated: t.terminated,
            truncated: false,
        })
    }

    fn n_actions(&self) -> usize {
        4
    }

    fn action_names(&self) -> &'static [&'static str] {
        ACTION_NAMES
    }

    fn observation_space(&self) -> ObservationSpace {
        ObservationSpace::Discrete(self.nrow * self.ncol)
    }

    fn state(&self) -> Obs {
        Obs::Discrete(self.core.state)
    }

    fn set_state(&mut self, state: Obs) -> Result<(), EnvError> {
        self.core.state = self.core.check_state(self.id, state)?;
        self.core.last_action = None;
        Ok(())
    }

    fn set_last_action(&mut self, action: Option<usize>) {
        self.core.last_action = action.filter(|a| *a < 4);
    }

    fn parse_state(&self, text: &str) -> Result<Obs, EnvError> {
        self.core.parse_state(self.id, text)
    }

    fn frame(&self) -> Frame {
        let cells = self
            .desc
            .iter()
            .flatten()
            .map(|c| match c {
                b'S' => Cell::Start,
                b'H' => Cell::Hole,
                b'G' => Cell::Goal,
                _ => Cell::Free,
            })
            .collect();
        Frame::Grid(GridFrame {
            nrow: self.nrow,
            ncol: self.ncol,
            cells,
            agent: self.core.state,
            last_action: self.core.last_action,
        })
    }

    /// Gymnasium's `_render_text`: the last action line (or an empty line), then the map
    /// with the agent's cell on a red background.
    fn ansi(&self) -> String {
        let (row, col) = (self.core.state / self.ncol, self.core.state % self.ncol);
        let mut out = String::new();
        match self.core.last_action {
            Some(a) => out.push_str(&format!("  ({})\n", ACTION_NAMES[a])),
            None => out.push('\n'),
        }
        for (r, line) in self.desc.iter().enumerate() {
            for (c, &letter) in line.iter().enumerate() {
                let letter = (letter as char).to_string();
                if (r, c) == (row, col) {
                    out.push_str(&colorize(&letter, "41"));
                } else {
                    out.push_str(&letter);
                }
            }
            out.push('\n');
        }
        out
    }

    fn tabular(&self) -> Option<&crate::rl::tabular::TabularModel> {
        Some(&self.core.model)
    }

    fn reward_threshold(&self) -> Option<f64> {
        // Gymnasium's registrations: 0.70 for FrozenLake-v1 (any map), 0.85 for FrozenLake8x8-v1.
        Some(if self.id == "FrozenLake8x8-v1" { 0.85 } else { 0.70 })
    }

    fn clone_box(&self) -> Box<dyn Env> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slip_probabilities_are_gymnasiums() {
        let lake = FrozenLake::new("FrozenLake-v1", &named_map("4x4").unwrap(), true);
        let probs: Vec<f64> = lake.core.model.outcomes(0, 0).iter().map(|t| t.prob).collect();
        assert_eq!(
            probs,
            [0.33333333333333337, 0.3333333333333333, 0.33333333333333337]
        );
        assert_eq!(probs.iter().sum::<f64>(), 1.0);
    }

    #[test]
    fn custom_maps_are_validated() {
        assert!(parse_desc("SFFF,FHFH,FFFH,HFFG").is_ok());
        for bad in [
            "SFF,FHFH",
            "SFFX,FFFG",
            "FFFF,FFFG",
            "SSFF,FFFG",
            "SFFF,FFFF",
            "SF,,FG",
        ] {
            assert!(parse_desc(bad).is_err(), "{bad}");
        }
    }
}
