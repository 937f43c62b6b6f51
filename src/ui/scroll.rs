//! The one way a text that may not fit is drawn: wrapped at word boundaries to the width
//! it gets (measured in terminal cells with unicode-width, so wide characters and emoji do
//! not push a border), scrolled, and marked with "↓ more" / "↑ more" on the frame when lines
//! are out of sight. The app keeps how far each text is scrolled; the screen tells it how
//! far it can go ([`crate::app::ScrollLimit`]), because only the screen knows the width.

use super::Theme;
use crate::app::ScrollLimit;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph};
use unicode_width::UnicodeWidthStr;

/// Lines wrapped to `width` cells: words move to the next row whole, a word longer than
/// the row is cut; each span keeps its style. A line's leading spaces (an indented
/// formula) stay on its first row only.
pub(super) fn wrap(lines: &[Line<'static>], width: u16) -> Vec<Line<'static>> {
    wrap_at_most(lines, width, usize::MAX)
}

/// [`wrap`], stopping once `rows` rows are made: a long text (a 20 MB page) costs what is
/// on screen, not its whole length, every frame.
fn wrap_at_most(lines: &[Line<'static>], width: u16, rows: usize) -> Vec<Line<'static>> {
    let width = usize::from(width.max(1));
    let mut out = Vec::new();
    for line in lines {
        if out.len() >= rows {
            break;
        }
        let mut row: Vec<Span<'static>> = Vec::new();
        let mut used = 0usize;
        for span in &line.spans {
            let style = span.style.patch(line.style);
            for token in tokens(&span.content) {
                let w = token.width();
                let blank = token.trim().is_empty();
                if used + w > width && used > 0 {
                    // A break eats the spaces it falls on.
                    while let Some(last) = row.last_mut() {
                        let kept = last.content.trim_end_matches(' ').len();
                        if kept == 0 {
                            row.pop();
                        } else {
                            last.content.to_mut().truncate(kept);
                            break;
                        }
                    }
                    out.push(Line::from(std::mem::take(&mut row)).alignment_of(line));
                    used = 0;
                    if blank {
                        continue;
                    }
                }
                if w > width {
                    // A word wider than the row: cut it into row-sized pieces.
                    let mut piece = String::new();
                    for ch in token.chars() {
                        let cw = unicode_width::UnicodeWidthChar::width(ch).unwrap_or(0);
                        if used + piece.width() + cw > width && !piece.is_empty() {
                            row.push(Span::styled(std::mem::take(&mut piece), style));
                            out.push(Line::from(std::mem::take(&mut row)).alignment_of(line));
                            used = 0;
                        }
                        piece.push(ch);
                    }
                    used += piece.width();
                    row.push(Span::styled(piece, style));
                    continue;
                }
                used += w;
                // Words of one style share a span (a span per word costs memory on long pages).
                match row.last_mut() {
                    Some(last) if last.style == style => last.content.to_mut().push_str(token),
                    _ => row.push(Span::styled(token.to_string(), style)),
                }
            }
        }
        out.push(Line::from(row).alignment_of(line));
    }
    out.truncate(rows);
    out
}

trait AlignmentOf {
    fn alignment_of(self, line: &Line<'_>) -> Self;
}

impl AlignmentOf for Line<'static> {
    fn alignment_of(mut self, line: &Line<'_>) -> Self {
        self.alignment = line.alignment;
        self
    }
}

/// Words and the runs of spaces between them, in order.
fn tokens(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut start = 0;
    let mut blank = None;
    for (i, ch) in text.char_indices() {
        let is_blank = ch == ' ';
        if blank.is_some_and(|b| b != is_blank) {
            out.push(&text[start..i]);
            start = i;
        }
        blank = Some(is_blank);
    }
    if start < text.len() {
        out.push(&text[start..]);
    }
    out
}

/// What the frame says when lines are out of sight: the keys that scroll this text.
pub(super) struct Keys {
    pub up: &'static str,
    pub down: &'static str,
}

/// The keys of the overlays and the page: ↑↓ (and PgUp/PgDn in the overlays).
pub(super) const ARROWS: Keys = Keys {
    up: "↑", down: "↓"
};
/// The microscope on a planner page, where the arrows move the cell cursor.
pub(super) const PAGE_KEYS: Keys = Keys {
    up: "PgUp",
    down: "PgDn",
};

/// The height a bordered popup `width` wide needs to show all of `lines`.
pub(super) fn popup_height(lines: &[Line<'static>], width: u16) -> u16 {
    u16::try_from(wrap(lines, width.saturating_sub(2)).len() + 2).unwrap_or(u16::MAX)
}

/// A text to draw scrolled: its lines, how far it is scrolled, where the limit goes, the
/// keys the mark names, and a left-hand footer (the page's navigation) kept when it fits
/// beside the mark.
pub(super) struct Scrolled<'a> {
    pub lines: &'a [Line<'static>],
    pub scroll: u16,
    pub limit: &'a ScrollLimit,
    pub keys: &'a Keys,
    pub footer: Option<Line<'static>>,
}

/// Draws the text in `block` at `area`, wrapped, from line `scroll` (clamped), with the
/// "more" mark on the bottom border; records how far the text can scroll.
pub(super) fn render(frame: &mut Frame, area: Rect, block: Block<'static>, text: Scrolled<'_>, th: &Theme) {
    let inner = block.inner(area);
    let height = usize::from(inner.height);
    // Rows up to a screenful past the view: enough to scroll on, without wrapping a long
    // text to its end every frame.
    let wanted = usize::from(text.scroll) + 2 * height + 1;
    let wrapped = wrap_at_most(text.lines, inner.width, wanted);
    let ended = wrapped.len() < wanted;
    let max = wrapped.len().saturating_sub(height);
    text.limit.set(u16::try_from(max).unwrap_or(u16::MAX));
    let first = usize::from(text.scroll).min(max);
    let below = wrapped.len().saturating_sub(first + height);
    // Past the rows made, the count is not known: "more" without a number.
    let below = if ended { below } else { usize::MAX };
    let mut block = block;
    let mark = more_mark(first, below, text.keys, th);
    let mark_w = mark.as_deref().map_or(0, UnicodeWidthStr::width);
    if let Some(footer) = text.footer
        && footer.width() + mark_w + 2 <= usize::from(area.width)
    {
        block = block.title_bottom(footer);
    }
    if let Some(mark) = mark {
        block = block.title_bottom(Line::styled(mark, th.accent()).right_aligned());
    }
    frame.render_widget(block, area);
    let visible: Vec<Line<'static>> = wrapped.into_iter().skip(first).take(height).collect();
    frame.render_widget(Paragraph::new(visible), inner);
}

/// " ↓ 12 more (↓) " and the like; `None` when everything is in sight. A `below` of
/// `usize::MAX` means more rows than were counted.
pub(super) fn more_mark(above: usize, below: usize, keys: &Keys, th: &Theme) -> Option<String> {
    // `usize::MAX` below: more, how many not counted.
    let down = |b: usize| {
        if b == usize::MAX {
            "↓".to_string()
        } else {
            format!("↓ {b}")
        }
    };
    let text = match (above, below) {
        (0, 0) => return None,
        (0, b) => format!(" {} more ({}) ", down(b), keys.down),
        (a, 0) => format!(" ↑ {a} more ({}) ", keys.up),
        (a, b) => format!(" ↑ {a} · {} more ({}/{}) ", down(b), keys.up, keys.down),
    };
    Some(th.text(&text))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(lines: &[Line]) -> Vec<String> {
        lines.iter().map(|l| l.to_string()).collect()
    }

    #[test]
    fn wraps_at_words_and_cuts_long_ones() {
        let lines = wrap(&[Line::raw("one two three"), Line::raw("abcdefghij")], 7);
        assert_eq!(text(&lines), vec!["one two", "three", "abcdefg", "hij"]);
    }

    #[test]
    fn measures_wide_characters_in_cells() {
        // Each emoji takes two cells: three of them do not fit in five.
        let lines = wrap(&[Line::raw("🙂🙂 🙂")], 5);
        assert_eq!(text(&lines), vec!["🙂🙂", "🙂"]);
        assert!(lines.iter().all(|l| l.width() <= 5));
    }

    #[test]
    fn a_long_text_is_wrapped_only_as_far_as_asked() {
        let long: Vec<Line<'static>> = (0..100_000)
            .map(|i| Line::raw(format!("line {i} of a very long page")))
            .collect();
        let rows = wrap_at_most(&long, 10, 7);
        assert_eq!(rows.len(), 7);
        assert_eq!(rows[0].to_string(), "line 0 of");
    }

    #[test]
    fn words_of_one_style_share_a_span() {
        let rows = wrap(&[Line::raw("one two three four")], 80);
        assert_eq!(rows[0].spans.len(), 1);
    }

    #[test]
    fn an_empty_line_stays_a_line() {
        assert_eq!(wrap(&[Line::raw("")], 10).len(), 1);
    }
}
