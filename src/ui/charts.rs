//! The streaming charts: episode returns with their moving average and the "solved" line,
//! a marker where a hyperparameter changed; episode lengths and loss when there is room.
//! Small panels get sparklines and the numbers in words.

use super::{Theme, block};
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

fn summary_line(snap: &Snapshot, th: &Theme) -> Line<'static> {
    let mut parts = vec![
        format!(
            "last {}",
            snap.returns.last().map_or("–".to_string(), |r| format_number(*r))
        ),
        format!(
            "avg100 {}",
            snap.mean_return_100.map_or("–".to_string(), format_number)
        ),
    ];
    if let Some(rate) = snap.success_rate_100 {
        parts.push(format!("{:.0}% success", rate * 100.0));
    }
    if let Some(t) = snap.reward_threshold {
        parts.push(format!("goal {}", format_number(t)));
    }
    if let Some(l) = snap.losses.last() {
        parts.push(format!("loss {}", format_number(*l)));
    }
    Line::styled(th.text(&parts.join(" · ")), th.dim())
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
        format!(" Episode returns · {} episodes ", snap.episodes)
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
    frame.render_widget(Paragraph::new(summary_line(snap, th)), info);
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

fn render_chart(frame: &mut Frame, area: Rect, snap: &Snapshot, th: &Theme) {
    let start = snap.history_start as f64;
    let returns: Vec<(f64, f64)> = snap
        .returns
        .iter()
        .enumerate()
        .map(|(i, r)| (start + i as f64, *r))
        .collect();
    let avg: Vec<(f64, f64)> = moving_average(&snap.returns, WINDOW)
        .into_iter()
        .enumerate()
        .map(|(i, r)| (start + i as f64, r))
        .collect();
    let x_lo = start;
    let x_hi = (start + snap.returns.len() as f64 - 1.0).max(x_lo + 1.0);
    let mut y_lo = snap.returns.iter().copied().fold(f64::INFINITY, f64::min);
    let mut y_hi = snap.returns.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if let Some(t) = snap.reward_threshold {
        y_lo = y_lo.min(t);
        y_hi = y_hi.max(t);
    }
    if y_hi - y_lo < 1e-9 {
        y_hi = y_lo + 1.0;
    }
    let solved: Vec<(f64, f64)> = snap
        .reward_threshold
        .map(|t| vec![(x_lo, t), (x_hi, t)])
        .unwrap_or_default();
    let marks: Vec<Vec<(f64, f64)>> = snap
        .marks
        .iter()
        .filter(|m| m.episode as f64 >= x_lo)
        .map(|m| vec![(m.episode as f64, y_lo), (m.episode as f64, y_hi)])
        .collect();
    // The episode the solved check stopped at: a dotted upright (dots, so it reads apart
    // from an edit's line without colour).
    let solved_mark: Vec<(f64, f64)> = snap
        .solved_at
        .filter(|&e| e as f64 >= x_lo)
        .map(|e| {
            let steps = 12;
            (0..=steps)
                .step_by(2)
                .map(|i| (e as f64, y_lo + (y_hi - y_lo) * i as f64 / steps as f64))
                .collect()
        })
        .unwrap_or_default();
    let style = |c: Color| {
        if th.color {
            Style::new().fg(c)
        } else {
            Style::new()
        }
    };
    let mut datasets = vec![
        Dataset::default()
            .name("return")
            .marker(Marker::Braille)
            .graph_type(GraphType::Scatter)
            .style(style(Color::Blue))
            .data(&returns),
        Dataset::default()
            .name(format!("avg{WINDOW}"))
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(style(Color::Green))
            .data(&avg),
    ];
    if !solved.is_empty() {
        datasets.push(
            Dataset::default()
                .name("solved")
                .marker(Marker::Braille)
                .graph_type(GraphType::Line)
                .style(style(Color::Magenta))
                .data(&solved),
        );
    }
    for (i, m) in marks.iter().enumerate() {
        let mut d = Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(style(Color::Red))
            .data(m);
        if i == 0 {
            d = d.name("edit");
        }
        datasets.push(d);
    }
    if !solved_mark.is_empty() {
        datasets.push(
            Dataset::default()
                .name("solved at")
                .marker(Marker::Dot)
                .graph_type(GraphType::Scatter)
                .style(style(Color::Yellow))
                .data(&solved_mark),
        );
    }
    let label = |x: f64| Span::raw(format_number(x));
    let chart = Chart::new(datasets)
        .x_axis(
            Axis::default()
                .bounds([x_lo, x_hi])
                .labels(vec![label(x_lo), label(x_hi)]),
        )
        .y_axis(
            Axis::default()
                .bounds([y_lo, y_hi])
                .labels(vec![label(y_lo), label(y_hi)]),
        )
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
}
