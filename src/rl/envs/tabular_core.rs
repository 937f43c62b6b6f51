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
        let outcomes = self.model.outcomes(self.state, action);
        // A certain outcome needs no draw (all of Taxi, FrozenLake's holes and goal).
        let outcome = if outcomes.len() == 1 {
            outcomes[0]
        } else {
            outcomes[sample_index(outcomes, self.rng.random::<f64>())]
        };
        self.state = outcome.next;
        self.last_action = Some(action);
        outcome
    }

    /// As [`TabularCore::step`], also returning which entry of `P[s][a]` was drawn (the
    /// dice game reads its die face from it).
    pub fn step_indexed(&mut self, action: usize) -> (usize, Transition) {
        let u = self.rng.random::<f64>();
        let outcomes = self.model.outcomes(self.state, action);
        let index = sample_index(outcomes, u);
        let outcome = outcomes[index];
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

/// The entry [`TabularModel::sample`] picks (the first whose cumulative probability
/// exceeds `u`), found without a data-dependent branch: the cumulative sums only grow, so
/// the entries whose sum is still `<= u` are a prefix, and their count is the index. A
/// random outcome otherwise costs a mispredicted branch on almost every step.
#[inline]
pub fn sample_index(outcomes: &[Transition], u: f64) -> usize {
    let mut cumulative = 0.0;
    let mut below = 0;
    for t in outcomes {
        cumulative += t.prob;
        below += usize::from(cumulative <= u);
    }
    below.min(outcomes.len() - 1)
}

/// Gymnasium's `utils.colorize`: `\x1b[CODEm` + text + `\x1b[0m`.
pub fn colorize(text: &str, code: &str) -> String {
    format!("\x1b[{code}m{text}\x1b[0m")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::envs;
    use rand::RngExt;

    /// The branch-free pick is exactly `TabularModel::sample`, on every table, at random
    /// draws and at the cumulative boundaries themselves.
    #[test]
    fn sample_index_agrees_with_the_table() {
        let mut rng = Rng::seed_from_u64(5);
        for id in [
            "FrozenLake-v1",
            "FrozenLake8x8-v1",
            "Taxi-v3",
            "GridWorld-4x3",
            "GridWorld-4x4",
            "DiceGame",
        ] {
            let env = envs::make(id, &[]).unwrap();
            let model = env.tabular().unwrap();
            for s in 0..model.n_states() {
                for a in 0..model.n_actions() {
                    let outcomes = model.outcomes(s, a);
                    let mut draws: Vec<f64> = (0..20).map(|_| rng.random::<f64>()).collect();
                    let mut cumulative = 0.0;
                    for t in outcomes {
                        cumulative += t.prob;
                        draws.extend([cumulative, cumulative.next_down(), cumulative.next_up()]);
                    }
                    draws.extend([0.0, 1.0f64.next_down()]);
                    for u in draws.into_iter().filter(|u| (0.0..1.0).contains(u)) {
                        let want = model.sample(s, a, u);
                        assert!(
                            std::ptr::eq(&outcomes[sample_index(outcomes, u)], want),
                            "{id} P[{s}][{a}] u={u}"
                        );
                    }
                }
            }
        }
    }
}
