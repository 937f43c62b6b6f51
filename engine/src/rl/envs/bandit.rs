//! The k-armed bandit testbed of Sutton & Barto (2nd ed., 2018), section 2.3.
//!
//! ## Description
//! A slot machine with `k` levers. Each arm `a` has a true value `q*(a)`, drawn once per
//! problem from a normal distribution with mean `mean` (0 in the book) and variance 1;
//! pulling it pays a reward drawn from `N(q*(a), 1)`. With `stationary=false` the values
//! drift instead (Exercise 2.5): they start equal (at `mean`) and after every pull each
//! takes an independent step of `N(0, 0.01²)`.
//!
//! ## Actions
//! `Discrete(k)`: pull arm `0..k` (default `k = 10`).
//!
//! ## Observations
//! `Discrete(1)`: a bandit has no state; the observation is always 0.
//!
//! ## Episodes and runs
//! One pull is one episode (it terminates at once), so a training run of `n` episodes is
//! the book's run of `n` steps on one problem, and the per-episode curves of `compare` are
//! the book's per-step curves (Figure 2.2 is 2,000 runs × 1,000 episodes). The problem
//! (`q*`) is drawn by the environment's first seeded reset, so each run's seed is its own
//! problem; later resets, seeded or not, keep that problem and only reseed the reward
//! noise — a greedy evaluation on other seeds plays the same machine.
//!
//! ## Per-episode measure
//! `optimal`: 1 when the pull was of an arm with the largest `q*` at that moment, else 0
//! (its mean over runs is the book's "% optimal action").
//!
//! ## Arguments
//! `arms` (2 to 20, default 10), `stationary` (default true), `mean` (the mean of the
//! `q*`, default 0; Figure 2.5 uses 4).

use super::args::Args;
use crate::rl::env::{
    Env, EnvError, EpisodeMetric, Frame, LearnedValues, Obs, ObservationSpace, Step, TextFrame,
};
use crate::rl::seeding::Rng;
use rand::{RngExt, SeedableRng};

/// The most arms a testbed may have (one name each).
pub const MAX_ARMS: usize = 20;

const ARM_NAMES: [&str; MAX_ARMS] = [
    "Arm 0", "Arm 1", "Arm 2", "Arm 3", "Arm 4", "Arm 5", "Arm 6", "Arm 7", "Arm 8", "Arm 9", "Arm 10",
    "Arm 11", "Arm 12", "Arm 13", "Arm 14", "Arm 15", "Arm 16", "Arm 17", "Arm 18", "Arm 19",
];

/// The longest bar the text draws (the best arm's).
const BAR: usize = 8;

/// The standard deviation of one step of the drifting values' random walk (Exercise 2.5).
pub const DRIFT_STD: f64 = 0.01;

/// A draw from the standard normal distribution (Box–Muller, two uniform draws).
pub fn standard_normal(rng: &mut Rng) -> f64 {
    // 1 − u lies in (0, 1], so the logarithm is finite.
    let u: f64 = 1.0 - rng.random::<f64>();
    let v: f64 = rng.random::<f64>();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

/// The testbed; see the module documentation.
#[derive(Clone, Debug)]
pub struct Bandit {
    arms: usize,
    stationary: bool,
    mean: f64,
    /// `q*(a)`, drawn at the first seeded reset.
    q_star: Vec<f64>,
    drawn: bool,
    last_action: Option<usize>,
    last_reward: Option<f64>,
    /// Whether the last pull was of a best arm.
    last_optimal: Option<bool>,
    rng: Rng,
}

impl Bandit {
    pub fn new(arms: usize, stationary: bool, mean: f64) -> Self {
        let mut bandit = Self {
            arms,
            stationary,
            mean,
            q_star: vec![mean; arms],
            drawn: false,
            last_action: None,
            last_reward: None,
            last_optimal: None,
            rng: Rng::seed_from_u64(super::tabular_env::DEFAULT_SEED),
        };
        bandit.draw_problem();
        bandit
    }

    pub fn from_args(args: &Args) -> Result<Self, EnvError> {
        let text = args.text("arms");
        let arms = match text.trim().parse::<usize>() {
            Ok(k) if (2..=MAX_ARMS).contains(&k) => k,
            _ => {
                return Err(EnvError::BadArg {
                    key: "arms".into(),
                    value: text.into(),
                    expected: format!("a whole number from 2 to {MAX_ARMS}"),
                });
            }
        };
        let mean = args.float("mean", -100.0..=100.0, "a number from -100 to 100")?;
        Ok(Self::new(arms, args.bool("stationary")?, mean))
    }

    /// The true values `q*(a)` of the problem being played.
    pub fn q_star(&self) -> &[f64] {
        &self.q_star
    }

    /// The largest true value: an arm with it is a best arm (several tie while drifting
    /// values are still level).
    pub fn best_value(&self) -> f64 {
        self.q_star.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }

    /// Draws a new problem from the stream: `q*(a) ~ N(mean, 1)`, or all at `mean` for the
    /// drifting testbed.
    fn draw_problem(&mut self) {
        for a in 0..self.arms {
            self.q_star[a] = if self.stationary {
                self.mean + standard_normal(&mut self.rng)
            } else {
                self.mean
            };
        }
    }
}

impl Env for Bandit {
    fn id(&self) -> &str {
        "Bandit-10"
    }

    fn reset(&mut self, seed: Option<u64>) -> Obs {
        super::common::reseed(&mut self.rng, seed);
        if seed.is_some() && !self.drawn {
            self.draw_problem();
            self.drawn = true;
        }
        self.last_action = None;
        self.last_reward = None;
        self.last_optimal = None;
        Obs::Discrete(0)
    }

    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        if action >= self.arms {
            return Err(super::common::refuse_action(self, action));
        }
        self.last_optimal = Some(self.q_star[action] == self.best_value());
        let reward = self.q_star[action] + standard_normal(&mut self.rng);
        if !self.stationary {
            for q in &mut self.q_star {
                *q += DRIFT_STD * standard_normal(&mut self.rng);
            }
        }
        self.last_action = Some(action);
        self.last_reward = Some(reward);
        Ok(Step {
            obs: Obs::Discrete(0),
            reward,
            terminated: true,
            truncated: false,
        })
    }

    fn action_names(&self) -> &'static [&'static str] {
        &ARM_NAMES[..self.arms]
    }

    fn observation_space(&self) -> ObservationSpace {
        ObservationSpace::Discrete(1)
    }

    fn state(&self) -> Obs {
        Obs::Discrete(0)
    }

    fn set_state(&mut self, state: Obs) -> Result<(), EnvError> {
        match state {
            Obs::Discrete(0) => {
                self.last_action = None;
                self.last_reward = None;
                self.last_optimal = None;
                Ok(())
            }
            other => Err(EnvError::bad_state(
                self.id(),
                format!("{other:?}"),
                "0, the bandit's one state",
            )),
        }
    }

    fn rng(&self) -> Option<&Rng> {
        Some(&self.rng)
    }

    fn set_rng(&mut self, rng: Rng) {
        self.rng = rng;
    }

    fn set_last_action(&mut self, action: Option<usize>) {
        self.last_action = action.filter(|&a| a < self.arms);
    }

    fn parse_state(&self, text: &str) -> Result<Obs, EnvError> {
        match text.trim() {
            "0" => Ok(Obs::Discrete(0)),
            _ => Err(EnvError::bad_state(self.id(), text, "0, the bandit's one state")),
        }
    }

    fn frame(&self) -> Frame {
        Frame::Text(TextFrame {
            lines: self.ansi().lines().map(str::to_string).collect(),
            last_action: self.last_action,
        })
    }

    /// The last pull, then one line per arm: `*` on a best arm, its true value and a bar
    /// of up to [`BAR`] characters from the lowest value to the highest.
    fn ansi(&self) -> String {
        let mut out = match (self.last_action, self.last_reward) {
            (Some(a), Some(r)) => format!("  (Arm {a}: reward {r:+.2})\n"),
            (Some(a), None) => format!("  (Arm {a})\n"),
            _ => "\n".to_string(),
        };
        let low = self.q_star.iter().copied().fold(f64::INFINITY, f64::min);
        let high = self.best_value();
        let span = (high - low).max(1e-9);
        for (a, &q) in self.q_star.iter().enumerate() {
            let bar = "#".repeat(1 + ((q - low) / span * (BAR - 1) as f64).round() as usize);
            let mark = if q == high { '*' } else { ' ' };
            out.push_str(&format!("{mark}{a:>2} q*={q:+.2} {bar}\n"));
        }
        out
    }

    fn took_a_best_action(&self) -> Option<bool> {
        self.last_optimal
    }

    fn episode_metric(&self, _learned: &mut LearnedValues<'_>) -> Option<EpisodeMetric> {
        self.last_optimal.map(|optimal| EpisodeMetric {
            name: "optimal",
            value: f64::from(u8::from(optimal)),
        })
    }
}
