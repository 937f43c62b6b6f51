//! A `predict` challenge's [`Question`]: built from the very update the agent (or the
//! planner's next sweep) makes, with the number to predict (the challenge itself is in
//! `predict_challenge`).

use crate::lesson::PLANNER_TERM;
use crate::lesson::passes::Asked;
use crate::plain::format_number;
use crate::rl::agents::Explanation;
use crate::rl::planning::BackupExplanation;

/// One prediction: what the student is shown, the number to predict, and the worked
/// computation revealed after the answer.
#[derive(Clone, Debug, PartialEq)]
pub struct Question {
    pub formula: String,
    /// What is known before the update: `symbol = value  (meaning)` lines.
    pub givens: Vec<String>,
    /// The symbol to predict.
    pub symbol: String,
    /// The real update's number.
    pub value: f64,
    /// The rule with the numbers substituted, shown once answered.
    pub worked: Vec<String>,
    /// The student's number, once typed, and whether it was within the tolerance.
    pub typed: Option<(f64, bool)>,
    /// The run or planner it was asked about, for the pass's record.
    pub asked: Option<Asked>,
}

impl Question {
    /// From an agent's update: every term before `symbol` is given; it and those after
    /// (which follow from it) are hidden until the answer.
    pub fn from_update(e: &Explanation, symbol: &str) -> Option<Self> {
        let at = e.terms.iter().position(|t| t.symbol == symbol)?;
        Some(Self {
            formula: e.formula.clone(),
            givens: e.terms[..at]
                .iter()
                .map(|t| format!("{} = {}   ({})", t.symbol, format_number(t.value), t.meaning))
                .collect(),
            symbol: symbol.to_string(),
            value: e.terms[at].value,
            // The rule with its numbers and the notes (terminal, clipped, ...); two notes
            // at most, so that the popup fits 80x24.
            worked: std::iter::once(e.substituted.clone())
                .chain(e.notes.iter().take(2).cloned())
                .collect(),
            typed: None,
            asked: None,
        })
    }

    /// From the backup a planner's next sweep will do for the microscope's cell.
    pub fn from_backup(b: &BackupExplanation) -> Self {
        let mut givens = vec![format!(
            "s = {}, γ = {}, V(s) now = {}",
            b.state,
            format_number(b.gamma),
            format_number(b.current_value)
        )];
        for ab in &b.actions {
            let outcomes: Vec<String> = ab
                .terms
                .iter()
                .map(|t| {
                    let v = if t.terminated {
                        "end".to_string()
                    } else {
                        format!("V={}", format_number(t.next_value))
                    };
                    format!(
                        "p {} → s{} r {} {v}",
                        format_number(t.prob),
                        t.next,
                        format_number(t.reward)
                    )
                })
                .collect();
            let weight = if ab.weight == 1.0 || ab.weight == 0.0 {
                String::new()
            } else {
                format!(" (π {})", format_number(ab.weight))
            };
            givens.push(format!("a{}{weight}: {}", ab.action, outcomes.join("; ")));
        }
        Self {
            formula: b.formula.clone(),
            givens,
            symbol: PLANNER_TERM.to_string(),
            value: b.new_value,
            worked: b.substituted.clone(),
            typed: None,
            asked: None,
        }
    }
}
