//! The transition table of a finite MDP: `P[s][a] = [(prob, next, reward, terminated)]`,
//! exactly as Gymnasium's toy-text environments store it. Tabular environments build it
//! once and sample their steps from it, so planning and learning see the same dynamics.

use serde::{Deserialize, Serialize};

/// One possible outcome of taking an action in a state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Transition {
    pub prob: f64,
    pub next: usize,
    pub reward: f64,
    pub terminated: bool,
}

impl Transition {
    /// In Gymnasium's order: `(prob, next, reward, terminated)`.
    pub const fn new(prob: f64, next: usize, reward: f64, terminated: bool) -> Self {
        Self {
            prob,
            next,
            reward,
            terminated,
        }
    }
}

/// `P[s][a]` stored flat, in Gymnasium's entry order (duplicates kept).
#[derive(Clone, Debug, PartialEq)]
pub struct TabularModel {
    n_states: usize,
    n_actions: usize,
    /// `offsets[s * n_actions + a] .. offsets[s * n_actions + a + 1]` index `transitions`.
    offsets: Vec<usize>,
    transitions: Vec<Transition>,
    /// The start distribution: `(state, probability)` for every state with nonzero mass.
    initial: Vec<(usize, f64)>,
    /// How many actions each state allows, when the states differ ([`TabularModel::with_legal`]);
    /// `None`: every action in every state.
    legal: Option<Vec<usize>>,
}

impl TabularModel {
    /// Builds a model from nested lists, `p[s][a]` being the outcomes of `a` in `s`.
    pub fn new(p: Vec<Vec<Vec<Transition>>>, initial: Vec<(usize, f64)>) -> Self {
        let n_states = p.len();
        let n_actions = p.first().map_or(0, |row| row.len());
        let mut offsets = Vec::with_capacity(n_states * n_actions + 1);
        let mut transitions = Vec::new();
        offsets.push(0);
        for row in p {
            assert_eq!(row.len(), n_actions, "every state needs the same actions");
            for outcomes in row {
                transitions.extend(outcomes);
                offsets.push(transitions.len());
            }
        }
        Self {
            n_states,
            n_actions,
            offsets,
            transitions,
            initial,
            legal: None,
        }
    }

    /// The same model where state `s` allows only the actions `0..legal[s]` (Sutton &
    /// Barto's Example 6.7: two actions in A, many in B). The illegal `(s, a)` have no
    /// outcomes, and the planner's max and expectations skip them. A prefix of the actions
    /// is all the course's MDPs need, and it keeps every legal row a slice of the table.
    pub fn with_legal(mut self, legal: Vec<usize>) -> Self {
        assert_eq!(legal.len(), self.n_states, "one action count per state");
        assert!(
            legal.iter().all(|&k| (1..=self.n_actions).contains(&k)),
            "every state allows 1..=n_actions actions"
        );
        for (s, &k) in legal.iter().enumerate() {
            assert!(
                (k..self.n_actions).all(|a| self.outcomes(s, a).is_empty()),
                "an illegal action has no outcomes"
            );
        }
        self.legal = Some(legal);
        self
    }

    /// How many actions `state` allows: they are `0..legal(state)`.
    #[inline]
    pub fn legal(&self, state: usize) -> usize {
        self.legal.as_ref().map_or(self.n_actions, |k| k[state])
    }

    /// The action count of every state, when the states differ (`None`: all actions
    /// everywhere).
    pub fn legal_counts(&self) -> Option<&[usize]> {
        self.legal.as_deref()
    }

    pub fn n_states(&self) -> usize {
        self.n_states
    }

    pub fn n_actions(&self) -> usize {
        self.n_actions
    }

    /// The outcomes of taking `action` in `state`, in table order.
    #[inline]
    pub fn outcomes(&self, state: usize, action: usize) -> &[Transition] {
        let i = state * self.n_actions + action;
        &self.transitions[self.offsets[i]..self.offsets[i + 1]]
    }

    pub fn initial_distribution(&self) -> &[(usize, f64)] {
        &self.initial
    }

    /// Picks an outcome as Gymnasium's `categorical_sample` does: the first entry whose
    /// cumulative probability exceeds `u`, a uniform draw from [0, 1).
    pub fn sample(&self, state: usize, action: usize, u: f64) -> &Transition {
        let outcomes = self.outcomes(state, action);
        let mut cumulative = 0.0;
        for t in outcomes {
            cumulative += t.prob;
            if cumulative > u {
                return t;
            }
        }
        outcomes.last().expect("every (state, action) has an outcome")
    }

    /// Picks a start state from the initial distribution, the same way.
    pub fn sample_initial(&self, u: f64) -> usize {
        let mut cumulative = 0.0;
        for &(state, p) in &self.initial {
            cumulative += p;
            if cumulative > u {
                return state;
            }
        }
        self.initial.last().expect("a start state").0
    }

    /// The expected immediate reward and next-state values, the core of every Bellman
    /// backup: `Σ p · (r + γ · (terminated ? 0 : V(s')))`.
    pub fn backup(&self, state: usize, action: usize, gamma: f64, values: &[f64]) -> f64 {
        self.outcomes(state, action)
            .iter()
            .map(|t| {
                let future = if t.terminated { 0.0 } else { values[t.next] };
                t.prob * (t.reward + gamma * future)
            })
            .sum()
    }

    /// The expected immediate reward of `action` in `state`: `Σ p · r`.
    pub fn expected_reward(&self, state: usize, action: usize) -> f64 {
        self.outcomes(state, action)
            .iter()
            .map(|t| t.prob * t.reward)
            .sum()
    }

    /// The table as Gymnasium's nested lists, as JSON: `[[[[prob, next, reward, terminated], ...]]]`.
    /// Rewards that are whole numbers are written as integers, as Gymnasium stores them.
    pub fn to_json(&self) -> serde_json::Value {
        let states: Vec<serde_json::Value> = (0..self.n_states)
            .map(|s| {
                let actions: Vec<serde_json::Value> = (0..self.n_actions)
                    .map(|a| {
                        let entries: Vec<serde_json::Value> = self
                            .outcomes(s, a)
                            .iter()
                            .map(|t| {
                                let reward = if t.reward.fract() == 0.0 && t.reward.abs() < 1e15 {
                                    serde_json::json!(t.reward as i64)
                                } else {
                                    serde_json::json!(t.reward)
                                };
                                serde_json::json!([t.prob, t.next, reward, t.terminated])
                            })
                            .collect();
                        serde_json::Value::Array(entries)
                    })
                    .collect();
                serde_json::Value::Array(actions)
            })
            .collect();
        serde_json::json!({
            "n_states": self.n_states,
            "n_actions": self.n_actions,
            "P": states,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coin() -> TabularModel {
        let t = Transition::new;
        TabularModel::new(
            vec![
                vec![vec![t(0.5, 0, 0.0, false), t(0.5, 1, 1.0, true)]],
                vec![vec![t(1.0, 1, 0.0, true)]],
            ],
            vec![(0, 1.0)],
        )
    }

    #[test]
    fn samples_by_cumulative_probability() {
        let m = coin();
        assert_eq!(m.sample(0, 0, 0.0).next, 0);
        assert_eq!(m.sample(0, 0, 0.49).next, 0);
        assert_eq!(m.sample(0, 0, 0.5).next, 1);
        assert_eq!(m.sample(0, 0, 0.999).next, 1);
    }

    #[test]
    fn backup_does_not_bootstrap_through_terminated() {
        let m = coin();
        // 0.5 * (0 + 1 * V(0)) + 0.5 * 1 with V(0) = 2, V(1) ignored.
        assert_eq!(m.backup(0, 0, 1.0, &[2.0, 100.0]), 1.5);
    }
}
