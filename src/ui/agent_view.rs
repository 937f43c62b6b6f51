//! What the agent (or planner) knows, drawn for the student: a value grid with policy
//! arrows (ties shown) on a colour ramp, four Q-values per cell when there is room, the
//! Q-values or action probabilities of the current state as bars, the decoded Taxi state.
//! Cells an update read are underlined, the one it wrote is bold and named below.

use super::Theme;
use super::widgets::{block, num};
use crate::train::snapshot::{Cell, Frame as EnvFrame, GridFrame, PlannerView, Snapshot};
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

const TIE: f64 = 1e-9;

/// The greedy actions of a row of Q-values (all of them where they tie).
pub(super) fn argmax_all(q: &[f64]) -> Vec<usize> {
    let best = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (0..q.len()).filter(|&a| (q[a] - best).abs() <= TIE).collect()
}

/// The agent view's title for a snapshot.
fn title(snap: &Snapshot) -> String {
    if let Some(p) = &snap.planner {
        // The count first: a narrow title is cut from the end.
        return format!(" V(s) · sweep {} · {} ", p.sweeps, p.method);
    }
    match (&snap.view.q_table, &snap.frame) {
        (Some(_), Some(EnvFrame::Blackjack(_))) => " Policy π(s): Stick or Hit ".to_string(),
        (None, Some(EnvFrame::Blackjack(_) | EnvFrame::Walk(_))) if snap.view.state_values.is_some() => {
            " State values V(s) ".to_string()
        }
        (Some(_), Some(EnvFrame::Grid(_))) => " Q-table: max Q and greedy arrows ".to_string(),
        (Some(_), _) => " Q-values of this state ".to_string(),
        _ if snap.view.q_values.is_some() => " Q-values of this state ".to_string(),
        _ if snap.view.probabilities.is_some() => " Action probabilities ".to_string(),
        _ => " Agent ".to_string(),
    }
}

/// The height (borders included) the view would like at `width`: all its lines.
pub(super) fn preferred_height(snap: &Snapshot, width: u16) -> u16 {
    let th = Theme {
        color: false,
        ascii: false,
    };
    u16::try_from(lines(snap, None, &th, width, 200).len() + 2).unwrap_or(u16::MAX)
}

pub(super) fn render(frame: &mut Frame, area: Rect, snap: &Snapshot, cursor: Option<usize>, th: &Theme) {
    let b = block(title(snap), th);
    let inner = b.inner(area);
    frame.render_widget(b, area);
    let lines = lines(snap, cursor, th, inner.width, inner.height);
    frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: false }), inner);
}

fn lines(snap: &Snapshot, cursor: Option<usize>, th: &Theme, width: u16, height: u16) -> Vec<Line<'static>> {
    let names: Vec<String> = snap.action_names.iter().map(|s| s.to_string()).collect();
    let n_actions = names.len().max(1);
    if let Some(planner) = &snap.planner {
        return fit(
            planner_lines(snap, &names, planner, cursor, th, width, height),
            height,
        );
    }
    let view = &snap.view;
    let mut out = Vec::new();
    let values = super::mc_td_view::agent_lines(snap, th, width, height.saturating_sub(1));
    match (&view.q_table, &snap.frame) {
        _ if values.is_some() => out.extend(values.into_iter().flatten()),
        (Some(table), Some(EnvFrame::Grid(g))) if table.len() == g.nrow * g.ncol * n_actions => {
            out.extend(q_grid_lines(snap, &names, table, g, th, width, height));
        }
        (Some(table), frame) => out.extend(q_state_lines(snap, &names, table, frame.as_ref(), th, width)),
        (None, _) => {
            if let Some(q) = &view.q_values {
                out.extend(bars(&names, q, view.probabilities.as_deref(), th, width));
            } else if let Some(p) = &view.probabilities {
                out.extend(bars(&names, p, None, th, width));
            }
        }
    }
    if !view.scalars.is_empty() {
        // The numbers a student reads first; counters and flags only where there is room.
        const MAIN: &[&str] = &["epsilon", "loss", "entropy", "alpha", "gamma"];
        let text: Vec<String> = view
            .scalars
            .iter()
            .filter(|(k, _)| width >= 40 || MAIN.contains(k))
            .map(|(k, v)| match *k {
                // A flag reads as words, not as 0 or 1.
                "learning_stopped" => if *v > 0.0 { "learning stopped" } else { "learning" }.to_string(),
                _ => format!("{} {}", th.text(&symbol(k)), crate::app::format_number(*v)),
            })
            .collect();
        out.push(Line::styled(text.join(" · "), th.dim()));
    }
    // After the scalars, so that a short panel keeps ε, α and γ first.
    if let Some(line) = bound_line(snap, th, width) {
        out.push(line);
    }
    if out.is_empty() {
        out.push(Line::styled("nothing to show yet", th.dim()));
    }
    fit(out, height)
}

/// A planner's values: a grid of V with policy arrows on grid worlds, else a list of states.
fn planner_lines(
    snap: &Snapshot,
    names: &[String],
    planner: &PlannerView,
    cursor: Option<usize>,
    th: &Theme,
    width: u16,
    height: u16,
) -> Vec<Line<'static>> {
    let n_actions = names.len().max(1);
    if let Some(EnvFrame::Grid(g)) = &snap.frame {
        let policy: Vec<Vec<usize>> = planner
            .policy
            .iter()
            .map(|best| best.iter().map(|&a| g.direction(a)).collect())
            .collect();
        let mut out = value_grid(
            g.nrow,
            g.ncol,
            &planner.values,
            &policy,
            Some(&g.cells),
            &planner.changed,
            None,
            cursor,
            th,
            width,
        );
        out.push(Line::styled(
            format!(
                "Δ {} · changed {} · γ {}",
                planner.delta.map_or("–".into(), crate::app::format_number),
                planner.changed.len(),
                crate::app::format_number(planner.gamma)
            ),
            th.dim(),
        ));
        return out;
    }
    let mut out = Vec::new();
    let focus = cursor.unwrap_or(planner.focus);
    let start = focus.saturating_sub(height.saturating_sub(2) as usize / 2);
    for s in start
        ..planner
            .values
            .len()
            .min(start + height.saturating_sub(1) as usize)
    {
        let best: Vec<&str> = planner
            .policy
            .get(s)
            .map(|p| {
                p.iter()
                    .map(|&a| names.get(a).map_or("?", |n| n.as_str()))
                    .collect()
            })
            .unwrap_or_default();
        let style = if Some(s) == cursor {
            th.selected()
        } else {
            th.plain()
        };
        let name = state_name(snap, s);
        let best = if best.len() == n_actions && n_actions > 1 {
            "any".to_string()
        } else {
            best.join("|")
        };
        out.push(Line::styled(
            format!("V({name}) {} π {best}", num(planner.values[s], 7)),
            style,
        ));
    }
    out
}

/// A grid world's Q-table: four values per cell when there is room, else max Q and arrows.
fn q_grid_lines(
    snap: &Snapshot,
    names: &[String],
    table: &[f64],
    g: &GridFrame,
    th: &Theme,
    width: u16,
    height: u16,
) -> Vec<Line<'static>> {
    let n_actions = names.len().max(1);
    let explanation = snap.explanation.as_ref();
    let read: Vec<usize> = explanation.map_or(Vec::new(), |e| e.cells_read.iter().map(|c| c.0).collect());
    let written = explanation.and_then(|e| e.cell_written.map(|c| c.0));
    let mut out = Vec::new();
    // The views draw by direction: each state's values in FrozenLake's order.
    let table = &g.in_direction_order(table, n_actions);
    let q = |s: usize| &table[s * n_actions..(s + 1) * n_actions];
    let values: Vec<f64> = (0..g.nrow * g.ncol)
        .map(|s| q(s).iter().copied().fold(f64::NEG_INFINITY, f64::max))
        .collect();
    let policy: Vec<Vec<usize>> = (0..g.nrow * g.ncol).map(|s| argmax_all(q(s))).collect();
    let four = width as usize >= g.ncol * 19 && height as usize > g.nrow * 3;
    if four {
        out.extend(four_value_grid(
            g.nrow, g.ncol, table, &g.cells, &read, written, th,
        ));
    } else {
        out.extend(value_grid(
            g.nrow,
            g.ncol,
            &values,
            &policy,
            Some(&g.cells),
            &read,
            written,
            None,
            th,
            width,
        ));
    }
    if let Some(s) = written {
        let a = explanation.and_then(|e| e.cell_written).map_or(0, |c| c.1);
        out.push(Line::styled(
            format!(
                "wrote Q({s},{}) (row {}, col {}); read: underlined",
                names.get(a).map_or("?", |n| n.as_str()),
                s / g.ncol,
                s % g.ncol
            ),
            th.dim(),
        ));
    }
    out
}

/// Another Q-table: the decoded Taxi state, then the current state's Q-values as bars (the
/// whole table for the dice game, which has two states).
fn q_state_lines(
    snap: &Snapshot,
    names: &[String],
    table: &[f64],
    frame: Option<&EnvFrame>,
    th: &Theme,
    width: u16,
) -> Vec<Line<'static>> {
    let n_actions = names.len().max(1);
    let view = &snap.view;
    let mut out = Vec::new();
    if let Some(EnvFrame::Taxi(t)) = frame {
        let names4 = ["R", "G", "Y", "B"];
        let state = snap.obs.and_then(|o| o.as_discrete()).unwrap_or(0);
        let passenger = if t.passenger == 4 {
            "in taxi"
        } else {
            names4[t.passenger.min(3)]
        };
        let to = names4[t.destination.min(3)];
        if width >= 44 {
            out.push(Line::raw(format!(
                "state {state}: taxi row {} col {}, passenger {passenger}, to {to}",
                t.taxi_row, t.taxi_col
            )));
        } else {
            out.push(Line::raw(format!(
                "s {state}: row {} col {}",
                t.taxi_row, t.taxi_col
            )));
            out.push(Line::raw(format!("passenger {passenger}, to {to}")));
        }
    }
    if let Some(EnvFrame::Dice(_)) = frame {
        for s in 0..table.len() / n_actions {
            let row = &table[s * n_actions..(s + 1) * n_actions];
            let cells: Vec<String> = row
                .iter()
                .enumerate()
                .map(|(a, v)| format!("{} {}", names.get(a).map_or("?", |n| n.as_str()), num(*v, 7)))
                .collect();
            out.push(Line::raw(format!(
                "Q({}): {}",
                state_name(snap, s),
                cells.join("  ")
            )));
        }
    } else {
        let state = snap.obs.and_then(|o| o.as_discrete()).unwrap_or(0);
        let q: Vec<f64> = view.q_values.clone().unwrap_or_else(|| {
            table
                .get(state * n_actions..(state + 1) * n_actions)
                .unwrap_or(&[])
                .to_vec()
        });
        out.extend(bars(names, &q, view.probabilities.as_deref(), th, width));
    }
    out
}

/// Beside any Q-values: the most a Q-value can be worth, r_max/(1−γ), and a warning when
/// a value shown is beyond it (an estimate that has run away: overestimation, or a
/// learning rate too large). One row: the shortest wording where the longest does not fit,
/// so that the flag is never wrapped out of a short panel.
fn bound_line(snap: &Snapshot, th: &Theme, width: u16) -> Option<Line<'static>> {
    let view = &snap.view;
    let qb = snap.q_bound?;
    let values: Vec<f64> = view
        .q_values
        .iter()
        .chain(view.q_table.iter())
        .flatten()
        .copied()
        .collect();
    if values.is_empty() {
        return None;
    }
    let bound = qb.bound();
    let worst = values.iter().copied().map(f64::abs).fold(0.0, f64::max);
    let beyond = worst > bound * (1.0 + 1e-9);
    let f = crate::app::format_number;
    let (worst, bound) = (f(worst), f(bound));
    let (wordings, style) = if beyond {
        (
            vec![
                format!("! |Q| {worst} beyond r_max/(1−γ) = {bound}"),
                format!("! |Q| {worst} > r_max/(1−γ) = {bound}"),
                format!("! |Q| {worst} > bound {bound}"),
            ],
            th.bad(),
        )
    } else {
        (
            vec![
                format!("|Q| ≤ r_max/(1−γ) = {bound}"),
                format!("|Q| ≤ bound {bound}"),
            ],
            th.dim(),
        )
    };
    let shortest = wordings.len() - 1;
    let text = wordings
        .iter()
        .find(|t| t.chars().count() <= usize::from(width))
        .unwrap_or(&wordings[shortest]);
    Some(Line::styled(th.text(text), style))
}

fn symbol(name: &str) -> String {
    match name {
        "epsilon" => "ε".to_string(),
        "alpha" => "α".to_string(),
        "gamma" => "γ".to_string(),
        // The agents' counters, in words a student can read without the source.
        "gradient_steps" => "gradient steps".to_string(),
        "replay_size" => "transitions stored".to_string(),
        "episodes_learned" => "episodes learned".to_string(),
        other => other.replace('_', " "),
    }
}

/// The lines that fit in `height`; when some do not, the last row says how many are
/// hidden, so nothing is cut without a word (the view has no keys of its own to scroll;
/// a taller terminal shows them).
pub(super) fn fit(mut lines: Vec<Line<'static>>, height: u16) -> Vec<Line<'static>> {
    let height = usize::from(height);
    if lines.len() > height && height > 0 {
        let hidden = lines.len() - (height - 1);
        lines.truncate(height - 1);
        // Short, so that it fits the narrowest view on one row.
        lines.push(Line::raw(format!(
            "… {hidden} more line{} hidden",
            if hidden == 1 { "" } else { "s" }
        )));
    }
    lines
}

/// Arrows for the greedy actions; all-equal rows (nothing learned there yet) show `·`.
fn arrows(policy: &[usize], n_actions: usize, th: &Theme, room: usize) -> String {
    if policy.is_empty() || (policy.len() == n_actions && n_actions > 1) {
        return th.dot().to_string();
    }
    let all: String = policy.iter().map(|&a| th.arrow(a)).collect();
    if all.chars().count() <= room {
        all
    } else {
        all.chars().take(room.saturating_sub(1)).collect::<String>() + "+"
    }
}

/// A grid of state values with greedy arrows on a colour ramp.
#[allow(clippy::too_many_arguments)]
pub(super) fn value_grid(
    nrow: usize,
    ncol: usize,
    values: &[f64],
    policy: &[Vec<usize>],
    cells: Option<&[Cell]>,
    read: &[usize],
    written: Option<usize>,
    cursor: Option<usize>,
    th: &Theme,
    width: u16,
) -> Vec<Line<'static>> {
    let cell_w = (width as usize / ncol.max(1)).clamp(2, 10);
    let usable = |s: usize| {
        cells.is_none_or(|c| {
            !matches!(
                c.get(s),
                Some(Cell::Wall) | Some(Cell::Hole) | Some(Cell::Terminal(_)) | Some(Cell::Goal)
            )
        })
    };
    let (lo, hi) = (0..values.len())
        .filter(|&s| usable(s) && values[s].is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
            (lo.min(values[s]), hi.max(values[s]))
        });
    let n_actions = policy
        .iter()
        .map(|p| p.iter().max().map_or(0, |m| m + 1))
        .max()
        .unwrap_or(4)
        .max(4);
    let mut lines = Vec::new();
    for r in 0..nrow {
        let mut spans = Vec::new();
        for c in 0..ncol {
            let s = r * ncol + c;
            let v = values.get(s).copied().unwrap_or(0.0);
            let cell = cells.and_then(|cs| cs.get(s).copied());
            let text = match cell {
                Some(Cell::Wall) => "#".repeat(cell_w),
                Some(Cell::Hole) => format!("{:^cell_w$}", "H"),
                Some(Cell::Goal) => format!("{:^cell_w$}", "G"),
                Some(Cell::Terminal(x)) => format!("{:^cell_w$}", crate::app::format_number(x)),
                _ => {
                    let arrow_room = if cell_w >= 8 { 2 } else { 1 };
                    let a = arrows(
                        policy.get(s).map_or(&[][..], |p| p.as_slice()),
                        n_actions,
                        th,
                        arrow_room,
                    );
                    if cell_w >= 5 {
                        let num_w = cell_w - arrow_room - 1;
                        let number = short(v, num_w);
                        let a_w = arrow_room;
                        format!("{a:<a_w$}{number:>num_w$} ")
                    } else {
                        format!("{a:^cell_w$}")
                    }
                }
            };
            let t = if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
            let mut style = if usable(s) { th.ramp(t) } else { th.plain() };
            if read.contains(&s) {
                style = style.add_modifier(Modifier::UNDERLINED);
            }
            if Some(s) == written || Some(s) == cursor {
                style = style.add_modifier(Modifier::BOLD | Modifier::REVERSED);
            }
            spans.push(Span::styled(text, style));
        }
        lines.push(Line::from(spans));
    }
    lines
}

/// A number squeezed into `width` characters.
pub(super) fn short(v: f64, width: usize) -> String {
    for decimals in (0..=3).rev() {
        let s = format!("{v:.decimals$}");
        if s.len() <= width {
            return s;
        }
    }
    let s = format!("{v:.0e}");
    if s.len() <= width { s } else { "#".repeat(width) }
}

/// Each cell's four Q-values around it (Up above, Left and Right beside, Down below) and
/// the greedy arrow(s) in the middle.
fn four_value_grid(
    nrow: usize,
    ncol: usize,
    table: &[f64],
    cells: &[Cell],
    read: &[usize],
    written: Option<usize>,
    th: &Theme,
) -> Vec<Line<'static>> {
    let blocked = |s: usize| {
        matches!(
            cells.get(s),
            Some(Cell::Wall | Cell::Hole | Cell::Goal | Cell::Terminal(_))
        )
    };
    let best = |s: usize| {
        table[s * 4..s * 4 + 4]
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let (lo, hi) = (0..nrow * ncol)
        .filter(|&s| !blocked(s))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
            (lo.min(best(s)), hi.max(best(s)))
        });
    let mut lines = Vec::new();
    for r in 0..nrow {
        let mut rows: [Vec<Span<'static>>; 3] = [Vec::new(), Vec::new(), Vec::new()];
        for c in 0..ncol {
            let s = r * ncol + c;
            let q = &table[s * 4..s * 4 + 4];
            let mut style = if blocked(s) {
                Style::new()
            } else {
                th.ramp(if hi > lo { (best(s) - lo) / (hi - lo) } else { 0.5 })
            };
            if read.contains(&s) {
                style = style.add_modifier(Modifier::UNDERLINED);
            }
            if Some(s) == written {
                style = style.add_modifier(Modifier::BOLD | Modifier::REVERSED);
            }
            if blocked(s) {
                let label = match cells.get(s) {
                    Some(Cell::Wall) => "#".to_string(),
                    Some(Cell::Hole) => "H".to_string(),
                    Some(Cell::Goal) => "G".to_string(),
                    Some(Cell::Terminal(x)) => crate::app::format_number(*x),
                    _ => String::new(),
                };
                rows[0].push(Span::styled(format!("{:19}", ""), style));
                rows[1].push(Span::styled(format!("{label:^19}"), style));
                rows[2].push(Span::styled(format!("{:19}", ""), style));
                continue;
            }
            let a = arrows(&argmax_all(q), 4, th, 3);
            rows[0].push(Span::styled(format!("{:^19}", short(q[3], 5)), style));
            rows[1].push(Span::styled(
                format!(" {:>5} {a:^5} {:<5} ", short(q[0], 5), short(q[2], 5)),
                style,
            ));
            rows[2].push(Span::styled(format!("{:^19}", short(q[1], 5)), style));
        }
        for row in rows {
            lines.push(Line::from(row));
        }
    }
    lines
}

/// One bar per action: name, bar, value; the greedy action(s) marked with `*`.
pub(super) fn bars(
    names: &[String],
    values: &[f64],
    probs: Option<&[f64]>,
    th: &Theme,
    width: u16,
) -> Vec<Line<'static>> {
    let name_w = super::widgets::widest(names.iter().map(String::as_str))
        .unwrap_or(1)
        .min(10);
    // Probabilities beside the values only where there is room for them and a bar.
    let probs = probs.filter(|_| width as usize >= name_w + 2 + 9 + 8 + 6);
    let prob_w = if probs.is_some() { 8 } else { 0 };
    // Shorter numbers where eight digits leave no room for a bar (beside a filter map).
    let num_w = if (width as usize) < name_w + 2 + 9 + 2 {
        6
    } else {
        8
    };
    // Bars longer than 40 cells only make the numbers harder to find.
    let bar_room = (width as usize)
        .saturating_sub(name_w + 2 + num_w + 1 + prob_w)
        .clamp(1, 40);
    // Non-negative numbers (probabilities) scale from 0; others over their range, so the
    // best action has the longest bar even when every value is negative.
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let from = if lo >= 0.0 {
        0.0
    } else {
        lo - (hi - lo).max(1e-9) * 0.1
    };
    let scale = hi - from;
    let best = argmax_all(values);
    values
        .iter()
        .enumerate()
        .map(|(a, v)| {
            let len = if scale > 0.0 {
                (((v - from) / scale) * bar_room as f64).round() as usize
            } else {
                0
            };
            let mark = if best.contains(&a) && best.len() < values.len() {
                "*"
            } else {
                " "
            };
            let name = names.get(a).cloned().unwrap_or_else(|| a.to_string());
            let bar_style = if *v < 0.0 { th.bad() } else { th.good() };
            let bar_char = if *v < 0.0 && th.ascii { "-" } else { th.bar_full() };
            let mut spans = vec![
                Span::raw(format!("{mark}{name:<name_w$} ")),
                Span::styled(bar_char.repeat(len), bar_style),
                Span::raw(" ".repeat(bar_room - len.min(bar_room))),
                Span::raw(match num_w {
                    8 => format!(" {}", num(*v, 8)),
                    _ => format!(" {:>num_w$}", short(*v, num_w)),
                }),
            ];
            if let Some(p) = probs.and_then(|p| p.get(a)) {
                spans.push(Span::styled(format!("  p {p:.2}"), th.dim()));
            }
            Line::from(spans)
        })
        .collect()
}

/// A state's name where the environment has words for it (the dice game), else its index.
fn state_name(snap: &Snapshot, s: usize) -> String {
    match (&snap.frame, s) {
        (Some(EnvFrame::Dice(_)), 0) => "in".to_string(),
        (Some(EnvFrame::Dice(_)), 1) => "end".to_string(),
        _ => s.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ties_are_all_greedy() {
        assert_eq!(argmax_all(&[1.0, 3.0, 3.0, 0.0]), vec![1, 2]);
        assert_eq!(argmax_all(&[0.0; 4]), vec![0, 1, 2, 3]);
    }

    #[test]
    fn squeezes_numbers() {
        assert_eq!(short(0.12345, 5), "0.123");
        assert_eq!(short(-12.5, 4), "-12");
        assert_eq!(short(123456.0, 4), "1e5");
    }
}
