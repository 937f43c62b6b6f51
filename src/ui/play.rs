//! Play mode: the environment large, the keys for each action, the reward and the state,
//! and the comparison with a random agent from the same start.

use super::widgets::{block, keys_line};
use super::{Theme, env_view};
use crate::app::App;
use crate::app::format_number;
use crate::app::keymap::{self, KeyBar};
use crate::app::play::{EpisodeSummary, PlayState};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

pub(super) fn render(frame: &mut Frame, area: Rect, app: &App, th: &Theme) {
    let Some(play) = app.play.as_ref() else {
        return;
    };
    let [header, body, keys] =
        Layout::vertical([Constraint::Length(1), Constraint::Min(10), Constraint::Length(1)]).areas(area);
    frame.render_widget(
        Paragraph::new(Line::from(vec![
            Span::styled(" rltutor · play ", th.title()),
            Span::raw(format!("{} · you are the agent", play.env_id)),
        ])),
        header,
    );
    let env = play.frame();
    let large = env_view::fits_large(&env, body.width / 2 + 60, body.height + 18);
    let (pw, ph) = env_view::preferred_size(&env, large);
    let env_w = pw.max(body.width / 2).min(body.width.saturating_sub(30));
    let [left, right] = Layout::horizontal([Constraint::Length(env_w), Constraint::Min(28)]).areas(body);
    let [env_area, _] = Layout::vertical([
        Constraint::Length(ph.max(12).min(left.height)),
        Constraint::Min(0),
    ])
    .areas(left);
    env_view::render(frame, env_area, &env, &play.env_id, large, th);

    let mut lines = episode_lines(play, th);
    lines.extend(compare_lines(app, play, th));
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(block(" Play ", th)),
        right,
    );
    frame.render_widget(
        Paragraph::new(keys_line(
            &keymap::key_bar(KeyBar::Play, th.ascii),
            th,
            keys.width,
        )),
        keys,
    );
}

fn obs_text(obs: &crate::train::snapshot::Obs) -> String {
    match obs {
        crate::train::snapshot::Obs::Discrete(s) => s.to_string(),
        crate::train::snapshot::Obs::Vector(v) => v
            .as_slice()
            .iter()
            .map(|x| format!("{x:+.3}"))
            .collect::<Vec<_>>()
            .join(", "),
        crate::train::snapshot::Obs::Binary(b) => {
            format!("{} values 0/1, {} set", b.len(), b.iter().filter(|&x| x).count())
        }
    }
}

/// An agent's name short enough for the comparison's first column.
fn short_kind(kind: &str) -> &str {
    crate::rl::agents::short_name(kind)
}

/// The student's keys and how the episode goes.
fn episode_lines(play: &PlayState, th: &Theme) -> Vec<Line<'static>> {
    let names = play.action_names();
    let mut lines = vec![Line::styled("Your keys", th.title())];
    for (key, action) in play.keys() {
        lines.push(Line::from(vec![
            Span::styled(format!("  {:<9}", th.text(&key)), th.key()),
            Span::raw(names.get(action).copied().unwrap_or("?").to_string()),
        ]));
    }
    lines.push(Line::raw(""));
    lines.push(Line::styled("This episode", th.title()));
    lines.push(Line::raw(format!(
        "  steps {} · return {} · penalties {}",
        play.steps,
        format_number(play.total),
        play.penalties
    )));
    let last = match (play.last_action, play.last_reward) {
        (Some(a), Some(r)) => format!(
            "  last: {} → reward {}",
            names.get(a).copied().unwrap_or("?"),
            format_number(r)
        ),
        _ => "  no move yet".to_string(),
    };
    lines.push(Line::raw(th.text(&last)));
    lines.push(Line::raw(format!("  state {}", obs_text(&play.obs))));
    if let Some(done) = &play.done {
        let verdict = if done.success {
            Line::styled("  Episode over: success!", th.good())
        } else if done.cut_off {
            Line::styled("  Episode over: cut off by the step limit", th.warn())
        } else {
            Line::styled("  Episode over", th.warn())
        };
        lines.push(verdict);
    }
    if let Some(m) = &play.message {
        lines.push(Line::styled(format!("  {}", th.text(m)), th.bad()));
    }
    lines
}

/// The comparison: the student, a random agent and the trained agent from the same start.
fn compare_lines(app: &App, play: &PlayState, th: &Theme) -> Vec<Line<'static>> {
    let mut lines = Vec::new();
    lines.push(Line::raw(""));
    lines.push(Line::styled("Compare (c)", th.title()));
    let row = |who: &str, s: &EpisodeSummary| {
        format!(
            "  {who:<9}{:>5}{:>5}{:>8}  {}",
            s.steps,
            s.penalties,
            format_number(s.ret),
            if s.success {
                "success"
            } else if s.cut_off {
                "cut off"
            } else {
                "failed"
            }
        )
    };
    lines.push(Line::styled(
        format!("  {:<9}{:>5}{:>5}{:>8}", "", "steps", "pen.", "return"),
        th.dim(),
    ));
    match &play.done {
        Some(you) => lines.push(Line::raw(row("you", you))),
        None => lines.push(Line::raw(format!(
            "  {:<9}{:>5}{:>5}{:>8}  playing",
            "you",
            play.steps,
            play.penalties,
            format_number(play.total)
        ))),
    }
    match &play.random {
        Some(random) => lines.push(Line::raw(row("random", random))),
        None => lines.push(Line::styled("  c: a random agent from the same start", th.dim())),
    }
    let demo = app
        .lesson
        .as_ref()
        .and_then(|l| l.snapshot.demo.as_ref().map(|d| (l, d)))
        .filter(|(_, d)| play.random.is_some() && d.reset_seed == play.episode_seed);
    if let Some((lesson, d)) = demo {
        let who = lesson.snapshot.agent_kind.as_deref().unwrap_or("agent");
        let summary = EpisodeSummary {
            steps: d.steps,
            penalties: d.penalties,
            ret: d.ret,
            success: d.success,
            cut_off: d.cut_off,
        };
        lines.push(Line::raw(row(
            &format!("{} {}ep", short_kind(who), lesson.snapshot.episodes),
            &summary,
        )));
    }
    lines.push(Line::styled(
        th.text(&format!(
            "  pen. = penalties (reward ≤ {})",
            crate::app::play::PENALTY
        )),
        th.dim(),
    ));
    lines
}
