//! What the grid worlds share: their actions, how a move lands, their frame and the
//! drawing of their cells. A new grid world brings its cells, its table and its glyphs.

use super::colorize;
use crate::rl::env::{Cell, Frame, GridFrame};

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

/// The frame of a grid with the agent in cell `agent` (`row * ncol + col`).
pub fn frame(nrow: usize, ncol: usize, cells: &[Cell], agent: usize, last_action: Option<usize>) -> Frame {
    Frame::Grid(GridFrame {
        nrow,
        ncol,
        cells: cells.to_vec(),
        agent,
        last_action,
    })
}

/// One line of glyphs per row, the agent's cell on a red background (Gymnasium's
/// FrozenLake drawing).
pub fn draw(ncol: usize, cells: &[Cell], agent: usize, glyph: impl Fn(Cell) -> char) -> String {
    let mut out = String::new();
    for (row, line) in cells.chunks(ncol).enumerate() {
        for (col, &cell) in line.iter().enumerate() {
            let shown = glyph(cell).to_string();
            if row * ncol + col == agent {
                out.push_str(&colorize(&shown, "41"));
            } else {
                out.push_str(&shown);
            }
        }
        out.push('\n');
    }
    out
}
