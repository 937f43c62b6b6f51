//! CartPole, as Gymnasium's `classic_control/cartpole.py`, bit for bit.
//!
//! ## Description
//! A pole is attached by an unactuated joint to a cart moving along a frictionless track.
//! The pole starts upright; push the cart left or right to keep it balanced (Barto, Sutton
//! and Anderson, 1983).
//!
//! ## Actions
//! `Discrete(2)`: 0 push the cart to the left, 1 push it to the right (force 10 N).
//!
//! ## Observations
//! A `Box` of 4: cart position `x` (±4.8), cart velocity `x_dot` (unbounded), pole angle
//! `theta` in radians (±0.418, i.e. ±24°), pole angular velocity `theta_dot` (unbounded).
//! The observation is the f64 state itself (Gymnasium returns it cast to f32).
//!
//! ## Rewards
//! +1 for every step, including the step on which the pole falls. Steps taken after that
//! (only possible on the raw environment; [`crate::rl::env::TimeLimit`] refuses them) give 0
//! while the state stays outside the limits, as in Gymnasium.
//!
//! ## Starting state
//! Every component uniform on [−0.05, 0.05).
//!
//! ## Episode end
//! Terminated when `x < −2.4 or x > 2.4 or theta < −12° or theta > 12°` (strict, checked on
//! the state after the step; 12° is `12·2·π/360` = 0.20943951023931953, one ulp below
//! `12f64.to_radians()`). Truncated after 500 steps (`CartPole-v1`, solved at a mean
//! return of 475) or 200 (`CartPole-v0`, solved at 195).
//!
//! ## Arguments
//! `max_episode_steps`.
//!
//! ## Physics
//! Explicit Euler with time step 0.02, in Gymnasium's order of operations, with libm's
//! `sin`/`cos` (Rust's `f64::sin`/`cos`): every recorded Gymnasium step is reproduced exactly.

use super::common::last_action_line;
use crate::rl::env::{CartPoleFrame, Env, EnvError, Frame, Obs, ObsVec, ObservationSpace, Step};
use crate::rl::seeding::Rng;
use rand::{RngExt, SeedableRng};
use std::f64::consts::PI;

pub const ACTION_NAMES: &[&str] = &["Left", "Right"];

pub const GRAVITY: f64 = 9.8;
pub const MASSCART: f64 = 1.0;
pub const MASSPOLE: f64 = 0.1;
pub const TOTAL_MASS: f64 = MASSPOLE + MASSCART;
/// Half the pole's length.
pub const LENGTH: f64 = 0.5;
pub const POLEMASS_LENGTH: f64 = MASSPOLE * LENGTH;
pub const FORCE_MAG: f64 = 10.0;
/// Seconds between state updates.
pub const TAU: f64 = 0.02;
/// 12 degrees, computed as Gymnasium does (`12 * 2 * math.pi / 360`, left to right).
pub const THETA_THRESHOLD_RADIANS: f64 = 12.0 * 2.0 * PI / 360.0;
pub const X_THRESHOLD: f64 = 2.4;

/// CartPole; see the module documentation.
#[derive(Clone, Debug)]
pub struct CartPole {
    id: &'static str,
    /// `[x, x_dot, theta, theta_dot]`.
    state: [f64; 4],
    /// Gymnasium's `steps_beyond_terminated`: `None` until the pole has fallen.
    steps_beyond_terminated: Option<u32>,
    last_action: Option<usize>,
    rng: Rng,
}

impl CartPole {
    fn new(id: &'static str) -> Self {
        let mut env = Self {
            id,
            state: [0.0; 4],
            steps_beyond_terminated: None,
            last_action: None,
            rng: Rng::seed_from_u64(0),
        };
        env.reset(None);
        env
    }

    /// `CartPole-v1` without its time limit.
    pub fn v1() -> Self {
        Self::new("CartPole-v1")
    }

    /// `CartPole-v0` without its time limit.
    pub fn v0() -> Self {
        Self::new("CartPole-v0")
    }

    /// `[x, x_dot, theta, theta_dot]`.
    pub fn physics_state(&self) -> [f64; 4] {
        self.state
    }

    /// One Euler step of the dynamics, exactly as Gymnasium evaluates it.
    #[inline]
    pub fn dynamics(state: [f64; 4], action: usize) -> [f64; 4] {
        let [x, x_dot, theta, theta_dot] = state;
        let force = if action == 1 { FORCE_MAG } else { -FORCE_MAG };
        let costheta = theta.cos();
        let sintheta = theta.sin();
        let temp = (force + POLEMASS_LENGTH * (theta_dot * theta_dot) * sintheta) / TOTAL_MASS;
        let thetaacc = (GRAVITY * sintheta - costheta * temp)
            / (LENGTH * (4.0 / 3.0 - MASSPOLE * (costheta * costheta) / TOTAL_MASS));
        let xacc = temp - POLEMASS_LENGTH * thetaacc * costheta / TOTAL_MASS;
        // Euler: each position advances with the old velocity.
        [
            x + TAU * x_dot,
            x_dot + TAU * xacc,
            theta + TAU * theta_dot,
            theta_dot + TAU * thetaacc,
        ]
    }

    /// Whether a state is outside the limits (strict inequalities, as Gymnasium).
    #[inline]
    #[allow(clippy::manual_range_contains, reason = "spelled as Gymnasium spells it")]
    pub fn out_of_bounds(state: &[f64; 4]) -> bool {
        let [x, _, theta, _] = *state;
        x < -X_THRESHOLD
            || x > X_THRESHOLD
            || theta < -THETA_THRESHOLD_RADIANS
            || theta > THETA_THRESHOLD_RADIANS
    }
}

impl Env for CartPole {
    fn id(&self) -> &str {
        self.id
    }

    fn reset(&mut self, seed: Option<u64>) -> Obs {
        super::common::reseed(&mut self.rng, seed);
        for v in &mut self.state {
            // Uniform on [-0.05, 0.05), as numpy's `uniform(low, high)`: low + (high - low) * u.
            *v = -0.05 + 0.1 * self.rng.random::<f64>();
        }
        self.steps_beyond_terminated = None;
        self.last_action = None;
        Obs::vector(&self.state)
    }

    #[inline]
    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        if action >= 2 {
            return Err(super::common::refuse_action(self, action));
        }
        self.state = Self::dynamics(self.state, action);
        self.last_action = Some(action);
        let terminated = Self::out_of_bounds(&self.state);
        let reward = if !terminated {
            1.0
        } else if self.steps_beyond_terminated.is_none() {
            // The step on which the pole falls still earns its reward.
            self.steps_beyond_terminated = Some(0);
            1.0
        } else {
            self.steps_beyond_terminated = self.steps_beyond_terminated.map(|n| n + 1);
            0.0
        };
        Ok(Step {
            obs: Obs::Vector(ObsVec::from_array(self.state)),
            reward,
            terminated,
            truncated: false,
        })
    }

    fn rng(&self) -> Option<&Rng> {
        Some(&self.rng)
    }

    fn set_rng(&mut self, rng: Rng) {
        self.rng = rng;
    }

    fn action_names(&self) -> &'static [&'static str] {
        ACTION_NAMES
    }

    fn observation_space(&self) -> ObservationSpace {
        ObservationSpace::Box {
            low: vec![
                -X_THRESHOLD * 2.0,
                f64::NEG_INFINITY,
                -THETA_THRESHOLD_RADIANS * 2.0,
                f64::NEG_INFINITY,
            ],
            high: vec![
                X_THRESHOLD * 2.0,
                f64::INFINITY,
                THETA_THRESHOLD_RADIANS * 2.0,
                f64::INFINITY,
            ],
        }
    }

    fn state(&self) -> Obs {
        Obs::vector(&self.state)
    }

    fn set_state(&mut self, state: Obs) -> Result<(), EnvError> {
        let bad = |shown: String| EnvError::BadState {
            env: self.id.to_string(),
            state: shown,
            expected: "four finite numbers x,x_dot,theta,theta_dot".into(),
        };
        match state {
            Obs::Vector(v) if v.as_slice().len() == 4 && v.as_slice().iter().all(|x| x.is_finite()) => {
                self.state.copy_from_slice(v.as_slice());
                self.steps_beyond_terminated = None;
                self.last_action = None;
                Ok(())
            }
            Obs::Vector(v) => Err(bad(format!("{:?}", v.as_slice()))),
            Obs::Discrete(s) => Err(bad(s.to_string())),
            Obs::Binary(b) => Err(bad(format!("{b:?}"))),
        }
    }

    fn set_last_action(&mut self, action: Option<usize>) {
        self.last_action = action.filter(|a| *a < 2);
    }

    fn parse_state(&self, text: &str) -> Result<Obs, EnvError> {
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        let values: Option<Vec<f64>> = parts
            .iter()
            .map(|p| p.parse::<f64>().ok().filter(|x| x.is_finite()))
            .collect();
        match values {
            Some(v) if v.len() == 4 => Ok(Obs::vector(&v)),
            _ => Err(EnvError::BadState {
                env: self.id.to_string(),
                state: text.to_string(),
                expected:
                    "four finite numbers separated by commas: x,x_dot,theta,theta_dot (e.g. 0,0,0.05,0)"
                        .into(),
            }),
        }
    }

    fn frame(&self) -> Frame {
        let [x, x_dot, theta, theta_dot] = self.state;
        Frame::CartPole(CartPoleFrame {
            x,
            x_dot,
            theta,
            theta_dot,
            x_threshold: X_THRESHOLD,
            theta_threshold: THETA_THRESHOLD_RADIANS,
            last_action: self.last_action,
        })
    }

    /// A text drawing: the last action (as the toy-text environments show it), the pole
    /// leaning by its angle above the cart on a track from −2.4 to 2.4, then the four numbers.
    fn ansi(&self) -> String {
        const WIDTH: usize = 49;
        const POLE_ROWS: usize = 4;
        let [x, x_dot, theta, theta_dot] = self.state;
        let centre = (WIDTH - 1) as f64 / 2.0;
        let column = |x: f64| {
            (centre + x / X_THRESHOLD * centre)
                .round()
                .clamp(0.0, (WIDTH - 1) as f64) as usize
        };
        let cart = column(x);
        let mut out = last_action_line(ACTION_NAMES, self.last_action);
        // The pole: row k above the cart is k rows up, shifted by k·tan(theta) columns
        // (doubled, since a character cell is about twice as tall as it is wide).
        let glyph = if theta.abs() < 0.05 {
            '|'
        } else if theta > 0.0 {
            '/'
        } else {
            '\\'
        };
        for k in (1..=POLE_ROWS).rev() {
            let shift = (k as f64 * 2.0 * theta.tan()).round();
            let col = (cart as f64 + shift).clamp(0.0, (WIDTH - 1) as f64) as usize;
            let mut line = [' '; WIDTH];
            line[col] = glyph;
            out.push_str(line.iter().collect::<String>().trim_end());
            out.push('\n');
        }
        let mut cart_line = [' '; WIDTH];
        for (i, c) in "[=o=]".chars().enumerate() {
            if let Some(cell) = (cart + i).checked_sub(2).and_then(|j| cart_line.get_mut(j)) {
                *cell = c;
            }
        }
        out.push_str(cart_line.iter().collect::<String>().trim_end());
        out.push('\n');
        out.push_str(&"=".repeat(WIDTH));
        out.push('\n');
        out.push_str(&format!("-2.4{:^w$}+2.4\n", "0", w = WIDTH - 8));
        out.push_str(&format!(
            "x {x:+.4}  x_dot {x_dot:+.4}  theta {theta:+.4} ({:+.2}°)  theta_dot {theta_dot:+.4}\n",
            theta.to_degrees()
        ));
        if Self::out_of_bounds(&self.state) {
            out.push_str("the pole has fallen (or the cart left the track)\n");
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants_have_gymnasiums_bits() {
        assert_eq!(THETA_THRESHOLD_RADIANS.to_bits(), 0x3fca_cee9_f37b_ebd5);
        assert_eq!(TOTAL_MASS, 1.1);
        assert_eq!(POLEMASS_LENGTH, 0.05);
    }

    #[test]
    fn boundary_is_strict() {
        assert!(!CartPole::out_of_bounds(&[
            2.4,
            0.0,
            THETA_THRESHOLD_RADIANS,
            0.0
        ]));
        assert!(CartPole::out_of_bounds(&[2.4f64.next_up(), 0.0, 0.0, 0.0]));
    }

    #[test]
    fn rewards_after_the_fall_are_zero_on_the_raw_env() {
        let mut env = CartPole::v1();
        env.set_state(Obs::vector(&[0.0, 0.0, 0.3, 0.0])).unwrap();
        assert_eq!(env.step(1).unwrap().reward, 1.0);
        let next = env.step(1).unwrap();
        assert!(next.terminated);
        assert_eq!(next.reward, 0.0);
    }

    #[test]
    fn ansi_shows_the_numbers() {
        let mut env = CartPole::v1();
        env.set_state(Obs::vector(&[0.5, 0.0, 0.1, 0.0])).unwrap();
        let text = env.ansi();
        assert!(text.contains("x +0.5000") && text.contains('/'), "{text}");
    }
}
