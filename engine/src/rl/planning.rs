//! Dynamic programming on a [`TabularModel`]: iterative policy evaluation, policy
//! iteration and value iteration, one sweep per call so that a screen can show sweep k.
//!
//! Conventions shared by all three methods (they match `planning_optimal.json`):
//! - Sweeps are synchronous (Jacobi): sweep k reads only `V_{k-1}` and writes `V_k`;
//!   `V_0 = 0`.
//! - A backup never bootstraps through a transition flagged `terminated`
//!   ([`TabularModel::backup`]): Taxi's "delivered" states are not absorbing in its table.
//! - `delta_k = max_s |V_k(s) − V_{k-1}(s)|`; the planner is done at the first sweep with
//!   `delta_k < theta`.
//! - The greedy policy takes, in each state, the smallest action whose
//!   `Q(s,a) = Σ p·(r + γ·V(s'))` is within [`TIE_TOLERANCE`] (1e-9) of the best. Exact
//!   ties would be broken by floating-point noise otherwise: two actions that lead to the
//!   same places in a different order sum the same terms in a different order.
//!
//! What one sweep is:
//! - **policy evaluation**: `V_k(s) = Σ_a π(a|s)·Q_{k-1}(s,a)` for the given policy.
//! - **value iteration**: `V_k(s) = max_a Q_{k-1}(s,a)`.
//! - **policy iteration**: one evaluation sweep of the current policy. When that sweep's
//!   delta is below theta, the same call also improves the policy (greedy on the values
//!   just computed, keeping a state's action when it is still among the best) and reports
//!   `improved`; if no state changed its action the policy is stable and the planner is
//!   done. Evaluation of the improved policy continues from the current values (they are
//!   not reset to 0). The sweep count is the number of evaluation sweeps; improvements are
//!   not counted separately. The first policy is the given one (uniform by default: the
//!   equiprobable policy of Sutton & Barto's Example 4.1, which ends every episode of the
//!   course's worlds, so its evaluation converges even at γ = 1).

mod explain;

pub use explain::{ActionBackup, BackupExplanation, BackupTerm};

use crate::rl::tabular::TabularModel;
use std::fmt;

/// The most sweeps a planner runs before it stops as not converged (`rltutor solve`, the
/// tutor's planner pages and a script's `sweep N`): more than any of the course's problems
/// needs at γ < 1 (FrozenLake 8x8 at γ = 0.99 takes 662).
pub const MAX_SWEEPS: usize = 1_000_000;

/// Q values closer than this to the best count as ties for the greedy policy.
pub const TIE_TOLERANCE: f64 = 1e-9;

/// Values beyond this (or not finite) mean the evaluation diverges (γ = 1 with a policy
/// that never ends an episode).
const DIVERGENCE_LIMIT: f64 = 1e15;

/// The dynamic-programming method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    PolicyEvaluation,
    PolicyIteration,
    ValueIteration,
}

impl Method {
    /// The names the command line accepts.
    pub const NAMES: &'static [&'static str] = &["value-iteration", "policy-iteration", "policy-evaluation"];

    pub fn parse(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().replace('_', "-").as_str() {
            "value-iteration" | "vi" => Some(Self::ValueIteration),
            "policy-iteration" | "pi" => Some(Self::PolicyIteration),
            "policy-evaluation" | "pe" => Some(Self::PolicyEvaluation),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::ValueIteration => "value-iteration",
            Self::PolicyIteration => "policy-iteration",
            Self::PolicyEvaluation => "policy-evaluation",
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A policy given as action probabilities per state.
#[derive(Clone, Debug, PartialEq)]
pub enum Policy {
    /// Every action with probability `1 / n_actions`.
    Uniform,
    /// One action per state.
    Deterministic(Vec<usize>),
    /// `probs[s][a] = π(a|s)`.
    Stochastic(Vec<Vec<f64>>),
}

impl Policy {
    /// The built-in policies the command line names.
    pub const NAMES: &'static [&'static str] = &["uniform"];

    pub fn parse(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "uniform" | "random" => Some(Self::Uniform),
            _ => None,
        }
    }

    /// `π(a|s)`, where `state` allows the actions `0..legal`.
    pub fn probability(&self, state: usize, action: usize, legal: usize) -> f64 {
        match self {
            Policy::Uniform => 1.0 / legal as f64,
            Policy::Deterministic(actions) => f64::from(u8::from(actions[state] == action)),
            Policy::Stochastic(probs) => probs[state][action],
        }
    }

    /// Checks that the policy fits the model: one entry per state, actions in range,
    /// probabilities that sum to 1.
    pub fn check(&self, model: &TabularModel) -> Result<(), String> {
        let (n_states, n_actions) = (model.n_states(), model.n_actions());
        match self {
            Policy::Uniform => Ok(()),
            Policy::Deterministic(actions) => {
                if actions.len() != n_states {
                    return Err(format!(
                        "the policy has {} states, the model {n_states}",
                        actions.len()
                    ));
                }
                match actions.iter().position(|&a| a >= n_actions) {
                    Some(s) => Err(format!(
                        "the policy's action {} in state {s} is not in 0..{n_actions}",
                        actions[s]
                    )),
                    None => Ok(()),
                }
            }
            Policy::Stochastic(probs) => {
                if probs.len() != n_states {
                    return Err(format!(
                        "the policy has {} states, the model {n_states}",
                        probs.len()
                    ));
                }
                for (s, row) in probs.iter().enumerate() {
                    let sum: f64 = row.iter().sum();
                    if row.len() != n_actions
                        || row.iter().any(|p| !(0.0..=1.0).contains(p))
                        || (sum - 1.0).abs() > 1e-9
                    {
                        return Err(format!(
                            "the policy's probabilities in state {s} must be {n_actions} numbers in [0, 1] summing to 1"
                        ));
                    }
                }
                Ok(())
            }
        }
    }
}

/// `Q(s,a) = Σ p·(r + γ·V(s'))` for every action of `state` (0 for an action the state
/// does not allow: it has no outcomes; only `..model.legal(state)` count).
pub fn q_values(model: &TabularModel, state: usize, gamma: f64, values: &[f64]) -> Vec<f64> {
    (0..model.n_actions())
        .map(|a| model.backup(state, a, gamma, values))
        .collect()
}

/// The smallest action whose value is within [`TIE_TOLERANCE`] of the best.
pub fn greedy_action(q: &[f64]) -> usize {
    let best = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    q.iter().position(|&x| x >= best - TIE_TOLERANCE).unwrap_or(0)
}

/// The greedy policy of `values`, ties to the smallest action.
pub fn greedy_policy(model: &TabularModel, gamma: f64, values: &[f64]) -> Vec<usize> {
    let mut q = Vec::with_capacity(model.n_actions());
    (0..model.n_states())
        .map(|s| {
            q.clear();
            q.extend((0..model.legal(s)).map(|a| model.backup(s, a, gamma, values)));
            greedy_action(&q)
        })
        .collect()
}

/// What one sweep did.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepReport {
    /// Sweeps done so far, this one included (1-based).
    pub sweep: usize,
    /// `max_s |V_k(s) − V_{k-1}(s)|`.
    pub delta: f64,
    /// `V_k`.
    pub values: Vec<f64>,
    /// The greedy policy of `V_k` (policy iteration: its current policy once it is
    /// deterministic, i.e. after the first improvement).
    pub policy: Vec<usize>,
    /// States whose action in `policy` differs from the previous sweep's (the first
    /// sweep compares with the greedy policy of `V_0 = 0`).
    pub changed: Vec<usize>,
    /// Policy iteration: this sweep ended with an improvement step that changed the policy.
    pub improved: bool,
    /// The planner has converged (policy iteration: the policy is stable).
    pub done: bool,
}

/// Why planning stopped without converging.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanError {
    #[error(
        "did not converge within {sweeps} sweeps (the last change was {delta:e}); with γ = 1 the policy may never end an episode — try γ < 1 or a larger theta"
    )]
    NotConverged { sweeps: usize, delta: f64 },
    #[error(
        "the values diverge (|V| reached {magnitude:e} after {sweeps} sweeps): with γ = 1 this policy never ends some episodes — try γ < 1"
    )]
    Diverged { sweeps: usize, magnitude: f64 },
}

/// Drives one of the three methods sweep by sweep.
#[derive(Clone, Debug)]
pub struct Planner {
    method: Method,
    gamma: f64,
    theta: f64,
    /// Policy evaluation: the policy evaluated. Policy iteration: the current policy.
    policy: Policy,
    values: Vec<f64>,
    shown_policy: Option<Vec<usize>>,
    sweeps: usize,
    last_delta: f64,
    /// `max_s |V_k(s)|` of the last sweep (infinite when a value is NaN).
    magnitude: f64,
    /// A buffer for the next values, so that sweeps do not allocate.
    scratch: Vec<f64>,
    done: bool,
}

impl Planner {
    /// `policy` is the policy evaluated (policy evaluation) or the first policy (policy
    /// iteration); value iteration ignores it. Check it with [`Policy::check`] first.
    pub fn new(method: Method, gamma: f64, theta: f64, policy: Policy) -> Self {
        Self {
            method,
            gamma,
            theta,
            policy,
            values: Vec::new(),
            shown_policy: None,
            sweeps: 0,
            last_delta: f64::INFINITY,
            magnitude: 0.0,
            scratch: Vec::new(),
            done: false,
        }
    }

    pub fn method(&self) -> Method {
        self.method
    }

    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    pub fn theta(&self) -> f64 {
        self.theta
    }

    pub fn sweeps(&self) -> usize {
        self.sweeps
    }

    pub fn done(&self) -> bool {
        self.done
    }

    /// The current values (`V_0 = 0` before the first sweep; empty until then).
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The policy being evaluated or improved.
    pub fn policy(&self) -> &Policy {
        &self.policy
    }

    fn start(&mut self, model: &TabularModel) {
        if self.values.len() != model.n_states() {
            self.values = vec![0.0; model.n_states()];
            self.shown_policy = Some(self.policy_to_show(model, &self.values));
        }
    }

    /// The new value of one state: the expectation under the policy or the best action.
    fn backup_state(&self, model: &TabularModel, state: usize, values: &[f64]) -> f64 {
        let legal = model.legal(state);
        match self.method {
            Method::ValueIteration => (0..legal)
                .map(|a| model.backup(state, a, self.gamma, values))
                .fold(f64::NEG_INFINITY, f64::max),
            Method::PolicyEvaluation | Method::PolicyIteration => (0..legal)
                .map(|a| (a, self.policy.probability(state, a, legal)))
                .filter(|&(_, p)| p > 0.0)
                .map(|(a, p)| p * model.backup(state, a, self.gamma, values))
                .sum(),
        }
    }

    fn policy_to_show(&self, model: &TabularModel, values: &[f64]) -> Vec<usize> {
        match (&self.method, &self.policy) {
            (Method::PolicyIteration, Policy::Deterministic(actions)) => actions.clone(),
            _ => greedy_policy(model, self.gamma, values),
        }
    }

    /// Policy improvement: greedy on the current values, keeping a state's action while
    /// it is still among the best (so that ties cannot make the policy cycle). Returns
    /// the states whose action changed.
    fn improve(&mut self, model: &TabularModel) -> Vec<usize> {
        let previous = match &self.policy {
            Policy::Deterministic(actions) => Some(actions.clone()),
            _ => None,
        };
        let mut changed = Vec::new();
        let improved: Vec<usize> = (0..model.n_states())
            .map(|s| {
                let q = q_values(model, s, self.gamma, &self.values);
                let best = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let action = match &previous {
                    Some(actions) if q[actions[s]] >= best - TIE_TOLERANCE => actions[s],
                    _ => greedy_action(&q),
                };
                if previous.as_ref().is_none_or(|p| p[s] != action) {
                    changed.push(s);
                }
                action
            })
            .collect();
        self.policy = Policy::Deterministic(improved);
        changed
    }

    /// The values of one sweep (and, for policy iteration, the improvement), without the
    /// report. Returns whether the policy was improved.
    fn advance(&mut self, model: &TabularModel) -> bool {
        let mut next = std::mem::take(&mut self.scratch);
        next.clear();
        next.extend((0..model.n_states()).map(|s| self.backup_state(model, s, &self.values)));
        let (mut delta, mut magnitude) = (0.0f64, 0.0f64);
        for (old, new) in self.values.iter().zip(&next) {
            delta = delta.max((new - old).abs());
            magnitude = magnitude.max(new.abs());
        }
        // Keep V_{k-1} in the scratch buffer: `run` shows its greedy policy.
        self.scratch = std::mem::replace(&mut self.values, next);
        self.sweeps += 1;
        self.last_delta = delta;
        self.magnitude = if magnitude.is_nan() {
            f64::INFINITY
        } else {
            magnitude
        };
        let converged = delta < self.theta;
        match self.method {
            Method::ValueIteration | Method::PolicyEvaluation => {
                self.done = converged;
                false
            }
            Method::PolicyIteration if converged => {
                let was_deterministic = matches!(self.policy, Policy::Deterministic(_));
                let improved = !self.improve(model).is_empty();
                self.done = was_deterministic && !improved;
                improved
            }
            Method::PolicyIteration => false,
        }
    }

    /// One sweep (see the module's documentation for what a sweep is per method).
    /// Sweeping a planner that is done repeats its last report without changing anything.
    pub fn sweep(&mut self, model: &TabularModel) -> SweepReport {
        self.start(model);
        if self.done {
            let policy = self.policy_to_show(model, &self.values);
            return self.report(policy, Vec::new(), false);
        }
        let improved = self.advance(model);
        self.report_now(model, improved)
    }

    fn report_now(&mut self, model: &TabularModel, improved: bool) -> SweepReport {
        let policy = self.policy_to_show(model, &self.values);
        let previous = self.shown_policy.replace(policy.clone()).unwrap_or_default();
        let changed = (0..policy.len())
            .filter(|&s| previous.get(s) != Some(&policy[s]))
            .collect();
        self.report(policy, changed, improved)
    }

    fn report(&self, policy: Vec<usize>, changed: Vec<usize>, improved: bool) -> SweepReport {
        SweepReport {
            sweep: self.sweeps,
            delta: self.last_delta,
            values: self.values.clone(),
            policy,
            changed,
            improved,
            done: self.done,
        }
    }

    /// Sweeps until done, at most `max_sweeps` sweeps in all. Faster than calling
    /// [`Planner::sweep`] in a loop: only the final report is built (its `changed` compares
    /// with the policy shown before the final sweep).
    pub fn run(&mut self, model: &TabularModel, max_sweeps: usize) -> Result<SweepReport, PlanError> {
        self.start(model);
        if self.done {
            return Ok(self.sweep(model));
        }
        let mut improved = false;
        while !self.done {
            if self.magnitude > DIVERGENCE_LIMIT {
                return Err(PlanError::Diverged {
                    sweeps: self.sweeps,
                    magnitude: self.magnitude,
                });
            }
            if self.sweeps >= max_sweeps {
                return Err(PlanError::NotConverged {
                    sweeps: self.sweeps,
                    delta: self.last_delta,
                });
            }
            improved = self.advance(model);
        }
        if self.method != Method::PolicyIteration {
            self.shown_policy = Some(greedy_policy(model, self.gamma, &self.scratch));
        }
        Ok(self.report_now(model, improved))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::tabular::Transition;

    fn t(prob: f64, next: usize, reward: f64, terminated: bool) -> Transition {
        Transition::new(prob, next, reward, terminated)
    }

    /// A corridor 0 - 1 - 2 where stepping right from 2 ends with +1; left stays/moves back.
    /// Actions: 0 left, 1 right. State 3 is the absorbing end.
    fn corridor() -> TabularModel {
        TabularModel::new(
            vec![
                vec![vec![t(1.0, 0, 0.0, false)], vec![t(1.0, 1, 0.0, false)]],
                vec![vec![t(1.0, 0, 0.0, false)], vec![t(1.0, 2, 0.0, false)]],
                vec![vec![t(1.0, 1, 0.0, false)], vec![t(1.0, 3, 1.0, true)]],
                vec![vec![t(1.0, 3, 0.0, true)], vec![t(1.0, 3, 0.0, true)]],
            ],
            vec![(0, 1.0)],
        )
    }

    #[test]
    fn value_iteration_on_a_corridor() {
        let model = corridor();
        let mut planner = Planner::new(Method::ValueIteration, 0.9, 1e-12, Policy::Uniform);
        let first = planner.sweep(&model);
        assert_eq!(first.values, vec![0.0, 0.0, 1.0, 0.0]);
        assert_eq!(first.delta, 1.0);
        // Greedy of V_0 = 0 is all-left except state 2; after sweep 1, state 1 goes right.
        assert_eq!(first.policy, vec![0, 1, 1, 0]);
        assert_eq!(first.changed, vec![1]);
        let last = planner.run(&model, 100).unwrap();
        assert!(planner.done());
        assert_eq!(last.sweep, 4);
        let expected = [0.81, 0.9, 1.0, 0.0];
        for (v, e) in last.values.iter().zip(expected) {
            assert!((v - e).abs() < 1e-12);
        }
        assert_eq!(last.policy, vec![1, 1, 1, 0]);
    }

    #[test]
    fn policy_iteration_agrees_with_value_iteration() {
        let model = corridor();
        let mut vi = Planner::new(Method::ValueIteration, 0.9, 1e-12, Policy::Uniform);
        let mut pi = Planner::new(Method::PolicyIteration, 0.9, 1e-12, Policy::Uniform);
        let a = vi.run(&model, 1000).unwrap();
        let b = pi.run(&model, 1000).unwrap();
        assert_eq!(a.policy, b.policy);
        for (x, y) in a.values.iter().zip(&b.values) {
            assert!((x - y).abs() < 1e-9);
        }
        assert!(matches!(pi.policy(), Policy::Deterministic(_)));
    }

    #[test]
    fn policy_iteration_improves_when_evaluation_converges() {
        let model = corridor();
        let mut pi = Planner::new(Method::PolicyIteration, 0.5, 1e-6, Policy::Uniform);
        let reports: Vec<SweepReport> =
            std::iter::from_fn(|| (!pi.done()).then(|| pi.sweep(&model))).collect();
        let improvements: Vec<usize> = reports.iter().filter(|r| r.improved).map(|r| r.sweep).collect();
        // The uniform policy is improved once to the optimum; evaluating that one converges
        // and the next improvement changes nothing.
        assert_eq!(improvements.len(), 1);
        let last = reports.last().unwrap();
        assert!(last.done && !last.improved && last.delta < 1e-6);
        assert_eq!(last.sweep, reports.len());
        assert_eq!(pi.policy(), &Policy::Deterministic(vec![1, 1, 1, 0]));
        // Every sweep before an improvement is an ordinary evaluation sweep.
        assert!(reports[..improvements[0] - 1].iter().all(|r| r.delta >= 1e-6));
    }

    #[test]
    fn evaluation_of_a_policy_that_never_ends_diverges_at_gamma_one() {
        // Always left, −1 per step: never reaches the end.
        let model = TabularModel::new(
            vec![
                vec![vec![t(1.0, 0, -1.0, false)], vec![t(1.0, 1, 0.0, true)]],
                vec![vec![t(1.0, 1, 0.0, true)], vec![t(1.0, 1, 0.0, true)]],
            ],
            vec![(0, 1.0)],
        );
        let mut planner = Planner::new(
            Method::PolicyEvaluation,
            1.0,
            1e-10,
            Policy::Deterministic(vec![0, 0]),
        );
        assert!(matches!(
            planner.run(&model, 100),
            Err(PlanError::NotConverged { sweeps: 100, .. })
        ));
    }

    #[test]
    fn explains_a_backup_term_by_term() {
        let model = TabularModel::new(
            vec![
                vec![
                    vec![t(0.5, 0, 1.0, false), t(0.5, 1, 2.0, true)],
                    vec![t(1.0, 1, 5.0, true)],
                ],
                vec![vec![t(1.0, 1, 0.0, true)], vec![t(1.0, 1, 0.0, true)]],
            ],
            vec![(0, 1.0)],
        );
        let mut planner = Planner::new(Method::ValueIteration, 0.5, 1e-12, Policy::Uniform);
        planner.sweep(&model); // V = [5, 0]
        let e = planner.explain(&model, 0);
        assert_eq!(e.current_value, 5.0);
        // Q(0,0) = 0.5·(1 + 0.5·5) + 0.5·(2 + 0) = 2.75; Q(0,1) = 5.
        assert_eq!(e.actions[0].q, 2.75);
        assert_eq!(e.actions[0].terms[0].contribution, 1.75);
        assert_eq!(e.actions[0].terms[1].next_value, 0.0);
        assert!(e.actions[0].terms[1].terminated);
        assert_eq!(e.actions[1].weight, 1.0);
        assert_eq!(e.new_value, 5.0);
        assert_eq!(e.substituted.len(), 3);
    }

    #[test]
    fn ties_go_to_the_smallest_action_within_tolerance() {
        assert_eq!(greedy_action(&[1.0, 1.0 + 1e-12, 0.5]), 0);
        assert_eq!(greedy_action(&[1.0, 1.0 + 1e-6, 0.5]), 1);
    }

    #[test]
    fn policies_are_checked_against_the_model() {
        let model = corridor();
        assert!(Policy::Uniform.check(&model).is_ok());
        assert!(Policy::Deterministic(vec![0, 1]).check(&model).is_err());
        assert!(Policy::Deterministic(vec![0, 1, 2, 0]).check(&model).is_err());
        assert!(Policy::Stochastic(vec![vec![0.5, 0.6]; 4]).check(&model).is_err());
        assert!(Policy::Stochastic(vec![vec![0.5, 0.5]; 4]).check(&model).is_ok());
    }
}
