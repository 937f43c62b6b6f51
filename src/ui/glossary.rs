//! The symbols a page uses, explained (large screens, below the page text): Sutton &
//! Barto's notation (2nd ed.), each with the section that introduces it. Only the symbols
//! the page's text contains are listed.

use super::Theme;
use super::widgets::block;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

/// A symbol, the texts that show a page uses it, and what it means.
struct Entry {
    symbol: &'static str,
    found_by: &'static [&'static str],
    meaning: &'static str,
}

const ENTRIES: &[Entry] = &[
    Entry {
        symbol: "s, a, r, s'",
        found_by: &["s'", "(s, a", "(s,a"],
        meaning: "a state, the action taken in it, the reward and the next state (§3.1)",
    },
    Entry {
        symbol: "G_t",
        found_by: &["G_t", "Gₜ", "return G"],
        meaning: "the return: the discounted sum of the rewards from step t on (§3.3)",
    },
    Entry {
        symbol: "γ",
        found_by: &["γ"],
        meaning: "the discount factor: how much a reward one step later counts (§3.3)",
    },
    Entry {
        symbol: "π",
        found_by: &["π"],
        meaning: "a policy: the probability π(a|s) of each action in each state (§3.5)",
    },
    Entry {
        symbol: "V(s)",
        found_by: &["V(", "V^π", "V*", "Vπ"],
        meaning: "the value of a state: the return expected from it (§3.5)",
    },
    Entry {
        symbol: "Q(s,a)",
        found_by: &["Q(", "Q-", "Q*"],
        meaning: "the value of an action: the return expected after taking a in s (§3.5)",
    },
    Entry {
        symbol: "V*, Q*",
        found_by: &["V*", "Q*", "optimal value"],
        meaning: "the optimal values: the best any policy achieves (§3.6)",
    },
    Entry {
        symbol: "θ",
        found_by: &["θ"],
        meaning: "a planner's stopping threshold (§4.1); in a network, its weights (§13.1)",
    },
    Entry {
        symbol: "Δ",
        found_by: &["Δ", "delta"],
        meaning: "the largest change of a value in the last sweep (§4.1)",
    },
    Entry {
        symbol: "α",
        found_by: &["α"],
        meaning: "the step size: how far an update moves an estimate toward its target (§2.5)",
    },
    Entry {
        symbol: "ε",
        found_by: &["ε"],
        meaning: "ε-greedy's exploration rate: the chance of a random action (§2.2)",
    },
    Entry {
        symbol: "δ",
        found_by: &["δ", "TD error"],
        meaning: "the TD error r + γ·V(s') − V(s): how much better the step went than expected (§6.1)",
    },
    Entry {
        symbol: "∇",
        found_by: &["∇"],
        meaning: "the gradient: the direction that increases a function fastest (§13.2)",
    },
];

/// The entries a page's text uses, in the order a course meets them.
pub(super) fn entries(text: &str) -> Vec<(&'static str, &'static str)> {
    ENTRIES
        .iter()
        .filter(|e| e.found_by.iter().any(|f| text.contains(f)))
        .map(|e| (e.symbol, e.meaning))
        .collect()
}

/// The height the glossary of `text` wants at `width` (borders included); 0 when the page
/// uses none of the symbols.
pub(super) fn height(text: &str, width: u16) -> u16 {
    let inner = usize::from(width.saturating_sub(2)).max(1);
    let rows: usize = entries(text)
        .iter()
        .map(|(s, m)| (s.chars().count() + 2 + m.chars().count()).div_ceil(inner))
        .sum();
    if rows == 0 {
        0
    } else {
        u16::try_from(rows + 2).unwrap_or(u16::MAX)
    }
}

pub(super) fn render(frame: &mut Frame, area: Rect, text: &str, th: &Theme) {
    let lines: Vec<Line<'static>> = entries(text)
        .into_iter()
        .map(|(symbol, meaning)| {
            Line::from(vec![
                Span::styled(th.text(symbol), th.accent()),
                Span::raw(format!("  {}", th.text(meaning))),
            ])
        })
        .collect();
    let b = block(
        Line::styled(" Symbols on this page (Sutton & Barto) ", th.title()),
        th,
    );
    frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: false }).block(b), area);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_symbols_the_page_uses_are_listed() {
        let text = "Q(s,a) ← Q(s,a) + α·[r + γ·max_a' Q(s',a') − Q(s,a)]";
        let symbols: Vec<&str> = entries(text).iter().map(|e| e.0).collect();
        assert_eq!(symbols, vec!["s, a, r, s'", "γ", "Q(s,a)", "α"]);
        assert!(entries("Press Space to start.").is_empty());
        assert_eq!(height("Press Space.", 60), 0);
    }
}
