//! Popups over the screen: help and the update microscope (the challenge and hints
//! windows are in `challenge.rs`).

use super::layout::centered;
use super::widgets::{block, num, popup};
use super::{Theme, scroll};
use crate::app::App;
use crate::app::format_number;
use crate::app::keymap;
use crate::train::snapshot::{BackupExplanation, Explanation};
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};

/// The key help: its sections in two columns when the screen has room for both whole, else
/// in one, wrapped; what does not fit scrolls, with the "more" mark on the border.
pub(super) fn render_help(frame: &mut Frame, area: Rect, scroll: u16, th: &Theme) {
    let key_w = 14;
    let sections: Vec<Vec<Line<'static>>> = keymap::help_sections()
        .iter()
        .map(|(title, keys)| {
            let mut lines = vec![Line::styled(th.text(title), th.title())];
            lines.extend(keys.iter().map(|(k, what)| {
                Line::from(vec![
                    Span::styled(format!("  {:<key_w$}", th.text(k)), th.key()),
                    Span::raw(th.text(what)),
                ])
            }));
            lines
        })
        .collect();
    let column_w = sections.iter().flatten().map(Line::width).max().unwrap_or(0) as u16 + 2;
    // The first two sections (everywhere, the menu) on the left, the rest on the right.
    let two_columns = 2 * column_w + 2 <= area.width;
    let stack = |parts: &[Vec<Line<'static>>]| -> Vec<Line<'static>> {
        let mut out: Vec<Line<'static>> = Vec::new();
        for part in parts {
            if !out.is_empty() {
                out.push(Line::raw(""));
            }
            out.extend(part.iter().cloned());
        }
        out
    };
    let lines = if two_columns {
        let split = sections.len().min(2);
        let (left, right) = (stack(&sections[..split]), stack(&sections[split..]));
        (0..left.len().max(right.len()))
            .map(|i| {
                let mut spans = left.get(i).map_or_else(Vec::new, |l| l.spans.clone());
                let used: usize = spans.iter().map(Span::width).sum();
                spans.push(Span::raw(" ".repeat(usize::from(column_w).saturating_sub(used))));
                spans.extend(right.get(i).map_or_else(Vec::new, |l| l.spans.clone()));
                Line::from(spans)
            })
            .collect()
    } else {
        stack(&sections)
    };
    let width = if two_columns {
        2 * column_w + 2
    } else {
        column_w.max(40) + 2
    };
    let rect = centered(area, width, u16::try_from(lines.len() + 2).unwrap_or(u16::MAX));
    popup(frame, rect);
    let b = block(th.text(" Keys (↑↓ scroll, any other key closes) "), th);
    let limit = crate::app::ScrollLimit::default();
    let text = scroll::Scrolled {
        lines: &lines,
        scroll,
        limit: &limit,
        keys: &scroll::ARROWS,
        footer: None,
    };
    scroll::render(frame, rect, b, text, th);
}

fn explanation_lines(e: &Explanation, th: &Theme) -> Vec<Line<'static>> {
    let mut lines = vec![
        Line::styled(th.text(&e.formula), th.title()),
        Line::raw(""),
        Line::styled(th.text(&e.substituted), th.accent()),
        Line::raw(""),
    ];
    let sym_w = super::widgets::widest(e.terms.iter().map(|t| t.symbol.as_str()))
        .unwrap_or(1)
        .min(16);
    for t in &e.terms {
        lines.push(Line::from(vec![
            Span::styled(format!("  {:<sym_w$}", th.text(&t.symbol)), th.key()),
            Span::raw(format!(" = {}   ", num(t.value, 9))),
            Span::styled(th.text(&t.meaning), th.dim()),
        ]));
    }
    if !e.notes.is_empty() {
        lines.push(Line::raw(""));
        for n in &e.notes {
            lines.push(Line::raw(format!("{} {}", th.bullet(), th.text(n))));
        }
    }
    if let Some((s, a)) = e.cell_written {
        let read: Vec<String> = e.cells_read.iter().map(|(s, a)| format!("({s},{a})")).collect();
        lines.push(Line::raw(""));
        lines.push(Line::styled(
            format!(
                "wrote ({s},{a}); read {}",
                if read.is_empty() {
                    "–".into()
                } else {
                    read.join(" ")
                }
            ),
            th.dim(),
        ));
    }
    lines
}

fn backup_lines(b: &BackupExplanation, names: &[&str], th: &Theme) -> Vec<Line<'static>> {
    let mut lines = vec![
        Line::styled(th.text(&b.formula), th.title()),
        Line::raw(format!(
            "V({}) now {} · next sweep writes {} · γ {}",
            b.state,
            format_number(b.current_value),
            format_number(b.new_value),
            format_number(b.gamma)
        )),
        Line::raw(""),
    ];
    for (ab, text) in b.actions.iter().zip(&b.substituted) {
        let name = names.get(ab.action).copied().unwrap_or("?");
        let weight = if ab.weight > 0.0 {
            format!(" (weight {})", format_number(ab.weight))
        } else {
            String::new()
        };
        let style = if ab.weight > 0.0 { th.accent() } else { th.plain() };
        lines.push(Line::styled(th.text(&format!("{name:<6} {text}{weight}")), style));
    }
    if let Some(last) = b.substituted.get(b.actions.len()) {
        lines.push(Line::raw(""));
        lines.push(Line::styled(th.text(last), th.good()));
    }
    lines
}

pub(super) fn render_microscope(frame: &mut Frame, area: Rect, app: &App, th: &Theme) {
    let Some((title, body)) = microscope_text(app, th) else {
        return;
    };
    let width = area.width.saturating_sub(8).min(100);
    let height = scroll::popup_height(&body, width).min(area.height.saturating_sub(2));
    let rect = centered(area, width, height);
    popup(frame, rect);
    draw_microscope(frame, rect, app, title, &body, th);
}

/// The microscope docked in `rect` beside the page (large screens), not over it.
pub(super) fn render_microscope_docked(frame: &mut Frame, rect: Rect, app: &App, th: &Theme) {
    if let Some((title, body)) = microscope_text(app, th) {
        draw_microscope(frame, rect, app, title, &body, th);
    }
}

fn draw_microscope(
    frame: &mut Frame,
    rect: Rect,
    app: &App,
    title: String,
    body: &[Line<'static>],
    th: &Theme,
) {
    let planner = app.lesson.as_ref().is_some_and(|l| l.snapshot.planner.is_some());
    // On planner pages the arrows choose the state, so PgUp/PgDn scroll.
    let keys = if planner {
        &scroll::PAGE_KEYS
    } else {
        &scroll::ARROWS
    };
    scroll::render(
        frame,
        rect,
        block(th.text(&title), th).border_style(th.focused_border()),
        scroll::Scrolled {
            lines: body,
            scroll: app.overlay_scroll,
            limit: &app.overlay_limit,
            keys,
            footer: None,
        },
        th,
    );
}

/// The microscope's title and lines: the last update (or backup) with its numbers.
fn microscope_text(app: &App, th: &Theme) -> Option<(String, Vec<Line<'static>>)> {
    let lesson = app.lesson.as_ref()?;
    let snap = &lesson.snapshot;
    let (title, body) = if let Some(p) = &snap.planner {
        // The state whose backup the body explains, so title and body name the same one.
        let state = p.backup.as_ref().map_or(lesson.cursor, |b| b.state);
        let title = format!(
            " Update microscope · sweep {} · state {state} (arrows choose) ",
            p.sweeps
        );
        let mut body = vec![Line::styled(
            format!(
                "Δ of the last sweep: {} · greedy action changed in {} state{}",
                p.delta.map_or("–".to_string(), format_number),
                p.changed.len(),
                if p.changed.len() == 1 { "" } else { "s" }
            ),
            th.dim(),
        )];
        body.push(Line::raw(""));
        match &p.backup {
            Some(b) => body.extend(backup_lines(b, &snap.action_names, th)),
            None => body.push(Line::raw("press n to sweep")),
        }
        (title, body)
    } else {
        let title = format!(" Update microscope · step {} ", snap.total_steps);
        let mut body = Vec::new();
        if let (Some(a), Some(r)) = (snap.last_action, snap.last_reward) {
            let name = snap.action_names.get(a).copied().unwrap_or("?");
            body.push(Line::styled(
                format!("action {a} ({name}), reward {}", format_number(r)),
                th.dim(),
            ));
            body.push(Line::raw(""));
        }
        match &snap.explanation {
            Some(e) => body.extend(explanation_lines(e, th)),
            None => body.push(Line::raw(match snap.agent_kind.as_deref() {
                Some("random") => "The random agent learns nothing: there is no update to show.",
                _ => "No update yet: press n to take a step.",
            })),
        }
        (title, body)
    };
    let mut body = body;
    body.push(Line::raw(""));
    body.push(Line::styled("n another step · Esc close", th.dim()));
    Some((title, body))
}
