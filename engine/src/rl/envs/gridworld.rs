//! The textbook grid worlds: Russell and Norvig's 4x3 world (`GridWorld-4x3`) and Sutton
//! and Barto's 4x4 world of Example 4.1 (`GridWorld-4x4`).
//!
//! ## Description
//! `GridWorld-4x3` (AIMA, chapter 17): 3 rows of 4 cells, a wall at row 1 col 1, an exit
//! worth +1 at row 0 col 3 and one worth −1 at row 1 col 3; the agent starts at row 2 col 0.
//! Moves are noisy: the intended direction with probability `1 − noise`, each perpendicular
//! direction with `noise / 2`.
//!
//! ```text
//! . . . +1
//! . # . −1
//! S . . .
//! ```
//!
//! `GridWorld-4x4` (Sutton and Barto, Example 4.1): 4 rows of 4 cells, terminal corners
//! 0 and 15, deterministic moves, −1 per step.
//!
//! ## Actions
//! `Discrete(4)`: 0 Left, 1 Down, 2 Right, 3 Up (FrozenLake's order). Moving off the grid
//! or into the wall leaves the agent in place.
//!
//! ## Observations
//! `Discrete(nrow * ncol)`: `state = row * ncol + col`, row 0 on top (the wall has an index
//! too; the agent is never there).
//!
//! ## Rewards
//! 4x3: `living_reward` (default −0.04) for every step from a non-terminal cell; entering an
//! exit adds its ±1. 4x4: −1 for every step.
//!
//! ## Starting state
//! 4x3: row 2 col 0. 4x4: uniform over the 14 non-terminal cells.
//!
//! ## Episode end
//! Terminated on entering a terminal cell. Terminal cells (and the wall) are absorbing in
//! the table with reward 0 (`[1.0, s, 0, true]`), so their value is 0. Truncated after 100
//! steps.
//!
//! ## Arguments
//! 4x3: `living_reward`, `noise` (in [0, 1), default 0.2), `max_episode_steps`.
//! 4x4: `max_episode_steps`.
//!
//! ## Transition table
//! With noise, the entries of action `a` are the directions `[(a−1) mod 4, a, (a+1) mod 4]`
//! in that order (as FrozenLake), duplicates kept; without noise one entry with probability 1.

use super::args::Args;
use super::grid::{self, GridMap};
use super::tabular_env::TabularEnv;
use crate::rl::env::{Cell, EnvError};
use crate::rl::tabular::{TabularModel, Transition};

/// A grid world; see the module documentation.
pub type GridWorld = TabularEnv<GridMap>;

/// FrozenLake's layout with the grid worlds' cells: `S` start, `.` free, `#` wall, `+`/`-`
/// the exits, `T` a terminal corner.
fn glyph(cell: Cell) -> char {
    match cell {
        Cell::Start => 'S',
        Cell::Wall => '#',
        Cell::Terminal(r) if r > 0.0 => '+',
        Cell::Terminal(r) if r < 0.0 => '-',
        Cell::Terminal(_) => 'T',
        _ => '.',
    }
}

/// A grid world's map, drawn with [`glyph`].
fn map(id: &'static str, nrow: usize, ncol: usize, cells: Vec<Cell>) -> GridMap {
    GridMap {
        id,
        nrow,
        ncol,
        cells,
        glyph,
    }
}

/// `GridWorld-4x3`'s arguments: `living_reward` and `noise`.
pub fn russell_norvig_from_args(args: &Args) -> Result<GridWorld, EnvError> {
    let living_reward = args.float("living_reward", .., "a number")?;
    let noise = args.float("noise", 0.0..1.0, "a number in [0, 1)")?;
    Ok(GridWorld::russell_norvig(living_reward, noise))
}

impl GridWorld {
    /// Russell and Norvig's 4x3 world.
    pub fn russell_norvig(living_reward: f64, noise: f64) -> Self {
        let (nrow, ncol) = (3, 4);
        let mut cells = vec![Cell::Free; nrow * ncol];
        cells[3] = Cell::Terminal(1.0);
        cells[ncol + 1] = Cell::Wall;
        cells[ncol + 3] = Cell::Terminal(-1.0);
        cells[2 * ncol] = Cell::Start;
        let directions = if noise > 0.0 {
            vec![(-1, noise / 2.0), (0, 1.0 - noise), (1, noise / 2.0)]
        } else {
            vec![(0, 1.0)]
        };
        let grid = map("GridWorld-4x3", nrow, ncol, cells);
        let model = build_table(&grid, &directions, living_reward, vec![(2 * ncol, 1.0)]);
        TabularEnv::from_table(grid, model)
    }

    /// Sutton and Barto's 4x4 world (Example 4.1).
    pub fn sutton_barto() -> Self {
        let (nrow, ncol) = (4, 4);
        let mut cells = vec![Cell::Free; nrow * ncol];
        cells[0] = Cell::Terminal(0.0);
        cells[nrow * ncol - 1] = Cell::Terminal(0.0);
        let starts: Vec<usize> = (1..nrow * ncol - 1).collect();
        let initial = starts.iter().map(|&s| (s, 1.0 / starts.len() as f64)).collect();
        let grid = map("GridWorld-4x4", nrow, ncol, cells);
        let model = build_table(&grid, &[(0, 1.0)], -1.0, initial);
        TabularEnv::from_table(grid, model)
    }
}

fn is_absorbing(cell: Cell) -> bool {
    matches!(cell, Cell::Terminal(_) | Cell::Wall)
}

/// `P[s][a]`: `directions` are `(turn, probability)` with turn −1, 0, +1 relative to the
/// intended action.
fn build_table(
    grid: &GridMap,
    directions: &[(isize, f64)],
    step_reward: f64,
    initial: Vec<(usize, f64)>,
) -> TabularModel {
    let (nrow, ncol) = (grid.nrow, grid.ncol);
    let cells = &grid.cells;
    let target = |row: usize, col: usize, action: usize| {
        let (r, c) = grid::aim(nrow, ncol, row, col, action);
        if cells[r * ncol + c] == Cell::Wall {
            row * ncol + col
        } else {
            r * ncol + c
        }
    };
    let p = (0..nrow * ncol)
        .map(|s| {
            let (row, col) = (s / ncol, s % ncol);
            (0..4)
                .map(|a| {
                    if is_absorbing(cells[s]) {
                        return vec![Transition {
                            prob: 1.0,
                            next: s,
                            reward: 0.0,
                            terminated: true,
                        }];
                    }
                    directions
                        .iter()
                        .map(|&(turn, prob)| {
                            let b = (a as isize + turn).rem_euclid(4) as usize;
                            let next = target(row, col, b);
                            let (bonus, terminated) = match cells[next] {
                                Cell::Terminal(r) => (r, true),
                                _ => (0.0, false),
                            };
                            Transition {
                                prob,
                                next,
                                reward: step_reward + bonus,
                                terminated,
                            }
                        })
                        .collect()
                })
                .collect()
        })
        .collect();
    TabularModel::new(p, initial)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::env::Env;

    #[test]
    fn russell_norvig_moves() {
        let world = GridWorld::russell_norvig(-0.04, 0.2);
        let m = world.tabular().unwrap();
        // From (0,2) going Right: 0.1 Down→(1,2), 0.8 Right→+1 exit, 0.1 Up→stay.
        let out = m.outcomes(2, 2);
        assert_eq!(out.len(), 3);
        assert_eq!((out[1].prob, out[1].next, out[1].terminated), (0.8, 3, true));
        assert!((out[1].reward - 0.96).abs() < 1e-15);
        assert_eq!((out[0].next, out[2].next), (6, 2));
        // From (1,0) going Right runs into the wall and stays.
        assert_eq!(m.outcomes(4, 2)[1].next, 4);
        // Start and absorbing exits.
        assert_eq!(m.initial_distribution(), &[(8, 1.0)]);
        assert_eq!(m.outcomes(7, 0)[0].reward, 0.0);
    }

    #[test]
    fn sutton_barto_is_deterministic_minus_one() {
        let world = GridWorld::sutton_barto();
        let m = world.tabular().unwrap();
        assert_eq!(
            m.outcomes(1, 0),
            &[Transition {
                prob: 1.0,
                next: 0,
                reward: -1.0,
                terminated: true
            }]
        );
        assert_eq!(m.initial_distribution().len(), 14);
    }
}
