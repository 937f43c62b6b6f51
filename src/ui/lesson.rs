//! The lesson screen: the page's text (live numbers filled in), the environment, the
//! agent's view, the charts, the hyperparameter panel and a status line.

use super::{Theme, agent_view, block, charts, env_view, keys_line};
use crate::app::keymap::{self, KeyBar};
use crate::app::params::PanelRow;
use crate::app::{App, Focus, LessonState};
use crate::train::snapshot::{Speed, Status};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

pub(super) fn render(frame: &mut Frame, area: Rect, app: &App, th: &Theme) {
    let Some(lesson) = app.lesson.as_ref() else {
        return;
    };
    // A message gets a line of its own when it does not fit beside the status.
    let (status_text, message) = status_parts(lesson, th);
    let own_line = message
        .as_ref()
        .is_some_and(|m| status_text.chars().count() + 3 + m.chars().count() > area.width as usize);
    let [header, body, status, message_area, keys] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(10),
        Constraint::Length(1),
        Constraint::Length(u16::from(own_line)),
        Constraint::Length(1),
    ])
    .areas(area);
    render_header(frame, header, lesson, th);
    let text_w = (body.width * 38 / 100).clamp(30, 64);
    let [text, right] = Layout::horizontal([Constraint::Length(text_w), Constraint::Min(40)]).areas(body);
    render_text(frame, text, app, lesson, th);
    render_right(frame, right, app, lesson, th);
    render_status(frame, status, message_area, lesson, th);
    render_keys(frame, keys, lesson, th);
}

fn render_header(frame: &mut Frame, area: Rect, lesson: &LessonState, th: &Theme) {
    let setup = lesson.setup();
    let runs = match (&setup.agent, &setup.planner) {
        (_, Some(p)) => format!("{} · {}", setup.env, p.method),
        (Some(a), None) => format!("{} · {}", setup.env, a.kind),
        _ => setup.env.clone(),
    };
    let mut spans = vec![
        Span::styled(" rltutor ", th.title()),
        Span::raw(th.text(&format!("· {} ", lesson.lesson.title))),
        Span::styled(format!("· {runs}"), th.dim()),
    ];
    if lesson.challenge.passed {
        spans.push(Span::styled(
            format!("  {} challenge passed", th.star_mark()),
            th.good(),
        ));
    }
    frame.render_widget(Paragraph::new(Line::from(spans)), area);
}

fn render_text(frame: &mut Frame, area: Rect, app: &App, lesson: &LessonState, th: &Theme) {
    let page = &lesson.lesson.pages[lesson.page];
    let n = lesson.lesson.pages.len();
    let title = format!(" Page {}/{}: {} ", lesson.page + 1, n, th.text(&page.title));
    let nav = if th.ascii {
        " <-/h prev  next l/-> "
    } else {
        " ←/h prev · next l/→ "
    };
    let mut b = block(Line::styled(title, th.title()), th).title_bottom(Line::styled(nav, th.dim()));
    if lesson.focus == Focus::Text {
        b = b.border_style(th.focused_border());
    }
    let text = th.text(&app.page_text());
    let mut lines: Vec<Line> = reflow(&text).into_iter().map(Line::raw).collect();
    if lesson.page + 1 == n && !lesson.lesson.challenges.is_empty() {
        lines.push(Line::raw(""));
        lines.push(Line::styled("Press c for the challenge.", th.accent()));
    }
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .scroll((lesson.scroll, 0))
            .block(b),
        area,
    );
}

fn render_right(frame: &mut Frame, area: Rect, app: &App, lesson: &LessonState, th: &Theme) {
    let snap = &lesson.snapshot;
    let rows = lesson.panel_rows();
    let small = area.height < 30;
    let params_h = (rows.len() as u16 + 3).clamp(4, if small { 7 } else { 12 });
    let chart_h: u16 = if small { 5 } else { (area.height / 3).max(9) };
    let side_by_side = area.width >= 90;
    let bottom_h = if side_by_side {
        params_h.max(chart_h)
    } else {
        params_h + chart_h
    };
    // The environment beside the agent's view.
    let env_w = snap
        .frame
        .as_ref()
        .map_or(20, |f| env_view::preferred_size(f).0)
        .clamp(16, area.width / 2);
    // CartPole's drawing gains from width; its agent view (two bars) needs little.
    let env_w = if matches!(snap.frame, Some(crate::train::snapshot::Frame::CartPole(_))) {
        (area.width * 3 / 5).max(env_w)
    } else {
        env_w
    };
    // Large screens: the views take the height they need and the charts get the rest.
    let wanted_top = snap
        .frame
        .as_ref()
        .map_or(8, |f| env_view::preferred_size(f).1)
        .max(agent_view::preferred_height(
            snap,
            area.width.saturating_sub(env_w + 2),
        ));
    let top_h = if small {
        area.height.saturating_sub(bottom_h).max(6)
    } else {
        wanted_top.clamp(8, area.height / 2 + 4)
    };
    let [top, bottom] = Layout::vertical([Constraint::Length(top_h), Constraint::Min(3)]).areas(area);

    let [env_area, agent_area] =
        Layout::horizontal([Constraint::Length(env_w), Constraint::Min(20)]).areas(top);
    match &snap.frame {
        Some(env) => env_view::render(frame, env_area, env, &snap.env_id, th),
        None => {
            let why = match &snap.status {
                Status::Failed(why) => why.clone(),
                _ => "starting…".to_string(),
            };
            frame.render_widget(
                Paragraph::new(th.text(&why))
                    .style(th.bad())
                    .wrap(Wrap { trim: true })
                    .block(block(" Environment ", th)),
                env_area,
            );
        }
    }
    let cursor = lesson.is_planner().then_some(lesson.cursor);
    agent_view::render(frame, agent_area, snap, cursor, th);

    if side_by_side {
        let [chart, params] =
            Layout::horizontal([Constraint::Percentage(58), Constraint::Percentage(42)]).areas(bottom);
        charts::render(frame, chart, snap, th);
        render_params(frame, params, app, lesson, &rows, th);
    } else {
        let [chart, params] =
            Layout::vertical([Constraint::Length(chart_h), Constraint::Min(3)]).areas(bottom);
        charts::render(frame, chart, snap, th);
        render_params(frame, params, app, lesson, &rows, th);
    }
}

fn render_params(
    frame: &mut Frame,
    area: Rect,
    _app: &App,
    lesson: &LessonState,
    rows: &[PanelRow],
    th: &Theme,
) {
    let focused = lesson.focus == Focus::Params;
    let title = if focused {
        " Hyperparameters (↑↓ choose, ←→ nudge, Enter type) "
    } else {
        " Hyperparameters (Tab) "
    };
    let mut b = block(th.text(title), th);
    if focused {
        b = b.border_style(th.focused_border());
    }
    let inner = b.inner(area);
    frame.render_widget(b, area);
    if rows.is_empty() {
        frame.render_widget(
            Paragraph::new(Line::styled("nothing to tune here", th.dim())),
            inner,
        );
        return;
    }
    // One line for the selected row's doc, error or edit box.
    let list_h = inner.height.saturating_sub(1) as usize;
    let first = lesson.selected_param.saturating_sub(list_h.saturating_sub(1));
    let name_w = rows.iter().map(|r| r.name.len()).max().unwrap_or(5).min(18);
    let mut lines = Vec::new();
    for (i, row) in rows.iter().enumerate().skip(first).take(list_h) {
        let selected = focused && i == lesson.selected_param;
        let pointer = if selected { th.pointer() } else { " " };
        let value = match (&lesson.editing, selected) {
            (Some(text), true) => format!("{text}_"),
            _ => row.value.clone(),
        };
        let effect = if row.live() { "live" } else { "restarts" };
        let style = if selected { th.selected() } else { th.plain() };
        lines.push(Line::from(vec![
            Span::styled(format!("{pointer}{:<name_w$} {value:<12}", row.name), style),
            Span::styled(
                format!(" {effect}"),
                if row.live() { th.dim() } else { th.warn() },
            ),
        ]));
    }
    let info = if let Some(err) = &lesson.param_error {
        Line::styled(format!("! {}", th.text(err)), th.bad())
    } else if let Some(note) = lesson.param_note.as_ref().filter(|_| focused) {
        Line::styled(format!("{} {}", th.done_mark(), th.text(note)), th.good())
    } else if let Some(row) = rows.get(lesson.selected_param).filter(|_| focused) {
        let effect = if row.live() {
            "applies live"
        } else if row.name.starts_with("env.") {
            "rebuilds the environment"
        } else {
            "restarts the agent"
        };
        Line::styled(
            th.text(&format!("{}; {}; {effect}", row.doc(), row.accepted())),
            th.dim(),
        )
    } else {
        Line::styled("Tab to edit", th.dim())
    };
    lines.push(info);
    frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: false }), inner);
}

/// The status line's text and the message to show with it.
fn status_parts(lesson: &LessonState, th: &Theme) -> (String, Option<String>) {
    let snap = &lesson.snapshot;
    let state = match &snap.status {
        Status::Running => format!("{} running", th.running()),
        Status::Paused => format!("{} paused", th.paused()),
        Status::Converged => format!("{} converged", th.done_mark()),
        Status::Solved(episode) => {
            format!("{} solved at episode {episode} · learning paused", th.done_mark())
        }
        Status::Diverged(_) => "! diverged".to_string(),
        Status::Failed(_) => "! error".to_string(),
    };
    let speed = match lesson.speed {
        Speed::Full => "full".to_string(),
        s => s.label(),
    };
    let mut parts = if let Some(p) = &snap.planner {
        vec![
            format!("sweep {}", p.sweeps),
            format!("γ {}", crate::app::format_number(p.gamma)),
        ]
    } else {
        let mut v = vec![
            match lesson.challenge_budget() {
                // Under the challenge's budget: how much of it is used.
                Some(budget) => format!("episode {} / {budget}", snap.episodes),
                None => format!("ep {}", compact(snap.episodes as u64 + 1)),
            },
            format!("step {} · {} steps", snap.episode_step, compact(snap.total_steps)),
        ];
        if let Some(eps) = snap.epsilon {
            v.push(format!("ε {}", crate::app::format_number(eps)));
        }
        if let Some(r) = snap.last_reward {
            v.push(format!("r {}", crate::app::format_number(r)));
        }
        v
    };
    parts.push(speed);
    parts.push(format!("seed {}", snap.seed));
    let text = format!("{state} {}", th.text(&parts.join(" · ")));
    let message = match &snap.status {
        Status::Diverged(why) | Status::Failed(why) => Some(why.clone()),
        _ => lesson.message.clone(),
    };
    (text, message.map(|m| th.text(&m)))
}

fn render_status(frame: &mut Frame, area: Rect, message_area: Rect, lesson: &LessonState, th: &Theme) {
    let (text, message) = status_parts(lesson, th);
    let style = match &lesson.snapshot.status {
        Status::Running | Status::Converged | Status::Solved(_) => th.good(),
        Status::Paused => th.plain(),
        Status::Diverged(_) | Status::Failed(_) => th.bad(),
    };
    let mut spans = vec![Span::styled(text, style)];
    match message {
        Some(m) if message_area.height > 0 => {
            frame.render_widget(Paragraph::new(Line::styled(m, th.accent())), message_area);
        }
        Some(m) => {
            spans.push(Span::styled(" │ ".to_string(), th.dim()));
            spans.push(Span::styled(m, th.accent()));
        }
        None => {}
    }
    frame.render_widget(Paragraph::new(Line::from(spans)), area);
}

fn render_keys(frame: &mut Frame, area: Rect, lesson: &LessonState, th: &Theme) {
    let bar = match lesson.focus {
        Focus::Params if lesson.editing.is_some() => KeyBar::Editing,
        Focus::Params => KeyBar::Panel,
        Focus::Text => KeyBar::Text,
    };
    let pairs = keymap::key_bar(bar, th.ascii);
    let pairs: Vec<(String, &str)> = pairs.into_iter().map(|(k, w)| (th.text(k), w)).collect();
    let refs: Vec<(&str, &str)> = pairs.iter().map(|(k, w)| (k.as_str(), *w)).collect();
    frame.render_widget(Paragraph::new(keys_line(&refs, th, area.width)), area);
}

fn is_bullet(line: &str) -> bool {
    let t = line.trim_start();
    t.starts_with("• ") || t.starts_with("- ") || t.starts_with("* ")
}

/// Joins a page's hard-wrapped lines into paragraphs (blank lines separate them) so the
/// pane wraps them to its own width; indented lines (formulas, tables) stay as written.
pub(super) fn reflow(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut paragraph: Vec<&str> = Vec::new();
    let flush = |paragraph: &mut Vec<&str>, out: &mut Vec<String>| {
        if !paragraph.is_empty() {
            out.push(paragraph.join(" "));
            paragraph.clear();
        }
    };
    for line in text.lines() {
        if line.trim().is_empty() {
            flush(&mut paragraph, &mut out);
            out.push(String::new());
        } else if (line.starts_with(' ') || line.starts_with('\t'))
            && paragraph.first().is_some_and(|first| is_bullet(first))
        {
            // An indented continuation of a bulleted item joins it.
            paragraph.push(line.trim());
        } else if line.starts_with(' ') || line.starts_with('\t') {
            flush(&mut paragraph, &mut out);
            out.push(line.to_string());
        } else if is_bullet(line) {
            flush(&mut paragraph, &mut out);
            paragraph.push(line.trim_end());
        } else {
            paragraph.push(line.trim_end());
        }
    }
    flush(&mut paragraph, &mut out);
    out
}

/// A count in at most 6 characters: 9999, 12.3k, 4.56M.
fn compact(n: u64) -> String {
    match n {
        0..=9_999 => n.to_string(),
        10_000..=999_999 => format!("{:.1}k", n as f64 / 1e3),
        _ => format!("{:.2}M", n as f64 / 1e6),
    }
}

#[cfg(test)]
mod tests {
    use super::reflow;

    #[test]
    fn reflows_paragraphs_and_keeps_indented_lines() {
        let text = "one\ntwo\n\n  Q(s,a) ← r\nthree\n• a\n  b\n• c";
        assert_eq!(
            reflow(text),
            vec!["one two", "", "  Q(s,a) ← r", "three", "• a b", "• c"]
        );
    }
}
