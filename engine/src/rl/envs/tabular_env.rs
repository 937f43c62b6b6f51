//! The one [`Env`] implementation of every tabular environment. Steps are sampled from the
//! table, so planning and learning see the same dynamics (Gymnasium's toy-text environments
//! work the same way). An environment supplies its table and a [`TabularWorld`]: its
//! action names, its [`Frame`], its text, and how it reads a state.

use crate::rl::env::{Env, EnvError, EpisodeMetric, Frame, LearnedValues, Obs, ObservationSpace, Step};
use crate::rl::seeding::Rng;
use crate::rl::tabular::{TabularModel, Transition};
use rand::{RngExt, SeedableRng};
use std::sync::Arc;

/// The seed of a freshly made environment's stream, so that an unseeded run repeats.
pub const DEFAULT_SEED: u64 = 0;

/// What differs between tabular environments; [`TabularEnv`] does the rest.
pub trait TabularWorld: Clone + Send + 'static {
    /// One name per action, in action order; their count is the number of actions.
    const ACTION_NAMES: &'static [&'static str];

    /// Whether a step draws from the stream even when its outcome is certain. Most worlds
    /// skip the draw; the dice game draws on every step, so that its seeded runs keep the
    /// stream they were recorded with.
    const DRAWS_FOR_CERTAIN_OUTCOMES: bool = false;

    /// The id it was made with (`FrozenLake-v1`, `FrozenLake8x8-v1`).
    fn id(&self) -> &'static str;

    /// Plain data for the UI, with the agent in `state`.
    fn frame(&self, state: usize, last_action: Option<usize>) -> Frame;

    /// The text rendering (Gymnasium's `ansi` where it has one).
    fn ansi(&self, state: usize, last_action: Option<usize>) -> String;

    /// A state as the command line writes it; by default its index.
    fn parse_state(&self, text: &str, n_states: usize) -> Result<usize, EnvError> {
        parse_state_index(self.id(), text, n_states)
    }

    /// Refuses a state index in range that the agent can never be in (a wall).
    fn check_state(&self, _state: usize) -> Result<(), EnvError> {
        Ok(())
    }

    /// Told of every step: `entry` is which outcome of `P[from][action]` was drawn.
    #[inline]
    fn after_step(&mut self, _from: usize, _action: usize, _entry: usize) {}

    /// Told when an episode starts afresh (`reset`, `set_state`).
    fn on_new_episode(&mut self) {}

    /// The world's per-episode measure ([`Env::episode_metric`]); none by default.
    fn episode_metric(&self, _learned: &mut LearnedValues<'_>) -> Option<EpisodeMetric> {
        None
    }
}

/// A tabular environment: a world, its table, the current state, the last action and the
/// environment's own random stream.
#[derive(Clone, Debug)]
pub struct TabularEnv<W> {
    world: W,
    /// Shared between clones: the table never changes after it is built.
    model: Arc<TabularModel>,
    state: usize,
    last_action: Option<usize>,
    rng: Rng,
}

impl<W: TabularWorld> TabularEnv<W> {
    /// Starts in a state drawn from the table's initial distribution with [`DEFAULT_SEED`].
    pub fn from_table(world: W, model: TabularModel) -> Self {
        let mut rng = Rng::seed_from_u64(DEFAULT_SEED);
        let state = model.sample_initial(rng.random::<f64>());
        Self {
            world,
            model: Arc::new(model),
            state,
            last_action: None,
            rng,
        }
    }

    pub fn world(&self) -> &W {
        &self.world
    }
}

impl<W: TabularWorld> Env for TabularEnv<W> {
    fn id(&self) -> &str {
        self.world.id()
    }

    /// Reseeds (with a seed) and draws a start state from the table's initial distribution.
    fn reset(&mut self, seed: Option<u64>) -> Obs {
        super::common::reseed(&mut self.rng, seed);
        self.world.on_new_episode();
        self.state = self.model.sample_initial(self.rng.random::<f64>());
        self.last_action = None;
        Obs::Discrete(self.state)
    }

    fn rng(&self) -> Option<&Rng> {
        Some(&self.rng)
    }

    fn set_rng(&mut self, rng: Rng) {
        self.rng = rng;
    }

    /// Samples an outcome of `action` in the current state and moves there.
    #[inline]
    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        if action >= W::ACTION_NAMES.len() {
            return Err(super::common::refuse_action(self, action));
        }
        let from = self.state;
        let outcomes = self.model.outcomes(from, action);
        // A certain outcome needs no draw (all of Taxi, FrozenLake's holes and goal).
        let entry = if outcomes.len() == 1 && !W::DRAWS_FOR_CERTAIN_OUTCOMES {
            0
        } else {
            sample_index(outcomes, self.rng.random::<f64>())
        };
        let outcome = outcomes[entry];
        self.state = outcome.next;
        self.last_action = Some(action);
        self.world.after_step(from, action, entry);
        Ok(Step {
            obs: Obs::Discrete(outcome.next),
            reward: outcome.reward,
            terminated: outcome.terminated,
            truncated: false,
        })
    }

    fn action_names(&self) -> &'static [&'static str] {
        W::ACTION_NAMES
    }

    fn observation_space(&self) -> ObservationSpace {
        ObservationSpace::Discrete(self.model.n_states())
    }

    fn state(&self) -> Obs {
        Obs::Discrete(self.state)
    }

    fn set_state(&mut self, state: Obs) -> Result<(), EnvError> {
        let n = self.model.n_states();
        let s = match state {
            Obs::Discrete(s) if s < n => s,
            other => {
                return Err(EnvError::BadState {
                    env: self.world.id().to_string(),
                    state: match other {
                        Obs::Discrete(s) => s.to_string(),
                        Obs::Vector(v) => format!("{:?}", v.as_slice()),
                        Obs::Binary(b) => format!("{b:?}"),
                    },
                    expected: format!("a state index in 0..{n}"),
                });
            }
        };
        self.world.check_state(s)?;
        self.state = s;
        self.last_action = None;
        self.world.on_new_episode();
        Ok(())
    }

    fn set_last_action(&mut self, action: Option<usize>) {
        self.last_action = action.filter(|a| *a < W::ACTION_NAMES.len());
    }

    fn parse_state(&self, text: &str) -> Result<Obs, EnvError> {
        Ok(Obs::Discrete(
            self.world.parse_state(text, self.model.n_states())?,
        ))
    }

    fn frame(&self) -> Frame {
        self.world.frame(self.state, self.last_action)
    }

    fn ansi(&self) -> String {
        self.world.ansi(self.state, self.last_action)
    }

    fn tabular(&self) -> Option<&TabularModel> {
        Some(&self.model)
    }

    fn episode_metric(&self, learned: &mut LearnedValues<'_>) -> Option<EpisodeMetric> {
        self.world.episode_metric(learned)
    }
}

/// A state written as its index, a whole number in `0..n_states`.
pub fn parse_state_index(env: &str, text: &str, n_states: usize) -> Result<usize, EnvError> {
    match text.trim().parse::<usize>() {
        Ok(s) if s < n_states => Ok(s),
        _ => Err(EnvError::bad_state(
            env,
            text,
            format!("a state index, a whole number in 0..{n_states}"),
        )),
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
        for entry in envs::entries() {
            let env = envs::make(entry.id, &[]).unwrap();
            let Some(model) = env.tabular() else { continue };
            for s in 0..model.n_states() {
                for a in 0..model.legal(s) {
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
                            "{} P[{s}][{a}] u={u}",
                            entry.id
                        );
                    }
                }
            }
        }
    }
}
