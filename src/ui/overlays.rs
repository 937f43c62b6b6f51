//! Popups over the screen: help, the update microscope, the challenge, the hints.

use super::{Theme, block, centered, num, paragraphs, popup, scroll};
use crate::app::App;
use crate::app::Goal;
use crate::app::format_number;
use crate::app::keymap;
use crate::train::snapshot::{BackupExplanation, Explanation};
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

pub(super) fn render_help(frame: &mut Frame, area: Rect, scroll: u16, th: &Theme) {
    let two_columns = area.width >= 120;
    let mut columns: Vec<Vec<Line>> = vec![Vec::new(), Vec::new()];
    let key_w = 14;
    for (i, (title, keys)) in keymap::help_sections().iter().enumerate() {
        let col = if two_columns && i >= 2 { 1 } else { 0 };
        let lines = &mut columns[col];
        if !lines.is_empty() {
            lines.push(Line::raw(""));
        }
        lines.push(Line::styled(*title, th.title()));
        for (k, what) in keys.iter() {
            lines.push(Line::from(vec![
                Span::styled(format!("  {:<key_w$}", th.text(k)), th.key()),
                Span::raw(th.text(what)),
            ]));
        }
    }
    let height = columns.iter().map(|c| c.len()).max().unwrap_or(0) as u16 + 3;
    let width = if two_columns { 130 } else { 76 };
    let rect = centered(area, width, height);
    popup(frame, rect);
    let b = block(th.text(" Keys (↑↓ scroll, any other key closes) "), th);
    let inner = b.inner(rect);
    frame.render_widget(b, rect);
    if two_columns {
        let half = inner.width / 2;
        let left = Rect { width: half, ..inner };
        let right = Rect {
            x: inner.x + half,
            width: inner.width - half,
            ..inner
        };
        frame.render_widget(Paragraph::new(columns[0].clone()).scroll((scroll, 0)), left);
        frame.render_widget(Paragraph::new(columns[1].clone()).scroll((scroll, 0)), right);
    } else {
        frame.render_widget(Paragraph::new(columns[0].clone()).scroll((scroll, 0)), inner);
    }
}

fn explanation_lines(e: &Explanation, th: &Theme) -> Vec<Line<'static>> {
    let mut lines = vec![
        Line::styled(th.text(&e.formula), th.title()),
        Line::raw(""),
        Line::styled(th.text(&e.substituted), th.accent()),
        Line::raw(""),
    ];
    let sym_w = e
        .terms
        .iter()
        .map(|t| t.symbol.chars().count())
        .max()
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

pub(super) fn render_challenge(frame: &mut Frame, area: Rect, app: &App, th: &Theme) {
    let Some(lesson) = app.lesson.as_ref() else {
        return;
    };
    let Some(challenge) = lesson.lesson.challenge.as_ref() else {
        return;
    };
    // While a prediction is on screen its numbers need the room: the description was
    // read when the challenge opened.
    let mut lines = if lesson.challenge.question.is_some() {
        Vec::new()
    } else {
        let mut lines = paragraphs(&challenge.description, th);
        lines.push(Line::raw(""));
        lines
    };
    match &challenge.goal {
        Goal::Evaluate {
            metric,
            threshold,
            eval_episodes,
            ..
        }
        | Goal::Fix {
            metric,
            threshold,
            eval_episodes,
            ..
        } => {
            let seeds = challenge.goal.seed_grading();
            let budget = challenge.goal.budget();
            let on = match seeds {
                Some(g) => format!(
                    " on {} of {} fresh seeds, each trained {} episodes with your settings",
                    g.required, g.seeds, g.budget
                ),
                None => format!(
                    " (fixed seeds){}",
                    budget.map_or(String::new(), |m| format!(", within {m} training episodes"))
                ),
            };
            lines.push(Line::raw(th.text(&format!(
                "Goal: greedy {metric} ≥ {threshold} over {} evaluation episodes{on}.",
                eval_episodes.unwrap_or(100),
            ))));
            lines.push(Line::raw(match budget {
                Some(b) => format!("Trained so far: episode {} / {b}.", lesson.snapshot.episodes),
                None => format!(
                    "Trained so far: {}.",
                    crate::app::count(lesson.snapshot.episodes as u64, "episode")
                ),
            }));
            // One wrapped line for all the seeds, so that ten of them fit 80x24.
            if !lesson.challenge.seed_lines.is_empty() {
                lines.push(Line::styled(
                    th.text(&lesson.challenge.seed_lines.join(" · ")),
                    th.dim(),
                ));
            }
            lines.push(Line::raw(""));
            lines.push(Line::styled("Enter: grade now", th.key()));
        }
        Goal::Predict { count, .. } => {
            predict_lines(&mut lines, lesson, count.unwrap_or(1), th);
        }
        Goal::Choose { options } => {
            for (i, o) in options.iter().enumerate() {
                let style = if lesson.challenge.chosen == Some(i) {
                    th.selected()
                } else {
                    ratatui::style::Style::default()
                };
                lines.push(Line::styled(th.text(&format!("{}. {}", i + 1, o.text)), style));
            }
            lines.push(Line::from(vec![
                Span::raw("Your choice: "),
                Span::styled(format!("{}_", lesson.challenge.answer), th.selected()),
            ]));
            lines.push(Line::styled("type the option's number, Enter checks", th.key()));
        }
        Goal::Answer { .. } => {
            lines.push(Line::from(vec![
                Span::raw("Your answer: "),
                Span::styled(format!("{}_", lesson.challenge.answer), th.selected()),
            ]));
            lines.push(Line::styled("type a number, Enter checks", th.key()));
        }
        Goal::Policy { parts } => {
            for (i, part) in parts.iter().enumerate() {
                let held = lesson.challenge.parts_held.get(i).copied().unwrap_or(false);
                let mark = if held { th.done_mark() } else { " " };
                lines.push(Line::raw(format!("[{mark}] {}", th.text(&part.description))));
            }
            lines.push(Line::styled(
                "Change the settings (Tab), then let the planner converge (Space).",
                th.dim(),
            ));
        }
    }
    if let Some(m) = &lesson.challenge.message {
        lines.push(Line::raw(""));
        let style = if lesson.challenge.passed {
            th.good()
        } else {
            th.warn()
        };
        lines.extend(paragraphs(m, th).into_iter().map(|l| l.style(style)));
    }
    lines.push(Line::raw(""));
    lines.push(Line::styled(
        format!(
            "H hint ({} of {}) · Esc close",
            lesson.challenge.hints_shown,
            challenge.hints.len()
        ),
        th.dim(),
    ));
    let title = if lesson.challenge.passed {
        format!(" Challenge {} passed ", th.star_mark())
    } else {
        " Challenge ".to_string()
    };
    let rect = centered(area, 76, scroll::popup_height(&lines, 76).min(area.height));
    popup(frame, rect);
    scroll::render(
        frame,
        rect,
        block(title, th).border_style(th.focused_border()),
        scroll::Scrolled {
            lines: &lines,
            scroll: app.overlay_scroll,
            limit: &app.overlay_limit,
            keys: &scroll::ARROWS,
            footer: None,
        },
        th,
    );
}

/// A `predict` question: what is known, the box for the number, and once answered the
/// worked computation with the student's number beside the real one.
fn predict_lines(lines: &mut Vec<Line<'static>>, lesson: &crate::app::LessonState, count: usize, th: &Theme) {
    let state = &lesson.challenge;
    lines.push(Line::raw(format!("Right in a row: {} of {count}", state.streak)));
    match &state.question {
        None => {
            lines.push(Line::styled(
                "Enter: let the agent make its next update, unseen",
                th.key(),
            ));
        }
        Some(q) => {
            lines.push(Line::styled(th.text(&q.formula), th.accent()));
            match q.typed {
                None => {
                    for g in &q.givens {
                        lines.push(Line::raw(th.text(g)));
                    }
                    lines.push(Line::from(vec![
                        Span::raw(th.text(&format!("{} = ", q.symbol))),
                        Span::styled(format!("{}_", state.answer), th.selected()),
                    ]));
                    lines.push(Line::styled("type your prediction, Enter checks", th.key()));
                }
                // Answered: the worked computation replaces the givens (it repeats them
                // with their numbers), so that the popup fits 80x24.
                Some((x, right)) => {
                    for w in &q.worked {
                        lines.push(Line::styled(th.text(w), th.dim()));
                    }
                    let mark = if right { "right" } else { "wrong" };
                    lines.push(Line::raw(th.text(&format!(
                        "you: {} = {}   the update: {}   ({mark})",
                        q.symbol,
                        format_number(x),
                        format_number(q.value)
                    ))));
                    lines.push(Line::styled("Enter: the next update", th.key()));
                }
            }
        }
    }
}

pub(super) fn render_hints(frame: &mut Frame, area: Rect, app: &App, th: &Theme) {
    let Some(lesson) = app.lesson.as_ref() else {
        return;
    };
    let hints = lesson
        .lesson
        .challenge
        .as_ref()
        .map_or(&[][..], |c| c.hints.as_slice());
    let mut lines = Vec::new();
    if hints.is_empty() {
        lines.push(Line::raw("This lesson has no hints."));
    }
    for (i, h) in hints.iter().take(lesson.challenge.hints_shown).enumerate() {
        lines.push(Line::styled(format!("Hint {}", i + 1), th.title()));
        lines.extend(paragraphs(h, th));
        lines.push(Line::raw(""));
    }
    let more = hints.len().saturating_sub(lesson.challenge.hints_shown);
    lines.push(Line::styled(
        if more > 0 {
            format!("H another hint ({more} more) · any other key closes")
        } else {
            "any other key closes".to_string()
        },
        th.dim(),
    ));
    let rect = centered(area, 72, scroll::popup_height(&lines, 72).min(area.height));
    popup(frame, rect);
    scroll::render(
        frame,
        rect,
        block(" Hints ", th),
        scroll::Scrolled {
            lines: &lines,
            scroll: app.overlay_scroll,
            limit: &app.overlay_limit,
            keys: &scroll::ARROWS,
            footer: None,
        },
        th,
    );
}
