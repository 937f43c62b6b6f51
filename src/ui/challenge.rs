//! The challenge window and the hints window. Neither cuts a line: they are drawn with
//! the one scrolled text ([`super::scroll`]), so what does not fit scrolls (↑↓, PgUp PgDn)
//! with "↓ N more" on the border, and their keys stay on the bottom border.

use super::layout::centered;
use super::reflow::paragraphs;
use super::widgets::{block, popup};
use super::{Theme, scroll};
use crate::app::format_number;
use crate::app::{App, Goal, LessonState};
use crate::lesson::Challenge;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};

/// The challenge window's widest.
const WIDTH: u16 = 76;

pub(super) fn render_challenge(frame: &mut Frame, area: Rect, app: &App, th: &Theme) {
    let Some(lesson) = app.lesson.as_ref() else {
        return;
    };
    let Some(challenge) = lesson.current_challenge() else {
        return;
    };
    let mut body = Vec::new();
    // While a prediction is on screen its numbers need the room: the description was
    // read when the challenge opened.
    if lesson.challenge.question.is_none() {
        body.extend(paragraphs(&challenge.description, th));
        body.push(Line::raw(""));
    }
    body.extend(goal_lines(lesson, challenge, th));
    body.extend(message_lines(lesson, th));
    render_scrolled(frame, area, app, lesson, challenge, body, th);
}

/// The challenge window: its body scrolled to fit, its key line on the bottom border.
fn render_scrolled(
    frame: &mut Frame,
    area: Rect,
    app: &App,
    lesson: &LessonState,
    challenge: &Challenge,
    body: Vec<Line<'static>>,
    th: &Theme,
) {
    let footer = key_line(lesson, challenge, th);
    render_window(frame, area, app, (WIDTH, title(lesson, th)), body, footer, th);
}

/// A popup at most `width` columns wide and as tall as `body` needs (or the screen), the
/// body scrolled by the overlay's position, `footer` on the bottom border.
fn render_window(
    frame: &mut Frame,
    area: Rect,
    app: &App,
    (width, title): (u16, String),
    body: Vec<Line<'static>>,
    footer: Line<'static>,
    th: &Theme,
) {
    let rect = centered(area, width, scroll::popup_height(&body, width).min(area.height));
    popup(frame, rect);
    scroll::render(
        frame,
        rect,
        block(title, th).border_style(th.focused_border()),
        scroll::Scrolled {
            lines: &body,
            scroll: app.overlay_scroll,
            limit: &app.overlay_limit,
            keys: &scroll::ARROWS,
            footer: Some(footer),
        },
        th,
    );
}

/// " Challenge 2 of 3 ★ passed ".
fn title(lesson: &LessonState, th: &Theme) -> String {
    let n = lesson.lesson.challenges.len();
    let which = if n > 1 {
        format!(" {} of {n}", lesson.challenge.index + 1)
    } else {
        String::new()
    };
    if lesson.challenge.passed {
        format!(" Challenge{which} {} passed ", th.star_mark())
    } else {
        format!(" Challenge{which} ")
    }
}

/// The keys, short enough to share the border with the scroll mark: "H hint 1/3 · ← →
/// challenges · Esc close".
fn key_line(lesson: &LessonState, challenge: &Challenge, th: &Theme) -> Line<'static> {
    let mut parts = vec![format!(
        " H hint {}/{}",
        lesson.challenge.hints_shown,
        challenge.hints.len()
    )];
    if lesson.lesson.challenges.len() > 1 {
        parts.push(th.text("← → challenges"));
    }
    parts.push("Esc close ".to_string());
    Line::styled(parts.join(" · "), th.dim())
}

/// What the goal asks, and the box or the progress for it.
fn goal_lines(lesson: &LessonState, challenge: &Challenge, th: &Theme) -> Vec<Line<'static>> {
    match &challenge.goal {
        Goal::Evaluate { .. } | Goal::Fix { .. } => evaluate_lines(lesson, &challenge.goal, th),
        Goal::Predict { count, .. } => predict_lines(lesson, count.unwrap_or(1), th),
        Goal::Choose { options } => {
            let mut lines: Vec<Line<'static>> = options
                .iter()
                .enumerate()
                .map(|(i, o)| {
                    let style = if lesson.challenge.chosen == Some(i) {
                        th.selected()
                    } else {
                        Style::default()
                    };
                    Line::styled(th.text(&format!("{}. {}", i + 1, o.text)), style)
                })
                .collect();
            lines.push(input_line("Your choice: ", &lesson.challenge.answer, th));
            lines.push(Line::styled("type the option's number, Enter checks", th.key()));
            lines
        }
        Goal::Answer { .. } => vec![
            input_line("Your answer: ", &lesson.challenge.answer, th),
            Line::styled("type a number, Enter checks", th.key()),
        ],
        Goal::Policy { parts } => {
            let mut lines: Vec<Line<'static>> = parts
                .iter()
                .enumerate()
                .map(|(i, part)| {
                    let held = lesson.challenge.parts_held.get(i).copied().unwrap_or(false);
                    let mark = if held { th.done_mark() } else { " " };
                    Line::raw(format!("[{mark}] {}", th.text(&part.description)))
                })
                .collect();
            lines.push(Line::styled(
                "Change the settings (Tab), then let the planner converge (Space).",
                th.dim(),
            ));
            lines
        }
    }
}

fn input_line(label: &'static str, typed: &str, th: &Theme) -> Line<'static> {
    Line::from(vec![
        Span::raw(label),
        Span::styled(format!("{typed}_"), th.selected()),
    ])
}

/// An `evaluate` or `fix` goal: what passes, the budget used, the last grading's seeds.
fn evaluate_lines(lesson: &LessonState, goal: &Goal, th: &Theme) -> Vec<Line<'static>> {
    let (Goal::Evaluate {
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
    }) = goal
    else {
        return Vec::new();
    };
    let budget = goal.budget();
    let on = match goal.seed_grading() {
        Some(g) => format!(
            " on {} of {} fresh seeds, each trained {} with your settings",
            g.required,
            g.seeds,
            crate::app::count(g.budget as u64, "episode")
        ),
        None => format!(
            " (fixed seeds){}",
            budget.map_or(String::new(), |m| {
                format!(", within {}", crate::app::count(m as u64, "training episode"))
            })
        ),
    };
    let mut lines = vec![
        Line::raw(th.text(&format!(
            "Goal: greedy {metric} ≥ {threshold} over {} evaluation episodes{on}.",
            eval_episodes.unwrap_or(100),
        ))),
        Line::raw(match budget {
            Some(b) if lesson.snapshot.episodes > b => format!(
                "Trained so far: episode {} / {b}, over the budget: r resets the agent.",
                lesson.snapshot.episodes
            ),
            Some(b) => format!("Trained so far: episode {} / {b}.", lesson.snapshot.episodes),
            None => format!(
                "Trained so far: {}.",
                crate::app::count(lesson.snapshot.episodes as u64, "episode")
            ),
        }),
    ];
    // One wrapped line for all the seeds, so that ten of them fit 80x24.
    if !lesson.challenge.seed_lines.is_empty() {
        lines.push(Line::styled(
            th.text(&lesson.challenge.seed_lines.join(" · ")),
            th.dim(),
        ));
    }
    lines.push(Line::raw(""));
    lines.push(Line::styled("Enter: grade now", th.key()));
    lines
}

/// A `predict` question: what is known, the box for the number, and once answered the
/// worked computation with the student's number beside the real one.
fn predict_lines(lesson: &LessonState, count: usize, th: &Theme) -> Vec<Line<'static>> {
    let state = &lesson.challenge;
    let mut lines = vec![Line::raw(format!("Right in a row: {} of {count}", state.streak))];
    let Some(q) = &state.question else {
        lines.push(Line::styled(
            "Enter: let the agent make its next update, unseen",
            th.key(),
        ));
        return lines;
    };
    lines.push(Line::styled(th.text(&q.formula), th.accent()));
    match q.typed {
        None => {
            lines.extend(q.givens.iter().map(|g| Line::raw(th.text(g))));
            lines.push(Line::from(vec![
                Span::raw(th.text(&format!("{} = ", q.symbol))),
                Span::styled(format!("{}_", state.answer), th.selected()),
            ]));
            lines.push(Line::styled("type your prediction, Enter checks", th.key()));
        }
        // Answered: the worked computation replaces the givens (it repeats them with
        // their numbers).
        Some((x, right)) => {
            lines.extend(q.worked.iter().map(|w| Line::styled(th.text(w), th.dim())));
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
    lines
}

/// The last grade's message, green once passed.
fn message_lines(lesson: &LessonState, th: &Theme) -> Vec<Line<'static>> {
    let Some(m) = &lesson.challenge.message else {
        return Vec::new();
    };
    let style = if lesson.challenge.passed {
        th.good()
    } else {
        th.warn()
    };
    let mut lines = vec![Line::raw("")];
    lines.extend(paragraphs(m, th).into_iter().map(|l| l.style(style)));
    lines
}

pub(super) fn render_hints(frame: &mut Frame, area: Rect, app: &App, th: &Theme) {
    let Some(lesson) = app.lesson.as_ref() else {
        return;
    };
    let hints = lesson.current_challenge().map_or(&[][..], |c| c.hints.as_slice());
    let mut lines = Vec::new();
    if hints.is_empty() {
        lines.push(Line::raw("This challenge has no hints."));
    }
    for (i, h) in hints.iter().take(lesson.challenge.hints_shown).enumerate() {
        if i > 0 {
            lines.push(Line::raw(""));
        }
        lines.push(Line::styled(format!("Hint {}", i + 1), th.title()));
        lines.extend(paragraphs(h, th));
    }
    let more = hints.len().saturating_sub(lesson.challenge.hints_shown);
    let footer = Line::styled(
        if more > 0 {
            format!(" H another hint ({more} more) · any other key closes ")
        } else {
            " any other key closes ".to_string()
        },
        th.dim(),
    );
    render_window(frame, area, app, (72, " Hints ".to_string()), lines, footer, th);
}
