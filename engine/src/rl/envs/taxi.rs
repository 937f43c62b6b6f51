//! Taxi, as Gymnasium's `toy_text/taxi.py` (Taxi-v3; Gymnasium 1.4's Taxi-v4 with its
//! defaults is the same).
//!
//! ## Description
//! A 5x5 grid with four landmarks R(ed), G(reen), Y(ellow) and B(lue). The taxi starts on
//! a random cell, the passenger waits at one landmark and wants to go to another. Drive to
//! the passenger, pick them up, drive to the destination and drop them off.
//!
//! ```text
//! +---------+
//! |R: | : :G|
//! | : | : : |
//! | : : : : |
//! | | : | : |
//! |Y| : |B: |
//! +---------+
//! ```
//!
//! ## Actions
//! `Discrete(6)`: 0 South, 1 North, 2 East, 3 West, 4 Pickup, 5 Dropoff.
//!
//! ## Observations
//! `Discrete(500)`: `state = ((taxi_row * 5 + taxi_col) * 5 + passenger) * 4 + destination`,
//! where `passenger` is 0..3 (waiting at R, G, Y, B) or 4 (in the taxi), and `destination`
//! is 0..3. See [`encode`] and [`decode`].
//!
//! ## Rewards
//! −1 per step (moves into a wall or the border leave the taxi in place and still cost −1);
//! +20 for dropping the passenger at the destination; −10 for a pickup where the passenger
//! is not (or is already aboard) and for a dropoff without the passenger or off a landmark.
//! A dropoff at another landmark is legal (−1): the passenger waits there.
//!
//! ## Starting state
//! Uniform over the 300 states with the passenger at a landmark other than the destination.
//!
//! ## Episode end
//! Terminated by a successful dropoff; truncated after 200 steps.
//!
//! ## Arguments
//! `max_episode_steps`.

use super::common::{colorize, last_action_line};
use super::tabular_env::{TabularEnv, TabularWorld};
use crate::rl::env::{Frame, TaxiFrame};
use crate::rl::tabular::{TabularModel, Transition};

pub const ACTION_NAMES: &[&str] = &["South", "North", "East", "West", "Pickup", "Dropoff"];

/// The map as Gymnasium draws it.
pub const MAP: [&str; 7] = [
    "+---------+",
    "|R: | : :G|",
    "| : | : : |",
    "| : : : : |",
    "| | : | : |",
    "|Y| : |B: |",
    "+---------+",
];

/// The landmarks R, G, Y, B as `(row, col)`.
pub const LOCS: [(usize, usize); 4] = [(0, 0), (0, 4), (4, 0), (4, 3)];
pub const LOC_NAMES: [char; 4] = ['R', 'G', 'Y', 'B'];

pub const N_STATES: usize = 500;

/// The passenger index meaning "in the taxi".
pub const IN_TAXI: usize = 4;

/// `((taxi_row * 5 + taxi_col) * 5 + passenger) * 4 + destination`.
pub fn encode(taxi_row: usize, taxi_col: usize, passenger: usize, destination: usize) -> usize {
    ((taxi_row * 5 + taxi_col) * 5 + passenger) * 4 + destination
}

/// `(taxi_row, taxi_col, passenger, destination)` of a state.
pub fn decode(state: usize) -> (usize, usize, usize, usize) {
    (state / 100, (state / 20) % 5, (state / 4) % 5, state % 4)
}

/// Gymnasium's `P`, built with the same loops in the same order.
#[allow(clippy::needless_range_loop, reason = "the loops of Gymnasium's construction")]
fn build_table() -> TabularModel {
    let map: Vec<&[u8]> = MAP.iter().map(|r| r.as_bytes()).collect();
    let (max_row, max_col) = (4, 4);
    let mut p = vec![Vec::new(); N_STATES];
    let mut initial = Vec::new();
    for row in 0..5 {
        for col in 0..5 {
            for pass_idx in 0..5 {
                for dest_idx in 0..4 {
                    let state = encode(row, col, pass_idx, dest_idx);
                    if pass_idx < 4 && pass_idx != dest_idx {
                        initial.push(state);
                    }
                    let taxi_loc = (row, col);
                    p[state] = (0..6)
                        .map(|action| {
                            let (mut new_row, mut new_col, mut new_pass) = (row, col, pass_idx);
                            let mut reward = -1.0;
                            let mut terminated = false;
                            match action {
                                0 => new_row = (row + 1).min(max_row),
                                1 => new_row = row.saturating_sub(1),
                                // East/west only where the map has `:` between the cells.
                                2 if map[1 + row][2 * col + 2] == b':' => new_col = (col + 1).min(max_col),
                                3 if map[1 + row][2 * col] == b':' => new_col = col.saturating_sub(1),
                                4 => {
                                    if pass_idx < 4 && taxi_loc == LOCS[pass_idx] {
                                        new_pass = IN_TAXI;
                                    } else {
                                        reward = -10.0;
                                    }
                                }
                                5 => {
                                    if taxi_loc == LOCS[dest_idx] && pass_idx == IN_TAXI {
                                        new_pass = dest_idx;
                                        terminated = true;
                                        reward = 20.0;
                                    } else if let (Some(landmark), IN_TAXI) =
                                        (LOCS.iter().position(|l| *l == taxi_loc), pass_idx)
                                    {
                                        new_pass = landmark;
                                    } else {
                                        reward = -10.0;
                                    }
                                }
                                _ => {}
                            }
                            vec![Transition {
                                prob: 1.0,
                                next: encode(new_row, new_col, new_pass, dest_idx),
                                reward,
                                terminated,
                            }]
                        })
                        .collect();
                }
            }
        }
    }
    // Gymnasium normalises counts of 1: every start state gets 1/300.
    let prob = 1.0 / initial.len() as f64;
    TabularModel::new(p, initial.into_iter().map(|s| (s, prob)).collect())
}

/// Taxi; see the module documentation.
pub type Taxi = TabularEnv<TaxiMap>;

/// Taxi's world: the fixed map of [`MAP`].
#[derive(Clone, Debug)]
pub struct TaxiMap;

impl Default for Taxi {
    fn default() -> Self {
        Self::new()
    }
}

impl Taxi {
    pub fn new() -> Self {
        TabularEnv::from_table(TaxiMap, build_table())
    }
}

impl TabularWorld for TaxiMap {
    const ACTION_NAMES: &'static [&'static str] = ACTION_NAMES;

    fn id(&self) -> &'static str {
        "Taxi-v3"
    }

    fn frame(&self, state: usize, last_action: Option<usize>) -> Frame {
        let (taxi_row, taxi_col, passenger, destination) = decode(state);
        Frame::Taxi(TaxiFrame {
            taxi_row,
            taxi_col,
            passenger,
            destination,
            last_action,
            map: MAP.iter().map(|r| r.to_string()).collect(),
        })
    }

    /// Gymnasium's `_render_text`: the taxi on yellow (empty) or green (carrying, a blank
    /// cell drawn as `_`), the waiting passenger's landmark in bold blue, the destination in
    /// magenta (applied in this order, so they nest), then the last action or an empty line.
    fn ansi(&self, state: usize, last_action: Option<usize>) -> String {
        let mut out: Vec<Vec<String>> = MAP
            .iter()
            .map(|r| r.chars().map(|c| c.to_string()).collect())
            .collect();
        let (taxi_row, taxi_col, pass_idx, dest_idx) = decode(state);
        let taxi_cell = &mut out[1 + taxi_row][2 * taxi_col + 1];
        if pass_idx < 4 {
            *taxi_cell = colorize(taxi_cell, "43");
            let (pi, pj) = LOCS[pass_idx];
            let cell = &mut out[1 + pi][2 * pj + 1];
            *cell = colorize(cell, "34;1");
        } else {
            let shown = if taxi_cell == " " { "_" } else { taxi_cell.as_str() };
            *taxi_cell = colorize(shown, "42");
        }
        let (di, dj) = LOCS[dest_idx];
        let cell = &mut out[1 + di][2 * dj + 1];
        *cell = colorize(cell, "35");
        let mut text = out.iter().map(|row| row.concat()).collect::<Vec<_>>().join("\n");
        text.push('\n');
        text + &last_action_line(ACTION_NAMES, last_action)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::env::Env;

    #[test]
    fn encode_and_decode_are_inverse() {
        for s in 0..N_STATES {
            let (r, c, p, d) = decode(s);
            assert_eq!(encode(r, c, p, d), s);
        }
    }

    #[test]
    fn table_has_300_starts_and_4_terminating_entries() {
        let taxi = Taxi::new();
        let model = taxi.tabular().unwrap();
        assert_eq!(model.initial_distribution().len(), 300);
        assert_eq!(model.initial_distribution()[0].1, 0.0033333333333333335);
        let terminating = (0..N_STATES)
            .flat_map(|s| (0..6).map(move |a| (s, a)))
            .filter(|&(s, a)| model.outcomes(s, a)[0].terminated)
            .count();
        assert_eq!(terminating, 4);
    }
}
