//! The "update microscope": the backup the next sweep will do for one state, with every
//! term and the rule with its numbers substituted.

use super::{Method, Planner, greedy_action, q_values};
use crate::rl::tabular::TabularModel;

/// One outcome's share of a backup: `p·(r + γ·V(s'))`.
#[derive(Clone, Debug, PartialEq)]
pub struct BackupTerm {
    pub prob: f64,
    pub next: usize,
    pub reward: f64,
    pub terminated: bool,
    /// `V(s')`, or 0 when the transition terminates (no bootstrap).
    pub next_value: f64,
    /// `p·(r + γ·V(s'))`.
    pub contribution: f64,
}

/// The backup of one action: its terms and their sum `Q(s,a)`.
#[derive(Clone, Debug, PartialEq)]
pub struct ActionBackup {
    pub action: usize,
    pub terms: Vec<BackupTerm>,
    pub q: f64,
    /// How much this action counts in the new value: `π(a|s)` for evaluation; 1 for the
    /// (first) best action and 0 for the others in value iteration.
    pub weight: f64,
}

/// The backup of one state with every number in it, for the "update microscope".
#[derive(Clone, Debug, PartialEq)]
pub struct BackupExplanation {
    pub state: usize,
    /// The rule, e.g. `V(s) ← max_a Σ p·(r + γ·V(s'))`.
    pub formula: String,
    pub gamma: f64,
    /// `V(s)` now (what the next sweep reads).
    pub current_value: f64,
    /// What the next sweep will write to `V(s)`.
    pub new_value: f64,
    pub actions: Vec<ActionBackup>,
    /// The rule with the numbers substituted, one line per action then the result.
    pub substituted: Vec<String>,
}

impl Planner {
    /// The backup the next sweep will do for `state`, with every term.
    pub fn explain(&self, model: &TabularModel, state: usize) -> BackupExplanation {
        let zeros;
        let values: &[f64] = if self.values.len() == model.n_states() {
            &self.values
        } else {
            zeros = vec![0.0; model.n_states()];
            &zeros
        };
        let legal = model.legal(state);
        let q = q_values(model, state, self.gamma, values);
        let best = greedy_action(&q[..legal]);
        let actions: Vec<ActionBackup> = (0..legal)
            .map(|a| {
                let terms = model
                    .outcomes(state, a)
                    .iter()
                    .map(|t| {
                        let next_value = if t.terminated { 0.0 } else { values[t.next] };
                        BackupTerm {
                            prob: t.prob,
                            next: t.next,
                            reward: t.reward,
                            terminated: t.terminated,
                            next_value,
                            contribution: t.prob * (t.reward + self.gamma * next_value),
                        }
                    })
                    .collect();
                let weight = match self.method {
                    Method::ValueIteration => f64::from(u8::from(a == best)),
                    _ => self.policy.probability(state, a, legal),
                };
                ActionBackup {
                    action: a,
                    terms,
                    q: q[a],
                    weight,
                }
            })
            .collect();
        let formula = match self.method {
            Method::ValueIteration => "V(s) ← max_a Σ p·(r + γ·V(s'))",
            _ => "V(s) ← Σ_a π(a|s) · Σ p·(r + γ·V(s'))",
        };
        let g = self.gamma;
        let mut substituted: Vec<String> = actions
            .iter()
            .map(|ab| {
                let sum = ab
                    .terms
                    .iter()
                    .map(|t| {
                        let v = if t.terminated {
                            "0 (terminal)".to_string()
                        } else {
                            format!("{:.4}", t.next_value)
                        };
                        format!("{:.4}·({} + {g}·{v})", t.prob, t.reward)
                    })
                    .collect::<Vec<_>>()
                    .join(" + ");
                format!("Q(s{state},a{}) = {sum} = {:.4}", ab.action, ab.q)
            })
            .collect();
        let new_value = self.backup_state(model, state, values);
        substituted.push(match self.method {
            Method::ValueIteration => format!("V(s{state}) ← max = {new_value:.4} (action {best})"),
            _ => format!("V(s{state}) ← Σ_a π(a|s)·Q(s,a) = {new_value:.4}"),
        });
        BackupExplanation {
            state,
            formula: formula.to_string(),
            gamma: g,
            current_value: values[state],
            new_value,
            actions,
            substituted,
        }
    }
}
