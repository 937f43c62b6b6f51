//! The lesson menu: the lessons in order with progress marks, a description pane, keys.

use super::Theme;
use super::reflow::paragraphs;
use super::widgets::{block, keys_line};
use crate::app::App;
use crate::app::Goal;
use crate::app::keymap::{self, KeyBar};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

pub(super) fn render(frame: &mut Frame, area: Rect, app: &App, th: &Theme) {
    // The notice whole (it names a file: the path must not be cut), at most half the screen.
    let notice_lines: Vec<Line<'static>> = app
        .notice
        .as_ref()
        .map(|text| {
            super::scroll::wrap(
                &[Line::styled(th.text(text), th.warn())],
                area.width.saturating_sub(2),
            )
        })
        .unwrap_or_default();
    let notice_h = if notice_lines.is_empty() {
        0
    } else {
        (notice_lines.len() as u16 + 2).min(area.height / 2)
    };
    let [header, notice, body, keys] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Length(notice_h),
        Constraint::Min(5),
        Constraint::Length(1),
    ])
    .areas(area);
    frame.render_widget(
        Paragraph::new(Line::from(vec![
            Span::styled(" rltutor ", th.title()),
            Span::raw(th.text("— reinforcement learning, one lesson at a time")),
        ])),
        header,
    );
    if !notice_lines.is_empty() {
        frame.render_widget(Paragraph::new(notice_lines).block(block(" Notice ", th)), notice);
    }
    let list_w = (body.width * 45 / 100).clamp(34, 60);
    let [list, desc] = Layout::horizontal([Constraint::Length(list_w), Constraint::Min(20)]).areas(body);
    render_list(frame, list, app, th);
    render_description(frame, desc, app, th);
    frame.render_widget(
        Paragraph::new(keys_line(
            &keymap::key_bar(KeyBar::Menu, th.ascii),
            th,
            keys.width,
        )),
        keys,
    );
}

fn render_list(frame: &mut Frame, area: Rect, app: &App, th: &Theme) {
    let inner_h = area.height.saturating_sub(2) as usize;
    let inner_w = area.width.saturating_sub(2) as usize;
    // With room, each lesson shows its progress and its summary under its title.
    let per = if inner_h > app.lessons.len() * 3 { 3 } else { 1 };
    let shown = (inner_h / per).max(1);
    // Keep the selection in view.
    let first = app.menu_selected.saturating_sub(shown.saturating_sub(1));
    let mut lines = Vec::new();
    for (i, lesson) in app.lessons.iter().enumerate().skip(first).take(shown) {
        let marks = app.progress.for_lesson(lesson);
        let done = if marks.done { th.done_mark() } else { " " };
        let star = if marks.all_passed(lesson.challenges.len()) {
            th.star_mark()
        } else {
            " "
        };
        let pointer = if i == app.menu_selected { th.pointer() } else { " " };
        let text = format!("{pointer}{done}{star} {:>2}. {}", i + 1, th.text(&lesson.title));
        let style = if i == app.menu_selected {
            th.selected()
        } else {
            th.plain()
        };
        lines.push(Line::styled(text, style));
        if per == 3 {
            let pages = lesson.pages.len();
            let read = match marks.furthest_page {
                _ if marks.done => format!("done, {pages} pages"),
                Some(p) => format!("read {} of {pages} pages", (p + 1).min(pages)),
                None => format!("not started, {pages} pages"),
            };
            let n = lesson.challenges.len();
            let challenge = match marks.passed_count(n) {
                _ if n == 0 => "no challenge".to_string(),
                k if k == n && n == 1 => "challenge passed".to_string(),
                k if k == n => format!("all {n} challenges passed"),
                0 if n == 1 => "challenge open".to_string(),
                k => format!("{k} of {n} challenges passed"),
            };
            lines.push(Line::styled(format!("       {read} · {challenge}"), th.dim()));
            lines.push(Line::styled(
                format!(
                    "       {}",
                    first_words(&th.text(&lesson.summary), inner_w.saturating_sub(7))
                ),
                th.dim(),
            ));
        }
    }
    if app.lessons.is_empty() {
        lines.push(Line::raw("no lessons found"));
    }
    let legend = format!(" {} done  {} challenge passed ", th.done_mark(), th.star_mark());
    frame.render_widget(
        Paragraph::new(lines).block(block(" Lessons ", th).title_bottom(Line::styled(legend, th.dim()))),
        area,
    );
}

/// As many whole words of `text` as fit in `width` cells, with "…" when some are left out
/// (the description pane beside the list has the whole summary).
fn first_words(text: &str, width: usize) -> String {
    use unicode_width::UnicodeWidthStr;
    let text = text.split_whitespace().collect::<Vec<_>>().join(" ");
    if text.width() <= width {
        return text;
    }
    let mut out = String::new();
    for word in text.split(' ') {
        if out.width() + word.width() + 2 > width {
            break;
        }
        if !out.is_empty() {
            out.push(' ');
        }
        out.push_str(word);
    }
    out.push('…');
    out
}

fn render_description(frame: &mut Frame, area: Rect, app: &App, th: &Theme) {
    let Some(lesson) = app.lessons.get(app.menu_selected) else {
        frame.render_widget(block(" About ", th), area);
        return;
    };
    let setup = &lesson.setup;
    let what = match (&setup.agent, &setup.planner) {
        (_, Some(p)) => format!("{} on {}", p.method, setup.env),
        (Some(a), None) => format!("{} on {}", a.kind, setup.env),
        (None, None) => setup.env.clone(),
    };
    let mut lines = vec![Line::styled(th.text(&lesson.title), th.title()), Line::raw("")];
    lines.extend(paragraphs(&lesson.summary, th));
    lines.extend([
        Line::raw(""),
        Line::from(vec![Span::styled("Runs: ", th.dim()), Span::raw(what)]),
        Line::from(vec![
            Span::styled("Pages: ", th.dim()),
            Span::raw(lesson.pages.len().to_string()),
        ]),
    ]);
    let marks = app.progress.for_lesson(lesson);
    let n = lesson.challenges.len();
    for (i, challenge) in lesson.challenges.iter().enumerate() {
        let kind = match &challenge.goal {
            Goal::Evaluate { .. } => "train an agent that passes a greedy evaluation",
            Goal::Answer { .. } => "find a number",
            Goal::Policy { .. } => "find settings for a policy",
            Goal::Fix { .. } => "fix a setup that does not learn",
            Goal::Predict { .. } => "predict the next update's numbers",
            Goal::Choose { .. } => "choose the right answer",
        };
        lines.push(Line::raw(""));
        lines.push(Line::from(vec![
            Span::styled(
                if n > 1 {
                    format!("Challenge {} of {n}: ", i + 1)
                } else {
                    "Challenge: ".to_string()
                },
                th.accent(),
            ),
            Span::raw(kind),
            Span::raw(if marks.challenge(i).passed {
                " (passed)"
            } else {
                ""
            }),
        ]));
        // Several challenges: their kinds only, so that the menu fits.
        if n == 1 {
            lines.extend(paragraphs(&challenge.description, th));
        }
    }
    if let Some(furthest) = marks.furthest_page {
        lines.push(Line::raw(""));
        lines.push(Line::styled(
            format!(
                "You have read up to page {} of {}{}.",
                (furthest + 1).min(lesson.pages.len()),
                lesson.pages.len(),
                if marks.done { "; lesson done" } else { "" }
            ),
            th.dim(),
        ));
    }
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(block(" About this lesson ", th)),
        area,
    );
}
