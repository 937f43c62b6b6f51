//! Adding an environment is its file and one row: a toy grid world written against the
//! public API, registered by an `EnvEntry` exactly like the rows of `registry::ENTRIES`
//! (which is where a real one goes, so that `find`, `make` and `env list` see it).

use crate::support::pairs;
use rltutor_engine::rl::env::{Cell, EnvError, Obs, SuccessRule};
use rltutor_engine::rl::envs::grid::{self, GridMap};
use rltutor_engine::rl::envs::{Args, EnvArg, EnvEntry, TabularEnv};
use rltutor_engine::rl::tabular::{TabularModel, Transition};

/// "The file": a corridor `S . G` whose goal pays `goal_reward`, drawn by the grid worlds'
/// `GridMap` (its frame, its text and its states come with it).
fn glyph(cell: Cell) -> char {
    match cell {
        Cell::Start => 'S',
        Cell::Goal => 'G',
        _ => '.',
    }
}

fn corridor(args: &Args) -> Result<TabularEnv<GridMap>, EnvError> {
    let goal_reward = args.float("goal_reward", 0.0.., "a number >= 0")?;
    let cells = vec![Cell::Start, Cell::Free, Cell::Goal];
    let p = (0..3)
        .map(|s| {
            (0..4)
                .map(|a| {
                    let (_, col) = grid::aim(1, 3, 0, s, a);
                    let done = s == 2 || col == 2;
                    let next = if s == 2 { 2 } else { col };
                    let reward = if s != 2 && col == 2 { goal_reward } else { 0.0 };
                    vec![Transition {
                        prob: 1.0,
                        next,
                        reward,
                        terminated: done,
                    }]
                })
                .collect()
        })
        .collect();
    let map = GridMap {
        id: "Corridor-v0",
        nrow: 1,
        ncol: 3,
        cells,
        glyph,
    };
    Ok(TabularEnv::from_table(map, TabularModel::new(p, vec![(0, 1.0)])))
}

/// "The row".
static CORRIDOR: EnvEntry = EnvEntry {
    id: "Corridor-v0",
    aliases: &["corridor"],
    summary: "walk right from S to G; 5-step limit",
    own_args: &[EnvArg::new("goal_reward", "a number >= 0", "1")],
    max_episode_steps: Some(5),
    reward_threshold: Some(0.9),
    success: SuccessRule::EndsWithAReward,
    make: |args| args.limited(corridor(args)?),
};

#[test]
fn a_toy_grid_registers_in_one_row() {
    let mut env = CORRIDOR.make(&pairs(&[("goal_reward", "2")])).unwrap();
    assert_eq!(env.id(), "Corridor-v0");
    assert_eq!(env.action_names(), ["Left", "Down", "Right", "Up"]);
    assert_eq!(env.reset(Some(0)), Obs::Discrete(0));
    assert_eq!(env.step(2).unwrap().obs, Obs::Discrete(1));
    let last = env.step(2).unwrap();
    assert_eq!((last.reward, last.terminated), (2.0, true));
    assert!(env.is_success(&last));
    assert_eq!(env.reward_threshold(), Some(0.9));
    assert_eq!(env.step(0), Err(EnvError::EpisodeOver));
    assert_eq!(env.ansi(), "  (Right)\nS.\x1b[41mG\x1b[0m\n");
    assert!(env.tabular().is_some());

    // The generic parts come with it: the time limit, state parsing, argument checks.
    let mut env = CORRIDOR.make(&[]).unwrap();
    env.reset(None);
    let truncated = (0..5).map(|_| env.step(0).unwrap().truncated).collect::<Vec<_>>();
    assert_eq!(truncated, [false, false, false, false, true]);
    assert!(env.parse_state("3").is_err());
    let args = CORRIDOR.args();
    let names: Vec<&str> = args.iter().map(|a| a.name).collect();
    assert_eq!(names, ["goal_reward", "max_episode_steps"]);
    assert_eq!(args[1].default, "5");
    let err = CORRIDOR.make(&pairs(&[("goal_reward", "-1")])).err().unwrap();
    assert_eq!(err.to_string(), "bad value `-1` for `goal_reward`: a number >= 0");
}
