//! The streaming charts: episode returns with their moving average and the "solved" line,
//! a marker where a hyperparameter changed; episode lengths and loss when there is room.
//! Small panels get sparklines and the numbers in words.

use super::Theme;
use super::widgets::block;
use crate::app::format_number;
use crate::train::snapshot::Snapshot;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::symbols::{self, Marker};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Paragraph, Sparkline};

/// The moving average window the charts draw.
pub const WINDOW: usize = 100;

fn moving_average(values: &[f64], window: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(values.len());
    let mut sum = 0.0;
    for (i, v) in values.iter().enumerate() {
        sum += v;
        if i >= window {
            sum -= values[i - window];
        }
        out.push(sum / (i + 1).min(window) as f64);
    }
    out
}

/// The chart's numbers in words, as many as fit in `width`, whole: the average and the
/// goal first, then the success rate, the last return and the loss (a part that does not
/// fit is left out, never cut in the middle).
fn summary_line(snap: &Snapshot, th: &Theme, width: u16) -> Line<'static> {
    let mut parts = vec![format!(
        "avg100 {}",
        snap.mean_return_100.map_or("–".to_string(), format_number)
    )];
    if let Some(t) = snap.reward_threshold {
        parts.push(format!("goal {}", format_number(t)));
    }
    if let Some(rate) = snap.success_rate_100 {
        parts.push(format!("{:.0}% success", rate * 100.0));
    }
    parts.push(format!(
        "last {}",
        snap.returns.last().map_or("–".to_string(), |r| format_number(*r))
    ));
    if let Some(l) = snap.losses.last() {
        parts.push(format!("loss {}", format_number(*l)));
    }
    let mut shown: Vec<String> = Vec::new();
    for part in parts {
        let len: usize = shown.iter().map(|p| p.chars().count() + 3).sum::<usize>() + part.chars().count();
        if len <= usize::from(width) || shown.is_empty() {
            shown.push(part);
        }
    }
    Line::styled(th.text(&shown.join(" · ")), th.dim())
}

/// What the chart's marks mean, in words (colour is only a second cue).
fn legend_line(snap: &Snapshot) -> Line<'static> {
    let mut parts = vec!["dots: returns", "curve: avg100"];
    if snap.reward_threshold.is_some() {
        parts.push("flat line: goal (solved)");
    }
    if !snap.marks.is_empty() {
        parts.push("upright: an edit");
    }
    let solved;
    if let Some(episode) = snap.solved_at {
        solved = format!("dotted upright: solved at ep {episode}");
        parts.push(&solved);
    }
    Line::raw(parts.join(" · "))
}

pub(super) fn render(frame: &mut Frame, area: Rect, snap: &Snapshot, th: &Theme) {
    let title = if let Some(p) = &snap.planner {
        format!(
            " Sweeps: {} · Δ {} ",
            p.sweeps,
            p.delta.map_or("–".into(), format_number)
        )
    } else {
        format!(
            " Episode returns · {} ",
            crate::app::count(snap.episodes as u64, "episode")
        )
    };
    let b = block(th.text(&title), th);
    let inner = b.inner(area);
    frame.render_widget(b, area);
    if inner.height == 0 || inner.width < 4 {
        return;
    }
    if snap.planner.is_some() {
        let lines = vec![
            Line::raw(th.text(
                "A planner sweeps the whole table: every state's value is backed up from its neighbours'.",
            )),
            Line::styled("n: one sweep · Space: sweep until Δ < θ", th.dim()),
        ];
        frame.render_widget(
            Paragraph::new(lines).wrap(ratatui::widgets::Wrap { trim: true }),
            inner,
        );
        return;
    }
    if snap.returns.is_empty() {
        frame.render_widget(
            Paragraph::new(vec![
                Line::styled("no finished episode yet", th.dim()),
                Line::styled("Space runs training", th.dim()),
            ]),
            inner,
        );
        return;
    }
    let [plot, info] = Layout::vertical([Constraint::Min(1), Constraint::Length(1)]).areas(inner);
    frame.render_widget(Paragraph::new(summary_line(snap, th, info.width)), info);
    if plot.height >= 6 && plot.width >= 30 && !th.ascii {
        let extra = if plot.height >= 12 { 3 } else { 0 };
        let legend = u16::from(plot.height >= 9);
        let [main, legend_area, lengths] = Layout::vertical([
            Constraint::Min(4),
            Constraint::Length(legend),
            Constraint::Length(extra),
        ])
        .areas(plot);
        render_chart(frame, main, snap, th);
        if legend > 0 {
            frame.render_widget(Paragraph::new(legend_line(snap)).style(th.dim()), legend_area);
        }
        if extra > 0 {
            render_lengths(frame, lengths, snap, th);
        }
    } else {
        render_sparkline(frame, plot, snap, th);
    }
}

fn render_sparkline(frame: &mut Frame, area: Rect, snap: &Snapshot, th: &Theme) {
    let n = area.width as usize;
    let tail = &snap.returns[snap.returns.len().saturating_sub(n)..];
    let lo = tail.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = tail.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let span = (hi - lo).max(1e-9);
    let data: Vec<u64> = tail
        .iter()
        .map(|r| 1 + ((r - lo) / span * 100.0).round() as u64)
        .collect();
    let mut spark = Sparkline::default().data(&data).max(101);
    if th.ascii {
        spark = spark.bar_set(symbols::bar::Set {
            full: "#",
            seven_eighths: "#",
            three_quarters: "=",
            five_eighths: "=",
            half: "-",
            three_eighths: "-",
            one_quarter: ".",
            one_eighth: ".",
            empty: " ",
        });
    }
    if th.color {
        spark = spark.style(Style::new().fg(Color::Green));
    }
    frame.render_widget(spark, area);
}

/// The returns chart's axes: episodes (whole numbers) across, returns and the goal up.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Bounds {
    x: [f64; 2],
    y: [f64; 2],
    /// The lowest and highest value drawn (returns and the goal), without the margin.
    data: [f64; 2],
}

fn bounds(snap: &Snapshot) -> Bounds {
    let x_lo = snap.history_start as f64;
    let x_hi = (x_lo + snap.returns.len() as f64 - 1.0).max(x_lo + 1.0);
    let mut y_lo = snap.returns.iter().copied().fold(f64::INFINITY, f64::min);
    let mut y_hi = snap.returns.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if let Some(t) = snap.reward_threshold {
        y_lo = y_lo.min(t);
        y_hi = y_hi.max(t);
    }
    // A flat run (every return 500) is drawn as a line in the middle, not on the frame's
    // edge where the axis hides it; otherwise a margin keeps the extremes off the edges.
    let span = y_hi - y_lo;
    let pad = if span < 1e-9 {
        1.0_f64.max(y_hi.abs() * 0.05)
    } else {
        span * 0.05
    };
    Bounds {
        x: [x_lo, x_hi],
        y: [y_lo - pad, y_hi + pad],
        data: [y_lo, y_hi],
    }
}

/// The chart's point sets: returns, their moving average, the goal line, the edits'
/// uprights and the solved stop's dotted upright.
struct Series {
    returns: Vec<(f64, f64)>,
    avg: Vec<(f64, f64)>,
    goal: Vec<(f64, f64)>,
    marks: Vec<Vec<(f64, f64)>>,
    solved: Vec<(f64, f64)>,
}

fn series(snap: &Snapshot, b: Bounds) -> Series {
    let start = snap.history_start as f64;
    let at = |(i, r): (usize, f64)| (start + i as f64, r);
    let [x_lo, x_hi] = b.x;
    let [y_lo, y_hi] = b.y;
    let upright = |x: f64| vec![(x, y_lo), (x, y_hi)];
    Series {
        returns: snap.returns.iter().copied().enumerate().map(at).collect(),
        avg: moving_average(&snap.returns, WINDOW)
            .into_iter()
            .enumerate()
            .map(at)
            .collect(),
        goal: snap
            .reward_threshold
            .map(|t| vec![(x_lo, t), (x_hi, t)])
            .unwrap_or_default(),
        marks: snap
            .marks
            .iter()
            .filter(|m| m.episode as f64 >= x_lo)
            .map(|m| upright(m.episode as f64))
            .collect(),
        // Dots, so that it reads apart from an edit's line without colour.
        solved: snap
            .solved_at
            .filter(|&e| e as f64 >= x_lo)
            .map(|e| {
                (0..=12)
                    .step_by(2)
                    .map(|i| (e as f64, y_lo + (y_hi - y_lo) * f64::from(i) / 12.0))
                    .collect()
            })
            .unwrap_or_default(),
    }
}

fn datasets<'a>(s: &'a Series, th: &Theme) -> Vec<Dataset<'a>> {
    let style = |c: Color| {
        if th.color {
            Style::new().fg(c)
        } else {
            Style::new()
        }
    };
    let line = |name: Option<String>, data: &'a [(f64, f64)], c: Color| {
        let d = Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(style(c))
            .data(data);
        match name {
            Some(n) => d.name(n),
            None => d,
        }
    };
    let points = |name: &'static str, marker: Marker, data: &'a [(f64, f64)], c: Color| {
        Dataset::default()
            .name(name)
            .marker(marker)
            .graph_type(GraphType::Scatter)
            .style(style(c))
            .data(data)
    };
    let mut out = vec![
        points("return", Marker::Braille, &s.returns, Color::Blue),
        line(Some(format!("avg{WINDOW}")), &s.avg, Color::Green),
    ];
    if !s.goal.is_empty() {
        out.push(line(Some("solved".into()), &s.goal, Color::Magenta));
    }
    for (i, m) in s.marks.iter().enumerate() {
        out.push(line((i == 0).then(|| "edit".to_string()), m, Color::Red));
    }
    if !s.solved.is_empty() {
        out.push(points("solved at", Marker::Dot, &s.solved, Color::Yellow));
    }
    out
}

/// An episode number on the x axis: whole, every digit (2719990 and 2720090 must not both
/// read 2.72e6).
fn episode_label(x: f64) -> String {
    format!("{}", x.round() as i64)
}

fn render_chart(frame: &mut Frame, area: Rect, snap: &Snapshot, th: &Theme) {
    let b = bounds(snap);
    let s = series(snap, b);
    // The labels sit at the axis's ends, so they are its bounds; a flat run is labelled
    // in the middle, where its line is.
    let [lo, hi] = b.data;
    let y_labels = if (hi - lo).abs() < 1e-9 {
        vec![Span::raw(""), Span::raw(format_number(lo)), Span::raw("")]
    } else {
        vec![Span::raw(format_number(b.y[0])), Span::raw(format_number(b.y[1]))]
    };
    let chart = Chart::new(datasets(&s, th))
        .x_axis(Axis::default().bounds(b.x).labels(vec![
            Span::raw(episode_label(b.x[0])),
            Span::raw(episode_label(b.x[1])),
        ]))
        .y_axis(Axis::default().bounds(b.y).labels(y_labels))
        .legend_position(None);
    frame.render_widget(chart, area);
}

fn render_lengths(frame: &mut Frame, area: Rect, snap: &Snapshot, th: &Theme) {
    let [label, spark] = Layout::vertical([Constraint::Length(1), Constraint::Min(1)]).areas(area);
    let last = snap.lengths.last().copied().unwrap_or(0.0);
    let mut text = format!("episode lengths (last {})", format_number(last));
    if !snap.losses.is_empty() {
        text.push_str(&format!(
            " · loss {}",
            format_number(*snap.losses.last().unwrap_or(&0.0))
        ));
    }
    frame.render_widget(Paragraph::new(Line::styled(text, th.dim())), label);
    let n = spark.width as usize;
    let data: Vec<u64> = snap.lengths[snap.lengths.len().saturating_sub(n)..]
        .iter()
        .map(|l| *l as u64)
        .collect();
    frame.render_widget(Sparkline::default().data(&data), spark);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moving_average_uses_the_window() {
        assert_eq!(moving_average(&[1.0, 3.0, 5.0], 2), vec![1.0, 2.0, 4.0]);
    }

    #[test]
    fn episode_labels_keep_every_digit() {
        assert_eq!(episode_label(2_719_990.0), "2719990");
        assert_eq!(episode_label(2_720_090.0), "2720090");
    }

    /// The returns chart of `snap` drawn at 60x12, without colour.
    fn drawn(snap: &Snapshot) -> ratatui::buffer::Buffer {
        let mut terminal = ratatui::Terminal::new(ratatui::backend::TestBackend::new(60, 12)).unwrap();
        let th = Theme {
            color: false,
            ascii: false,
        };
        terminal.draw(|f| render_chart(f, f.area(), snap, &th)).unwrap();
        terminal.backend().buffer().clone()
    }

    /// Issue 17, bug 6: after 2.72 million episodes the axis's two ends must read as two
    /// numbers (they read "2.72e6 … 2.72e6"). The chart has no log scale: the y axis is
    /// linear, its labels the plain bounds, so nothing needs a "log" label.
    #[test]
    fn after_long_training_the_axis_ends_are_distinct_whole_numbers() {
        let snap = Snapshot {
            history_start: 2_719_990,
            returns: (0..600).map(|i| f64::from(i % 7)).collect(),
            ..Snapshot::default()
        };
        let buffer = drawn(&snap);
        let text: String = (0..12)
            .map(|y| {
                (0..60)
                    .map(|x| buffer[(x, y)].symbol().to_string())
                    .collect::<String>()
                    + "\n"
            })
            .collect();
        assert!(text.contains("2719990") && text.contains("2720589"), "{text}");
        assert!(!text.contains("e6"), "{text}");
    }

    #[test]
    fn a_flat_run_is_a_line_inside_the_frame() {
        let snap = Snapshot {
            returns: vec![500.0; 300],
            reward_threshold: Some(500.0),
            ..Snapshot::default()
        };
        let b = bounds(&snap);
        assert!(b.y[0] < 500.0 && 500.0 < b.y[1], "{b:?}");
        // Drawn: the braille line's cells are on screen, away from the top and bottom rows.
        let buffer = drawn(&snap);
        let rows_with_dots: Vec<u16> = (0..12)
            .filter(|&y| {
                (0..60).any(|x| {
                    buffer[(x, y)]
                        .symbol()
                        .chars()
                        .any(|c| ('\u{2801}'..='\u{28ff}').contains(&c))
                })
            })
            .collect();
        assert!(!rows_with_dots.is_empty(), "no line drawn");
        assert!(
            rows_with_dots.iter().all(|&y| y > 0 && y < 10),
            "{rows_with_dots:?}"
        );
    }
}
