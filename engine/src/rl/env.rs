//! The environment API, shaped like Gymnasium's: `reset(seed)`, `step(action)` returning
//! observation, reward, `terminated` and `truncated`, plus what the tutor needs to draw an
//! environment (`frame`) and to plan on it (`tabular`).

use crate::rl::tabular::TabularModel;
use std::fmt;

pub use super::frame::*;

/// The largest observation vector any environment returns (CartPole has 4). Binary
/// observations (MinAtar's 400 cells) are bits instead ([`BinaryObs`]): as floats they
/// would make every `Obs`, and so every step of every environment, a 3.2 kB copy.
pub const MAX_OBS_DIM: usize = 8;

/// The most values a [`BinaryObs`] holds (MinAtar's 10 × 10 × 4 = 400 fit).
pub const MAX_BINARY_OBS: usize = 64 * 7;

/// A fixed-capacity vector of 0/1 values stored as bits, so that a board observation stays
/// as small as CartPole's four floats and stepping never allocates.
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct BinaryObs {
    len: u16,
    words: [u64; MAX_BINARY_OBS / 64],
}

impl BinaryObs {
    /// `len` values, value `i` being `f(i)`. Panics above [`MAX_BINARY_OBS`]: a bug in an
    /// environment.
    pub fn from_fn(len: usize, f: impl Fn(usize) -> bool) -> Self {
        assert!(len <= MAX_BINARY_OBS, "binary observation too long");
        let mut words = [0u64; MAX_BINARY_OBS / 64];
        for i in (0..len).filter(|&i| f(i)) {
            words[i / 64] |= 1 << (i % 64);
        }
        Self {
            len: len as u16,
            words,
        }
    }

    /// From floats that are all exactly 0 or 1 (`None` otherwise, or when too long).
    pub fn from_values(values: &[f64]) -> Option<Self> {
        let binary = values.len() <= MAX_BINARY_OBS && values.iter().all(|&v| v == 0.0 || v == 1.0);
        binary.then(|| Self::from_fn(values.len(), |i| values[i] == 1.0))
    }

    pub fn len(&self) -> usize {
        usize::from(self.len)
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Value `i`. Panics when `i` is out of range.
    pub fn get(&self, i: usize) -> bool {
        assert!(
            i < self.len(),
            "index {i} of a binary observation of {}",
            self.len
        );
        self.words[i / 64] >> (i % 64) & 1 == 1
    }

    /// Sets value `i`. Panics when `i` is out of range.
    pub fn set(&mut self, i: usize, value: bool) {
        assert!(
            i < self.len(),
            "index {i} of a binary observation of {}",
            self.len
        );
        let bit = 1u64 << (i % 64);
        if value {
            self.words[i / 64] |= bit;
        } else {
            self.words[i / 64] &= !bit;
        }
    }

    pub fn iter(&self) -> impl Iterator<Item = bool> + '_ {
        (0..self.len()).map(|i| self.get(i))
    }

    /// The values as floats 0.0/1.0 (what a network reads).
    pub fn to_f64(&self) -> Vec<f64> {
        self.iter().map(|b| f64::from(u8::from(b))).collect()
    }
}

impl fmt::Debug for BinaryObs {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let bits: String = self.iter().map(|b| if b { '1' } else { '0' }).collect();
        write!(f, "BinaryObs({bits})")
    }
}

/// A fixed-capacity vector of floats, so that stepping a continuous environment never
/// allocates.
#[derive(Clone, Copy, PartialEq)]
pub struct ObsVec {
    len: usize,
    values: [f64; MAX_OBS_DIM],
}

impl ObsVec {
    /// Panics if `values` is longer than [`MAX_OBS_DIM`]: that is a bug in an environment.
    pub fn new(values: &[f64]) -> Self {
        assert!(values.len() <= MAX_OBS_DIM, "observation too long");
        let mut data = [0.0; MAX_OBS_DIM];
        data[..values.len()].copy_from_slice(values);
        Self {
            len: values.len(),
            values: data,
        }
    }

    /// From a fixed-size array: the copy is a few moves, no `memmove` call (CartPole's
    /// step path).
    #[inline]
    pub fn from_array<const N: usize>(values: [f64; N]) -> Self {
        const { assert!(N <= MAX_OBS_DIM, "observation too long") };
        let mut data = [0.0; MAX_OBS_DIM];
        data[..N].copy_from_slice(&values);
        Self { len: N, values: data }
    }

    pub fn as_slice(&self) -> &[f64] {
        &self.values[..self.len]
    }
}

impl fmt::Debug for ObsVec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.as_slice().fmt(f)
    }
}

/// What an environment shows the agent: a state index for tabular environments, a vector
/// of floats for continuous ones (CartPole's f64 state; Gymnasium returns it cast to f32).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Obs {
    Discrete(usize),
    Vector(ObsVec),
    /// A vector of 0/1 values as bits: a MinAtar board (see the environment for its order).
    Binary(BinaryObs),
}

impl Obs {
    pub fn vector(values: &[f64]) -> Self {
        Obs::Vector(ObsVec::new(values))
    }

    pub fn as_discrete(&self) -> Option<usize> {
        match self {
            Obs::Discrete(s) => Some(*s),
            Obs::Vector(_) | Obs::Binary(_) => None,
        }
    }

    pub fn as_vector(&self) -> Option<&[f64]> {
        match self {
            Obs::Vector(v) => Some(v.as_slice()),
            Obs::Discrete(_) | Obs::Binary(_) => None,
        }
    }

    pub fn as_binary(&self) -> Option<&BinaryObs> {
        match self {
            Obs::Binary(b) => Some(b),
            Obs::Discrete(_) | Obs::Vector(_) => None,
        }
    }

    /// The observation as JSON: an integer, or an array of floats (of 0/1 integers for a
    /// binary one).
    pub fn to_json(&self) -> serde_json::Value {
        match self {
            Obs::Discrete(s) => serde_json::json!(s),
            Obs::Vector(v) => serde_json::json!(v.as_slice()),
            Obs::Binary(b) => serde_json::json!(b.iter().map(u8::from).collect::<Vec<_>>()),
        }
    }
}

/// The result of one `step`, as in Gymnasium (`info` is left out).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    pub obs: Obs,
    pub reward: f64,
    /// The episode reached a terminal state of the MDP (do not bootstrap past it).
    pub terminated: bool,
    /// The episode was cut off from outside, e.g. by a time limit (bootstrapping is fine).
    pub truncated: bool,
}

impl Step {
    pub fn done(&self) -> bool {
        self.terminated || self.truncated
    }
}

/// The space observations live in.
#[derive(Clone, Debug, PartialEq)]
pub enum ObservationSpace {
    /// States `0..n`.
    Discrete(usize),
    /// A box of floats with per-dimension bounds (infinite where unbounded).
    Box { low: Vec<f64>, high: Vec<f64> },
}

impl ObservationSpace {
    pub fn n_states(&self) -> Option<usize> {
        match self {
            ObservationSpace::Discrete(n) => Some(*n),
            ObservationSpace::Box { .. } => None,
        }
    }

    pub fn dim(&self) -> usize {
        match self {
            ObservationSpace::Discrete(_) => 1,
            ObservationSpace::Box { low, .. } => low.len(),
        }
    }
}

/// Errors an environment reports. Every one of them is a caller's mistake, so each says
/// what was wrong and what would have been accepted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnvError {
    #[error("unknown environment `{id}`{suggestion}; known environments: {known}")]
    UnknownEnv {
        id: String,
        /// Empty, or ` (did you mean `X`?)`.
        suggestion: String,
        known: String,
    },
    #[error("`{env}` has no argument `{key}`{suggestion}; its arguments are: {accepted}")]
    UnknownArg {
        env: String,
        key: String,
        suggestion: String,
        accepted: String,
    },
    #[error("bad value `{value}` for `{key}`: {expected}")]
    BadArg {
        key: String,
        value: String,
        expected: String,
    },
    #[error("action {action} is out of range: `{env}` accepts actions 0..{n} ({names})")]
    InvalidAction {
        env: String,
        action: usize,
        n: usize,
        names: String,
    },
    #[error("action {action} is not legal in state {state} of `{env}`: there it accepts {legal}")]
    IllegalAction {
        env: String,
        action: usize,
        /// The state's name (`A`, `B`).
        state: String,
        /// The legal actions, numbered and named (`0 Left, 1 Right`).
        legal: String,
    },
    #[error("bad state `{state}` for `{env}`: {expected}")]
    BadState {
        env: String,
        state: String,
        expected: String,
    },
    #[error(
        "the episode is over (the last step returned terminated or truncated): call reset() before stepping again"
    )]
    EpisodeOver,
    #[error("`{env}` has no transition table: {why}")]
    NotTabular { env: String, why: String },
}

impl EnvError {
    /// A state `env` cannot be put in (`state` as given), with what it accepts.
    pub fn bad_state(env: &str, state: impl ToString, expected: impl Into<String>) -> Self {
        Self::BadState {
            env: env.to_string(),
            state: state.to_string(),
            expected: expected.into(),
        }
    }
}

/// A reinforcement-learning environment with Gymnasium's API.
///
/// Environments made by [`crate::rl::envs::make`] are wrapped in [`TimeLimit`], which also
/// refuses to step an episode that is over.
pub trait Env: Send + CloneEnv {
    /// The id it was made with, as Gymnasium names it (`Taxi-v3`).
    fn id(&self) -> &str;

    /// Starts an episode. With a seed, the environment's random stream is reseeded first
    /// (as Gymnasium's `reset(seed=...)`); without, it continues.
    fn reset(&mut self, seed: Option<u64>) -> Obs;

    /// Applies an action. Errors on an action out of range, or (through [`TimeLimit`]) when
    /// the episode is over.
    fn step(&mut self, action: usize) -> Result<Step, EnvError>;

    /// How many actions there are: one per name.
    fn n_actions(&self) -> usize {
        self.action_names().len()
    }

    /// One name per action, in action order (`Left`, `Down`, `Right`, `Up`).
    fn action_names(&self) -> &'static [&'static str];

    /// How many actions each state allows, when the states differ (MaxBias: 2 in A, K in
    /// B): state `s` allows the actions `0..counts[s]`, and `step` refuses the others. The
    /// transition table says it ([`TabularModel::with_legal`]); `None` (every other
    /// environment): every action in every state. Tabular learners choose, maximise and
    /// average over the legal actions only.
    fn legal_actions(&self) -> Option<&[usize]> {
        self.tabular().and_then(TabularModel::legal_counts)
    }

    fn observation_space(&self) -> ObservationSpace;

    /// `(rows, columns, channels)` when the observation is an image (a MinAtar board,
    /// flattened row-major with the channel fastest): what a convolutional network reads.
    fn image_shape(&self) -> Option<(usize, usize, usize)> {
        None
    }

    /// The current state, as an observation (CartPole: its f64 state).
    fn state(&self) -> Obs;

    /// Puts the environment in a given state, as `env.unwrapped.s = ...` does in Gymnasium.
    /// The episode counts as started afresh from there (no last action).
    fn set_state(&mut self, state: Obs) -> Result<(), EnvError>;

    /// The environment's random stream (`None`: it draws nothing), so a saved run can
    /// continue it where it was.
    fn rng(&self) -> Option<&crate::rl::seeding::Rng> {
        None
    }

    /// Replaces the random stream with one [`Env::rng`] gave (from a save file).
    fn set_rng(&mut self, _rng: crate::rl::seeding::Rng) {}

    /// Sets the action shown as the last one (`env render --last-action`), without
    /// stepping. [`Env::set_state`] clears it. Out-of-range actions are ignored.
    fn set_last_action(&mut self, _action: Option<usize>) {}

    /// Parses a state as the command line writes it (`--state 42`, `--state 0,0,0.1,0`).
    fn parse_state(&self, text: &str) -> Result<Obs, EnvError>;

    /// Plain data for the UI to draw.
    fn frame(&self) -> Frame;

    /// Gymnasium's `render_mode="ansi"` text where Gymnasium has one (escape codes
    /// included), otherwise a text rendering in the same spirit.
    fn ansi(&self) -> String;

    /// The transition table, for environments that have one.
    fn tabular(&self) -> Option<&TabularModel> {
        None
    }

    /// The step limit of the registered environment (`None`: unlimited). Answered by the
    /// [`TimeLimit`] an environment is made in.
    fn max_episode_steps(&self) -> Option<usize> {
        None
    }

    /// The mean return at which the registration calls the environment solved (as
    /// Gymnasium's `env.spec.reward_threshold`: an environment made outside the registry
    /// has none).
    fn reward_threshold(&self) -> Option<f64> {
        None
    }

    /// Whether an episode that ended with this step counts as a success, by the
    /// registration's [`SuccessRule`] (outside the registry, the default rule).
    fn is_success(&self, last: &Step) -> bool {
        SuccessRule::default().is_met(last, self.took_a_best_action())
    }

    /// Whether the episode just ended chose a best action, where one choice is the whole
    /// point: Bandit-10's pull of a best arm, MaxBias's Right from A. `None` (most
    /// environments): no such choice.
    fn took_a_best_action(&self) -> Option<bool> {
        None
    }

    /// The environment's per-episode measure for figures, read when an episode ends
    /// (before the reset): Bandit-10's `optimal` (1 when the pull was of a best arm),
    /// MaxBias's `left` (1 when the first action from A went left), the random walk's
    /// `rms_error` of what the learner has learned against the true values. For that last
    /// kind the caller passes [`LearnedValues`]; the environment knows nothing of
    /// learners. Recorded with the episode and summarised by `compare` like the return;
    /// `None` (most environments): no measure.
    fn episode_metric(&self, _learned: &mut LearnedValues<'_>) -> Option<EpisodeMetric> {
        None
    }
}

/// The learner's state values as it shows them when it stands in a given state (`None`:
/// it keeps no state values), the one thing an environment may ask of the learner to
/// measure an episode ([`Env::episode_metric`]). Training passes the agent's.
pub type LearnedValues<'a> = dyn FnMut(&Obs) -> Option<Vec<f64>> + 'a;

/// A named number an environment measures per episode ([`Env::episode_metric`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EpisodeMetric {
    /// Its name in `run --json` and `compare`, e.g. `optimal`, `left`, `rms_error`.
    pub name: &'static str,
    pub value: f64,
}

/// Copying an environment behind `dyn Env`; every `Clone` environment has it, so no
/// environment writes it out.
pub trait CloneEnv {
    /// A fresh copy of this environment in its current state (used to evaluate on seeds of
    /// its own without disturbing training).
    fn clone_box(&self) -> Box<dyn Env>;
}

impl<E: Env + Clone + 'static> CloneEnv for E {
    fn clone_box(&self) -> Box<dyn Env> {
        Box::new(self.clone())
    }
}

/// When an episode counts as a success, one of the facts an environment is registered with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SuccessRule {
    /// It terminated with a positive last reward: FrozenLake's goal, Taxi's delivery,
    /// GridWorld-4x3's +1 exit (so never on GridWorld-4x4, and on every DiceGame ending).
    #[default]
    EndsWithAReward,
    /// It lasted to the time limit: CartPole's pole stayed up for every step the limit
    /// allows. The pole may fall on that very last step (Gymnasium then reports both
    /// terminated and truncated); the episode still earned the full return, so it counts,
    /// and success agrees with the return (success ⇔ return = the limit).
    LastsToTheLimit,
    /// It terminated, whatever the last reward: CliffWalking's goal, the only terminal
    /// state, entered with the −1 every step costs.
    ReachesTheGoal,
    /// It chose a best action ([`Env::took_a_best_action`]): Bandit-10's best arm (any pull
    /// earns a reward, so a positive one says little), MaxBias's Right from A (every
    /// episode terminates).
    TookABestAction,
}

impl SuccessRule {
    /// `best_action`: the environment's [`Env::took_a_best_action`].
    pub fn is_met(self, last: &Step, best_action: Option<bool>) -> bool {
        match self {
            SuccessRule::EndsWithAReward => last.terminated && last.reward > 0.0,
            SuccessRule::LastsToTheLimit => last.truncated,
            SuccessRule::ReachesTheGoal => last.terminated,
            SuccessRule::TookABestAction => best_action == Some(true),
        }
    }
}

/// Cuts episodes off after `max_steps` steps (`truncated = true`), as Gymnasium's
/// `TimeLimit`, and like Gymnasium's `OrderEnforcing` refuses to step an episode that has
/// ended until it is reset. The registry makes every environment in one, with the
/// registration's reward threshold and success rule ([`TimeLimit::registered`]).
#[derive(Clone)]
pub struct TimeLimit<E> {
    inner: E,
    max_steps: Option<usize>,
    elapsed: usize,
    over: bool,
    reward_threshold: Option<f64>,
    success: SuccessRule,
}

impl<E: Env + Clone + 'static> TimeLimit<E> {
    /// An environment outside the registry: no reward threshold, the default success rule.
    pub fn new(inner: E, max_steps: Option<usize>) -> Self {
        Self {
            inner,
            max_steps,
            elapsed: 0,
            over: false,
            reward_threshold: None,
            success: SuccessRule::default(),
        }
    }

    /// With the facts of the environment's registration.
    pub fn registered(mut self, reward_threshold: Option<f64>, success: SuccessRule) -> Self {
        self.reward_threshold = reward_threshold;
        self.success = success;
        self
    }

    pub fn inner(&self) -> &E {
        &self.inner
    }

    pub fn elapsed(&self) -> usize {
        self.elapsed
    }
}

impl<E: Env + Clone + 'static> Env for TimeLimit<E> {
    fn id(&self) -> &str {
        self.inner.id()
    }

    fn reset(&mut self, seed: Option<u64>) -> Obs {
        self.elapsed = 0;
        self.over = false;
        self.inner.reset(seed)
    }

    fn step(&mut self, action: usize) -> Result<Step, EnvError> {
        if self.over {
            return Err(EnvError::EpisodeOver);
        }
        let mut step = self.inner.step(action)?;
        self.elapsed += 1;
        if self.max_steps.is_some_and(|max| self.elapsed >= max) {
            step.truncated = true;
        }
        self.over = step.done();
        Ok(step)
    }

    fn action_names(&self) -> &'static [&'static str] {
        self.inner.action_names()
    }

    fn observation_space(&self) -> ObservationSpace {
        self.inner.observation_space()
    }

    fn image_shape(&self) -> Option<(usize, usize, usize)> {
        self.inner.image_shape()
    }

    fn state(&self) -> Obs {
        self.inner.state()
    }

    fn set_state(&mut self, state: Obs) -> Result<(), EnvError> {
        self.inner.set_state(state)?;
        self.elapsed = 0;
        self.over = false;
        Ok(())
    }

    fn set_last_action(&mut self, action: Option<usize>) {
        self.inner.set_last_action(action);
    }

    fn rng(&self) -> Option<&crate::rl::seeding::Rng> {
        self.inner.rng()
    }

    fn set_rng(&mut self, rng: crate::rl::seeding::Rng) {
        self.inner.set_rng(rng);
    }

    fn parse_state(&self, text: &str) -> Result<Obs, EnvError> {
        self.inner.parse_state(text)
    }

    fn frame(&self) -> Frame {
        self.inner.frame()
    }

    fn ansi(&self) -> String {
        self.inner.ansi()
    }

    fn tabular(&self) -> Option<&TabularModel> {
        self.inner.tabular()
    }

    fn max_episode_steps(&self) -> Option<usize> {
        self.max_steps
    }

    fn reward_threshold(&self) -> Option<f64> {
        self.reward_threshold
    }

    fn is_success(&self, last: &Step) -> bool {
        self.success.is_met(last, self.inner.took_a_best_action())
    }

    fn took_a_best_action(&self) -> Option<bool> {
        self.inner.took_a_best_action()
    }

    fn episode_metric(&self, learned: &mut LearnedValues<'_>) -> Option<EpisodeMetric> {
        self.inner.episode_metric(learned)
    }
}

/// Removes ANSI colour codes (`\x1b[...m`), as the reference data's `plain` form does.
pub fn strip_ansi(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '\x1b' && chars.peek() == Some(&'[') {
            let rest: String = chars
                .clone()
                .skip(1)
                .take_while(|c| c.is_ascii_digit() || *c == ';')
                .collect();
            let after = chars.clone().nth(1 + rest.len());
            if after == Some('m') {
                for _ in 0..rest.len() + 2 {
                    chars.next();
                }
                continue;
            }
        }
        out.push(c);
    }
    out
}

/// How many actions the current state allows (they are `0..legal_now(env)`).
pub fn legal_now(env: &dyn Env) -> usize {
    match (env.legal_actions(), env.state()) {
        (Some(counts), Obs::Discrete(s)) if s < counts.len() => counts[s],
        _ => env.n_actions(),
    }
}

/// Checks an action against an environment's action count.
pub fn check_action(env: &dyn Env, action: usize) -> Result<(), EnvError> {
    if action < env.n_actions() {
        Ok(())
    } else {
        Err(EnvError::InvalidAction {
            env: env.id().to_string(),
            action,
            n: env.n_actions(),
            names: env
                .action_names()
                .iter()
                .enumerate()
                .map(|(i, n)| format!("{i} {n}"))
                .collect::<Vec<_>>()
                .join(", "),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strip_ansi_removes_colour_codes_only() {
        assert_eq!(strip_ansi("\x1b[35m\x1b[34;1mB\x1b[0m\x1b[0m|x"), "B|x");
        assert_eq!(strip_ansi("a\x1b[xb"), "a\x1b[xb");
    }
}
