//! What every tabular environment shares: the table, the current state, the last action and
//! the environment's own random stream. Steps are sampled from the table, so planning and
//! learning see the same dynamics (Gymnasium's toy-text environments work the same way).

use crate::rl::env::{EnvError, Obs};
use crate::rl::seeding::Rng;
use crate::rl::tabular::{TabularModel, Transition};
use rand::{RngExt, SeedableRng};
use std::sync::Arc;

/// The seed of a freshly made environment's stream, so that an unseeded run repeats.
pub const DEFAULT_SEED: u64 = 0;

#[derive(Clone, Debug)]
pub struct TabularCore {
    /// Shared between clones: the table never changes after it is built.
    pub model: Arc<TabularModel>,
    pub state: usize,
    pub last_action: Option<usize>,
    rng: Rng,
}

impl TabularCore {
    pub fn new(model: TabularModel) -> Self {
        let mut rng = Rng::seed_from_u64(DEFAULT_SEED);
        let state = model.sample_initial(rng.random::<f64>());
        Self {
            model: Arc::new(model),
            state,
            last_action: None,
            rng,
        }
    }

    /// Reseeds (with a seed) and draws a start state from the table's initial distribution.
    pub fn reset(&mut self, seed: Option<u64>) -> usize {
        if let Some(seed) = seed {
            self.rng = Rng::seed_from_u64(seed);
        }
        self.state = self.model.sample_initial(self.rng.random::<f64>());
        self.last_action = None;
        self.state
    }

    /// Samples an outcome of `action` in the current state and moves there. The caller
    /// has checked the action.
    #[inline]
    pub fn step(&mut self, action: usize) -> Transition {
        let u = self.rng.random::<f64>();
        let outcome = *self.model.sample(self.state, action, u);
        self.state = outcome.next;
        self.last_action = Some(action);
        outcome
    }

    /// As [`TabularCore::step`], also returning which entry of `P[s][a]` was drawn (the
    /// dice game reads its die face from it).
    pub fn step_indexed(&mut self, action: usize) -> (usize, Transition) {
        let u = self.rng.random::<f64>();
        let outcomes = self.model.outcomes(self.state, action);
        let chosen = self.model.sample(self.state, action, u);
        let index = outcomes.iter().position(|t| std::ptr::eq(t, chosen)).unwrap_or(0);
        let outcome = *chosen;
        self.state = outcome.next;
        self.last_action = Some(action);
        (index, outcome)
    }

    /// Checks a state given from outside (`--state`, `set_state`) against the table.
    pub fn check_state(&self, env: &str, state: Obs) -> Result<usize, EnvError> {
        let n = self.model.n_states();
        match state {
            Obs::Discrete(s) if s < n => Ok(s),
            other => Err(EnvError::BadState {
                env: env.to_string(),
                state: match other {
                    Obs::Discrete(s) => s.to_string(),
                    Obs::Vector(v) => format!("{:?}", v.as_slice()),
                },
                expected: format!("a state index in 0..{n}"),
            }),
        }
    }

    pub fn parse_state(&self, env: &str, text: &str) -> Result<Obs, EnvError> {
        let n = self.model.n_states();
        match text.trim().parse::<usize>() {
            Ok(s) if s < n => Ok(Obs::Discrete(s)),
            _ => Err(EnvError::BadState {
                env: env.to_string(),
                state: text.to_string(),
                expected: format!("a state index, a whole number in 0..{n}"),
            }),
        }
    }
}

/// Gymnasium's `utils.colorize`: `\x1b[CODEm` + text + `\x1b[0m`.
pub fn colorize(text: &str, code: &str) -> String {
    format!("\x1b[{code}m{text}\x1b[0m")
}
