//! CliffWalking, as Gymnasium 1.x's `toy_text/cliffwalking.py` (Sutton & Barto, 2nd ed.,
//! Example 6.6).
//!
//! ## Description
//! Cross a 4 × 12 grid from the start `[3, 0]` to the goal `[3, 11]`. The cliff runs along
//! `[3, 1..10]`: stepping into it costs −100 and puts the player back at the start, and the
//! episode goes on. With `is_slippery` the player moves in the intended direction, or in
//! one of the two perpendicular ones, each with probability 1/3.
//!
//! ## Actions
//! `Discrete(4)`: 0 Up, 1 Right, 2 Down, 3 Left (Gymnasium's order, not FrozenLake's).
//!
//! ## Observations
//! `Discrete(48)`: `state = row * 12 + col`. The cliff cells and the goal have indices
//! (and rows in the table, as in Gymnasium), but the player is never left there.
//!
//! ## Rewards
//! −1 per step, −100 for stepping into the cliff.
//!
//! ## Starting state
//! State 36 (`[3, 0]`).
//!
//! ## Episode end
//! Terminated on entering the goal, state 47. Gymnasium registers no time limit.
//!
//! ## Arguments
//! `is_slippery` (default false).
//!
//! ## Transition table
//! For action `a` the moves `[(a−1) mod 4, a, (a+1) mod 4]` in this order, each with
//! probability `1/3` when slippery; one entry with probability 1 otherwise. A move off the
//! grid stays in place; a move into the cliff is `(p, 36, −100, false)`.

use super::args::Args;
use super::grid::GridMap;
use super::tabular_env::{TabularEnv, TabularWorld};
use crate::rl::env::{Cell, EnvError, Frame, GridFrame};
use crate::rl::tabular::{TabularModel, Transition};

pub const NROW: usize = 4;
pub const NCOL: usize = 12;
/// `[3, 0]`.
pub const START: usize = 36;
/// `[3, 11]`.
pub const GOAL: usize = 47;

/// Gymnasium's order.
pub const ACTION_NAMES: &[&str] = &["Up", "Right", "Down", "Left"];

/// Each action's direction in FrozenLake's order (0 Left, 1 Down, 2 Right, 3 Up), which the
/// views draw arrows in.
const DIRECTIONS: [usize; 4] = [3, 2, 1, 0];

/// Gymnasium's `POSITION_MAPPING`: `(Δrow, Δcol)` per action.
const MOVES: [(isize, isize); 4] = [(-1, 0), (0, 1), (1, 0), (0, -1)];

/// CliffWalking; see the module documentation.
pub type CliffWalking = TabularEnv<Cliff>;

/// The cliff's map: its cells, drawn by [`GridMap`] but acting in Gymnasium's order.
#[derive(Clone, Debug)]
pub struct Cliff {
    map: GridMap,
}

/// The cell at `state`: the start, the cliff (drawn as a hole the player falls back from),
/// the goal, or free.
fn cell(state: usize) -> Cell {
    match state {
        START => Cell::Start,
        GOAL => Cell::Goal,
        s if s > START && s < GOAL => Cell::Hole,
        _ => Cell::Free,
    }
}

/// Gymnasium's ansi letters.
fn glyph(cell: Cell) -> char {
    match cell {
        Cell::Hole => 'C',
        Cell::Goal => 'T',
        _ => 'o',
    }
}

pub fn from_args(args: &Args) -> Result<CliffWalking, EnvError> {
    Ok(CliffWalking::cliff(args.id(), args.bool("is_slippery")?))
}

impl CliffWalking {
    /// The cliff, registered as `id` (`CliffWalking-v1`, `CliffWalkingSlippery-v1`).
    pub fn cliff(id: &'static str, is_slippery: bool) -> Self {
        let map = GridMap {
            id,
            nrow: NROW,
            ncol: NCOL,
            cells: (0..NROW * NCOL).map(cell).collect(),
            glyph,
        };
        TabularEnv::from_table(Cliff { map }, build_table(is_slippery))
    }
}

impl TabularWorld for Cliff {
    const ACTION_NAMES: &'static [&'static str] = ACTION_NAMES;

    fn id(&self) -> &'static str {
        self.map.id
    }

    fn frame(&self, state: usize, last_action: Option<usize>) -> Frame {
        Frame::Grid(GridFrame {
            nrow: NROW,
            ncol: NCOL,
            cells: self.map.cells.clone(),
            agent: state,
            last_action,
            directions: DIRECTIONS,
        })
    }

    /// Gymnasium's `_render_text`: ` x ` for the player, ` T ` the goal, ` C ` the cliff,
    /// ` o ` the rest, each row stripped at its ends, then an empty line.
    fn ansi(&self, state: usize, _last_action: Option<usize>) -> String {
        let mut out = String::new();
        for row in 0..NROW {
            let line: Vec<String> = (0..NCOL)
                .map(|col| {
                    let s = row * NCOL + col;
                    if s == state { 'x' } else { glyph(self.map.cells[s]) }.to_string()
                })
                .collect();
            out.push_str(&line.join("  "));
            out.push('\n');
        }
        out.push('\n');
        out
    }
}

/// Gymnasium's `P`, entry for entry.
fn build_table(is_slippery: bool) -> TabularModel {
    let outcome = |s: usize, a: usize, prob: f64| {
        let (dr, dc) = MOVES[a];
        let row = (s / NCOL).saturating_add_signed(dr).min(NROW - 1);
        let col = (s % NCOL).saturating_add_signed(dc).min(NCOL - 1);
        let next = row * NCOL + col;
        if cell(next) == Cell::Hole {
            Transition::new(prob, START, -100.0, false)
        } else {
            Transition::new(prob, next, -1.0, next == GOAL)
        }
    };
    let p = (0..NROW * NCOL)
        .map(|s| {
            (0..4)
                .map(|a| {
                    if is_slippery {
                        [(a + 3) % 4, a, (a + 1) % 4]
                            .into_iter()
                            .map(|b| outcome(s, b, 1.0 / 3.0))
                            .collect()
                    } else {
                        vec![outcome(s, a, 1.0)]
                    }
                })
                .collect()
        })
        .collect();
    TabularModel::new(p, vec![(START, 1.0)])
}
