//! The one "solved?" check and the checkpoint it keeps, for every driver of a
//! [`super::Session`] (`rltutor run`, scripts, the tutor).
//!
//! Every `every` env steps (at the end of an episode), the agent plays greedily on FRESH
//! check episodes: a quick look of [`QUICK_EPISODES`], and when that reaches the
//! environment's reward threshold, a full [`FULL_EPISODES`] (Gymnasium's "solved" measure
//! is a mean over 100 episodes). Each check uses seeds no earlier check used (the stream
//! advances), so a network cannot pass by being tried again and again on the same lucky
//! episodes. A full check passes when its mean clears the threshold by
//! [`STANDARD_ERRORS`] standard errors of that mean, and the stop needs [`PASSES_IN_ROW`]
//! passes in a row — the measurements behind both numbers are in BENCHMARKS.md ("Stopping
//! when solved").
//!
//! Why a margin: `rltutor run` grades the network it stops on with 100 more greedy
//! episodes, on seeds of their own. A network whose true mean is just above the threshold
//! passes a check about half the time and then fails that evaluation about half the time;
//! with a mean of exactly the threshold a check passes on luck alone. Two standard errors
//! cover the check's own noise (the true mean is above `mean − 2·SE` with ≈ 98 %
//! confidence) and two more the evaluation's, whose error is about the same size.
//!
//! Neural agents can reach the threshold and lose it again (catastrophic forgetting), so
//! the check also keeps a copy of the best greedy network it has seen: a run that spends
//! its whole budget is graded on that copy, not on whatever the last update left.

use super::evaluate::evaluate_from;
use super::metrics::EvalResult;
use crate::rl::agents::Agent;
use crate::rl::env::Env;
use crate::rl::params::{ParamError, ParamKind, ParamSpec, ParamValue};

/// Greedy episodes of the quick first look at each check.
pub const QUICK_EPISODES: usize = 10;
/// Greedy episodes of a full check (Gymnasium's solved measure averages 100).
pub const FULL_EPISODES: usize = 100;
/// Full checks in a row (each on fresh episodes, each of the network trained up to then)
/// that must pass (see [`passes`]) before training stops.
pub const PASSES_IN_ROW: u32 = 2;
/// Standard errors (of a full check's mean, `std/√FULL_EPISODES`) by which that mean must
/// clear the threshold for the check to pass: two for the check's noise, two for the
/// final evaluation's.
pub const STANDARD_ERRORS: f64 = 4.0;
/// Seeds one check may use: the quick look, then the full check.
const SEEDS_PER_CHECK: u64 = (QUICK_EPISODES + FULL_EPISODES) as u64;

/// What one check found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CheckResult {
    /// Which check this was (1-based); its seeds are its own.
    pub number: u64,
    /// The episode count and env steps when it ran.
    pub episode: usize,
    pub env_steps: u64,
    /// The quick look's mean return.
    pub quick_mean: f64,
    /// The full check's mean return, when the quick look reached the threshold.
    pub full_mean: Option<f64>,
    /// Whether the full check passed: its mean cleared the threshold by the margin.
    pub passed: bool,
}

impl CheckResult {
    /// The best estimate this check has of the network: the full mean when there is one.
    pub fn mean(&self) -> f64 {
        self.full_mean.unwrap_or(self.quick_mean)
    }

    /// Ranks checks for the checkpoint: a full check (100 episodes) beats any quick look
    /// (10), then the higher mean wins.
    fn beats(&self, other: &CheckResult) -> bool {
        (self.full_mean.is_some(), self.mean()) > (other.full_mean.is_some(), other.mean())
    }
}

/// The best greedy network found so far, with the check that found it.
#[derive(Clone)]
pub struct Checkpoint {
    pub agent: Box<dyn Agent>,
    pub check: CheckResult,
}

/// The state of the solved check in one session.
#[derive(Clone)]
pub struct SolvedCheck {
    /// Env steps between checks (the agent's own figure); `None`: no checks.
    every: Option<u64>,
    /// Stop learning once solved (on by default; `--no-early-stop` and the tutor's
    /// `stop_when_solved = false` turn it off — checks and the checkpoint go on).
    pub stop_when_solved: bool,
    last_check_step: u64,
    checks: u64,
    passes_in_row: u32,
    last: Option<CheckResult>,
    /// The check that completed the passes in a row.
    solved: Option<CheckResult>,
    best: Option<Checkpoint>,
}

impl SolvedCheck {
    pub fn new(every: Option<u64>) -> Self {
        Self {
            every,
            stop_when_solved: true,
            last_check_step: 0,
            checks: 0,
            passes_in_row: 0,
            last: None,
            solved: None,
            best: None,
        }
    }

    pub fn every(&self) -> Option<u64> {
        self.every
    }

    /// Whether a check is due now (an episode has just ended at `env_steps`).
    pub fn due(&self, env_steps: u64) -> bool {
        self.every
            .is_some_and(|every| env_steps - self.last_check_step >= every)
    }

    /// Runs check number `checks + 1` of `agent` on its fresh seeds and records it: the
    /// best network is copied when this one beats it.
    pub fn run(
        &mut self,
        env: &dyn Env,
        agent: &mut dyn Agent,
        seed: u64,
        threshold: f64,
        at: (usize, u64),
    ) -> CheckResult {
        let (episode, env_steps) = at;
        let first = self.checks * SEEDS_PER_CHECK;
        self.checks += 1;
        self.last_check_step = env_steps;
        let quick = check_episodes(env, agent, seed, first, QUICK_EPISODES);
        let full = (quick.mean_return >= threshold)
            .then(|| check_episodes(env, agent, seed, first + QUICK_EPISODES as u64, FULL_EPISODES));
        let full_mean = full.as_ref().map(|f| f.mean_return);
        let passed = full.as_ref().is_some_and(|f| passes(f, threshold));
        self.passes_in_row = if passed { self.passes_in_row + 1 } else { 0 };
        let result = CheckResult {
            number: self.checks,
            episode,
            env_steps,
            quick_mean: quick.mean_return,
            full_mean,
            passed,
        };
        if self.best.as_ref().is_none_or(|b| result.beats(&b.check)) {
            self.best = Some(Checkpoint {
                agent: agent.clone_agent(),
                check: result,
            });
        }
        if self.solved.is_none() && self.passes_in_row >= PASSES_IN_ROW {
            self.solved = Some(result);
        }
        self.last = Some(result);
        result
    }

    /// The check that found the agent solved ([`PASSES_IN_ROW`] passes in a row), if any.
    pub fn solved(&self) -> Option<&CheckResult> {
        self.solved.as_ref()
    }

    /// Learning should stop: solved, and stopping is on.
    pub fn stops(&self) -> bool {
        self.stop_when_solved && self.solved.is_some()
    }

    pub fn last(&self) -> Option<&CheckResult> {
        self.last.as_ref()
    }

    pub fn best(&self) -> Option<&Checkpoint> {
        self.best.as_ref()
    }

    pub fn checks_run(&self) -> u64 {
        self.checks
    }
}

/// Whether a full check passes: its mean less [`STANDARD_ERRORS`] standard errors of that
/// mean still reaches the threshold.
pub fn passes(check: &EvalResult, threshold: f64) -> bool {
    let n = check.episodes.max(1) as f64;
    check.mean_return - STANDARD_ERRORS * check.std_return / n.sqrt() >= threshold
}

/// `n` greedy episodes on the `check` seed stream, starting at its `first` seed.
pub fn check_episodes(env: &dyn Env, agent: &mut dyn Agent, seed: u64, first: u64, n: usize) -> EvalResult {
    evaluate_from(env, agent, seed, "check", first, n)
}

/// The session's one setting of its own, beside the agent's hyperparameters: whether
/// learning stops once the check finds the agent solved. It is listed with them (the
/// tutor's panel, `--set help`) wherever the session runs checks.
pub const STOP_WHEN_SOLVED: &str = "stop_when_solved";

pub fn stop_when_solved_spec() -> ParamSpec {
    ParamSpec {
        name: STOP_WHEN_SOLVED,
        doc: "stop learning once greedy checks on fresh episodes clear the env's threshold by 4 standard errors twice in a row, and keep the best network (false: train on)",
        kind: ParamKind::Bool,
        default: ParamValue::Bool(true),
        live: true,
    }
}

/// `name=value` settings.
pub type Settings = Vec<(String, String)>;

/// Splits the session's own setting from the agent's: `(agent settings, stop_when_solved)`,
/// the last `stop_when_solved` given winning. A bad value is an error naming it.
pub fn split_settings(settings: &[(String, String)]) -> Result<(Settings, Option<bool>), ParamError> {
    let mut stop = None;
    let mut rest = Vec::new();
    for (name, value) in settings {
        if name.trim().eq_ignore_ascii_case(STOP_WHEN_SOLVED) {
            stop = Some(stop_when_solved_spec().parse(value)? == ParamValue::Bool(true));
        } else {
            rest.push((name.clone(), value.clone()));
        }
    }
    Ok((rest, stop))
}
