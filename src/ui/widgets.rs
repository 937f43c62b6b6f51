//! The pieces every view draws with: a bordered block, the keys bar, a cleared popup, and
//! column widths and numbers sized to fit.

use super::Theme;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear};

/// A bordered block with a title, in the theme's border set.
pub(super) fn block<'a>(title: impl Into<Line<'a>>, th: &Theme) -> Block<'a> {
    Block::default()
        .borders(Borders::ALL)
        .border_set(th.border())
        .title(title)
}

/// A line of `key description` pairs, keys highlighted.
/// The keys bar: `key what · key what · …`. Pairs that do not fit in `width` are left out
/// from the end, except the help key `?`, which always stays (it lists them all).
pub(super) fn keys_line<'a>(pairs: &[(&'a str, &'a str)], th: &Theme, width: u16) -> Line<'a> {
    let sep = if th.ascii { " | " } else { " · " };
    let cost = |(k, what): &(&str, &str)| k.chars().count() + 1 + what.chars().count();
    let mut shown: Vec<(&str, &str)> = pairs.to_vec();
    let total = |shown: &[(&str, &str)]| {
        shown.iter().map(cost).sum::<usize>() + sep.chars().count() * shown.len().saturating_sub(1)
    };
    // Entries go from the end (the least used) until the bar fits; `?` stays, and says
    // "more" once something is left out (the help lists every key).
    while total(&shown) > usize::from(width) && shown.len() > 1 {
        let drop = shown
            .iter()
            .rposition(|(k, _)| *k != "?")
            .unwrap_or(shown.len() - 1);
        shown.remove(drop);
        if let Some(help) = shown.iter_mut().find(|(k, _)| *k == "?") {
            help.1 = "more";
        }
    }
    let mut spans = Vec::new();
    for (i, (k, what)) in shown.iter().enumerate() {
        if i > 0 {
            spans.push(Span::styled(sep, th.dim()));
        }
        spans.push(Span::styled(*k, th.key()));
        spans.push(Span::raw(" "));
        spans.push(Span::raw(*what));
    }
    Line::from(spans)
}

/// Clears an area for a popup.
pub(super) fn popup(frame: &mut Frame, area: Rect) {
    frame.render_widget(Clear, area);
}

/// The width of the widest of `texts` in characters (`None` when there are none).
pub(super) fn widest<'a>(texts: impl IntoIterator<Item = &'a str>) -> Option<usize> {
    texts.into_iter().map(|t| t.chars().count()).max()
}

/// A number in a fixed width, right-aligned, with no float noise.
pub(super) fn num(x: f64, width: usize) -> String {
    let s = crate::app::format_number(x);
    let s = if s.len() > width { format!("{x:.1e}") } else { s };
    format!("{s:>width$}")
}
