//! What the grid worlds share: their actions, how a move lands, and [`GridMap`], the one
//! [`TabularWorld`] of every grid world (its frame, its text, which states it accepts). A
//! new grid world brings its cells, its glyphs and its table.

use super::common::{colorize, last_action_line};
use super::tabular_env::{TabularWorld, parse_state_index};
use crate::rl::env::{Cell, EnvError, Frame, GridFrame};

/// FrozenLake's order, kept by every grid world.
pub const ACTION_NAMES: &[&str] = &["Left", "Down", "Right", "Up"];

/// The cell a move from `(row, col)` aims at; off the grid the agent stays in place.
pub fn aim(nrow: usize, ncol: usize, row: usize, col: usize, action: usize) -> (usize, usize) {
    match action {
        0 => (row, col.saturating_sub(1)),
        1 => ((row + 1).min(nrow - 1), col),
        2 => (row, (col + 1).min(ncol - 1)),
        _ => (row.saturating_sub(1), col),
    }
}

/// A grid world's map and how its text draws it. States are cells, `row * ncol + col`.
#[derive(Clone, Debug)]
pub struct GridMap {
    /// The id it was made with (`FrozenLake-v1`, `GridWorld-4x3`).
    pub id: &'static str,
    pub nrow: usize,
    pub ncol: usize,
    /// Row-major.
    pub cells: Vec<Cell>,
    /// The character the text draws for a cell.
    pub glyph: fn(Cell) -> char,
}

impl TabularWorld for GridMap {
    const ACTION_NAMES: &'static [&'static str] = ACTION_NAMES;

    fn id(&self) -> &'static str {
        self.id
    }

    fn frame(&self, state: usize, last_action: Option<usize>) -> Frame {
        Frame::Grid(GridFrame {
            nrow: self.nrow,
            ncol: self.ncol,
            cells: self.cells.clone(),
            agent: state,
            last_action,
            directions: GridFrame::FROZEN_LAKE_ORDER,
        })
    }

    /// Gymnasium's FrozenLake `_render_text`: the last action line (or an empty line), then
    /// one glyph per cell with the agent's cell on a red background (`env render` says the
    /// position in words when it draws without colour).
    fn ansi(&self, state: usize, last_action: Option<usize>) -> String {
        let mut out = last_action_line(ACTION_NAMES, last_action);
        for (row, line) in self.cells.chunks(self.ncol).enumerate() {
            for (col, &cell) in line.iter().enumerate() {
                let shown = (self.glyph)(cell).to_string();
                if row * self.ncol + col == state {
                    out.push_str(&colorize(&shown, "41"));
                } else {
                    out.push_str(&shown);
                }
            }
            out.push('\n');
        }
        out
    }

    /// A state index, but not a wall's.
    fn parse_state(&self, text: &str, n_states: usize) -> Result<usize, EnvError> {
        let state = parse_state_index(self.id, text, n_states)?;
        if self.cells[state] == Cell::Wall {
            return Err(EnvError::bad_state(
                self.id,
                text,
                format!("a state index in 0..{n_states} other than the wall"),
            ));
        }
        Ok(state)
    }

    fn check_state(&self, state: usize) -> Result<(), EnvError> {
        if self.cells[state] == Cell::Wall {
            return Err(EnvError::bad_state(self.id, state, "a cell that is not the wall"));
        }
        Ok(())
    }
}
