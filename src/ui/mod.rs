//! The screen: a pure function of the [`App`]. `draw` picks the screen and the overlay;
//! private `render_*` helpers draw each region. Panels fold down to 80x24; below that a
//! message asks for a larger terminal.

mod agent_view;
mod challenge;
mod charts;
mod compare;
mod env_view;
mod filter_view;
mod glossary;
mod lesson;
mod mc_td_view;
mod menu;
mod overlays;
mod play;
mod scroll;
pub mod theme;
mod truth_view;

use crate::app::{App, Overlay, Screen};
use ratatui::Frame;
use ratatui::layout::{Alignment, Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Wrap};
pub use theme::Theme;

/// The smallest screen the tutor draws on.
pub const MIN_WIDTH: u16 = 80;
pub const MIN_HEIGHT: u16 = 24;

pub fn theme(app: &App) -> Theme {
    Theme {
        color: app.color,
        ascii: app.ascii,
    }
}

/// Draws the whole screen.
pub fn draw(app: &App, frame: &mut Frame) {
    let area = frame.area();
    let th = theme(app);
    let too_small = area.width < MIN_WIDTH || area.height < MIN_HEIGHT;
    app.too_small.set(too_small);
    app.large_screen.set(large(area));
    if too_small {
        render_too_small(frame, area, &th);
    } else {
        draw_screen(app, frame, area, &th);
    }
    if th.ascii {
        asciify(frame.buffer_mut());
    }
}

/// Whether the screen has room to show the microscope below the page text instead of over
/// the views.
fn microscope_docked(area: Rect) -> bool {
    area.width >= 150 && area.height >= 40
}

/// Whether the screen is large enough to give views room of their own beside the others
/// (the docked microscope, the ground-truth view beside the environment).
fn large(area: Rect) -> bool {
    microscope_docked(area)
}

/// The screen and its overlay, on a terminal large enough for them.
fn draw_screen(app: &App, frame: &mut Frame, area: Rect, th: &Theme) {
    let th = *th;
    if app.play.is_some() {
        play::render(frame, area, app, &th);
    } else {
        match app.screen {
            Screen::Menu => menu::render(frame, area, app, &th),
            Screen::Lesson => match app.compare_view() {
                Some(view) => compare::render(frame, area, app, view, &th),
                None => lesson::render(frame, area, app, &th),
            },
            Screen::Play => {}
        }
    }
    match app.overlay {
        Some(Overlay::Help) => overlays::render_help(frame, area, app.help_scroll, &th),
        // Docked beside the page on large screens (drawn by the lesson screen).
        Some(Overlay::Microscope) if microscope_docked(area) && app.play.is_none() => {}
        Some(Overlay::Microscope) => overlays::render_microscope(frame, area, app, &th),
        Some(Overlay::Challenge) => challenge::render_challenge(frame, area, app, &th),
        Some(Overlay::Hints) => challenge::render_hints(frame, area, app, &th),
        None => {}
    }
}

/// The last word of `--ascii`: any glyph that is still not ASCII (a symbol in lesson text,
/// a widget's own border) becomes its nearest ASCII character. Most text is spelled out in
/// ASCII before it is drawn ([`Theme::text`]); this catches the rest, one cell at a time.
fn asciify(buffer: &mut ratatui::buffer::Buffer) {
    let area = buffer.area;
    for y in area.top()..area.bottom() {
        for x in area.left()..area.right() {
            let cell = &mut buffer[(x, y)];
            if cell.symbol().is_ascii() {
                continue;
            }
            let c = cell.symbol().chars().next().unwrap_or(' ');
            let replacement = match c {
                '─' | '━' | '═' | '−' | '–' | '—' | '╌' => '-',
                '│' | '┃' | '║' | '╎' => '|',
                '┌' | '┐' | '└' | '┘' | '╭' | '╮' | '╰' | '╯' | '├' | '┤' | '┬' | '┴' | '┼' => {
                    '+'
                }
                '·' | '•' | '…' | '×' => '.',
                '←' | '≤' | '‹' => '<',
                '→' | '≥' | '›' => '>',
                '↑' => '^',
                '↓' => 'v',
                '✓' => 'v',
                '★' => '*',
                '█' | '▇' | '▆' | '▅' => '#',
                '▄' | '▃' => '=',
                '▂' | '▁' => '.',
                '°' => 'o',
                '±' => '~',
                'α' => 'a',
                'β' => 'b',
                'γ' => 'g',
                'δ' | 'Δ' => 'd',
                'ε' => 'e',
                'θ' => 't',
                'π' => 'p',
                'Σ' | '∑' => 'S',
                '’' | '‘' | '′' => '\'',
                '“' | '”' => '"',
                '\u{2800}' => ' ',
                c if ('\u{2801}'..='\u{28ff}').contains(&c) => '.',
                _ => '?',
            };
            cell.set_char(replacement);
        }
    }
}

fn render_too_small(frame: &mut Frame, area: Rect, th: &Theme) {
    let text = vec![
        Line::styled("Please enlarge the terminal", th.warn()),
        Line::raw(format!("to at least {MIN_WIDTH}x{MIN_HEIGHT}")),
        Line::raw(format!("(now {}x{})", area.width, area.height)),
        Line::raw("q quits · other keys wait"),
    ];
    let top = area.height.saturating_sub(text.len() as u16) / 2;
    let [_, middle] = Layout::vertical([Constraint::Length(top), Constraint::Min(0)]).areas(area);
    frame.render_widget(
        Paragraph::new(text)
            .alignment(Alignment::Center)
            .wrap(Wrap { trim: true }),
        middle,
    );
}

/// A bordered block with a title, in the theme's border set.
fn block<'a>(title: impl Into<Line<'a>>, th: &Theme) -> Block<'a> {
    Block::default()
        .borders(Borders::ALL)
        .border_set(th.border())
        .title(title)
}

/// A line of `key description` pairs, keys highlighted.
/// The keys bar: `key what · key what · …`. Pairs that do not fit in `width` are left out
/// from the end, except the help key `?`, which always stays (it lists them all).
fn keys_line<'a>(pairs: &[(&'a str, &'a str)], th: &Theme, width: u16) -> Line<'a> {
    let sep = if th.ascii { " | " } else { " · " };
    let cost = |(k, what): &(&str, &str)| k.chars().count() + 1 + what.chars().count();
    let mut shown: Vec<(&str, &str)> = pairs.to_vec();
    let total = |shown: &[(&str, &str)]| {
        shown.iter().map(cost).sum::<usize>() + sep.chars().count() * shown.len().saturating_sub(1)
    };
    // Entries go from the end (the least used) until the bar fits; `?` stays, and says
    // "more" once something is left out (the help lists every key).
    while total(&shown) > usize::from(width) && shown.len() > 1 {
        let drop = shown
            .iter()
            .rposition(|(k, _)| *k != "?")
            .unwrap_or(shown.len() - 1);
        shown.remove(drop);
        if let Some(help) = shown.iter_mut().find(|(k, _)| *k == "?") {
            help.1 = "more";
        }
    }
    let mut spans = Vec::new();
    for (i, (k, what)) in shown.iter().enumerate() {
        if i > 0 {
            spans.push(Span::styled(sep, th.dim()));
        }
        spans.push(Span::styled(*k, th.key()));
        spans.push(Span::raw(" "));
        spans.push(Span::raw(*what));
    }
    Line::from(spans)
}

/// A centred rectangle of at most `w`x`h` inside `area`.
fn centered(area: Rect, w: u16, h: u16) -> Rect {
    let w = w.min(area.width);
    let h = h.min(area.height);
    Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + (area.height - h) / 2,
        width: w,
        height: h,
    }
}

/// Clears an area for a popup.
fn popup(frame: &mut Frame, area: Rect) {
    frame.render_widget(Clear, area);
}

/// Text from a lesson file as lines for a wrapping paragraph: hard-wrapped lines are
/// joined into their paragraphs (a `Line` does not break at a newline, it would glue the
/// words together).
fn paragraphs(text: &str, th: &Theme) -> Vec<Line<'static>> {
    lesson::reflow(&th.text(text))
        .into_iter()
        .map(Line::raw)
        .collect()
}

/// The width of the widest of `texts` in characters (`None` when there are none).
fn widest<'a>(texts: impl IntoIterator<Item = &'a str>) -> Option<usize> {
    texts.into_iter().map(|t| t.chars().count()).max()
}

/// A number in a fixed width, right-aligned, with no float noise.
fn num(x: f64, width: usize) -> String {
    let s = crate::app::format_number(x);
    let s = if s.len() > width { format!("{x:.1e}") } else { s };
    format!("{s:>width$}")
}
