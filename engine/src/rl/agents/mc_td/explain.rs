//! The update microscope's numbers for the Monte Carlo and TD agents.

use super::Visits;
use crate::rl::agents::common::rule_number as fmt;
use crate::rl::agents::{Explanation, Term};

/// The last value update, kept raw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct ValueUpdate {
    pub state: usize,
    pub old: f64,
    pub new: f64,
    pub alpha: f64,
    /// MC: the return G; TD: r + γ·V(s').
    pub target: f64,
    pub reward: f64,
    /// TD: the next state and its value (0 when terminal).
    pub next_value: Option<(usize, f64)>,
    pub gamma: f64,
    /// N(s) after this update.
    pub count: u64,
    /// MC: the episode's length; TD: 1.
    pub steps: usize,
    /// MC: how many updates the episode made (this is the last, at the earliest step).
    pub updated: usize,
    pub terminated: bool,
}

fn step_note(alpha: f64, count: u64) -> String {
    if alpha > 0.0 {
        format!("constant step α = {}", fmt(alpha))
    } else {
        format!("α = 1/N(s) = 1/{count}: V(s) is the average of the {count} returns seen from s")
    }
}

/// Monte Carlo's rule with its numbers: the estimate moved a step α toward the return G.
fn toward_the_return(u: &ValueUpdate) -> String {
    format!(
        "{} ← {} + {}·[{} − {}]",
        fmt(u.new),
        fmt(u.old),
        fmt(u.alpha),
        fmt(u.target),
        fmt(u.old)
    )
}

/// Monte Carlo prediction's update of the earliest state of the episode just finished.
pub(super) fn mc_explanation(u: &ValueUpdate, visits: Visits, alpha: f64) -> Explanation {
    let which = match visits {
        Visits::First => "first visits",
        Visits::Every => "visits",
    };
    Explanation {
        formula: "V(s) ← V(s) + α·[G − V(s)],  G = R_{t+1} + γ·G_{t+1} summed back from the end".to_string(),
        terms: vec![
            Term::new("s", "the state (the episode's first)", u.state as f64),
            Term::new("V(s)", "the old estimate", u.old),
            Term::new("G", "the return that followed s, to the episode's end", u.target),
            Term::new("N(s)", "returns averaged into V(s) so far", u.count as f64),
            Term::new("α", "the step size", u.alpha),
            Term::new("V(s)'", "the new estimate", u.new),
        ],
        substituted: toward_the_return(u),
        cells_read: Vec::new(),
        cell_written: None,
        notes: vec![
            format!(
                "the episode had {} steps; {} {which} were updated, from the last step back to this one",
                u.steps, u.updated
            ),
            step_note(alpha, u.count),
            "no bootstrapping: the target is a whole sampled return".to_string(),
        ],
    }
}

/// Monte Carlo mid-episode: nothing is learned until the episode ends.
pub(super) fn waiting(steps: usize, last: Option<&ValueUpdate>) -> Explanation {
    let mut notes = vec![format!(
        "the episode is under way ({steps} steps stored): Monte Carlo updates nothing until it ends, because the return G is not known yet"
    )];
    if let Some(u) = last {
        notes.push(format!("the last update set V({}) to {}", u.state, fmt(u.new)));
    }
    Explanation {
        formula: "V(s) ← V(s) + α·[G − V(s)]  (waiting for G)".to_string(),
        notes,
        ..Explanation::default()
    }
}

/// TD(0)'s update of one step.
pub(super) fn td_explanation(u: &ValueUpdate) -> Explanation {
    let (next, next_value) = u.next_value.unwrap_or((u.state, 0.0));
    let mut notes = vec![
        "bootstraps: the target uses the current estimate V(s') instead of waiting for the return"
            .to_string(),
    ];
    if u.terminated {
        notes.push("s' is terminal: V(s') = 0, the target is r alone".to_string());
    }
    Explanation {
        formula: "V(s) ← V(s) + α·[r + γ·V(s') − V(s)]".to_string(),
        terms: vec![
            Term::new("s", "the state", u.state as f64),
            Term::new("V(s)", "the old estimate", u.old),
            Term::new("α", "the step size", u.alpha),
            Term::new("r", "the reward", u.reward),
            Term::new("γ", "the discount", u.gamma),
            Term::new("s'", "the next state", next as f64),
            Term::new("V(s')", "its current estimate", next_value),
            Term::new("r + γ·V(s')", "the TD target", u.target),
            Term::new("δ", "the TD error: target − V(s)", u.target - u.old),
            Term::new("V(s)'", "the new estimate", u.new),
        ],
        substituted: format!(
            "{} ← {} + {}·[{} + {}·{} − {}]",
            fmt(u.new),
            fmt(u.old),
            fmt(u.alpha),
            fmt(u.reward),
            fmt(u.gamma),
            fmt(next_value),
            fmt(u.old)
        ),
        cells_read: Vec::new(),
        cell_written: None,
        notes,
    }
}

/// Monte Carlo control's update of one state-action pair.
pub(super) fn q_explanation(
    u: &ValueUpdate,
    action: usize,
    alpha: f64,
    improved: (usize, usize),
) -> Explanation {
    let (before, after) = improved;
    let policy_note = if before == after {
        format!("π(s) stays action {after}, the best by Q(s,·)")
    } else {
        format!("π(s) changes from action {before} to {after}, now the best by Q(s,·)")
    };
    Explanation {
        formula: "Q(s,a) ← Q(s,a) + α·[G − Q(s,a)];  π(s) ← argmax_a Q(s,a)".to_string(),
        terms: vec![
            Term::new("s", "the state (the episode's first)", u.state as f64),
            Term::new("a", "the action taken", action as f64),
            Term::new("Q(s,a)", "the old estimate", u.old),
            Term::new("G", "the return that followed (s, a)", u.target),
            Term::new("N(s,a)", "returns averaged into Q(s,a) so far", u.count as f64),
            Term::new("α", "the step size", u.alpha),
            Term::new("Q(s,a)'", "the new estimate", u.new),
        ],
        substituted: toward_the_return(u),
        cells_read: vec![(u.state, action)],
        cell_written: Some((u.state, action)),
        notes: vec![
            format!(
                "the episode had {} steps; {} first visits of a pair were updated",
                u.steps, u.updated
            ),
            step_note(alpha, u.count),
            policy_note,
        ],
    }
}
