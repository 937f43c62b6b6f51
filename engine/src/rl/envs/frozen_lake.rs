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

use super::args::Args;
use super::grid::{self, GridMap};
use super::tabular_env::TabularEnv;
use crate::rl::env::{Cell, EnvError};
use crate::rl::tabular::{TabularModel, Transition};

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
    // Tiles first: a non-ASCII letter is several bytes, and would otherwise be reported as
    // rows of different lengths.
    if let Some(c) = rows.iter().flat_map(|r| r.chars()).find(|c| !"SFHG".contains(*c)) {
        return Err(bad(&format!("`{c}` is not a tile")));
    }
    let ncol = rows[0].len();
    if rows.iter().any(|r| r.len() != ncol) {
        return Err(bad("the rows differ in length"));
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

/// `FrozenLake-v1`'s arguments: a named map or a custom one, and `is_slippery`.
pub fn from_args(args: &Args) -> Result<FrozenLake, EnvError> {
    let rows = match (args.given("desc"), args.given("map_name")) {
        (Some(desc), Some(_)) => {
            return Err(EnvError::BadArg {
                key: "desc".into(),
                value: desc.into(),
                expected: "either desc or map_name, not both".into(),
            });
        }
        (Some(desc), None) => parse_desc(desc)?,
        (None, _) => named_map(args.text("map_name"))?,
    };
    Ok(FrozenLake::new(args.id(), &rows, args.bool("is_slippery")?))
}

/// `FrozenLake8x8-v1`'s arguments: `is_slippery` on the 8x8 map.
pub fn eight_by_eight_from_args(args: &Args) -> Result<FrozenLake, EnvError> {
    Ok(FrozenLake::new(
        args.id(),
        &named_map("8x8")?,
        args.bool("is_slippery")?,
    ))
}

/// FrozenLake; see the module documentation.
pub type FrozenLake = TabularEnv<GridMap>;

/// Gymnasium's letters: `S`, `F`, `H` and `G`.
fn glyph(cell: Cell) -> char {
    match cell {
        Cell::Start => 'S',
        Cell::Hole => 'H',
        Cell::Goal => 'G',
        _ => 'F',
    }
}

impl FrozenLake {
    /// A lake on validated rows (see [`parse_desc`], [`named_map`]).
    pub fn new(id: &'static str, rows: &[String], is_slippery: bool) -> Self {
        let cells = rows
            .iter()
            .flat_map(|r| r.bytes())
            .map(|letter| match letter {
                b'S' => Cell::Start,
                b'H' => Cell::Hole,
                b'G' => Cell::Goal,
                _ => Cell::Free,
            })
            .collect();
        let lake = GridMap {
            id,
            nrow: rows.len(),
            ncol: rows[0].len(),
            cells,
            glyph,
        };
        let model = build_table(&lake, is_slippery);
        TabularEnv::from_table(lake, model)
    }
}

/// Gymnasium's `P` for a map, entry for entry.
fn build_table(lake: &GridMap, is_slippery: bool) -> TabularModel {
    let (nrow, ncol) = (lake.nrow, lake.ncol);
    let ends = |cell: Cell| matches!(cell, Cell::Goal | Cell::Hole);
    let success_rate = 1.0 / 3.0;
    let fail_rate = (1.0 - success_rate) / 2.0;
    let outcome = |row: usize, col: usize, action: usize, prob: f64| {
        let (r, c) = grid::aim(nrow, ncol, row, col, action);
        let next = r * ncol + c;
        Transition {
            prob,
            next,
            reward: if lake.cells[next] == Cell::Goal { 1.0 } else { 0.0 },
            terminated: ends(lake.cells[next]),
        }
    };
    let mut p = Vec::with_capacity(nrow * ncol);
    for row in 0..nrow {
        for col in 0..ncol {
            let s = row * ncol + col;
            let actions = (0..4)
                .map(|a| {
                    if ends(lake.cells[s]) {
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
        .filter(|&s| lake.cells[s] == Cell::Start)
        .collect();
    let initial = starts.iter().map(|&s| (s, 1.0 / starts.len() as f64)).collect();
    TabularModel::new(p, initial)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::env::Env;

    #[test]
    fn slip_probabilities_are_gymnasiums() {
        let lake = FrozenLake::new("FrozenLake-v1", &named_map("4x4").unwrap(), true);
        let probs: Vec<f64> = lake
            .tabular()
            .unwrap()
            .outcomes(0, 0)
            .iter()
            .map(|t| t.prob)
            .collect();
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
