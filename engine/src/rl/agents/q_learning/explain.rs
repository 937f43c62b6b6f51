//! The update microscope's numbers for Q-learning and SARSA.

use super::{Rule, TabularQ};
use crate::rl::agents::common::rule_number;
use crate::rl::agents::{Explanation, Term};

impl TabularQ {
    /// The last update with its numbers: what [`crate::rl::agents::Agent::explain_last_update`] shows.
    pub(super) fn explanation(&self) -> Option<Explanation> {
        let u = self.last?;
        let target = u.reward + u.gamma * u.next_value;
        let (formula, next_symbol, next_meaning) = formula(self.rule, u.table);
        let term = Term::new;
        let mut terms = vec![
            term("s", "the state", u.state as f64),
            term("a", "the action taken", u.action as f64),
            term("Q(s,a)", "the old estimate", u.old_q),
            term("α", "the learning rate", u.alpha),
            term("r", "the reward", u.reward),
            term("γ", "the discount", u.gamma),
            term("s'", "the next state", u.next_state as f64),
        ];
        match (self.rule, u.next_action) {
            (Rule::Sarsa, Some(a)) => terms.push(term("a'", "the next action (ε-greedy)", a as f64)),
            (Rule::DoubleQ, Some(a)) => {
                terms.push(term("a*", "the updated table's best next action", a as f64))
            }
            _ => {}
        }
        terms.push(term(next_symbol, next_meaning, u.next_value));
        terms.push(term("r + γ·…", "the target", target));
        terms.push(term("δ", "the TD error: target − Q(s,a)", target - u.old_q));
        terms.push(term("Q(s,a)'", "the new estimate", u.new_q));
        let mut cells_read = vec![(u.state, u.action)];
        if !u.terminated {
            match self.rule {
                Rule::QLearning | Rule::ExpectedSarsa | Rule::DoubleQ => {
                    cells_read.extend((0..self.n_actions).map(|a| (u.next_state, a)))
                }
                Rule::Sarsa => cells_read.extend(u.next_action.map(|a| (u.next_state, a))),
            }
        }
        let mut notes = Vec::new();
        if let Some(t) = u.table {
            notes.push(format!(
                "a coin picked table Q{t} to update; the table shown is (Q1 + Q2)/2"
            ));
        }
        if u.terminated {
            notes.push("terminal: no bootstrap, the target is r alone".to_string());
        } else if u.truncated {
            notes.push(
                "truncated by the time limit: s' is not terminal, so the target still bootstraps".to_string(),
            );
        }
        let fmt = rule_number;
        let substituted = format!(
            "{} ← {} + {}·[{} + {}·{} − {}]",
            fmt(u.new_q),
            fmt(u.old_q),
            fmt(u.alpha),
            fmt(u.reward),
            fmt(u.gamma),
            fmt(u.next_value),
            fmt(u.old_q)
        );
        Some(Explanation {
            formula: formula.to_string(),
            terms,
            substituted,
            cells_read,
            cell_written: Some((u.state, u.action)),
            notes,
        })
    }
}

/// The rule's update, the symbol of the next state's value it bootstraps from, and what that
/// value is. Double Q-learning's formula names the table the coin picked (`table`).
fn formula(rule: Rule, table: Option<u8>) -> (&'static str, &'static str, &'static str) {
    match rule {
        Rule::QLearning => (
            "Q(s,a) ← Q(s,a) + α·[r + γ·max_a' Q(s',a') − Q(s,a)]",
            "max_a' Q(s',a')",
            "the best value in the next state",
        ),
        Rule::Sarsa => (
            "Q(s,a) ← Q(s,a) + α·[r + γ·Q(s',a') − Q(s,a)]",
            "Q(s',a')",
            "the value of the next action the agent will take",
        ),
        Rule::ExpectedSarsa => (
            "Q(s,a) ← Q(s,a) + α·[r + γ·Σ_a' π(a'|s')·Q(s',a') − Q(s,a)]",
            "Σ π·Q(s',·)",
            "the next state's value under the ε-greedy policy",
        ),
        Rule::DoubleQ if table == Some(2) => (
            "Q2(s,a) ← Q2(s,a) + α·[r + γ·Q1(s', argmax_a' Q2(s',a')) − Q2(s,a)]",
            "Q1(s',a*)",
            "the other table's value of this table's best next action a*",
        ),
        Rule::DoubleQ => (
            "Q1(s,a) ← Q1(s,a) + α·[r + γ·Q2(s', argmax_a' Q1(s',a')) − Q1(s,a)]",
            "Q2(s',a*)",
            "the other table's value of this table's best next action a*",
        ),
    }
}
