//! The maximisation-bias MDP of Sutton & Barto (2nd ed., 2018), Example 6.7 (Figure 6.5).
//!
//! ## Description
//! Two non-terminal states, A and B, between two ends: `end ← B ← A → end`. Every episode
//! starts in A. From A, `Right` ends the episode at once with reward 0 and `Left` moves to
//! B with reward 0. From B, each of `K` actions ends the episode with a reward drawn from
//! a normal distribution with mean −0.1 and variance 1. Going left is worse on average
//! (−0.1 against 0), yet a learner that maximises over noisy estimates of B's actions sees
//! some of them above 0 and is drawn left: the maximisation bias of §6.7.
//!
//! ## Actions
//! `Discrete(max(2, K))`, but the states differ: A allows only 0 `Left` and 1 `Right`; B
//! allows its `K` actions `0..K` (named `Left`, `Right`, `B2`, … for the keys; in B they
//! all do the same). [`Env::legal_actions`] says so and `step` refuses the others: giving
//! A the extra actions of B would change the book's MDP.
//!
//! ## Observations
//! `Discrete(4)`: 0 the left end, 1 B, 2 A, 3 the right end.
//!
//! ## Transition table
//! The table holds the expected rewards (−0.1 for B's actions), what planning needs:
//! Q*(A, Right) = 0 > Q*(A, Left) = −0.1. Steps draw B's rewards around it.
//!
//! ## Per-episode measure
//! `left`: 1 when the episode's first action from A was `Left`, else 0 (its mean over runs
//! is Figure 6.5's "% left actions from A"; the optimal ε-greedy policy with ε = 0.1 goes
//! left 5 % of the time).
//!
//! ## Arguments
//! `actions` (B's action count K, 1 to 20, default 10 as in the book).

use super::args::Args;
use super::common::{colorize, last_action_line};
use crate::rl::env::{
    Env, EnvError, EpisodeMetric, Frame, LearnedValues, Obs, ObservationSpace, Step, TextFrame,
};
use crate::rl::seeding::Rng;
use crate::rl::tabular::{TabularModel, Transition};
use rand::SeedableRng;
use std::sync::Arc;

pub const LEFT_END: usize = 0;
pub const B: usize = 1;
pub const A: usize = 2;
pub const RIGHT_END: usize = 3;
pub const LEFT: usize = 0;
pub const RIGHT: usize = 1;

/// The mean of B's rewards (their variance is 1).
pub const B_MEAN: f64 = -0.1;

/// The most actions B may have (one name each).
pub const MAX_B_ACTIONS: usize = 20;

const ACTION_NAMES: [&str; MAX_B_ACTIONS] = [
    "Left", "Right", "B2", "B3", "B4", "B5", "B6", "B7", "B8", "B9", "B10", "B11", "B12", "B13", "B14",
    "B15", "B16", "B17", "B18", "B19",
];

/// The MDP; see the module documentation.
#[derive(Clone, Debug)]
pub struct MaxBias {
    /// B's action count K.
    b_actions: usize,
    model: Arc<TabularModel>,
    state: usize,
    last_action: Option<usize>,
    last_reward: Option<f64>,
    /// Whether the episode's first action from A went left.
    went_left: Option<bool>,
    rng: Rng,
}

impl MaxBias {
    pub fn new(b_actions: usize) -> Self {
        Self {
            b_actions,
            model: Arc::new(table(b_actions)),
            state: A,
            last_action: None,
            last_reward: None,
            went_left: None,
            rng: Rng::seed_from_u64(super::tabular_env::DEFAULT_SEED),
        }
    }

    pub fn from_args(args: &Args) -> Result<Self, EnvError> {
        let text = args.text("actions");
        match text.trim().parse::<usize>() {
            Ok(k) if (1..=MAX_B_ACTIONS).contains(&k) => Ok(Self::new(k)),
            _ => Err(EnvError::BadArg {
                key: "actions".into(),
                value: text.into(),
                expected: format!("a whole number from 1 to {MAX_B_ACTIONS}: how many actions B has"),
            }),
        }
    }

    fn state_name(s: usize) -> &'static str {
        match s {
            B => "B",
            A => "A",
            _ => "end",
        }
    }

    /// The chain `end ← B ← A → end` with the current state marked by `mark`, then what
    /// each state's actions do.
    fn lines(&self, mark: impl Fn(&str) -> String) -> Vec<String> {
        let name = |s: usize| {
            let n = Self::state_name(s);
            if s == self.state { mark(n) } else { n.to_string() }
        };
        // Short lines: the tutor's panel beside the page text is 23 columns wide at 80x24.
        let chain = [LEFT_END, B, A, RIGHT_END].map(name);
        vec![
            format!("{} ← {} ← {} → {}", chain[0], chain[1], chain[2], chain[3]),
            "A: Left → B, reward 0".to_string(),
            "   Right → end, 0".to_string(),
            format!("B: {} actions → end,", self.b_actions),
            "   reward N(−0.1, 1)".to_string(),
        ]
    }
}

/// The table with B's expected reward: A allows Left and Right, B its `k` actions, the
/// ends every action (absorbing, as the random walk's).
fn table(k: usize) -> TabularModel {
    let t = Transition::new;
    let n = k.max(2);
    let row = |legal: &dyn Fn(usize) -> Option<Transition>| -> Vec<Vec<Transition>> {
        (0..n).map(|a| legal(a).into_iter().collect()).collect()
    };
    let end = |s: usize| row(&|_| Some(t(1.0, s, 0.0, true)));
    let p = vec![
        end(LEFT_END),
        row(&|a| (a < k).then(|| t(1.0, LEFT_END, B_MEAN, true))),
        row(&|a| match a {
            LEFT => Some(t(1.0, B, 0.0, false)),
            RIGHT => Some(t(1.0, RIGHT_END, 0.0, true)),
            _ => None,
        }),
        end(RIGHT_END),
    ];
    TabularModel::new(p, vec![(A, 1.0)]).with_legal(vec![n, k, 2, n])
}

impl Env for MaxBias {
    fn id(&self) -> &str {
        "MaxBias"
    }

    fn reset(&mut self, seed: Option<u64>) -> Obs {
        super::common::reseed(&mut self.rng, seed);
        self.state = A;
        self.last_action = None;
        self.last_reward = None;
        self.went_left = None;
        Obs::Discrete(A)
    }

    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        if action >= self.n_actions() {
            return Err(super::common::refuse_action(self, action));
        }
        let legal = self.model.legal(self.state);
        if action >= legal {
            let names = (0..legal).map(|a| format!("{a} {}", ACTION_NAMES[a]));
            return Err(EnvError::IllegalAction {
                env: self.id().to_string(),
                action,
                state: Self::state_name(self.state).to_string(),
                legal: names.collect::<Vec<_>>().join(", "),
            });
        }
        let outcome = self.model.outcomes(self.state, action)[0];
        let reward = if self.state == B {
            outcome.reward + super::bandit::standard_normal(&mut self.rng)
        } else {
            outcome.reward
        };
        if self.state == A && self.went_left.is_none() {
            self.went_left = Some(action == LEFT);
        }
        self.state = outcome.next;
        self.last_action = Some(action);
        self.last_reward = Some(reward);
        Ok(Step {
            obs: Obs::Discrete(outcome.next),
            reward,
            terminated: outcome.terminated,
            truncated: false,
        })
    }

    fn action_names(&self) -> &'static [&'static str] {
        &ACTION_NAMES[..self.b_actions.max(2)]
    }

    fn observation_space(&self) -> ObservationSpace {
        ObservationSpace::Discrete(4)
    }

    fn state(&self) -> Obs {
        Obs::Discrete(self.state)
    }

    fn set_state(&mut self, state: Obs) -> Result<(), EnvError> {
        match state {
            Obs::Discrete(s) if s <= RIGHT_END => {
                self.state = s;
                self.last_action = None;
                self.last_reward = None;
                self.went_left = None;
                Ok(())
            }
            other => Err(EnvError::bad_state(self.id(), format!("{other:?}"), STATES)),
        }
    }

    fn rng(&self) -> Option<&Rng> {
        Some(&self.rng)
    }

    fn set_rng(&mut self, rng: Rng) {
        self.rng = rng;
    }

    fn set_last_action(&mut self, action: Option<usize>) {
        self.last_action = action.filter(|&a| a < self.n_actions());
    }

    fn parse_state(&self, text: &str) -> Result<Obs, EnvError> {
        match text.trim().to_ascii_uppercase().as_str() {
            "A" => Ok(Obs::Discrete(A)),
            "B" => Ok(Obs::Discrete(B)),
            t => match t.parse::<usize>() {
                Ok(s) if s <= RIGHT_END => Ok(Obs::Discrete(s)),
                _ => Err(EnvError::bad_state(self.id(), text, STATES)),
            },
        }
    }

    fn frame(&self) -> Frame {
        let mut lines = vec![self.last_line().trim_end().to_string()];
        lines.extend(self.lines(|n| format!("[{n}]")));
        Frame::Text(TextFrame {
            lines,
            last_action: self.last_action,
        })
    }

    /// The last action and its reward, then the chain with the current state on a red
    /// background and what the actions do.
    fn ansi(&self) -> String {
        let mut out = self.last_line();
        for line in self.lines(|n| colorize(n, "41")) {
            out.push_str(&line);
            out.push('\n');
        }
        out
    }

    fn tabular(&self) -> Option<&TabularModel> {
        Some(&self.model)
    }

    /// Right from A is the best choice (0 against Left's −0.1).
    fn took_a_best_action(&self) -> Option<bool> {
        self.went_left.map(|left| !left)
    }

    fn episode_metric(&self, _learned: &mut LearnedValues<'_>) -> Option<EpisodeMetric> {
        self.went_left.map(|left| EpisodeMetric {
            name: "left",
            value: f64::from(u8::from(left)),
        })
    }
}

/// The states as the command line writes them.
const STATES: &str = "A, B, or a state index 0..4 (0 the left end, 1 B, 2 A, 3 the right end)";

impl MaxBias {
    /// `  (Left: reward +0.00)`, or an empty line before the first step.
    fn last_line(&self) -> String {
        match (self.last_action, self.last_reward) {
            (Some(a), Some(r)) => format!("  ({}: reward {r:+.2})\n", ACTION_NAMES[a]),
            (a, _) => last_action_line(&ACTION_NAMES, a),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Planning on the table: going right from A is optimal, left is worth B's mean.
    #[test]
    fn the_table_values_right_above_left() {
        let model = table(10);
        assert_eq!((model.legal(A), model.legal(B)), (2, 10));
        assert!(model.outcomes(A, 2).is_empty());
        assert_eq!(model.backup(A, LEFT, 1.0, &[0.0, B_MEAN, 0.0, 0.0]), B_MEAN);
        assert_eq!(model.backup(A, RIGHT, 1.0, &[0.0; 4]), 0.0);
    }
}
