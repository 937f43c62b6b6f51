//! One convolution filter's activation map over the current board (pixels pages): where
//! the small 3×3 detector fires, drawn beside the board the network reads. The map's first
//! line is its scale, so map row `r` sits level with board row `r + 1`, the centre of the
//! 3×3 cells position `(r, c)` reads; on wide screens the columns line up too.

use super::Theme;
use super::agent_view::short;
use super::widgets::block;
use crate::train::snapshot::FilterMaps;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

/// How strongly a position fires, from none to the map's maximum: four steps.
const SHADES: [&str; 4] = ["░", "▒", "▓", "█"];
const ASCII_SHADES: [&str; 4] = [":", "+", "*", "#"];

/// The width (borders included) the view takes in a column of `room`: two characters a
/// cell, like the board, where there is room; else one.
pub(super) fn width(maps: &FilterMaps, room: u16) -> u16 {
    let wide = (maps.cols as u16 + 2) * 2 + 2;
    if room >= wide + 40 {
        wide
    } else {
        maps.cols as u16 + 2
    }
}

pub(super) fn render(frame: &mut Frame, area: Rect, maps: &FilterMaps, filter: usize, th: &Theme) {
    let filter = filter.min(maps.filters.saturating_sub(1));
    let wide = area.width >= (maps.cols as u16 + 2) * 2 + 2;
    let title = if wide {
        format!(" Filter {} of {} ", filter + 1, maps.filters)
    } else {
        format!(" f{}/{} ", filter + 1, maps.filters)
    };
    let b = block(title, th);
    let inner = b.inner(area);
    frame.render_widget(b, area);
    let cell = if wide { 2 } else { 1 };
    frame.render_widget(
        Paragraph::new(map_lines(maps, filter, cell, inner.width, th)),
        inner,
    );
}

/// The scale, the map (with two-character cells, a blank cell each side: the board's
/// columns no position centres on), and the key that changes filter.
pub(super) fn map_lines(
    maps: &FilterMaps,
    filter: usize,
    cell: usize,
    width: u16,
    th: &Theme,
) -> Vec<Line<'static>> {
    let Some(map) = maps.map(filter) else {
        return Vec::new();
    };
    let max = map.iter().copied().fold(0.0f32, f32::max);
    let label = if width >= 16 { "max " } else { "≤" };
    let scale = short(
        f64::from(max),
        (width as usize).saturating_sub(label.chars().count()),
    );
    let mut lines = vec![Line::styled(format!("{label}{scale}"), th.dim())];
    let shades = if th.ascii { ASCII_SHADES } else { SHADES };
    let pad = if cell > 1 { " ".repeat(cell) } else { String::new() };
    for r in 0..maps.rows {
        let mut spans = vec![Span::raw(pad.clone())];
        for &v in &map[r * maps.cols..(r + 1) * maps.cols] {
            spans.push(if v > 0.0 && max > 0.0 {
                let level = ((v / max) * shades.len() as f32).ceil() as usize;
                Span::styled(shades[level.clamp(1, shades.len()) - 1].repeat(cell), th.accent())
            } else {
                Span::styled(format!("{:<cell$}", th.dot()), th.dim())
            });
        }
        lines.push(Line::from(spans));
    }
    let key = if width >= 16 { "m next filter" } else { "m next" };
    lines.push(Line::styled(key, th.dim()));
    lines
}
