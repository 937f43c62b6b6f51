//! The environments drawn from their plain-data frames: grid worlds and Taxi as maps,
//! CartPole as a track with the cart and the pole at its true angle, the dice game as a
//! small state diagram with the last roll.

use super::Theme;
use super::widgets::block;
use crate::train::snapshot::{
    CartPoleFrame, Cell, DiceFrame, Frame as EnvFrame, GridFrame, MinAtarFrame, TaxiFrame, TextFrame,
};
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;
use ratatui::widgets::canvas::{Canvas, Line as CanvasLine, Rectangle};

/// The size an environment view would like (width, height), borders included; `large`
/// draws the maps with wider (and Taxi with taller) cells.
pub(super) fn preferred_size(env: &EnvFrame, large: bool) -> (u16, u16) {
    match env {
        // Two legend lines below the map.
        EnvFrame::Grid(g) => ((g.ncol as u16) * if large { 5 } else { 3 } + 2, g.nrow as u16 + 4),
        EnvFrame::Taxi(_) if large => (36, 19),
        EnvFrame::Taxi(_) => (24, 14),
        EnvFrame::CartPole(_) if large => (60, 20),
        EnvFrame::CartPole(_) => (40, 12),
        EnvFrame::Dice(_) => (26, 8),
        EnvFrame::MinAtar(m) => ((m.ncol as u16) * 2 + 2, m.nrow as u16 + 3),
        EnvFrame::Blackjack(_) => (30, 5),
        // Each name and a space between; two lines.
        EnvFrame::Walk(w) => (w.names.iter().map(|n| n.len() as u16 + 1).sum::<u16>() + 1, 4),
        EnvFrame::Text(t) => {
            let widest = super::widgets::widest(t.lines.iter().map(String::as_str)).unwrap_or(0);
            (widest as u16 + 2, t.lines.len() as u16 + 2)
        }
    }
}

/// Whether the large drawing fits in a column of `width` x `height` and leaves the agent's
/// view, the charts and the hyperparameters their room.
pub(super) fn fits_large(env: &EnvFrame, width: u16, height: u16) -> bool {
    // The agent's view beside it keeps 60 columns (a value grid with four numbers a cell).
    let (w, h) = preferred_size(env, true);
    width >= w + 60 && height >= h + 18
}

pub(super) fn render(frame: &mut Frame, area: Rect, env: &EnvFrame, title: &str, large: bool, th: &Theme) {
    let mut b = block(format!(" {title} "), th);
    if let EnvFrame::MinAtar(_) = env {
        // Half the legend in the border: the board and one line of it fill 80x24's room.
        b = b.title_bottom(Line::styled(MINATAR_LEGEND[1], th.dim()));
    }
    let inner = b.inner(area);
    frame.render_widget(b, area);
    let wrap = ratatui::widgets::Wrap { trim: false };
    match env {
        EnvFrame::Grid(g) => {
            frame.render_widget(Paragraph::new(grid_lines(g, th, inner.width)).wrap(wrap), inner)
        }
        EnvFrame::Taxi(t) => frame.render_widget(Paragraph::new(taxi_lines(t, th, large)).wrap(wrap), inner),
        EnvFrame::CartPole(c) => render_cartpole(frame, inner, c, th),
        EnvFrame::Dice(d) => frame.render_widget(Paragraph::new(dice_lines(d, th)), inner),
        EnvFrame::MinAtar(m) => frame.render_widget(Paragraph::new(minatar_lines(m, th)), inner),
        EnvFrame::Blackjack(b) => frame.render_widget(
            Paragraph::new(super::mc_td_view::blackjack_lines(b, th)).wrap(wrap),
            inner,
        ),
        EnvFrame::Walk(w) => frame.render_widget(
            Paragraph::new(super::mc_td_view::walk_lines(w, th)).wrap(wrap),
            inner,
        ),
        EnvFrame::Text(t) => frame.render_widget(Paragraph::new(text_lines(t, th)), inner),
    }
}

fn cell_glyph(cell: Cell, th: &Theme) -> (String, Style) {
    match cell {
        Cell::Start => ("S".into(), th.plain()),
        Cell::Free => (th.dot().into(), th.dim()),
        // Gymnasium's letters (S F H G), as the pages write them.
        Cell::Hole => ("H".into(), th.hole()),
        Cell::Goal => ("G".into(), th.good()),
        Cell::Wall => ("#".into(), th.plain()),
        Cell::Terminal(r) if r > 0.0 => (format!("+{}", crate::app::format_number(r)), th.good()),
        Cell::Terminal(r) => (crate::app::format_number(r), th.bad()),
    }
}

/// A grid world: one 3-character cell per state, the agent as `@`, a legend below.
pub(super) fn grid_lines(g: &GridFrame, th: &Theme, width: u16) -> Vec<Line<'static>> {
    let cell_w = if (g.ncol as u16) * 5 <= width { 5 } else { 3 };
    let mut lines = Vec::new();
    for r in 0..g.nrow {
        let mut spans = Vec::new();
        for c in 0..g.ncol {
            let s = r * g.ncol + c;
            let cell = g.cells[s];
            let (glyph, style) = if s == g.agent {
                ("@".to_string(), th.agent())
            } else {
                cell_glyph(cell, th)
            };
            let text = if cell_w == 3 && glyph.chars().count() > 1 {
                format!("{glyph:^3.3}")
            } else {
                format!("{glyph:^cell_w$}")
            };
            // A wall is a solid block so it reads as one.
            let text = if matches!(cell, Cell::Wall) && s != g.agent {
                "#".repeat(cell_w)
            } else {
                text
            };
            spans.push(Span::styled(text, style));
        }
        lines.push(Line::from(spans));
    }
    let has = |f: fn(&Cell) -> bool| g.cells.iter().any(f);
    let mut legend: Vec<(Span<'static>, &str)> = vec![(Span::styled("@", th.agent()), " agent")];
    if has(|c| matches!(c, Cell::Hole)) {
        legend.push((Span::raw("H"), " hole"));
    }
    if has(|c| matches!(c, Cell::Goal)) {
        legend.push((Span::raw("G"), " goal"));
    }
    if has(|c| matches!(c, Cell::Wall)) {
        legend.push((Span::raw("#"), " wall"));
    }
    // The ends as they are drawn (+1 and −1 on the 4x3 world, 0 on the 4x4 one).
    let mut ends: Vec<String> = Vec::new();
    for cell in &g.cells {
        if let Cell::Terminal(_) = cell {
            let (glyph, _) = cell_glyph(*cell, th);
            if !ends.contains(&glyph) {
                ends.push(glyph);
            }
        }
    }
    if !ends.is_empty() {
        legend.push((Span::raw(ends.join("/")), " end"));
    }
    // Pack the legend's items into lines that fit.
    let mut line: Vec<Span<'static>> = Vec::new();
    let mut used = 0;
    for (glyph, text) in legend {
        let len = glyph.width() + text.len() + 2;
        if used > 0 && used + len > width as usize {
            lines.push(Line::from(std::mem::take(&mut line)));
            used = 0;
        }
        if used > 0 {
            line.push(Span::raw("  "));
        }
        line.push(glyph);
        line.push(Span::raw(text.to_string()));
        used += len;
    }
    if let Some(a) = g.last_action {
        let text = format!("last {}", th.arrow(g.direction(a)));
        if used > 0 && used + text.len() + 2 > width as usize {
            lines.push(Line::from(std::mem::take(&mut line)));
        } else if used > 0 {
            line.push(Span::raw("  "));
        }
        line.push(Span::raw(text));
    }
    if !line.is_empty() {
        lines.push(Line::from(line));
    }
    lines
}

const LANDMARKS: [(usize, usize, char); 4] = [(0, 0, 'R'), (0, 4, 'G'), (4, 0, 'Y'), (4, 3, 'B')];

/// The Taxi map: `T` the empty taxi, `(T)` the taxi carrying the passenger, `(R)` the
/// passenger waiting at R, `[B]` the destination; walls from Gymnasium's map.
pub(super) fn taxi_lines(t: &TaxiFrame, th: &Theme, large: bool) -> Vec<Line<'static>> {
    // Large: five-character cells, two rows each (the second shows only the walls).
    let cw = if large { 5 } else { 3 };
    let map: Vec<Vec<char>> = t.map.iter().map(|row| row.chars().collect()).collect();
    let wall_right = |r: usize, c: usize| -> bool {
        map.get(r + 1)
            .and_then(|row| row.get(2 * c + 2))
            .is_some_and(|ch| *ch == '|')
    };
    let (v, h, corner) = if th.ascii {
        ("|", "-", "+")
    } else {
        ("│", "─", "+")
    };
    let rule = Line::raw(format!("{corner}{}{corner}", h.repeat(5 * cw + 4)));
    let mut lines = vec![rule.clone()];
    for r in 0..5 {
        let mut spans = vec![Span::raw(v)];
        for c in 0..5 {
            let landmark = LANDMARKS.iter().position(|&(lr, lc, _)| lr == r && lc == c);
            let letter = landmark.map(|i| LANDMARKS[i].2);
            let taxi_here = t.taxi_row == r && t.taxi_col == c;
            let (text, style) = if taxi_here {
                if t.passenger == 4 {
                    ("(T)".to_string(), th.taxi_full())
                } else {
                    ("T".to_string(), th.agent())
                }
            } else if let Some(i) = landmark {
                let letter = letter.expect("landmark");
                if t.passenger == i {
                    (format!("({letter})"), th.passenger())
                } else if t.destination == i {
                    (format!("[{letter}]"), th.destination())
                } else {
                    (letter.to_string(), th.plain())
                }
            } else {
                (th.dot().to_string(), th.dim())
            };
            spans.push(Span::styled(format!("{text:^cw$}"), style));
            if c < 4 {
                spans.push(Span::raw(if wall_right(r, c) { v } else { " " }));
            }
        }
        spans.push(Span::raw(v));
        lines.push(Line::from(spans));
        if large && r < 4 {
            let mut walls = vec![Span::raw(v)];
            for c in 0..5 {
                walls.push(Span::raw(" ".repeat(cw)));
                if c < 4 {
                    // A wall runs through both rows of the cells beside it, if both have it.
                    let through = wall_right(r, c) && wall_right(r + 1, c);
                    walls.push(Span::raw(if through { v } else { " " }));
                }
            }
            walls.push(Span::raw(v));
            lines.push(Line::from(walls));
        }
    }
    lines.push(rule);
    let names = ["R", "G", "Y", "B"];
    let passenger = if t.passenger == 4 {
        "in the taxi".to_string()
    } else {
        format!("at {}", names[t.passenger.min(3)])
    };
    lines.push(Line::raw(format!(
        "passenger {passenger}, to {}",
        names[t.destination.min(3)]
    )));
    lines.push(Line::styled("T taxi  (T) carrying", th.dim()));
    // The letters of this episode's stands, so the legend matches the map.
    let goal = format!("[{}] goal", names[t.destination.min(3)]);
    lines.push(Line::styled(
        if t.passenger == 4 {
            goal
        } else {
            format!("({}) waiting  {goal}", names[t.passenger.min(3)])
        },
        th.dim(),
    ));
    lines
}

/// A world drawn as its own text: the first line (the last action) dimmed.
pub(super) fn text_lines(t: &TextFrame, th: &Theme) -> Vec<Line<'static>> {
    t.lines
        .iter()
        .enumerate()
        .map(|(i, l)| Line::styled(l.clone(), if i == 0 { th.dim() } else { th.plain() }))
        .collect()
}

pub(super) fn dice_lines(d: &DiceFrame, th: &Theme) -> Vec<Line<'static>> {
    let arrow = if th.ascii { "->" } else { "→" };
    let here = |state: usize| if d.state == state { th.agent() } else { th.plain() };
    let last = match (d.last_action, d.last_roll) {
        (Some(0), Some(roll)) => format!("last: stay, rolled {roll}"),
        (Some(1), _) => "last: quit".to_string(),
        (Some(0), None) => "last: stay".to_string(),
        _ => "no move yet".to_string(),
    };
    vec![
        Line::from(vec![
            Span::styled("( in )", here(0)),
            Span::raw(" stay: +3, roll"),
        ]),
        Line::from(vec![
            Span::raw(format!("  3-6 {arrow} ")),
            Span::styled("( in )", here(0)),
        ]),
        Line::from(vec![
            Span::raw(format!("  1-2 {arrow} ")),
            Span::styled("( end )", here(1)),
        ]),
        Line::from(vec![
            Span::styled("( in )", here(0)),
            Span::raw(format!(" quit: +5 {arrow} ")),
            Span::styled("( end )", here(1)),
        ]),
        Line::from(vec![
            Span::raw("now: "),
            Span::styled(if d.state == 0 { "in" } else { "end" }, th.accent()),
        ]),
        Line::styled(last, th.dim()),
    ]
}

fn render_cartpole(frame: &mut Frame, area: Rect, c: &CartPoleFrame, th: &Theme) {
    if area.height < 3 || area.width < 10 {
        return;
    }
    let info_h = 2u16.min(area.height - 1);
    let canvas_area = Rect {
        height: area.height - info_h,
        ..area
    };
    let info_area = Rect {
        y: area.y + canvas_area.height,
        height: info_h,
        ..area
    };
    let half = c.x_threshold * 1.25;
    let (x_lo, x_hi) = (-half, half);
    if th.ascii {
        frame.render_widget(
            Paragraph::new(cartpole_ascii(
                c,
                canvas_area.width,
                canvas_area.height,
                x_lo,
                x_hi,
            )),
            canvas_area,
        );
    } else {
        // Braille dots are square (2x4 per cell, cells about 1:2), so equal world units per
        // dot on both axes draw the pole at its true angle.
        let dots_w = f64::from(canvas_area.width) * 2.0;
        let dots_h = f64::from(canvas_area.height) * 4.0;
        let y_span = (x_hi - x_lo) * dots_h / dots_w;
        let y_lo = -0.25;
        let cart_w = 0.5;
        let cart_h = 0.25;
        let pole = 1.0;
        let (x, theta) = (c.x, c.theta);
        let pole_color = if th.color { Color::Red } else { Color::Reset };
        let canvas = Canvas::default()
            .marker(Marker::Braille)
            .x_bounds([x_lo, x_hi])
            .y_bounds([y_lo, y_lo + y_span])
            .paint(move |ctx| {
                ctx.draw(&CanvasLine {
                    x1: x_lo,
                    y1: 0.0,
                    x2: x_hi,
                    y2: 0.0,
                    color: Color::Reset,
                });
                for edge in [-c.x_threshold, c.x_threshold] {
                    ctx.draw(&CanvasLine {
                        x1: edge,
                        y1: -0.2,
                        x2: edge,
                        y2: 0.2,
                        color: Color::Reset,
                    });
                }
                ctx.draw(&Rectangle {
                    x: x - cart_w / 2.0,
                    y: 0.0,
                    width: cart_w,
                    height: cart_h,
                    color: Color::Reset,
                });
                ctx.draw(&CanvasLine {
                    x1: x,
                    y1: cart_h,
                    x2: x + pole * theta.sin(),
                    y2: cart_h + pole * theta.cos(),
                    color: pole_color,
                });
            });
        frame.render_widget(canvas, canvas_area);
    }
    let push = match c.last_action {
        Some(0) => "← pushed",
        Some(1) => "pushed →",
        _ => "",
    };
    let deg = c.theta.to_degrees();
    let limit = c.theta_threshold.to_degrees();
    frame.render_widget(
        Paragraph::new(vec![
            Line::raw(th.text(&format!("x {:+.3}  ẋ {:+.3}  {push}", c.x, c.x_dot))),
            Line::raw(th.text(&if area.width >= 36 {
                format!("θ {deg:+.2}° (±{limit:.0}°)  θ̇ {:+.3}", c.theta_dot)
            } else {
                format!("θ {deg:+.2}°  θ̇ {:+.3}", c.theta_dot)
            })),
        ]),
        info_area,
    );
}

/// CartPole in ASCII: `=` track, `[__]` cart, the pole drawn with `/ | \` along its angle.
fn cartpole_ascii(c: &CartPoleFrame, w: u16, h: u16, x_lo: f64, x_hi: f64) -> Vec<Line<'static>> {
    let (w, h) = (w as usize, h as usize);
    let mut grid = vec![vec![' '; w]; h];
    if w < 6 || h < 3 {
        return Vec::new();
    }
    let track_row = h - 1;
    for cell in grid[track_row].iter_mut() {
        *cell = '=';
    }
    let col_of = |x: f64| (((x - x_lo) / (x_hi - x_lo)) * (w as f64 - 1.0)).round() as i64;
    let cart = col_of(c.x);
    let cart_row = track_row - 1;
    for (i, ch) in "[__]".chars().enumerate() {
        let col = cart - 2 + i as i64;
        if (0..w as i64).contains(&col) {
            grid[cart_row][col as usize] = ch;
        }
    }
    // Cells are about twice as tall as wide: one row is two columns' worth of length.
    let units_per_col = (x_hi - x_lo) / w as f64;
    let length = 1.0 / units_per_col; // in columns
    let glyph = if c.theta.abs() < 0.2 {
        '|'
    } else if c.theta > 0.0 {
        '/'
    } else {
        '\\'
    };
    let steps = (length * 2.0) as usize + 1;
    for i in 1..=steps {
        let t = i as f64 / steps as f64 * length;
        let dx = t * c.theta.sin();
        let dy = t * c.theta.cos() / 2.0;
        let col = cart as f64 + dx;
        let row = cart_row as f64 - 0.5 - dy;
        if row < 0.0 {
            break;
        }
        let (row, col) = (row.round() as i64, col.round() as i64);
        if (0..h as i64).contains(&row)
            && (0..w as i64).contains(&col)
            && grid[row as usize][col as usize] == ' '
        {
            grid[row as usize][col as usize] = glyph;
        }
    }
    grid.into_iter()
        .map(|row| Line::raw(row.into_iter().collect::<String>()))
        .collect()
}

/// A MinAtar board cell by cell, two characters per cell so that it is about square: the
/// channels as the network sees them, the first set one of ball `o`, paddle `==`, trail
/// `.`, brick `[]` drawn (Breakout's channel names; other names get the channel's digit).
pub(super) fn minatar_lines(m: &MinAtarFrame, th: &Theme) -> Vec<Line<'static>> {
    // Drawing priority: what moves first, the bricks last.
    let order = ["ball", "paddle", "trail", "brick"];
    let look = |name: &str| match name {
        "ball" => ("o ", th.accent()),
        "paddle" => ("==", th.good()),
        "trail" => (". ", th.dim()),
        "brick" => ("[]", th.hole()),
        _ => ("??", th.plain()),
    };
    let mut lines = Vec::with_capacity(m.nrow + 1);
    for r in 0..m.nrow {
        let spans: Vec<Span<'static>> = (0..m.ncol)
            .map(|c| {
                let set = order
                    .iter()
                    .filter_map(|name| m.channels.iter().position(|n| n == name))
                    .chain(0..m.channels.len())
                    .find(|&k| m.get(r, c, k));
                match set {
                    Some(k) if order.contains(&m.channels[k]) => {
                        let (glyph, style) = look(m.channels[k]);
                        Span::styled(glyph, style)
                    }
                    Some(k) => Span::raw(format!("{k:<2}")),
                    None => Span::raw("  "),
                }
            })
            .collect();
        lines.push(Line::from(spans));
    }
    lines.push(Line::styled(MINATAR_LEGEND[0], th.dim()));
    lines
}

/// The board's legend: a line below the board, and the box's bottom border (each fits the
/// board's width, 20 columns).
const MINATAR_LEGEND: [&str; 2] = ["o ball  . trail", " == paddle [] brick "];

#[cfg(test)]
mod tests {
    use super::*;

    fn text(lines: &[Line]) -> String {
        lines.iter().map(|l| l.to_string()).collect::<Vec<_>>().join("\n")
    }

    #[test]
    fn the_taxi_legend_names_this_episodes_stands() {
        let th = Theme {
            color: false,
            ascii: false,
        };
        for (destination, letter) in [(0, "R"), (1, "G"), (2, "Y"), (3, "B")] {
            let frame = TaxiFrame {
                taxi_row: 2,
                taxi_col: 2,
                passenger: (destination + 1) % 4,
                destination,
                last_action: None,
                map: crate::rl::envs::taxi::MAP.iter().map(|r| r.to_string()).collect(),
            };
            for large in [false, true] {
                let drawn = text(&taxi_lines(&frame, &th, large));
                assert!(drawn.contains(&format!("[{letter}] goal")), "{drawn}");
                assert!(drawn.contains(&format!("[{letter}]")), "{drawn}");
            }
        }
    }

    #[test]
    fn holes_use_gymnasiums_letter() {
        let th = Theme {
            color: false,
            ascii: false,
        };
        let frame = GridFrame {
            nrow: 1,
            ncol: 3,
            cells: vec![Cell::Start, Cell::Hole, Cell::Goal],
            agent: 0,
            last_action: None,
            directions: GridFrame::FROZEN_LAKE_ORDER,
        };
        let drawn = text(&grid_lines(&frame, &th, 40));
        assert!(
            drawn.contains('H') && drawn.contains("H hole") && !drawn.contains('O'),
            "{drawn}"
        );
    }

    #[test]
    fn ascii_cartpole_leans_with_the_pole() {
        let frame = |theta: f64| CartPoleFrame {
            x: 0.0,
            x_dot: 0.0,
            theta,
            theta_dot: 0.0,
            x_threshold: 2.4,
            theta_threshold: 0.2095,
            last_action: None,
        };
        let text = |theta| {
            cartpole_ascii(&frame(theta), 40, 8, -3.0, 3.0)
                .iter()
                .map(|l| l.to_string())
                .collect::<Vec<_>>()
                .join("\n")
        };
        assert!(text(0.0).contains('|') && text(0.0).contains("[__]"));
        assert!(text(0.5).contains('/'));
        assert!(text(-0.5).contains('\\'));
    }
}
