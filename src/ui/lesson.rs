//! The lesson screen: the page's text (live numbers filled in), the environment, the
//! agent's view, the charts, the hyperparameter panel and a status line.

use super::reflow::reflow;
use super::widgets::{block, keys_line};
use super::{Theme, agent_view, charts, env_view, filter_view, glossary, scroll, truth_view};
use crate::app::keymap::{self, KeyBar};
use crate::app::params::PanelRow;
use crate::app::{App, Focus, LessonState};
use crate::train::snapshot::{Speed, Status};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

/// The most lines a status message takes below the status line.
const MESSAGE_LINES: u16 = 3;

pub(super) fn render(frame: &mut Frame, area: Rect, app: &App, th: &Theme) {
    let Some(lesson) = app.lesson.as_ref() else {
        return;
    };
    // A message gets lines of its own when it does not fit beside the status: wrapped
    // whole (one that names a file must show all of its path), up to a few lines.
    let (status_text, message) = status_parts(lesson, th);
    let message_h = match &message {
        Some(m) if status_text.chars().count() + 3 + m.chars().count() > area.width as usize => {
            let lines = super::scroll::wrap(&[Line::raw(m.clone())], area.width);
            (lines.len() as u16).clamp(1, MESSAGE_LINES)
        }
        _ => 0,
    };
    let [header, body, status, message_area, keys] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(10),
        Constraint::Length(1),
        Constraint::Length(message_h),
        Constraint::Length(1),
    ])
    .areas(area);
    render_header(frame, header, lesson, th);
    let text_w = (body.width * 38 / 100).clamp(30, 64);
    let [text, right] = Layout::horizontal([Constraint::Length(text_w), Constraint::Min(40)]).areas(body);
    if app.overlay == Some(crate::app::Overlay::Microscope) && super::layout::microscope_docked(area) {
        let [page, microscope] =
            Layout::vertical([Constraint::Percentage(45), Constraint::Percentage(55)]).areas(text);
        render_text(frame, page, app, lesson, th);
        super::overlays::render_microscope_docked(frame, microscope, app, th);
    } else if super::layout::large(area) {
        // Room below the page: the symbols it uses, explained.
        let page_text = app.page_text();
        let wanted = glossary::height(&page_text, text.width).min(text.height / 2);
        let [page, symbols] = Layout::vertical([Constraint::Min(10), Constraint::Length(wanted)]).areas(text);
        render_text(frame, page, app, lesson, th);
        if wanted > 0 {
            glossary::render(frame, symbols, &page_text, th);
        }
    } else {
        render_text(frame, text, app, lesson, th);
    }
    let truth = app
        .truth_shown()
        .then_some(lesson.snapshot.truth.as_ref())
        .flatten();
    let truth = truth.map(|t| (truth_view::preferred_size(t), super::layout::large(area)));
    render_right(frame, right, lesson, truth, th);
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
    let mut b = block(Line::styled(title, th.title()), th);
    if lesson.focus == Focus::Text {
        b = b.border_style(th.focused_border());
    }
    let text = th.text(&app.page_text());
    let mut lines: Vec<Line<'static>> = reflow(&text).into_iter().map(Line::raw).collect();
    if lesson.page + 1 == n && !lesson.lesson.challenges.is_empty() {
        lines.push(Line::raw(""));
        lines.push(Line::styled("Press c for the challenge.", th.accent()));
    }
    scroll::render(
        frame,
        area,
        b,
        scroll::Scrolled {
            lines: &lines,
            scroll: lesson.scroll,
            limit: &app.page_limit,
            keys: &scroll::ARROWS,
            footer: Some(Line::styled(nav, th.dim())),
        },
        th,
    );
}

/// Where the right column's four panels go.
struct RightLayout {
    env: Rect,
    /// The ground-truth view, when shown: beside the environment on large screens, in its
    /// place on others (then `env` is empty).
    truth: Option<Rect>,
    agent: Rect,
    chart: Rect,
    params: Rect,
    /// The environment drawn at twice its size (large screens).
    env_large: bool,
}

/// The right column's layout: the environment and the agent's view take the height they
/// need first (the environment's drawing grows on large screens), the hyperparameters get
/// their rows where they fit (else they scroll, marked), and the charts take the rest. With
/// the hyperparameters focused they get room before the charts.
fn right_layout(
    area: Rect,
    snap: &crate::train::snapshot::Snapshot,
    n_rows: usize,
    focus: Focus,
    truth: Option<TruthPlace>,
) -> RightLayout {
    let small = area.height < 30;
    let side_by_side = area.width >= 90;
    let env_large = snap
        .frame
        .as_ref()
        .is_some_and(|f| env_view::fits_large(f, area.width, area.height));
    let (env_w, env_h) = snap
        .frame
        .as_ref()
        .map_or((20, 8), |f| env_view::preferred_size(f, env_large));
    let env_w = env_w.clamp(16, area.width / 2);
    // CartPole's drawing gains from room; its agent view (two bars) needs little.
    let cartpole = matches!(snap.frame, Some(crate::train::snapshot::Frame::CartPole(_)));
    let env_w = if cartpole {
        (area.width * 3 / 5).max(env_w)
    } else {
        env_w
    };
    // The ground-truth view takes the environment's place (small screens) or a place of
    // its own beside it (large ones), at the width its cells want.
    let (truth_w, truth_h) = truth.map_or((0, 0), |t| t.size);
    let beside = truth.is_some_and(|t| t.large);
    let (env_w, truth_w) = match truth {
        None => (env_w, 0),
        Some(_) if beside => (env_w, truth_w.min(area.width.saturating_sub(env_w + 30))),
        Some(_) => (0, truth_w.clamp(16, area.width.saturating_sub(20))),
    };
    let agent_h = agent_view::preferred_height(snap, area.width.saturating_sub(env_w + truth_w + 2));
    let env_h = if truth.is_some() && !beside { 0 } else { env_h };
    let mut wanted_top = env_h.max(agent_h).max(truth_h);
    if cartpole && !small {
        wanted_top = wanted_top.max(area.height / 2);
    }
    // The rows, their info line (two when focused: a refusal's reason wraps) and borders.
    let info = if focus == Focus::Params { 3 } else { 1 };
    let params_need = (n_rows as u16 + info + 2).max(4);
    let chart_min: u16 = if small { 4 } else { 9 };
    let params_min = if focus == Focus::Params {
        params_need.min(area.height / 2)
    } else {
        4
    };
    let bottom_min = if side_by_side {
        params_min.max(chart_min)
    } else {
        params_min + chart_min
    };
    let top_h = wanted_top.clamp(6, area.height.saturating_sub(bottom_min).max(6));
    let [top, bottom] = Layout::vertical([Constraint::Length(top_h), Constraint::Min(3)]).areas(area);
    let [env, truth_area, agent] = Layout::horizontal([
        Constraint::Length(env_w),
        Constraint::Length(truth_w),
        Constraint::Min(20),
    ])
    .areas(top);
    let truth = truth.map(|_| truth_area);
    let (chart, params) = if side_by_side {
        let [chart, params] =
            Layout::horizontal([Constraint::Percentage(58), Constraint::Percentage(42)]).areas(bottom);
        (chart, params)
    } else {
        let params_h = params_need
            .min(bottom.height.saturating_sub(chart_min.min(4)))
            .max(4);
        let [chart, params] =
            Layout::vertical([Constraint::Min(3), Constraint::Length(params_h)]).areas(bottom);
        (chart, params)
    };
    RightLayout {
        env,
        truth,
        agent,
        chart,
        params,
        env_large,
    }
}

/// Where the ground-truth view goes: its wanted size, and whether the screen is large.
#[derive(Clone, Copy)]
struct TruthPlace {
    size: (u16, u16),
    large: bool,
}

fn render_right(
    frame: &mut Frame,
    area: Rect,
    lesson: &LessonState,
    truth: Option<((u16, u16), bool)>,
    th: &Theme,
) {
    let snap = &lesson.snapshot;
    let rows = lesson.panel_rows();
    let truth = truth.map(|(size, large)| TruthPlace { size, large });
    let layout = right_layout(area, snap, rows.len(), lesson.focus, truth);
    if let Some(place) = layout.truth {
        truth_view::render(frame, place, snap, th);
    }
    match &snap.frame {
        _ if layout.env.width == 0 => {}
        Some(env) => env_view::render(frame, layout.env, env, &snap.env_id, layout.env_large, th),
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
                layout.env,
            );
        }
    }
    let cursor = lesson.is_planner().then_some(lesson.cursor);
    // A convolutional network's filter map takes the agent view's right side.
    let agent = match &snap.filter_maps {
        Some(maps) => {
            let map_w = filter_view::width(maps, layout.agent.width);
            let [agent, map] =
                Layout::horizontal([Constraint::Min(14), Constraint::Length(map_w)]).areas(layout.agent);
            filter_view::render(frame, map, maps, lesson.filter, th);
            agent
        }
        None => layout.agent,
    };
    agent_view::render(frame, agent, snap, cursor, th);
    charts::render(frame, layout.chart, snap, th);
    render_params(frame, layout.params, lesson, &rows, th);
}

fn render_params(frame: &mut Frame, area: Rect, lesson: &LessonState, rows: &[PanelRow], th: &Theme) {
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
    if rows.is_empty() {
        frame.render_widget(b, area);
        frame.render_widget(
            Paragraph::new(Line::styled("nothing to tune here", th.dim())),
            inner,
        );
        return;
    }
    // The selected row's doc, error or note, wrapped whole below the rows (one row of the
    // list always stays).
    let info = scroll::wrap(&[param_info(lesson, rows, th)], inner.width);
    let info_h = info.len().min(usize::from(inner.height.saturating_sub(1)));
    let list_h = usize::from(inner.height).saturating_sub(info_h).max(1);
    // The rows scroll with the selection; the frame says how many are out of sight.
    let first = lesson.selected_param.saturating_sub(list_h - 1);
    let below = rows.len().saturating_sub(first + list_h);
    let keys = scroll::Keys {
        up: if focused { "↑" } else { "Tab" },
        down: if focused { "↓" } else { "Tab" },
    };
    if let Some(mark) = scroll::more_mark(first, below, &keys, th) {
        b = b.title_bottom(Line::styled(mark, th.accent()).right_aligned());
    }
    frame.render_widget(b, area);
    let name_w = rows.iter().map(|r| r.name.len()).max().unwrap_or(5).min(18);
    let mut lines = Vec::new();
    for (i, row) in rows.iter().enumerate().skip(first).take(list_h) {
        let selected = focused && i == lesson.selected_param;
        let pointer = if selected { th.pointer() } else { " " };
        let value = match (&lesson.editing, selected) {
            (Some(text), true) => format!("{text}_"),
            _ => row.value.clone(),
        };
        let (effect, _) = effect(row, lesson.is_planner());
        let style = if selected { th.selected() } else { th.plain() };
        let mut spans = vec![
            Span::styled(format!("{pointer}{:<name_w$} {value:<12}", row.name), style),
            Span::styled(
                format!(" {effect}"),
                if effect == "live" { th.dim() } else { th.warn() },
            ),
        ];
        if let Some(note) = schedule_note(&row.name, &lesson.snapshot) {
            spans.push(Span::styled(format!(" · {}", th.text(&note.short)), th.dim()));
        }
        lines.push(Line::from(spans));
    }
    lines.extend(info.into_iter().take(info_h));
    frame.render_widget(Paragraph::new(lines), inner);
}

/// What a schedule row means right now: α and ε are start values when their schedule
/// decays (and the panel shows the value in force), a decay setting does nothing while its
/// schedule is constant.
struct ScheduleNote {
    short: String,
    long: String,
}

fn schedule_note(name: &str, snap: &crate::train::snapshot::Snapshot) -> Option<ScheduleNote> {
    let schedule = |of: &str| snap.param(&format!("{of}_schedule")).map(|v| v.to_string());
    let now = |of: &str| {
        snap.view
            .scalars
            .iter()
            .find(|(k, _)| *k == of)
            .map(|(_, v)| crate::app::format_number(*v))
    };
    match name {
        "alpha" | "epsilon" => {
            let kind = schedule(name).filter(|k| k != "constant")?;
            let now = now(name)?;
            Some(ScheduleNote {
                short: format!("now {now}"),
                long: format!("the start value: {name}_schedule = {kind}, in force now {now}"),
            })
        }
        _ => {
            let of = ["alpha", "epsilon"]
                .into_iter()
                .find(|of| name.starts_with(&format!("{of}_")) && !name.ends_with("_schedule"))?;
            let kind = schedule(of).filter(|k| k == "constant")?;
            Some(ScheduleNote {
                short: "unused".to_string(),
                long: format!("not used while {of}_schedule = {kind}"),
            })
        }
    }
}

/// What an edit of `row` does, short (the row) and in words (the line below): a planner's
/// setting starts its sweeps again from V = 0, so it is never "live".
fn effect(row: &PanelRow, planner: bool) -> (&'static str, &'static str) {
    if row.name.starts_with("env.") {
        ("restarts", "rebuilds the environment")
    } else if planner {
        ("re-sweeps", "starts the sweeps again from V = 0")
    } else if row.live() {
        ("live", "applies live")
    } else {
        ("restarts", "restarts the agent")
    }
}

/// The line under the hyperparameter rows: a refused value's reason, what the last edit
/// did, or the selected row's meaning and range.
fn param_info(lesson: &LessonState, rows: &[PanelRow], th: &Theme) -> Line<'static> {
    let focused = lesson.focus == Focus::Params;
    if let Some(err) = &lesson.param_error {
        Line::styled(format!("! {}", th.text(err)), th.bad())
    } else if let Some(note) = lesson.param_note.as_ref().filter(|_| focused) {
        Line::styled(format!("{} {}", th.done_mark(), th.text(note)), th.good())
    } else if let Some(row) = rows.get(lesson.selected_param).filter(|_| focused) {
        let (_, effect) = effect(row, lesson.is_planner());
        let schedule =
            schedule_note(&row.name, &lesson.snapshot).map_or(String::new(), |n| format!("; {}", n.long));
        Line::styled(
            th.text(&format!("{}; {}; {effect}{schedule}", row.doc(), row.accepted())),
            th.dim(),
        )
    } else {
        Line::styled("Tab to edit", th.dim())
    }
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
                // Under the challenge's budget: how much of it is used (more than all of
                // it when the run had trained before this challenge was chosen).
                Some(budget) if snap.episodes > budget => {
                    format!("episode {} / {budget} over budget", snap.episodes)
                }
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
            let lines = super::scroll::wrap(&[Line::styled(m, th.accent())], message_area.width);
            frame.render_widget(Paragraph::new(lines), message_area);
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

/// A count in at most 6 characters: 9999, 12.3k, 4.56M.
fn compact(n: u64) -> String {
    match n {
        0..=9_999 => n.to_string(),
        10_000..=999_999 => format!("{:.1}k", n as f64 / 1e3),
        _ => format!("{:.2}M", n as f64 / 1e6),
    }
}
