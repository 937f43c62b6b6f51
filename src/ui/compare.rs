//! The comparison view: the form that chooses what varies, then one chart of every arm's
//! mean learning curve with its band over seeds, and the per-arm table below it. Arms are
//! told apart by letters (A, B, C, D) on the curves, in the legend and in the table; colour
//! is a second cue only.

use super::Theme;
use super::widgets::{block, keys_line};
use crate::app::compare::{BandKind, CompareView, FORM_ROWS, FormRow, Stage, VaryOption};
use crate::app::keymap::{self, KeyBar};
use crate::app::{App, count, format_number};
use crate::train::snapshot::{ArmSummary, Curves, Plan, Spread, Summary};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

const LETTERS: [char; 4] = ['A', 'B', 'C', 'D'];
const COLORS: [Color; 4] = [Color::Cyan, Color::Magenta, Color::Yellow, Color::Green];

fn arm_style(th: &Theme, arm: usize) -> Style {
    if th.color {
        Style::new().fg(COLORS[arm % COLORS.len()])
    } else {
        Style::new()
    }
}

pub(super) fn render(frame: &mut Frame, area: Rect, app: &App, view: &CompareView, th: &Theme) {
    let [header, body, keys] =
        Layout::vertical([Constraint::Length(1), Constraint::Min(8), Constraint::Length(1)]).areas(area);
    let base = view.base();
    let edits = app.lesson.as_ref().map(|l| l.spec_edits()).unwrap_or_default();
    let title = format!(
        " rltutor · compare over seeds · {} · {}{edits}",
        base.env_id, base.agent
    );
    frame.render_widget(Paragraph::new(Line::styled(th.text(&title), th.title())), header);
    let bar = match view.stage() {
        _ if view.editing.is_some() => KeyBar::Editing,
        Stage::Choosing => KeyBar::CompareForm,
        _ => KeyBar::CompareRuns,
    };
    let pairs = keymap::key_bar(bar, th.ascii);
    frame.render_widget(Paragraph::new(keys_line(&pairs, th, keys.width)), keys);
    match (view.stage(), view.plan()) {
        (Stage::Choosing, _) | (_, None) => render_form(frame, body, view, th),
        (_, Some(plan)) => render_runs(frame, body, view, plan, th),
    }
}

fn render_form(frame: &mut Frame, area: Rect, view: &CompareView, th: &Theme) {
    let b = block(Line::styled(" What to compare ", th.title()), th).border_style(th.focused_border());
    let inner = b.inner(area);
    frame.render_widget(b, area);
    let options: Vec<&str> = view.options.iter().map(VaryOption::name).collect();
    let mut lines = Vec::new();
    for (i, row) in FORM_ROWS.iter().enumerate() {
        let selected = i == view.row;
        let (name, value, note) = match row {
            FormRow::Vary => (
                "what varies",
                format!("‹ {} ›", options[view.option]),
                format!("←→: {}", options.join(", ")),
            ),
            FormRow::Values => (
                if matches!(view.options[view.option], VaryOption::Agent) {
                    "agents"
                } else {
                    "values"
                },
                view.values.clone(),
                "2 to 4, comma-separated (; between lists)".to_string(),
            ),
            FormRow::Seeds => (
                "seeds per arm",
                view.seeds.to_string(),
                format!(
                    "every arm trains on seeds {}–{}",
                    view.first_seed,
                    view.first_seed + view.seeds.saturating_sub(1)
                ),
            ),
        };
        let value = match (&view.editing, selected) {
            (Some(text), true) => format!("{text}_"),
            _ => value,
        };
        let pointer = if selected { th.pointer() } else { " " };
        let style = if selected { th.selected() } else { th.plain() };
        lines.push(Line::from(vec![
            Span::raw(format!("{pointer} ")),
            Span::styled(format!("{name:<14}"), style),
            Span::styled(th.text(&value), th.accent()),
            Span::styled(th.text(&format!("   {note}")), th.dim()),
        ]));
    }
    lines.push(Line::raw(""));
    lines.push(Line::styled(
        th.text(&format!("budget per run: {}", view.budget_words())),
        th.dim(),
    ));
    let plan = view.planned();
    match &plan {
        Ok(p) => lines.push(Line::raw(th.text(&format!(
            "{} arms × {} = {}, in the background on every core; s starts",
            p.arms.len(),
            count(p.seeds.len() as u64, "seed"),
            count(p.total_runs() as u64, "run")
        )))),
        Err(e) => lines.push(Line::styled(th.text(&format!("cannot start: {e}")), th.warn())),
    }
    if let Some(m) = &view.message {
        lines.push(Line::styled(th.text(m), th.warn()));
    }
    lines.push(Line::raw(""));
    lines.push(Line::styled(
        th.text("One run says little: every arm trains on the same seeds (common random numbers), so a difference between arms is the setting's, not the seeds'."),
        th.dim(),
    ));
    frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: false }), inner);
}

fn render_runs(frame: &mut Frame, area: Rect, view: &CompareView, plan: &Plan, th: &Theme) {
    let summary = view.progress.as_ref().and_then(|p| p.summary.as_ref());
    let arms = plan.arms.len() as u16;
    let wide = area.width >= 120;
    // The table: a header and a row per arm, as much of it as fits under a usable chart.
    let table_h = (arms + 1).min(area.height.saturating_sub(9));
    let message = u16::from(view.message.is_some());
    let legend_text = legend_lines(plan, summary, view.band, th);
    // Wrapped whole where there is room; on a small screen its first lines (the arms first).
    let legend_h = (super::scroll::popup_height(&legend_text, area.width + 2) - 2)
        .min(if area.height >= 30 { 4 } else { 2 });
    let [progress, chart, legend, message_area, table] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(6),
        Constraint::Length(legend_h),
        Constraint::Length(message),
        Constraint::Length(table_h),
    ])
    .areas(area);
    let status = Line::styled(th.text(&view.progress_line()), th.accent());
    frame.render_widget(Paragraph::new(status), progress);
    let measure = summary.and_then(|s| s.metric.as_ref());
    let (title, curves) = match measure.filter(|_| view.show_measure) {
        Some(m) => (
            format!(" {} by episode, over seeds (m: return) ", m.name),
            Some(&m.curves),
        ),
        None => {
            let other = measure.map(|m| format!("(m: {}) ", m.name)).unwrap_or_default();
            (
                format!(" training return by episode, over seeds {other}"),
                summary.and_then(|s| s.curves.as_ref()),
            )
        }
    };
    render_chart(frame, chart, &title, curves, view.band, th);
    frame.render_widget(Paragraph::new(legend_text).wrap(Wrap { trim: true }), legend);
    if let Some(m) = &view.message {
        frame.render_widget(Paragraph::new(Line::styled(th.text(m), th.warn())), message_area);
    }
    render_table(frame, table, plan, summary, view.scroll, wide, th);
}

fn legend_lines(plan: &Plan, summary: Option<&Summary>, band: BandKind, th: &Theme) -> Vec<Line<'static>> {
    let mut spans = Vec::new();
    for (i, arm) in plan.arms.iter().enumerate() {
        spans.push(Span::styled(format!("{} ", LETTERS[i]), arm_style(th, i)));
        spans.push(Span::raw(th.text(&format!("{}  ", arm.label))));
    }
    let window = summary
        .and_then(|s| s.curves.as_ref())
        .map(|c| format!(" ({}-episode means)", c.window))
        .unwrap_or_default();
    spans.push(Span::styled(
        th.text(&format!(
            "· letter: mean over seeds{window} · {}: band, {} (b) · *: overlap",
            th.dot(),
            band.label()
        )),
        th.dim(),
    ));
    vec![Line::from(spans)]
}

/// The chart: a grid of cells, each arm's band in dots and its mean in its letter.
fn render_chart(
    frame: &mut Frame,
    area: Rect,
    title: &str,
    curves: Option<&Curves>,
    band: BandKind,
    th: &Theme,
) {
    let b = block(Line::styled(th.text(title), th.title()), th);
    let inner = b.inner(area);
    frame.render_widget(b, area);
    let Some(curves) = curves.filter(|c| !c.x.is_empty()) else {
        let text = Line::styled("the curves appear as the first runs finish", th.dim());
        frame.render_widget(Paragraph::new(text), inner);
        return;
    };
    let label_w = 7u16;
    if inner.width <= label_w + 4 || inner.height < 3 {
        return;
    }
    let (w, h) = ((inner.width - label_w) as usize, (inner.height - 1) as usize);
    let ranges = |i: usize, at: usize| {
        let a = &curves.arms[i];
        let (lo, hi) = match band {
            BandKind::Quartiles => (a.q1.get(at), a.q3.get(at)),
            BandKind::MinMax => (a.min.get(at), a.max.get(at)),
        };
        Some((*lo?, a.mean[at], *hi?))
    };
    let n = curves.x.len();
    let column_at = |c: usize| if w <= 1 { 0 } else { c * (n - 1) / (w - 1) };
    let (mut y_lo, mut y_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..curves.arms.len() {
        for at in 0..n {
            if let Some((lo, _, hi)) = ranges(i, at) {
                y_lo = y_lo.min(lo);
                y_hi = y_hi.max(hi);
            }
        }
    }
    if !y_lo.is_finite() {
        return;
    }
    if y_hi - y_lo < 1e-9 {
        (y_lo, y_hi) = (y_lo - 1.0, y_hi + 1.0);
    }
    let row_of = |y: f64| {
        ((y_hi - y) / (y_hi - y_lo) * (h - 1) as f64)
            .round()
            .clamp(0.0, (h - 1) as f64) as usize
    };
    // Cells: None empty, Some((arm, letter?)).
    let mut grid: Vec<Vec<Option<(usize, char)>>> = vec![vec![None; w]; h];
    let dot = th.dot().chars().next().unwrap_or('.');
    for i in 0..curves.arms.len() {
        for (c, column) in (0..w).map(|c| (c, column_at(c))) {
            let Some((lo, _, hi)) = ranges(i, column) else {
                continue;
            };
            for row in grid.iter_mut().take(row_of(lo) + 1).skip(row_of(hi)) {
                if row[c].is_none() {
                    row[c] = Some((i, dot));
                }
            }
        }
    }
    for (i, letter) in LETTERS.iter().enumerate().take(curves.arms.len()) {
        for (c, column) in (0..w).map(|c| (c, column_at(c))) {
            let Some((_, mean, _)) = ranges(i, column) else {
                continue;
            };
            let cell = &mut grid[row_of(mean)][c];
            // Two means in one cell: neither letter would be true alone.
            *cell = match cell {
                Some((other, ch)) if *ch != dot && *other != i => Some((i, '*')),
                _ => Some((i, *letter)),
            };
        }
    }
    let last = curves.x.last().copied().unwrap_or(0);
    let lines = grid_lines(&grid, (y_lo, y_hi), dot, last, th);
    frame.render_widget(Paragraph::new(lines), inner);
}

/// The chart's rows: the y labels at the top and bottom, each cell in its arm's style (a
/// band's dots dimmed), and the episode axis under them.
fn grid_lines(
    grid: &[Vec<Option<(usize, char)>>],
    (y_lo, y_hi): (f64, f64),
    dot: char,
    last: usize,
    th: &Theme,
) -> Vec<Line<'static>> {
    let (h, w) = (grid.len(), grid.first().map_or(0, Vec::len));
    let mut lines: Vec<Line<'static>> = Vec::with_capacity(h + 1);
    for (r, row) in grid.iter().enumerate() {
        let label = if r == 0 {
            format_number(y_hi)
        } else if r == h - 1 {
            format_number(y_lo)
        } else {
            String::new()
        };
        let mut spans = vec![Span::styled(format!("{label:>6} "), th.dim())];
        for cell in row {
            spans.push(match cell {
                None => Span::raw(" "),
                Some((i, ch)) if *ch == dot => Span::styled(
                    ch.to_string(),
                    arm_style(th, *i).add_modifier(ratatui::style::Modifier::DIM),
                ),
                Some((_, '*')) => Span::styled("*", th.plain()),
                Some((i, ch)) => Span::styled(ch.to_string(), arm_style(th, *i)),
            });
        }
        lines.push(Line::from(spans));
    }
    let axis = format!(
        "{:>6} 1{:>width$}",
        "",
        format!("episode {last}"),
        width = w.saturating_sub(1)
    );
    lines.push(Line::styled(axis, th.dim()));
    lines
}

fn spread(s: Option<Spread>) -> String {
    match s {
        None => "–".to_string(),
        Some(s) => format!(
            "{} ({}–{})",
            format_number(s.median.round()),
            format_number(s.q1.round()),
            format_number(s.q3.round())
        ),
    }
}

fn row_cells(arm: &ArmSummary, wide: bool) -> Vec<String> {
    let solved = match arm.solved {
        Some(k) => format!("{k}/{}", arm.runs),
        None => format!("–/{}", arm.runs),
    };
    let greedy = arm.greedy.map_or("–".to_string(), |g| {
        format!("{} ± {}", format_number(g.mean), format_number(g.std))
    });
    let mut cells = vec![solved, spread(arm.episodes_to_stop)];
    if wide {
        cells.push(spread(arm.steps_to_stop));
    }
    cells.push(greedy);
    if wide {
        cells.push(arm.diverged.to_string());
    }
    cells
}

fn render_table(
    frame: &mut Frame,
    area: Rect,
    plan: &Plan,
    summary: Option<&Summary>,
    scroll: u16,
    wide: bool,
    th: &Theme,
) {
    if area.height == 0 {
        return;
    }
    let mut heads = vec!["solved", "episodes to solve: median (IQR)"];
    if wide {
        heads.push("steps to solve: median (IQR)");
    }
    heads.push("greedy: mean ± std");
    if wide {
        heads.push("diverged");
    }
    let rows: Vec<Vec<String>> = plan
        .arms
        .iter()
        .enumerate()
        .map(|(i, _)| {
            summary
                .and_then(|s| s.arms.get(i))
                .filter(|a| a.runs > 0)
                .map_or_else(|| vec!["0/0".to_string()], |a| row_cells(a, wide))
        })
        .collect();
    let label_w = super::widgets::widest(plan.arms.iter().map(|a| a.label.as_str()))
        .unwrap_or(4)
        .clamp(4, 24);
    let widths: Vec<usize> = heads
        .iter()
        .enumerate()
        .map(|(c, h)| {
            rows.iter()
                .filter_map(|r| r.get(c))
                .map(|s| s.chars().count())
                .chain([h.chars().count()])
                .max()
                .unwrap_or(4)
        })
        .collect();
    let cell = |text: &str, w: usize| {
        let t: String = text.chars().take(w).collect();
        format!("{t:<w$}  ")
    };
    let mut head = format!("  {}", cell("arm", label_w));
    for (h, w) in heads.iter().zip(&widths) {
        head.push_str(&cell(h, *w));
    }
    let mut lines = vec![Line::styled(th.text(&head), th.dim())];
    let visible = usize::from(area.height - 1);
    let first = usize::from(scroll).min(rows.len().saturating_sub(visible));
    for (i, row) in rows.iter().enumerate().skip(first).take(visible) {
        let mut text = cell(&plan.arms[i].label, label_w);
        for (value, w) in row.iter().zip(&widths) {
            text.push_str(&cell(value, *w));
        }
        lines.push(Line::from(vec![
            Span::styled(format!("{} ", LETTERS[i]), arm_style(th, i)),
            Span::raw(th.text(&text)),
        ]));
    }
    let hidden = rows.len().saturating_sub(visible);
    if hidden > 0
        && let Some(last) = lines.last_mut()
    {
        let mark = if first + visible < rows.len() {
            " ↓ more (↑↓)"
        } else {
            " ↑ more (↑↓)"
        };
        last.push_span(Span::styled(th.text(mark), th.warn()));
    }
    frame.render_widget(Paragraph::new(lines), area);
}
