//! MinAtar's Breakout (Young & Tian, 2019, "MinAtar: An Atari-Inspired Testbed for Thorough
//! and Reproducible Reinforcement Learning Experiments", arXiv:1903.03176), rule for rule as
//! `minatar/environments/breakout.py` (MinAtar 1.0.15), with the sticky actions of
//! `minatar/environment.py` and the two registrations of `minatar/gym.py`.
//!
//! ## Description
//! A paddle on the bottom row of a 10×10 board bounces a ball into three rows of bricks at the
//! top. The ball only travels along diagonals; it is reflected by the walls, the ceiling and
//! bricks; on the paddle's row it bounces back up when the paddle is under the cell the ball
//! comes from, and is sent back the way it came when the paddle is under the cell it moves
//! to (the paddle's "side"). When the last brick is gone, three fresh rows appear as the ball
//! reaches the bottom. Four binary channels are what an agent sees, the miniature of Atari's
//! pixels (Mnih et al., 2015): a trail channel marks where the ball was one step ago, so a
//! single frame shows its direction.
//!
//! ## Actions
//! `MinAtar/Breakout-v1`: `Discrete(3)`, MinAtar's minimal action set: 0 `Noop`, 1 `Left`,
//! 2 `Right` (move the paddle one cell). `MinAtar/Breakout-v0`: `Discrete(6)`, MinAtar's full
//! indices 0–5 (`n l u r d f`): `Noop Left Up Right Down Fire`; only `Left` and `Right` do
//! anything in Breakout.
//!
//! ## Observation
//! `Box(0, 1, (10, 10, 4))`, as MinAtar's `env.state()`, flattened row-major into 400 values:
//! index `(row · 10 + column) · 4 + channel`, rows top to bottom, channels 0 paddle,
//! 1 ball, 2 trail, 3 brick. Every value is 0 or 1, so the observation is an
//! [`Obs::Binary`] (bits: an `Obs` of 400 floats would make every environment's steps
//! copy 3.2 kB); `BinaryObs::to_f64` gives the floats a network reads.
//!
//! ## Rewards
//! +1 for each brick broken, 0 otherwise.
//!
//! ## Starting state
//! Bricks fill rows 1–3, the paddle is in column 4, the ball in row 3: either column 0
//! moving down-right or column 9 moving down-left, with probability ½ each (MinAtar's
//! `reset`), or the side fixed by `ball_start`. The trail starts on the ball.
//!
//! ## Episode end
//! Terminated when the ball reaches the bottom row without hitting the paddle. MinAtar's
//! Gymnasium registration (`minatar/gym.py`) sets no step limit and no reward threshold, so
//! neither does this one (a player that never misses plays for ever: give
//! `max_episode_steps=N` to cut it off).
//!
//! ## Arguments
//! `sticky=P` (default 0.1, `minatar/environment.py`'s `sticky_action_prob`): with
//! probability P a step repeats the previous action instead of the one chosen (the previous
//! action starts as `Noop` when the environment is made and, as in MinAtar, is not reset by
//! `reset`). `ball_start=random|0|1`: the ball's starting side. `trail=false` (not
//! MinAtar's): the trail channel stays empty, so a board shows where the ball is but not
//! where it goes (the pixels lesson's broken setup). `max_episode_steps`.

use super::args::Args;
use super::common::last_action_line;
use crate::rl::env::{BinaryObs, Env, EnvError, Frame, MinAtarFrame, Obs, ObservationSpace, Step};
use crate::rl::seeding::Rng;
use rand::{RngExt, SeedableRng};

/// The board's side (rows = columns = 10).
pub const SIZE: usize = 10;
/// Channels of a cell, in MinAtar's order.
pub const CHANNELS: &[&str] = &["paddle", "ball", "trail", "brick"];
const PADDLE: usize = 0;
const BALL: usize = 1;
const TRAIL: usize = 2;
const BRICK: usize = 3;
/// The length of an observation: 10 × 10 × 4.
pub const OBS_LEN: usize = SIZE * SIZE * 4;

/// MinAtar's full action set (`action_map = ['n','l','u','r','d','f']`).
pub const FULL_ACTIONS: &[&str] = &["Noop", "Left", "Up", "Right", "Down", "Fire"];
/// The minimal set (`minimal_action_set`: n, l, r) as names.
pub const MINIMAL_ACTIONS: &[&str] = &["Noop", "Left", "Right"];
/// The minimal set as indices into the full one.
const MINIMAL_TO_FULL: [usize; 3] = [0, 1, 3];

/// The index of a value in the flattened observation.
pub fn obs_index(row: usize, col: usize, channel: usize) -> usize {
    (row * SIZE + col) * CHANNELS.len() + channel
}

/// MinAtar's ball directions: 0 up-left, 1 up-right, 2 down-right, 3 down-left.
fn step_of(dir: u8) -> (i32, i32) {
    match dir {
        0 => (-1, -1),
        1 => (1, -1),
        2 => (1, 1),
        _ => (-1, 1),
    }
}

/// Breakout; see the module documentation.
#[derive(Clone, Debug)]
pub struct Breakout {
    id: &'static str,
    /// `-v0`: the six actions; `-v1`: the minimal three.
    full_action_set: bool,
    sticky: f64,
    /// `None`: the side is drawn at every reset.
    ball_start: Option<usize>,
    /// Whether the observation shows the trail (`trail=false` leaves channel 2 empty).
    trail: bool,
    ball_x: i32,
    ball_y: i32,
    ball_dir: u8,
    /// The paddle's column.
    pos: i32,
    /// `[row][column]`.
    bricks: [[bool; SIZE]; SIZE],
    /// The ball hit a brick on the last step (MinAtar's `strike`: a ball cannot break two
    /// bricks on consecutive steps).
    strike: bool,
    last_x: i32,
    last_y: i32,
    terminal: bool,
    /// The previous full-set action, which a sticky step repeats.
    previous_full_action: usize,
    /// The action the agent chose last, in this environment's own indices (for the frame).
    last_action: Option<usize>,
    rng: Rng,
}

impl Breakout {
    /// `MinAtar/Breakout-v1` (`full_action_set = false`) or `-v0`, without a time limit.
    pub fn new(full_action_set: bool, sticky: f64, ball_start: Option<usize>) -> Self {
        assert!((0.0..=1.0).contains(&sticky), "sticky must be a probability");
        assert!(ball_start.is_none_or(|s| s < 2), "ball_start is 0 or 1");
        let mut env = Self {
            id: if full_action_set {
                "MinAtar/Breakout-v0"
            } else {
                "MinAtar/Breakout-v1"
            },
            full_action_set,
            sticky,
            ball_start,
            trail: true,
            ball_x: 0,
            ball_y: 3,
            ball_dir: 2,
            pos: 4,
            bricks: [[false; SIZE]; SIZE],
            strike: false,
            last_x: 0,
            last_y: 3,
            terminal: false,
            previous_full_action: 0,
            last_action: None,
            rng: Rng::seed_from_u64(0),
        };
        env.reset(None);
        env
    }

    /// From the registry's checked arguments.
    pub fn from_args(args: &Args, full_action_set: bool) -> Result<Self, EnvError> {
        let sticky = args.float("sticky", 0.0..=1.0, "a probability in [0, 1]")?;
        let ball_start = match args.text("ball_start") {
            v if v.eq_ignore_ascii_case("random") => None,
            "0" => Some(0),
            "1" => Some(1),
            v => {
                return Err(EnvError::BadArg {
                    key: "ball_start".into(),
                    value: v.to_string(),
                    expected: "0 (column 0, moving down-right), 1 (column 9, moving down-left) or random"
                        .into(),
                });
            }
        };
        let mut env = Self::new(full_action_set, sticky, ball_start);
        env.trail = args.bool("trail")?;
        Ok(env)
    }

    fn fill_bricks(&mut self) {
        for row in &mut self.bricks[1..4] {
            row.fill(true);
        }
    }

    /// MinAtar's `act` on a full-set action index, after the sticky draw.
    fn act(&mut self, full_action: usize) -> (f64, bool) {
        let mut reward = 0.0;
        if self.terminal {
            return (reward, true);
        }
        match full_action {
            1 => self.pos = (self.pos - 1).max(0),
            3 => self.pos = (self.pos + 1).min(9),
            _ => {}
        }
        self.last_x = self.ball_x;
        self.last_y = self.ball_y;
        let (dx, dy) = step_of(self.ball_dir);
        let mut new_x = self.ball_x + dx;
        let mut new_y = self.ball_y + dy;
        let mut strike_toggle = false;
        if !(0..=9).contains(&new_x) {
            new_x = new_x.clamp(0, 9);
            self.ball_dir = [1, 0, 3, 2][self.ball_dir as usize];
        }
        // The same chain of cases as MinAtar: the ceiling, else a brick, else the bottom row.
        if new_y < 0 {
            new_y = 0;
            self.ball_dir = [3, 2, 1, 0][self.ball_dir as usize];
        } else if self.bricks[new_y as usize][new_x as usize] {
            strike_toggle = true;
            // Right after a strike the ball goes through a brick (MinAtar's behaviour).
            if !self.strike {
                reward += 1.0;
                self.strike = true;
                self.bricks[new_y as usize][new_x as usize] = false;
                new_y = self.last_y;
                self.ball_dir = [3, 2, 1, 0][self.ball_dir as usize];
            }
        } else if new_y == 9 {
            if self.bricks.iter().flatten().all(|b| !b) {
                self.fill_bricks();
            }
            if self.ball_x == self.pos {
                self.ball_dir = [3, 2, 1, 0][self.ball_dir as usize];
                new_y = self.last_y;
            } else if new_x == self.pos {
                self.ball_dir = [2, 3, 0, 1][self.ball_dir as usize];
                new_y = self.last_y;
            } else {
                self.terminal = true;
            }
        }
        if !strike_toggle {
            self.strike = false;
        }
        self.ball_x = new_x;
        self.ball_y = new_y;
        (reward, self.terminal)
    }

    /// MinAtar's `env.state()`, flattened (see the module documentation).
    pub fn observation(&self) -> Vec<f64> {
        let mut obs = vec![0.0; OBS_LEN];
        obs[obs_index(self.ball_y as usize, self.ball_x as usize, BALL)] = 1.0;
        obs[obs_index(9, self.pos as usize, PADDLE)] = 1.0;
        if self.trail {
            obs[obs_index(self.last_y as usize, self.last_x as usize, TRAIL)] = 1.0;
        }
        for (r, row) in self.bricks.iter().enumerate() {
            for (c, &b) in row.iter().enumerate() {
                if b {
                    obs[obs_index(r, c, BRICK)] = 1.0;
                }
            }
        }
        obs
    }

    /// The ball's column, row and direction (0 up-left, 1 up-right, 2 down-right,
    /// 3 down-left), the paddle's column.
    pub fn ball_and_paddle(&self) -> (usize, usize, u8, usize) {
        (
            self.ball_x as usize,
            self.ball_y as usize,
            self.ball_dir,
            self.pos as usize,
        )
    }

    fn bad_state(&self, state: String, why: &str) -> EnvError {
        EnvError::BadState {
            env: self.id.to_string(),
            state,
            expected: format!(
                "{why}; a state is 400 values 0/1 (rows × columns × channels paddle, ball, trail, brick, as `env trace --json` prints), or ball_x,ball_y,ball_dir,paddle (columns and rows 0..9, direction 0 up-left, 1 up-right, 2 down-right, 3 down-left) with the starting bricks"
            ),
        }
    }

    /// The observation of the short form `ball_x,ball_y,ball_dir,paddle` with the starting
    /// bricks: the trail one step behind the ball, kept on the board (so that
    /// [`Env::set_state`] reads the same direction back).
    fn short_state(&self, x: i32, y: i32, dir: u8, paddle: i32) -> Vec<f64> {
        let (dx, dy) = step_of(dir);
        let mut env = self.clone();
        env.ball_x = x;
        env.ball_y = y;
        env.pos = paddle;
        env.last_x = (x - dx).clamp(0, 9);
        env.last_y = (y - dy).clamp(0, 9);
        env.bricks = [[false; SIZE]; SIZE];
        env.fill_bricks();
        env.observation()
    }
}

/// The one cell of a channel that is set, if exactly one is.
fn single_cell(obs: &[f64], channel: usize, rows: std::ops::Range<usize>) -> Option<(i32, i32)> {
    let mut found = None;
    for r in 0..SIZE {
        for c in 0..SIZE {
            if obs[obs_index(r, c, channel)] == 1.0 {
                if found.is_some() || !rows.contains(&r) {
                    return None;
                }
                found = Some((c as i32, r as i32));
            }
        }
    }
    found
}

impl Env for Breakout {
    fn id(&self) -> &str {
        self.id
    }

    fn reset(&mut self, seed: Option<u64>) -> Obs {
        super::common::reseed(&mut self.rng, seed);
        // Drawn even when the side is fixed, so that fixing it leaves the sticky draws of
        // the episode unchanged.
        let drawn = self.rng.random_range(0..2usize);
        let side = self.ball_start.unwrap_or(drawn);
        (self.ball_x, self.ball_dir) = [(0, 2), (9, 3)][side];
        self.ball_y = 3;
        self.pos = 4;
        self.bricks = [[false; SIZE]; SIZE];
        self.fill_bricks();
        self.strike = false;
        self.last_x = self.ball_x;
        self.last_y = self.ball_y;
        self.terminal = false;
        self.last_action = None;
        self.state()
    }

    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        if action >= self.n_actions() {
            return Err(super::common::refuse_action(self, action));
        }
        let chosen = if self.full_action_set {
            action
        } else {
            MINIMAL_TO_FULL[action]
        };
        // MinAtar's `Environment.act`: one uniform draw per step, whatever P is.
        let full = if self.rng.random::<f64>() < self.sticky {
            self.previous_full_action
        } else {
            chosen
        };
        self.previous_full_action = full;
        self.last_action = Some(action);
        let (reward, terminated) = self.act(full);
        Ok(Step {
            obs: self.state(),
            reward,
            terminated,
            truncated: false,
        })
    }

    fn action_names(&self) -> &'static [&'static str] {
        if self.full_action_set {
            FULL_ACTIONS
        } else {
            MINIMAL_ACTIONS
        }
    }

    fn observation_space(&self) -> ObservationSpace {
        ObservationSpace::Box {
            low: vec![0.0; OBS_LEN],
            high: vec![1.0; OBS_LEN],
        }
    }

    fn image_shape(&self) -> Option<(usize, usize, usize)> {
        Some((SIZE, SIZE, CHANNELS.len()))
    }

    /// [`Breakout::observation`] as bits, set directly (a step allocates nothing).
    fn state(&self) -> Obs {
        let mut obs = BinaryObs::from_fn(OBS_LEN, |_| false);
        obs.set(obs_index(self.ball_y as usize, self.ball_x as usize, BALL), true);
        obs.set(obs_index(9, self.pos as usize, PADDLE), true);
        if self.trail {
            obs.set(obs_index(self.last_y as usize, self.last_x as usize, TRAIL), true);
        }
        for (r, row) in self.bricks.iter().enumerate() {
            for c in (0..SIZE).filter(|&c| row[c]) {
                obs.set(obs_index(r, c, BRICK), true);
            }
        }
        Obs::Binary(obs)
    }

    /// From an observation: the paddle (one cell of row 9), the ball and the trail (one cell
    /// each), the bricks. The direction is read from the trail to the ball: a step without
    /// horizontal motion was a wall's reflection (so the ball now heads away from the wall),
    /// one without vertical motion the ceiling's (now down, in row 0), the paddle's (now up,
    /// in row 8; and back the way it came if the paddle is under the ball, i.e. it hit the
    /// paddle's side) or a brick's (now down, elsewhere; the strike flag set). A ball on its
    /// trail is at a start, heading down and away from its wall. A ball in row 9 is over.
    fn set_state(&mut self, state: Obs) -> Result<(), EnvError> {
        let values = match state {
            Obs::Binary(b) => b.to_f64(),
            Obs::Vector(v) => v.as_slice().to_vec(),
            Obs::Discrete(s) => return Err(self.bad_state(s.to_string(), "not a board")),
        };
        let obs = values.as_slice();
        let shown = || format!("{} values", obs.len());
        if obs.len() != OBS_LEN {
            return Err(self.bad_state(shown(), "not 400 values"));
        }
        if obs.iter().any(|&v| v != 0.0 && v != 1.0) {
            return Err(self.bad_state(shown(), "a value other than 0 or 1"));
        }
        let paddle = single_cell(obs, PADDLE, 9..10)
            .ok_or_else(|| self.bad_state(shown(), "the paddle must be one cell of row 9"))?;
        let ball = single_cell(obs, BALL, 0..10)
            .ok_or_else(|| self.bad_state(shown(), "the ball must be one cell"))?;
        if !self.trail {
            return Err(self.bad_state(
                shown(),
                "with trail=false a board does not say where the ball goes",
            ));
        }
        let trail = single_cell(obs, TRAIL, 0..10)
            .ok_or_else(|| self.bad_state(shown(), "the trail must be one cell"))?;
        let (dx, dy) = (ball.0 - trail.0, ball.1 - trail.1);
        if dx.abs() > 1 || dy.abs() > 1 {
            return Err(self.bad_state(shown(), "the trail must touch the ball (one step behind it)"));
        }
        let right = match dx {
            0 => ball.0 == 0,
            // Bounced back off the paddle's side: the paddle is under the ball's cell.
            d if dy == 0 && ball.1 == 8 && paddle.0 == ball.0 => d < 0,
            d => d > 0,
        };
        let (down, strike) = match dy {
            0 if ball.1 == 0 => (true, false),
            0 if ball.1 == 8 => (false, false),
            0 => (true, dx != 0),
            d => (d > 0, false),
        };
        self.ball_dir = match (right, down) {
            (false, false) => 0,
            (true, false) => 1,
            (true, true) => 2,
            (false, true) => 3,
        };
        (self.ball_x, self.ball_y) = ball;
        (self.last_x, self.last_y) = trail;
        self.pos = paddle.0;
        for (r, row) in self.bricks.iter_mut().enumerate() {
            for (c, b) in row.iter_mut().enumerate() {
                *b = obs[obs_index(r, c, BRICK)] == 1.0;
            }
        }
        self.strike = strike;
        self.terminal = ball.1 == 9;
        self.last_action = None;
        Ok(())
    }

    fn set_last_action(&mut self, action: Option<usize>) {
        self.last_action = action.filter(|a| *a < self.n_actions());
    }

    fn parse_state(&self, text: &str) -> Result<Obs, EnvError> {
        let numbers: Option<Vec<f64>> = text
            .split(',')
            .map(|p| {
                p.trim()
                    .trim_matches(|c| c == '[' || c == ']')
                    .parse::<f64>()
                    .ok()
            })
            .collect();
        match numbers {
            Some(v) if v.len() == OBS_LEN => BinaryObs::from_values(&v)
                .map(Obs::Binary)
                .ok_or_else(|| self.bad_state(text.to_string(), "a value other than 0 or 1")),
            Some(v) if v.len() == 4 => {
                let in_board = |x: f64| x.fract() == 0.0 && (0.0..=9.0).contains(&x);
                if !(in_board(v[0]) && in_board(v[1]) && in_board(v[3])) {
                    return Err(self.bad_state(text.to_string(), "a column or row outside 0..9"));
                }
                if !(v[2].fract() == 0.0 && (0.0..=3.0).contains(&v[2])) {
                    return Err(self.bad_state(text.to_string(), "a direction outside 0..3"));
                }
                let obs = self.short_state(v[0] as i32, v[1] as i32, v[2] as u8, v[3] as i32);
                Ok(Obs::Binary(BinaryObs::from_fn(OBS_LEN, |i| obs[i] == 1.0)))
            }
            _ => Err(self.bad_state(text.to_string(), "not 400 or 4 numbers separated by commas")),
        }
    }

    fn frame(&self) -> Frame {
        Frame::MinAtar(MinAtarFrame {
            nrow: SIZE,
            ncol: SIZE,
            channels: CHANNELS,
            cells: self.observation().iter().map(|&v| v == 1.0).collect(),
            last_action: self.last_action,
        })
    }

    /// The board as text, one character per cell: `o` the ball, `=` the paddle, `.` the
    /// trail, `#` a brick (the first that applies), framed by walls.
    fn ansi(&self) -> String {
        let mut out = last_action_line(self.action_names(), self.last_action);
        out.push_str(&format!("+{}+\n", "-".repeat(SIZE)));
        for r in 0..SIZE as i32 {
            out.push('|');
            for c in 0..SIZE as i32 {
                let glyph = if (c, r) == (self.ball_x, self.ball_y) {
                    'o'
                } else if r == 9 && c == self.pos {
                    '='
                } else if (c, r) == (self.last_x, self.last_y) {
                    '.'
                } else if self.bricks[r as usize][c as usize] {
                    '#'
                } else {
                    ' '
                };
                out.push(glyph);
            }
            out.push_str("|\n");
        }
        out.push_str(&format!("+{}+\n", "-".repeat(SIZE)));
        if self.terminal {
            out.push_str("the ball went past the paddle: the episode is over\n");
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_start_is_minatars() {
        let env = Breakout::new(false, 0.0, Some(1));
        assert_eq!(env.ball_and_paddle(), (9, 3, 3, 4));
        let obs = env.observation();
        assert_eq!(obs.iter().sum::<f64>(), 3.0 + 30.0);
        assert_eq!(obs[obs_index(3, 9, BALL)], 1.0);
        assert_eq!(obs[obs_index(3, 9, TRAIL)], 1.0);
        assert_eq!(obs[obs_index(9, 4, PADDLE)], 1.0);
    }

    #[test]
    fn the_ansi_board_has_ten_rows_and_the_ball() {
        let env = Breakout::new(true, 0.0, Some(0));
        let text = env.ansi();
        assert_eq!(text.lines().count(), 1 + 12, "{text}");
        assert!(
            text.contains("|o#########|") && text.contains("|    =     |"),
            "{text}"
        );
    }
}
