//! What the tutor draws of an environment: plain data, no terminal types. Each
//! environment's `frame()` returns one of these; `ui/env_view.rs` draws them.

/// What the UI needs to draw an environment: plain data, no terminal types.
#[derive(Clone, Debug, PartialEq)]
pub enum Frame {
    /// A grid world (FrozenLake, GridWorld-4x3, GridWorld-4x4).
    Grid(GridFrame),
    Taxi(TaxiFrame),
    CartPole(CartPoleFrame),
    Dice(DiceFrame),
    /// A MinAtar game: a board of binary channels, exactly what its agent observes.
    MinAtar(MinAtarFrame),
    Blackjack(BlackjackFrame),
    /// The random walk's row of states (Sutton & Barto Example 6.2).
    Walk(WalkFrame),
    /// A world with no map, drawn as its own lines of text (the bandit's arms, MaxBias's
    /// two states).
    Text(TextFrame),
}

impl Frame {
    /// The action that led to this frame (`None` right after a reset).
    pub fn last_action(&self) -> Option<usize> {
        match self {
            Frame::Grid(g) => g.last_action,
            Frame::Taxi(t) => t.last_action,
            Frame::CartPole(c) => c.last_action,
            Frame::Dice(d) => d.last_action,
            Frame::MinAtar(m) => m.last_action,
            Frame::Blackjack(b) => b.last_action,
            Frame::Walk(w) => w.last_action,
            Frame::Text(t) => t.last_action,
        }
    }
}

/// One cell of a grid world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cell {
    /// FrozenLake's `S`.
    Start,
    /// FrozenLake's `F`; an ordinary cell in the other grids.
    Free,
    /// FrozenLake's `H`: entering it ends the episode with reward 0.
    Hole,
    /// FrozenLake's `G`.
    Goal,
    /// A blocked cell (GridWorld-4x3's wall).
    Wall,
    /// A terminal cell with the reward for entering it (GridWorld-4x3's ±1, the 4x4's corners).
    Terminal(f64),
}

#[derive(Clone, Debug, PartialEq)]
pub struct GridFrame {
    pub nrow: usize,
    pub ncol: usize,
    /// Row-major, `nrow * ncol` cells.
    pub cells: Vec<Cell>,
    /// The agent's state index (`row * ncol + col`).
    pub agent: usize,
    pub last_action: Option<usize>,
    /// Each action's direction in FrozenLake's order (0 Left, 1 Down, 2 Right, 3 Up), the
    /// order the views draw arrows and the four Q-values in: `[0, 1, 2, 3]` for the grid
    /// worlds, `[3, 2, 1, 0]` for CliffWalking (Up, Right, Down, Left).
    pub directions: [usize; 4],
}

impl GridFrame {
    /// FrozenLake's action order, kept by every grid world but CliffWalking.
    pub const FROZEN_LAKE_ORDER: [usize; 4] = [0, 1, 2, 3];

    /// The direction (in FrozenLake's order) action `a` moves in.
    pub fn direction(&self, a: usize) -> usize {
        self.directions.get(a).copied().unwrap_or(a)
    }

    /// A table row per state (`n_actions` values each) with each grid state's four values
    /// put in FrozenLake's order, for the views that draw by direction.
    pub fn in_direction_order(&self, table: &[f64], n_actions: usize) -> Vec<f64> {
        let mut out = table.to_vec();
        if n_actions == 4 && self.directions != Self::FROZEN_LAKE_ORDER {
            for (row, out_row) in table.chunks(4).zip(out.chunks_mut(4)) {
                for (a, v) in row.iter().enumerate() {
                    out_row[self.directions[a]] = *v;
                }
            }
        }
        out
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct TaxiFrame {
    pub taxi_row: usize,
    pub taxi_col: usize,
    /// 0..3 = waiting at that landmark (R, G, Y, B); 4 = in the taxi.
    pub passenger: usize,
    /// 0..3: the destination landmark.
    pub destination: usize,
    pub last_action: Option<usize>,
    /// The 7 map rows, e.g. `+---------+`, `|R: | : :G|`, ...
    pub map: Vec<String>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct CartPoleFrame {
    pub x: f64,
    pub x_dot: f64,
    pub theta: f64,
    pub theta_dot: f64,
    pub x_threshold: f64,
    pub theta_threshold: f64,
    pub last_action: Option<usize>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct DiceFrame {
    /// 0 = still in the game, 1 = the game has ended.
    pub state: usize,
    /// The die's last roll, 1..=6, if the last action was `stay`.
    pub last_roll: Option<u8>,
    pub last_action: Option<usize>,
}

/// A hand of Blackjack: cards are 1 (ace) to 10.
#[derive(Clone, Debug, PartialEq)]
pub struct BlackjackFrame {
    pub player: Vec<u8>,
    /// The player's total, a usable ace counted 11.
    pub player_sum: u32,
    pub usable_ace: bool,
    /// The dealer's showing card alone until the player sticks, then the whole hand.
    pub dealer: Vec<u8>,
    /// The dealer's total once the hand is played out.
    pub dealer_sum: Option<u32>,
    pub last_action: Option<usize>,
    pub last_reward: Option<f64>,
}

/// The random walk: its states' names from the left end to the right one (`0 A B C D E +1`).
#[derive(Clone, Debug, PartialEq)]
pub struct WalkFrame {
    pub names: Vec<String>,
    /// The walker's state index.
    pub agent: usize,
    pub last_action: Option<usize>,
}

/// A world drawn as lines of plain text (no escape codes).
#[derive(Clone, Debug, PartialEq)]
pub struct TextFrame {
    pub lines: Vec<String>,
    pub last_action: Option<usize>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct MinAtarFrame {
    pub nrow: usize,
    pub ncol: usize,
    /// The channels' names in order (Breakout: paddle, ball, trail, brick).
    pub channels: &'static [&'static str],
    /// Rows × columns × channels, row-major, as the observation: cell `(r, c)`'s channel `k`
    /// is at `(r · ncol + c) · channels.len() + k`.
    pub cells: Vec<bool>,
    pub last_action: Option<usize>,
}

impl MinAtarFrame {
    /// Whether channel `k` is set in cell `(r, c)`.
    pub fn get(&self, r: usize, c: usize, k: usize) -> bool {
        self.cells[(r * self.ncol + c) * self.channels.len() + k]
    }
}
