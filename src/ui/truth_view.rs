//! The ground-truth view (`v` on tabular pages): per cell, the learned greedy action and how
//! far the learned Q is from value iteration's Q* (max over actions of |Q − Q*|), on a
//! colour ramp from exact (green) to far (red); visit counts where there is room; the RMS
//! error now and over training as a small chart. The numbers come from the snapshot
//! (`train::ground_truth`); this module only lays them out.

use super::Theme;
use super::agent_view::{fit, short};
use super::widgets::block;
use crate::app::format_number;
use crate::train::snapshot::{Cell, Frame as EnvFrame, Snapshot, TruthCell, TruthView};
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

/// The widest cell drawn: an arrow, a 4-character error and a space.
const CELL_W: usize = 7;

/// The view's title.
pub(super) fn title(th: &Theme) -> String {
    th.text(" Learned Q vs exact Q* ")
}

/// The size (borders included) the view would like: cells of [`CELL_W`] with a row of
/// visit counts under each row of cells, and five lines of numbers and legend.
pub(super) fn preferred_size(truth: &TruthView) -> (u16, u16) {
    let w = (truth.ncol * CELL_W + 2).max(34);
    let h = truth.nrow * 2 + 6;
    (
        u16::try_from(w).unwrap_or(u16::MAX),
        u16::try_from(h).unwrap_or(u16::MAX),
    )
}

pub(super) fn render(frame: &mut Frame, area: Rect, snap: &Snapshot, th: &Theme) {
    let b = block(title(th), th);
    let inner = b.inner(area);
    frame.render_widget(b, area);
    let lines = match &snap.truth {
        Some(truth) => lines(snap, truth, th, inner.width, inner.height),
        None => vec![Line::styled(
            "no exact values here: the view compares a table-learning agent with value iteration on the environment's table",
            th.dim(),
        )],
    };
    frame.render_widget(
        Paragraph::new(lines).wrap(ratatui::widgets::Wrap { trim: false }),
        inner,
    );
}

fn lines(snap: &Snapshot, truth: &TruthView, th: &Theme, width: u16, height: u16) -> Vec<Line<'static>> {
    if let Some(why) = &truth.unavailable {
        return vec![Line::styled(th.text(why), th.warn())];
    }
    let width = usize::from(width);
    let cell_w = (width / truth.ncol.max(1)).clamp(2, CELL_W);
    // Visit counts under each row only when every other line still fits.
    let with_visits = cell_w >= 5 && usize::from(height) >= truth.nrow * 2 + 4;
    let worst = truth.cells.iter().map(|c| c.error).fold(0.0, f64::max);
    let grid_cells = match &snap.frame {
        Some(EnvFrame::Grid(g)) if g.cells.len() == truth.cells.len() => Some(&g.cells),
        _ => None,
    };
    let mut out = Vec::new();
    for r in 0..truth.nrow {
        let row = truth
            .cells
            .iter()
            .enumerate()
            .skip(r * truth.ncol)
            .take(truth.ncol);
        let mut spans = Vec::new();
        let mut visits = Vec::new();
        for (i, cell) in row {
            let kind = grid_cells.and_then(|c| c.get(i)).copied();
            let (text, style) = cell_text(snap, cell, kind, worst, cell_w, th);
            spans.push(Span::styled(text, style));
            let count = if cell.acted_in {
                compact(cell.visits)
            } else {
                String::new()
            };
            visits.push(Span::styled(format!("{count:^cell_w$}"), th.dim()));
        }
        out.push(Line::from(spans));
        if with_visits {
            out.push(Line::from(visits));
        }
    }
    let rms = truth.rms.map_or("–".to_string(), format_number);
    out.push(Line::raw(
        th.text(&format!("RMS error {rms} · γ {}", format_number(truth.gamma))),
    ));
    out.push(series_line(truth, th, width));
    let mut legend = if cell_w >= 5 {
        "greedy action, max_a |Q − Q*|".to_string()
    } else {
        "greedy action; colour: max_a |Q − Q*|".to_string()
    };
    legend.push_str(" · ! not optimal");
    if with_visits {
        legend.push_str(" · under: visits");
    }
    out.push(Line::styled(th.text(&legend), th.dim()));
    if let Some(caption) = &truth.caption {
        out.push(Line::styled(th.text(caption), th.dim()));
    }
    fit(out, height)
}

/// One cell: `H`/`G`/`#` for the map's own cells, `·` where no agent acts, else the greedy
/// action's glyph (`!` after it when the action is not optimal) and the error.
fn cell_text(
    snap: &Snapshot,
    cell: &TruthCell,
    kind: Option<Cell>,
    worst: f64,
    cell_w: usize,
    th: &Theme,
) -> (String, ratatui::style::Style) {
    let label = match kind {
        Some(Cell::Hole) => Some("H".to_string()),
        Some(Cell::Goal) => Some("G".to_string()),
        Some(Cell::Wall) => Some("#".to_string()),
        Some(Cell::Terminal(x)) => Some(format_number(x)),
        _ if !cell.acted_in => Some(th.dot().to_string()),
        _ => None,
    };
    if let Some(label) = label {
        return (format!("{label:^cell_w$}"), th.plain());
    }
    let n_actions = snap.action_names.len();
    // Every action ties: nothing learned here yet (and no action to call wrong).
    let untouched = cell.greedy.len() == n_actions && n_actions > 1;
    let glyph = if untouched {
        th.dot().to_string()
    } else {
        cell.greedy
            .first()
            .map_or("?".to_string(), |&a| action_glyph(snap, a, th))
    };
    let mark = if cell.optimal || untouched { " " } else { "!" };
    let text = if cell_w >= 5 {
        let num_w = cell_w - 3;
        format!("{glyph}{mark}{:>num_w$} ", short(cell.error, num_w))
    } else {
        format!("{:<cell_w$}", format!("{glyph}{mark}"))
    };
    let t = if worst > 0.0 {
        1.0 - cell.error / worst
    } else {
        1.0
    };
    (text, th.ramp(t))
}

/// An action as one character: an arrow for a move (by its name, so any action order
/// works), else its name's first letter (Taxi's Pickup and Dropoff: P, D).
fn action_glyph(snap: &Snapshot, action: usize, th: &Theme) -> String {
    let name = snap.action_names.get(action).copied().unwrap_or("?");
    let arrow = match name.to_ascii_lowercase().as_str() {
        "left" | "west" => Some(0),
        "down" | "south" => Some(1),
        "right" | "east" => Some(2),
        "up" | "north" => Some(3),
        _ => None,
    };
    match arrow {
        Some(a) => th.arrow(a).to_string(),
        None => name.chars().next().unwrap_or('?').to_string(),
    }
}

/// The RMS error over training as a one-line sparkline, with its first and last episode.
fn series_line(truth: &TruthView, th: &Theme, width: usize) -> Line<'static> {
    const LEVELS: [&str; 8] = ["▁", "▂", "▃", "▄", "▅", "▆", "▇", "█"];
    let Some(&(last_episode, _)) = truth.series.last() else {
        return Line::styled("over training: no episode yet", th.dim());
    };
    let first_episode = truth.series[0].0;
    let head = format!("ep {first_episode} ");
    let tail = format!(" ep {last_episode}");
    let room = width.saturating_sub(head.len() + tail.len()).max(1);
    // The last `room` points, each bucket the mean of the points it covers.
    let n = truth.series.len();
    let buckets = room.min(n);
    let hi = truth.series.iter().map(|p| p.1).fold(0.0, f64::max);
    let bars: String = (0..buckets)
        .map(|b| {
            let (from, to) = (b * n / buckets, ((b + 1) * n / buckets).max(b * n / buckets + 1));
            let mean = truth.series[from..to].iter().map(|p| p.1).sum::<f64>() / (to - from) as f64;
            let level = if hi > 0.0 {
                (mean / hi * 7.0).round() as usize
            } else {
                0
            };
            LEVELS[level.min(7)]
        })
        .collect();
    Line::from(vec![
        Span::styled(head, th.dim()),
        Span::styled(bars, th.accent()),
        Span::styled(tail, th.dim()),
    ])
}

/// A count in at most 5 characters: 9999, 12k, 4.5M.
fn compact(n: u64) -> String {
    match n {
        0..=9_999 => n.to_string(),
        10_000..=999_999 => format!("{}k", n / 1000),
        _ => format!("{:.1}M", n as f64 / 1e6),
    }
}
